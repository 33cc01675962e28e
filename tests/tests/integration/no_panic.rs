//! Bad input never panics: arbitrary numbers (NaN, infinities, huge counts) thrown at
//! every public constructor and operation give a value or a typed error.

use knotwork::geometry::*;
use knotwork::math::{DVec3, Tolerance};
use knotwork::nurbs::*;
use knotwork::Direction;
use knotwork_tests::*;
use proptest::prelude::*;

fn any_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => -10.0f64..10.0,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => Just(0.0),
        1 => Just(-0.0),
        1 => Just(1e308),
        1 => Just(f64::MIN_POSITIVE),
        1 => any::<f64>(),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn constructors_never_panic(
        degree in prop_oneof![0usize..10, Just(usize::MAX), Just(33usize)],
        knots in prop::collection::vec(any_f64(), 0..20),
        pts in prop::collection::vec(prop::array::uniform3(any_f64()), 0..12),
        weights in prop::option::of(prop::collection::vec(any_f64(), 0..12)),
        nu in prop_oneof![0usize..5, Just(usize::MAX)],
    ) {
        let p: Vec<DVec3> = pts.iter().map(|a| DVec3::from_array(*a)).collect();
        let _ = NurbsCurve3::new(degree, knots.clone(), p.clone(), weights.clone());
        let _ = KnotVector::new(knots.clone(), degree);
        let _ = KnotVector::for_control_points(knots.clone(), degree, p.len());
        let _ = KnotVector::clamped_uniform(degree, nu);
        let _ = KnotVector::uniform(degree, nu);
        let nv = if nu == 0 { 0 } else { p.len() / nu.max(1) };
        let _ = NurbsSurface3::new(degree, degree, knots.clone(), knots.clone(), nu, nv, p.clone(), weights.clone());
        let _ = BezierCurve3::new(p.clone(), weights.clone());
        let _ = interpolate::<knotwork::math::DVec4>(&p, degree, Parametrization::Centripetal);
        let _ = fit_least_squares::<knotwork::math::DVec4>(&p, degree, nu.min(20), Parametrization::ChordLength);
        let _ = catmull_rom::<knotwork::math::DVec4>(&p);
        let _ = uniform_cubic_bspline::<knotwork::math::DVec4>(&p);
        let _ = from_power_basis::<knotwork::math::DVec4>(&p, knots.first().copied().unwrap_or(0.0), knots.last().copied().unwrap_or(1.0));
        if p.len() >= 2 {
            let _ = hermite::<knotwork::math::DVec4>(p[0], p[1], p[0], p[1]);
            let _ = line_segment(p[0], p[1]);
            let _ = Frame::new(p[0], p[1], p[0]);
        }
        if let (Some(a), Some(b)) = (knots.first(), knots.last()) {
            let _ = circular_arc(&Frame::WORLD, *a, *b, *a);
            let _ = ellipse_arc(&Frame::WORLD, *a, *b, 0.0, *b);
            let _ = Tolerance::new(*a);
        }
    }

    #[test]
    fn operations_never_panic(spec in curve_spec(), x in any_f64(), y in any_f64(), k in 0usize..40) {
        let c = random_curve(&spec);
        let _ = c.point(x);
        let _ = c.derivatives(x, k);
        let _ = c.insert_knot(x, k);
        let _ = c.refine_knots(&[x, y]);
        let _ = c.refine_knots(&[y, x]);
        let _ = c.split(x);
        let _ = c.reparametrized(x, y);
        let _ = c.elevate_degree(k);
        let _ = c.closest_point(DVec3::new(x, y, 0.0));
        let _ = c.frenet_frame(x);
        let _ = c.curvature(x);
        let _ = c.unit_tangent(x);
        let _ = c.map_points(|p| p * x);
        for u in c.knots().interior_breakpoints() {
            if let Ok(t) = Tolerance::new(y.abs()) {
                let _ = c.remove_knot(u, k, t);
            }
        }
        let mut ev = c.evaluator();
        let _ = ev.point(x);
        let _ = ev.d2(x);
        let _ = ev.derivatives(x, k);
        let mut out = vec![DVec3::ZERO; 2];
        ev.points_into(&[x, y], &mut out);
        let mut out2 = vec![[DVec3::ZERO; 3]; 2];
        ev.d2_into(&[x, y], &mut out2);
        let _ = c.points_sorted(&[x, y]);
        if let Ok(t) = Tolerance::new(1e-9) {
            let _ = classify_joint(&c, &c.reversed(), t);
        }
    }

    #[test]
    fn surface_operations_never_panic(s in surface_strategy(), x in any_f64(), y in any_f64(), k in 0usize..40) {
        let _ = s.point(x, y);
        let _ = s.derivatives(x, y, k);
        let _ = s.normal(x, y);
        let _ = s.curvature(x, y);
        let _ = s.closest_point(DVec3::new(x, y, 1.0));
        for dir in [Direction::U, Direction::V] {
            let _ = s.insert_knot(dir, x, k);
            let _ = s.refine_knots(dir, &[x, y]);
            let _ = s.split(dir, x);
            let _ = s.elevate_degree(dir, k);
            let _ = s.iso_curve(dir, x);
            let _ = s.reparametrized(dir, x, y);
            if let Ok(t) = Tolerance::new(y.abs()) {
                let _ = s.remove_knot(dir, x, k, t);
            }
        }
        let _ = s.grid_points(&[x, y], &[y]);
        let _ = s.for_each_grid_normal(&[x], &[y], |_, _, _, _| {});
    }

    #[test]
    fn discontinuous_knots_are_handled(degree in 1usize..5, extra in 0usize..4, t in 0.1f64..0.9) {
        // an interior knot of multiplicity p + 1: the curve may jump there
        let count = 2 * (degree + 1) + extra;
        let mut knots = vec![0.0; degree + 1];
        let interior = count - degree - 1;
        for i in 0..interior {
            knots.push(if i <= degree { 0.5 } else { 0.5 + 0.1 * (i - degree) as f64 });
        }
        knots.extend(vec![2.0; degree + 1]);
        let pts: Vec<DVec3> = (0..count).map(|i| DVec3::new(i as f64, (i * i) as f64 * 0.1, 0.0)).collect();
        if let Ok(c) = NurbsCurve3::new(degree, knots, pts, None) {
            let _ = c.elevate_degree(1);
            let _ = c.bezier_segments();
            let _ = c.split(t);
            let _ = c.remove_knot(0.5, 1, Tolerance::new(1e-3).unwrap());
            let _ = c.closest_point(DVec3::new(1.0, 2.0, 3.0));
            if let Ok(segs) = c.bezier_segments() {
                // the pieces cover both sides of the jump exactly
                for seg in &segs {
                    let (a, b) = seg.domain();
                    for u in [a, 0.5 * (a + b)] {
                        prop_assert!((seg.point(u).unwrap() - c.point(u).unwrap()).length() <= 1e-12 * c.size());
                    }
                }
            }
            if let Ok(e) = c.elevate_degree(1) {
                // away from the jump, the geometry is the same
                for u in [0.25, 1.5] {
                    prop_assert!((e.point(u).unwrap() - c.point(u).unwrap()).length() <= 1e-9 * c.size());
                }
            }
        }
    }
}
