//! Closed-form surface intersections: every section lies on both surfaces, its size is the
//! closed form's, and the special configurations (parallel, coincident, tangent, coaxial)
//! come out as such; pairs without a closed form are typed errors.

use knotwork::geometry::{
    intersect_surfaces, Cone, CurveGeom, Cylinder, Frame, Plane, SectionCurve, Sphere, SurfaceGeom,
    SurfaceIntersection, Torus,
};
use knotwork::math::{DVec3, Tolerance};
use knotwork::Error;
use std::f64::consts::PI;

const TOL: f64 = 1e-9;

fn tol() -> Tolerance {
    Tolerance::new(TOL).unwrap()
}

fn frame(o: [f64; 3], z: [f64; 3]) -> Frame {
    Frame::from_normal(DVec3::from(o), DVec3::from(z)).unwrap()
}

fn plane(o: [f64; 3], n: [f64; 3]) -> SurfaceGeom {
    SurfaceGeom::Plane(Plane { frame: frame(o, n) })
}

fn sphere(c: [f64; 3], r: f64) -> SurfaceGeom {
    SurfaceGeom::Sphere(Sphere::new(frame(c, [0.0, 0.0, 1.0]), r).unwrap())
}

fn cylinder(o: [f64; 3], z: [f64; 3], r: f64) -> SurfaceGeom {
    SurfaceGeom::Cylinder(Cylinder::new(frame(o, z), r).unwrap())
}

/// The distance from `p` to an analytic surface: through its closed-form parameters.
fn off(s: &SurfaceGeom, p: DVec3) -> f64 {
    let uv = s.analytic_parameters(p).unwrap();
    (s.point(uv.x, uv.y).unwrap() - p).length()
}

/// What a section is, whichever way it runs: a line, or a conic's radii; and tangency.
fn shape(c: &SectionCurve) -> (u8, [f64; 2], bool) {
    match &c.curve {
        CurveGeom::Line(_) => (0, [0.0, 0.0], c.tangent),
        CurveGeom::Ellipse(e) => {
            let (a, b) = e.radii();
            (1, [a, b], c.tangent)
        }
        other => panic!("unexpected section {other:?}"),
    }
}

/// Sections of `a` and `b`, each checked to lie on both at 64 samples; `b` with `a`
/// gives the same sections (perhaps running the other way).
fn sections(a: &SurfaceGeom, b: &SurfaceGeom) -> Vec<SectionCurve> {
    let r = intersect_surfaces(a, b, tol()).unwrap();
    let swapped = intersect_surfaces(b, a, tol()).unwrap();
    let SurfaceIntersection::Curves(cs) = r else {
        panic!("expected curves, got {r:?}")
    };
    let SurfaceIntersection::Curves(other) = swapped else {
        panic!("expected curves the other way round, got {swapped:?}")
    };
    let mut x: Vec<_> = cs.iter().map(shape).collect();
    let mut y: Vec<_> = other.iter().map(shape).collect();
    let key = |s: &(u8, [f64; 2], bool)| (s.0, s.1[0], s.1[1]);
    x.sort_by(|p, q| key(p).partial_cmp(&key(q)).unwrap());
    y.sort_by(|p, q| key(p).partial_cmp(&key(q)).unwrap());
    assert_eq!(x.len(), y.len(), "the sections do not depend on the order");
    for (p, q) in x.iter().zip(&y) {
        assert!(
            p.0 == q.0
                && p.2 == q.2
                && (p.1[0] - q.1[0]).abs() < 1e-12
                && (p.1[1] - q.1[1]).abs() < 1e-12,
            "the sections do not depend on the order: {x:?} vs {y:?}"
        );
    }
    for c in &other {
        let p = c.curve.point(0.0).unwrap();
        assert!(off(a, p) < 1e-9 && off(b, p) < 1e-9, "{p} is off: {c:?}");
    }
    for c in &cs {
        for k in 0..64 {
            let t = match &c.curve {
                CurveGeom::Line(_) => -50.0 + 100.0 * k as f64 / 63.0,
                _ => 2.0 * PI * k as f64 / 64.0,
            };
            let p = c.curve.point(t).unwrap();
            assert!(off(a, p) < 1e-9 && off(b, p) < 1e-9, "{p} is off: {c:?}");
        }
    }
    cs
}

fn radii(c: &SectionCurve) -> (f64, f64) {
    match &c.curve {
        CurveGeom::Ellipse(e) => e.radii(),
        other => panic!("expected a conic, got {other:?}"),
    }
}

fn lines(cs: &[SectionCurve]) -> usize {
    cs.iter()
        .filter(|c| matches!(c.curve, CurveGeom::Line(_)))
        .count()
}

