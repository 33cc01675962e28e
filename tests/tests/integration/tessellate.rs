//! Tessellation: closed solids give closed indexed meshes (every mesh edge used by two
//! triangles, shared vertices by index, not welded), the measured deviation stays within
//! the tolerance, mesh area and volume converge to the closed forms as the tolerance
//! shrinks, trimmed faces keep their holes, sewn patches mesh without cracks, and the
//! output does not depend on the number of threads.

use knotwork::geometry::SurfaceGeom;
use knotwork::geometry::{circle_uv, Frame};
use knotwork::math::{DVec2, DVec3, Tolerance};
use knotwork::tessellate;
use knotwork::tessellate::{Mesh, MeshOptions, MeshReport};
use knotwork::topology::faces;
use knotwork::topology::mass;
use knotwork::topology::primitives;
use knotwork::topology::sew;
use knotwork::topology::{FaceId, Model, SolidId};
use proptest::prelude::*;
use std::f64::consts::PI;

fn model() -> Model {
    Model::new(Tolerance::new(1e-7).unwrap())
}

fn mesh_solid(m: &Model, s: SolidId, tol: f64) -> (Mesh, MeshReport) {
    let mesh = tessellate::mesh_solid(m, s, &MeshOptions::new(tol, 0.5).unwrap()).unwrap();
    let r = mesh.report(m).unwrap();
    (mesh, r)
}

type Build = fn(&mut Model) -> knotwork::Result<SolidId>;

/// The closed solids with their exact area and volume.
fn solids() -> Vec<(&'static str, Build, f64, f64)> {
    vec![
        (
            "sphere",
            |m| primitives::add_sphere(m, Frame::WORLD, 10.0),
            400.0 * PI,
            4000.0 * PI / 3.0,
        ),
        (
            "torus",
            |m| primitives::add_torus(m, Frame::WORLD, 10.0, 3.0),
            120.0 * PI * PI,
            180.0 * PI * PI,
        ),
        (
            "cylinder",
            |m| primitives::add_cylinder(m, Frame::WORLD, 5.0, 20.0),
            250.0 * PI,
            500.0 * PI,
        ),
        (
            "box",
            |m| primitives::add_box(m, DVec3::ZERO, DVec3::new(10.0, 20.0, 30.0)),
            2200.0,
            6000.0,
        ),
    ]
}

#[test]
fn closed_solids_mesh_watertight_within_tolerance_and_converge() {
    for (name, build, area, volume) in solids() {
        let mut m = model();
        let s = build(&mut m).unwrap();
        let mut last = (f64::INFINITY, f64::INFINITY);
        for tol in [0.1, 0.01, 0.001] {
            let (_, r) = mesh_solid(&m, s, tol);
            assert_eq!(
                (r.edges_used_once, r.edges_used_more),
                (0, 0),
                "{name} at {tol}: {r:?}"
            );
            assert!(r.max_deviation <= tol, "{name} at {tol}: {r:?}");
            let (ea, ev) = ((r.area - area).abs(), (r.volume - volume).abs());
            // an inscribed mesh within tol of the surface is off by O(tol) per unit area
            assert!(ea <= 2.0 * tol * area, "{name} area at {tol}: {ea}");
            assert!(ev <= 2.0 * tol * area, "{name} volume at {tol}: {ev}");
            // and the error shrinks with the tolerance (the box is exact throughout)
            if name != "box" {
                assert!(
                    ea < last.0 && ev < last.1,
                    "{name} at {tol}: {ea} {ev} after {last:?}"
                );
            } else {
                assert_eq!((r.triangles, r.vertices), (12, 8));
                assert!(ea < 1e-9 && ev < 1e-9);
            }
            last = (ea, ev);
        }
    }
}

#[test]
fn shared_vertices_are_shared_indices() {
    // every position of a closed mesh is used by a triangle, and no two positions used
    // by triangles coincide: faces meet on common indices, nothing was welded
    let mut m = model();
    let s = primitives::add_cylinder(&mut m, Frame::WORLD, 5.0, 20.0).unwrap();
    let (mesh, r) = mesh_solid(&m, s, 0.01);
    let mut used: Vec<u32> = mesh.triangles().flatten().collect();
    used.sort_unstable();
    used.dedup();
    assert_eq!(used.len(), r.vertices);
    let mut keys: Vec<[u64; 3]> = used
        .iter()
        .map(|&i| mesh.positions[i as usize].to_array().map(f64::to_bits))
        .collect();
    keys.sort_unstable();
    let n = keys.len();
    keys.dedup();
    assert_eq!(keys.len(), n, "two mesh vertices at the same position");
}

