//! Faces and solids against OpenCascade: BRepGProp's area, volume and centroid and
//! BRepBndLib's optimal box of the same shapes (fixture `brep.json`, written by
//! `tests/reference/generate.py`), and closed forms where there are any.

use knotwork::geometry::SurfaceGeom;
use knotwork::geometry::{circle_uv, Frame};
use knotwork::math::{DVec2, DVec3, Tolerance};
use knotwork::topology::bbox;
use knotwork::topology::check;
use knotwork::topology::faces;
use knotwork::topology::mass;
use knotwork::topology::primitives;
use knotwork::topology::{FaceId, Model, SolidId};
use serde_json::Value;

fn fixture() -> Value {
    let path = format!(
        "{}/reference/fixtures/brep.json",
        env!("CARGO_MANIFEST_DIR")
    );
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn v3(v: &Value) -> DVec3 {
    DVec3::new(
        v[0].as_f64().unwrap(),
        v[1].as_f64().unwrap(),
        v[2].as_f64().unwrap(),
    )
}

fn sheet(m: &mut Model, holes: &[Value]) -> FaceId {
    let s = knotwork_tests::bumpy_sheet();
    let outer = knotwork_tests::rectangle_loop(DVec2::ZERO, DVec2::ONE);
    let mut loops = vec![outer];
    for h in holes {
        let (x, y, r) = (
            h[0].as_f64().unwrap(),
            h[1].as_f64().unwrap(),
            h[2].as_f64().unwrap(),
        );
        loops.push(vec![circle_uv(DVec2::new(x, y), r, true).unwrap()]);
    }
    faces::add_trimmed_face(m, SurfaceGeom::Nurbs(s), &loops).unwrap()
}

fn plate(m: &mut Model, holes: &[Value]) -> SolidId {
    let holes: Vec<(f64, f64, f64)> = holes
        .iter()
        .map(|h| {
            (
                h[0].as_f64().unwrap(),
                h[1].as_f64().unwrap(),
                h[2].as_f64().unwrap(),
            )
        })
        .collect();
    knotwork_tests::plate_with_holes(m, &holes)
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1.0)
}

#[test]
fn faces_and_solids_match_occt() {
    let doc = fixture();
    for c in doc["cases"].as_array().unwrap() {
        let name = c["name"].as_str().unwrap();
        let mut m = Model::new(Tolerance::new(1e-7).unwrap());
        let w = Frame::WORLD;
        let faces: Vec<FaceId>;
        let solid = match name {
            "trimmed_sheet" => {
                faces = vec![sheet(&mut m, c["holes"].as_array().unwrap())];
                None
            }
            _ => {
                let s = match name {
                    "box_10_20_30" => {
                        primitives::add_box(&mut m, DVec3::ZERO, DVec3::new(10.0, 20.0, 30.0))
                    }
                    "cylinder_r5_h20" => primitives::add_cylinder(&mut m, w, 5.0, 20.0),
                    "cone_r3_h4" => primitives::add_cone(&mut m, w, 3.0, 4.0),
                    "sphere_r10" => primitives::add_sphere(&mut m, w, 10.0),
                    "torus_R10_r3" => primitives::add_torus(&mut m, w, 10.0, 3.0),
                    "plate_with_holes" => Ok(plate(&mut m, c["holes"].as_array().unwrap())),
                    other => panic!("unknown case {other}"),
                }
                .unwrap();
                let shell = m.solid(s).unwrap().shells[0];
                faces = m.shell(shell).unwrap().faces.clone();
                Some(shell)
            }
        };
        let area: f64 = faces.iter().map(|&f| mass::face_area(&m, f).unwrap()).sum();
        let occt_area = c["area"].as_f64().unwrap();
        assert!(
            rel(area, occt_area) <= 1e-9,
            "{name}: area {area} vs OCCT {occt_area}"
        );
        if let Some(shell) = solid {
            assert!(
                check::check_closed_shell(&m, shell).unwrap().is_empty(),
                "{name}"
            );
            let v = mass::shell_volume(&m, shell).unwrap();
            let occt_v = c["volume"].as_f64().unwrap();
            assert!(
                rel(v, occt_v) <= 1e-9,
                "{name}: volume {v} vs OCCT {occt_v}"
            );
            let g = mass::shell_centroid(&m, shell).unwrap();
            let occt_g = v3(&c["centroid"]);
            assert!(
                (g - occt_g).length() <= 1e-9 * occt_g.length().max(10.0),
                "{name}: centroid {g} vs {occt_g}"
            );
        }
        // OCCT's optimal box may be widened by its tolerances (1e-7)
        let b = bbox::bounding_box(&m, &faces).unwrap();
        let (lo, hi) = (v3(&c["bbox"][0]), v3(&c["bbox"][1]));
        assert!(
            (b.min - lo).abs().max_element() <= 2e-7,
            "{name}: min {} vs {lo}",
            b.min
        );
        assert!(
            (b.max - hi).abs().max_element() <= 2e-7,
            "{name}: max {} vs {hi}",
            b.max
        );
    }
}

#[test]
fn mass_properties_match_closed_forms() {
    let f = Frame::new(
        DVec3::new(1.0, -2.0, 3.0),
        DVec3::new(0.2, 0.1, 1.0),
        DVec3::X,
    )
    .unwrap();
    let mut m = Model::new(Tolerance::new(1e-7).unwrap());
    // centroids: the sphere and torus at the frame's origin, the cylinder halfway up, the
    // cone a quarter of the way up
    let cases: Vec<(SolidId, DVec3)> = vec![
        (primitives::add_sphere(&mut m, f, 10.0).unwrap(), f.origin()),
        (
            primitives::add_torus(&mut m, f, 10.0, 3.0).unwrap(),
            f.origin(),
        ),
        (
            primitives::add_cylinder(&mut m, f, 5.0, 20.0).unwrap(),
            f.point(0.0, 0.0, 10.0),
        ),
        (
            primitives::add_cone(&mut m, f, 3.0, 4.0).unwrap(),
            f.point(0.0, 0.0, 1.0),
        ),
    ];
    for (s, want) in cases {
        let shell = m.solid(s).unwrap().shells[0];
        let g = mass::shell_centroid(&m, shell).unwrap();
        assert!((g - want).length() <= 1e-9 * 10.0, "{g} vs {want}");
    }
    // the sphere's box: centre +- r along each axis, exactly
    let mut m2 = Model::new(Tolerance::new(1e-7).unwrap());
    let s = primitives::add_sphere(&mut m2, f, 10.0).unwrap();
    let shell = m2.solid(s).unwrap().shells[0];
    let faces = m2.shell(shell).unwrap().faces.clone();
    let b = bbox::bounding_box(&m2, &faces).unwrap();
    assert!(
        (b.min - (f.origin() - DVec3::splat(10.0))).length() <= 1e-9 * 10.0,
        "{:?}",
        b
    );
    assert!(
        (b.max - (f.origin() + DVec3::splat(10.0))).length() <= 1e-9 * 10.0,
        "{:?}",
        b
    );
}