#[test]
fn planes_meet_in_a_line_or_are_parallel_or_one() {
    let a = plane([1.0, 2.0, 3.0], [1.0, 0.2, -0.3]);
    let b = plane([-4.0, 0.5, 2.0], [0.1, 1.0, 0.7]);
    let cs = sections(&a, &b);
    assert_eq!(lines(&cs), 1);
    let p = plane([0.0, 0.0, 1.0], [0.0, 0.0, 1.0]);
    let q = plane([5.0, -3.0, 2.0], [0.0, 0.0, -1.0]);
    let same = plane([5.0, -3.0, 1.0], [0.0, 0.0, -1.0]);
    assert_eq!(
        intersect_surfaces(&p, &q, tol()).unwrap(),
        SurfaceIntersection::Empty
    );
    assert_eq!(
        intersect_surfaces(&p, &same, tol()).unwrap(),
        SurfaceIntersection::Coincident
    );
}

#[test]
fn a_plane_cuts_a_sphere_in_a_circle_of_the_closed_form_radius_or_touches_it() {
    let s = sphere([1.0, -1.0, 2.0], 5.0);
    let n = DVec3::new(1.0, 2.0, 2.0).normalize();
    for d in [0.0, 1.5, 3.0, -4.9] {
        let o = DVec3::new(1.0, -1.0, 2.0) + n * d;
        let cs = sections(&plane(o.to_array(), n.to_array()), &s);
        let want = (25.0f64 - d * d).sqrt();
        let (r1, r2) = radii(&cs[0]);
        assert!(
            (r1 - want).abs() < 1e-12 && (r2 - want).abs() < 1e-12,
            "{d}"
        );
    }
    let touch = DVec3::new(1.0, -1.0, 2.0) + n * 5.0;
    let SurfaceIntersection::Points(at) =
        intersect_surfaces(&plane(touch.to_array(), n.to_array()), &s, tol()).unwrap()
    else {
        panic!("a tangent plane touches at a point")
    };
    assert!(at.len() == 1 && (at[0] - touch).length() < 1e-14);
    let away = DVec3::new(1.0, -1.0, 2.0) + n * 5.1;
    assert_eq!(
        intersect_surfaces(&plane(away.to_array(), n.to_array()), &s, tol()).unwrap(),
        SurfaceIntersection::Empty
    );
}

#[test]
fn a_plane_cuts_a_cylinder_in_an_ellipse_a_circle_or_lines_along_the_axis() {
    let c = cylinder([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], 2.0);
    // across the axis: the circle of the radius
    let cs = sections(&plane([0.0, 0.0, 3.0], [0.0, 0.0, 1.0]), &c);
    assert_eq!(radii(&cs[0]), (2.0, 2.0));
    // tilted by 60 degrees: semi-axes r / cos 60 = 4 and r
    let n = [0.0, (PI / 3.0).sin(), (PI / 3.0).cos()];
    let cs = sections(&plane([0.0, 0.0, 1.0], n), &c);
    let (a, b) = radii(&cs[0]);
    assert!(
        (a - 4.0).abs() < 1e-12 && (b - 2.0).abs() < 1e-12,
        "{a} {b}"
    );
    // along the axis, 1 from it: two lines 2 sqrt(3) apart; at 2, one tangent line
    let cs = sections(&plane([1.0, 0.0, 0.0], [1.0, 0.0, 0.0]), &c);
    assert_eq!(lines(&cs), 2);
    let (CurveGeom::Line(l0), CurveGeom::Line(l1)) = (&cs[0].curve, &cs[1].curve) else {
        panic!()
    };
    assert!(((l0.origin() - l1.origin()).length() - 2.0 * 3f64.sqrt()).abs() < 1e-12);
    let cs = sections(&plane([2.0, 0.0, 0.0], [1.0, 0.0, 0.0]), &c);
    assert!(cs.len() == 1 && cs[0].tangent);
    assert_eq!(
        intersect_surfaces(&plane([2.5, 0.0, 0.0], [1.0, 0.0, 0.0]), &c, tol()).unwrap(),
        SurfaceIntersection::Empty
    );
}

