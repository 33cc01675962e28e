//! `knotwork convert` and STEP input end to end: the default model to STEP and back to
//! JSON with the same figures, OCCT's parts in through every command, skipped entities
//! reported, bad paths and files refused (exit 2) with nothing left behind.

mod common;

use common::knotwork;

fn dir(tag: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("kw-convert-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn info(path: &str) -> serde_json::Value {
    let (code, out, err) = knotwork(&["info", path, "--json"]);
    assert_eq!(code, 0, "{path}: {err}");
    serde_json::from_str(&out).unwrap()
}

fn part(name: &str) -> String {
    format!(
        "{}/../tests/reference/fixtures/step/{name}.step",
        env!("CARGO_MANIFEST_DIR")
    )
}

#[test]
fn the_default_model_goes_to_step_and_back_with_the_same_figures() {
    let d = dir("roundtrip");
    let step = d.join("bracket.step");
    let json = d.join("bracket.json");
    let (code, out, err) = knotwork(&["convert", "-o", step.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("13 faces"), "{out}");
    let text = std::fs::read_to_string(&step).unwrap();
    assert!(text.starts_with("ISO-10303-21;") && text.contains("PRODUCT('bracket'"));
    let (code, _, err) = knotwork(&[
        "convert",
        step.to_str().unwrap(),
        "-o",
        json.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let (b, c) = (info(step.to_str().unwrap()), info(json.to_str().unwrap()));
    let base = {
        let (code, out, err) = knotwork(&["info", "--json"]);
        assert_eq!(code, 0, "{err}");
        serde_json::from_str::<serde_json::Value>(&out).unwrap()
    };
    for v in [&b, &c] {
        for k in ["faces", "edges", "vertices", "solids", "valid"] {
            assert_eq!(v[k], base[k], "{k}");
        }
        for k in ["area", "volume"] {
            let (x, y) = (v[k].as_f64().unwrap(), base[k].as_f64().unwrap());
            assert!((x - y).abs() <= 1e-9 * y, "{k}: {x} vs {y}");
        }
    }
    // nothing but the outputs in the directory: written atomically, no temp left
    let mut names: Vec<String> = std::fs::read_dir(&d)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["bracket.json", "bracket.step"]);
}

#[test]
fn occt_parts_go_through_info_check_and_mesh() {
    let d = dir("occt");
    let v = info(&part("filleted_box"));
    assert_eq!(v["faces"], 26);
    assert_eq!(v["valid"], true);
    assert_eq!(v["skipped"], serde_json::json!({}));
    let (code, out, err) = knotwork(&["check", &part("assembly")]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("valid"), "{out}");
    let glb = d.join("sweep.glb");
    let (code, out, err) = knotwork(&[
        "mesh",
        &part("sweep"),
        "-o",
        glb.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let m: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(m["edges_used_once"], 0);
    assert_eq!(m["edges_used_more"], 0);
}

#[test]
fn skipped_entities_are_reported() {
    let d = dir("skipped");
    let text = std::fs::read_to_string(part("torus")).unwrap();
    let at = text.rfind("ENDSEC;").unwrap();
    let annotated = format!(
        "{}#99999=DRAUGHTING_MODEL('',(),#1);\n{}",
        &text[..at],
        &text[at..]
    );
    let path = d.join("annotated.step");
    std::fs::write(&path, annotated).unwrap();
    let v = info(path.to_str().unwrap());
    assert_eq!(v["skipped"]["DRAUGHTING_MODEL"], 1);
    let out_path = d.join("annotated.json");
    let (code, out, err) = knotwork(&[
        "convert",
        path.to_str().unwrap(),
        "-o",
        out_path.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("skipped 1 x DRAUGHTING_MODEL"), "{out}");
}

#[test]
fn bad_files_and_paths_exit_2() {
    let d = dir("bad");
    let text = std::fs::read_to_string(part("plate_holes")).unwrap();
    let cut = d.join("cut.step");
    std::fs::write(&cut, &text[..text.len() / 2]).unwrap();
    let (code, _, err) = knotwork(&["info", cut.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(
        err.contains("cut.step: line ") && err.contains('#'),
        "{err}"
    );
    let (code, _, err) = knotwork(&["convert", &part("torus"), "-o", "out.iges"]);
    assert_eq!(code, 2);
    assert!(err.contains(".json, .step or .stp"), "{err}");
    // a failed conversion leaves no file
    let target = d.join("never.step");
    let (code, _, _) = knotwork(&[
        "convert",
        cut.to_str().unwrap(),
        "-o",
        target.to_str().unwrap(),
    ]);
    assert_eq!(code, 2);
    assert!(!target.exists());
}
