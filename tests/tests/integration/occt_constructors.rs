//! Constructors and analytic surfaces against OpenCascade (fixtures written by
//! `tests/reference/generate.py`): Geom_* analytic surfaces, Geom_SurfaceOfRevolution,
//! GeomFill ruled and Coons surfaces, Geom_SurfaceOfLinearExtrusion, BRepGProp areas.

use knotwork::construct::*;
use knotwork::geometry::*;
use knotwork::math::DVec3;
use knotwork::nurbs::NurbsCurve3;
use serde_json::Value;

fn fixture(name: &str) -> Value {
    let path = format!("{}/reference/fixtures/{name}", env!("CARGO_MANIFEST_DIR"));
    serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap()
}
fn f(v: &Value) -> f64 {
    v.as_f64().unwrap()
}
fn p3(v: &Value) -> DVec3 {
    let a: Vec<f64> = v.as_array().unwrap().iter().map(f).collect();
    DVec3::new(a[0], a[1], a[2])
}
fn curve(v: &Value) -> NurbsCurve3 {
    NurbsCurve3::new(
        v["degree"].as_u64().unwrap() as usize,
        v["knots"].as_array().unwrap().iter().map(f).collect(),
        v["control_points"]
            .as_array()
            .unwrap()
            .iter()
            .map(p3)
            .collect(),
        Some(v["weights"].as_array().unwrap().iter().map(f).collect()),
    )
    .unwrap()
}
fn close(a: DVec3, b: DVec3, scale: f64, what: &str) {
    let s = scale.max(b.length()).max(1.0);
    assert!(
        (a - b).length() <= 1e-12 * s,
        "{what}: {a} vs OCCT {b} ({:e})",
        (a - b).length()
    );
}

#[test]
fn analytic_surfaces_match_occt() {
    let doc = fixture("analytic.json");
    let mut n = 0;
    for c in doc["cases"].as_array().unwrap() {
        let fr = &c["frame"];
        let frame = Frame::new(p3(&fr["origin"]), p3(&fr["z"]), p3(&fr["x"])).unwrap();
        assert!((frame.x() - p3(&fr["x"])).length() < 1e-15 * 4.0);
        let s: Box<dyn ParametricSurface> = match c["kind"].as_str().unwrap() {
            "plane" => Box::new(Plane { frame }),
            "cylinder" => Box::new(Cylinder::new(frame, f(&c["radius"])).unwrap()),
            "cone" => Box::new(Cone::new(frame, f(&c["radius"]), f(&c["semi_angle"])).unwrap()),
            "sphere" => Box::new(Sphere::new(frame, f(&c["radius"])).unwrap()),
            "torus" => Box::new(Torus::new(frame, f(&c["major"]), f(&c["minor"])).unwrap()),
            k => panic!("unknown kind {k}"),
        };
        for e in c["evaluations"].as_array().unwrap() {
            let (u, v) = (f(&e["u"]), f(&e["v"]));
            let d = s.derivatives2(u, v);
            let w = format!("{} seed {} ({u}, {v})", c["kind"], c["seed"]);
            let scale = 10.0;
            close(d[0][0], p3(&e["point"]), scale, &format!("{w} point"));
            close(d[1][0], p3(&e["du"]), scale, &format!("{w} du"));
            close(d[0][1], p3(&e["dv"]), scale, &format!("{w} dv"));
            close(d[2][0], p3(&e["duu"]), scale, &format!("{w} duu"));
            close(d[1][1], p3(&e["duv"]), scale, &format!("{w} duv"));
            close(d[0][2], p3(&e["dvv"]), scale, &format!("{w} dvv"));
            n += 1;
        }
    }
    assert!(n >= 250);
}