#[test]
fn a_plane_across_a_cone_or_a_torus_cuts_circles() {
    let cone = SurfaceGeom::Cone(
        Cone::new(frame([0.0, 0.0, 0.0], [0.0, 0.0, 1.0]), 1.0, PI / 6.0).unwrap(),
    );
    // at height 3 the radius is 1 + 3 tan 30
    let cs = sections(&plane([0.0, 0.0, 3.0], [0.0, 0.0, 1.0]), &cone);
    let want = 1.0 + 3.0 * (PI / 6.0).tan();
    assert!((radii(&cs[0]).0 - want).abs() < 1e-12);
    let apex = -1.0 / (PI / 6.0).tan();
    assert!(matches!(
        intersect_surfaces(&plane([0.0, 0.0, apex], [0.0, 0.0, 1.0]), &cone, tol()).unwrap(),
        SurfaceIntersection::Points(_)
    ));
    let torus =
        SurfaceGeom::Torus(Torus::new(frame([0.0, 0.0, 0.0], [0.0, 0.0, 1.0]), 10.0, 3.0).unwrap());
    let cs = sections(&plane([0.0, 0.0, 1.0], [0.0, 0.0, 1.0]), &torus);
    let w = 8f64.sqrt();
    let mut r: Vec<f64> = cs.iter().map(|c| radii(c).0).collect();
    r.sort_by(f64::total_cmp);
    assert!((r[0] - (10.0 - w)).abs() < 1e-12 && (r[1] - (10.0 + w)).abs() < 1e-12);
    let cs = sections(&plane([0.0, 0.0, 3.0], [0.0, 0.0, 1.0]), &torus);
    assert!(cs.len() == 1 && cs[0].tangent && radii(&cs[0]).0 == 10.0);
    // through the axis: the two meridian circles of the tube
    let cs = sections(&plane([0.0, 0.0, 0.0], [0.0, 1.0, 0.0]), &torus);
    assert!(cs.len() == 2 && cs.iter().all(|c| radii(c) == (3.0, 3.0)));
}

#[test]
fn spheres_meet_in_a_circle_touch_or_are_one() {
    let a = sphere([0.0, 0.0, 0.0], 5.0);
    let b = sphere([6.0, 0.0, 0.0], 5.0);
    let cs = sections(&a, &b);
    assert!((radii(&cs[0]).0 - 4.0).abs() < 1e-12);
    let touching = sphere([10.0, 0.0, 0.0], 5.0);
    assert_eq!(
        intersect_surfaces(&a, &touching, tol()).unwrap(),
        SurfaceIntersection::Points(vec![DVec3::new(5.0, 0.0, 0.0)])
    );
    let inside = sphere([1.0, 0.0, 0.0], 2.0);
    assert_eq!(
        intersect_surfaces(&a, &inside, tol()).unwrap(),
        SurfaceIntersection::Empty
    );
    let within = sphere([3.0, 0.0, 0.0], 2.0);
    assert_eq!(
        intersect_surfaces(&a, &within, tol()).unwrap(),
        SurfaceIntersection::Points(vec![DVec3::new(5.0, 0.0, 0.0)])
    );
    assert_eq!(
        intersect_surfaces(&a, &sphere([0.0, 0.0, 0.0], 5.0), tol()).unwrap(),
        SurfaceIntersection::Coincident
    );
}

#[test]
fn parallel_cylinders_meet_in_lines_and_a_sphere_on_the_axis_in_circles() {
    let a = cylinder([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], 2.0);
    let b = cylinder([3.0, 0.0, 5.0], [0.0, 0.0, -1.0], 2.0);
    assert_eq!(lines(&sections(&a, &b)), 2);
    let touching = cylinder([4.0, 0.0, 0.0], [0.0, 0.0, 1.0], 2.0);
    let cs = sections(&a, &touching);
    assert!(cs.len() == 1 && cs[0].tangent);
    assert_eq!(
        intersect_surfaces(&a, &cylinder([0.0, 0.0, 7.0], [0.0, 0.0, 1.0], 2.0), tol()).unwrap(),
        SurfaceIntersection::Coincident
    );
    // a sphere of radius 2.5 on the axis: circles of radius 2 at heights +-1.5
    let s = sphere([0.0, 0.0, 4.0], 2.5);
    let cs = sections(&a, &s);
    assert_eq!(cs.len(), 2);
    let mut z: Vec<f64> = cs
        .iter()
        .map(|c| match &c.curve {
            CurveGeom::Ellipse(e) => e.frame().origin().z,
            _ => panic!(),
        })
        .collect();
    z.sort_by(f64::total_cmp);
    assert!(
        (z[0] - 2.5).abs() < 1e-12 && (z[1] - 5.5).abs() < 1e-12,
        "{z:?}"
    );
    let inscribed = sections(&a, &sphere([0.0, 0.0, 1.0], 2.0));
    assert!(inscribed.len() == 1 && inscribed[0].tangent);
}

/// Cylinders of one radius whose axes cross at an angle `phi` meet in two ellipses, in
/// the planes through the crossing across the sum and the difference of the axes: minor
/// radius r, major r / sin(phi / 2) and r / cos(phi / 2).
#[test]
fn crossing_cylinders_of_one_radius_meet_in_two_ellipses() {
    let r = 2.0;
    let a = cylinder([1.0, 2.0, 3.0], [0.0, 0.0, 1.0], r);
    for phi in [PI / 2.0, PI / 3.0, 0.2, 2.5] {
        let d = [phi.sin(), 0.0, phi.cos()];
        let o = DVec3::new(1.0, 2.0, 3.0) - DVec3::from(d) * 4.0;
        let b = cylinder(o.to_array(), d, r);
        let cs = sections(&a, &b);
        assert_eq!(cs.len(), 2);
        let mut majors: Vec<f64> = cs.iter().map(|c| radii(c).0.max(radii(c).1)).collect();
        majors.sort_by(f64::total_cmp);
        let mut want = [r / (phi / 2.0).sin(), r / (phi / 2.0).cos()];
        want.sort_by(f64::total_cmp);
        for (got, want) in majors.iter().zip(want) {
            assert!((got - want).abs() < 1e-12, "{phi}: {majors:?} vs {want}");
        }
        for c in &cs {
            let (p, q) = radii(c);
            assert!((p.min(q) - r).abs() < 1e-12, "{phi}: {c:?}");
        }
    }
}

