//! OCCT-written STEP files (`tests/data/step`, made by the scripts there) read into
//! valid closed solids whose area and volume equal the closed forms.

use knotwork::topology::{FaceId, Model, SolidId};
use knotwork_io::step::read::read_step;
use std::f64::consts::PI;

fn read(name: &str) -> Model {
    let path = format!("{}/data/step/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap();
    let r = read_step(name, &text).unwrap_or_else(|e| panic!("{e}"));
    assert!(r.unsupported.is_empty(), "{name}: {:?}", r.unsupported);
    assert_eq!(r.solids.len(), 1, "{name}");
    r.model
}

fn check(name: &str, faces: usize, area: f64, volume: f64) {
    let m = read(name);
    assert_eq!(m.counts().2, faces, "{name}: faces");
    let a: f64 = (0..faces)
        .map(|f| m.face_area(FaceId::from_index(f)).unwrap())
        .sum();
    let shell = m.solid(SolidId::from_index(0)).unwrap().shells[0];
    assert!(m.check_closed_shell(shell).unwrap().is_empty(), "{name}");
    let v = m.shell_volume(shell).unwrap();
    assert!(
        (a - area).abs() <= 1e-9 * area,
        "{name}: area {a} vs {area}"
    );
    assert!(
        (v - volume).abs() <= 1e-9 * volume,
        "{name}: volume {v} vs {volume}"
    );
}

#[test]
fn a_whole_sphere_bounded_by_a_vertex_loop() {
    check("sphere_r5.step", 1, 100.0 * PI, 500.0 * PI / 3.0);
}

#[test]
fn a_torus_bounded_by_two_seams() {
    check("torus_R10_r2.step", 1, 80.0 * PI * PI, 80.0 * PI * PI);
}

#[test]
fn a_frustum_on_a_flipped_cone() {
    let slant = (9.0f64 + 64.0).sqrt();
    check(
        "frustum_r5_r2_h8.step",
        3,
        29.0 * PI + 7.0 * PI * slant,
        104.0 * PI,
    );
}

#[test]
fn b_spline_faces_use_the_files_pcurves() {
    // every face a B-spline: the hole's is closed, with a seam and a periodic edge curve
    let area = 2.0 * (400.0 - 9.0 * PI) + 4.0 * 200.0 + 60.0 * PI;
    check("nurbs_cut_box.step", 7, area, 4000.0 - 90.0 * PI);
}
