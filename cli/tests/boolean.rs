//! `knotwork boolean` end to end: a drilled block to STEP and JSON (read back with the
//! same figures), the aliases, and every refusal with its exit code and nothing
//! written: a case not handled yet (faces on one B-spline surface, 1), a file without solids, one operand, a missing
//! file (2).

mod common;

use common::knotwork;
use std::f64::consts::PI;
use std::path::PathBuf;

fn dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("kw-boolean-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn write(d: &std::path::Path, name: &str, features: &str) -> String {
    let p = d.join(name);
    let doc = format!(
        r#"{{"type": "model", "version": 1, "units": "mm", "tolerance": 1e-7, "features": [{features}]}}"#
    );
    std::fs::write(&p, doc).unwrap();
    p.to_str().unwrap().to_string()
}

/// The JSON report of a run that must succeed.
fn report(args: &[&str]) -> serde_json::Value {
    let (code, text, err) = knotwork(args);
    assert_eq!(code, 0, "{args:?}: {err}");
    serde_json::from_str(&text).unwrap()
}

const BLOCK: &str = r#"{"type": "box", "min": [0, 0, 0], "max": [40, 40, 20]}"#;
const DRILL: &str = r#"{"type": "cylinder_solid", "frame": {"origin": [20, 20, -5],
    "z": [0, 0, 1], "x": [1, 0, 0]}, "radius": 8, "height": 30}"#;

const ACROSS: &str = r#"{"type": "cylinder_solid", "frame": {"origin": [5, 20, 10],
    "z": [1, 0, 0], "x": [0, 1, 0]}, "radius": 4, "height": 30}"#;