#[test]
fn pairs_without_a_closed_form_are_typed_errors() {
    let a = cylinder([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], 2.0);
    // crossing cylinders of unequal radii, or of one radius on skew axes: quartics
    for crossing in [
        cylinder([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], 1.5),
        cylinder([0.0, 0.5, 0.0], [1.0, 0.0, 0.0], 2.0),
    ] {
        assert!(matches!(
            intersect_surfaces(&a, &crossing, tol()),
            Err(Error::Unsupported { .. })
        ));
    }
    let off_axis = sphere([1.0, 0.0, 0.0], 3.0);
    assert!(matches!(
        intersect_surfaces(&a, &off_axis, tol()),
        Err(Error::Unsupported { .. })
    ));
}

mod curves {
    use super::*;
    use knotwork::geometry::{intersect_curve_surface, CurveIntersection, Ellipse, Line};

    fn hits(c: &CurveGeom, s: &SurfaceGeom) -> CurveIntersection {
        let r = intersect_curve_surface(c, s, tol()).unwrap();
        if let CurveIntersection::Points(h) = &r {
            for x in h {
                assert!((c.point(x.t).unwrap() - x.point).length() < 1e-12);
                assert!(off(s, x.point) < 1e-9, "{x:?} is off the surface");
            }
            assert!(h.windows(2).all(|w| w[0].t < w[1].t), "in parameter order");
        }
        r
    }

    fn count(r: &CurveIntersection) -> (usize, usize) {
        match r {
            CurveIntersection::Points(h) => (h.len(), h.iter().filter(|x| x.tangent).count()),
            _ => (0, 0),
        }
    }

    fn line(o: [f64; 3], d: [f64; 3]) -> CurveGeom {
        CurveGeom::Line(Line::new(DVec3::from(o), DVec3::from(d)).unwrap())
    }

    #[test]
    fn lines_meet_planes_spheres_and_cylinders_where_the_closed_forms_say() {
        let p = plane([0.0, 0.0, 2.0], [0.0, 0.0, 1.0]);
        assert_eq!(
            count(&hits(&line([1.0, 1.0, 0.0], [1.0, 2.0, 3.0]), &p)),
            (1, 0)
        );
        assert_eq!(
            hits(&line([0.0, 0.0, 2.0], [1.0, 1.0, 0.0]), &p),
            CurveIntersection::OnSurface
        );
        assert_eq!(
            hits(&line([0.0, 0.0, 3.0], [1.0, 1.0, 0.0]), &p),
            CurveIntersection::Empty
        );
        let s = sphere([1.0, 2.0, 3.0], 2.0);
        let r = hits(&line([1.0, 2.0, 3.0], [0.3, -0.4, 1.0]), &s);
        assert_eq!(count(&r), (2, 0));
        let CurveIntersection::Points(h) = &r else {
            panic!()
        };
        assert!((h[1].t - h[0].t - 4.0).abs() < 1e-12, "a diameter apart");
        assert_eq!(
            count(&hits(&line([3.0, 2.0, 0.0], [0.0, 0.0, 1.0]), &s)),
            (1, 1)
        );
        assert_eq!(
            hits(&line([3.1, 2.0, 0.0], [0.0, 0.0, 1.0]), &s),
            CurveIntersection::Empty
        );
        let c = cylinder([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], 2.0);
        assert_eq!(
            count(&hits(&line([-5.0, 0.5, 1.0], [1.0, 0.1, 0.7]), &c)),
            (2, 0)
        );
        assert_eq!(
            count(&hits(&line([-5.0, 2.0, 1.0], [1.0, 0.0, 0.7]), &c)),
            (1, 1)
        );
        assert_eq!(
            hits(&line([2.0, 0.0, 0.0], [0.0, 0.0, -1.0]), &c),
            CurveIntersection::OnSurface
        );
        assert_eq!(
            hits(&line([1.0, 0.0, 0.0], [0.0, 0.0, 1.0]), &c),
            CurveIntersection::Empty
        );
    }

