//! The implicit meshers against closed forms and against the exact B-rep of the same
//! solids: convergence order, sharp edges, and random CSG.

use knotwork::boolean::{boolean, Operation};
use knotwork::geometry::Frame;
use knotwork::implicit::{mesh, primitives, Field, Grid, Method};
use knotwork::math::DVec3;
use knotwork::mesh::{Mesh, MeshMeasures, TriangleLocator};
use knotwork::topology::{mass, primitives as brep, Model};
use proptest::prelude::*;
use std::f64::consts::PI;

fn measures(f: &Field, centre: DVec3, side: f64, depth: u32, method: Method) -> MeshMeasures {
    let grid = Grid::centred(centre, side, depth).unwrap();
    let mesh = mesh(f, &grid, method).unwrap().mesh;
    let m = mesh.measures();
    assert_eq!(
        (m.edges_used_once, m.edges_used_more),
        (0, 0),
        "{method:?} d{depth}"
    );
    // Every vertex has a unit normal, never NaN.
    for g in &mesh.groups {
        assert!(
            g.normals.iter().all(|n| (n.length() - 1.0).abs() < 1e-9),
            "{method:?} d{depth}"
        );
    }
    m
}

/// The least-squares slope of log2(error) against depth, negated: the order in the cell.
fn order(errors: &[f64]) -> f64 {
    let n = errors.len() as f64;
    let xs: Vec<f64> = (0..errors.len()).map(|i| i as f64).collect();
    let ys: Vec<f64> = errors.iter().map(|e| e.abs().log2()).collect();
    let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
    let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    -sxy / sxx
}

fn convergence(
    f: &Field,
    centre: DVec3,
    side: f64,
    volume: f64,
    area: f64,
    method: Method,
) -> (Vec<f64>, Vec<f64>) {
    let (mut v, mut a) = (Vec::new(), Vec::new());
    for depth in 3..=6 {
        let m = measures(f, centre, side, depth, method);
        v.push((m.volume - volume) / volume);
        a.push((m.area - area) / area);
    }
    (v, a)
}

#[test]
fn sphere_and_torus_volume_and_area_converge_at_second_order() {
    let centre = DVec3::new(0.13, -0.21, 0.07);
    let sphere = primitives::sphere(centre, 1.0).unwrap();
    let (big, small) = (1.0, 0.4);
    let axis = DVec3::new(0.2, -0.3, 1.0).normalize();
    let torus = primitives::torus(centre, axis, big, small).unwrap();
    let cases = [
        ("sphere", sphere, 2.6, 1.0, 4.0 / 3.0 * PI, 4.0 * PI),
        (
            "torus",
            torus,
            3.2,
            small,
            2.0 * PI * PI * big * small * small,
            4.0 * PI * PI * big * small,
        ),
    ];
    for (name, f, side, radius, volume, area) in cases {
        for method in [Method::MarchingCubes, Method::DUAL_CONTOURING] {
            let (v, a) = convergence(&f, centre, side, volume, area, method);
            let (ov, oa) = (order(&v), order(&a));
            // Second order expected; measured loosely (the errors are not yet
            // asymptotic on the coarsest grids).
            assert!(
                ov > 1.5 && oa > 1.5,
                "{name} {method:?}: orders {ov:.2} {oa:.2}; {v:?} {a:?}"
            );
            // On the finest grid, within half the square of the cell over the smallest
            // radius of curvature.
            let bound = 0.5 * (side / 64.0 / radius).powi(2);
            assert!(
                v[3].abs() < bound && a[3].abs() < bound,
                "{name} {method:?}: {v:?} {a:?}"
            );
        }
    }
}

/// Asserts that `mesh` is a closed oriented 2-manifold (each directed edge used once
/// and reversed once, the triangles around every vertex one cycle) and returns its
/// Euler characteristic.
fn manifold_euler(mesh: &Mesh, what: &str) -> i64 {
    use std::collections::HashMap;
    let triangles: Vec<[u32; 3]> = mesh.triangles().collect();
    let mut directed = HashMap::new();
    let mut link: HashMap<u32, Vec<(u32, u32)>> = HashMap::new();
    for t in &triangles {
        for k in 0..3 {
            let (a, b, c) = (t[k], t[(k + 1) % 3], t[(k + 2) % 3]);
            assert!(
                directed.insert((a, b), ()).is_none(),
                "{what}: edge {a}-{b} twice one way"
            );
            link.entry(a).or_default().push((b, c));
        }
    }
    for &(a, b) in directed.keys() {
        assert!(directed.contains_key(&(b, a)), "{what}: edge {a}-{b} open");
    }
    for (v, fan) in &link {
        let next: HashMap<u32, u32> = fan.iter().copied().collect();
        let (start, mut at, mut steps) = (fan[0].0, fan[0].1, 1);
        while at != start {
            at = next[&at];
            steps += 1;
            assert!(steps <= fan.len(), "{what}: vertex {v} pinched");
        }
        assert_eq!(steps, fan.len(), "{what}: vertex {v} pinched");
    }
    link.len() as i64 - directed.len() as i64 / 2 + triangles.len() as i64
}

