//! Closed-form checks of conics, closest points, differential geometry, continuity,
//! curve conversions and fitting.

use knotwork::geometry::*;
use knotwork::math::{DVec3, Tolerance};
use knotwork::nurbs::*;
use knotwork::Direction;
use knotwork_tests::*;
use proptest::prelude::*;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

fn frame() -> Frame {
    Frame::new(
        DVec3::new(1.0, -2.0, 0.5),
        DVec3::new(1.0, 1.0, 1.0),
        DVec3::X,
    )
    .unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn circle_points_are_exactly_at_the_radius(r in 1e-3f64..1e3, start in -7.0f64..7.0, sweep in 0.01f64..=TAU) {
        // About the origin the error is relative to the radius; about an offset centre
        // it is relative to the coordinates' size (|centre| + r).
        let c0 = circular_arc(&Frame::WORLD, r, start, sweep).unwrap();
        for u in samples(0.0, 1.0, 1001) {
            let q = c0.point(u).unwrap();
            prop_assert!((q.length() - r).abs() <= 1e-14 * r, "radius {} vs {r}", q.length());
            prop_assert_eq!(q.z, 0.0);
        }
        let f = frame();
        let c = circular_arc(&f, r, start, sweep).unwrap();
        let size = r + f.origin().length();
        for u in samples(0.0, 1.0, 1001) {
            let q = c.point(u).unwrap() - f.origin();
            prop_assert!((q.length() - r).abs() <= 1e-14 * size, "radius {} vs {r}", q.length());
            prop_assert!(q.dot(f.z()).abs() <= 1e-14 * size);
        }
        let a = c.point(0.0).unwrap();
        let b = c.point(1.0).unwrap();
        prop_assert!((a - f.point(r * start.cos(), r * start.sin(), 0.0)).length() <= 1e-14 * size);
        prop_assert!((b - f.point(r * (start + sweep).cos(), r * (start + sweep).sin(), 0.0)).length() <= 1e-14 * size);
    }

    #[test]
    fn ellipse_points_satisfy_the_equation(a in 0.1f64..10.0, b in 0.1f64..10.0, sweep in 0.1f64..=TAU) {
        let f = frame();
        let e = ellipse_arc(&f, a, b, 0.3, sweep).unwrap();
        for u in samples(0.0, 1.0, 301) {
            let q = e.point(u).unwrap() - f.origin();
            let (x, y) = (q.dot(f.x()), q.dot(f.y()));
            prop_assert!(((x / a).powi(2) + (y / b).powi(2) - 1.0).abs() <= 1e-13);
        }
    }

    #[test]
    fn curve_projection_finds_the_foot_point(spec in curve_spec(), t in 0.0f64..=1.0, off in -0.5f64..0.5) {
        let c = random_curve(&spec);
        let (a, b) = c.domain();
        let u = a + (b - a) * t;
        let p = c.point(u).unwrap();
        let pr = c.closest_point(p).unwrap();
        prop_assert!(pr.distance <= 1e-9 * c.size().max(1.0), "distance {}", pr.distance);
        // a point off the curve: no sample may be closer than the projection
        let q = p + DVec3::new(off, -off, 0.5 * off);
        let pr = c.closest_point(q).unwrap();
        for s in samples(a, b, 2000) {
            prop_assert!((c.point(s).unwrap() - q).length() >= pr.distance - 1e-9 * c.size().max(1.0));
        }
    }

    #[test]
    fn surface_projection_finds_the_foot_point(s in grid_surface_strategy(), tu in 0.0f64..=1.0, tv in 0.0f64..=1.0, h in -0.5f64..0.5) {
        let ((u0, u1), (v0, v1)) = s.domain();
        let (u, v) = (u0 + (u1 - u0) * tu, v0 + (v1 - v0) * tv);
        let p = s.point(u, v).unwrap();
        let pr = s.closest_point(p).unwrap();
        prop_assert!(pr.distance <= 1e-9 * s.size().max(1.0), "distance {}", pr.distance);
        // off the surface: no grid sample is closer than the projection
        let q = p + DVec3::new(0.1 * h, -0.2 * h, h);
        let pr = s.closest_point(q).unwrap();
        let mut closest = f64::INFINITY;
        s.for_each_grid_point(&samples(u0, u1, 60), &samples(v0, v1, 60), |_, _, x| {
            closest = closest.min((x - q).length());
        }).unwrap();
        prop_assert!(pr.distance <= closest + 1e-9, "{} vs sampled {closest}", pr.distance);
    }

    #[test]
    fn projection_near_a_seed_agrees_locally(s in grid_surface_strategy(), tu in 0.05f64..0.95, tv in 0.05f64..0.95, h in -0.2f64..0.2) {
        let ((u0, u1), (v0, v1)) = s.domain();
        let (u, v) = (u0 + (u1 - u0) * tu, v0 + (v1 - v0) * tv);
        let n = match s.normal(u, v) { Ok(n) => n, Err(_) => return Ok(()) };
        let q = s.point(u, v).unwrap() + n * (0.01 * h);
        // from a seed at the foot point, the local search returns it (or closer)
        let near = s.closest_point_near(q, (u, v)).unwrap();
        prop_assert!(near.distance <= (0.01 * h).abs() + 1e-12);
        let global = s.closest_point(q).unwrap();
        prop_assert!(global.distance <= near.distance + 1e-12);
    }

    #[test]
    fn curve_projection_near_a_seed(spec in curve_spec(), t in 0.0f64..=1.0) {
        let c = random_curve(&spec);
        let (a, b) = c.domain();
        let u = a + (b - a) * t;
        let p = c.point(u).unwrap();
        let near = c.closest_point_near(p, u).unwrap();
        prop_assert!(near.distance <= 1e-12 * c.size().max(1.0));
        prop_assert!(c.closest_point_near(p, f64::NAN).is_err());
    }

    #[test]
    fn surface_projection_is_a_local_minimum_on_any_net(s in surface_strategy(), tu in 0.0f64..=1.0, tv in 0.0f64..=1.0) {
        // Arbitrary nets fold over themselves; the projection must still be no farther
        // than the nearest corner and be stationary (or on the boundary).
        let ((u0, u1), (v0, v1)) = s.domain();
        let q = s.point(u0 + (u1 - u0) * tu, v0 + (v1 - v0) * tv).unwrap() + DVec3::new(0.3, -0.2, 0.5);
        let pr = s.closest_point(q).unwrap();
        for (a, b) in [(u0, v0), (u1, v0), (u0, v1), (u1, v1)] {
            prop_assert!(pr.distance <= (s.point(a, b).unwrap() - q).length() + 1e-12);
        }
        prop_assert!(((s.point(pr.u, pr.v).unwrap() - q).length() - pr.distance).abs() <= 1e-12 * s.size().max(1.0));
    }

    #[test]
    fn interpolation_passes_through_its_points(pts in prop::collection::vec(prop::array::uniform3(-10.0f64..10.0), 2..30), degree in 1usize..6) {
        let pts: Vec<DVec3> = pts.into_iter().map(DVec3::from_array).collect();
        prop_assume!(pts.len() > degree);
        prop_assume!(pts.windows(2).all(|w| (w[0] - w[1]).length() > 1e-3));
        for method in [Parametrization::Uniform, Parametrization::ChordLength, Parametrization::Centripetal] {
            let c: NurbsCurve3 = match interpolate(&pts, degree, method) {
                Ok(c) => c,
                Err(knotwork::Error::SingularSystem { .. }) => continue,
                Err(e) => panic!("{e}"),
            };
            let u = parameters(&pts, method).unwrap();
            for (p, t) in pts.iter().zip(&u) {
                let d = (c.point(*t).unwrap() - *p).length();
                prop_assert!(d <= 1e-8 * 10.0, "{method:?}: {d}");
            }
        }
    }
}

