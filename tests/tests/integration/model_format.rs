//! The JSON model document: every kind of model written and read back is equal to the
//! original (bit for bit: same arena, same numbers), and reading is strict.

use knotwork::geometry::SurfaceGeom;
use knotwork::geometry::{circle_uv, Frame};
use knotwork::math::{DVec2, DVec3, Tolerance};
use knotwork::topology::faces;
use knotwork::topology::primitives;
use knotwork::topology::sew;
use knotwork::topology::Model;
use knotwork_io::json::{model_to_json, parse_model, Units};

fn round_trip(m: &Model) {
    let text = model_to_json(m, Units::Mm).unwrap();
    let (back, units) = parse_model(&text, "rt.json").unwrap();
    assert_eq!(units, Units::Mm);
    assert_eq!(&back, m, "the model read back differs");
    assert_eq!(model_to_json(&back, Units::Mm).unwrap(), text);
}

#[test]
fn primitives_round_trip() {
    let mut m = Model::new(Tolerance::new(1e-7).unwrap());
    let f = Frame::new(
        DVec3::new(1.0, 2.0, 3.0),
        DVec3::new(0.3, -0.2, 1.0),
        DVec3::X,
    )
    .unwrap();
    primitives::add_box(&mut m, DVec3::ZERO, DVec3::new(1.0, 2.0, 3.0)).unwrap();
    primitives::add_cylinder(&mut m, f, 2.0, 5.0).unwrap();
    primitives::add_cone(&mut m, f, 2.0, 5.0).unwrap();
    primitives::add_sphere(&mut m, f, 3.0).unwrap();
    primitives::add_torus(&mut m, f, 5.0, 1.5).unwrap();
    round_trip(&m);
}

#[test]
fn trimmed_and_extruded_round_trip() {
    let mut m = Model::new(Tolerance::new(1e-7).unwrap());
    let outer = knotwork_tests::rectangle_loop(DVec2::ZERO, DVec2::new(3.0, 2.0));
    let hole = circle_uv(DVec2::new(1.5, 1.0), 0.5, true).unwrap();
    let plane = SurfaceGeom::Plane(knotwork::geometry::Plane {
        frame: Frame::new(DVec3::ZERO, DVec3::new(0.1, 0.2, 1.0), DVec3::X).unwrap(),
    });
    faces::add_trimmed_face(&mut m, plane, &[outer, vec![hole]]).unwrap();
    let (bracket, _) = parse_model(
        include_str!("../../../cli/src/defaults/bracket.json"),
        "bracket",
    )
    .unwrap();
    round_trip(&bracket);
    round_trip(&m);
}

#[test]
fn sewn_teapot_round_trips() {
    let patches =
        knotwork_io::bpt::read_bpt("teapot.bpt", include_str!("../../data/teapot.bpt")).unwrap();
    let mut m = Model::new(Tolerance::new(1e-6).unwrap());
    let faces: Vec<_> = patches
        .into_iter()
        .map(|p| faces::add_face_on_natural_boundary(&mut m, SurfaceGeom::Nurbs(p)).unwrap())
        .collect();
    sew::sew(&mut m, &faces, 1e-6).unwrap();
    round_trip(&m);
}

