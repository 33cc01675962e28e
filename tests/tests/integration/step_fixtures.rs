//! cadquery parts exported by OCCT (`tests/reference/fixtures/step`, written with
//! OCCT's own numbers by `tests/reference/step_parts.py`) read by knotwork: the same
//! face, edge and vertex counts, area and volume within 1e-6, the same box.

use knotwork::topology::bbox;
use knotwork::topology::check;
use knotwork::topology::mass;
use knotwork::topology::FaceId;
use knotwork_io::step::read_step;
use serde_json::Value;

/// Parts whose edges knotwork counts otherwise than OCCT's reader, and why: the name and
/// knotwork's count of edges.
const OWN_EDGE_COUNT: &[(&str, usize)] = &[
    // the file bounds the large sphere by its seam in two pieces (pole to the section
    // circle, circle to the other pole) and the circle's two arcs; knotwork keeps those
    // four edges (and adds the poles), OCCT's reader rebuilds the face with one seam
    // from pole to pole and the circle as a hole
    ("sphere_union", 9),
];

fn fixtures() -> String {
    format!("{}/reference/fixtures", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn occt_parts_read_with_occts_counts_area_volume_and_box() {
    let doc: Value = serde_json::from_str(
        &std::fs::read_to_string(format!("{}/step_parts.json", fixtures())).unwrap(),
    )
    .unwrap();
    let cases = doc["cases"].as_array().unwrap();
    assert!(cases.len() >= 12);
    for c in cases {
        let name = c["name"].as_str().unwrap();
        let path = format!("{}/step/{name}.step", fixtures());
        let text = std::fs::read_to_string(&path).unwrap();
        let r = read_step(name, &text).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(r.unsupported.is_empty(), "{name}: {:?}", r.unsupported);
        let m = &r.model;
        let n = |k: &str| c[k].as_u64().unwrap() as usize;
        assert_eq!(r.solids.len(), n("solids"), "{name}: solids");
        assert_eq!(m.counts().faces, n("faces"), "{name}: faces");
        let edges = OWN_EDGE_COUNT
            .iter()
            .find(|(x, _)| *x == name)
            .map_or(n("edges"), |&(_, e)| e);
        assert_eq!(
            knotwork_tests::used_vertices_and_edges(m),
            (n("vertices"), edges),
            "{name}: vertices, edges"
        );
        let faces: Vec<FaceId> = (0..m.counts().faces).map(FaceId::from_index).collect();
        let area: f64 = faces.iter().map(|&f| mass::face_area(m, f).unwrap()).sum();
        let mut volume = 0.0;
        for &s in &r.solids {
            for &sh in &m.solid(s).unwrap().shells {
                assert!(
                    check::check_closed_shell(m, sh).unwrap().is_empty(),
                    "{name}"
                );
                volume += mass::shell_volume(m, sh).unwrap();
            }
        }
        let (a, v) = (c["area"].as_f64().unwrap(), c["volume"].as_f64().unwrap());
        assert!(
            (area - a).abs() <= 1e-6 * a,
            "{name}: area {area} vs OCCT {a}"
        );
        assert!(
            (volume - v).abs() <= 1e-6 * v,
            "{name}: volume {volume} vs OCCT {v}"
        );
        let b = bbox::bounding_box(m, &faces).unwrap();
        let lo = &c["bbox"][0];
        let hi = &c["bbox"][1];
        let size = (b.max - b.min).length();
        for k in 0..3 {
            let (l, h) = (lo[k].as_f64().unwrap(), hi[k].as_f64().unwrap());
            assert!(
                (b.min[k] - l).abs() <= 1e-6 * size && (b.max[k] - h).abs() <= 1e-6 * size,
                "{name}: box {:?}..{:?} vs OCCT {lo}..{hi}",
                b.min,
                b.max
            );
        }
    }
}
