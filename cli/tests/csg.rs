//! `knotwork csg` end to end: one description (a model's CSG features, or the same as
//! an implicit scene) meshed by both methods against its exact B-rep, and the refusals
//! with their exit codes and nothing written.

mod common;

use common::knotwork;
use std::path::PathBuf;

fn dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("kw-csg-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

const SHAPE: &str = r#"{"type": "difference", "operands": [
    {"type": "box", "min": [0, 0, 0], "max": [4, 4, 2]},
    {"type": "cylinder_solid", "frame": {"origin": [2, 2, -1], "z": [0, 0, 1], "x": [1, 0, 0]},
     "radius": 1, "height": 4}]}"#;

/// The implicit scene of `SHAPE`, written into `d`.
fn write_scene(d: &std::path::Path) -> PathBuf {
    let scene = d.join("scene.json");
    std::fs::write(
        &scene,
        format!(r#"{{"type": "implicit", "version": 1, "units": "mm", "shape": {SHAPE}}}"#),
    )
    .unwrap();
    scene
}

fn report(args: &[&str]) -> serde_json::Value {
    let (code, text, err) = knotwork(args);
    assert_eq!(code, 0, "{args:?}: {err}");
    serde_json::from_str(&text).unwrap()
}

#[test]
fn one_description_meshes_closed_both_ways_against_its_brep() {
    let d = dir("both");
    let scene = write_scene(&d);
    let model = d.join("model.json");
    std::fs::write(
        &model,
        format!(r#"{{"type": "model", "version": 1, "units": "mm", "tolerance": 1e-7, "features": [{SHAPE}]}}"#),
    )
    .unwrap();
    let exact = 32.0 - 2.0 * std::f64::consts::PI;
    let mut errors = Vec::new();
    for (file, method) in [(&scene, "dc"), (&model, "dc"), (&scene, "mc")] {
        let out = d.join(format!("out-{method}.stl"));
        let r = report(&[
            "csg",
            file.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--depth",
            "5",
            "--method",
            method,
            "--json",
        ]);
        assert!(out.exists());
        assert_eq!(
            (r["edges_used_once"].as_u64(), r["edges_used_more"].as_u64()),
            (Some(0), Some(0))
        );
        assert!((r["brep_volume"].as_f64().unwrap() - exact).abs() < 1e-9);
        let err = r["volume_rel_error"].as_f64().unwrap();
        assert!((r["volume"].as_f64().unwrap() - exact * (1.0 + err)).abs() < 1e-9);
        // The mesh lies within a cell of the exact solid.
        let d = r["distance_max"].as_f64().unwrap();
        assert!(d > 0.0 && d < r["cell"].as_f64().unwrap(), "{d}");
        errors.push(err.abs());
    }
    // The model's features and the scene are one solid: the same mesh.
    assert_eq!(errors[0], errors[1]);
    assert!(errors[0] < errors[2], "{errors:?}");
}

#[test]
fn refusals_exit_with_their_code_and_write_nothing() {
    let d = dir("refuse");
    let blob = d.join("blob.json");
    std::fs::write(
        &blob,
        r#"{"type": "implicit", "version": 1, "shape": {"type": "blobby", "iso": 0.5,
            "blobs": [{"centre": [0, 0, 0], "falloff": {"type": "blinn", "a": 1, "b": 1}}]}}"#,
    )
    .unwrap();
    let swept = d.join("swept.json");
    std::fs::write(
        &swept,
        r#"{"type": "model", "version": 1, "units": "mm", "tolerance": 1e-7, "features": [
            {"type": "extruded_solid", "loops": [], "vector": [0, 0, 1]}]}"#,
    )
    .unwrap();
    let empty = d.join("empty.json");
    std::fs::write(
        &empty,
        r#"{"type": "implicit", "version": 1, "shape": {"type": "intersection", "operands": [
            {"type": "box", "min": [0, 0, 0], "max": [1, 1, 1]},
            {"type": "box", "min": [0.2, 0.2, 0.2], "max": [0.8, 0.8, 0.8]},
            {"type": "sphere_solid", "frame": {"origin": [5, 5, 5], "z": [0, 0, 1], "x": [1, 0, 0]}, "radius": 0.1}]},
            "bounds": {"min": [0, 0, 0], "max": [1, 1, 1]}}"#,
    )
    .unwrap();
    let out = d.join("out.stl");
    let o = out.to_str().unwrap();
    for (file, code, says) in [
        (&blob, 2, "bounds"),
        (&swept, 2, "features[0]"),
        (&empty, 1, "empty"),
        (&d.join("missing.json"), 2, "missing.json"),
    ] {
        let (c, _, err) = knotwork(&["csg", file.to_str().unwrap(), "-o", o, "--depth", "4"]);
        assert_eq!(c, code, "{file:?}: {err}");
        assert!(err.contains(says), "{file:?}: {err}");
        assert!(!out.exists(), "{file:?} left an output");
    }
    let (c, _, err) = knotwork(&[
        "csg",
        blob.to_str().unwrap(),
        "-o",
        d.join("x.txt").to_str().unwrap(),
    ]);
    assert_eq!(c, 2, "{err}");
}

#[test]
fn collapse_merges_the_flat_faces_and_is_refused_where_it_means_nothing() {
    let d = dir("collapse");
    let scene = write_scene(&d);
    let (s, out) = (scene.to_str().unwrap(), d.join("out.stl"));
    let o = out.to_str().unwrap();
    let mut triangles = Vec::new();
    for collapse in [None, Some("0")] {
        let mut args = vec!["csg", s, "-o", o, "--depth", "6", "--json"];
        if let Some(c) = collapse {
            args.extend(["--collapse", c]);
        }
        let r = report(&args);
        assert_eq!(r["edges_used_once"].as_u64(), Some(0));
        assert_eq!(r["edges_used_more"].as_u64(), Some(0));
        let expected = collapse.map_or(::knotwork::implicit::COLLAPSE, |_| 0.0);
        assert_eq!(r["collapse"].as_f64(), Some(expected));
        triangles.push(r["triangles"].as_u64().unwrap());
    }
    assert!(triangles[0] * 2 < triangles[1], "{triangles:?}");
    std::fs::remove_file(&out).unwrap();
    for args in [
        vec!["--collapse", "-1"],
        vec!["--collapse", "NaN"],
        vec!["--method", "mc", "--collapse", "0.1"],
    ] {
        let mut all = vec!["csg", s, "-o", o];
        all.extend(&args);
        let (c, _, err) = knotwork(&all);
        assert_eq!(c, 2, "{args:?}: {err}");
        assert!(err.contains("--collapse"), "{args:?}: {err}");
        assert!(!out.exists(), "{args:?} left an output");
    }
    // The help states the library's default.
    let (_, help, _) = knotwork(&["csg", "--help"]);
    let default = format!("[default: {}]", ::knotwork::implicit::COLLAPSE);
    assert!(help.contains(&default), "{help}");
}
