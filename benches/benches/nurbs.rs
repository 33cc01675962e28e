//! criterion benches of the NURBS core: evaluation, derivatives, grid evaluation, knot
//! refinement, degree elevation. The anchor comparison with OCCT is the `workloads` binary.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use knotwork::math::DVec3;
use knotwork::Direction;
use knotwork_tests::workloads::{unit_params, workload_curve, workload_surface};
use std::hint::black_box;

fn curve(c: &mut Criterion) {
    let curve = workload_curve();
    let us = unit_params(10_000);
    let mut g = c.benchmark_group("curve");
    g.bench_function("point (10k, direct)", |b| {
        b.iter(|| us.iter().map(|&u| curve.point(u).unwrap().x).sum::<f64>())
    });
    let mut out = vec![DVec3::ZERO; us.len()];
    g.bench_function("point (10k, batch)", |b| {
        b.iter(|| {
            curve.evaluator().points_into(black_box(&us), &mut out);
            out[out.len() / 2]
        })
    });
    g.bench_function("derivatives order 2 (10k, direct)", |b| {
        b.iter(|| {
            us.iter()
                .map(|&u| curve.derivatives(u, 2).unwrap()[2].x)
                .sum::<f64>()
        })
    });
    let mut d2 = vec![[DVec3::ZERO; 3]; us.len()];
    g.bench_function("derivatives order 2 (10k, batch)", |b| {
        b.iter(|| {
            curve.evaluator().d2_into(black_box(&us), &mut d2);
            d2[d2.len() / 2]
        })
    });
    let ins: Vec<f64> = (0..10_000).map(|k| (k as f64 + 0.5) / 10_000.0).collect();
    g.bench_function("refine 10k knots", |b| {
        b.iter(|| curve.refine_knots(black_box(&ins)).unwrap())
    });
    for by in [1usize, 3] {
        g.bench_with_input(BenchmarkId::new("elevate degree", by), &by, |b, &by| {
            b.iter(|| curve.elevate_degree(by).unwrap())
        });
    }
    g.finish();
}

fn surface(c: &mut Criterion) {
    let s = workload_surface();
    let grid = unit_params(200);
    let mut g = c.benchmark_group("surface");
    g.bench_function("grid points 200x200", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            s.for_each_grid_point(&grid, &grid, |_, _, p| acc += p.z)
                .unwrap();
            acc
        })
    });
    g.bench_function("grid normals 200x200", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            s.for_each_grid_normal(&grid, &grid, |_, _, _, n| acc += n.z)
                .unwrap();
            acc
        })
    });
    g.bench_function("derivatives order 2 (1k points)", |b| {
        b.iter(|| {
            (0..1000)
                .map(|k| {
                    let t = k as f64 / 999.0;
                    s.derivatives(t, 1.0 - t, 2).unwrap()[1][1].z
                })
                .sum::<f64>()
        })
    });
    g.bench_function("elevate degree (3,3) -> (5,5)", |b| {
        b.iter(|| {
            s.elevate_degree(Direction::U, 2)
                .and_then(|e| e.elevate_degree(Direction::V, 2))
                .unwrap()
        })
    });
    g.bench_function("closest point", |b| {
        b.iter(|| {
            s.closest_point(black_box(DVec3::new(4.2, 6.1, 1.3)))
                .unwrap()
        })
    });
    g.finish();
}

criterion_group!(benches, curve, surface);
criterion_main!(benches);
