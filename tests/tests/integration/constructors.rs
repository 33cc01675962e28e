//! Surface constructors and analytic surfaces against closed forms, and their properties.

use knotwork::construct::*;
use knotwork::geometry::*;
use knotwork::math::DVec3;
use knotwork::nurbs::{NurbsCurve3, NurbsSurface3};
use knotwork::Error;
use knotwork_tests::*;
use proptest::prelude::*;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

fn grid(s: &NurbsSurface3, n: usize) -> Vec<(f64, f64, DVec3)> {
    let ((u0, u1), (v0, v1)) = s.domain();
    let mut out = Vec::new();
    for u in samples(u0, u1, n) {
        for v in samples(v0, v1, n) {
            out.push((u, v, s.point(u, v).unwrap()));
        }
    }
    out
}

fn tilted() -> Frame {
    Frame::new(
        DVec3::new(1.0, 2.0, -3.0),
        DVec3::new(0.3, -0.5, 1.0),
        DVec3::new(1.0, 1.0, 0.0),
    )
    .unwrap()
}

#[test]
fn revolving_a_circle_gives_a_torus() {
    let (big, r) = (10.0, 3.0);
    // the tube's circle in the xz plane, centred at (R, 0, 0)
    let prof = circle(
        &Frame::new(DVec3::new(big, 0.0, 0.0), DVec3::Y, DVec3::X).unwrap(),
        r,
    )
    .unwrap();
    let axis = Axis::new(DVec3::ZERO, DVec3::Z).unwrap();
    let s = revolve(&prof, &axis, TAU).unwrap();
    for (_, _, p) in grid(&s, 41) {
        let ring = DVec3::new(p.x, p.y, 0.0).normalize() * big;
        assert!(
            ((p - ring).length() - r).abs() <= 1e-14 * (big + r),
            "{}",
            (p - ring).length()
        );
    }
    let area = s.area().unwrap();
    let exact = 4.0 * PI * PI * big * r;
    assert!((area - exact).abs() <= 1e-9 * exact, "{area} vs {exact}");
}

#[test]
fn revolving_lines_gives_cylinders_and_cones() {
    let axis = Axis::new(DVec3::new(1.0, 1.0, 0.0), DVec3::new(0.0, 0.0, 2.0)).unwrap();
    let cyl = revolve(
        &line_segment(DVec3::new(4.0, 1.0, -1.0), DVec3::new(4.0, 1.0, 5.0)).unwrap(),
        &axis,
        TAU,
    )
    .unwrap();
    for (_, _, p) in grid(&cyl, 25) {
        let rad = DVec3::new(p.x - 1.0, p.y - 1.0, 0.0).length();
        assert!((rad - 3.0).abs() <= 1e-14 * 8.0);
    }
    let a = cyl.area().unwrap();
    assert!((a - 2.0 * PI * 3.0 * 6.0).abs() <= 1e-9 * a);
    // a cone frustum: radius 1 at z = 0 to 3 at z = 4; lateral area pi (r1 + r2) slant
    let cone = revolve(
        &line_segment(DVec3::new(2.0, 1.0, 0.0), DVec3::new(4.0, 1.0, 4.0)).unwrap(),
        &axis,
        TAU,
    )
    .unwrap();
    for (_, _, p) in grid(&cone, 25) {
        let rad = DVec3::new(p.x - 1.0, p.y - 1.0, 0.0).length();
        assert!((rad - (1.0 + 0.5 * p.z)).abs() <= 1e-14 * 8.0);
    }
    let a = cone.area().unwrap();
    let exact = PI * (1.0 + 3.0) * (4.0f64 + 16.0).sqrt();
    assert!((a - exact).abs() <= 1e-9 * exact, "{a} vs {exact}");
    // a partial revolution of a profile touching the axis: a spherical cap with a pole
    let quarter = circular_arc(
        &Frame::new(DVec3::new(1.0, 1.0, 0.0), DVec3::Y, DVec3::Z).unwrap(),
        2.0,
        0.0,
        FRAC_PI_2,
    )
    .unwrap();
    let cap = revolve(&quarter, &axis, PI).unwrap();
    for (_, _, p) in grid(&cap, 25) {
        assert!(((p - DVec3::new(1.0, 1.0, 0.0)).length() - 2.0).abs() <= 1e-14 * 4.0);
    }
    // half a hemisphere: area pi R^2
    let a = cap.area().unwrap();
    assert!((a - PI * 4.0).abs() <= 1e-9 * a, "{a}");
}

