//! The B-rep arena: faces on natural boundaries, trimmed faces with holes, trim loop
//! validation with typed errors, point-in-face classification.

use knotwork::construct::bilinear;
use knotwork::geometry::{circle, AnalyticSurface, CurveGeom, Frame, SurfaceGeom};
use knotwork::math::{DVec2, DVec3, Tolerance};
use knotwork::nurbs::{NurbsCurve2, NurbsCurve3};
use knotwork::tessellate;
use knotwork::topology::check;
use knotwork::topology::faces;
use knotwork::topology::mass;
use knotwork::topology::primitives;
use knotwork::topology::sweeps;
use knotwork::topology::*;
use knotwork::{Error, TrimError};
use std::f64::consts::PI;

fn model() -> Model {
    Model::new(Tolerance::new(1e-7).unwrap())
}

/// A 2D curve as the 3D curve it is on the plane z = 0 (same parametrization).
fn lift(c: &NurbsCurve2) -> NurbsCurve3 {
    let pts: Vec<DVec3> = c
        .control_points()
        .iter()
        .map(|p| DVec3::new(p.x, p.y, 0.0))
        .collect();
    NurbsCurve3::new(
        c.degree(),
        c.knots().as_slice().to_vec(),
        pts,
        Some(c.weights()),
    )
    .unwrap()
}

fn segment(a: DVec2, b: DVec2) -> NurbsCurve2 {
    NurbsCurve2::new(1, vec![0.0, 0.0, 1.0, 1.0], vec![a, b], None).unwrap()
}

/// A circle in the uv plane, counter-clockwise, or clockwise when `cw`.
fn circle2(c: DVec2, r: f64, cw: bool) -> NurbsCurve2 {
    let z = if cw { -DVec3::Z } else { DVec3::Z };
    let c3 = circle(
        &Frame::new(DVec3::new(c.x, c.y, 0.0), z, DVec3::X).unwrap(),
        r,
    )
    .unwrap();
    NurbsCurve2::new(
        2,
        c3.knots().as_slice().to_vec(),
        c3.control_points()
            .iter()
            .map(|p| DVec2::new(p.x, p.y))
            .collect(),
        Some(c3.weights()),
    )
    .unwrap()
}

/// Adds a loop of pcurves on the plane z = 0 (u, v, 0), each its own edge.
fn add_loop(m: &mut Model, pcurves: &[NurbsCurve2]) -> LoopId {
    let mut coedges = Vec::new();
    for pc in pcurves {
        let (a, b) = pc.domain();
        let va = m.add_vertex(lift(pc).point(a).unwrap()).unwrap();
        let vb = m.add_vertex(lift(pc).point(b).unwrap()).unwrap();
        let cid = m.add_curve(CurveGeom::Nurbs(lift(pc)));
        let e = m.add_edge(cid, (a, b), va, vb).unwrap();
        coedges.push(Coedge {
            edge: e,
            reversed: false,
            pcurve: pc.clone().into(),
        });
    }
    m.add_loop(coedges).unwrap()
}

fn plane_surface(m: &mut Model) -> SurfaceId {
    // S(u, v) = (u, v, 0) on [0, 10]^2 as a bilinear NURBS
    let s = bilinear(
        DVec3::ZERO,
        DVec3::new(10.0, 0.0, 0.0),
        DVec3::new(0.0, 10.0, 0.0),
        DVec3::new(10.0, 10.0, 0.0),
    )
    .unwrap();
    let s = s
        .reparametrized(knotwork::Direction::U, 0.0, 10.0)
        .unwrap()
        .reparametrized(knotwork::Direction::V, 0.0, 10.0)
        .unwrap();
    m.add_surface(SurfaceGeom::Nurbs(s))
}

fn square(lo: f64, hi: f64, ccw: bool) -> Vec<NurbsCurve2> {
    let mut c = [
        DVec2::new(lo, lo),
        DVec2::new(hi, lo),
        DVec2::new(hi, hi),
        DVec2::new(lo, hi),
    ];
    if !ccw {
        c.reverse();
    }
    (0..4).map(|k| segment(c[k], c[(k + 1) % 4])).collect()
}

#[test]
fn natural_boundary_faces() {
    let mut m = model();
    let s = bilinear(DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::new(1.0, 1.0, 0.5)).unwrap();
    let f = faces::add_face_on_natural_boundary(&mut m, SurfaceGeom::Nurbs(s)).unwrap();
    let c = m.counts();
    assert_eq!(
        (c.vertices, c.edges, c.faces, c.shells, c.solids),
        (4, 4, 1, 0, 0)
    );
    // the natural-boundary face has the surface's area
    let s2 = bilinear(DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::new(1.0, 1.0, 0.5)).unwrap();
    let whole = s2.area().unwrap();
    let fa = mass::face_area(&m, f).unwrap();
    assert!((fa - whole).abs() <= 1e-12 * whole, "{fa} vs {whole}");
    assert_eq!(
        m.classify_uv(f, DVec2::new(0.5, 0.5)).unwrap(),
        Classification::Inside
    );
    assert_eq!(
        m.classify_uv(f, DVec2::new(1.5, 0.5)).unwrap(),
        Classification::Outside
    );
    let sh = m.add_shell(vec![f]).unwrap();
    assert!(m.add_solid(vec![sh]).is_ok());
    // an id from another model is reported, not followed
    assert!(matches!(
        model().face(f),
        Err(Error::UnknownId {
            what: "face",
            index: 0
        })
    ));
}

