//! Faces that Booleans make and meshers choke on: corners of zero angle (boundary
//! curves tangent at a vertex), loops that touch themselves, holes nearly touching the
//! outer loop, slivers a tolerance wide. Each is meshed within the tolerance, closed
//! where the face is, and within the tessellator's budget.

use knotwork::geometry::{circle, Frame, Plane};
use knotwork::math::{DVec2, DVec3, Tolerance};
use knotwork::nurbs::NurbsCurve2;
use knotwork::tessellate::{MeshOptions, MeshReport};
use knotwork::topology::{
    Coedge, CurveGeom, CurveOnSurface, FaceId, LoopId, Model, Pcurve, SurfaceGeom,
};
use std::f64::consts::PI;

fn model() -> Model {
    Model::new(Tolerance::new(1e-7).unwrap())
}

/// A circle in uv from the point `start` on it, about `center`.
fn circle_from(center: DVec2, start: DVec2, clockwise: bool) -> NurbsCurve2 {
    let z = if clockwise { -DVec3::Z } else { DVec3::Z };
    let x = (start - center).normalize();
    let c = circle(
        &Frame::new(
            DVec3::new(center.x, center.y, 0.0),
            z,
            DVec3::new(x.x, x.y, 0.0),
        )
        .unwrap(),
        (start - center).length(),
    )
    .unwrap();
    NurbsCurve2::new(
        c.degree(),
        c.knots().as_slice().to_vec(),
        c.control_points()
            .iter()
            .map(|p| DVec2::new(p.x, p.y))
            .collect(),
        Some(c.weights()),
    )
    .unwrap()
}

fn segment(a: DVec2, b: DVec2) -> NurbsCurve2 {
    NurbsCurve2::new(1, vec![0.0, 0.0, 1.0, 1.0], vec![a, b], None).unwrap()
}

/// One loop of pcurves on `surface`, each an edge on its image `S(c(t))`, consecutive
/// ones sharing their vertex (pcurves starting at one point share one vertex).
fn add_loop(m: &mut Model, surface: &SurfaceGeom, pcurves: &[NurbsCurve2]) -> LoopId {
    let mut vertices: Vec<knotwork::topology::VertexId> = Vec::new();
    let mut at: Vec<(DVec2, knotwork::topology::VertexId)> = Vec::new();
    for pc in pcurves {
        let uv = pc.point(pc.domain().0).unwrap();
        let v = match at.iter().find(|(p, _)| (*p - uv).length() < 1e-12) {
            Some(&(_, v)) => v,
            None => {
                let v = m.add_vertex(surface.point(uv.x, uv.y).unwrap()).unwrap();
                at.push((uv, v));
                v
            }
        };
        vertices.push(v);
    }
    let mut coedges = Vec::new();
    for (k, pc) in pcurves.iter().enumerate() {
        let pcurve: Pcurve = pc.clone().into();
        let c = m.add_curve(CurveGeom::OnSurface(Box::new(CurveOnSurface {
            surface: surface.clone(),
            pcurve: pcurve.clone(),
        })));
        let (a, b) = (vertices[k], vertices[(k + 1) % vertices.len()]);
        let e = m.add_edge(c, pc.domain(), a, b).unwrap();
        coedges.push(Coedge {
            edge: e,
            reversed: false,
            pcurve,
        });
    }
    m.add_loop(coedges).unwrap()
}

fn face(m: &mut Model, surface: SurfaceGeom, loops: &[Vec<NurbsCurve2>]) -> FaceId {
    let ls: Vec<LoopId> = loops.iter().map(|l| add_loop(m, &surface, l)).collect();
    let s = m.add_surface(surface);
    m.add_face(s, ls[0], ls[1..].to_vec(), false).unwrap()
}

/// Meshes `f` at each tolerance: within it, manifold, of Euler characteristic `euler`,
/// the area within a share of the tolerance of the exact one; and the reports.
fn mesh_within(m: &Model, f: FaceId, tolerances: &[f64], euler: i64) -> Vec<MeshReport> {
    let exact = m.face_area(f).unwrap();
    let mut out = Vec::new();
    for &tol in tolerances {
        let mesh = m
            .tessellate(&[f], &MeshOptions::new(tol, 0.5).unwrap())
            .unwrap_or_else(|e| panic!("{tol}: {e}"));
        let r = mesh.report(m).unwrap();
        assert!(r.max_deviation <= tol, "{tol}: {r:?}");
        assert_eq!(r.edges_used_more, 0, "{tol}: {r:?}");
        let e = (3 * r.triangles + r.edges_used_once) / 2;
        let chi = r.vertices as i64 - e as i64 + r.triangles as i64;
        assert_eq!(chi, euler, "{tol}: {r:?}");
        let err = (r.area - exact).abs();
        assert!(
            err <= 0.5 * tol * exact.sqrt() * 8.0,
            "{tol}: area {} vs {exact}",
            r.area
        );
        out.push(r);
    }
    out
}