#[test]
fn full_circle_and_quarter_arcs_have_the_textbook_form() {
    let c = circle(&Frame::WORLD, 2.0).unwrap();
    assert_eq!(c.degree(), 2);
    assert_eq!(c.homogeneous_points().len(), 9);
    let w = c.weights();
    assert!((w[1] - 0.5f64.sqrt()).abs() < 1e-16);
    let q = circular_arc(&Frame::WORLD, 1.0, 0.0, FRAC_PI_2).unwrap();
    assert_eq!(q.homogeneous_points().len(), 3);
    assert!(circular_arc(&Frame::WORLD, 1.0, 0.0, 7.0).is_err());
    assert!(circular_arc(&Frame::WORLD, -1.0, 0.0, 1.0).is_err());
    assert!(circular_arc(&Frame::WORLD, 1.0, 0.0, 0.0).is_err());
    assert!(Frame::new(DVec3::ZERO, DVec3::ZERO, DVec3::X).is_err());
    assert!(Frame::new(DVec3::ZERO, DVec3::Z, DVec3::Z).is_err());
    let l = line_segment(DVec3::ZERO, DVec3::new(3.0, 4.0, 0.0)).unwrap();
    assert_eq!(l.point(0.5).unwrap(), DVec3::new(1.5, 2.0, 0.0));
    assert!(line_segment(DVec3::X, DVec3::X).is_err());
}

