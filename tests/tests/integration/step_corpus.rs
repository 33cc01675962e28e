//! STEP files other programs wrote (listed with origins and licences in
//! `tests/reference/step_corpus_sources.tsv`; the files are found in the directory
//! `KNOTWORK_STEP_CORPUS`, else `../shared/data/step-corpus`, and the test says so and
//! checks only the list where neither exists), read by knotwork and compared with
//! OCCT's reading of the same files
//! (`tests/reference/fixtures/step_corpus.json`, from `tests/reference/step_corpus.py`):
//! the file's unit, the solid and face counts, area and volume within 1e-6 (OCCT's
//! figures are in mm), the box, a valid closed B-rep, and the same figures again after
//! knotwork writes the model back to STEP and reads it.
//!
//! Files the reader cannot read right yet are listed in `NOT_YET` with what goes wrong;
//! the test checks they still fail that way (a typed error, or figures off OCCT's), so
//! the list shrinks as the reader grows and never hides a file that now reads.

use knotwork::tessellate;
use knotwork::topology::bbox;
use knotwork::topology::check;
use knotwork::topology::mass;
use knotwork::topology::FaceId;
use knotwork_io::step::{read_step, StepModel};
use knotwork_io::step::{write_step, Bodies, WriteOptions};
use knotwork_io::units::Units;
use serde_json::Value;

/// Files not read right yet: the name and a part of the error (or `FIGURES` for a file
/// that reads, but not to OCCT's figures).
const NOT_YET: &[(&str, &str)] = &[
    // reads, as its loops say; OCCT takes a face for its complement (see
    // catia_head_back_reads_its_quarter_spheres_as_its_loops_bound_them)
    ("catia5r19_s1_head_back.step", FIGURES),
    // read, valid and closed; the area is 1.2e-6 (1.3e-6) off OCCT's and the volume
    // 1.1e-5 (7.6e-6): no pcurves in the file, and edges off their faces by up to 6e-3 mm
    // (the file states 5e-3 mm), so each kernel's projection bounds the faces a little
    // differently (the plane and B-spline faces along those edges differ, their mirror
    // images agree to 1e-9)
    ("catia5r19_s1_mainbody_back.step", FIGURES),
    ("catia5r19_s1_mainbody_front.step", FIGURES),
];
const FIGURES: &str = "(figures)";