#[test]
fn revolve_rejects_bad_input() {
    let l = line_segment(DVec3::new(1.0, 0.0, 0.0), DVec3::new(1.0, 0.0, 1.0)).unwrap();
    assert!(matches!(
        Axis::new(DVec3::ZERO, DVec3::ZERO),
        Err(Error::ZeroLengthVector { .. })
    ));
    let axis = Axis::new(DVec3::ZERO, DVec3::Z).unwrap();
    for bad in [0.0, -1.0, 7.0, f64::NAN] {
        assert!(matches!(
            revolve(&l, &axis, bad),
            Err(Error::AngleOutOfRange { .. })
        ));
    }
    let on = line_segment(DVec3::ZERO, DVec3::Z).unwrap();
    assert!(matches!(
        revolve(&on, &axis, 1.0),
        Err(Error::ProfileOnAxis)
    ));
    let across = line_segment(DVec3::new(-1.0, 0.0, 0.0), DVec3::new(1.0, 0.0, 1.0)).unwrap();
    assert!(matches!(
        revolve(&across, &axis, 1.0),
        Err(Error::ProfileCrossesAxis { .. })
    ));
}

#[test]
fn extrusion_and_its_errors() {
    let c = circle(&Frame::WORLD, 2.0).unwrap();
    let s = extrude(&c, DVec3::new(0.0, 0.0, 5.0)).unwrap();
    let a = s.area().unwrap();
    assert!((a - 2.0 * PI * 2.0 * 5.0).abs() <= 1e-9 * a);
    for (u, v, p) in grid(&s, 11) {
        let q = c.point(u).unwrap() + DVec3::new(0.0, 0.0, 5.0 * v);
        assert!((p - q).length() <= 1e-14 * 8.0);
    }
    // oblique extrusion: |C'(t) x d| = 2 sqrt(16 + 9 cos^2 t) for the circle of radius 2 in
    // the angle parameter, integrated independently of the NURBS form (an elliptic
    // integral; 2000-point Gauss rule)
    let s = extrude(&c, DVec3::new(3.0, 0.0, 4.0)).unwrap();
    let (x, w) = knotwork::math::gauss_legendre(200);
    let mut exact = 0.0;
    for k in 0..10 {
        let (lo, hi) = (TAU * k as f64 / 10.0, TAU * (k + 1) as f64 / 10.0);
        for (xi, wi) in x.iter().zip(&w) {
            let t = 0.5 * (lo + hi) + 0.5 * (hi - lo) * xi;
            exact += 0.5 * (hi - lo) * wi * 2.0 * (16.0 + 9.0 * t.cos().powi(2)).sqrt();
        }
    }
    assert!(
        (s.area().unwrap() - exact).abs() <= 1e-9 * exact,
        "{} vs {exact}",
        s.area().unwrap()
    );
    assert!(matches!(
        extrude(&c, DVec3::ZERO),
        Err(Error::ZeroLengthVector { .. })
    ));
    assert!(matches!(
        extrude(&c, DVec3::new(1.0, 1.0, 0.0)),
        Err(Error::ExtrusionInProfilePlane)
    ));
}

/// A surface, its u and v ranges, and the area of that part.
type Case<'a> = (&'a dyn AnalyticSurface, (f64, f64), (f64, f64), f64);