#[test]
fn revolution_matches_occt() {
    for c in fixture("revolution.json")["cases"].as_array().unwrap() {
        let prof = curve(&c["profile"]);
        let axis = Axis::new(p3(&c["axis"]["origin"]), p3(&c["axis"]["direction"])).unwrap();
        let angle = f(&c["angle"]);
        let s = revolve(&prof, &axis, angle).unwrap();
        let size = s.size();
        for e in c["evaluations"].as_array().unwrap() {
            // OCCT's u is the angle, ours a rational arc parameter: the point must lie on
            // our surface, on the same profile iso-curve
            let p = p3(&e["point"]);
            let pr = s.closest_point(p).unwrap();
            assert!(
                pr.distance <= 1e-12 * size,
                "seed {}: {:e}",
                c["seed"],
                pr.distance
            );
            let v = f(&e["v"]);
            assert!(
                (pr.v - v).abs() <= 1e-9 * (1.0 + v.abs()),
                "seed {}: v {} vs {v}",
                c["seed"],
                pr.v
            );
        }
        // BRepGProp's adaptive integration does not always reach the 1e-12 asked of it; it
        // reports the relative error it estimates, and that is the tolerance here
        let area = s.area().unwrap();
        let (occt, err) = (f(&c["area"]), f(&c["area_error"]));
        let tol = (2.0 * err).max(1e-9);
        assert!(
            (area - occt).abs() <= tol * occt,
            "seed {}: area {area} vs OCCT {occt} (±{err:e})",
            c["seed"]
        );
    }
}

#[test]
fn ruled_surfaces_match_occt() {
    for c in fixture("ruled.json")["cases"].as_array().unwrap() {
        let s = ruled(&curve(&c["c1"]), &curve(&c["c2"])).unwrap();
        let b: Vec<f64> = c["bounds"].as_array().unwrap().iter().map(f).collect();
        for e in c["evaluations"].as_array().unwrap() {
            // OCCT may weight the rulings differently (rational curves), so compare
            // geometry: its point lies on our ruling between C1(t) and C2(t)
            let t = (f(&e["u"]) - b[0]) / (b[1] - b[0]);
            let (a0, a1) = (s.point(t, 0.0).unwrap(), s.point(t, 1.0).unwrap());
            let p = p3(&e["point"]);
            let d = (p - a0).cross(a1 - a0).length() / (a1 - a0).length();
            let along = (p - a0).dot(a1 - a0) / (a1 - a0).length_squared();
            assert!(
                d <= 1e-12 * s.size(),
                "seed {}: {d:e} off the ruling",
                c["seed"]
            );
            assert!(
                (-1e-12..=1.0 + 1e-12).contains(&along),
                "seed {}: {along}",
                c["seed"]
            );
            // non-rational pairs: the same parametrization exactly
            if !s.is_rational() {
                let v = (f(&e["v"]) - b[2]) / (b[3] - b[2]);
                close(
                    s.point(t, v).unwrap(),
                    p,
                    s.size(),
                    &format!("seed {}", c["seed"]),
                );
            }
        }
    }
}

#[test]
fn extrusions_match_occt() {
    for c in fixture("extrusion.json")["cases"].as_array().unwrap() {
        let len = f(&c["length"]);
        let s = extrude(&curve(&c["curve"]), p3(&c["direction"]) * len).unwrap();
        for e in c["evaluations"].as_array().unwrap() {
            let (u, v) = (f(&e["u"]), f(&e["v"]) / len);
            let d = s.derivatives(u, v, 1).unwrap();
            let w = format!("seed {}", c["seed"]);
            close(d[0][0], p3(&e["point"]), s.size(), &w);
            close(d[1][0], p3(&e["du"]), s.size(), &w);
            close(d[0][1] / len, p3(&e["dv"]), s.size(), &w);
        }
        // BRepGProp misses these areas (by 0.05% to 14%, while estimating 1e-16 error):
        // the reference is the per-span Gauss integral over OCCT's own derivatives
        let (area, occt) = (s.area().unwrap(), f(&c["area_gauss"]));
        assert!(
            (area - occt).abs() <= 1e-9 * occt,
            "seed {}: {area} vs {occt}",
            c["seed"]
        );
    }
}

