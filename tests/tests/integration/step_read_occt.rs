//! OCCT-written STEP files (`tests/data/step`, made by the scripts there) read into
//! valid closed solids whose area and volume equal the closed forms.

use knotwork::topology::check;
use knotwork::topology::mass;
use knotwork::topology::{FaceId, Model, SolidId};
use knotwork_io::step::read_step;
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
    assert_eq!(m.counts().faces, faces, "{name}: faces");
    let a: f64 = (0..faces)
        .map(|f| mass::face_area(&m, FaceId::from_index(f)).unwrap())
        .sum();
    let shell = m.solid(SolidId::from_index(0)).unwrap().shells[0];
    assert!(
        check::check_closed_shell(&m, shell).unwrap().is_empty(),
        "{name}"
    );
    let v = mass::shell_volume(&m, shell).unwrap();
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

/// The OCCT plate with one vertex moved by `by` along x.
fn plate_with_a_vertex_moved(by: f64) -> String {
    let path = format!(
        "{}/reference/fixtures/step/plate_holes.step",
        env!("CARGO_MANIFEST_DIR")
    );
    let t = std::fs::read_to_string(path).unwrap();
    let v = t.find("VERTEX_POINT").unwrap();
    let p = v + t[v..].find("CARTESIAN_POINT").unwrap();
    // CARTESIAN_POINT('',(x,y,z)): x starts after "',("
    let open = p + t[p..].find("',(").unwrap() + 3;
    let comma = open + t[open..].find(',').unwrap();
    let x: f64 = t[open..comma].parse().unwrap();
    // a STEP real: digits, a point, an exponent with a capital E
    let moved = format!("{:.6E}", x + by)
        .replace('E', ".E")
        .replacen(".E", "E", 1);
    format!("{}{moved}{}", &t[..open], &t[comma..])
}

#[test]
fn geometry_meeting_only_within_a_wider_tolerance_reads_with_it() {
    let r = read_step("gap.step", plate_with_a_vertex_moved(1e-5)).unwrap();
    assert_eq!(r.file_uncertainty, 1e-7);
    let tol = r.model.tolerance().get();
    assert!(tol > 1e-5 && tol <= 1e-4, "widened to {tol}");
    let shell = r.model.solid(r.solids[0]).unwrap().shells[0];
    assert!(check::check_closed_shell(&r.model, shell)
        .unwrap()
        .is_empty());
    let exact = 60.0 * 40.0 * 10.0 - 3.0 * 90.0 * PI; // three holes of radius 3 through it
    assert!((mass::shell_volume(&r.model, shell).unwrap() - exact).abs() <= 1e-6 * exact);
    // a file that meets within its own uncertainty keeps it
    let ok = read_step("plate.step", plate_with_a_vertex_moved(0.0)).unwrap();
    assert_eq!(ok.model.tolerance().get(), 1e-7);
}

#[test]
fn geometry_too_far_apart_is_refused_with_the_gap() {
    let e = read_step("gap.step", plate_with_a_vertex_moved(0.01)).unwrap_err();
    let m = e.to_string();
    assert!(
        m.contains("gap.step: line ") && m.contains("1.000e-2"),
        "{m}"
    );
}