#[test]
fn analytic_surfaces_convert_exactly() {
    let f = tilted();
    let cyl = Cylinder::new(f, 2.5).unwrap();
    let sph = Sphere::new(f, 3.0).unwrap();
    let tor = Torus::new(f, 5.0, 1.5).unwrap();
    let cone = Cone::new(f, 1.0, 0.4).unwrap();
    let plane = Plane { frame: f };
    let cases: Vec<Case> = vec![
        (&cyl, (0.0, TAU), (-1.0, 2.0), 2.0 * PI * 2.5 * 3.0),
        (&sph, (0.0, TAU), (-FRAC_PI_2, FRAC_PI_2), 4.0 * PI * 9.0),
        (&tor, (0.0, TAU), (0.0, TAU), 4.0 * PI * PI * 5.0 * 1.5),
        (&plane, (-1.0, 2.0), (0.5, 3.0), 3.0 * 2.5),
        // frustum from v = 0 to 2: radii 1 and 1 + 2 sin(0.4), slant 2
        (
            &cone,
            (0.0, TAU),
            (0.0, 2.0),
            PI * (2.0 + 2.0 * 0.4f64.sin()) * 2.0,
        ),
    ];
    for (s, ur, vr, area) in cases {
        let n = s.to_nurbs(ur, vr).unwrap();
        let a = n.area().unwrap();
        assert!((a - area).abs() <= 1e-9 * area, "{a} vs {area}");
        // every NURBS point lies on the analytic surface: its projection is itself
        for (_, _, p) in grid(&n, 15) {
            let d = analytic_distance(s, p, ur, vr);
            assert!(d <= 1e-13 * 10.0, "off by {d}");
        }
        // analytic derivatives against finite differences
        let (u, v) = (0.5 * (ur.0 + ur.1) + 0.1, 0.5 * (vr.0 + vr.1) + 0.05);
        let d = s.derivatives2(u, v);
        let h = 1e-6;
        let fu = (s.point(u + h, v) - s.point(u - h, v)) / (2.0 * h);
        let fv = (s.point(u, v + h) - s.point(u, v - h)) / (2.0 * h);
        assert!((fu - d[1][0]).length() <= 1e-7 * d[1][0].length().max(1.0));
        assert!((fv - d[0][1]).length() <= 1e-7 * d[0][1].length().max(1.0));
        let fuu = (s.derivatives2(u + h, v)[1][0] - s.derivatives2(u - h, v)[1][0]) / (2.0 * h);
        let fuv = (s.derivatives2(u, v + h)[1][0] - s.derivatives2(u, v - h)[1][0]) / (2.0 * h);
        let fvv = (s.derivatives2(u, v + h)[0][1] - s.derivatives2(u, v - h)[0][1]) / (2.0 * h);
        assert!((fuu - d[2][0]).length() <= 1e-6 * d[2][0].length().max(1.0));
        assert!((fuv - d[1][1]).length() <= 1e-6 * d[1][1].length().max(1.0));
        assert!((fvv - d[0][2]).length() <= 1e-6 * d[0][2].length().max(1.0));
    }
    assert!(Cylinder::new(f, -1.0).is_err());
    assert!(Cone::new(f, 1.0, 0.0).is_err());
    assert!(Cone::new(f, 1.0, 1.7).is_err());
    assert!(Torus::new(f, 0.0, 1.0).is_err());
    assert!(sph.to_nurbs((0.0, 1.0), (-2.0, 0.0)).is_err());
    assert!(cone.to_nurbs((0.0, 1.0), (-10.0, 0.0)).is_err());
    assert!(cyl.to_nurbs((1.0, 0.0), (0.0, 1.0)).is_err());
}

