//! JSON geometry documents read back bit for bit.

use knotwork::math::{DVec2, DVec3};
use knotwork::nurbs::NurbsCurve2;
use knotwork_io::json::{parse_geometry, to_json, Geometry};
use knotwork_tests::*;
use proptest::prelude::*;

fn bits_curve3(a: &knotwork::nurbs::NurbsCurve3, b: &knotwork::nurbs::NurbsCurve3) -> bool {
    a.degree() == b.degree()
        && a.knots().as_slice().iter().map(|x| x.to_bits()).eq(b
            .knots()
            .as_slice()
            .iter()
            .map(|x| x.to_bits()))
        && a.homogeneous_points()
            .iter()
            .zip(b.homogeneous_points())
            .all(|(p, q)| {
                p.to_array()
                    .iter()
                    .map(|x| x.to_bits())
                    .eq(q.to_array().iter().map(|x| x.to_bits()))
            })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn curves_round_trip_bit_exact(spec in curve_spec(), scale in prop_oneof![Just(1.0), Just(1e-300), Just(1e300), Just(-1.0 / 3.0)]) {
        let c = random_curve(&spec).map_points(|p| p * scale).unwrap();
        let g = Geometry::Curve3(c.clone());
        let back = parse_geometry(&to_json(&g), "rt.json").unwrap();
        match back {
            Geometry::Curve3(d) => {
                // Cartesian points and weights are what the document holds; a curve read
                // from a document keeps them as given, so its homogeneous form rebuilds
                // bit for bit as well.
                prop_assert!(bits_curve3(&c, &d));
                for (p, q) in c.control_points().iter().zip(d.control_points()) {
                    prop_assert_eq!(p.to_array().map(f64::to_bits), q.to_array().map(f64::to_bits));
                }
                for (p, q) in c.weights().iter().zip(d.weights()) {
                    prop_assert_eq!(p.to_bits(), q.to_bits());
                }
            }
            other => prop_assert!(false, "read back as {other:?}"),
        }
        // A computed curve (refined) writes the control points it reports; reading them
        // back gives the same reported points and weights, bit for bit.
        let (a, b) = c.domain();
        let r = c.refine_knots(&[a + 0.37 * (b - a)]).unwrap();
        let Geometry::Curve3(rr) = parse_geometry(&to_json(&Geometry::Curve3(r.clone())), "r.json").unwrap() else {
            panic!("not a curve")
        };
        for (p, q) in r.control_points().iter().zip(rr.control_points()) {
            prop_assert_eq!(p.to_array().map(f64::to_bits), q.to_array().map(f64::to_bits));
        }
        prop_assert_eq!(r, rr);
    }

    #[test]
    fn surfaces_round_trip_bit_exact(s in surface_strategy()) {
        let g = Geometry::Surface(s.clone());
        let back = parse_geometry(&to_json(&g), "rt.json").unwrap();
        let Geometry::Surface(t) = back else { panic!("not a surface") };
        prop_assert_eq!((s.count_u(), s.count_v()), (t.count_u(), t.count_v()));
        for i in 0..s.count_u() {
            for j in 0..s.count_v() {
                prop_assert_eq!(s.control_point(i, j).to_array().map(f64::to_bits), t.control_point(i, j).to_array().map(f64::to_bits));
                prop_assert_eq!(s.weight(i, j).to_bits(), t.weight(i, j).to_bits());
            }
        }
        prop_assert_eq!(s.knots_u(), t.knots_u());
        prop_assert_eq!(s.knots_v(), t.knots_v());
    }

    #[test]
    fn plane_curves_round_trip(pts in prop::collection::vec(prop::array::uniform2(-1e6f64..1e6), 3..9)) {
        let n = pts.len();
        let mut k = vec![0.0; 3];
        k.extend((1..n - 2).map(|i| i as f64 / (n - 2) as f64));
        k.extend([1.0; 3]);
        let c = NurbsCurve2::new(2, k, pts.iter().map(|p| DVec2::from_array(*p)).collect(), None).unwrap();
        let back = parse_geometry(&to_json(&Geometry::Curve2(c.clone())), "rt.json").unwrap();
        prop_assert_eq!(back, Geometry::Curve2(c));
    }
}

#[test]
fn awkward_numbers_survive() {
    for v in [
        0.1,
        1.0 / 3.0,
        f64::MIN_POSITIVE,
        5e-324,
        f64::MAX,
        -0.0,
        123456789.12345679,
        2f64.powi(60) + 1.0,
    ] {
        let c = knotwork::nurbs::NurbsCurve3::new(
            1,
            vec![0.0, 0.0, 1.0, 1.0],
            vec![DVec3::splat(v), DVec3::new(v, 1.0, 2.0)],
            None,
        )
        .unwrap();
        let back = parse_geometry(&to_json(&Geometry::Curve3(c.clone())), "a.json").unwrap();
        let Geometry::Curve3(d) = back else { panic!() };
        assert_eq!(d.control_points()[0].x.to_bits(), v.to_bits(), "{v:e}");
    }
}