    #[test]
    fn circles_meet_planes_at_the_closed_form_angles() {
        let circle = CurveGeom::Ellipse(Ellipse::circle(Frame::WORLD, 2.0).unwrap());
        // the plane x = 1 cuts the circle of radius 2 at +-60 degrees
        let r = hits(&circle, &plane([1.0, 0.0, 0.0], [1.0, 0.0, 0.0]));
        let CurveIntersection::Points(h) = &r else {
            panic!("{r:?}")
        };
        let mut t: Vec<f64> = h.iter().map(|x| x.t).collect();
        t.sort_by(f64::total_cmp);
        assert!(
            (t[0] - PI / 3.0).abs() < 1e-12 && (t[1] - 5.0 * PI / 3.0).abs() < 1e-12,
            "{t:?}"
        );
        assert_eq!(
            count(&hits(&circle, &plane([-2.0, 0.0, 0.0], [1.0, 0.0, 0.0]))),
            (1, 1)
        );
        assert_eq!(
            hits(&circle, &plane([0.0, 0.0, 0.0], [0.0, 0.0, -1.0])),
            CurveIntersection::OnSurface
        );
        assert_eq!(
            hits(&circle, &plane([0.0, 0.0, 1.0], [0.0, 0.0, 1.0])),
            CurveIntersection::Empty
        );
        // an ellipse of semi-axes 3 and 1, tilted: its points on the plane
        let f = Frame::new(
            DVec3::new(1.0, 1.0, 1.0),
            DVec3::new(0.2, 0.3, 1.0),
            DVec3::X,
        )
        .unwrap();
        let e = CurveGeom::Ellipse(Ellipse::new(f, 3.0, 1.0).unwrap());
        assert_eq!(
            count(&hits(&e, &plane([0.0, 0.0, 1.2], [0.1, 0.0, 1.0]))),
            (2, 0)
        );
    }
}

#[test]
fn iso_lines_of_analytic_surfaces_are_their_exact_lines_and_circles() {
    use knotwork::math::DVec2;
    let f = Frame::new(
        DVec3::new(1.0, -2.0, 0.5),
        DVec3::new(0.3, 0.2, 1.0),
        DVec3::X,
    )
    .unwrap();
    let surfaces = [
        SurfaceGeom::Plane(Plane { frame: f }),
        SurfaceGeom::Cylinder(Cylinder::new(f, 2.0).unwrap()),
        SurfaceGeom::Cone(Cone::new(f, 1.5, 0.4).unwrap()),
        SurfaceGeom::Sphere(Sphere::new(f, 3.0).unwrap()),
        SurfaceGeom::Torus(Torus::new(f, 5.0, 1.5).unwrap()),
    ];
    let lines = [
        (DVec2::new(0.3, -0.7), DVec2::new(1.0, 0.0)),
        (DVec2::new(-1.2, 0.4), DVec2::new(-2.5, 0.0)),
        (DVec2::new(2.0, -0.9), DVec2::new(0.0, 0.5)),
        (DVec2::new(0.7, 1.1), DVec2::new(0.0, -1.0)),
        // below the cone's apex (a negative radius: the circle turned half a turn)
        (DVec2::new(0.2, -6.0), DVec2::new(1.0, 0.0)),
    ];
    for s in &surfaces {
        for &(o, d) in &lines {
            let iso = s.iso_curve(o, d).unwrap_or_else(|| panic!("{s:?} {o} {d}"));
            for k in 0..9 {
                let t = -1.0 + 0.25 * k as f64;
                let p = s.point(o.x + t * d.x, o.y + t * d.y).unwrap();
                let q = iso.curve.point(iso.offset + iso.scale * t).unwrap();
                assert!(
                    (p - q).length() < 1e-12,
                    "{s:?} at {o} + {t} {d}: {p} vs {q}"
                );
                assert!((iso.line_parameter(iso.offset + iso.scale * t) - t).abs() < 1e-12);
            }
        }
    }
    // a diagonal on a curved surface, and a sphere's pole, have no closed form
    assert!(surfaces[1].iso_curve(DVec2::ZERO, DVec2::ONE).is_none());
    assert!(surfaces[3]
        .iso_curve(DVec2::new(0.0, PI / 2.0), DVec2::X)
        .is_none());
}