#[test]
fn reading_is_strict_and_names_the_place() {
    let base = r#""type":"model","version":1,"units":"mm","tolerance":1e-7"#;
    let cases = [
        (format!("{{{base},\"extra\":1}}"), "extra"),
        (r#"{"type":"model","version":2,"units":"mm","tolerance":1e-7}"#.to_string(), "version"),
        (format!("{{{base},\"vertices\":[{{\"point\":[0,0,\"x\"],\"tolerance\":1e-7}}]}}"), "line"),
        (format!("{{{base},\"faces\":[{{\"surface\":0,\"outer\":0}}]}}"), "faces[0].surface"),
        (
            format!("{{{base},\"surfaces\":[{{\"type\":\"plane\",\"frame\":{{\"origin\":[0,0,0],\"z\":[0,0,2],\"x\":[1,0,0]}}}}]}}"),
            "surfaces[0].frame",
        ),
        (
            format!("{{{base},\"curves\":[{{\"type\":\"line\",\"origin\":[0,0,0],\"direction\":[0,0,0]}}]}}"),
            "curves[0].direction",
        ),
        (format!("{{{base},\"vertices\":[{{\"point\":[0,0,0],\"tolerance\":-1}}]}}"), "vertices[0]"),
        (r#"{"type":"model","version":1,"units":"mm","tolerance":-1}"#.to_string(), "tolerance"),
    ];
    for (text, needle) in cases {
        let e = parse_model(&text, "bad.json").unwrap_err().to_string();
        assert!(e.contains(needle), "{needle}: {e}");
    }
}

#[test]
fn schema_names_every_field_the_reader_knows() {
    // the schema's top-level properties are exactly the fields of a written document
    let schema: serde_json::Value =
        serde_json::from_str(include_str!("../../../docs/schema/model.schema.json")).unwrap();
    let mut props: Vec<String> = schema["properties"]
        .as_object()
        .unwrap()
        .keys()
        .cloned()
        .collect();
    props.sort();
    let mut m = Model::new(Tolerance::new(1e-7).unwrap());
    primitives::add_box(&mut m, DVec3::ZERO, DVec3::ONE).unwrap();
    let doc: serde_json::Value =
        serde_json::from_str(&model_to_json(&m, Units::M).unwrap()).unwrap();
    let mut fields: Vec<String> = doc.as_object().unwrap().keys().cloned().collect();
    fields.push("features".into()); // written only when present
    fields.sort();
    assert_eq!(props, fields);
    // and each feature type of the reader is in the schema
    let features = schema["$defs"]["feature"]["oneOf"].as_array().unwrap();
    let names: Vec<&str> = features
        .iter()
        .map(|f| f["properties"]["type"]["const"].as_str().unwrap())
        .collect();
    for t in [
        "box",
        "cylinder_solid",
        "cone_solid",
        "sphere_solid",
        "torus_solid",
        "extruded_solid",
        "union",
        "difference",
        "intersection",
    ] {
        assert!(names.contains(&t), "{t}");
    }
}

/// Boolean features evaluate when the document is read, nesting freely; only the
/// result joins the model, an empty result adds no solid, and a case the Booleans
/// refuse names the feature.
#[test]
fn boolean_features_build_their_result_only() {
    use knotwork::topology::mass;
    use knotwork_io::json::parse_model;
    use std::f64::consts::PI;
    let model = |features: &str| {
        format!(
            r#"{{"type": "model", "version": 1, "units": "mm", "tolerance": 1e-7,
                "features": [{features}]}}"#
        )
    };
    let cyl = r#"{"type": "cylinder_solid", "frame": {"origin": [2, 2, -1], "z": [0, 0, 1],
                  "x": [1, 0, 0]}, "radius": 1, "height": 4}"#;
    let plate = r#"{"type": "box", "min": [0, 0, 0], "max": [4, 4, 2]}"#;
    let text = model(&format!(
        r#"{{"type": "union", "operands": [
             {{"type": "difference", "operands": [{plate}, {cyl}]}},
             {{"type": "box", "min": [0.5, 0.5, 1], "max": [3.5, 3.5, 3]}}]}}"#
    ));
    let (m, _) = parse_model(&text, "t.json").unwrap();
    assert_eq!(m.solids().len(), 1);
    let shell = m.solid(m.solids()[0]).unwrap().shells[0];
    // the plate with its hole, and the block over the hole: their common part is the
    // block's lower half less the hole's piece in it
    let want = (32.0 - 2.0 * PI) + 18.0 - (9.0 - PI);
    let got = mass::shell_volume(&m, shell).unwrap();
    assert!((got - want).abs() < 1e-9 * want, "{got} vs {want}");
    // a countersink: a frustum (cone_solid with a top radius) whose top is on the
    // plate's top face, cut from it
    let sink = r#"{"type": "cone_solid", "frame": {"origin": [2, 2, 1], "z": [0, 0, 1],
                   "x": [1, 0, 0]}, "radius": 0.5, "top_radius": 1.5, "height": 1}"#;
    let (m, _) = parse_model(
        &model(&format!(
            r#"{{"type": "difference", "operands": [{plate}, {sink}]}}"#
        )),
        "t.json",
    )
    .unwrap();
    let shell = m.solid(m.solids()[0]).unwrap().shells[0];
    assert_eq!(m.shell(shell).unwrap().faces.len(), 8);
    let want = 32.0 - PI * (0.25 + 0.75 + 2.25) / 3.0;
    let got = mass::shell_volume(&m, shell).unwrap();
    assert!((got - want).abs() < 1e-9 * want, "{got} vs {want}");
    // apart: nothing in common
    let text = model(
        r#"{"type": "intersection", "operands": [
             {"type": "box", "min": [0, 0, 0], "max": [1, 1, 1]},
             {"type": "box", "min": [2, 0, 0], "max": [3, 1, 1]}]}"#,
    );
    assert!(parse_model(&text, "t.json").unwrap().0.solids().is_empty());
    // an empty operand list is a shape error naming the field
    let e = parse_model(&model(r#"{"type": "union", "operands": []}"#), "t.json")
        .unwrap_err()
        .to_string();
    assert!(e.contains("features[0].operands"), "{e}");
}