/// Distance from `p` to the analytic surface, by dense sampling and Newton refinement of
/// the NURBS-independent analytic evaluation.
fn analytic_distance(s: &dyn AnalyticSurface, p: DVec3, ur: (f64, f64), vr: (f64, f64)) -> f64 {
    let mut best = (f64::INFINITY, 0.0, 0.0);
    for u in samples(ur.0, ur.1, 64) {
        for v in samples(vr.0, vr.1, 64) {
            let d = (s.point(u, v) - p).length();
            if d < best.0 {
                best = (d, u, v);
            }
        }
    }
    let (_, mut u, mut v) = best;
    for _ in 0..50 {
        let d = s.derivatives2(u, v);
        let r = d[0][0] - p;
        let (su, sv) = (d[1][0], d[0][1]);
        let (a, b, c) = (
            su.dot(su) + r.dot(d[2][0]),
            su.dot(sv) + r.dot(d[1][1]),
            sv.dot(sv) + r.dot(d[0][2]),
        );
        let (f, g) = (su.dot(r), sv.dot(r));
        let det = a * c - b * b;
        if det.abs() < 1e-300 {
            break;
        }
        u = (u - (f * c - g * b) / det).clamp(ur.0, ur.1);
        v = (v - (g * a - f * b) / det).clamp(vr.0, vr.1);
    }
    (s.point(u, v) - p).length()
}

#[test]
fn coons_patches_interpolate_their_boundaries() {
    let c0 = interpolate_curve(
        &[
            DVec3::ZERO,
            DVec3::new(1.0, 0.2, 0.3),
            DVec3::new(2.0, 0.0, 0.0),
            DVec3::new(3.0, -0.1, 0.5),
        ],
        3,
    );
    let c1 = interpolate_curve(
        &[
            DVec3::new(0.0, 2.0, 0.0),
            DVec3::new(1.5, 2.3, -0.4),
            DVec3::new(3.0, 2.0, 0.2),
        ],
        2,
    );
    let d0 = interpolate_curve(
        &[
            DVec3::ZERO,
            DVec3::new(-0.2, 1.0, 0.5),
            DVec3::new(0.0, 2.0, 0.0),
        ],
        2,
    );
    let d1 = interpolate_curve(
        &[
            DVec3::new(3.0, -0.1, 0.5),
            DVec3::new(3.3, 0.7, 0.1),
            DVec3::new(3.1, 1.4, 0.0),
            DVec3::new(3.0, 2.0, 0.2),
        ],
        3,
    );
    let s = coons(&c0, &c1, &d0, &d1, tol(1e-12)).unwrap();
    for t in samples(0.0, 1.0, 101) {
        let on = |c: &NurbsCurve3, t: f64| {
            let (a, b) = c.domain();
            c.point((a * (1.0 - t) + b * t).min(b)).unwrap()
        };
        assert!((s.point(t, 0.0).unwrap() - on(&c0, t)).length() <= 1e-12);
        assert!((s.point(t, 1.0).unwrap() - on(&c1, t)).length() <= 1e-12);
        assert!((s.point(0.0, t).unwrap() - on(&d0, t)).length() <= 1e-12);
        assert!((s.point(1.0, t).unwrap() - on(&d1, t)).length() <= 1e-12);
    }
    let shifted = d1.map_points(|p| p + DVec3::new(0.0, 0.0, 1e-3)).unwrap();
    assert!(matches!(
        coons(&c0, &c1, &d0, &shifted, tol(1e-9)),
        Err(Error::CornerMismatch { .. })
    ));
    let rational = circular_arc(&Frame::WORLD, 1.0, 0.0, 1.0).unwrap();
    assert!(matches!(
        coons(&rational, &c1, &d0, &d1, tol(1e-9)),
        Err(Error::Unsupported { .. })
    ));
    // a bilinear patch is the Coons patch of its straight edges
    let (p00, p10, p01, p11) = (DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::new(1.0, 1.0, 1.0));
    let b = bilinear(p00, p10, p01, p11).unwrap();
    let l = |a, b| line_segment(a, b).unwrap();
    let cb = coons(
        &l(p00, p10),
        &l(p01, p11),
        &l(p00, p01),
        &l(p10, p11),
        tol(1e-12),
    )
    .unwrap();
    assert!(surface_deviation(&b, &cb, 17) <= 1e-15);
}

fn tol(t: f64) -> knotwork::math::Tolerance {
    knotwork::math::Tolerance::new(t).unwrap()
}