#[test]
fn surfaces_of_revolution_about_one_axis_meet_in_the_circles_their_meridians_cross_at() {
    let z = [0.0, 0.0, 1.0];
    let cone =
        |o: [f64; 3], r: f64, a: f64| SurfaceGeom::Cone(Cone::new(frame(o, z), r, a).unwrap());
    let torus = SurfaceGeom::Torus(Torus::new(frame([0.0, 0.0, 0.0], z), 10.0, 3.0).unwrap());
    let heights = |cs: &[SectionCurve]| -> Vec<(f64, f64)> {
        let mut h: Vec<(f64, f64)> = cs
            .iter()
            .map(|c| match &c.curve {
                CurveGeom::Ellipse(e) => (e.frame().origin().z, e.radii().0),
                other => panic!("{other:?}"),
            })
            .collect();
        h.sort_by(|a, b| a.0.total_cmp(&b.0));
        h
    };
    let close = |got: Vec<(f64, f64)>, want: &[(f64, f64)]| {
        assert_eq!(got.len(), want.len(), "{got:?} vs {want:?}");
        for (g, w) in got.iter().zip(want) {
            assert!(
                (g.0 - w.0).abs() < 1e-12 && (g.1 - w.1).abs() < 1e-12,
                "{got:?} vs {want:?}"
            );
        }
    };
    // a cylinder of radius 2 round a cone of radius 1 at 30 degrees: radius 2 at v = 2
    // (height sqrt 3) and, on the other nappe, at v = -6 (height -3 sqrt 3)
    let k = cone([0.0, 0.0, 0.0], 1.0, PI / 6.0);
    let c2 = cylinder([0.0, 0.0, 5.0], z, 2.0);
    close(
        heights(&sections(&k, &c2)),
        &[(-3.0 * 3f64.sqrt(), 2.0), (3f64.sqrt(), 2.0)],
    );
    // a 45 degree cone from its apex and a sphere of radius 2 about it: r = h = sqrt 2
    let apex = cone([0.0, 0.0, 0.0], 0.0, PI / 4.0);
    let s = 2f64.sqrt();
    close(
        heights(&sections(&apex, &sphere([0.0, 0.0, 0.0], 2.0))),
        &[(-s, s), (s, s)],
    );
    // a torus R 10 r 3 and a cylinder of radius 12: (12 - 10)^2 + h^2 = 9; radius 13
    // touches the tube's outer equator
    let w = 5f64.sqrt();
    close(
        heights(&sections(&torus, &cylinder([0.0, 0.0, 0.0], z, 12.0))),
        &[(-w, 12.0), (w, 12.0)],
    );
    let touch = sections(&torus, &cylinder([0.0, 0.0, 0.0], z, 13.0));
    assert!(touch.len() == 1 && touch[0].tangent);
    // the torus and a sphere of radius 10 about its centre: a = 191 / 20 from the axis
    let a = 191.0 / 20.0;
    let h = (100.0f64 - a * a).sqrt();
    close(
        heights(&sections(&torus, &sphere([0.0, 0.0, 0.0], 10.0))),
        &[(-h, a), (h, a)],
    );
    // two cones about one axis: radii 1 + v sin 30 and 3 - v' sin 20 at equal heights
    let k2 = SurfaceGeom::Cone(Cone::new(frame([0.0, 0.0, 0.0], z), 3.0, -PI / 9.0).unwrap());
    let cs = sections(&k, &k2);
    assert!(!cs.is_empty());
    // the cylinder about the axis and a sphere off it, or a cone tilted: not coaxial,
    // no closed form
    assert!(intersect_surfaces(&c2, &sphere([1.0, 0.0, 0.0], 3.0), tol()).is_err());
    let tilted =
        SurfaceGeom::Cone(Cone::new(frame([0.0, 0.0, 0.0], [0.0, 1.0, 1.0]), 1.0, 0.3).unwrap());
    assert!(intersect_surfaces(&c2, &tilted, tol()).is_err());
}

mod random {
    use super::*;
    use proptest::prelude::*;

    fn unit() -> impl Strategy<Value = DVec3> {
        (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0)
            .prop_filter("not too short", |(x, y, z)| x * x + y * y + z * z > 0.05)
            .prop_map(|(x, y, z)| DVec3::new(x, y, z).normalize())
    }

    fn point() -> impl Strategy<Value = DVec3> {
        (-5.0f64..5.0, -5.0f64..5.0, -5.0f64..5.0).prop_map(|(x, y, z)| DVec3::new(x, y, z))
    }

