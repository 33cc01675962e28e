//! Shared helpers for knotwork's integration and reference tests: random spline
//! strategies and deviation measures.

pub mod workloads;

use knotwork::math::{DVec3, DVec4};
use knotwork::nurbs::{NurbsCurve3, NurbsSurface3};
use knotwork::topology::sweeps;
use proptest::prelude::*;

/// A knot vector for `count` control points of `degree`: clamped or unclamped ends, with
/// interior knots possibly repeated (multiplicity up to `degree`).
pub fn knot_vector(degree: usize, count: usize, clamped: bool, seed: &[u8]) -> Vec<f64> {
    let m = count + degree + 1;
    let mut k: Vec<f64> = Vec::with_capacity(m);
    let interior = if clamped { m - 2 * (degree + 1) } else { m };
    let mut vals = Vec::with_capacity(interior);
    let mut v = 0.0;
    let mut i = 0;
    while vals.len() < interior {
        let b = seed[i % seed.len()] as usize;
        i += 1;
        v += 0.1 + (b % 7) as f64 * 0.13;
        let mult = if b.is_multiple_of(5) {
            1 + b % degree.max(1)
        } else {
            1
        };
        for _ in 0..mult.min(interior - vals.len()) {
            vals.push(v);
        }
    }
    if !clamped && vals[degree] >= vals[m - degree - 1] {
        // repeats swallowed the whole domain: fall back to simple knots
        vals = (0..m).map(|i| 0.25 * i as f64).collect();
    }
    if clamped {
        let last = v + 0.37;
        k.extend(std::iter::repeat_n(0.0, degree + 1));
        k.extend(vals);
        k.extend(std::iter::repeat_n(last, degree + 1));
    } else {
        k = vals;
    }
    k
}

/// Parameters of a random curve, from which [`random_curve`] builds it.
#[derive(Debug, Clone)]
pub struct CurveSpec {
    pub degree: usize,
    pub clamped: bool,
    pub rational: bool,
    pub points: Vec<[f64; 3]>,
    pub weights: Vec<f64>,
    pub knot_seed: Vec<u8>,
}

/// Random curves: degrees 1-7, rational or not, clamped or not, repeated knots.
pub fn curve_spec() -> impl Strategy<Value = CurveSpec> {
    (1usize..=7, 0usize..10, any::<bool>(), any::<bool>()).prop_flat_map(
        |(degree, extra, clamped, rational)| {
            let count = degree + 1 + extra;
            (
                Just(degree),
                Just(clamped),
                Just(rational),
                prop::collection::vec(prop::array::uniform3(-10.0f64..10.0), count),
                prop::collection::vec(0.3f64..3.0, count),
                prop::collection::vec(any::<u8>(), 1..16),
            )
                .prop_map(|(degree, clamped, rational, points, weights, knot_seed)| {
                    CurveSpec {
                        degree,
                        clamped,
                        rational,
                        points,
                        weights,
                        knot_seed,
                    }
                })
        },
    )
}

/// Builds the curve a [`CurveSpec`] describes.
pub fn random_curve(s: &CurveSpec) -> NurbsCurve3 {
    let knots = knot_vector(s.degree, s.points.len(), s.clamped, &s.knot_seed);
    let pts = s.points.iter().map(|p| DVec3::from_array(*p)).collect();
    let w = s.rational.then(|| s.weights.clone());
    NurbsCurve3::new(s.degree, knots, pts, w).expect("random specs are valid")
}