fn plane() -> SurfaceGeom {
    SurfaceGeom::Plane(Plane {
        frame: Frame::WORLD,
    })
}

#[test]
fn a_face_between_two_circles_tangent_at_a_vertex_meshes_within_the_tolerance() {
    // circles of radius 2 and 1 tangent at the origin, the region between them bounded
    // by one loop through the tangent point twice: two corners of zero angle
    let mut m = model();
    let outer = circle_from(DVec2::new(0.0, 2.0), DVec2::ZERO, false);
    let inner = circle_from(DVec2::new(0.0, 1.0), DVec2::ZERO, true);
    let f = face(&mut m, plane(), &[vec![outer, inner]]);
    assert!((m.face_area(f).unwrap() - 3.0 * PI).abs() < 1e-9);
    // an open disc whose boundary touches itself at one vertex: V - E + F = 1 - 2 + 1
    mesh_within(&m, f, &[0.1, 0.01, 0.001, 1e-4], 0);
}

#[test]
fn tangent_circles_on_a_curved_sheet_mesh_within_the_tolerance() {
    // the same pinched loop in the uv square of a bumpy bicubic sheet, where refinement
    // runs into both zero-angle corners
    let mut m = model();
    let s = SurfaceGeom::Nurbs(knotwork_tests::bumpy_sheet());
    let p = DVec2::new(0.5, 0.1);
    let outer = circle_from(DVec2::new(0.5, 0.5), p, false);
    let inner = circle_from(DVec2::new(0.5, 0.3), p, true);
    let f = face(&mut m, s, &[vec![outer, inner]]);
    mesh_within(&m, f, &[0.01, 0.001], 0);
}

#[test]
fn a_hole_a_hair_from_the_outer_loop_meshes_within_the_tolerance() {
    // a round hole whose rim passes 1e-6 from the square's side: chords of the two cross
    // in uv until they are split down to where the curves are apart
    let mut m = model();
    let s = SurfaceGeom::Nurbs(knotwork_tests::bumpy_sheet());
    let outer = knotwork_tests::rectangle_loop(DVec2::ZERO, DVec2::ONE);
    let r = 0.3;
    let hole = circle_from(
        DVec2::new(0.5, r + 1e-6),
        DVec2::new(0.5 + r, r + 1e-6),
        true,
    );
    let f = face(&mut m, s, &[outer, vec![hole]]);
    mesh_within(&m, f, &[0.01, 0.001], 0);
}

#[test]
fn a_sliver_one_tolerance_wide_meshes_within_it() {
    // a strip 1e-3 wide and 2 long round a cylinder of radius 1, meshed at 1e-3
    let mut m = model();
    let s = SurfaceGeom::Cylinder(knotwork::geometry::Cylinder::new(Frame::WORLD, 1.0).unwrap());
    let (w, l) = (1e-3, 2.0);
    let c = [
        DVec2::new(0.0, 0.0),
        DVec2::new(l, 0.0),
        DVec2::new(l, w),
        DVec2::new(0.0, w),
    ];
    let sides: Vec<NurbsCurve2> = (0..4).map(|k| segment(c[k], c[(k + 1) % 4])).collect();
    let f = face(&mut m, s, &[sides]);
    assert!((m.face_area(f).unwrap() - l * w).abs() < 1e-12);
    mesh_within(&m, f, &[1e-3, 1e-4], 1);
}