    /// A plane, a sphere, a cylinder or a cone anywhere.
    fn surface() -> impl Strategy<Value = SurfaceGeom> {
        (0u8..4, point(), unit(), 0.5f64..4.0).prop_map(|(kind, o, z, r)| {
            let f = Frame::from_normal(o, z).unwrap();
            match kind {
                0 => SurfaceGeom::Plane(Plane { frame: f }),
                1 => SurfaceGeom::Sphere(Sphere::new(f, r).unwrap()),
                2 => SurfaceGeom::Cylinder(Cylinder::new(f, r).unwrap()),
                _ => SurfaceGeom::Cone(Cone::new(f, r, 0.1 + r / 5.0).unwrap()),
            }
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]
        /// Whatever the pair (a cone's ellipses and generators too), a closed-form
        /// answer's sections lie on both surfaces, its touching points too; a pair
        /// without one is a typed error.
        #[test]
        fn closed_form_sections_lie_on_both_surfaces(a in surface(), b in surface()) {
            match intersect_surfaces(&a, &b, tol()) {
                Ok(SurfaceIntersection::Curves(cs)) => {
                    for c in &cs {
                        for k in 0..16 {
                            let t = match &c.curve {
                                CurveGeom::Line(_) => -20.0 + 40.0 * k as f64 / 15.0,
                                _ => 2.0 * PI * k as f64 / 16.0,
                            };
                            let p = c.curve.point(t).unwrap();
                            prop_assert!(off(&a, p) < 1e-8 && off(&b, p) < 1e-8, "{p}: {c:?}");
                        }
                    }
                }
                Ok(SurfaceIntersection::Points(ps)) => {
                    for p in ps {
                        prop_assert!(off(&a, p) < 1e-8 && off(&b, p) < 1e-8, "{p}");
                    }
                }
                Ok(_) => {}
                Err(e) => prop_assert!(matches!(e, Error::Unsupported { .. }), "{e}"),
            }
        }
    }
}

#[test]
fn a_plane_cuts_a_cone_in_an_ellipse_or_through_its_apex_in_generators() {
    let f = Frame::new(
        DVec3::new(1.0, 2.0, -1.0),
        DVec3::new(0.2, -0.1, 1.0),
        DVec3::X,
    )
    .unwrap();
    let cone = SurfaceGeom::Cone(Cone::new(f, 1.0, PI / 6.0).unwrap());
    let SurfaceGeom::Cone(k) = &cone else {
        unreachable!()
    };
    let (apex, z) = (k.apex(), f.z());
    let tilted = |by: f64| {
        let x = f.x();
        (z * by.cos() + x * by.sin()).normalize()
    };
    // tilted 40 degrees from across the axis (steeper than the 60 degree generators):
    // an ellipse on the nappe the plane crosses; a 50 degree tilt too
    for by in [0.7, 50f64.to_radians()] {
        let o = apex + z * 4.0;
        let cs = sections(&plane(o.to_array(), tilted(by).to_array()), &cone);
        assert_eq!(cs.len(), 1);
        let (a, b) = radii(&cs[0]);
        assert!(a > b, "the major axis is along the tilt: {a} {b}");
    }
    // at 70 degrees the plane is shallower than the generators: a hyperbola
    let steep = intersect_surfaces(
        &plane((apex + z * 4.0).to_array(), tilted(1.3).to_array()),
        &cone,
        tol(),
    );
    assert!(matches!(steep, Err(Error::Unsupported { .. })), "{steep:?}");
    // through the apex: two generators when the plane holds the axis' direction closely
    // enough, one tangent generator at exactly 60 degrees, else the apex alone
    let cs = sections(&plane(apex.to_array(), tilted(PI / 2.0).to_array()), &cone);
    assert_eq!(lines(&cs), 2);
    let touch = sections(&plane(apex.to_array(), tilted(PI / 3.0).to_array()), &cone);
    assert!(touch.len() == 1 && touch[0].tangent, "{touch:?}");
    assert_eq!(
        intersect_surfaces(
            &plane(apex.to_array(), tilted(0.5).to_array()),
            &cone,
            tol()
        )
        .unwrap(),
        SurfaceIntersection::Points(vec![apex])
    );
}

/// Curves against B-spline surfaces, where no closed form applies: the roots of the
/// distance to the surface's nearest point along the curve.
mod against_bsplines {
    use super::*;
    use knotwork::geometry::{circle, intersect_curve_piece, CurveIntersection, Line};
    use knotwork::nurbs::NurbsCurve3;

    /// A cubic in the plane z = 0 waving about y = 0 (its control points at `1` and
    /// `-1` in turn, `n` of them one apart in x; the curve within a third of that
    /// but at its ends).
    fn wave(n: usize) -> NurbsCurve3 {
        let pts: Vec<DVec3> = (0..n)
            .map(|i| DVec3::new(i as f64, if i % 2 == 0 { 1.0 } else { -1.0 }, 0.0))
            .collect();
        let inner = n - 4;
        let mut knots = vec![0.0; 4];
        knots.extend((1..=inner).map(|k| k as f64 / (inner + 1) as f64));
        knots.extend([1.0; 4]);
        NurbsCurve3::new(3, knots, pts, None).unwrap()
    }

    /// Where the wave crosses y = `c`, found on the curve alone: sign changes of its y
    /// over a fine sampling, each refined by bisection.
    fn crossings_in_plane(w: &NurbsCurve3, c: f64) -> Vec<f64> {
        let y = |t: f64| w.point(t).unwrap().y - c;
        let n = 200_000;
        let mut out = Vec::new();
        for k in 0..n {
            let (mut a, mut b) = (k as f64 / n as f64, (k + 1) as f64 / n as f64);
            if (y(a) < 0.0) == (y(b) < 0.0) {
                continue;
            }
            for _ in 0..60 {
                let m = 0.5 * (a + b);
                if (y(m) < 0.0) == (y(a) < 0.0) {
                    a = m;
                } else {
                    b = m;
                }
            }
            out.push(w.point(0.5 * (a + b)).unwrap().x);
        }
        out
    }