fn interpolate_curve(pts: &[DVec3], degree: usize) -> NurbsCurve3 {
    knotwork::nurbs::interpolate(pts, degree, knotwork::nurbs::Parametrization::ChordLength)
        .unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn ruled_surfaces_contain_both_curves(a in curve_spec(), b in curve_spec()) {
        let (c0, c1) = (random_curve(&a), random_curve(&b));
        let s = ruled(&c0, &c1).unwrap();
        let tol = 1e-12 * s.size().max(1.0);
        for (c, v) in [(&c0, 0.0), (&c1, 1.0)] {
            let (lo, hi) = c.domain();
            for t in samples(0.0, 1.0, 200) {
                let want = c.point((lo * (1.0 - t) + hi * t).min(hi)).unwrap();
                prop_assert!((s.point(t, v).unwrap() - want).length() <= tol);
            }
        }
    }

    #[test]
    fn constructors_commute_with_affine_maps(a in curve_spec(), b in curve_spec(), ang in 0.0f64..6.0, sweep in 0.1f64..=TAU) {
        let m = glam::DAffine3::from_scale_rotation_translation(
            DVec3::splat(1.7),
            glam::DQuat::from_axis_angle(DVec3::new(1.0, -2.0, 0.5).normalize(), ang),
            DVec3::new(3.0, -1.0, 2.0),
        );
        let (c0, c1) = (random_curve(&a), random_curve(&b));
        let (t0, t1) = (c0.transformed(&m).unwrap(), c1.transformed(&m).unwrap());
        let check = |s: &NurbsSurface3, t: &NurbsSurface3| -> bool {
            let tol = 1e-11 * t.size().max(1.0);
            grid(s, 9).iter().all(|(u, v, p)| (m.transform_point3(*p) - t.point(*u, *v).unwrap()).length() <= tol)
        };
        prop_assert!(check(&ruled(&c0, &c1).unwrap(), &ruled(&t0, &t1).unwrap()));
        let d = DVec3::new(0.3, 0.2, 1.0);
        if let (Ok(s), Ok(t)) = (extrude(&c0, d), extrude(&t0, m.transform_vector3(d))) {
            prop_assert!(check(&s, &t));
        }
        let axis = Axis::new(DVec3::new(20.0, 0.0, 0.0), DVec3::new(0.0, 1.0, 0.2)).unwrap();
        let taxis = Axis::new(m.transform_point3(axis.origin()), m.transform_vector3(axis.direction())).unwrap();
        if let (Ok(s), Ok(t)) = (revolve(&c0, &axis, sweep), revolve(&t0, &taxis, sweep)) {
            prop_assert!(check(&s, &t));
        }
    }

    #[test]
    fn coons_and_lofts_commute_with_similarities(pts in prop::collection::vec(prop::array::uniform3(-1.0f64..1.0), 8), ang in 0.0f64..6.0) {
        let m = glam::DAffine3::from_scale_rotation_translation(
            DVec3::splat(0.8),
            glam::DQuat::from_axis_angle(DVec3::new(0.3, 1.0, -0.2).normalize(), ang),
            DVec3::new(-2.0, 5.0, 1.0),
        );
        let p = |i: usize, base: DVec3| base + DVec3::from_array(pts[i]) * 0.3;
        let (c00, c10, c01, c11) = (DVec3::ZERO, DVec3::new(4.0, 0.0, 0.0), DVec3::new(0.0, 3.0, 0.0), DVec3::new(4.0, 3.0, 0.5));
        let edge = |a: DVec3, b: DVec3, i: usize| interpolate_curve(&[a, p(i, a * 0.6 + b * 0.4), p(i + 1, a * 0.3 + b * 0.7), b], 3);
        let (v0, v1, u0, u1) = (edge(c00, c10, 0), edge(c01, c11, 2), edge(c00, c01, 4), edge(c10, c11, 6));
        let t = |c: &NurbsCurve3| c.transformed(&m).unwrap();
        let s = coons(&v0, &v1, &u0, &u1, tol(1e-9)).unwrap();
        let st = coons(&t(&v0), &t(&v1), &t(&u0), &t(&u1), tol(1e-9)).unwrap();
        let close = |a: &NurbsSurface3, b: &NurbsSurface3| grid(a, 9).iter().all(|(u, v, q)| (m.transform_point3(*q) - b.point(*u, *v).unwrap()).length() <= 1e-11 * 10.0);
        prop_assert!(close(&s, &st));
        // Coons boundaries, for random boundary curves
        for w in samples(0.0, 1.0, 21) {
            let on = |c: &NurbsCurve3| { let (a, b) = c.domain(); c.point((a * (1.0 - w) + b * w).min(b)).unwrap() };
            prop_assert!((s.point(w, 0.0).unwrap() - on(&v0)).length() <= 1e-12 * 10.0);
            prop_assert!((s.point(w, 1.0).unwrap() - on(&v1)).length() <= 1e-12 * 10.0);
            prop_assert!((s.point(0.0, w).unwrap() - on(&u0)).length() <= 1e-12 * 10.0);
            prop_assert!((s.point(1.0, w).unwrap() - on(&u1)).length() <= 1e-12 * 10.0);
        }
        let secs = [v0.clone(), v1.clone(), edge(c00 + DVec3::Z * 2.0, c10 + DVec3::Z * 2.0, 1)];
        let l = loft(&secs, 3, 1e-9).unwrap();
        let lt = loft(&secs.iter().map(t).collect::<Vec<_>>(), 3, 1e-9).unwrap();
        prop_assert!(close(&l, &lt));
    }

    #[test]
    fn revolved_points_are_at_exact_radii(spec in curve_spec(), sweep in 0.1f64..=TAU) {
        let c = random_curve(&spec).map_points(|p| p + DVec3::new(25.0, 0.0, 0.0)).unwrap();
        let axis = Axis::new(DVec3::ZERO, DVec3::Z).unwrap();
        let s = revolve(&c, &axis, sweep).unwrap();
        let (a, b) = c.domain();
        let size = s.size();
        for v in samples(a, b, 9) {
            let q = c.point(v).unwrap();
            let r = DVec3::new(q.x, q.y, 0.0).length();
            for u in samples(0.0, 1.0, 17) {
                let p = s.point(u, v).unwrap();
                prop_assert!((DVec3::new(p.x, p.y, 0.0).length() - r).abs() <= 1e-14 * size * 4.0);
                prop_assert!((p.z - q.z).abs() <= 1e-14 * size * 4.0);
            }
        }
    }
}