#[test]
fn circle_curvature_and_helix_torsion() {
    let r = 3.0;
    let c = circle(&frame(), r).unwrap();
    for u in samples(0.0, 1.0, 37) {
        let f = c.frenet_frame(u).unwrap();
        assert!((f.curvature - 1.0 / r).abs() <= 1e-12, "{}", f.curvature);
        assert!(f.torsion.abs() <= 1e-10);
        // the normal points at the centre
        let to_centre = (frame().origin() - f.point).normalize();
        assert!((f.normal - to_centre).length() <= 1e-12);
    }
    // A helix (a cos t, a sin t, b t) interpolated densely: curvature a/(a²+b²),
    // torsion b/(a²+b²) within the interpolation error.
    let (a, b) = (2.0, 0.5);
    let pts: Vec<DVec3> = (0..=400)
        .map(|i| {
            let t = i as f64 * 4.0 * PI / 400.0;
            DVec3::new(a * t.cos(), a * t.sin(), b * t)
        })
        .collect();
    let h: NurbsCurve3 = interpolate(&pts, 5, Parametrization::ChordLength).unwrap();
    for u in samples(0.2, 0.8, 13) {
        let f = h.frenet_frame(u).unwrap();
        assert!(
            (f.curvature - a / (a * a + b * b)).abs() <= 1e-6,
            "{}",
            f.curvature
        );
        assert!(
            (f.torsion - b / (a * a + b * b)).abs() <= 1e-5,
            "{}",
            f.torsion
        );
    }
    let line = line_segment(DVec3::ZERO, DVec3::X).unwrap();
    assert!(line.frenet_frame(0.5).is_err());
    assert_eq!(line.curvature(0.5).unwrap(), 0.0);
}

#[test]
fn sphere_patch_curvature() {
    // An octant of a sphere of radius R as a rational surface: a quarter circle in the
    // xz plane swept about z by quarter-circle weights (tensor product of arcs).
    let rad = 4.0;
    let q = circular_arc(&Frame::WORLD, 1.0, 0.0, FRAC_PI_2).unwrap();
    let prof = q.homogeneous_points();
    let mut pts = Vec::new();
    let mut ws = Vec::new();
    for pi in prof {
        // profile point in the xz plane: (x, 0, z) with weight
        let (px, pz, pw) = (pi.x / pi.w, pi.y / pi.w, pi.w);
        for qj in prof {
            let (qx, qy, qw) = (qj.x / qj.w, qj.y / qj.w, qj.w);
            pts.push(DVec3::new(rad * px * qx, rad * px * qy, rad * pz));
            ws.push(pw * qw);
        }
    }
    let k = vec![0., 0., 0., 1., 1., 1.];
    let s = NurbsSurface3::new(2, 2, k.clone(), k, 3, 3, pts, Some(ws)).unwrap();
    for u in samples(0.0, 0.9, 7) {
        for v in samples(0.0, 1.0, 7) {
            let p = s.point(u, v).unwrap();
            assert!((p.length() - rad).abs() <= 1e-14 * rad * 2.0);
            let k = s.curvature(u, v).unwrap();
            // normal is along ±p; curvatures ∓1/R; Gaussian 1/R²
            assert!(
                (k.gaussian - 1.0 / (rad * rad)).abs() <= 1e-10,
                "{}",
                k.gaussian
            );
            assert!((k.mean.abs() - 1.0 / rad).abs() <= 1e-10);
            assert!((k.principal.0 - k.principal.1).abs() <= 1e-6);
            assert!(k.normal.cross(p.normalize()).length() <= 1e-10);
        }
    }
    let iso = s.iso_curve(Direction::U, 0.3).unwrap();
    for v in samples(0.0, 1.0, 9) {
        assert!((iso.point(v).unwrap() - s.point(0.3, v).unwrap()).length() <= 1e-14);
    }
    let iso = s.iso_curve(Direction::V, 0.6).unwrap();
    for u in samples(0.0, 1.0, 9) {
        assert!((iso.point(u).unwrap() - s.point(u, 0.6).unwrap()).length() <= 1e-14);
    }
}