/// Random surfaces: degrees 1-5 in each direction, rational or not.
pub fn surface_strategy() -> impl Strategy<Value = NurbsSurface3> {
    (
        1usize..=5,
        1usize..=5,
        0usize..5,
        0usize..5,
        any::<bool>(),
        any::<bool>(),
    )
        .prop_flat_map(|(p, q, eu, ev, clamped, rational)| {
            let (nu, nv) = (p + 1 + eu, q + 1 + ev);
            (
                Just((p, q, nu, nv, clamped, rational)),
                prop::collection::vec(prop::array::uniform3(-10.0f64..10.0), nu * nv),
                prop::collection::vec(0.3f64..3.0, nu * nv),
                prop::collection::vec(any::<u8>(), 1..16),
            )
        })
        .prop_map(|((p, q, nu, nv, clamped, rational), pts, ws, seed)| {
            let ku = knot_vector(p, nu, clamped, &seed);
            let rev: Vec<u8> = seed.iter().rev().copied().collect();
            let kv = knot_vector(q, nv, clamped, &rev);
            NurbsSurface3::new(
                p,
                q,
                ku,
                kv,
                nu,
                nv,
                pts.into_iter().map(DVec3::from_array).collect(),
                rational.then_some(ws),
            )
            .expect("random surfaces are valid")
        })
}

/// Random surfaces over a grid (P_ij near (i, j), heights in [-3, 3]), the shape of real
/// CAD surfaces: no folds. Degrees 1-5, rational or not, clamped or not.
pub fn grid_surface_strategy() -> impl Strategy<Value = NurbsSurface3> {
    (
        1usize..=5,
        1usize..=5,
        0usize..5,
        0usize..5,
        any::<bool>(),
        any::<bool>(),
    )
        .prop_flat_map(|(p, q, eu, ev, clamped, rational)| {
            let (nu, nv) = (p + 1 + eu, q + 1 + ev);
            (
                Just((p, q, nu, nv, clamped, rational)),
                prop::collection::vec((-0.3f64..0.3, -0.3f64..0.3, -3.0f64..3.0), nu * nv),
                prop::collection::vec(0.5f64..2.0, nu * nv),
                prop::collection::vec(any::<u8>(), 1..16),
            )
        })
        .prop_map(|((p, q, nu, nv, clamped, rational), jit, ws, seed)| {
            let ku = knot_vector(p, nu, clamped, &seed);
            let rev: Vec<u8> = seed.iter().rev().copied().collect();
            let kv = knot_vector(q, nv, clamped, &rev);
            let pts = jit
                .iter()
                .enumerate()
                .map(|(k, &(dx, dy, z))| DVec3::new((k / nv) as f64 + dx, (k % nv) as f64 + dy, z))
                .collect();
            NurbsSurface3::new(p, q, ku, kv, nu, nv, pts, rational.then_some(ws))
                .expect("random surfaces are valid")
        })
}

/// `n` parameters spread evenly over `[a, b]`, both ends included.
pub fn samples(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| (a + (b - a) * i as f64 / (n - 1) as f64).min(b))
        .collect()
}

/// Largest distance between two curves over `n` samples of the first one's domain.
pub fn curve_deviation(a: &NurbsCurve3, b: &NurbsCurve3, n: usize) -> f64 {
    let (s, e) = a.domain();
    samples(s, e, n)
        .into_iter()
        .map(|u| (a.point(u).unwrap() - b.point(u).unwrap()).length())
        .fold(0.0, f64::max)
}

/// Largest distance between two surfaces over an `n x n` grid of the first one's domain.
pub fn surface_deviation(a: &NurbsSurface3, b: &NurbsSurface3, n: usize) -> f64 {
    let ((u0, u1), (v0, v1)) = a.domain();
    let mut d: f64 = 0.0;
    for u in samples(u0, u1, n) {
        for v in samples(v0, v1, n) {
            d = d.max((a.point(u, v).unwrap() - b.point(u, v).unwrap()).length());
        }
    }
    d
}

/// The homogeneous control point with the given Cartesian point and weight.
pub fn hpoint(p: DVec3, w: f64) -> DVec4 {
    DVec4::new(p.x * w, p.y * w, p.z * w, w)
}