fn sources() -> String {
    std::fs::read_to_string(format!(
        "{}/reference/step_corpus_sources.tsv",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

fn reference() -> Vec<Value> {
    let path = format!(
        "{}/reference/fixtures/step_corpus.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let doc: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    doc["cases"].as_array().unwrap().clone()
}

/// OCCT's name of a file's length unit as knotwork's.
fn occt_unit(c: &Value) -> Units {
    match c["file_units"][0].as_str().unwrap() {
        "millimetre" => Units::Mm,
        "METRE" | "metre" => Units::M,
        "INCH" | "inch" => Units::Inch,
        "CENTIMETRE" | "centimetre" => Units::Cm,
        "FOOT" | "foot" => Units::Ft,
        other => panic!("unit {other}"),
    }
}

struct Figures {
    solids: usize,
    faces: usize,
    area: f64,
    volume: f64,
    valid: bool,
    bbox: (knotwork::math::DVec3, knotwork::math::DVec3),
}

fn figures(r: &StepModel) -> Result<Figures, String> {
    let m = &r.model;
    let e = |e: knotwork::Error| e.to_string();
    let faces: Vec<FaceId> = (0..m.counts().faces).map(FaceId::from_index).collect();
    let mut area = 0.0;
    for &f in &faces {
        area += mass::face_area(m, f).map_err(e)?;
    }
    let mut volume = 0.0;
    let mut valid = true;
    for &s in &r.solids {
        for &sh in &m.solid(s).map_err(e)?.shells {
            valid &= check::check_closed_shell(m, sh).map_err(e)?.is_empty();
            volume += mass::shell_volume(m, sh).map_err(e)?;
        }
    }
    let b = bbox::bounding_box(m, &faces).map_err(e)?;
    Ok(Figures {
        solids: r.solids.len(),
        faces: faces.len(),
        area,
        volume,
        valid,
        bbox: (b.min, b.max),
    })
}

/// Whether knotwork's figures (in its unit) are OCCT's (in mm), or what differs.
fn compare(f: &Figures, units: Units, c: &Value) -> Result<(), String> {
    let k = units.mm();
    let (a, v) = (f.area * k * k, f.volume * k * k * k);
    let (oa, ov) = (c["area"].as_f64().unwrap(), c["volume"].as_f64().unwrap());
    let mut why = Vec::new();
    if f.solids != c["solids"].as_u64().unwrap() as usize {
        why.push(format!("{} solids, OCCT {}", f.solids, c["solids"]));
    }
    if f.faces != c["faces"].as_u64().unwrap() as usize {
        why.push(format!("{} faces, OCCT {}", f.faces, c["faces"]));
    }
    if (a - oa).abs() > 1e-6 * oa {
        why.push(format!("area {a} mm^2, OCCT {oa}"));
    }
    if (v - ov).abs() > 1e-6 * ov {
        why.push(format!("volume {v} mm^3, OCCT {ov}"));
    }
    if !f.valid {
        why.push("not a valid closed B-rep".into());
    }
    // where the bodies are (placements): OCCT's box is padded by its tolerances
    let (lo, hi) = (f.bbox.0 * k, f.bbox.1 * k);
    let slack = 1e-6 * (hi - lo).length() + 1e-6;
    for axis in 0..3 {
        let (ol, oh) = (
            c["bbox"][0][axis].as_f64().unwrap(),
            c["bbox"][1][axis].as_f64().unwrap(),
        );
        if (lo[axis] - ol).abs() > slack || (hi[axis] - oh).abs() > slack {
            why.push(format!("box {lo:?}..{hi:?} mm, OCCT {}", c["bbox"]));
            break;
        }
    }
    if why.is_empty() {
        Ok(())
    } else {
        Err(why.join("; "))
    }
}

#[test]
fn files_of_other_exporters_read_with_occts_unit_counts_area_and_volume() {
    let cases = reference();
    assert!(cases.len() >= 25);
    let Some(dir) = knotwork_tests::step_corpus_dir() else {
        eprintln!("no STEP corpus (KNOTWORK_STEP_CORPUS or ../shared/data/step-corpus): not read");
        return;
    };
    let mut read_right = 0;
    for c in &cases {
        let name = c["name"].as_str().unwrap();
        let expected = NOT_YET.iter().find(|(n, _)| *n == name).map(|(_, e)| *e);
        let bytes = std::fs::read(dir.join(name)).unwrap();
        let outcome = read_step(name, &bytes)
            .map_err(|e| e.to_string())
            .and_then(|r| {
                assert_eq!(r.units, occt_unit(c), "{name}: unit");
                let f = figures(&r)?;
                compare(&f, r.units, c)
                    .map(|()| r)
                    .map_err(|w| format!("{FIGURES} {w}"))
            });
        match (expected, outcome) {
            (None, Ok(r)) => {
                read_right += 1;
                // written back and read again: the same unit and figures
                let options = WriteOptions {
                    units: r.units,
                    ..WriteOptions::default()
                };
                let text = write_step(&r.model, &Bodies::all(&r.model), &options)
                    .unwrap_or_else(|e| panic!("{name}: write: {e}"));
                let back = read_step(name, &text).unwrap_or_else(|e| panic!("{name}: {e}"));
                assert_eq!(back.units, r.units, "{name}: unit written back");
                compare(&figures(&back).unwrap(), back.units, c)
                    .unwrap_or_else(|w| panic!("{name}: written back: {w}"));
            }
            (None, Err(e)) => panic!("{name}: {e}"),
            (Some(what), Ok(_)) => {
                panic!("{name} now reads with OCCT's figures: take it off NOT_YET ({what})")
            }
            (Some(what), Err(e)) => assert!(
                e.contains(what),
                "{name}: expected a failure with `{what}`, got: {e}"
            ),
        }
    }
    assert_eq!(read_right + NOT_YET.len(), cases.len());
}

/// Every corpus file, read, meshes closed at a thousandth and a ten-thousandth of its
/// size: each face within the tolerance it was meshed to (the one asked for, plus the
/// tolerance of its loosest edge next to edges the file places off their faces), the
/// mesh volume within the tolerance times the area of the B-rep's, within the budget.
#[test]
fn files_of_other_exporters_mesh_closed_within_the_tolerance() {
    let Some(dir) = knotwork_tests::step_corpus_dir() else {
        eprintln!(
            "no STEP corpus (KNOTWORK_STEP_CORPUS or ../shared/data/step-corpus): not meshed"
        );
        return;
    };
    for c in &reference() {
        let name = c["name"].as_str().unwrap();
        let bytes = std::fs::read(dir.join(name)).unwrap();
        let r = read_step(name, &bytes).unwrap_or_else(|e| panic!("{name}: {e}"));
        let f = figures(&r).unwrap();
        let m = &r.model;
        let faces: Vec<FaceId> = (0..m.counts().faces).map(FaceId::from_index).collect();
        let size = (f.bbox.1 - f.bbox.0).length();
        let (vertices, edges) = (m.counts().vertices, m.counts().edges);
        let loosest = (0..edges)
            .map(|i| {
                m.edge(knotwork::topology::EdgeId::from_index(i))
                    .unwrap()
                    .tolerance
            })
            .chain((0..vertices).map(|i| {
                m.vertex(knotwork::topology::VertexId::from_index(i))
                    .unwrap()
                    .tolerance
            }))
            .fold(0.0, f64::max);
        for share in [1e-3, 1e-4] {
            let tol = share * size;
            let options = knotwork::tessellate::MeshOptions::new(tol, 0.5).unwrap();
            let mesh = tessellate::mesh_faces(m, &faces, &options)
                .unwrap_or_else(|e| panic!("{name} at {tol:e}: {e}"));
            let rep = mesh.report(m).unwrap();
            assert!(rep.max_tolerance_ratio <= 1.0, "{name} at {tol:e}: {rep:?}");
            assert_eq!(
                (rep.edges_used_once, rep.edges_used_more),
                (0, 0),
                "{name} at {tol:e}"
            );
            assert!(
                (rep.volume - f.volume).abs() <= tol * f.area,
                "{name} at {tol:e}: mesh volume {} vs {}",
                rep.volume,
                f.volume
            );
            for fm in &mesh.groups {
                assert!(fm.work.inserted <= fm.work.budget && fm.work.unmet == 0);
                // wider only by the loosest edge or vertex tolerance
                assert!(
                    fm.tolerance >= tol && fm.tolerance <= tol + loosest,
                    "{name} at {tol:e}: face {} meshed to {}",
                    fm.face.index(),
                    fm.tolerance
                );
            }
        }
    }
}

#[test]
fn every_reference_file_has_its_origin_licence_and_a_line_in_not_yet_at_most() {
    let sources = sources();
    let listed: Vec<Vec<&str>> = sources
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|l| l.split('\t').collect())
        .collect();
    let cases = reference();
    assert_eq!(listed.len(), cases.len());
    let exporters: std::collections::BTreeSet<&str> = listed
        .iter()
        .map(|r| {
            r[1].split(" (")
                .next()
                .unwrap()
                .trim_end_matches(char::is_numeric)
        })
        .collect();
    assert!(exporters.len() >= 9, "{exporters:?}");
    for c in &cases {
        let name = c["name"].as_str().unwrap();
        let row = listed
            .iter()
            .find(|r| r[0] == name)
            .unwrap_or_else(|| panic!("{name} is not in the sources"));
        assert_eq!(row.len(), 6, "{name}: {row:?}");
        assert_eq!(row[3].len(), 40, "{name}: a commit");
        assert!(!row[5].is_empty(), "{name}: a licence");
        if let Some(dir) = knotwork_tests::step_corpus_dir() {
            assert!(dir.join(name).exists(), "{name}");
        }
    }
    for (n, _) in NOT_YET {
        assert!(cases.iter().any(|c| c["name"] == *n), "{n}");
    }
}

/// CATIA's head_back: a half spherical shell (outer radius 60 mm, inner 59 mm, centre
/// at x = 250 mm, on the side x < 250) with a neck: a cylinder of radius 18 mm cuts a
/// cap off the outer sphere. Each hemisphere is split at y = 0 into two faces bounded by
/// a meridian from pole to pole; OCCT takes one of the two outer faces (mirror images of
/// each other, 10,786 mm^2 and 34,439 mm^2 in its reading) for its complement on the
/// sphere, so its area, volume and box (reaching x = 310 mm, past the centre) are not
/// the part's. Read as the standard says (each loop counter-clockwise seen from
/// outside), the inner faces are quarter spheres and the outer ones quarter spheres
/// less half the cap. The outer faces are bounded by the file's B-spline of the cut,
/// which is up to 0.08 mm off the exact circle: their area can be off the closed form
/// by that much times the half circle's length.
#[test]
fn catia_head_back_reads_its_quarter_spheres_as_its_loops_bound_them() {
    let Some(dir) = knotwork_tests::step_corpus_dir() else {
        eprintln!("no STEP corpus: not read");
        return;
    };
    let name = "catia5r19_s1_head_back.step";
    let r = read_step(name, std::fs::read(dir.join(name)).unwrap()).unwrap();
    let m = &r.model;
    let k = r.units.mm();
    let pi = std::f64::consts::PI;
    let (outer, inner, neck, centre): (f64, f64, f64, f64) = (60.0, 59.0, 18.0, 250.0);
    let cap = outer - (outer * outer - neck * neck).sqrt();
    let outer_quarter = pi * outer * outer - pi * outer * cap;
    let cut_offset = 0.08;
    let (mut outer_faces, mut inner_faces) = (Vec::new(), Vec::new());
    for fid in (0..m.counts().faces).map(FaceId::from_index) {
        let f = m.face(fid).unwrap();
        if let knotwork::geometry::SurfaceGeom::Sphere(s) = m.surface(f.surface).unwrap() {
            let a = mass::face_area(m, fid).unwrap() * k * k;
            let b = bbox::bounding_box(m, &[fid]).unwrap();
            // the quarters span a whole half turn in z; the neck's little caps do not
            if (b.max.z - b.min.z) * k < outer {
                continue;
            }
            assert!(
                b.max.x * k <= centre + 1e-6,
                "{name}: a face past the centre: {b:?}"
            );
            if (s.radius() * k - outer).abs() < 1e-6 {
                outer_faces.push(a);
            } else {
                inner_faces.push(a);
            }
        }
    }
    assert_eq!((outer_faces.len(), inner_faces.len()), (2, 2), "{name}");
    for a in inner_faces {
        let exact = pi * inner * inner;
        assert!(
            (a - exact).abs() <= 1e-9 * exact,
            "{name}: inner {a}, exact {exact}"
        );
    }
    for a in outer_faces {
        let bound = cut_offset * pi * neck;
        assert!(
            (a - outer_quarter).abs() <= bound,
            "{name}: outer {a}, exact {outer_quarter} (within {bound})"
        );
    }
    let f = figures(&r).unwrap();
    assert!(f.valid, "{name}");
    assert!(f.bbox.1.x * k <= centre + 1e-6, "{name}: {:?}", f.bbox);
}