#[test]
fn plate_with_holes() {
    let mut m = model();
    let s = plane_surface(&mut m);
    let outer = add_loop(&mut m, &square(0.0, 10.0, true));
    let h1 = add_loop(&mut m, &[circle2(DVec2::new(3.0, 3.0), 1.2, true)]);
    let h2 = add_loop(&mut m, &[circle2(DVec2::new(7.0, 3.5), 1.0, true)]);
    let f = m.add_face(s, outer, vec![h1, h2], false).unwrap();
    // area by quadrature over the trimmed domain: the square minus the two discs
    let exact = 100.0 - std::f64::consts::PI * (1.2f64 * 1.2 + 1.0);
    let area = mass::face_area(&m, f).unwrap();
    assert!((area - exact).abs() <= 1e-9 * exact, "{area} vs {exact}");
    for (p, want) in [
        ((5.0, 8.0), Classification::Inside),
        ((3.0, 3.0), Classification::Outside),
        ((7.0, 3.5), Classification::Outside),
        ((3.0, 4.3), Classification::Inside),
        ((11.0, 5.0), Classification::Outside),
    ] {
        assert_eq!(
            m.classify_uv(f, DVec2::new(p.0, p.1)).unwrap(),
            want,
            "{p:?}"
        );
    }
}

#[test]
fn bad_trim_loops_get_typed_errors() {
    let trim = |e: Error| match e {
        Error::Trim(t) => t,
        other => panic!("not a trim error: {other}"),
    };
    // outer loop clockwise
    let mut m = model();
    let s = plane_surface(&mut m);
    let cw = add_loop(&mut m, &square(0.0, 10.0, false));
    let e = trim(m.add_face(s, cw, vec![], false).unwrap_err());
    assert!(
        matches!(
            e,
            TrimError::WrongOrientation {
                loop_index: 0,
                expected: "counter-clockwise",
                ..
            }
        ),
        "{e}"
    );
    // a hole counter-clockwise
    let outer = add_loop(&mut m, &square(0.0, 10.0, true));
    let ccw_hole = add_loop(&mut m, &[circle2(DVec2::new(5.0, 5.0), 1.0, false)]);
    let e = trim(m.add_face(s, outer, vec![ccw_hole], false).unwrap_err());
    assert!(
        matches!(
            e,
            TrimError::WrongOrientation {
                loop_index: 1,
                expected: "clockwise",
                ..
            }
        ),
        "{e}"
    );
    // not closed: a gap between the last and first segment
    let mut open = square(0.0, 10.0, true);
    open[3] = segment(DVec2::new(0.0, 10.0), DVec2::new(0.0, 0.5));
    let l = add_loop(&mut m, &open);
    let e = trim(m.add_face(s, l, vec![], false).unwrap_err());
    assert!(
        matches!(
            e,
            TrimError::LoopNotClosed {
                loop_index: 0,
                coedge: 3,
                ..
            }
        ),
        "{e}"
    );
    // self-intersecting: a bow tie with positive net area
    let bow = [
        DVec2::new(0.0, 0.0),
        DVec2::new(10.0, 0.0),
        DVec2::new(0.0, 6.0),
        DVec2::new(0.0, 10.0),
        DVec2::new(4.0, 3.0),
    ];
    let pcs: Vec<_> = (0..bow.len())
        .map(|k| segment(bow[k], bow[(k + 1) % bow.len()]))
        .collect();
    let l = add_loop(&mut m, &pcs);
    let e = trim(m.add_face(s, l, vec![], false).unwrap_err());
    assert!(
        matches!(e, TrimError::SelfIntersecting { loop_index: 0, .. }),
        "{e}"
    );
    // a hole outside, and a hole crossing the outer loop
    let outer = add_loop(&mut m, &square(0.0, 5.0, true));
    let far = add_loop(&mut m, &[circle2(DVec2::new(8.0, 8.0), 1.0, true)]);
    let e = trim(m.add_face(s, outer, vec![far], false).unwrap_err());
    assert!(matches!(e, TrimError::HoleOutside { loop_index: 1 }), "{e}");
    let crossing = add_loop(&mut m, &[circle2(DVec2::new(5.0, 2.5), 1.0, true)]);
    let e = trim(m.add_face(s, outer, vec![crossing], false).unwrap_err());
    assert!(matches!(e, TrimError::HoleOutside { loop_index: 1 }), "{e}");
    // overlapping holes, and one inside another
    let outer = add_loop(&mut m, &square(0.0, 10.0, true));
    let a = add_loop(&mut m, &[circle2(DVec2::new(4.0, 5.0), 1.5, true)]);
    let b = add_loop(&mut m, &[circle2(DVec2::new(5.5, 5.0), 1.5, true)]);
    let e = trim(m.add_face(s, outer, vec![a, b], false).unwrap_err());
    assert!(
        matches!(
            e,
            TrimError::HolesOverlap {
                first: 1,
                second: 2
            }
        ),
        "{e}"
    );
    let inner = add_loop(&mut m, &[circle2(DVec2::new(4.0, 5.0), 0.5, true)]);
    let e = trim(m.add_face(s, outer, vec![a, inner], false).unwrap_err());
    assert!(matches!(e, TrimError::HolesOverlap { .. }), "{e}");
}

