//! Property tests of the NURBS core: the algebra that must hold for every valid spline.

use knotwork::math::{DVec3, Tolerance};
use knotwork::nurbs::{basis_functions, KnotVector, NurbsCurve3};
use knotwork::Direction;
use knotwork_tests::*;
use proptest::prelude::*;

const SAMPLES: usize = 1000;

fn rel(c: &NurbsCurve3) -> f64 {
    1e-12 * c.size().max(1.0)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn basis_is_a_partition_of_unity(spec in curve_spec(), t in 0.0f64..=1.0) {
        let c = random_curve(&spec);
        let k = c.knots();
        let (a, b) = k.domain();
        let u = a + (b - a) * t;
        let span = k.find_span(u);
        let mut n = vec![0.0; c.degree() + 1];
        basis_functions(k.as_slice(), span, u, c.degree(), &mut n);
        let sum: f64 = n.iter().sum();
        prop_assert!((sum - 1.0).abs() <= 1e-14, "sum {sum}");
        prop_assert!(n.iter().all(|&v| v >= -1e-15));
    }

    #[test]
    fn knot_insertion_keeps_the_curve(spec in curve_spec(), t in 0.01f64..0.99, r in 1usize..4) {
        let c = random_curve(&spec);
        let (a, b) = c.domain();
        let u = a + (b - a) * t;
        let s = c.knots().multiplicity(u);
        let r = r.min(c.degree() - s.min(c.degree()));
        prop_assume!(r > 0);
        let d = c.insert_knot(u, r).unwrap();
        prop_assert_eq!(d.homogeneous_points().len(), c.homogeneous_points().len() + r);
        prop_assert_eq!(d.knots().multiplicity(u), s + r);
        let dev = curve_deviation(&c, &d, SAMPLES);
        prop_assert!(dev <= rel(&c), "deviation {dev}");
    }

    #[test]
    fn knot_refinement_keeps_the_curve(spec in curve_spec(), ts in prop::collection::vec(0.0f64..=1.0, 1..20)) {
        let c = random_curve(&spec);
        let (a, b) = c.domain();
        let mut x: Vec<f64> = ts.iter().map(|t| a + (b - a) * t).collect();
        x.sort_by(f64::total_cmp);
        match c.refine_knots(&x) {
            Ok(d) => {
                prop_assert_eq!(d.homogeneous_points().len(), c.homogeneous_points().len() + x.len());
                let dev = curve_deviation(&c, &d, SAMPLES);
                prop_assert!(dev <= rel(&c), "deviation {dev}");
            }
            // Only a multiplicity overflow may refuse the refinement.
            Err(e) => prop_assert!(matches!(e, knotwork::Error::KnotMultiplicityTooHigh { .. }), "{e}"),
        }
    }

    #[test]
    fn degree_elevation_keeps_the_curve(spec in curve_spec(), by in 1usize..4) {
        let c = random_curve(&spec);
        let d = c.elevate_degree(by).unwrap();
        prop_assert_eq!(d.degree(), c.degree() + by);
        prop_assert_eq!(d.domain(), c.domain());
        let dev = curve_deviation(&c, &d, SAMPLES);
        prop_assert!(dev <= rel(&c), "deviation {dev}");
    }

    #[test]
    fn inserted_knot_can_be_removed(spec in curve_spec(), t in 0.05f64..0.95) {
        let c = random_curve(&spec);
        let (a, b) = c.domain();
        let u = a + (b - a) * t;
        prop_assume!(c.knots().multiplicity(u) == 0);
        let d = c.insert_knot(u, 1).unwrap();
        let (e, removed) = d.remove_knot(u, 1, Tolerance::new(1e-9 * c.size().max(1.0)).unwrap()).unwrap();
        prop_assert_eq!(removed, 1);
        prop_assert_eq!(e.homogeneous_points().len(), c.homogeneous_points().len());
        let dev = curve_deviation(&c, &e, SAMPLES);
        prop_assert!(dev <= rel(&c), "deviation {dev}");
    }

    #[test]
    fn removal_that_succeeds_stays_within_tolerance(spec in curve_spec()) {
        let c = random_curve(&spec);
        let tol = 0.05;
        for u in c.knots().interior_breakpoints() {
            if let Ok((d, _)) = c.remove_knot(u, 1, Tolerance::new(tol).unwrap()) {
                let dev = curve_deviation(&c, &d, SAMPLES);
                prop_assert!(dev <= tol * (1.0 + 1e-9), "deviation {dev} above {tol}");
            }
        }
    }

    #[test]
    fn split_pieces_follow_the_curve(spec in curve_spec(), t in 0.01f64..0.99) {
        let c = random_curve(&spec);
        let (a, b) = c.domain();
        let u = a + (b - a) * t;
        let (l, r) = c.split(u).unwrap();
        prop_assert_eq!(l.domain(), (a, u));
        prop_assert_eq!(r.domain(), (u, b));
        for s in samples(a, u, 200) {
            prop_assert!((l.point(s).unwrap() - c.point(s).unwrap()).length() <= rel(&c));
        }
        for s in samples(u, b, 200) {
            prop_assert!((r.point(s).unwrap() - c.point(s).unwrap()).length() <= rel(&c));
        }
    }

    #[test]
    fn bezier_segments_cover_the_curve(spec in curve_spec()) {
        let c = random_curve(&spec);
        let segs = c.bezier_segments().unwrap();
        for s in &segs {
            prop_assert_eq!(s.homogeneous_points().len(), c.degree() + 1);
            let (a, b) = s.domain();
            for u in samples(a, b, 50) {
                prop_assert!((s.point(u).unwrap() - c.point(u).unwrap()).length() <= rel(&c));
            }
        }
    }

    #[test]
    fn reversal_and_reparametrization(spec in curve_spec(), t in 0.0f64..=1.0) {
        let c = random_curve(&spec);
        let (a, b) = c.domain();
        let u = a + (b - a) * t;
        let r = c.reversed();
        prop_assert!((r.point(a + b - u).unwrap() - c.point(u).unwrap()).length() <= rel(&c));
        let q = c.reparametrized(-2.0, 5.0).unwrap();
        let s = -2.0 + 7.0 * t;
        prop_assert!((q.point(s.min(5.0)).unwrap() - c.point(u).unwrap()).length() <= 1e-10 * c.size().max(1.0));
    }

    #[test]
    fn derivatives_match_finite_differences(spec in curve_spec(), t in 0.05f64..0.95) {
        let c = random_curve(&spec);
        let (a, b) = c.domain();
        let u = a + (b - a) * t;
        // stay inside one span so the derivative is smooth around u
        let k = c.knots();
        let span = k.find_span(u);
        let (lo, hi) = (k.as_slice()[span], k.as_slice()[span + 1]);
        let h = 1e-5 * (hi - lo);
        prop_assume!(u - h > lo && u + h < hi);
        let d = c.derivatives(u, 2).unwrap();
        let (pm, pp) = (c.point(u - h).unwrap(), c.point(u + h).unwrap());
        let fd1 = (pp - pm) / (2.0 * h);
        let scale = d[1].length().max(1.0);
        prop_assert!((fd1 - d[1]).length() <= 1e-5 * scale, "{fd1} vs {}", d[1]);
        let d1m = c.derivatives(u - h, 1).unwrap()[1];
        let d1p = c.derivatives(u + h, 1).unwrap()[1];
        let fd2 = (d1p - d1m) / (2.0 * h);
        prop_assert!((fd2 - d[2]).length() <= 1e-5 * d[2].length().max(scale), "{fd2} vs {}", d[2]);
    }

    #[test]
    fn evaluator_matches_direct_evaluation(spec in curve_spec()) {
        let c = random_curve(&spec);
        let (a, b) = c.domain();
        let us = samples(a, b, 300);
        let mut ev = c.evaluator();
        let mut batch = vec![DVec3::ZERO; us.len()];
        ev.points_into(&us, &mut batch);
        let mut d2 = vec![[DVec3::ZERO; 3]; us.len()];
        ev.d2_into(&us, &mut d2);
        for (i, &u) in us.iter().enumerate() {
            let direct = c.derivatives(u, 3).unwrap();
            let tol = 1e-9 * c.size().max(1.0);
            prop_assert!((ev.point(u).unwrap() - direct[0]).length() <= tol);
            prop_assert!((batch[i] - direct[0]).length() <= tol);
            let e = ev.derivatives(u, 3).unwrap();
            for k in 0..=2 {
                let s = direct[k].length().max(1.0);
                prop_assert!((d2[i][k] - direct[k]).length() <= 1e-7 * s, "order {k}: {} vs {}", d2[i][k], direct[k]);
                prop_assert!((e[k] - direct[k]).length() <= 1e-7 * s);
            }
        }
    }

    #[test]
    fn affine_maps_commute_with_evaluation(spec in curve_spec(), t in 0.0f64..=1.0, ang in 0.0f64..6.0, sh in -5.0f64..5.0) {
        let c = random_curve(&spec);
        let m = glam::DAffine3::from_scale_rotation_translation(
            DVec3::new(2.0, 0.5, 1.5),
            glam::DQuat::from_axis_angle(DVec3::new(1.0, 2.0, 3.0).normalize(), ang),
            DVec3::new(sh, -sh, 3.0),
        );
        let d = c.transformed(&m).unwrap();
        let (a, b) = c.domain();
        let u = a + (b - a) * t;
        let want = m.transform_point3(c.point(u).unwrap());
        prop_assert!((d.point(u).unwrap() - want).length() <= 1e-12 * d.size().max(1.0) * 4.0);
    }

    #[test]
    fn surfaces_are_affine_invariant(s in surface_strategy(), tu in 0.0f64..=1.0, tv in 0.0f64..=1.0, ang in 0.0f64..6.0) {
        let m = glam::DAffine3::from_scale_rotation_translation(
            DVec3::new(0.5, 3.0, 1.0),
            glam::DQuat::from_axis_angle(DVec3::new(-1.0, 2.0, 0.5).normalize(), ang),
            DVec3::new(1.0, -7.0, 3.0),
        );
        let t = s.transformed(&m).unwrap();
        let ((u0, u1), (v0, v1)) = s.domain();
        let (u, v) = (u0 + (u1 - u0) * tu, v0 + (v1 - v0) * tv);
        let want = m.transform_point3(s.point(u, v).unwrap());
        prop_assert!((t.point(u, v).unwrap() - want).length() <= 1e-12 * t.size().max(1.0) * 4.0);
    }

    #[test]
    fn surface_operations_keep_the_surface(s in surface_strategy(), t in 0.05f64..0.95) {
        let size = 1e-12 * s.size().max(1.0);
        for dir in [Direction::U, Direction::V] {
            let kv = if dir == Direction::U { s.knots_u() } else { s.knots_v() };
            let (a, b) = kv.domain();
            let u = a + (b - a) * t;
            if kv.multiplicity(u) < kv.degree() {
                let d = s.insert_knot(dir, u, 1).unwrap();
                prop_assert!(surface_deviation(&s, &d, 32) <= size);
                let (e, n) = d.remove_knot(dir, u, 1, Tolerance::new(1e-9).unwrap()).unwrap();
                prop_assert_eq!(n, 1);
                prop_assert!(surface_deviation(&s, &e, 32) <= size);
            }
            let r = s.refine_knots(dir, &[a + (b - a) * 0.3, u]);
            if let Ok(r) = r {
                prop_assert!(surface_deviation(&s, &r, 32) <= size);
            }
            if kv.is_clamped() {
                let e = s.elevate_degree(dir, 1).unwrap();
                prop_assert!(surface_deviation(&s, &e, 32) <= size);
            }
            let (l, rr) = s.split(dir, u).unwrap();
            let ((u0, _), (v0, _)) = l.domain();
            let ((_, u1), (_, v1)) = rr.domain();
            let _ = (u0, v0, u1, v1);
            let pick = |x: f64, y: f64| if dir == Direction::U { (x, y) } else { (y, x) };
            let (_, (c0, c1)) = if dir == Direction::U { s.domain() } else { let d = s.domain(); (d.1, d.0) };
            for w in samples(c0, c1, 7) {
                let (pu, pv) = pick(a + (u - a) * 0.5, w);
                prop_assert!((l.point(pu, pv).unwrap() - s.point(pu, pv).unwrap()).length() <= size);
                let (pu, pv) = pick(u + (b - u) * 0.5, w);
                prop_assert!((rr.point(pu, pv).unwrap() - s.point(pu, pv).unwrap()).length() <= size);
            }
        }
    }

    #[test]
    fn bezier_patches_cover_the_surface(s in surface_strategy()) {
        let size = 1e-12 * s.size().max(1.0);
        for patch in s.bezier_patches().unwrap() {
            prop_assert_eq!(patch.count_u(), patch.degree_u() + 1);
            let ((a0, a1), (b0, b1)) = patch.domain();
            for (u, v) in [(a0, b0), (0.5 * (a0 + a1), 0.3 * b0 + 0.7 * b1), (a1, b1)] {
                prop_assert!((patch.point(u, v).unwrap() - s.point(u, v).unwrap()).length() <= size);
            }
        }
    }

    #[test]
    fn grid_evaluation_matches_pointwise(s in surface_strategy()) {
        let ((u0, u1), (v0, v1)) = s.domain();
        let us = samples(u0, u1, 13);
        let vs = samples(v0, v1, 11);
        let tol = 1e-12 * s.size().max(1.0);
        let mut count = 0;
        s.for_each_grid_point(&us, &vs, |a, b, p| {
            assert!((p - s.point(us[a], vs[b]).unwrap()).length() <= tol);
            count += 1;
        }).unwrap();
        prop_assert_eq!(count, 13 * 11);
        s.for_each_grid_normal(&us, &vs, |a, b, p, n| {
            assert!((p - s.point(us[a], vs[b]).unwrap()).length() <= tol);
            if let Ok(m) = s.normal(us[a], vs[b]) {
                if n != DVec3::ZERO { assert!((m - n).length() <= 1e-6, "{m} vs {n}"); }
            }
        }).unwrap();
    }
}

