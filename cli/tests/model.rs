//! `knotwork info`, `check` and `mesh` end to end: the embedded default model, model
//! files, every mesh format, invalid models (exit 1) and bad input (exit 2).

mod common;

use common::knotwork;

fn dir() -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("kw-model-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn default_model_info_is_a_valid_closed_solid() {
    let (code, out, err) = knotwork(&["info", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["solids"], 1);
    assert_eq!(v["shells"], 1);
    assert_eq!(v["valid"], true);
    assert_eq!(v["problems"].as_array().unwrap().len(), 0);
    // 8 profile curves and 3 holes: 11 side faces and 2 caps
    assert_eq!(v["faces"], 13);
    let volume = v["volume"].as_f64().unwrap();
    let area = v["area"].as_f64().unwrap();
    let bbox: Vec<Vec<f64>> = serde_json::from_value(v["bbox"].clone()).unwrap();
    // the plate is 10 thick on z = 0, 60 wide in x
    assert_eq!(bbox[0][2].abs(), 0.0);
    assert!((bbox[1][2] - 10.0).abs() < 1e-12);
    assert!((bbox[1][0] - 60.0).abs() < 1e-12 && bbox[0][0].abs() < 1e-12);
    // volume = cap area x thickness: the caps are 2 / (area - side area) of... check
    // the closed form of the holes instead: 60 x 40 rounded (r 6) minus three circles,
    // plus the wave, bounds it
    let plate = 60.0 * 40.0 - (4.0 - std::f64::consts::PI) * 36.0;
    let holes = std::f64::consts::PI * (36.0 + 36.0 + 9.0);
    assert!(volume > (plate - holes) * 10.0 && volume < (plate - holes + 60.0 * 6.0) * 10.0);
    assert!(area > 0.0);
}

#[test]
fn default_model_meshes_closed_in_every_format() {
    let d = dir();
    for ext in ["stl", "obj", "ply", "glb"] {
        let out_path = d.join(format!("bracket.{ext}"));
        let p = out_path.to_str().unwrap();
        let (code, out, err) = knotwork(&["mesh", "-o", p, "--tolerance", "0.01", "--json"]);
        assert_eq!(code, 0, "{ext}: {err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        assert_eq!(v["edges_used_once"], 0, "{ext}");
        assert_eq!(v["edges_used_more"], 0, "{ext}");
        assert!(v["max_deviation"].as_f64().unwrap() <= 0.01);
        let tris = v["triangles"].as_u64().unwrap() as usize;
        let bytes = std::fs::read(&out_path).unwrap();
        match ext {
            "stl" => {
                assert_eq!(bytes.len(), 84 + 50 * tris);
                assert_eq!(
                    u32::from_le_bytes(bytes[80..84].try_into().unwrap()) as usize,
                    tris
                );
            }
            "obj" => {
                let text = String::from_utf8(bytes).unwrap();
                assert_eq!(text.lines().filter(|l| l.starts_with("f ")).count(), tris);
            }
            "ply" => {
                let text = String::from_utf8_lossy(&bytes);
                assert!(text.starts_with("ply\nformat binary_little_endian 1.0\n"));
                assert!(text.contains(&format!("element face {tris}\n")));
            }
            "glb" => {
                assert_eq!(&bytes[..4], b"glTF");
                assert_eq!(
                    u32::from_le_bytes(bytes[8..12].try_into().unwrap()) as usize,
                    bytes.len()
                );
            }
            _ => unreachable!(),
        }
    }
}

#[test]
fn check_exits_1_on_an_open_solid() {
    // a boxed solid is valid; a "solid" whose shell is a single square face is not
    let d = dir();
    let ok = d.join("box.json");
    std::fs::write(
        &ok,
        r#"{"type":"model","version":1,"units":"mm","tolerance":1e-7,
        "features":[{"type":"box","min":[0,0,0],"max":[1,1,1]}]}"#,
    )
    .unwrap();
    let (code, out, _) = knotwork(&["check", ok.to_str().unwrap()]);
    assert_eq!(code, 0, "{out}");
    let open = d.join("open.json");
    std::fs::write(
        &open,
        r#"{"type":"model","version":1,"units":"mm","tolerance":1e-7,
        "surfaces":[{"type":"plane","frame":{"origin":[0,0,0],"z":[0,0,1],"x":[1,0,0]}}],
        "curves":[{"type":"line","origin":[0,0,0],"direction":[1,0,0]},
                  {"type":"line","origin":[1,0,0],"direction":[0,1,0]},
                  {"type":"line","origin":[1,1,0],"direction":[-1,0,0]},
                  {"type":"line","origin":[0,1,0],"direction":[0,-1,0]}],
        "vertices":[{"point":[0,0,0],"tolerance":1e-7},{"point":[1,0,0],"tolerance":1e-7},
                    {"point":[1,1,0],"tolerance":1e-7},{"point":[0,1,0],"tolerance":1e-7}],
        "edges":[{"curve":0,"range":[0,1],"start":0,"end":1},{"curve":1,"range":[0,1],"start":1,"end":2},
                 {"curve":2,"range":[0,1],"start":2,"end":3},{"curve":3,"range":[0,1],"start":3,"end":0}],
        "loops":[[
          {"edge":0,"reversed":false,"pcurve":{"type":"nurbs_curve","degree":1,"knots":[0,0,1,1],"control_points":[[0,0],[1,0]]}},
          {"edge":1,"reversed":false,"pcurve":{"type":"nurbs_curve","degree":1,"knots":[0,0,1,1],"control_points":[[1,0],[1,1]]}},
          {"edge":2,"reversed":false,"pcurve":{"type":"nurbs_curve","degree":1,"knots":[0,0,1,1],"control_points":[[1,1],[0,1]]}},
          {"edge":3,"reversed":false,"pcurve":{"type":"nurbs_curve","degree":1,"knots":[0,0,1,1],"control_points":[[0,1],[0,0]]}}]],
        "faces":[{"surface":0,"outer":0}],
        "shells":[{"faces":[0]}],
        "solids":[{"shells":[0]}]}"#,
    )
    .unwrap();
    let (code, out, err) = knotwork(&["check", open.to_str().unwrap()]);
    assert_eq!(code, 1, "{out} {err}");
    assert!(out.contains("used by 1 face loops"), "{out}");
    let (code, out, _) = knotwork(&["info", "--json", open.to_str().unwrap()]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["valid"], false);
    assert!(v["volume"].is_null());
    assert!((v["area"].as_f64().unwrap() - 1.0).abs() < 1e-12);
}