/// A round hole of radius 1 about (5, 5) in the plane z = 0 whose 3D edge is its pcurve
/// lifted `lift_by` off the plane: its edge and loop.
fn lifted_hole(m: &mut Model, lift_by: f64) -> (EdgeId, LoopId) {
    let pc = circle2(DVec2::new(5.0, 5.0), 1.0, true);
    let off = lift(&pc)
        .map_points(|p| p + DVec3::new(0.0, 0.0, lift_by))
        .unwrap();
    let (a, b) = pc.domain();
    let va = m.add_vertex(off.point(a).unwrap()).unwrap();
    let cid = m.add_curve(CurveGeom::Nurbs(off));
    let e = m.add_edge(cid, (a, b), va, va).unwrap();
    let l = m
        .add_loop(vec![Coedge {
            edge: e,
            reversed: false,
            pcurve: pc.into(),
        }])
        .unwrap();
    (e, l)
}

#[test]
fn pcurves_must_follow_their_edges() {
    let mut m = model();
    let s = plane_surface(&mut m);
    // the 3D edge is the circle lifted by 0.01 off the plane: the pcurve disagrees
    let (_, hole) = lifted_hole(&mut m, 0.01);
    let outer = add_loop(&mut m, &square(0.0, 10.0, true));
    match m.add_face(s, outer, vec![hole], false).unwrap_err() {
        Error::Trim(TrimError::PcurveMismatch {
            loop_index: 1,
            distance,
            ..
        }) => {
            assert!((distance - 0.01).abs() < 1e-12)
        }
        other => panic!("{other}"),
    }
    // an edge whose curve misses its vertex
    let v = m.add_vertex(DVec3::new(100.0, 0.0, 0.0)).unwrap();
    let c = m.add_curve(CurveGeom::Nurbs(lift(&segment(DVec2::ZERO, DVec2::X))));
    assert!(m.add_edge(c, (0.0, 1.0), v, v).is_err());
}

#[test]
fn trimmed_area_on_a_curved_surface() {
    // a sphere patch (exact NURBS) trimmed by a disc of its parameter plane
    let n = knotwork::geometry::Sphere::new(Frame::WORLD, 2.0)
        .unwrap()
        .to_nurbs((0.0, 1.5), (-0.7, 0.7))
        .unwrap();
    let ((u0, u1), (v0, v1)) = n.domain();
    let c = DVec2::new(0.5 * (u0 + u1), 0.5 * (v0 + v1));
    let r = 0.3 * (u1 - u0).min(v1 - v0);
    let pc = circle2(c, r, false);
    let (a, b) = pc.domain();
    // the 3D edge: the surface along the pcurve, interpolated at the pcurve's parameters
    let ts: Vec<f64> = (0..=200).map(|k| a + (b - a) * k as f64 / 200.0).collect();
    let pts: Vec<DVec3> = ts
        .iter()
        .map(|&t| {
            let q = pc.point(t).unwrap();
            n.point(q.x, q.y).unwrap()
        })
        .collect();
    let kv = knotwork::nurbs::averaged_knots(&ts, 3).unwrap();
    let ctrl = knotwork::nurbs::interpolate_points(&pts, &ts, &kv).unwrap();
    let edge3 = NurbsCurve3::new(3, kv.as_slice().to_vec(), ctrl, None).unwrap();
    let mut m = Model::new(Tolerance::new(1e-6).unwrap());
    let sid = m.add_surface(SurfaceGeom::Nurbs(n.clone()));
    let v = m.add_vertex(edge3.point(a).unwrap()).unwrap();
    let cid = m.add_curve(CurveGeom::Nurbs(edge3));
    let e = m.add_edge(cid, (a, b), v, v).unwrap();
    let l = m
        .add_loop(vec![Coedge {
            edge: e,
            reversed: false,
            pcurve: pc.into(),
        }])
        .unwrap();
    let f = m.add_face(sid, l, vec![], false).unwrap();
    // independent reference: polar Gauss quadrature over the disc in uv
    let (x, w) = knotwork::math::gauss_legendre(40);
    let mut exact = 0.0;
    for (xt, wt) in x.iter().zip(&w) {
        let th = std::f64::consts::PI * (1.0 + xt);
        for (xr, wr) in x.iter().zip(&w) {
            let rho = 0.5 * r * (1.0 + xr);
            let d = n
                .derivatives(c.x + rho * th.cos(), c.y + rho * th.sin(), 1)
                .unwrap();
            exact +=
                std::f64::consts::PI * wt * 0.5 * r * wr * rho * d[1][0].cross(d[0][1]).length();
        }
    }
    let area = mass::face_area(&m, f).unwrap();
    assert!((area - exact).abs() <= 1e-9 * exact, "{area} vs {exact}");
}

