//! criterion benches of the implicit meshers: the implicit_cut_box_cylinder field meshed
//! by dual contouring (adaptive and uniform leaves) and marching cubes, throughput in grid cells per second.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use knotwork::implicit::{mesh, Grid, Method, Tape};
use knotwork::math::DVec3;
use knotwork_tests::workloads::implicit_cut_box_cylinder;
use std::hint::black_box;

fn meshing(c: &mut Criterion) {
    let (field, _, centre, side) = implicit_cut_box_cylinder();
    let mut g = c.benchmark_group("implicit mesh");
    g.sample_size(20);
    for depth in [5u32, 6, 7] {
        let grid = Grid::centred(centre, side, depth).expect("the workload's grid is valid");
        g.throughput(Throughput::Elements(u64::from(grid.cells()).pow(3)));
        for (name, method) in [
            ("dc", Method::DUAL_CONTOURING),
            ("dc uniform", Method::DualContouring { collapse: None }),
            ("mc", Method::MarchingCubes),
        ] {
            g.bench_with_input(BenchmarkId::new(name, depth), &grid, |b, grid| {
                b.iter(|| mesh(black_box(&field), grid, method).map(|m| m.mesh.triangle_count()))
            });
        }
    }
    g.finish();
    let tape = Tape::new(&field.expr);
    let points: Vec<DVec3> = (0..4096)
        .map(|i| {
            DVec3::new(
                (i % 16) as f64 * 1.3,
                (i / 16 % 16) as f64 * 1.3,
                (i / 256) as f64 * 0.7,
            )
        })
        .collect();
    let mut out = vec![0.0; points.len()];
    let mut eval = knotwork::implicit::Evaluator::new();
    let mut g = c.benchmark_group("implicit field");
    g.throughput(Throughput::Elements(points.len() as u64));
    g.bench_function("values (4096, batch)", |b| {
        b.iter(|| {
            eval.values(&tape, black_box(&points), &mut out);
            out[out.len() / 2]
        })
    });
    g.finish();
}

criterion_group!(benches, meshing);
criterion_main!(benches);