#[test]
fn bad_input_exits_2_and_names_the_place() {
    let d = dir();
    let cases = [
        (
            "version.json",
            r#"{"type":"model","version":7,"units":"mm","tolerance":1e-7}"#,
            "version",
        ),
        (
            "field.json",
            r#"{"type":"model","version":1,"units":"mm","tolerance":1e-7,"colour":1}"#,
            "colour",
        ),
        (
            "index.json",
            r#"{"type":"model","version":1,"units":"mm","tolerance":1e-7,"edges":[{"curve":3,"range":[0,1],"start":0,"end":0}]}"#,
            "edges[0].curve",
        ),
        (
            "units.json",
            r#"{"type":"model","version":1,"units":"furlong","tolerance":1e-7}"#,
            "furlong",
        ),
        ("trunc.json", r#"{"type":"model","version":1,"#, "line 1"),
    ];
    for (name, text, needle) in cases {
        let p = d.join(name);
        std::fs::write(&p, text).unwrap();
        let (code, _, err) = knotwork(&["info", p.to_str().unwrap()]);
        assert_eq!(code, 2, "{name}: {err}");
        assert!(err.contains(needle), "{name}: {err}");
    }
    let (code, _, err) = knotwork(&["mesh", "-o", d.join("x.xyz").to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains(".stl"), "{err}");
    let (code, _, err) = knotwork(&[
        "mesh",
        "-o",
        d.join("x.stl").to_str().unwrap(),
        "--tolerance",
        "-1",
    ]);
    assert_eq!(code, 2, "{err}");
}