#[test]
fn boxes_are_valid_closed_solids() {
    let mut m = model();
    let s = primitives::add_box(&mut m, DVec3::ZERO, DVec3::new(10.0, 20.0, 30.0)).unwrap();
    let c = m.counts();
    assert_eq!(
        (c.vertices, c.edges, c.faces, c.shells, c.solids),
        (8, 12, 6, 1, 1)
    );
    let shell = m.solid(s).unwrap().shells[0];
    assert_eq!(check::check_closed_shell(&m, shell).unwrap(), vec![]);
    let vol = mass::shell_volume(&m, shell).unwrap();
    assert!((vol - 6000.0).abs() <= 1e-9 * 6000.0, "{vol}");
    let area = mass::shell_area(&m, shell).unwrap();
    assert!((area - 2200.0).abs() <= 1e-9 * 2200.0, "{area}");
    // off the origin the volume stays (the divergence theorem's terms cancel)
    let s2 = primitives::add_box(
        &mut m,
        DVec3::new(-7.0, 3.0, 100.0),
        DVec3::new(-2.0, 4.0, 102.0),
    )
    .unwrap();
    let sh2 = m.solid(s2).unwrap().shells[0];
    assert!((mass::shell_volume(&m, sh2).unwrap() - 10.0).abs() <= 1e-9 * 10.0);
    // an open shell: five faces of the box
    let faces = m.shell(shell).unwrap().faces.clone();
    let open = m.add_shell(faces[..5].to_vec()).unwrap();
    let problems = check::check_closed_shell(&m, open).unwrap();
    assert_eq!(
        problems
            .iter()
            .filter(|p| matches!(p, ShellProblem::EdgeUseCount { uses: 1, .. }))
            .count(),
        4
    );
    // a face turned inside out: its four edges now run the same way as their neighbours'
    let f5 = m.face(faces[5]).unwrap().clone();
    let flipped = m.add_face(f5.surface, f5.outer, vec![], true).unwrap();
    let mut bad = faces[..5].to_vec();
    bad.push(flipped);
    let bad = m.add_shell(bad).unwrap();
    let problems = check::check_closed_shell(&m, bad).unwrap();
    assert_eq!(
        problems
            .iter()
            .filter(|p| matches!(p, ShellProblem::EdgeSameDirection { .. }))
            .count(),
        4,
        "{problems:?}"
    );
    assert!(problems.iter().all(|p| !p.to_string().is_empty()));
    assert!(primitives::add_box(&mut m, DVec3::ZERO, DVec3::new(1.0, 0.0, 1.0)).is_err());
}

/// A named builder with the area and volume it must have, and its vertex and edge counts.
type Primitive = (
    &'static str,
    Box<dyn Fn(&mut Model) -> knotwork::Result<SolidId>>,
    f64,
    f64,
    (usize, usize),
);

#[test]
fn primitive_solids_have_their_closed_form_areas_and_volumes() {
    use std::f64::consts::PI;
    let f = Frame::new(
        DVec3::new(1.0, -2.0, 3.0),
        DVec3::new(0.2, 0.1, 1.0),
        DVec3::X,
    )
    .unwrap();
    let cases: Vec<Primitive> = vec![
        (
            "cylinder",
            Box::new(move |m: &mut Model| primitives::add_cylinder(m, f, 5.0, 20.0)),
            250.0 * PI,
            500.0 * PI,
            (2, 3),
        ),
        (
            "sphere",
            Box::new(move |m: &mut Model| primitives::add_sphere(m, f, 10.0)),
            400.0 * PI,
            4000.0 * PI / 3.0,
            (2, 3),
        ),
        (
            "torus",
            Box::new(move |m: &mut Model| primitives::add_torus(m, f, 10.0, 3.0)),
            120.0 * PI * PI,
            180.0 * PI * PI,
            (1, 2),
        ),
        (
            // r = 3, h = 4: slant 5, lateral area pi r s, base pi r^2
            "cone",
            Box::new(move |m: &mut Model| primitives::add_cone(m, f, 3.0, 4.0)),
            PI * 3.0 * 5.0 + PI * 9.0,
            PI * 9.0 * 4.0 / 3.0,
            (2, 3),
        ),
    ];
    for (name, build, area, volume, (v, e)) in cases {
        let mut m = model();
        let s = build(&mut m).unwrap();
        let shell = m.solid(s).unwrap().shells[0];
        assert_eq!(
            check::check_closed_shell(&m, shell).unwrap(),
            vec![],
            "{name}"
        );
        assert_eq!(
            (m.counts().vertices, m.counts().edges),
            (v, e),
            "{name}: vertices and edges"
        );
        let a = mass::shell_area(&m, shell).unwrap();
        let vol = mass::shell_volume(&m, shell).unwrap();
        assert!(
            (a - area).abs() <= 1e-9 * area,
            "{name}: area {a} vs {area}"
        );
        assert!(
            (vol - volume).abs() <= 1e-9 * volume,
            "{name}: volume {vol} vs {volume}"
        );
    }
}

