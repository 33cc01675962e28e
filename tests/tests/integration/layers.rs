//! The kernel's layers hold: no module imports one above it, in the order the crate's
//! documentation gives (math, nurbs, geometry, construct, topology, tessellate, boolean;
//! the error types below them all).

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// Layers bottom-up; a module may use its own layer and those before it. Layers of one
/// rank sit beside each other and may not use one another.
const LAYERS: &[(&str, usize)] = &[
    ("error", 0),
    ("math", 1),
    ("mesh", 2),
    ("nurbs", 2),
    ("subdivision", 3),
    ("geometry", 3),
    ("construct", 4),
    ("topology", 5),
    ("implicit", 5),
    ("tessellate", 6),
    ("boolean", 7),
];

/// What the crate root re-exports from `error`, usable by every layer.
const ROOT_ITEMS: &[&str] = &["Error", "Result", "Direction", "TrimError"];

fn kernel_src() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../kernel/src")
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            out.push(p);
        }
    }
}

/// The source without comments (doc examples use the whole crate from outside).
fn code(text: &str) -> String {
    text.lines()
        .map(|l| match l.find("//") {
            Some(i) => &l[..i],
            None => l,
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// The first path segment of every `crate::` path, `use crate::{a, b::c}` groups too.
fn crate_paths(code: &str) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    let bytes = code.as_bytes();
    let mut from = 0;
    while let Some(i) = code[from..].find("crate::") {
        let start = from + i + "crate::".len();
        from = start;
        let word_before = from - "crate::".len();
        if word_before > 0 {
            let c = bytes[word_before - 1];
            if c.is_ascii_alphanumeric() || c == b'_' {
                continue;
            }
        }
        if bytes.get(start) == Some(&b'{') {
            let mut depth = 0;
            let mut word = String::new();
            let mut at_top = true;
            for &c in &bytes[start..] {
                match c {
                    b'{' => {
                        depth += 1;
                        if depth == 1 {
                            at_top = true;
                        }
                    }
                    b'}' | b',' if depth == 1 => {
                        if at_top && !word.is_empty() {
                            out.insert(std::mem::take(&mut word));
                        }
                        word.clear();
                        at_top = true;
                        if c == b'}' {
                            break;
                        }
                    }
                    b'}' => depth -= 1,
                    b':' if depth == 1 => {
                        if at_top && !word.is_empty() {
                            out.insert(std::mem::take(&mut word));
                        }
                        at_top = false;
                    }
                    c if depth == 1 && at_top && (c.is_ascii_alphanumeric() || c == b'_') => {
                        word.push(c as char)
                    }
                    _ => {}
                }
            }
        } else {
            let word: String = code[start..]
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                .collect();
            out.insert(word);
        }
    }
    out
}

fn rank(module: &str) -> Option<usize> {
    LAYERS.iter().find(|(m, _)| *m == module).map(|&(_, r)| r)
}

#[test]
fn no_kernel_module_imports_a_layer_above_its_own() {
    let src = kernel_src();
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    assert!(files.len() > 40, "kernel sources not found in {src:?}");
    let mut broken = Vec::new();
    for file in &files {
        let rel = file.strip_prefix(&src).unwrap();
        let first = rel.iter().next().unwrap().to_str().unwrap();
        let layer = first.trim_end_matches(".rs");
        if layer == "lib" {
            continue;
        }
        let own = rank(layer).unwrap_or_else(|| panic!("{rel:?} is in no layer of LAYERS"));
        let text = std::fs::read_to_string(file).unwrap();
        for used in crate_paths(&code(&text)) {
            if used == layer || used == "self" {
                continue;
            }
            let allowed = match rank(&used) {
                Some(r) => r < own,
                None => ROOT_ITEMS.contains(&used.as_str()) && own > 0,
            };
            if !allowed {
                broken.push(format!("{} uses crate::{used}", rel.display()));
            }
        }
        if text.contains("super::super::") && rel.components().count() <= 2 {
            broken.push(format!(
                "{} reaches above its layer with super::super",
                rel.display()
            ));
        }
    }
    assert!(
        broken.is_empty(),
        "layer order broken:\n{}",
        broken.join("\n")
    );
}

#[test]
fn the_crate_documentation_lists_every_layer_in_order() {
    let lib = std::fs::read_to_string(kernel_src().join("lib.rs")).unwrap();
    let doc: String = lib
        .lines()
        .filter_map(|l| l.strip_prefix("//!"))
        .collect::<Vec<_>>()
        .join("\n");
    let modules: Vec<&str> = lib
        .lines()
        .filter_map(|l| l.strip_prefix("pub mod "))
        .map(|l| l.trim_end_matches(';'))
        .collect();
    let mut last = 0;
    for (layer, _) in LAYERS {
        if !modules.contains(layer) {
            continue;
        }
        let at = doc
            .find(&format!("[`{layer}`]"))
            .unwrap_or_else(|| panic!("lib.rs's documentation does not list [`{layer}`]"));
        assert!(at >= last, "lib.rs lists [`{layer}`] out of layer order");
        last = at;
    }
    for m in &modules {
        assert!(rank(m).is_some(), "module {m} is in no layer of LAYERS");
    }
}

#[test]
fn the_path_scan_sees_grouped_and_nested_imports() {
    let found = crate_paths(
        "use crate::{math::DVec2, nurbs::{A, B}, Error};\nlet x = crate::topology::Model::new();\nsupercrate::x",
    );
    let want: BTreeSet<String> = ["math", "nurbs", "Error", "topology"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    assert_eq!(found, want);
}