/// The bumpy bicubic sheet of the `mesh_trimmed` workload (the benches' definition).
pub fn bumpy_sheet() -> NurbsSurface3 {
    crate::workloads::workload_trimmed_surface()
}

/// The boundary of the uv rectangle `lo..hi` (the benches' definition).
pub fn rectangle_loop(lo: glam::DVec2, hi: glam::DVec2) -> Vec<knotwork::nurbs::NurbsCurve2> {
    crate::workloads::rectangle_loop(lo, hi).expect("a rectangle's sides are valid curves")
}

/// The 60 x 40 plate with round holes `(x, y, r)` (clockwise circles about +z),
/// extruded 10 up: the reference plate of the B-rep and STEP tests.
pub fn plate_with_holes(
    m: &mut knotwork::topology::Model,
    holes: &[(f64, f64, f64)],
) -> knotwork::topology::SolidId {
    use knotwork::geometry::{circle, line_segment, Frame};
    let c = [
        DVec3::ZERO,
        DVec3::new(60.0, 0.0, 0.0),
        DVec3::new(60.0, 40.0, 0.0),
        DVec3::new(0.0, 40.0, 0.0),
    ];
    let outer = (0..4)
        .map(|k| line_segment(c[k], c[(k + 1) % 4]).expect("the plate's sides are segments"))
        .collect();
    let mut loops = vec![outer];
    for &(x, y, r) in holes {
        let f = Frame::new(DVec3::new(x, y, 0.0), -DVec3::Z, DVec3::X).expect("a valid frame");
        loops.push(vec![circle(&f, r).expect("a positive radius")]);
    }
    sweeps::add_extruded_solid(m, &loops, DVec3::new(0.0, 0.0, 10.0)).expect("the plate extrudes")
}

/// Vertices and edges that the faces' loops use (sewing leaves merged ones unused in
/// the arena, so the arena's counts are not the model's).
pub fn used_vertices_and_edges(m: &knotwork::topology::Model) -> (usize, usize) {
    let es = used_edges(m);
    let mut vs = std::collections::BTreeSet::new();
    for &e in &es {
        let e = m.edge(e).expect("a used edge exists");
        vs.insert(e.start);
        vs.insert(e.end);
    }
    (vs.len(), es.len())
}

/// The edges the faces' loops use, in id order.
pub fn used_edges(m: &knotwork::topology::Model) -> Vec<knotwork::topology::EdgeId> {
    let mut es = std::collections::BTreeSet::new();
    for f in 0..m.counts().faces {
        let f = m
            .face(knotwork::topology::FaceId::from_index(f))
            .expect("faces are numbered densely");
        for l in std::iter::once(&f.outer).chain(&f.holes) {
            for c in &m.loop_(*l).expect("a face's loop exists").coedges {
                es.insert(c.edge);
            }
        }
    }
    es.into_iter().collect()
}

/// The directory of the STEP corpus of other exporters' files (listed in
/// `tests/reference/step_corpus_sources.tsv`): `KNOTWORK_STEP_CORPUS`, else
/// `../shared/data/step-corpus`; `None` where neither is on this machine.
pub fn step_corpus_dir() -> Option<std::path::PathBuf> {
    let dir = std::env::var_os("KNOTWORK_STEP_CORPUS")
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| {
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/data/step-corpus")
        });
    dir.is_dir().then_some(dir)
}

/// The corpus's files (name and bytes), sorted by name; none without the corpus.
pub fn step_corpus_files() -> Vec<(String, Vec<u8>)> {
    let Some(dir) = step_corpus_dir() else {
        return Vec::new();
    };
    let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(&dir)
        .into_iter()
        .flatten()
        .flatten()
        .filter(|e| e.path().extension().is_some_and(|x| x == "step"))
        .filter_map(|e| {
            let name = e.file_name().to_string_lossy().into_owned();
            std::fs::read(e.path()).ok().map(|b| (name, b))
        })
        .collect();
    files.sort();
    files
}