#[test]
fn adaptive_leaves_keep_the_topology_of_spheres_and_tori_however_freely_they_merge() {
    let centre = DVec3::new(0.13, -0.21, 0.07);
    let axis = DVec3::new(0.2, -0.3, 1.0).normalize();
    let cases = [
        ("sphere", primitives::sphere(centre, 1.0).unwrap(), 2),
        (
            "torus",
            primitives::torus(centre, axis, 1.0, 0.4).unwrap(),
            0,
        ),
        // Smaller than a block at depth 5: its cluster corners are all outside.
        ("small sphere", primitives::sphere(centre, 0.1).unwrap(), 2),
        // Side by side, their tubes crossing: a surface of genus two.
        (
            "two tori",
            Field::union(&[
                primitives::torus(centre - 0.8 * DVec3::X, DVec3::Z, 0.9, 0.25).unwrap(),
                primitives::torus(centre + 0.8 * DVec3::X, DVec3::Z, 0.9, 0.25).unwrap(),
            ])
            .unwrap(),
            -2,
        ),
    ];
    for (name, f, euler) in cases {
        for depth in 4..=7 {
            let mut triangles = Vec::new();
            for collapse in [None, Some(1e-3), Some(0.1), Some(10.0)] {
                let grid = Grid::centred(centre, 4.4, depth).unwrap();
                let m = mesh(&f, &grid, Method::DualContouring { collapse })
                    .unwrap()
                    .mesh;
                let what = format!("{name} d{depth} {collapse:?}");
                if name == "small sphere" && depth < 6 {
                    continue;
                }
                assert_eq!(manifold_euler(&m, &what), euler, "{what}");
                triangles.push(m.triangle_count());
            }
            // The free merges do merge (a sphere down to a closed mesh of 12 triangles).
            if depth == 7 {
                assert!(triangles[3] * 4 < triangles[0], "{name}: {triangles:?}");
            }
        }
    }
}

#[test]
fn adaptive_leaves_cut_the_triangles_of_flat_faces_and_keep_the_volume() {
    let (part, edge_samples) = box_minus_cylinder();
    let exact = 4000.0 - 90.0 * PI;
    let grid = Grid::centred(DVec3::new(10.0, 10.0, 5.0), 22.0, 7).unwrap();
    let mut figures = Vec::new();
    for method in [
        Method::DualContouring { collapse: None },
        Method::DUAL_CONTOURING,
    ] {
        let m = mesh(&part, &grid, method).unwrap().mesh;
        manifold_euler(&m, &format!("{method:?}"));
        let r = m.measures();
        let near = TriangleLocator::new(&m);
        let edge = edge_samples
            .iter()
            .map(|p| near.distance(*p))
            .fold(0.0, f64::max);
        figures.push((r.triangles, ((r.volume - exact) / exact).abs(), edge));
    }
    let ((uniform, uniform_volume, uniform_edge), (adaptive, volume, edge)) =
        (figures[0], figures[1]);
    // The flat faces, nine tenths of the area, merge 8³ cells into a leaf; the hole's
    // wall is not flat to a thousandth of a cell and keeps its cells.
    assert!(adaptive * 5 < uniform, "{figures:?}");
    assert!(volume < 1.1 * uniform_volume, "{figures:?}");
    assert!(
        edge < 2.0 * uniform_edge.max(1e-3 * grid.cell()),
        "{figures:?}"
    );
}

