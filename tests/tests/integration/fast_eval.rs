//! The allocation-free second-order evaluators tessellation uses agree with the general
//! derivative algorithms (A2.3 + A4.2 / A4.4) on random curves and surfaces.

use knotwork_tests::{curve_spec, random_curve, surface_strategy};
use proptest::prelude::*;

fn close(a: glam::DVec3, b: glam::DVec3, scale: f64) -> bool {
    (a - b).length() <= 1e-9 * scale.max(1.0)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn curve_second_order_matches(spec in curve_spec(), f in 0.0f64..=1.0) {
        let c = random_curve(&spec);
        let (a, b) = c.domain();
        let t = a + (b - a) * f;
        let want = c.derivatives(t, 2).unwrap();
        let got = c.derivatives2_clamped(t);
        let scale = want.iter().map(|p| p.length()).fold(0.0, f64::max);
        for k in 0..3 {
            prop_assert!(close(got[k], want[k], scale), "order {}: {} vs {}", k, got[k], want[k]);
        }
    }

    #[test]
    fn surface_second_order_matches(s in surface_strategy(), fu in 0.0f64..=1.0, fv in 0.0f64..=1.0) {
        let ((u0, u1), (v0, v1)) = s.domain();
        let (u, v) = (u0 + (u1 - u0) * fu, v0 + (v1 - v0) * fv);
        let want = s.derivatives(u, v, 2).unwrap();
        let got = s.derivatives2_clamped(u, v);
        let first = s.derivatives1_clamped(u, v);
        let scale = want.iter().flatten().map(|p| p.length()).fold(0.0, f64::max);
        for (k, l) in [(0, 0), (1, 0), (0, 1), (2, 0), (1, 1), (0, 2)] {
            prop_assert!(close(got[k][l], want[k][l], scale), "d{}{}: {} vs {}", k, l, got[k][l], want[k][l]);
        }
        for (k, l) in [(0, 0), (1, 0), (0, 1)] {
            prop_assert!(close(first[k][l], want[k][l], scale));
        }
    }
}