#[test]
fn coons_patches_match_occt() {
    for c in fixture("coons.json")["cases"].as_array().unwrap() {
        let tol = knotwork::math::Tolerance::new(1e-9).unwrap();
        let s = coons(
            &curve(&c["v0"]),
            &curve(&c["v1"]),
            &curve(&c["u0"]),
            &curve(&c["u1"]),
            tol,
        )
        .unwrap();
        let b: Vec<f64> = c["bounds"].as_array().unwrap().iter().map(f).collect();
        let mut boundary = 0;
        for e in c["evaluations"].as_array().unwrap() {
            let (eu, ev) = (f(&e["u"]), f(&e["v"]));
            let on_edge = eu == b[0] || eu == b[1] || ev == b[2] || ev == b[3];
            if !on_edge {
                continue; // OCCT blends the control nets inside: another surface there
            }
            let (u, v) = ((eu - b[0]) / (b[1] - b[0]), (ev - b[2]) / (b[3] - b[2]));
            close(
                s.point(u, v).unwrap(),
                p3(&e["point"]),
                s.size(),
                &format!("seed {}", c["seed"]),
            );
            boundary += 1;
        }
        assert_eq!(boundary, 44);
    }
}

#[test]
fn lofts_match_occt() {
    for c in fixture("loft.json")["cases"].as_array().unwrap() {
        let secs: Vec<NurbsCurve3> = c["sections"]
            .as_array()
            .unwrap()
            .iter()
            .map(curve)
            .collect();
        let s = loft(&secs, 3, 1e-9).unwrap();
        let (area, occt) = (s.area().unwrap(), f(&c["area"]));
        let rel = (area - occt).abs() / occt;
        match c["kind"].as_str().unwrap() {
            // coaxial circles with linear radii: both are the frustum, known exactly
            "cone" => {
                let n = secs.len() as f64;
                let (r1, r2, h) = (1.0, 1.0 + 0.5 * (n - 1.0), 2.0 * (n - 1.0));
                let exact = std::f64::consts::PI * (r1 + r2) * (h * h + (r2 - r1).powi(2)).sqrt();
                assert!(
                    (area - exact).abs() <= 1e-12 * exact,
                    "seed {}: {area} vs {exact}",
                    c["seed"]
                );
                // BRepGProp is 1e-9 off the closed form here (while estimating 1e-16)
                assert!(rel <= 1e-8, "seed {}: {area} vs OCCT {occt}", c["seed"]);
            }
            // compatible, smoothly varying sections: OCCT approximates, knotwork interpolates
            // (both pass through every section), so the areas differ a little (measured
            // 5e-8 to 2e-5 relative)
            _ => assert!(
                rel <= 1e-4,
                "seed {}: {area} vs {occt} ({rel:e})",
                c["seed"]
            ),
        }
    }
}

#[test]
fn sweeps_match_occt_and_pappus() {
    for c in fixture("sweep.json")["cases"].as_array().unwrap() {
        let (spine, prof) = (curve(&c["spine"]), curve(&c["profile"]));
        let t = knotwork::math::Tolerance::new(1e-6).unwrap();
        let (s, rep) = sweep(&prof, &spine, FrameRule::RotationMinimizing, t).unwrap();
        assert!(rep.approximation.max_error <= 1e-6);
        // a tube of radius r about a spine of length L (curvature below 1/r): 2 pi r L
        let exact = std::f64::consts::TAU * f(&c["radius"]) * f(&c["spine_length"]);
        let area = s.area().unwrap();
        assert!(
            (area - exact).abs() <= 1e-6 * exact,
            "seed {}: {area} vs 2 pi r L {exact}",
            c["seed"]
        );
        // OCCT's pipe is an approximation too; where it is within 1e-5 of the closed form,
        // knotwork must be as well; where it is not (seed 18003: 2.8% over), knotwork must
        // be the closer of the two
        let occt = f(&c["area"]);
        if (occt - exact).abs() <= 1e-5 * exact {
            assert!(
                (area - occt).abs() <= 1e-5 * occt,
                "seed {}: {area} vs OCCT {occt}",
                c["seed"]
            );
        } else {
            assert!(
                (area - exact).abs() < (occt - exact).abs(),
                "seed {}",
                c["seed"]
            );
        }
    }
}
