//! Analytic pcurves (lines and angle-parametrized circles in uv): values and derivatives
//! against closed forms, reversal and reparametrization as exact identities, faces
//! trimmed by them with exact areas, watertight meshes and lossless JSON.

use knotwork::geometry::{Frame, Plane};
use knotwork::geometry::{Pcurve, SurfaceGeom};
use knotwork::math::{DVec2, DVec3, Tolerance};
use knotwork::tessellate;
use knotwork::tessellate::MeshOptions;
use knotwork::topology::faces;
use knotwork::topology::mass;
use knotwork::topology::Model;
use knotwork_io::json::{model_to_json, parse_model, Units};
use std::f64::consts::{PI, TAU};

#[test]
fn circle_values_derivatives_and_identities() {
    let c = Pcurve::circle(DVec2::new(1.0, 2.0), 0.5, 0.3, -2.0, (0.0, PI)).unwrap();
    for k in 0..=20 {
        let t = PI * k as f64 / 20.0;
        let a = 0.3 - 2.0 * t;
        let d = c.derivatives(t, 2).unwrap();
        let want = [
            DVec2::new(1.0 + 0.5 * a.cos(), 2.0 + 0.5 * a.sin()),
            DVec2::new(0.5 * 2.0 * a.sin(), -0.5 * 2.0 * a.cos()),
            DVec2::new(-0.5 * 4.0 * a.cos(), -0.5 * 4.0 * a.sin()),
        ];
        for i in 0..3 {
            assert!((d[i] - want[i]).length() < 1e-14, "order {i} at {t}");
        }
        // reversed: r(t) = c(a + b - t); reparametrized onto [10, 20] affinely
        let r = c.reversed();
        assert!((r.point(t).unwrap() - c.point(PI - t).unwrap()).length() < 1e-14);
        let s = c.reparametrized(10.0, 20.0).unwrap();
        assert!((s.point(10.0 + 10.0 * t / PI).unwrap() - c.point(t).unwrap()).length() < 1e-14);
    }
    assert!(c.point(PI + 0.1).is_err());
    assert!(Pcurve::circle(DVec2::ZERO, 0.0, 0.0, 1.0, (0.0, 1.0)).is_err());
    assert!(Pcurve::circle(DVec2::ZERO, 1.0, 0.0, 0.0, (0.0, 1.0)).is_err());
    assert!(Pcurve::line(DVec2::ZERO, DVec2::X, (1.0, 1.0)).is_err());
    let l = Pcurve::line(DVec2::new(1.0, 1.0), DVec2::new(2.0, -1.0), (0.0, 3.0)).unwrap();
    let lr = l.reversed().reparametrized(-1.0, 0.0).unwrap();
    assert!((lr.point(-1.0).unwrap() - l.point(3.0).unwrap()).length() < 1e-14);
    assert!((lr.point(0.0).unwrap() - l.point(0.0).unwrap()).length() < 1e-14);
}

/// A 4 x 3 plate in a tilted plane with a hole of radius 1 given as an angle-parametrized
/// clockwise circle.
fn plate() -> (Model, knotwork::topology::FaceId) {
    let mut m = Model::new(Tolerance::new(1e-9).unwrap());
    let plane = SurfaceGeom::Plane(Plane {
        frame: Frame::new(
            DVec3::new(1.0, 2.0, 3.0),
            DVec3::new(0.2, -0.1, 1.0),
            DVec3::X,
        )
        .unwrap(),
    });
    let c = [
        DVec2::ZERO,
        DVec2::new(4.0, 0.0),
        DVec2::new(4.0, 3.0),
        DVec2::new(0.0, 3.0),
    ];
    let outer: Vec<Pcurve> = (0..4)
        .map(|k| {
            let d = c[(k + 1) % 4] - c[k];
            Pcurve::line(c[k], d / d.length(), (0.0, d.length())).unwrap()
        })
        .collect();
    let hole = Pcurve::circle(DVec2::new(2.0, 1.5), 1.0, 0.0, -1.0, (0.0, TAU)).unwrap();
    let f = faces::add_trimmed_face_on(&mut m, plane, &[outer, vec![hole]]).unwrap();
    (m, f)
}

#[test]
fn faces_trimmed_by_analytic_pcurves() {
    let (m, f) = plate();
    let exact = 12.0 - PI;
    assert!((mass::face_area(&m, f).unwrap() - exact).abs() < 1e-12 * exact);
    for tol in [0.01, 0.001] {
        let mesh = tessellate::mesh_faces(&m, &[f], &MeshOptions::new(tol, 0.5).unwrap()).unwrap();
        let r = mesh.report(&m).unwrap();
        assert_eq!(r.edges_used_more, 0);
        // a disc with one hole: V - E + F = 0
        let e = (3 * r.triangles + r.edges_used_once) / 2;
        assert_eq!(r.vertices as i64 - e as i64 + r.triangles as i64, 0);
        // the inscribed hole polygon leaves the mesh a little larger than the face
        assert!(
            r.area > exact && r.area - exact < 2.0 * PI * tol,
            "{tol}: {}",
            r.area
        );
    }
    // a hole running the wrong way is reported, not fixed
    let mut m2 = Model::new(Tolerance::new(1e-9).unwrap());
    let plane = SurfaceGeom::Plane(Plane {
        frame: Frame::WORLD,
    });
    let outer = vec![Pcurve::circle(DVec2::ZERO, 3.0, 0.0, 1.0, (0.0, TAU)).unwrap()];
    let ccw_hole = vec![Pcurve::circle(DVec2::ZERO, 1.0, 0.0, 1.0, (0.0, TAU)).unwrap()];
    let e = faces::add_trimmed_face_on(&mut m2, plane, &[outer, ccw_hole])
        .unwrap_err()
        .to_string();
    assert!(e.contains("clockwise"), "{e}");
}

#[test]
fn analytic_pcurves_round_trip_through_json() {
    let (m, _) = plate();
    let text = model_to_json(&m, Units::Mm).unwrap();
    assert!(text.contains("circle_2d") && text.contains("line_2d"));
    let (back, _) = parse_model(&text, "plate.json").unwrap();
    assert_eq!(back, m);
}