#[test]
fn revolved_profiles_make_closed_solids_with_exact_mass() {
    use knotwork::construct::Axis;
    use knotwork::geometry::{circular_arc, line_segment};
    let axis = Axis::new(DVec3::new(1.0, 2.0, 0.0), DVec3::Z).unwrap();
    let o = axis.origin();
    let r = 3.0;
    // a half disc against the axis: the arc from the south pole to the north pole, then
    // down the axis (that segment sweeps nothing; its ends are poles)
    let arc = circular_arc(
        &Frame::new(o, -DVec3::Y, DVec3::X).unwrap(),
        r,
        -PI / 2.0,
        PI,
    )
    .unwrap();
    let half_disc = vec![
        arc.clone(),
        line_segment(o + DVec3::Z * r, o - DVec3::Z * r).unwrap(),
    ];
    // a right triangle against the axis: a cone of radius 2 and height 5
    let tri = vec![
        line_segment(o, o + DVec3::X * 2.0).unwrap(),
        line_segment(o + DVec3::X * 2.0, o + DVec3::Z * 5.0).unwrap(),
        line_segment(o + DVec3::Z * 5.0, o).unwrap(),
    ];
    // a circle of radius 1 about a point 4 from the axis: a ring torus
    let (big, small) = (4.0, 1.0);
    let ring = vec![circle(
        &Frame::new(o + DVec3::X * big, -DVec3::Y, DVec3::X).unwrap(),
        small,
    )
    .unwrap()];
    // a rectangle from r = 2 to 3, h = 0 to 1: a washer (planes and cylinders)
    let c =
        [(2.0, 0.0), (3.0, 0.0), (3.0, 1.0), (2.0, 1.0)].map(|(r, h)| o + DVec3::new(r, 0.0, h));
    let washer: Vec<_> = (0..4)
        .map(|k| line_segment(c[k], c[(k + 1) % 4]).unwrap())
        .collect();
    let sphere_v = 4.0 / 3.0 * PI * r * r * r;
    let sphere_a = 4.0 * PI * r * r;
    let cone_v = PI * 4.0 * 5.0 / 3.0;
    let cone_a = PI * 2.0 * 29f64.sqrt() + PI * 4.0;
    let torus_v = 2.0 * PI * PI * big * small * small;
    let torus_a = 4.0 * PI * PI * big * small;
    // the analytic surfaces each sweeps, sorted, before the caps of a partial turn
    for (name, profile, angle, volume, area, kinds) in [
        ("sphere", &half_disc, 2.0 * PI, sphere_v, sphere_a, "sphere"),
        (
            "half sphere",
            &half_disc,
            PI,
            sphere_v / 2.0,
            sphere_a / 2.0 + PI * r * r,
            "plane plane sphere",
        ),
        ("cone", &tri, 2.0 * PI, cone_v, cone_a, "cone plane"),
        // a quarter of the cone: a quarter of the curved and base areas plus two triangles
        (
            "quarter cone",
            &tri,
            PI / 2.0,
            cone_v / 4.0,
            cone_a / 4.0 + 2.0 * 5.0,
            "cone plane plane plane",
        ),
        ("torus", &ring, 2.0 * PI, torus_v, torus_a, "torus"),
        (
            "half torus",
            &ring,
            PI,
            torus_v / 2.0,
            torus_a / 2.0 + 2.0 * PI * small * small,
            "plane plane torus",
        ),
        (
            "washer",
            &washer,
            2.0 * PI,
            5.0 * PI,
            20.0 * PI,
            "cylinder cylinder plane plane",
        ),
        (
            "quarter washer",
            &washer,
            PI / 2.0,
            5.0 * PI / 4.0,
            5.0 * PI + 2.0,
            "cylinder cylinder plane plane plane plane",
        ),
    ] {
        for reversed in [false, true] {
            let p: Vec<_> = if reversed {
                profile.iter().rev().map(|c| c.reversed()).collect()
            } else {
                profile.clone()
            };
            let mut m = model();
            let s = sweeps::add_revolved_solid(&mut m, &p, &axis, angle).unwrap();
            let shell = m.solid(s).unwrap().shells[0];
            assert_eq!(
                check::check_closed_shell(&m, shell).unwrap(),
                vec![],
                "{name}"
            );
            let mut found: Vec<&str> = m
                .shell(shell)
                .unwrap()
                .faces
                .iter()
                .map(|f| surface_kind(m.surface(m.face(*f).unwrap().surface).unwrap()))
                .collect();
            found.sort();
            assert_eq!(found.join(" "), kinds, "{name}");
            let v = mass::shell_volume(&m, shell).unwrap();
            let a = mass::shell_area(&m, shell).unwrap();
            assert!(
                (v - volume).abs() <= 1e-9 * volume,
                "{name}: volume {v} vs {volume}"
            );
            assert!(
                (a - area).abs() <= 1e-9 * area,
                "{name}: area {a} vs {area}"
            );
            let mesh = tessellate::mesh_solid(
                &m,
                s,
                &knotwork::tessellate::MeshOptions::new(0.01, 0.5).unwrap(),
            )
            .unwrap();
            let rep = mesh.report(&m).unwrap();
            assert_eq!(
                (rep.edges_used_once, rep.edges_used_more),
                (0, 0),
                "{name}: {rep:?}"
            );
            assert!(rep.max_deviation <= 0.01, "{name}: {rep:?}");
        }
    }
}

fn surface_kind(s: &SurfaceGeom) -> &'static str {
    match s {
        SurfaceGeom::Nurbs(_) => "nurbs",
        SurfaceGeom::Plane(_) => "plane",
        SurfaceGeom::Cylinder(_) => "cylinder",
        SurfaceGeom::Cone(_) => "cone",
        SurfaceGeom::Sphere(_) => "sphere",
        SurfaceGeom::Torus(_) => "torus",
    }
}