/// OCCT's Boolean results (`tests/reference/step_parts.py`), with their closed forms where
/// there are: read, then meshed closed and within the tolerance at each tolerance, the
/// mesh volume within a share of the tolerance times the area of the exact one.
#[test]
fn occt_boolean_results_mesh_closed_within_the_tolerance() {
    let cases: [(&str, Option<(f64, f64)>); 4] = [
        // Viviani's window: area 8 pi, volume 16 (3 pi - 4) / 9
        ("viviani", Some((8.0 * PI, 16.0 * (3.0 * PI - 4.0) / 9.0))),
        // Steinmetz's bicylinder: area 16 r^2, volume 16 r^3 / 3
        ("crossing_cylinders", Some((16.0, 16.0 / 3.0))),
        // two cylinders of length 4 less their common part: 20 pi - 16, 8 pi - 16 / 3
        (
            "crossing_cylinders_union",
            Some((20.0 * PI - 16.0, 8.0 * PI - 16.0 / 3.0)),
        ),
        ("sphere_box_cut", None),
    ];
    for (name, exact) in cases {
        let path = format!(
            "{}/reference/fixtures/step/{name}.step",
            env!("CARGO_MANIFEST_DIR")
        );
        let text = std::fs::read_to_string(path).unwrap();
        let r = knotwork_io::step::read::read_step(name, text).unwrap();
        let m = &r.model;
        let faces: Vec<FaceId> = (0..m.counts().2).map(FaceId::from_index).collect();
        let area: f64 = faces.iter().map(|&f| m.face_area(f).unwrap()).sum();
        let volume: f64 = r
            .solids
            .iter()
            .flat_map(|&s| m.solid(s).unwrap().shells.clone())
            .map(|sh| m.shell_volume(sh).unwrap())
            .sum();
        if let Some((a, v)) = exact {
            assert!((area - a).abs() <= 1e-6 * a, "{name}: area {area} vs {a}");
            assert!(
                (volume - v).abs() <= 1e-6 * v,
                "{name}: volume {volume} vs {v}"
            );
        }
        for tol in [0.01, 0.001] {
            let mesh = m
                .tessellate(&faces, &MeshOptions::new(tol, 0.5).unwrap())
                .unwrap_or_else(|e| panic!("{name} at {tol}: {e}"));
            let rep = mesh.report(m).unwrap();
            assert!(rep.max_deviation <= tol, "{name} at {tol}: {rep:?}");
            assert_eq!(
                (rep.edges_used_once, rep.edges_used_more),
                (0, 0),
                "{name} at {tol}"
            );
            assert!(
                (rep.volume - volume).abs() <= tol * area,
                "{name} at {tol}: mesh volume {} vs {volume}",
                rep.volume
            );
            for f in &mesh.faces {
                assert!(f.work.passes <= 48 && f.work.inserted <= f.work.budget);
                assert_eq!(f.work.unmet, 0);
            }
        }
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(16))]

    /// A round hole tangent to, or a hair's width from, a round outer loop somewhere on
    /// the bumpy sheet: the tessellator returns within its budget (passes and points
    /// counted, not timed) and either meets the tolerance, closed round its two loops,
    /// or says which face it could not mesh and why.
    #[test]
    fn nearly_tangent_loops_mesh_or_say_why_within_the_budget(
        angle in 0.0f64..std::f64::consts::TAU,
        r_outer in 0.25f64..0.45,
        share in 0.2f64..0.8,
        gap_exp in -9.0f64..-1.5,
        tangent in proptest::bool::ANY,
    ) {
        let mut m = model();
        let s = SurfaceGeom::Nurbs(knotwork_tests::bumpy_sheet());
        let c = DVec2::splat(0.5);
        let dir = DVec2::new(angle.cos(), angle.sin());
        let touch = c + dir * r_outer;
        let r_inner = share * r_outer;
        let gap = if tangent { 0.0 } else { 10f64.powf(gap_exp) };
        let inner_c = c + dir * (r_outer - r_inner - gap);
        let outer = circle_from(c, touch, false);
        let f = if tangent {
            let inner = circle_from(inner_c, touch, true);
            face(&mut m, s, &[vec![outer, inner]])
        } else {
            let inner = circle_from(inner_c, inner_c + dir * r_inner, true);
            face(&mut m, s, &[vec![outer], vec![inner]])
        };
        for tol in [0.01, 0.002] {
            match m.tessellate(&[f], &MeshOptions::new(tol, 0.5).unwrap()) {
                Ok(mesh) => {
                    let r = mesh.report(&m).unwrap();
                    proptest::prop_assert!(r.max_deviation <= tol, "{:?}", r);
                    proptest::prop_assert_eq!(r.edges_used_more, 0);
                    let e = (3 * r.triangles + r.edges_used_once) / 2;
                    proptest::prop_assert_eq!(r.vertices as i64 - e as i64 + r.triangles as i64, 0);
                    let w = mesh.faces[0].work;
                    proptest::prop_assert!(w.passes <= 48 && w.inserted <= w.budget, "{:?}", w);
                }
                Err(knotwork::Error::Tessellation { face, why }) => {
                    proptest::prop_assert_eq!(face, f.index());
                    proptest::prop_assert!(!tangent && gap < tol, "gap {}: {}", gap, why);
                }
                Err(e) => proptest::prop_assert!(false, "{}", e),
            }
        }
    }
}