#[test]
fn bad_knot_vectors_get_typed_errors() {
    use knotwork::Error;
    let p = vec![DVec3::ZERO, DVec3::X, DVec3::Y];
    let e = NurbsCurve3::new(2, vec![0., 1., 1., 1.], p.clone(), None).unwrap_err();
    assert!(
        matches!(
            e,
            Error::KnotVectorTwoShort {
                expected: 6,
                found: 4
            }
        ),
        "{e}"
    );
    let e = NurbsCurve3::new(2, vec![0., 0., 0., 1., 1.], p.clone(), None).unwrap_err();
    assert!(matches!(e, Error::KnotCountMismatch { .. }), "{e}");
    let e = NurbsCurve3::new(0, vec![0., 1., 2.], p.clone(), None).unwrap_err();
    assert!(matches!(e, Error::DegreeZero));
    let e = NurbsCurve3::new(3, vec![0.; 7], p.clone(), None).unwrap_err();
    assert!(
        matches!(
            e,
            Error::TooFewControlPoints {
                degree: 3,
                count: 3
            }
        ),
        "{e}"
    );
    let e = NurbsCurve3::new(
        2,
        vec![0., 0., 0., 1., 1., 1.],
        p.clone(),
        Some(vec![1., 0., 1.]),
    )
    .unwrap_err();
    assert!(matches!(e, Error::InvalidWeight { index: 1, .. }), "{e}");
    let e = NurbsCurve3::new(
        2,
        vec![0., 0., 0., 1., 1., 1.],
        p.clone(),
        Some(vec![1., -2., 1.]),
    )
    .unwrap_err();
    assert!(matches!(e, Error::InvalidWeight { index: 1, .. }));
    let e = NurbsCurve3::new(
        2,
        vec![0., 0., 0., 1., 1., 1.],
        vec![DVec3::ZERO, DVec3::NAN, DVec3::Y],
        None,
    )
    .unwrap_err();
    assert!(matches!(e, Error::ControlPointNotFinite { index: 1 }));
    let e = NurbsCurve3::new(2, vec![0., 0., 0., f64::NAN, 1., 1.], p.clone(), None).unwrap_err();
    assert!(matches!(e, Error::KnotNotFinite { index: 3, .. }));
    let c = NurbsCurve3::new(2, vec![0., 0., 0., 1., 1., 1.], p, None).unwrap();
    assert!(matches!(
        c.point(1.5),
        Err(Error::ParameterOutOfDomain { .. })
    ));
    assert!(matches!(
        c.point(f64::NAN),
        Err(Error::ParameterNotFinite { .. })
    ));
    assert!(matches!(
        c.insert_knot(0.5, 3),
        Err(Error::InsertionExceedsDegree { .. })
    ));
    assert!(KnotVector::new(vec![0., 0., 1., 1.], 1).is_ok());
}