/// A profile with a curve that is neither straight nor circular turns into NURBS
/// surfaces of revolution throughout (its arcs are shared with the analytic
/// neighbours, so they must share its parametrization), exact all the same.
#[test]
fn a_free_profile_curve_revolves_into_nurbs_sides() {
    use knotwork::construct::Axis;
    use knotwork::geometry::line_segment;
    let axis = Axis::new(DVec3::ZERO, DVec3::Z).unwrap();
    // r = 2 + 2h(1 - h) for h in [0, 1]: a quadratic Bezier bulging out to r = 2.5
    let bulge = NurbsCurve3::new(
        2,
        vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0],
        vec![
            DVec3::new(2.0, 0.0, 0.0),
            DVec3::new(3.0, 0.0, 0.5),
            DVec3::new(2.0, 0.0, 1.0),
        ],
        None,
    )
    .unwrap();
    let p = |r: f64, h: f64| DVec3::new(r, 0.0, h);
    let profile = vec![
        line_segment(p(0.0, 0.0), p(2.0, 0.0)).unwrap(),
        bulge,
        line_segment(p(2.0, 1.0), p(0.0, 1.0)).unwrap(),
        line_segment(p(0.0, 1.0), p(0.0, 0.0)).unwrap(),
    ];
    for angle in [2.0 * PI, PI] {
        let mut m = model();
        let s = sweeps::add_revolved_solid(&mut m, &profile, &axis, angle).unwrap();
        let shell = m.solid(s).unwrap().shells[0];
        assert_eq!(check::check_closed_shell(&m, shell).unwrap(), vec![]);
        let faces = &m.shell(shell).unwrap().faces;
        let nurbs = faces
            .iter()
            .filter(|f| surface_kind(m.surface(m.face(**f).unwrap().surface).unwrap()) == "nurbs")
            .count();
        assert_eq!(nurbs, 3, "every side of the turn");
        // pi times the integral of (2 + 2h - 2h^2)^2 over [0, 1], times the turn's share
        let exact = 82.0 * PI / 15.0 * angle / (2.0 * PI);
        let v = mass::shell_volume(&m, shell).unwrap();
        assert!((v - exact).abs() <= 1e-9 * exact, "{v} vs {exact}");
    }
}

#[test]
fn bad_revolution_profiles_are_typed_errors() {
    use knotwork::construct::Axis;
    use knotwork::geometry::line_segment;
    let axis = Axis::new(DVec3::ZERO, DVec3::Z).unwrap();
    let c = [
        DVec3::new(2.0, 0.0, 0.0),
        DVec3::new(3.0, 0.5, 0.0),
        DVec3::new(3.0, 0.0, 1.0),
    ];
    let skew: Vec<_> = (0..3)
        .map(|k| line_segment(c[k], c[(k + 1) % 3]).unwrap())
        .collect();
    let mut m = model();
    assert!(
        sweeps::add_revolved_solid(&mut m, &skew, &axis, PI).is_err(),
        "not in a plane through the axis"
    );
    assert!(sweeps::add_revolved_solid(&mut m, &[], &axis, PI).is_err());
    let flat: Vec<_> = skew
        .iter()
        .map(|_| line_segment(DVec3::ZERO, DVec3::Z).unwrap())
        .collect();
    assert!(
        sweeps::add_revolved_solid(&mut m, &flat, &axis, PI).is_err(),
        "on the axis"
    );
    let ok = [
        DVec3::new(2.0, 0.0, 0.0),
        DVec3::new(3.0, 0.0, 0.0),
        DVec3::new(3.0, 0.0, 1.0),
    ];
    let tri: Vec<_> = (0..3)
        .map(|k| line_segment(ok[k], ok[(k + 1) % 3]).unwrap())
        .collect();
    for angle in [0.0, -1.0, 7.0, f64::NAN] {
        assert!(
            sweeps::add_revolved_solid(&mut m, &tri, &axis, angle).is_err(),
            "{angle}"
        );
    }
}

#[test]
fn lofted_sections_make_closed_solids() {
    use knotwork::geometry::line_segment;
    // square sections: a frustum of a pyramid, volume h (A1 + A2 + sqrt(A1 A2)) / 3, as
    // one closed polyline curve per section
    let square = |s: f64, z: f64| {
        let c = [
            DVec3::new(-s, -s, z),
            DVec3::new(s, -s, z),
            DVec3::new(s, s, z),
            DVec3::new(-s, s, z),
            DVec3::new(-s, -s, z),
        ];
        NurbsCurve3::new(
            1,
            vec![0.0, 0.0, 0.25, 0.5, 0.75, 1.0, 1.0],
            c.to_vec(),
            None,
        )
        .unwrap()
    };
    let (lo, hi, h) = (square(2.0, 0.0), square(1.0, 3.0), 3.0);
    let exact = h * (16.0 + 4.0 + 8.0) / 3.0;
    for sections in [
        vec![lo.clone(), hi.clone()],
        vec![lo.reversed(), hi.reversed()],
        vec![hi.clone(), lo.clone()],
    ] {
        let mut m = model();
        let s = sweeps::add_lofted_solid(&mut m, &sections, 1).unwrap();
        let shell = m.solid(s).unwrap().shells[0];
        assert_eq!(check::check_closed_shell(&m, shell).unwrap(), vec![]);
        let v = mass::shell_volume(&m, shell).unwrap();
        assert!((v - exact).abs() <= 1e-9 * exact, "{v} vs {exact}");
    }
    // three circles, cubic across: a barrel; its mesh is closed and its volume agrees
    let ring = |r: f64, z: f64| {
        circle(
            &Frame::new(DVec3::new(0.0, 0.0, z), DVec3::Z, DVec3::X).unwrap(),
            r,
        )
        .unwrap()
    };
    let mut m = model();
    let s = sweeps::add_lofted_solid(&mut m, &[ring(2.0, 0.0), ring(3.0, 2.0), ring(2.0, 4.0)], 3)
        .unwrap();
    let shell = m.solid(s).unwrap().shells[0];
    assert_eq!(check::check_closed_shell(&m, shell).unwrap(), vec![]);
    let v = mass::shell_volume(&m, shell).unwrap();
    let mesh = tessellate::mesh_solid(
        &m,
        s,
        &knotwork::tessellate::MeshOptions::new(0.001, 0.5).unwrap(),
    )
    .unwrap();
    let r = mesh.report(&m).unwrap();
    assert_eq!((r.edges_used_once, r.edges_used_more), (0, 0));
    assert!(
        (r.volume - v).abs() <= 0.001 * r.area,
        "{} vs {v}",
        r.volume
    );
    // bad input
    let open = line_segment(DVec3::ZERO, DVec3::X).unwrap();
    assert!(sweeps::add_lofted_solid(&mut m, &[open.clone(), open], 1).is_err());
    assert!(sweeps::add_lofted_solid(&mut m, &[ring(1.0, 0.0)], 1).is_err());
}