#[test]
fn closed_surfaces_enclose_their_volumes() {
    // the torus from revolving a circle (normals outward): 2 pi^2 R r^2
    let (big, r) = (10.0, 3.0);
    let prof = circle(
        &Frame::new(DVec3::new(big, 0.0, 0.0), DVec3::Y, DVec3::X).unwrap(),
        r,
    )
    .unwrap();
    let t = revolve(&prof, &Axis::new(DVec3::ZERO, DVec3::Z).unwrap(), TAU).unwrap();
    let d = t.derivatives(0.1, 0.1, 1).unwrap();
    let outward = d[1][0]
        .cross(d[0][1])
        .dot(d[0][0] - DVec3::new(d[0][0].x, d[0][0].y, 0.0).normalize() * big)
        > 0.0;
    let vol = t.volume_term().unwrap() * if outward { 1.0 } else { -1.0 };
    let exact = 2.0 * PI * PI * big * r * r;
    assert!((vol - exact).abs() <= 1e-9 * exact, "{vol} vs {exact}");
    // the sphere as one exact NURBS patch, shifted off the origin (the volume must not move)
    let s = Sphere::new(tilted(), 2.5)
        .unwrap()
        .to_nurbs((0.0, TAU), (-FRAC_PI_2, FRAC_PI_2))
        .unwrap();
    let vol = s.volume_term().unwrap().abs();
    let exact = 4.0 / 3.0 * PI * 2.5f64.powi(3);
    assert!((vol - exact).abs() <= 1e-9 * exact, "{vol} vs {exact}");
}