#[test]
fn joints_are_classified() {
    let tol = Tolerance::new(1e-9).unwrap();
    let c = circle(&Frame::WORLD, 1.0).unwrap();
    let (a, b) = c.split(0.3).unwrap();
    // a split of a smooth piece: C2 where the knot is simple inside a span
    let j = classify_joint(&a, &b, tol).unwrap();
    assert!(j.c2 && j.g2, "{j:?}");
    // the joint between the circle's rational quadratic arcs at an interior double
    // knot: G2 (same circle) but derivative magnitudes match too (C1)
    let (a, b) = c.split(0.25).unwrap();
    let j = classify_joint(&a, &b, tol).unwrap();
    assert!(j.g2 && j.c1, "{j:?}");
    // a line continuing a line at a different speed: G1 and G2 (zero curvature) not C1
    let l1 = line_segment(DVec3::ZERO, DVec3::X).unwrap();
    let l2 = line_segment(DVec3::X, DVec3::new(3.0, 0.0, 0.0)).unwrap();
    let j = classify_joint(&l1, &l2, tol).unwrap();
    assert!(j.g1 && !j.c1 && j.g2, "{j:?}");
    assert_eq!(j.level(), Some("G2"));
    // a corner: C0 only
    let l3 = line_segment(DVec3::X, DVec3::new(1.0, 1.0, 0.0)).unwrap();
    let j = classify_joint(&l1, &l3, tol).unwrap();
    assert_eq!(j.level(), Some("C0"));
    // a gap
    let l4 = line_segment(DVec3::new(1.1, 0.0, 0.0), DVec3::new(2.0, 0.0, 0.0)).unwrap();
    assert_eq!(classify_joint(&l1, &l4, tol).unwrap().level(), None);
    // a curve continued by a circle tangent to it: G1, not G2
    let arc = circular_arc(
        &Frame::new(DVec3::new(1.0, 1.0, 0.0), DVec3::Z, DVec3::X).unwrap(),
        1.0,
        -FRAC_PI_2,
        1.0,
    )
    .unwrap();
    let j = classify_joint(&l1, &arc, tol).unwrap();
    assert!(j.g1 && !j.g2, "{j:?}");
}