#[test]
fn a_loop_back_at_its_own_vertex_within_the_gap_touches_but_a_real_crossing_is_refused() {
    use knotwork::geometry::SurfaceGeom;
    use knotwork::geometry::{Frame, Plane};
    use knotwork::math::{DVec2, Tolerance};
    use knotwork::nurbs::NurbsCurve2;
    use knotwork::topology::Model;
    use knotwork::TrimError;
    let polygon = |c: &[DVec2]| -> Vec<NurbsCurve2> {
        (0..c.len())
            .map(|k| {
                NurbsCurve2::new(
                    1,
                    vec![0.0, 0.0, 1.0, 1.0],
                    vec![c[k], c[(k + 1) % c.len()]],
                    None,
                )
                .unwrap()
            })
            .collect()
    };
    let plane = SurfaceGeom::Plane(Plane {
        frame: Frame::WORLD,
    });
    // a square with a slit from the top edge down to its middle, the way back ending a
    // hair (1e-12) off where the slit began: the loop touches itself there (as files'
    // loops do at vertices they pass twice), it does not cross
    let slit = [
        DVec2::new(0.0, 0.0),
        DVec2::new(2.0, 0.0),
        DVec2::new(2.0, 2.0),
        DVec2::new(1.0, 2.0),
        DVec2::new(1.0, 1.0),
        DVec2::new(1.0 + 1e-12, 2.0 - 1e-13),
        DVec2::new(0.0, 2.0),
    ];
    let mut m = Model::new(Tolerance::new(1e-9).unwrap());
    let f = faces::add_trimmed_face(&mut m, plane.clone(), &[polygon(&slit)]).unwrap();
    assert!((mass::face_area(&m, f).unwrap() - 4.0).abs() < 1e-9);
    // a bow tie crosses itself by far more than the gap
    let bow = [
        DVec2::new(0.0, 0.0),
        DVec2::new(2.0, 0.0),
        DVec2::new(2.0, 2.0),
        DVec2::new(1.0, 2.0),
        DVec2::new(1.0, -1.0),
        DVec2::new(0.5, -1.0),
        DVec2::new(0.5, 2.0),
        DVec2::new(0.0, 2.0),
    ];
    let e = faces::add_trimmed_face(&mut m, plane, &[polygon(&bow)]).unwrap_err();
    assert!(
        matches!(e, knotwork::Error::Trim(TrimError::SelfIntersecting { .. })),
        "{e}"
    );
}

/// A face whose right side is a fitted-looking cubic B-spline of many spans running up the
/// line u = 1/2 and wobbling about it (as pcurves projected onto wavy surfaces
/// do): its area is exact, in a bounded number of surface evaluations.
#[test]
fn a_side_that_wobbles_about_a_line_of_constant_u_bounds_its_exact_area() {
    let (spans, eps) = (1500usize, 1e-5);
    let p = 3;
    let n = spans + p;
    // a clamped uniform knot vector on [0, 1]; v at the Greville abscissae makes v(t) = t
    let mut knots = vec![0.0; p + 1];
    knots.extend((1..spans).map(|k| k as f64 / spans as f64));
    knots.extend(vec![1.0; p + 1]);
    let greville = |i: usize| knots[i + 1..=i + p].iter().sum::<f64>() / p as f64;
    let wobble = |i: usize| {
        if i == 0 || i == n - 1 {
            0.0
        } else if i.is_multiple_of(2) {
            eps
        } else {
            -eps
        }
    };
    let pts: Vec<DVec2> = (0..n)
        .map(|i| DVec2::new(0.5 + wobble(i), greville(i)))
        .collect();
    let right = NurbsCurve2::new(p, knots.clone(), pts, None).unwrap();
    // ∫ (u - 1) dv = Σ wobble_i ∫ N_i = Σ wobble_i (t_{i+p+1} - t_i) / (p + 1)
    let exact = 0.5
        + (0..n)
            .map(|i| wobble(i) * (knots[i + p + 1] - knots[i]) / (p + 1) as f64)
            .sum::<f64>();
    let sides = vec![
        segment(DVec2::new(0.0, 0.0), DVec2::new(0.5, 0.0)),
        right,
        segment(DVec2::new(0.5, 1.0), DVec2::new(0.0, 1.0)),
        segment(DVec2::new(0.0, 1.0), DVec2::new(0.0, 0.0)),
    ];
    let mut m = model();
    let surface = bilinear(
        DVec3::ZERO,
        DVec3::new(2.0, 0.0, 0.0),
        DVec3::new(0.0, 2.0, 0.0),
        DVec3::new(2.0, 2.0, 0.0),
    )
    .unwrap();
    let f = faces::add_trimmed_face(&mut m, SurfaceGeom::Nurbs(surface), &[sides]).unwrap();
    // the surface is (2u, 2v, 0): areas four times the uv area
    let area = mass::face_area(&m, f).unwrap();
    assert!(
        (area - 4.0 * exact).abs() <= 1e-12,
        "{area} vs {}",
        4.0 * exact
    );
}