/// The triangles of `mesh` whose normal points against the field's gradient at their
/// centroid.
fn turned_against_the_field(mesh: &Mesh, f: &Field) -> usize {
    let tape = knotwork::implicit::Tape::new(&f.expr);
    let triangles: Vec<[DVec3; 3]> = mesh
        .triangles()
        .map(|t| t.map(|i| mesh.positions[i as usize]))
        .collect();
    let centroids: Vec<DVec3> = triangles
        .iter()
        .map(|p| (p[0] + p[1] + p[2]) / 3.0)
        .collect();
    let mut duals = vec![[0.0; 4]; centroids.len()];
    knotwork::implicit::Evaluator::new().gradients(&tape, &centroids, &mut duals);
    triangles
        .iter()
        .zip(&duals)
        .filter(|(p, d)| {
            let n = (p[1] - p[0]).cross(p[2] - p[0]);
            n.dot(DVec3::new(d[1], d[2], d[3])) < 0.0
        })
        .count()
}

#[test]
fn merged_leaves_never_fold_a_triangle_over() {
    // Without splitting the merged leaves whose vertex folds a sliver over, these had
    // 16 triangles each facing into the solid.
    let torus = primitives::torus(DVec3::ZERO, DVec3::Z, 10.0, 3.0).unwrap();
    let torus_grid = Grid::around(
        DVec3::new(-13.0, -13.0, -3.0),
        DVec3::new(13.0, 13.0, 3.0),
        8,
    );
    let (part, _) = box_minus_cylinder();
    let part_grid = Grid::centred(DVec3::new(10.0, 10.0, 5.0), 22.0, 8);
    for (name, f, grid) in [
        ("torus", torus, torus_grid),
        ("box minus cylinder", part, part_grid),
    ] {
        let m = mesh(&f, &grid.unwrap(), Method::DUAL_CONTOURING)
            .unwrap()
            .mesh;
        assert_eq!(turned_against_the_field(&m, &f), 0, "{name}");
    }
}

/// The box minus a through hole, as fields and as its exact edges.
fn box_minus_cylinder() -> (Field, Vec<DVec3>) {
    let part = Field::difference(&[
        primitives::cuboid(DVec3::ZERO, DVec3::new(20.0, 20.0, 10.0)).unwrap(),
        primitives::cylinder(
            DVec3::new(10.0, 10.0, -1.0),
            DVec3::new(10.0, 10.0, 11.0),
            3.0,
        )
        .unwrap(),
    ])
    .unwrap();
    let mut samples = Vec::new();
    let corners: Vec<DVec3> = (0..8)
        .map(|k| {
            DVec3::new(
                20.0 * (k & 1) as f64,
                20.0 * (k >> 1 & 1) as f64,
                10.0 * (k >> 2 & 1) as f64,
            )
        })
        .collect();
    for a in 0..8 {
        for b in a + 1..8 {
            let (p, q) = (corners[a], corners[b]);
            if ((p - q).abs().cmpgt(DVec3::ZERO)).bitmask().count_ones() == 1 {
                samples.extend((0..=40).map(|i| p.lerp(q, i as f64 / 40.0)));
            }
        }
    }
    for z in [0.0, 10.0] {
        samples.extend((0..120).map(|i| {
            let t = 2.0 * PI * i as f64 / 120.0;
            DVec3::new(10.0 + 3.0 * t.cos(), 10.0 + 3.0 * t.sin(), z)
        }));
    }
    (part, samples)
}

#[test]
fn dual_contouring_keeps_the_edges_of_a_box_minus_a_cylinder() {
    let (part, edge_samples) = box_minus_cylinder();
    let exact = 4000.0 - 90.0 * PI;
    let grid = Grid::centred(DVec3::new(10.0, 10.0, 5.0), 22.0, 6).unwrap();
    let mut figures = Vec::new();
    for method in [Method::MarchingCubes, Method::DUAL_CONTOURING] {
        let m = mesh(&part, &grid, method).unwrap().mesh;
        let r = m.measures();
        assert_eq!((r.edges_used_once, r.edges_used_more), (0, 0), "{method:?}");
        let near = TriangleLocator::new(&m);
        let edge = edge_samples
            .iter()
            .map(|p| near.distance(*p))
            .fold(0.0, f64::max);
        figures.push((((r.volume - exact) / exact).abs(), edge));
    }
    let ((mc_volume, mc_edge), (dc_volume, dc_edge)) = (figures[0], figures[1]);
    assert!(dc_volume < mc_volume, "{figures:?}");
    // Marching cubes cuts the edges off by a fraction of a cell (0.34); dual contouring
    // puts its vertices on them.
    assert!(mc_edge > 0.05 && dc_edge < mc_edge / 10.0, "{figures:?}");
}