#[test]
fn output_is_the_same_for_any_thread_count() {
    let mut m = model();
    let solids: Vec<SolidId> = vec![
        primitives::add_torus(&mut m, Frame::WORLD, 10.0, 3.0).unwrap(),
        primitives::add_cylinder(&mut m, Frame::WORLD, 5.0, 20.0).unwrap(),
        primitives::add_box(&mut m, DVec3::ZERO, DVec3::ONE).unwrap(),
    ];
    let o = MeshOptions::new(0.01, 0.5).unwrap();
    let mut faces = Vec::new();
    for s in solids {
        for &sh in &m.solid(s).unwrap().shells {
            faces.extend(m.shell(sh).unwrap().faces.iter().copied());
        }
    }
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| tessellate::mesh_faces(&m, &faces, &o).unwrap())
    };
    let one = run(1);
    assert_eq!(one, run(2));
    assert_eq!(one, run(3));
}

/// The `mesh_trimmed` face: a bumpy bicubic sheet over the unit square with three holes.
fn trimmed_face(m: &mut Model, holes: &[(f64, f64, f64)]) -> FaceId {
    let s = knotwork_tests::bumpy_sheet();
    let outer = knotwork_tests::rectangle_loop(DVec2::ZERO, DVec2::ONE);
    let mut loops = vec![outer];
    for &(x, y, r) in holes {
        loops.push(vec![circle_uv(DVec2::new(x, y), r, true).unwrap()]);
    }
    faces::add_trimmed_face(m, SurfaceGeom::Nurbs(s), &loops).unwrap()
}