/// Far from the origin the divergence theorem's terms are large and cancel; taken about
/// a point of the shell they stay the size of the body, so its volume keeps its digits.
#[test]
fn a_box_far_from_the_origin_keeps_its_volume_to_rounding() {
    let mut m = model();
    let far = DVec3::new(1e7, -3e7, 2e7);
    let s = primitives::add_box(&mut m, far, far + DVec3::new(1.0, 2.0, 3.0)).unwrap();
    let shell = m.solid(s).unwrap().shells[0];
    let volume = mass::shell_volume(&m, shell).unwrap();
    assert!((volume - 6.0).abs() <= 1e-12, "{volume}");
    let centroid = mass::shell_centroid(&m, shell).unwrap();
    let expected = far + DVec3::new(0.5, 1.0, 1.5);
    assert!(
        (centroid - expected).length() <= 1e-8,
        "{centroid} vs {expected}"
    );
}

#[test]
fn an_edge_with_a_tolerance_of_its_own_may_lie_off_its_face_by_that_much_and_no_more() {
    // a hole whose edge is its pcurve lifted 3e-7 off the plane (three model
    // tolerances), in a square whose edges lie on it
    let mut m = model();
    let s = plane_surface(&mut m);
    let (e, l) = lifted_hole(&mut m, 3e-7);
    assert_eq!(m.edge(e).unwrap().tolerance, 1e-7);
    let outer = add_loop(&mut m, &square(0.0, 10.0, true));
    assert!(matches!(
        m.add_face(s, outer, vec![l], false),
        Err(Error::Trim(TrimError::PcurveMismatch { .. }))
    ));
    // widened to cover the distance, the edge passes; narrowing is never done, and a
    // tolerance below the model's or of an edge that does not exist is an error
    m.widen_edge_tolerance(e, 4e-7).unwrap();
    m.widen_edge_tolerance(e, 2e-7).unwrap();
    assert_eq!(m.edge(e).unwrap().tolerance, 4e-7);
    assert!(m.widen_edge_tolerance(e, 1e-8).is_err());
    assert!(m.widen_edge_tolerance(e, f64::NAN).is_err());
    assert!(m
        .widen_edge_tolerance(EdgeId::from_index(999), 1e-6)
        .is_err());
    let f = m.add_face(s, outer, vec![l], false).unwrap();
    assert!((mass::face_area(&m, f).unwrap() - (100.0 - PI)).abs() < 1e-9);
    // the square's edges keep the model's tolerance: one of them off by as much is
    // still refused
    for c in &m.loop_(outer).unwrap().coedges {
        assert_eq!(m.edge(c.edge).unwrap().tolerance, 1e-7);
    }
    let (_, far) = lifted_hole(&mut m, 5e-7);
    let outer2 = add_loop(&mut m, &square(0.0, 10.0, true));
    assert!(matches!(
        m.add_face(s, outer2, vec![far], false),
        Err(Error::Trim(TrimError::PcurveMismatch { .. }))
    ));
}

/// The box of a tilted cylinder, a cone and a sphere is the closed form's: a cylinder's
/// rim circles reach `r sqrt(1 - a_k^2)` from their centres along each axis `k`, a
/// cone's base likewise with its apex, a sphere `r` from its centre along each axis.
#[test]
fn bounding_boxes_of_primitives_are_their_closed_forms() {
    let a = DVec3::new(1.0, 2.0, 2.0) / 3.0;
    let (r, h) = (1.5, 4.0);
    let o = DVec3::new(0.3, -0.2, 0.7);
    let reach = DVec3::new(
        r * (1.0 - a.x * a.x).sqrt(),
        r * (1.0 - a.y * a.y).sqrt(),
        r * (1.0 - a.z * a.z).sqrt(),
    );
    let faces_of = |m: &Model, s: SolidId| -> Vec<FaceId> {
        m.solid(s)
            .unwrap()
            .shells
            .iter()
            .flat_map(|&sh| m.shell(sh).unwrap().faces.clone())
            .collect()
    };
    let close = |got: DVec3, want: DVec3| (got - want).abs().max_element() < 1e-12;
    let mut m = model();
    let c = primitives::add_cylinder(&mut m, Frame::from_normal(o, a).unwrap(), r, h).unwrap();
    let b = bbox::bounding_box(&m, &faces_of(&m, c)).unwrap();
    let top = o + a * h;
    assert!(close(b.min, (o - reach).min(top - reach)), "{b:?}");
    assert!(close(b.max, (o + reach).max(top + reach)), "{b:?}");
    let mut m = model();
    let k = primitives::add_cone(&mut m, Frame::from_normal(o, a).unwrap(), r, h).unwrap();
    let b = bbox::bounding_box(&m, &faces_of(&m, k)).unwrap();
    assert!(close(b.min, (o - reach).min(top)), "{b:?}");
    assert!(close(b.max, (o + reach).max(top)), "{b:?}");
    let mut m = model();
    let s = primitives::add_sphere(&mut m, Frame::from_normal(o, a).unwrap(), r).unwrap();
    let b = bbox::bounding_box(&m, &faces_of(&m, s)).unwrap();
    assert!(
        (b.min - (o - DVec3::splat(r))).abs().max_element() < 1e-9,
        "{b:?}"
    );
    assert!(
        (b.max - (o + DVec3::splat(r))).abs().max_element() < 1e-9,
        "{b:?}"
    );
}