    #[test]
    fn a_line_meets_a_wavy_extrusion_at_every_crossing_of_its_profile() {
        // about three crossings in each of the search's starting stretches
        let w = wave(100);
        let s = SurfaceGeom::Nurbs(
            knotwork::construct::extrude(&w, DVec3::new(0.0, 0.0, 4.0)).unwrap(),
        );
        for c in [0.0, 0.21, -0.13] {
            let want = crossings_in_plane(&w, c);
            assert!(want.len() >= 90, "{}", want.len());
            let line = CurveGeom::Line(Line::new(DVec3::new(-1.0, c, 1.5), DVec3::X).unwrap());
            let CurveIntersection::Points(hits) =
                intersect_curve_piece(&line, (0.0, 101.0), &s, tol()).unwrap()
            else {
                panic!("no hits")
            };
            let got: Vec<f64> = hits.iter().map(|h| h.point.x).collect();
            assert_eq!(got.len(), want.len(), "y = {c}");
            for (g, w) in got.iter().zip(&want) {
                assert!((g - w).abs() <= 1e-9, "y = {c}: {g} vs {w}");
            }
            assert!(hits.iter().all(|h| !h.tangent));
        }
    }

    #[test]
    fn a_rational_circle_meets_a_plane_and_a_bspline_where_the_closed_form_says() {
        let r = 2.0;
        let c = CurveGeom::Nurbs(circle(&frame([0.0, 0.0, 0.0], [0.0, 0.0, 1.0]), r).unwrap());
        // the plane x = r / 2 crosses it at 60 degrees either side of the x axis
        let p = plane([r / 2.0, 0.0, 0.0], [1.0, 0.0, 0.0]);
        let CurveIntersection::Points(hits) =
            intersect_curve_piece(&c, (0.0, 1.0), &p, tol()).unwrap()
        else {
            panic!("no hits")
        };
        assert_eq!(hits.len(), 2);
        let h = r * (PI / 3.0).sin();
        for (hit, y) in hits.iter().zip([h, -h]) {
            assert!(
                (hit.point - DVec3::new(r / 2.0, y, 0.0)).length() <= TOL,
                "{hit:?}"
            );
        }
        // and the same plane as a B-spline surface, a bilinear patch
        let patch = knotwork::construct::bilinear(
            DVec3::new(r / 2.0, -5.0, -5.0),
            DVec3::new(r / 2.0, 5.0, -5.0),
            DVec3::new(r / 2.0, -5.0, 5.0),
            DVec3::new(r / 2.0, 5.0, 5.0),
        )
        .unwrap();
        let CurveIntersection::Points(again) =
            intersect_curve_piece(&c, (0.0, 1.0), &SurfaceGeom::Nurbs(patch), tol()).unwrap()
        else {
            panic!("no hits")
        };
        assert_eq!(again.len(), 2);
        for (a, b) in again.iter().zip(&hits) {
            assert!((a.point - b.point).length() <= TOL, "{a:?} vs {b:?}");
        }
    }

    #[test]
    fn a_root_on_a_starting_sample_is_one_exact_crossing() {
        // a degree-1 B-spline (the roots, not the line's closed form) meeting a sphere at
        // t = 1/2, where one of the search's samples lands, and again: |C(t) - c|^2 =
        // 4.5^2 is 65 t^2 - 74 t + 20.75 = 0, t = (74 -+ 9) / 130
        let line = CurveGeom::Nurbs(
            NurbsCurve3::new(
                1,
                vec![0.0, 0.0, 1.0, 1.0],
                vec![DVec3::new(5.0, 0.0, 0.0), DVec3::new(4.0, 0.0, 8.0)],
                None,
            )
            .unwrap(),
        );
        let ball = sphere([0.0, 0.0, 4.0], 4.5);
        let CurveIntersection::Points(hits) =
            intersect_curve_piece(&line, (0.0, 1.0), &ball, Tolerance::new(1e-7).unwrap()).unwrap()
        else {
            panic!("no hits")
        };
        assert_eq!(hits.len(), 2, "{hits:?}");
        for (h, t) in hits.iter().zip([65.0 / 130.0, 83.0 / 130.0]) {
            assert!((h.t - t).abs() <= 1e-12 && !h.tangent, "{h:?} vs {t}");
        }
    }

    #[test]
    fn a_line_past_a_bspline_patch_s_edge_does_not_meet_it() {
        // the patch's plane extends past its edge: the line crosses the plane there,
        // where the nearest point of the patch is on its edge and the sign flips
        let patch = knotwork::construct::bilinear(
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::new(0.0, 1.0, 0.0),
            DVec3::new(1.0, 1.0, 0.0),
        )
        .unwrap();
        let line = CurveGeom::Line(Line::new(DVec3::new(2.0, 0.5, -1.0), DVec3::Z).unwrap());
        let r =
            intersect_curve_piece(&line, (0.0, 2.0), &SurfaceGeom::Nurbs(patch), tol()).unwrap();
        assert_eq!(r, CurveIntersection::Empty);
    }
}