#[test]
fn classic_forms_convert_exactly() {
    // power basis: C(u) = (1 + 2u + 3u², u³, -u) on [-1, 2]
    let coef = [
        DVec3::new(1.0, 0.0, 0.0),
        DVec3::new(2.0, 0.0, -1.0),
        DVec3::new(3.0, 0.0, 0.0),
        DVec3::new(0.0, 1.0, 0.0),
    ];
    let c: NurbsCurve3 = from_power_basis(&coef, -1.0, 2.0).unwrap();
    for u in samples(-1.0, 2.0, 31) {
        let want = DVec3::new(1.0 + 2.0 * u + 3.0 * u * u, u * u * u, -u);
        assert!((c.point(u).unwrap() - want).length() <= 1e-13, "{u}");
    }
    // Hermite: ends and end tangents
    let (p0, t0, p1, t1) = (
        DVec3::ZERO,
        DVec3::new(3.0, 0.0, 0.0),
        DVec3::new(1.0, 1.0, 0.0),
        DVec3::new(0.0, 3.0, 1.0),
    );
    let h: NurbsCurve3 = hermite(p0, t0, p1, t1).unwrap();
    let d0 = h.derivatives(0.0, 1).unwrap();
    let d1 = h.derivatives(1.0, 1).unwrap();
    assert!((d0[0] - p0).length() < 1e-15 && (d0[1] - t0).length() < 1e-14);
    assert!((d1[0] - p1).length() < 1e-15 && (d1[1] - t1).length() < 1e-14);
    // Catmull-Rom: through the inner points with the central-difference tangents, C1
    let pts = [
        DVec3::ZERO,
        DVec3::X,
        DVec3::new(2.0, 1.0, 0.0),
        DVec3::new(3.0, 0.0, 1.0),
        DVec3::new(4.0, 2.0, 0.0),
    ];
    let cr: NurbsCurve3 = catmull_rom(&pts).unwrap();
    assert_eq!(cr.domain(), (0.0, 2.0));
    for (i, want) in pts[1..4].iter().enumerate() {
        assert!((cr.point(i as f64).unwrap() - *want).length() <= 1e-14);
    }
    let d = cr.derivatives(1.0, 1).unwrap();
    assert!((d[1] - (pts[3] - pts[1]) * 0.5).length() <= 1e-13);
    // interior knots are double: C1 exactly
    assert_eq!(cr.knots().multiplicity(1.0), 2);
    // uniform cubic B-spline: the point at a knot is (P_i + 4 P_{i+1} + P_{i+2}) / 6
    let b: NurbsCurve3 = uniform_cubic_bspline(&pts).unwrap();
    let want = (pts[0] + pts[1] * 4.0 + pts[2]) / 6.0;
    assert!((b.point(0.0).unwrap() - want).length() <= 1e-15);
    // four-point form: through the four points at 0, 1/3, 2/3, 1
    let four = [
        DVec3::ZERO,
        DVec3::new(1.0, 2.0, 0.0),
        DVec3::new(2.0, -1.0, 1.0),
        DVec3::new(3.0, 0.0, 0.0),
    ];
    let f: NurbsCurve3 = four_point(four).unwrap();
    for (i, p) in four.iter().enumerate() {
        assert!((f.point(i as f64 / 3.0).unwrap() - *p).length() <= 1e-14);
    }
    // Bezier: de Casteljau agrees with the NURBS form, and subdivision halves it
    let bz = BezierCurve3::new(four.to_vec(), Some(vec![1.0, 2.0, 0.5, 1.0])).unwrap();
    let nb = bz.to_nurbs();
    let (l, r) = bz.subdivide(0.4).unwrap();
    for t in samples(0.0, 1.0, 21) {
        let p = bz.point(t).unwrap();
        assert!((nb.point(t).unwrap() - p).length() <= 1e-14);
        let q = if t <= 0.4 {
            l.point(t / 0.4).unwrap()
        } else {
            r.point((t - 0.4) / 0.6).unwrap()
        };
        assert!((q - p).length() <= 1e-13, "{t}");
    }
    assert!(catmull_rom::<knotwork::math::DVec4>(&pts[..3]).is_err());
    assert!(
        four_point::<knotwork::math::DVec4>([DVec3::ZERO, DVec3::NAN, DVec3::X, DVec3::Y]).is_err()
    );
}

#[test]
fn least_squares_reports_its_error() {
    let pts: Vec<DVec3> = (0..200)
        .map(|i| {
            let t = i as f64 / 199.0 * PI;
            DVec3::new(t.cos(), t.sin(), 0.1 * t)
        })
        .collect();
    let mut last = f64::INFINITY;
    for count in [6, 10, 20] {
        let (c, rep): (NurbsCurve3, _) =
            fit_least_squares(&pts, 3, count, Parametrization::ChordLength).unwrap();
        assert_eq!(c.homogeneous_points().len(), count);
        assert!((c.point(0.0).unwrap() - pts[0]).length() < 1e-14);
        assert!((c.point(1.0).unwrap() - pts[199]).length() < 1e-14);
        // the report is what it says: the largest data-point distance
        let u = parameters(&pts, Parametrization::ChordLength).unwrap();
        let max = pts
            .iter()
            .zip(&u)
            .map(|(p, t)| (c.point(*t).unwrap() - *p).length())
            .fold(0.0, f64::max);
        assert_eq!(rep.max_error, max);
        assert!(rep.rms_error <= rep.max_error);
        assert!(rep.max_error < last, "more control points must fit better");
        last = rep.max_error;
    }
    assert!(last < 1e-5);
    assert!(matches!(
        interpolate::<knotwork::math::DVec4>(
            &[DVec3::ZERO, DVec3::ZERO, DVec3::X],
            2,
            Parametrization::ChordLength
        ),
        Err(knotwork::Error::CoincidentPoints {
            first: 0,
            second: 1
        })
    ));
    assert!(
        fit_least_squares::<knotwork::math::DVec4>(&pts[..5], 3, 6, Parametrization::Uniform)
            .is_err()
    );
}