#[test]
fn a_block_drilled_through_is_written_and_reads_back_with_its_exact_volume() {
    let d = dir("drill");
    let (block, drill) = (
        write(&d, "block.json", BLOCK),
        write(&d, "drill.json", DRILL),
    );
    let want = 40.0 * 40.0 * 20.0 - PI * 64.0 * 20.0;
    for (op, out) in [("difference", "drilled.step"), ("cut", "drilled.json")] {
        let out = d.join(out);
        let r = report(&[
            "boolean",
            op,
            &block,
            &drill,
            "-o",
            out.to_str().unwrap(),
            "--json",
        ]);
        assert_eq!(r["solids"], 1);
        assert_eq!(r["faces"], 7);
        assert_eq!(r["valid"], true);
        let v = r["volume"].as_f64().unwrap();
        assert!((v - want).abs() <= 1e-9 * want, "{v} vs {want}");
        assert!(r["seconds"].as_f64().unwrap() >= 0.0);
        // the written model reads back: same volume, valid
        let i = report(&["info", out.to_str().unwrap(), "--json"]);
        assert_eq!(i["valid"], true);
        let v = i["volume"].as_f64().unwrap();
        assert!(
            (v - want).abs() <= 1e-9 * want,
            "{op}: read back {v} vs {want}"
        );
    }
    // common: the part of the drill inside the block
    let out = d.join("core.json");
    let r = report(&[
        "boolean",
        "common",
        &block,
        &drill,
        "-o",
        out.to_str().unwrap(),
        "--json",
    ]);
    let v = r["volume"].as_f64().unwrap();
    assert!((v - PI * 64.0 * 20.0).abs() <= 1e-9 * v, "{v}");
    // a block with itself: every face coincides, the union is the block, six faces
    let r = report(&[
        "boolean",
        "fuse",
        &block,
        &block,
        "-o",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(r["faces"], 6);
    let v = r["volume"].as_f64().unwrap();
    assert!((v - 40.0 * 40.0 * 20.0).abs() <= 1e-9 * v, "{v}");
    // two drills crossing at right angles meet in a quartic, traced: the union and the
    // common part add up to the two drills
    let across = write(&d, "across.json", ACROSS);
    let mut sum = 0.0;
    for op in ["union", "intersection"] {
        let r = report(&[
            "boolean",
            op,
            &drill,
            &across,
            "-o",
            out.to_str().unwrap(),
            "--json",
        ]);
        assert_eq!(r["valid"], true);
        sum += r["volume"].as_f64().unwrap();
    }
    let both = PI * 64.0 * 30.0 + PI * 16.0 * 30.0;
    assert!((sum - both).abs() <= 1e-9 * both, "{sum} vs {both}");
    // two drills on one axis, overlapping by 15: their side faces lie on one cylinder,
    // and the union is one drill of length 45 with one side face, written and read back
    let above = write(
        &d,
        "above.json",
        &DRILL.replace("[20, 20, -5]", "[20, 20, 10]"),
    );
    let joined = d.join("joined.json");
    let r = report(&[
        "boolean",
        "union",
        &drill,
        &above,
        "-o",
        joined.to_str().unwrap(),
        "--json",
    ]);
    let want = PI * 64.0 * 45.0;
    assert_eq!(
        (r["valid"].clone(), r["faces"].clone()),
        (true.into(), 3.into())
    );
    let v = r["volume"].as_f64().unwrap();
    assert!((v - want).abs() <= 1e-9 * want, "{v} vs {want}");
    let back = report(&["info", joined.to_str().unwrap(), "--json"]);
    let v = back["volume"].as_f64().unwrap();
    assert!((v - want).abs() <= 1e-9 * want, "read back: {v}");
}

#[test]
fn refusals_exit_with_their_code_and_write_nothing() {
    let d = dir("refuse");
    let block = write(&d, "block.json", BLOCK);
    let out = d.join("out.json");
    let o = out.to_str().unwrap();
    // two extrusions of one profile with a cubic bulge, overlapping: their side faces
    // lie on the same B-spline surfaces, not handled yet: exit 1, the faces named
    let extruded = |z: f64| {
        format!(
            r#"{{"type": "extruded_solid", "vector": [0, 0, 10], "loops": [[
  {{"type": "nurbs_curve", "degree": 1, "knots": [0, 0, 1, 1], "control_points": [[0, 0, {z}], [10, 0, {z}]]}},
  {{"type": "nurbs_curve", "degree": 3, "knots": [0, 0, 0, 0, 1, 1, 1, 1], "control_points": [[10, 0, {z}], [10, 6, {z}], [6, 10, {z}], [0, 10, {z}]]}},
  {{"type": "nurbs_curve", "degree": 1, "knots": [0, 0, 1, 1], "control_points": [[0, 10, {z}], [0, 0, {z}]]}}]]}}"#
        )
    };
    let (low, high) = (
        write(&d, "low.json", &extruded(0.0)),
        write(&d, "high.json", &extruded(5.0)),
    );
    let (code, _, err) = knotwork(&["boolean", "union", &low, &high, "-o", o]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("faces ") && err.contains("not supported"),
        "{err}"
    );
    // a file with no solid
    let empty = write(&d, "empty.json", "");
    let (code, _, err) = knotwork(&["boolean", "union", &block, &empty, "-o", o]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("holds no shape"), "{err}");
    // one operand; a missing file; a bad output extension
    let (code, _, _) = knotwork(&["boolean", "union", &block, "-o", o]);
    assert_eq!(code, 2);
    let missing = d.join("missing.json");
    let (code, _, err) = knotwork(&[
        "boolean",
        "union",
        &block,
        missing.to_str().unwrap(),
        "-o",
        o,
    ]);
    assert_eq!(code, 2, "{err}");
    let (code, _, err) = knotwork(&["boolean", "union", &block, &block, "-o", "x.txt"]);
    assert_eq!(code, 2, "{err}");
    assert!(!out.exists());
}

/// A part OCCT wrote (a plate with holes, read from STEP) loses the corner a JSON box
/// takes: the result's volume is the part's (as read) less the block's.
#[test]
fn a_part_occt_wrote_is_cut_by_a_json_box() {
    let d = dir("occt");
    let part = format!(
        "{}/../tests/reference/fixtures/step/plate_holes.step",
        env!("CARGO_MANIFEST_DIR")
    );
    let bar = write(
        &d,
        "bar.json",
        r#"{"type": "box", "min": [-3.3, -4.1, -7.7], "max": [2.9, 3.7, 11.3]}"#,
    );
    let before = report(&["info", &part, "--json"])["volume"]
        .as_f64()
        .unwrap();
    let out = d.join("cornered.step");
    let r = report(&[
        "boolean",
        "cut",
        &part,
        &bar,
        "-o",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(r["valid"], true);
    // the plate spans [0, 60] x [0, 40] x [0, 10]: the block takes 2.9 x 3.7 x 10
    let want = before - 2.9 * 3.7 * 10.0;
    let v = r["volume"].as_f64().unwrap();
    assert!((v - want).abs() <= 1e-9 * want, "{v} vs {want}");
}
