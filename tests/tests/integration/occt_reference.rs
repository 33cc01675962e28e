//! knotwork against OpenCascade: the fixtures in `tests/reference/fixtures/` were written
//! by `tests/reference/generate.py` (OCP, pinned); `scripts/reference-check` regenerates
//! them live and compares. Every value here must agree to 1e-12 relative.

use knotwork::geometry::{circular_arc, Frame};
use knotwork::math::DVec3;
use knotwork::nurbs::{NurbsCurve3, NurbsSurface3};
use knotwork::Direction;
use serde_json::Value;

const REL: f64 = 1e-12;

fn fixture(name: &str) -> Value {
    let path = format!("{}/reference/fixtures/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn f(v: &Value) -> f64 {
    v.as_f64().expect("fixture numbers are numbers")
}
fn fs(v: &Value) -> Vec<f64> {
    v.as_array().expect("array").iter().map(f).collect()
}
fn p3(v: &Value) -> DVec3 {
    let a = fs(v);
    DVec3::new(a[0], a[1], a[2])
}

/// A fixture curve: flat knots, Cartesian control points, weights where it has them.
pub(crate) fn curve(v: &Value) -> NurbsCurve3 {
    let pts = v["control_points"]
        .as_array()
        .unwrap()
        .iter()
        .map(p3)
        .collect();
    NurbsCurve3::new(
        v["degree"].as_u64().unwrap() as usize,
        fs(&v["knots"]),
        pts,
        v.get("weights").map(fs),
    )
    .expect("the fixtures' curves are valid")
}

fn surface(v: &Value) -> NurbsSurface3 {
    let net: Vec<Vec<DVec3>> = v["control_points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r.as_array().unwrap().iter().map(p3).collect())
        .collect();
    let w: Vec<Vec<f64>> = v["weights"].as_array().unwrap().iter().map(fs).collect();
    NurbsSurface3::from_net(
        v["degree_u"].as_u64().unwrap() as usize,
        v["degree_v"].as_u64().unwrap() as usize,
        fs(&v["knots_u"]),
        fs(&v["knots_v"]),
        &net,
        Some(&w),
    )
    .expect("OCCT's surfaces are valid")
}

/// `|a - b| <= REL * scale`, with the scale at least 1 and at least `|b|`.
fn assert_close(a: DVec3, b: DVec3, scale: f64, what: &str) {
    let s = scale.max(b.length()).max(1.0);
    assert!(
        (a - b).length() <= REL * s,
        "{what}: {a} vs OCCT {b} (diff {:e}, scale {s})",
        (a - b).length()
    );
}

fn assert_same_curve(ours: &NurbsCurve3, occt: &Value, what: &str) {
    let o = curve(occt);
    assert_eq!(ours.degree(), o.degree(), "{what}: degree");
    assert_eq!(ours.knots().len(), o.knots().len(), "{what}: knot count");
    for (a, b) in ours.knots().as_slice().iter().zip(o.knots().as_slice()) {
        assert!(
            (a - b).abs() <= REL * b.abs().max(1.0),
            "{what}: knot {a} vs {b}"
        );
    }
    let scale = o.size();
    for (i, (a, b)) in ours
        .control_points()
        .iter()
        .zip(o.control_points())
        .enumerate()
    {
        assert_close(*a, *b, scale, &format!("{what}: control point {i}"));
    }
    for (a, b) in ours.weights().iter().zip(o.weights()) {
        assert!(
            (a - b).abs() <= REL * b.abs().max(1.0),
            "{what}: weight {a} vs {b}"
        );
    }
}

#[test]
fn curve_points_and_derivatives_match_occt() {
    let doc = fixture("curves.json");
    let cases = doc["cases"].as_array().unwrap();
    assert!(cases.len() >= 50);
    let mut checked = 0;
    for case in cases {
        let seed = &case["seed"];
        let c = curve(&case["curve"]);
        let size = c.size();
        for e in case["evaluations"].as_array().unwrap() {
            let u = f(&e["u"]);
            let d = c.derivatives(u, 2).unwrap();
            let what = format!("seed {seed} u {u}");
            assert_close(d[0], p3(&e["point"]), size, &format!("{what} point"));
            // derivatives scale with 1/h^k; compare relative to OCCT's own magnitude
            assert_close(d[1], p3(&e["d1"]), size, &format!("{what} d1"));
            assert_close(d[2], p3(&e["d2"]), size, &format!("{what} d2"));
            let mut ev = c.evaluator();
            let [p, d1, d2] = ev.d2(u).unwrap();
            assert!(
                (p - d[0]).length() <= 1e-10 * size.max(1.0),
                "{what} evaluator point"
            );
            assert!(
                (d1 - d[1]).length() <= 1e-8 * d[1].length().max(size).max(1.0),
                "{what} evaluator d1"
            );
            assert!(
                (d2 - d[2]).length() <= 1e-7 * d[2].length().max(size).max(1.0),
                "{what} evaluator d2"
            );
            checked += 1;
        }
    }
    assert!(checked > 500, "only {checked} evaluations");
}

#[test]
fn knot_insertion_matches_occt() {
    for case in fixture("curves.json")["cases"].as_array().unwrap() {
        let seed = &case["seed"];
        let c = curve(&case["curve"]);
        let ins = &case["insert_knot"];
        let u = f(&ins["u"]);
        let times = ins["times"].as_u64().unwrap() as usize;
        // OCCT adds to an existing knot's multiplicity, capped at the degree
        let times = times.min(c.degree() - c.knots().multiplicity(u).min(c.degree()));
        let ours = c.insert_knot(u, times).unwrap();
        assert_same_curve(&ours, &ins["result"], &format!("seed {seed} InsertKnot"));

        let many = &case["insert_knots"];
        let ours = c.refine_knots(&fs(&many["knots"])).unwrap();
        assert_same_curve(&ours, &many["result"], &format!("seed {seed} InsertKnots"));
    }
}

#[test]
fn degree_elevation_matches_occt() {
    let mut compared = 0;
    for case in fixture("curves.json")["cases"].as_array().unwrap() {
        let seed = &case["seed"];
        let c = curve(&case["curve"]);
        let inc = &case["increase_degree"];
        let target = inc["degree"].as_u64().unwrap() as usize;
        let ours = c.elevate_degree(target - c.degree()).unwrap();
        assert_eq!(ours.degree(), target);
        if inc.get("result").is_none() {
            // OCCT fails here (unclamped); the geometry must still be unchanged.
            let dev = knotwork_tests::curve_deviation(&c, &ours, 1000);
            assert!(dev <= REL * c.size().max(1.0), "seed {seed}: {dev}");
            continue;
        }
        if case["clamped"].as_bool().unwrap() {
            assert_same_curve(
                &ours,
                &inc["result"],
                &format!("seed {seed} IncreaseDegree"),
            );
        }
        let o = curve(&inc["result"]);
        for e in inc["evaluations"].as_array().unwrap() {
            let u = f(&e["u"]);
            assert_close(
                ours.point(u).unwrap(),
                p3(&e["point"]),
                o.size(),
                &format!("seed {seed} elevated u {u}"),
            );
        }
        compared += 1;
    }
    assert!(compared >= 40);
}

#[test]
fn surface_points_and_derivatives_match_occt() {
    let mut checked = 0;
    for case in fixture("surfaces.json")["cases"].as_array().unwrap() {
        let seed = &case["seed"];
        let s = surface(&case["surface"]);
        let size = s.size();
        for e in case["evaluations"].as_array().unwrap() {
            let (u, v) = (f(&e["u"]), f(&e["v"]));
            let d = s.derivatives(u, v, 2).unwrap();
            let w = format!("seed {seed} ({u}, {v})");
            assert_close(d[0][0], p3(&e["point"]), size, &format!("{w} point"));
            assert_close(d[1][0], p3(&e["du"]), size, &format!("{w} du"));
            assert_close(d[0][1], p3(&e["dv"]), size, &format!("{w} dv"));
            assert_close(d[2][0], p3(&e["duu"]), size, &format!("{w} duu"));
            assert_close(d[1][1], p3(&e["duv"]), size, &format!("{w} duv"));
            assert_close(d[0][2], p3(&e["dvv"]), size, &format!("{w} dvv"));
            checked += 1;
        }
    }
    assert!(checked > 500, "only {checked}");
}

fn assert_same_surface(ours: &NurbsSurface3, occt: &Value, what: &str) {
    let o = surface(occt);
    assert_eq!(
        (ours.degree_u(), ours.degree_v()),
        (o.degree_u(), o.degree_v()),
        "{what}"
    );
    assert_eq!(
        (ours.count_u(), ours.count_v()),
        (o.count_u(), o.count_v()),
        "{what}: net size"
    );
    for (a, b) in ours.knots_u().as_slice().iter().zip(o.knots_u().as_slice()) {
        assert!((a - b).abs() <= REL * b.abs().max(1.0), "{what}: u knot");
    }
    for (a, b) in ours.knots_v().as_slice().iter().zip(o.knots_v().as_slice()) {
        assert!((a - b).abs() <= REL * b.abs().max(1.0), "{what}: v knot");
    }
    let scale = o.size();
    for i in 0..o.count_u() {
        for j in 0..o.count_v() {
            assert_close(
                ours.control_point(i, j),
                o.control_point(i, j),
                scale,
                &format!("{what}: ({i},{j})"),
            );
            let (a, b) = (ours.weight(i, j), o.weight(i, j));
            assert!(
                (a - b).abs() <= REL * b.max(1.0),
                "{what}: weight ({i},{j})"
            );
        }
    }
}

#[test]
fn surface_knot_insertion_and_elevation_match_occt() {
    let mut elevated = 0;
    for case in fixture("surfaces.json")["cases"].as_array().unwrap() {
        let seed = &case["seed"];
        let s = surface(&case["surface"]);
        let ins = &case["insert_knots"];
        let ours = s
            .insert_knot(Direction::U, f(&ins["u"]), 1)
            .and_then(|x| x.insert_knot(Direction::V, f(&ins["v"]), 1))
            .unwrap();
        assert_same_surface(
            &ours,
            &ins["result"],
            &format!("seed {seed} InsertUKnot/InsertVKnot"),
        );
        let inc = &case["increase_degree"];
        if inc.get("result").is_some() && case["clamped"].as_bool().unwrap() {
            let du = inc["degree_u"].as_u64().unwrap() as usize - s.degree_u();
            let dv = inc["degree_v"].as_u64().unwrap() as usize - s.degree_v();
            let ours = s
                .elevate_degree(Direction::U, du)
                .and_then(|x| x.elevate_degree(Direction::V, dv))
                .unwrap();
            assert_same_surface(
                &ours,
                &inc["result"],
                &format!("seed {seed} IncreaseDegree"),
            );
            elevated += 1;
        }
    }
    assert!(elevated >= 15, "{elevated}");
}

#[test]
fn circles_and_arcs_match_occt() {
    for case in fixture("conics.json")["cases"].as_array().unwrap() {
        let seed = &case["seed"];
        let (c, n, x) = (
            p3(&case["center"]),
            p3(&case["normal"]),
            p3(&case["x_axis"]),
        );
        let r = f(&case["radius"]);
        // OCCT's default x axis for gp_Ax2(P, N) is the one Frame::from_normal picks.
        let frame = Frame::from_normal(c, n).unwrap();
        assert!(
            (frame.x() - x).length() <= 1e-15 * 4.0,
            "seed {seed}: x axis {} vs {x}",
            frame.x()
        );
        let arc = circular_arc(&frame, r, f(&case["start"]), f(&case["sweep"])).unwrap();
        let pts = case["points"].as_array().unwrap();
        let (a, b) = arc.domain();
        assert_close(
            arc.point(a).unwrap(),
            p3(&pts[0]["point"]),
            r,
            &format!("seed {seed} start"),
        );
        assert_close(
            arc.point(b).unwrap(),
            p3(&pts[pts.len() - 1]["point"]),
            r,
            &format!("seed {seed} end"),
        );
        // Every OCCT circle point is on our arc, and every point of ours on OCCT's circle.
        for p in pts {
            let q = p3(&p["point"]);
            let pr = arc.closest_point(q).unwrap();
            assert!(
                pr.distance <= REL * r.max(1.0) * 10.0,
                "seed {seed}: {} off our arc",
                pr.distance
            );
        }
        for k in 0..=100 {
            let q = arc.point(a + (b - a) * k as f64 / 100.0).unwrap() - c;
            assert!(
                (q.length() - r).abs() <= 1e-14 * r * 4.0,
                "seed {seed}: radius {}",
                q.length()
            );
            assert!(q.dot(frame.z()).abs() <= 1e-14 * r * 4.0);
        }
        // OCCT's own rational B-spline form evaluates the same in knotwork.
        let bs = curve(&case["bspline"]);
        for e in case["bspline_evaluations"].as_array().unwrap() {
            let u = f(&e["u"]);
            let d = bs.derivatives(u, 2).unwrap();
            assert_close(
                d[0],
                p3(&e["point"]),
                bs.size(),
                &format!("seed {seed} bspline point"),
            );
            assert_close(
                d[1],
                p3(&e["d1"]),
                bs.size(),
                &format!("seed {seed} bspline d1"),
            );
            assert_close(
                d[2],
                p3(&e["d2"]),
                bs.size(),
                &format!("seed {seed} bspline d2"),
            );
        }
    }
}
