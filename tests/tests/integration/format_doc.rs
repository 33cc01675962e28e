//! Every JSON example in `docs/format.md` and `docs/examples/` reads and evaluates.

use knotwork::topology::check;
use knotwork_io::json::{parse_geometry, Geometry};

fn docs() -> String {
    format!("{}/../docs", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn format_md_examples_parse() {
    let text = std::fs::read_to_string(format!("{}/format.md", docs())).unwrap();
    let mut n = 0;
    let mut models = 0;
    for block in text.split("```json").skip(1) {
        let json = block.split("```").next().unwrap();
        let ty = serde_json::from_str::<serde_json::Value>(json)
            .ok()
            .and_then(|v| v["type"].as_str().map(str::to_string));
        if ty.as_deref() == Some("implicit") {
            let scene = knotwork_io::json::parse_implicit(json, "docs/format.md")
                .unwrap_or_else(|e| panic!("implicit example does not read: {e}\n{json}"));
            let (lo, hi) = scene.bounds.expect("an implicit example has bounds");
            let grid = knotwork::implicit::Grid::centred(
                0.5 * (lo + hi),
                1.1 * (hi - lo).max_element(),
                5,
            )
            .unwrap();
            let m = knotwork::implicit::mesh(
                &scene.field,
                &grid,
                knotwork::implicit::Method::DUAL_CONTOURING,
            )
            .unwrap()
            .mesh
            .measures();
            assert!(m.triangles > 0 && m.volume > 0.0, "implicit example: {m:?}");
            assert_eq!((m.edges_used_once, m.edges_used_more), (0, 0));
            models += 1;
            continue;
        }
        if ty.as_deref() == Some("model") {
            let (m, _) = knotwork_io::json::parse_model(json, "docs/format.md")
                .unwrap_or_else(|e| panic!("model example does not read: {e}\n{json}"));
            assert!(m.counts().faces >= 1, "a model example without faces");
            for s in 0..m.counts().solids {
                let solid = m.solid(knotwork::topology::SolidId::from_index(s)).unwrap();
                for &sh in &solid.shells {
                    assert_eq!(
                        check::check_closed_shell(&m, sh).unwrap(),
                        vec![],
                        "model example solid {s}"
                    );
                }
            }
            models += 1;
            continue;
        }
        let g = parse_geometry(json, "docs/format.md")
            .unwrap_or_else(|e| panic!("example {n} does not read: {e}\n{json}"));
        match g {
            Geometry::Curve3(c) => {
                let (a, b) = c.domain();
                c.point(0.5 * (a + b)).unwrap();
            }
            Geometry::Curve2(c) => {
                c.point(c.domain().0).unwrap();
            }
            Geometry::Surface(s) => {
                let ((u0, u1), (v0, v1)) = s.domain();
                s.point(0.5 * (u0 + u1), 0.5 * (v0 + v1)).unwrap();
            }
        }
        n += 1;
    }
    assert!(n >= 16, "only {n} examples");
    assert!(models >= 2, "only {models} model examples");
}

#[test]
fn example_files_parse() {
    // the examples of errors, and the field each names
    let refused = [
        ("bad_torus.json", "field `angle`"),
        ("short_knots.json", "field `knots`"),
    ];
    for entry in std::fs::read_dir(format!("{}/examples", docs())).unwrap() {
        let p = entry.unwrap().path();
        if p.extension().is_none_or(|e| e != "json") {
            continue;
        }
        let text = std::fs::read_to_string(&p).unwrap();
        if let Some((_, field)) = refused.iter().find(|(f, _)| p.ends_with(f)) {
            let e = knotwork_io::json::read_geometry(&p)
                .unwrap_err()
                .to_string();
            assert!(e.contains(field), "{}: {e}", p.display());
            continue;
        }
        let ty = serde_json::from_str::<serde_json::Value>(&text).unwrap()["type"].clone();
        if ty == "model" {
            let (m, _) = knotwork_io::json::parse_model(&text, &p.display().to_string())
                .unwrap_or_else(|e| panic!("{e}"));
            assert!(!m.solids().is_empty(), "{}", p.display());
            // the drilled block: 40 x 40 x 20 less the hole of radius 8
            if p.ends_with("drilled_block.json") {
                let shell = m.solid(m.solids()[0]).unwrap().shells[0];
                let v = knotwork::topology::mass::shell_volume(&m, shell).unwrap();
                let exact = 32_000.0 - std::f64::consts::PI * 64.0 * 20.0;
                assert!((v - exact).abs() <= 1e-9 * exact, "{v}");
            }
            continue;
        }
        let g = knotwork_io::json::read_geometry(&p).unwrap_or_else(|e| panic!("{e}"));
        if let Geometry::Surface(s) = g {
            // the torus example: area 4 pi^2 R r
            if p.ends_with("torus.json") {
                let a = s.area().unwrap();
                let exact = 4.0 * std::f64::consts::PI.powi(2) * 10.0 * 3.0;
                assert!((a - exact).abs() <= 1e-9 * exact);
            }
        }
    }
}

#[test]
fn feature_errors_name_the_field() {
    let bad = [
        (
            r#"{"type":"revolve","profile":{"type":"nurbs_curve","degree":1,"knots":[0,0,1,1],"control_points":[[1,0,0],[2,0,1]]},"axis":{"origin":[0,0,0],"direction":[0,0,0]},"angle":1}"#,
            "`axis`",
        ),
        (
            r#"{"type":"revolve","profile":{"type":"nurbs_curve","degree":1,"knots":[0,0,1,1],"control_points":[[1,0,0],[2,0,1]]},"axis":{"origin":[0,0,0],"direction":[0,0,1]},"angle":0}"#,
            "`angle`",
        ),
        (
            r#"{"type":"extrude","curve":{"type":"nurbs_curve","degree":1,"knots":[0,0,1,1],"control_points":[[0,0,0],[1,0,0]]},"vector":[0,0,0]}"#,
            "`vector`",
        ),
        (
            r#"{"type":"ruled","curves":[{"type":"nurbs_curve","degree":1,"knots":[0,1,1],"control_points":[[0,0,0],[1,0,0]]},{"type":"nurbs_curve","degree":1,"knots":[0,0,1,1],"control_points":[[0,0,0],[1,0,0]]}]}"#,
            "curves[0]",
        ),
        (
            r#"{"type":"loft","sections":[{"type":"nurbs_curve","degree":1,"knots":[0,0,1,1],"control_points":[[0,0,0],[1,0,0]]}]}"#,
            "`sections`",
        ),
        (
            r#"{"type":"cylinder","frame":{"origin":[0,0,0],"z":[0,0,1],"x":[1,0,0]},"radius":-1,"u_range":[0,1],"v_range":[0,1]}"#,
            "`radius`",
        ),
        (
            r#"{"type":"parametric_curve","tolerance":-1,"curve":{"kind":"viviani","a":1}}"#,
            "`tolerance`",
        ),
        (
            r#"{"type":"revolve","profile":{"type":"nurbs_surface"},"axis":{"origin":[0,0,0],"direction":[0,0,1]},"angle":1}"#,
            "profile",
        ),
        (
            r#"{"type":"torus","frame":{"origin":[0,0,0],"z":[0,0,1],"x":[1,0,0]},"major_radius":1,"minor_radius":1,"u_range":[0,1],"v_range":[0,1],"colour":1}"#,
            "colour",
        ),
    ];
    for (doc, want) in bad {
        let e = parse_geometry(doc, "f.json").unwrap_err().to_string();
        assert!(e.contains(want), "{e} should name {want}");
    }
}