#[test]
fn trimmed_face_keeps_its_holes_and_converges_to_its_area() {
    let holes = [(0.3, 0.3, 0.12), (0.7, 0.35, 0.10), (0.5, 0.72, 0.15)];
    let mut m = model();
    let f = trimmed_face(&mut m, &holes);
    let exact = mass::face_area(&m, f).unwrap();
    let mut last = f64::INFINITY;
    for tol in [0.03, 0.01, 0.003, 0.001] {
        let mesh = tessellate::mesh_faces(&m, &[f], &MeshOptions::new(tol, 0.5).unwrap()).unwrap();
        let r = mesh.report(&m).unwrap();
        assert!(r.max_deviation <= tol, "{tol}: {r:?}");
        assert_eq!(r.edges_used_more, 0);
        // one disc with three holes: V - E + F = 1 - 3
        let e = (3 * r.triangles + r.edges_used_once) / 2;
        assert_eq!(r.vertices as i64 - e as i64 + r.triangles as i64, -2);
        let err = (r.area - exact).abs();
        assert!(err < last, "{tol}: area error {err} after {last}");
        assert!(err <= 0.05 * tol * exact, "{tol}: area error {err}");
        last = err;
        // no triangle has its centroid in a hole
        let fm = &mesh.groups[0];
        for t in &fm.triangles {
            let g = (fm.uv[t[0] as usize] + fm.uv[t[1] as usize] + fm.uv[t[2] as usize]) / 3.0;
            for &(x, y, rad) in &holes {
                assert!(
                    (g - DVec2::new(x, y)).length() > rad * 0.9,
                    "centroid {g} in a hole"
                );
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// Random holes in the sheet: the mesh is always manifold with the topology of a disc
    /// with holes, it stays within the tolerance, and its area error is bounded by a
    /// multiple of the tolerance (so it goes to zero with it; errors of opposite sign
    /// can cancel, so it need not shrink at every step).
    #[test]
    fn random_trim_loops_mesh_and_converge(
        holes in prop::collection::vec((0.15f64..0.85, 0.15f64..0.85, 0.02f64..0.1), 0..4)
    ) {
        // keep holes apart from each other
        let mut kept: Vec<(f64, f64, f64)> = Vec::new();
        for h in holes {
            if kept.iter().all(|k| ((h.0 - k.0).powi(2) + (h.1 - k.1).powi(2)).sqrt() > h.2 + k.2 + 0.02) {
                kept.push(h);
            }
        }
        let mut m = model();
        let f = trimmed_face(&mut m, &kept);
        let exact = mass::face_area(&m, f).unwrap();
        for tol in [0.02, 0.005, 0.00125] {
            let mesh = tessellate::mesh_faces(&m, &[f], &MeshOptions::new(tol, 0.5).unwrap()).unwrap();
            let r = mesh.report(&m).unwrap();
            prop_assert!(r.max_deviation <= tol, "{:?}", r);
            prop_assert_eq!(r.edges_used_more, 0);
            // a disc of triangles with h holes: V - E + F = 1 - h over the used vertices
            let e = (3 * r.triangles + r.edges_used_once) / 2;
            let euler = r.vertices as i64 - e as i64 + r.triangles as i64;
            prop_assert_eq!(euler, 1 - kept.len() as i64);
            let err = (r.area - exact).abs();
            prop_assert!(err <= 0.1 * tol * exact, "{}: area error {}", tol, err);
        }
    }
}

#[test]
fn teapot_patches_sew_into_one_shell_and_mesh_without_cracks() {
    let text = include_str!("../../data/teapot.bpt");
    let patches = knotwork_io::bpt::read_bpt("teapot.bpt", text).unwrap();
    assert_eq!(patches.len(), 32);
    let mut m = Model::new(Tolerance::new(1e-6).unwrap());
    let faces: Vec<FaceId> = patches
        .into_iter()
        .map(|p| faces::add_face_on_natural_boundary(&mut m, SurfaceGeom::Nurbs(p)).unwrap())
        .collect();
    let sewn = sew::sew(&mut m, &faces, 1e-6).unwrap();
    assert!(sewn.merged_edges > 40, "{sewn:?}");
    let mesh =
        tessellate::mesh_shell(&m, sewn.shell, &MeshOptions::new(0.001, 0.5).unwrap()).unwrap();
    let r = mesh.report(&m).unwrap();
    assert_eq!(r.edges_used_more, 0);
    assert!(r.max_deviation <= 0.001, "{r:?}");
    // every mesh edge used once lies on a free B-rep edge (its midpoint is on one): the
    // sewn patch boundaries have no cracks
    let mut keys: Vec<(u32, u32)> = Vec::new();
    for t in mesh.triangles() {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            keys.push((a.min(b), a.max(b)));
        }
    }
    keys.sort_unstable();
    let mut once = Vec::new();
    let mut i = 0;
    while i < keys.len() {
        let mut j = i + 1;
        while j < keys.len() && keys[j] == keys[i] {
            j += 1;
        }
        if j - i == 1 {
            once.push(keys[i]);
        }
        i = j;
    }
    assert_eq!(once.len(), r.edges_used_once);
    let free_curves: Vec<_> = sewn
        .free_edges
        .iter()
        .map(|&e| {
            let edge = m.edge(e).unwrap().clone();
            (m.curve(edge.curve).unwrap().clone(), edge.range)
        })
        .collect();
    for (a, b) in once {
        let mid = 0.5 * (mesh.positions[a as usize] + mesh.positions[b as usize]);
        let near = free_curves.iter().any(|(c, (t0, t1))| {
            (0..=400).any(|k| {
                let t = t0 + (t1 - t0) * k as f64 / 400.0;
                (c.point(t).unwrap() - mid).length() < 0.05
            })
        });
        assert!(
            near,
            "open mesh edge at {mid} is not on a free edge: a crack"
        );
    }
}

#[test]
fn bad_options_are_typed_errors() {
    for (t, a) in [
        (0.0, 0.5),
        (-1.0, 0.5),
        (f64::NAN, 0.5),
        (f64::INFINITY, 0.5),
        (0.01, 0.0),
        (0.01, -0.1),
        (0.01, 4.0),
        (0.01, f64::NAN),
    ] {
        assert!(MeshOptions::new(t, a).is_err(), "{t} {a}");
    }
}

#[test]
fn points_classify_against_solids() {
    use knotwork::tessellate::{PointClass, SolidClassifier};
    let mut m = model();
    let f = Frame::new(
        DVec3::new(1.0, -2.0, 3.0),
        DVec3::new(0.2, 0.1, 1.0),
        DVec3::X,
    )
    .unwrap();
    let sphere = primitives::add_sphere(&mut m, f, 10.0).unwrap();
    let torus = primitives::add_torus(&mut m, f, 10.0, 3.0).unwrap();
    let o = f.origin();
    let c = SolidClassifier::new(&m, sphere).unwrap();
    let dir = DVec3::new(0.3, -0.5, 0.8).normalize();
    for (r, want) in [
        (0.0, PointClass::Inside),
        (9.0, PointClass::Inside),
        (10.0 - 1e-5, PointClass::Inside),
        (10.0, PointClass::OnBoundary),
        (10.0 + 1e-5, PointClass::Outside),
        (11.0, PointClass::Outside),
        (100.0, PointClass::Outside),
    ] {
        assert_eq!(c.classify(o + dir * r).unwrap(), want, "sphere at {r}");
    }
    let t = SolidClassifier::new(&m, torus).unwrap();
    // the torus's hole, its tube, just inside and outside the tube's surface
    let x = f.x();
    assert_eq!(t.classify(o).unwrap(), PointClass::Outside);
    assert_eq!(t.classify(o + x * 10.0).unwrap(), PointClass::Inside);
    assert_eq!(
        t.classify(o + x * (13.0 - 1e-5)).unwrap(),
        PointClass::Inside
    );
    assert_eq!(
        t.classify(o + x * (13.0 + 1e-5)).unwrap(),
        PointClass::Outside
    );
    assert_eq!(
        t.classify(o + x * (7.0 + 1e-5)).unwrap(),
        PointClass::Inside
    );
    assert_eq!(
        t.classify(o + x * (7.0 - 1e-5)).unwrap(),
        PointClass::Outside
    );
    assert!(t.classify(DVec3::NAN).is_err());
}

#[test]
fn points_in_the_holes_of_the_bracket_are_outside() {
    use knotwork::tessellate::{PointClass, SolidClassifier};
    let (m, _) = knotwork_io::json::parse_model(
        include_str!("../../../cli/src/defaults/bracket.json"),
        "bracket",
    )
    .unwrap();
    let c = SolidClassifier::new(&m, knotwork::topology::SolidId::from_index(0)).unwrap();
    for (p, want) in [
        (DVec3::new(5.0, 20.0, 5.0), PointClass::Inside),
        (DVec3::new(15.0, 20.0, 5.0), PointClass::Outside), // hole centre
        (
            DVec3::new(15.0 + 6.0 - 1e-4, 20.0, 5.0),
            PointClass::Outside,
        ),
        (DVec3::new(15.0 + 6.0 + 1e-4, 20.0, 5.0), PointClass::Inside),
        (DVec3::new(30.0, 18.0, 5.0), PointClass::Outside),
        (DVec3::new(5.0, 20.0, 10.0 + 1e-4), PointClass::Outside),
        (DVec3::new(5.0, 20.0, 10.0 - 1e-4), PointClass::Inside),
        (DVec3::new(5.0, 20.0, 10.0), PointClass::OnBoundary),
        (DVec3::new(-1.0, 20.0, 5.0), PointClass::Outside),
    ] {
        assert_eq!(c.classify(p).unwrap(), want, "{p}");
    }
}

#[test]
fn meshes_too_fine_to_hold_are_errors_not_aborts() {
    // a sphere the size of the solar system at a micrometre: far beyond any face's budget
    // (its model tolerance fits its size: 1e12 carries about 1e-4 of rounding)
    let mut m = Model::new(Tolerance::new(1e-3).unwrap());
    let s = primitives::add_sphere(&mut m, Frame::WORLD, 1e12).unwrap();
    let e = tessellate::mesh_solid(&m, s, &MeshOptions::new(1e-6, 0.5).unwrap()).unwrap_err();
    assert!(matches!(e, knotwork::Error::TooLarge { .. }), "{e}");
}
