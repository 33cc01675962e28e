//! Mutated model documents never panic: each number of a written model replaced by an
//! arbitrary value (NaN and infinities arrive as huge or odd values: JSON has neither)
//! or an index knocked out of range gives a model or a typed error, and a model that
//! reads meshes or fails with an error.

use knotwork::tessellate;
use knotwork::tessellate::MeshOptions;
use knotwork::topology::bbox;
use knotwork_io::json::{model_to_json, parse_model, Units};
use proptest::prelude::*;
use serde_json::Value;

fn numbers(v: &Value, out: &mut Vec<String>, path: String) {
    match v {
        Value::Number(_) => out.push(path),
        Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                numbers(x, out, format!("{path}/{i}"));
            }
        }
        Value::Object(o) => {
            for (k, x) in o {
                numbers(x, out, format!("{path}/{k}"));
            }
        }
        _ => {}
    }
}

fn written_bracket() -> Value {
    let (m, _) = parse_model(
        include_str!("../../../cli/src/defaults/bracket.json"),
        "bracket",
    )
    .unwrap();
    serde_json::from_str(&model_to_json(&m, Units::Mm).unwrap()).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn mutated_models_never_panic(
        picks in prop::collection::vec((any::<prop::sample::Index>(), prop_oneof![
            Just(0.0), Just(-1.0), Just(1e300), Just(-1e300), Just(1e-300), Just(7.0), Just(1e6), -100.0f64..100.0
        ]), 1..4)
    ) {
        let base = written_bracket();
        let mut paths = Vec::new();
        numbers(&base, &mut paths, String::new());
        let mut doc = base.clone();
        for (i, x) in picks {
            let p = &paths[i.index(paths.len())];
            if let Some(slot) = doc.pointer_mut(p) {
                *slot = serde_json::Number::from_f64(x).map(Value::Number).unwrap_or(Value::Null);
            }
        }
        let text = doc.to_string();
        if let Ok((m, _)) = parse_model(&text, "mutated.json") {
            let faces: Vec<_> = (0..m.counts().faces).map(knotwork::topology::FaceId::from_index).collect();
            let _ = bbox::bounding_box(&m, &faces);
            let _ = tessellate::mesh_faces(&m, &faces, &MeshOptions::new(0.5, 0.5).unwrap());
        }
    }
}
