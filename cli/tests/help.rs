//! Every `--help` shows examples, and each example runs as written from the repository
//! root (its outputs going to a scratch directory) and succeeds.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

const COMMANDS: [&str; 9] = [
    "eval", "info", "check", "convert", "mesh", "boolean", "csg", "render", "examples",
];

/// The example command lines of a help text: the lines under `Examples:`.
fn examples(help: &str) -> Vec<String> {
    help.lines()
        .skip_while(|l| !l.starts_with("Examples:"))
        .skip(1)
        .take_while(|l| l.starts_with("  knotwork"))
        .map(|l| l.trim().to_string())
        .collect()
}

/// Runs one example in `scratch`, the repository's files named by absolute path.
fn run(example: &str, root: &Path, scratch: &Path) -> (i32, String) {
    let args: Vec<String> = example
        .split_whitespace()
        .skip(1)
        .map(|a| {
            if ["docs/", "cli/", "tests/"].iter().any(|d| a.starts_with(d)) {
                root.join(a).display().to_string()
            } else {
                a.to_string()
            }
        })
        .collect();
    let out = Command::new(env!("CARGO_BIN_EXE_knotwork"))
        .args(&args)
        .current_dir(scratch)
        .output()
        .expect("the binary runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn every_help_has_examples_and_each_runs_as_written() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let scratch = std::env::temp_dir().join(format!("kw-help-{}", std::process::id()));
    std::fs::create_dir_all(&scratch).unwrap();
    let (code, top, err) = common::knotwork(&["--help"]);
    assert_eq!(code, 0, "{err}");
    let mut all = examples(&top);
    assert!(all.len() >= 3, "{top}");
    for command in COMMANDS {
        let (code, help, err) = common::knotwork(&[command, "--help"]);
        assert_eq!(code, 0, "{command}: {err}");
        let own = examples(&help);
        assert!(!own.is_empty(), "{command} --help has no examples:\n{help}");
        for e in &own {
            assert!(
                e.starts_with(&format!("knotwork {command}")),
                "{command}: {e}"
            );
        }
        all.extend(own);
    }
    // In the order shown, so an example may read what one before it wrote.
    for e in &all {
        let (code, err) = run(e, &root, &scratch);
        assert_eq!(code, 0, "`{e}` failed: {err}");
    }
    std::fs::remove_dir_all(&scratch).unwrap();
}
