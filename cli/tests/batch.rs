//! Several inputs in one command: `info`, `mesh` and `convert` take files and
//! directories, report one line per file in the order given, try every file whatever
//! the others do, and exit 1 if any failed. Progress bars never reach a pipe.

mod common;

use common::knotwork;
use std::path::{Path, PathBuf};

fn scratch(name: &str) -> PathBuf {
    common::scratch(&format!("batch-{name}"))
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

/// A directory of three models, one of them broken, and a nested one.
fn corpus(d: &Path) -> PathBuf {
    let c = d.join("corpus");
    std::fs::create_dir_all(c.join("nested")).unwrap();
    let examples = root().join("docs/examples");
    std::fs::copy(examples.join("block.json"), c.join("a_block.json")).unwrap();
    std::fs::write(
        c.join("b_broken.json"),
        "{\"type\": \"model\", \"version\": 1,",
    )
    .unwrap();
    std::fs::copy(
        root().join("tests/reference/fixtures/step/sphere.step"),
        c.join("nested/sphere.step"),
    )
    .unwrap();
    std::fs::write(c.join("notes.txt"), "not a model").unwrap();
    c
}

#[test]
fn info_reports_every_file_in_order_and_exits_1_when_one_fails() {
    let d = scratch("info");
    let c = corpus(&d);
    let drill = root().join("docs/examples/drill.json");
    let (code, out, err) = knotwork(&["info", c.to_str().unwrap(), drill.to_str().unwrap()]);
    assert_eq!(code, 1, "{out}{err}");
    let lines: Vec<&str> = out.lines().collect();
    // the directory's three model files sorted (the text file is not one), then the file
    assert_eq!(lines.len(), 5, "{out}");
    assert!(lines[0].contains("a_block.json: 6 faces, 1 solids") && lines[0].ends_with("valid"));
    assert!(
        lines[1].contains("b_broken.json: error: line"),
        "{}",
        lines[1]
    );
    assert!(
        lines[2].contains("nested/sphere.step: 1 faces, 1 solids"),
        "{}",
        lines[2]
    );
    assert!(lines[3].contains("drill.json: "), "{}", lines[3]);
    assert_eq!(lines[4], "4 files: 3 done, 1 failed");
    // a batch line's figures are the single run's
    let (_, single, _) = knotwork(&["info", c.join("a_block.json").to_str().unwrap()]);
    let volume = single
        .lines()
        .find_map(|l| l.trim().strip_prefix("volume "))
        .unwrap();
    assert!(
        lines[0].contains(&format!("volume {volume}")),
        "{single}\n{}",
        lines[0]
    );
    // --json: one array, an object per file, the failed one with its error
    let (code, out, _) = knotwork(&["info", c.to_str().unwrap(), "--json"]);
    assert_eq!(code, 1);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let a = v.as_array().unwrap();
    assert_eq!(a.len(), 3);
    assert_eq!(a[0]["faces"], 6);
    assert!(a[1]["error"].as_str().unwrap().contains("b_broken.json"));
    assert_eq!(a[2]["solids"], 1);
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn mesh_and_convert_write_one_file_per_input_mirroring_the_tree() {
    let d = scratch("write");
    let c = corpus(&d);
    std::fs::remove_file(c.join("b_broken.json")).unwrap();
    let meshes = d.join("meshes");
    let (code, out, err) = knotwork(&[
        "mesh",
        c.to_str().unwrap(),
        "-o",
        meshes.to_str().unwrap(),
        "--format",
        "obj",
    ]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(out
        .lines()
        .all(|l| l.ends_with("closed and manifold") || l.contains("files")));
    assert!(meshes.join("a_block.obj").is_file());
    assert!(meshes.join("nested/sphere.obj").is_file());
    let models = d.join("models");
    let (code, out, err) = knotwork(&[
        "convert",
        c.to_str().unwrap(),
        "-o",
        models.to_str().unwrap(),
        "--to",
        "step",
        "--json",
    ]);
    assert_eq!(code, 0, "{out}{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v.as_array().unwrap().len(), 2);
    // what was written reads back with the same faces
    for (file, faces) in [("a_block.step", 6), ("nested/sphere.step", 1)] {
        let (code, out, err) = knotwork(&["info", models.join(file).to_str().unwrap(), "--json"]);
        assert_eq!(code, 0, "{err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        assert_eq!(v["faces"], faces, "{file}");
    }
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn batches_refuse_what_they_cannot_do_before_any_work() {
    let d = scratch("refuse");
    let c = corpus(&d);
    let out = d.join("out");
    let o = out.to_str().unwrap();
    let block = root().join("docs/examples/block.json");
    let b = block.to_str().unwrap();
    let other = d.join("block.json");
    std::fs::copy(&block, &other).unwrap();
    let cases: [(&[&str], &str); 3] = [
        // two inputs that would write one file
        (
            &["mesh", b, other.to_str().unwrap(), "-o", o],
            "would both write",
        ),
        (
            &["mesh", c.to_str().unwrap(), "-o", o, "--format", "dxf"],
            "--format",
        ),
        (&["convert", c.to_str().unwrap(), "-o", o], "--to"),
    ];
    for (args, says) in cases {
        let (code, _, err) = knotwork(args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(says), "{args:?}: {err}");
    }
    assert!(!out.join("block.stl").exists());
    // a missing file is that file's failure, not the batch's: the others still run
    let missing = d.join("missing.json");
    let (code, lines, _) = knotwork(&["info", missing.to_str().unwrap(), b]);
    assert_eq!(code, 1);
    assert!(
        lines.contains("missing.json: error: No such file"),
        "{lines}"
    );
    assert!(lines.contains("block.json: 6 faces"), "{lines}");
    // a directory with no model file holds no shape: exit 1
    let empty = d.join("nothing");
    std::fs::create_dir_all(&empty).unwrap();
    let (code, _, err) = knotwork(&["info", empty.to_str().unwrap()]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("no model files"), "{err}");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn progress_never_reaches_a_pipe_and_json_stays_clean() {
    let d = scratch("progress");
    let out = d.join("teapot.stl");
    // long enough in the test build (seconds) for a bar to appear on a terminal
    let (code, stdout, stderr) = knotwork(&[
        "mesh",
        "--example",
        "teapot",
        "-o",
        out.to_str().unwrap(),
        "--tolerance",
        "0.0003",
        "--json",
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(stderr, "");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert!(v["seconds"].as_f64().unwrap() > 0.0);
    std::fs::remove_dir_all(&d).unwrap();
}
