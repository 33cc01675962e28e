//! The error classes, across commands: one line that says what is wrong and where (the
//! file, and the line and column, the entity `#id` or the JSON field), exit 2 for bad
//! usage or input that cannot be read, exit 1 for an invalid model or a file that holds
//! no shape, never a panic or a backtrace, and no output file left behind by a failed
//! command.

mod common;

use common::knotwork;
use std::path::{Path, PathBuf};

fn scratch(name: &str) -> PathBuf {
    common::scratch(&format!("errors-{name}"))
}

fn write(d: &Path, name: &str, text: &str) -> String {
    let p = d.join(name);
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

/// A STEP file whose DATA section is `data`.
fn step(data: &str) -> String {
    format!(
        "ISO-10303-21;\nHEADER;\nFILE_DESCRIPTION((''),'2;1');\nFILE_NAME('x','',(''),(''),'','','');\nFILE_SCHEMA(('AUTOMOTIVE_DESIGN'));\nENDSEC;\nDATA;\n{data}ENDSEC;\nEND-ISO-10303-21;\n"
    )
}

/// An input of each error class: its name, the text, the exit code and what the one
/// line must say.
fn inputs(d: &Path) -> Vec<(&'static str, String, i32, Vec<&'static str>)> {
    vec![
        (
            "json syntax",
            write(
                d,
                "syntax.json",
                "{\"type\": \"model\",\n \"version\": 1,\n ]",
            ),
            2,
            vec!["syntax.json: line 3, column"],
        ),
        (
            "json field",
            write(
                d,
                "field.json",
                r#"{"type": "model", "version": 1, "units": "mm", "tolerance": 1e-7,
 "features": [{"type": "box", "min": [0, 0, 0], "max": [0, 20, 30]}]}"#,
            ),
            2,
            vec!["field.json: field `features[0]"],
        ),
        (
            "step syntax",
            write(d, "cut.step", &step("#1=CARTESIAN_POINT('',(0.,0.,0.)")),
            2,
            vec!["cut.step: line", "#1"],
        ),
        (
            "step reference",
            write(
                d,
                "dangling.step",
                &step("#1=CARTESIAN_POINT('',(0.,0.,0.));\n#2=MANIFOLD_SOLID_BREP('',#9);\n"),
            ),
            2,
            vec!["dangling.step: line 9: #2: refers to #9"],
        ),
        (
            "unreadable",
            d.join("missing.json").display().to_string(),
            2,
            vec!["missing.json: No such file"],
        ),
        (
            "step without a shape",
            write(
                d,
                "points.step",
                &step("#1=CARTESIAN_POINT('',(0.,0.,0.));\n"),
            ),
            1,
            vec!["points.step: the file holds no shape"],
        ),
        (
            "json without a shape",
            write(
                d,
                "empty.json",
                r#"{"type": "model", "version": 1, "units": "mm", "tolerance": 1e-7}"#,
            ),
            1,
            vec!["empty.json: the document holds no shape"],
        ),
    ]
}

/// The commands that read a model and write a file, with their output's extension.
const WRITERS: [(&str, &str); 3] = [("mesh", "stl"), ("convert", "step"), ("render", "png")];

fn assert_one_clear_line(what: &str, err: &str, says: &[&str]) {
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 1, "{what}: {err}");
    assert!(lines[0].starts_with("error: "), "{what}: {err}");
    for s in says {
        assert!(lines[0].contains(s), "{what}: `{s}` not in {err}");
    }
    assert!(
        !err.contains("panicked") && !err.contains("backtrace"),
        "{what}: {err}"
    );
}

#[test]
fn every_error_class_is_one_line_with_its_exit_code_and_no_output_left() {
    let d = scratch("classes");
    for (what, file, code, says) in inputs(&d) {
        let (c, out, err) = knotwork(&["info", &file]);
        assert_eq!(c, code, "info {what}: {err}");
        assert_eq!(out, "", "info {what}");
        assert_one_clear_line(what, &err, &says);
        for (command, ext) in WRITERS {
            let output = d.join(format!("out.{ext}"));
            let (c, _, err) = knotwork(&[command, &file, "-o", output.to_str().unwrap()]);
            assert_eq!(c, code, "{command} {what}: {err}");
            assert_one_clear_line(what, &err, &says);
            assert!(
                !output.exists(),
                "{command} {what} left {}",
                output.display()
            );
        }
    }
    // nothing but the inputs: no temporary file was left either
    let left: Vec<_> = std::fs::read_dir(&d)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| !n.ends_with(".json") && !n.ends_with(".step"))
        .collect();
    assert!(left.is_empty(), "{left:?}");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn an_invalid_model_exits_1_and_says_why() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let open = root.join("docs/examples/open_square.json");
    let (code, out, err) = knotwork(&["check", open.to_str().unwrap()]);
    assert_eq!(code, 1, "{err}");
    assert!(
        out.contains("5 problems") && out.contains("edge#0"),
        "{out}"
    );
}

#[test]
fn a_write_that_fails_leaves_nothing_and_names_the_file() {
    let d = scratch("write");
    let into = d.join("no/such/dir/bracket.stl");
    for (command, ext) in WRITERS {
        let target = into.with_extension(ext);
        let (code, _, err) = knotwork(&[command, "-o", target.to_str().unwrap()]);
        assert_eq!(code, 2, "{command}: {err}");
        assert_one_clear_line(command, &err, &["no/such/dir/bracket", "No such file"]);
    }
    assert_eq!(std::fs::read_dir(&d).unwrap().count(), 0);
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn usage_errors_exit_2_with_a_hint() {
    for args in [
        &["mesh", "--tolerance"][..],
        &["frobnicate"][..],
        &["render", "-o", "x.png", "--view", "sideways"][..],
        &["mesh", "-o", "x.stl", "--tolerance", "0"][..],
    ] {
        let (code, out, err) = knotwork(args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert_eq!(out, "", "{args:?}");
        assert!(err.starts_with("error: "), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
    // clap's usage errors end with where to look
    let (_, _, err) = knotwork(&["frobnicate"]);
    assert!(err.contains("--help"), "{err}");
}
