//! `knotwork examples` and `--example NAME`: every embedded example is listed, reads,
//! meshes without a non-manifold edge, and writes out as JSON and STEP that read back
//! with the same faces.

mod common;

use common::knotwork;

const NAMES: [&str; 8] = [
    "bracket", "teapot", "revolved", "ruled", "loft", "pipe", "drilled", "csg",
];

/// The examples that are one surface (an open shell of one face), not a solid.
const LONE_FACES: [&str; 2] = ["ruled", "pipe"];

/// The mesh report of example `name`, its mesh written into `d`.
fn mesh_report(name: &str, d: &std::path::Path) -> serde_json::Value {
    let stl = d.join(format!("{name}.stl"));
    let args = [
        "mesh",
        "--example",
        name,
        "-o",
        stl.to_str().unwrap(),
        "--json",
    ];
    let (code, out, err) = knotwork(&args);
    assert_eq!(code, 0, "{name}: {err}");
    serde_json::from_str(&out).unwrap()
}

fn faces(args: &[&str]) -> u64 {
    let (code, out, err) = knotwork(args);
    assert_eq!(code, 0, "{args:?}: {err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    v["faces"].as_u64().unwrap()
}

#[test]
fn every_example_is_listed_reads_meshes_and_writes_out() {
    let (code, list, err) = knotwork(&["examples"]);
    assert_eq!(code, 0, "{err}");
    let listed: Vec<&str> = list
        .lines()
        .filter_map(|l| l.split_whitespace().next())
        .collect();
    assert_eq!(listed, NAMES, "{list}");
    assert!(
        list.lines().all(|l| l.split_whitespace().count() > 3),
        "{list}"
    );
    let d = std::env::temp_dir().join(format!("kw-examples-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    for name in NAMES {
        let n = faces(&["info", "--example", name, "--json"]);
        assert!(n > 0, "{name}");
        let r = mesh_report(name, &d);
        assert_eq!(r["edges_used_more"].as_u64(), Some(0), "{name}");
        assert!(r["triangles"].as_u64().unwrap() > 0, "{name}");
        for ext in ["json", "step"] {
            let f = d.join(format!("{name}.{ext}"));
            let (code, _, err) = knotwork(&["examples", name, "-o", f.to_str().unwrap()]);
            // a lone surface goes as an open shell of its one face
            assert_eq!(code, 0, "{name}.{ext}: {err}");
            assert_eq!(
                faces(&["info", f.to_str().unwrap(), "--json"]),
                n,
                "{name}.{ext}"
            );
        }
        // Printed, an example is its source.
        let (code, text, _) = knotwork(&["examples", name]);
        assert_eq!(code, 0);
        assert!(!text.trim().is_empty(), "{name}");
    }
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn closed_examples_mesh_closed_and_the_teapot_keeps_its_open_rim() {
    let d = std::env::temp_dir().join(format!("kw-examples-closed-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    for (name, closed) in [
        ("bracket", true),
        ("revolved", true),
        ("loft", true),
        ("drilled", true),
        ("csg", true),
        ("teapot", false),
    ] {
        let r = mesh_report(name, &d);
        assert_eq!(
            r["edges_used_once"].as_u64() == Some(0),
            closed,
            "{name}: {r}"
        );
    }
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn unknown_examples_and_an_example_beside_a_file_are_refused() {
    let (code, _, err) = knotwork(&["examples", "nope"]);
    assert_eq!(code, 2);
    assert!(err.contains("nope") && err.contains("teapot"), "{err}");
    let (code, _, err) = knotwork(&["info", "--example", "nope"]);
    assert_eq!(code, 2, "{err}");
    let (code, _, _) = knotwork(&["info", "docs/examples/block.json", "--example", "teapot"]);
    assert_eq!(code, 2);
    let (code, _, _) = knotwork(&["examples", "-o", "x.json"]);
    assert_eq!(code, 2);
}

#[test]
fn eval_and_csg_take_the_examples_they_can_read() {
    for name in LONE_FACES {
        let (code, out, err) = knotwork(&["eval", "--example", name, "--json"]);
        assert_eq!(code, 0, "{name}: {err}");
        assert!(out.contains("\"point\""), "{name}: {out}");
    }
    let (code, _, err) = knotwork(&["eval", "--example", "teapot"]);
    assert_eq!(code, 2);
    assert!(err.contains("ruled") && err.contains("pipe"), "{err}");
    let d = std::env::temp_dir().join(format!("kw-examples-csg-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let out = d.join("part.stl");
    for name in ["csg", "drilled"] {
        let args = [
            "csg",
            "--example",
            name,
            "-o",
            out.to_str().unwrap(),
            "--depth",
            "5",
            "--json",
        ];
        let (code, text, err) = knotwork(&args);
        assert_eq!(code, 0, "{name}: {err}");
        let r: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(r["edges_used_once"].as_u64(), Some(0), "{name}");
        assert!(
            r["volume_rel_error"].as_f64().unwrap().abs() < 1e-3,
            "{name}: {text}"
        );
    }
    // The bracket's extruded B-spline profile has no field.
    std::fs::remove_file(&out).unwrap();
    let (code, _, err) = knotwork(&["csg", "--example", "bracket", "-o", out.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(!out.exists());
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn boolean_takes_examples_as_operands_after_its_files() {
    let d = std::env::temp_dir().join(format!("kw-examples-bool-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let out = d.join("common.json");
    let o = out.to_str().unwrap();
    let args = [
        "boolean",
        "common",
        "--example",
        "drilled",
        "--example",
        "csg",
        "-o",
        o,
        "--json",
    ];
    let (code, text, err) = knotwork(&args);
    assert_eq!(code, 0, "{err}");
    let r: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(
        (r["solids"].as_u64(), r["valid"].as_bool()),
        (Some(1), Some(true)),
        "{text}"
    );
    // A file first, then an example: the block minus the CSG part's box and hole.
    let block = concat!(env!("CARGO_MANIFEST_DIR"), "/../docs/examples/block.json");
    let (code, _, err) = knotwork(&["boolean", "cut", block, "--example", "csg", "-o", o]);
    assert_eq!(code, 0, "{err}");
    for args in [
        vec!["boolean", "fuse", "--example", "drilled", "-o", o],
        vec![
            "boolean",
            "fuse",
            "--example",
            "ruled",
            "--example",
            "drilled",
            "-o",
            o,
        ],
    ] {
        std::fs::remove_file(&out).ok();
        let (code, _, err) = knotwork(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(!out.exists());
    }
    std::fs::remove_dir_all(&d).unwrap();
}