#[derive(Debug, Clone)]
enum Primitive {
    Box(DVec3, DVec3),
    Sphere(DVec3, f64),
    Cylinder(DVec3, f64, f64),
}

fn primitive() -> impl Strategy<Value = Primitive> {
    let p = || (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64).prop_map(|(x, y, z)| DVec3::new(x, y, z));
    prop_oneof![
        (p(), 0.6..1.6f64, 0.6..1.6f64, 0.6..1.6f64)
            .prop_map(|(c, a, b, h)| Primitive::Box(c, c + DVec3::new(a, b, h))),
        (p(), 0.4..1.2f64).prop_map(|(c, r)| Primitive::Sphere(c, r)),
        (p(), 0.3..0.9f64, 0.6..1.8f64).prop_map(|(c, r, h)| Primitive::Cylinder(c, r, h)),
    ]
}

impl Primitive {
    fn field(&self) -> Field {
        match *self {
            Primitive::Box(a, b) => primitives::cuboid(a, b),
            Primitive::Sphere(c, r) => primitives::sphere(c, r),
            Primitive::Cylinder(c, r, h) => primitives::cylinder(c, c + DVec3::Z * h, r),
        }
        .unwrap()
    }

    fn brep(&self) -> Model {
        let mut m = Model::new(knotwork::math::Tolerance::CONFUSION);
        let frame = |c: DVec3| Frame::from_axes(c, DVec3::Z, DVec3::X).unwrap();
        match *self {
            Primitive::Box(a, b) => brep::add_box(&mut m, a, b),
            Primitive::Sphere(c, r) => brep::add_sphere(&mut m, frame(c), r),
            Primitive::Cylinder(c, r, h) => brep::add_cylinder(&mut m, frame(c), r, h),
        }
        .unwrap();
        m
    }
}

fn brep_volume_and_area(op: Operation, operands: &[Primitive]) -> Option<(f64, f64)> {
    let models: Vec<Model> = operands.iter().map(Primitive::brep).collect();
    let solids: Vec<_> = models.iter().map(|m| m.solids()).collect();
    let refs: Vec<(&Model, &[knotwork::topology::SolidId])> = models
        .iter()
        .zip(&solids)
        .map(|(m, s)| (m, &s[..]))
        .collect();
    let r = boolean(op, &refs).ok()?;
    let (mut v, mut a) = (0.0, 0.0);
    for s in r.solids() {
        for &sh in &r.solid(s).ok()?.shells {
            v += mass::shell_volume(&r, sh).ok()?;
            a += mass::shell_area(&r, sh).ok()?;
        }
    }
    Some((v, a))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// Random CSG of boxes, spheres and cylinders: no panic; both meshes closed and
    /// oriented (positive volume where the solid is not empty); the volume within a
    /// bound of the B-rep's where the B-rep computes it.
    #[test]
    fn random_csg_meshes_closed_near_the_brep_volume(
        operands in proptest::collection::vec(primitive(), 2..=3),
        op in 0..3usize,
    ) {
        let op = [Operation::Union, Operation::Difference, Operation::Intersection][op];
        let fields: Vec<Field> = operands.iter().map(Primitive::field).collect();
        let f = match op {
            Operation::Union => Field::union(&fields),
            Operation::Difference => Field::difference(&fields),
            Operation::Intersection => Field::intersection(&fields),
        }
        .unwrap();
        let (centre, side, depth) = (DVec3::splat(0.4), 4.6, 5);
        let h = side / 32.0;
        let exact = brep_volume_and_area(op, &operands);
        // Dual contouring on uniform leaves, on adaptive ones, and on leaves merged
        // far more freely than the default (where the topology checks carry it).
        let methods = [
            Method::MarchingCubes,
            Method::DualContouring { collapse: None },
            Method::DUAL_CONTOURING,
            Method::DualContouring { collapse: Some(0.1) },
        ];
        for method in methods {
            let m = measures(&f, centre, side, depth, method);
            prop_assert!(m.volume >= -1e-9, "{method:?}: volume {}", m.volume);
            if let Some((v, a)) = exact {
                // Each unit of surface is off by at most a fraction of a cell; edges
                // and thin parts add the rest.
                let bound = 0.25 * h * a + 1e-9;
                prop_assert!((m.volume - v).abs() <= bound,
                    "{method:?}: mesh {} B-rep {v} (bound {bound})", m.volume);
            }
        }
    }
}
