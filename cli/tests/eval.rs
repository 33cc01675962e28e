//! `knotwork eval` end to end: the embedded examples, files, JSON output, bad input.

mod common;

use common::knotwork;

fn temp(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("kw-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn embedded_examples_evaluate() {
    let (code, out, err) = knotwork(&["eval", "--json", "--samples", "9", "--derivatives", "1"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let curve = &v[0];
    assert_eq!(curve["type"], "nurbs_curve");
    // the example curve is the unit circle: every point at radius 1
    for e in curve["evaluations"].as_array().unwrap() {
        let p: Vec<f64> = serde_json::from_value(e["point"].clone()).unwrap();
        let r = (p[0] * p[0] + p[1] * p[1]).sqrt();
        assert!((r - 1.0).abs() < 1e-15, "{r}");
        assert_eq!(e["derivatives"].as_array().unwrap().len(), 1);
    }
    assert_eq!(v[1]["type"], "nurbs_surface");
    assert_eq!(v[1]["evaluations"].as_array().unwrap().len(), 81);
    let (code, text, _) = knotwork(&["eval"]);
    assert_eq!(code, 0);
    assert!(text.contains("example curve") && text.contains("example surface"));
}

#[test]
fn file_at_parameters() {
    let p = temp(
        "line.json",
        r#"{"type":"nurbs_curve","degree":1,"knots":[0,0,2,2],"control_points":[[0,0,0],[4,2,0]]}"#,
    );
    let (code, out, err) = knotwork(&[
        "eval",
        p.to_str().unwrap(),
        "--at",
        "0.5,1,2",
        "--json",
        "--derivatives",
        "2",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let e = &v["evaluations"];
    assert_eq!(e[0]["point"], serde_json::json!([1.0, 0.5, 0.0]));
    assert_eq!(e[1]["derivatives"][0], serde_json::json!([2.0, 1.0, 0.0]));
    assert_eq!(e[2]["derivatives"][1], serde_json::json!([0.0, 0.0, 0.0]));
    let s = temp(
        "patch.json",
        r#"{"type":"nurbs_surface","degree_u":1,"degree_v":1,"knots_u":[0,0,1,1],"knots_v":[0,0,1,1],
            "control_points":[[[0,0,0],[0,1,0]],[[1,0,0],[1,1,1]]]}"#,
    );
    let (code, out, _) = knotwork(&["eval", s.to_str().unwrap(), "--at", "0.5:0.5", "--json"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(
        v["evaluations"][0]["point"],
        serde_json::json!([0.5, 0.5, 0.25])
    );
}

#[test]
fn bad_input_exits_2_and_names_the_problem() {
    let bad = temp(
        "bad.json",
        r#"{"type":"nurbs_curve","degree":2,"knots":[0,0,0,1,1],"control_points":[[0,0,0],[1,0,0],[1,1,0]]}"#,
    );
    let (code, _, err) = knotwork(&["eval", bad.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("`knots`"), "{err}");
    let broken = temp("broken.json", "{\"type\": \"nurbs_curve\", \"degree\": 2,");
    let (code, _, err) = knotwork(&["eval", broken.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("line 1"), "{err}");
    let (code, _, err) = knotwork(&["eval", "/nonexistent/file.json"]);
    assert_eq!(code, 2);
    assert!(err.contains("/nonexistent/file.json"), "{err}");
    let good = temp(
        "ok.json",
        r#"{"type":"nurbs_curve","degree":1,"knots":[0,0,1,1],"control_points":[[0,0],[1,1]]}"#,
    );
    let (code, _, err) = knotwork(&["eval", good.to_str().unwrap(), "--at", "1.5"]);
    assert_eq!(code, 2);
    assert!(err.contains("outside the domain"), "{err}");
    let (code, _, err) = knotwork(&["eval", good.to_str().unwrap(), "--at", "abc"]);
    assert_eq!(code, 2);
    assert!(err.contains("abc"), "{err}");
    let (code, _, _) = knotwork(&["frobnicate"]);
    assert_eq!(code, 2);
}
