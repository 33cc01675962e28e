//! Models written to STEP and read back by knotwork: the same counts, area and volume,
//! and NURBS geometry bit for bit (JSON <-> STEP <-> JSON is lossless for it, JSON being
//! bit-exact already). The live OCCT side of the round trip is in
//! `tests/reference/generate.py` (`scripts/reference-check`).

use knotwork::construct::Axis;
use knotwork::geometry::{circle_uv, line_segment, Frame};
use knotwork::geometry::{CurveGeom, SurfaceGeom};
use knotwork::math::{DVec2, DVec3, Tolerance};
use knotwork::nurbs::NurbsCurve3;
use knotwork::topology::check;
use knotwork::topology::faces;
use knotwork::topology::mass;
use knotwork::topology::primitives;
use knotwork::topology::sweeps;
use knotwork::topology::{FaceId, Model};
use knotwork_io::json::Units;
use knotwork_io::step::{read_step, StepModel};
use knotwork_io::step::{write_step, Bodies, WriteOptions};

fn new_model() -> Model {
    Model::new(Tolerance::new(1e-7).unwrap())
}

fn tilted() -> Frame {
    Frame::new(
        DVec3::new(1.0, -2.0, 3.0),
        DVec3::new(0.3, -0.4, 0.85),
        DVec3::new(1.0, 0.2, 0.0),
    )
    .unwrap()
}

fn segment(a: [f64; 3], b: [f64; 3]) -> NurbsCurve3 {
    line_segment(DVec3::from(a), DVec3::from(b)).unwrap()
}

/// Every model the tests write: solids on each kind of surface, and open shells.
fn cases() -> Vec<(&'static str, Model)> {
    let mut out = Vec::new();
    let mut m = new_model();
    primitives::add_box(&mut m, DVec3::ZERO, DVec3::new(10.0, 20.0, 30.0)).unwrap();
    out.push(("box", m));
    let mut m = new_model();
    primitives::add_cylinder(&mut m, tilted(), 5.0, 20.0).unwrap();
    out.push(("cylinder", m));
    let mut m = new_model();
    primitives::add_cone(&mut m, tilted(), 3.0, 4.0).unwrap();
    out.push(("cone", m));
    let mut m = new_model();
    primitives::add_sphere(&mut m, tilted(), 10.0).unwrap();
    out.push(("sphere", m));
    let mut m = new_model();
    primitives::add_torus(&mut m, tilted(), 10.0, 3.0).unwrap();
    out.push(("torus", m));
    // a triangle turned half a turn: a plane, a cylinder and a cone, and planar caps
    let mut m = new_model();
    let profile = vec![
        segment([62.0, 0.0, 0.0], [64.0, 0.0, 0.0]),
        segment([64.0, 0.0, 0.0], [64.0, 0.0, 3.0]),
        segment([64.0, 0.0, 3.0], [62.0, 0.0, 0.0]),
    ];
    let axis = Axis::new(DVec3::new(60.0, 0.0, 0.0), DVec3::Z).unwrap();
    sweeps::add_revolved_solid(&mut m, &profile, &axis, std::f64::consts::PI).unwrap();
    out.push(("revolved", m));
    // a full turn touching the axis: discs across it and a cylinder
    let mut m = new_model();
    let profile = vec![
        segment([0.0, 0.0, -1.0], [2.0, 0.0, -1.0]),
        segment([2.0, 0.0, -1.0], [2.0, 0.0, 1.0]),
        segment([2.0, 0.0, 1.0], [0.0, 0.0, 1.0]),
        segment([0.0, 0.0, 1.0], [0.0, 0.0, -1.0]),
    ];
    let axis = Axis::new(DVec3::ZERO, DVec3::Z).unwrap();
    sweeps::add_revolved_solid(&mut m, &profile, &axis, std::f64::consts::TAU).unwrap();
    out.push(("revolved_full_turn", m));
    // the same with a bulging quadratic side: rational B-spline sides with poles
    let mut m = new_model();
    let bulge = NurbsCurve3::new(
        2,
        vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0],
        vec![
            DVec3::new(2.0, 0.0, -1.0),
            DVec3::new(3.0, 0.0, 0.0),
            DVec3::new(2.0, 0.0, 1.0),
        ],
        None,
    )
    .unwrap();
    let profile = vec![
        segment([0.0, 0.0, -1.0], [2.0, 0.0, -1.0]),
        bulge,
        segment([2.0, 0.0, 1.0], [0.0, 0.0, 1.0]),
        segment([0.0, 0.0, 1.0], [0.0, 0.0, -1.0]),
    ];
    sweeps::add_revolved_solid(&mut m, &profile, &axis, std::f64::consts::TAU).unwrap();
    out.push(("revolved_bulge", m));
    // a lofted frustum of squares
    let mut m = new_model();
    let square = |h: f64, s: f64| {
        let c = [[-s, -s, h], [s, -s, h], [s, s, h], [-s, s, h], [-s, -s, h]];
        NurbsCurve3::new(
            1,
            vec![0.0, 0.0, 1.0, 2.0, 3.0, 4.0, 4.0],
            c.iter().map(|p| DVec3::from(*p)).collect(),
            None,
        )
        .unwrap()
    };
    sweeps::add_lofted_solid(
        &mut m,
        &[square(0.0, 2.0), square(1.0, 1.5), square(3.0, 1.0)],
        2,
    )
    .unwrap();
    out.push(("lofted", m));
    // a plate with holes (circle edges on planes, clockwise on the bottom cap)
    let mut m = new_model();
    knotwork_tests::plate_with_holes(
        &mut m,
        &[(15.0, 20.0, 5.0), (40.0, 12.0, 4.0), (45.0, 30.0, 6.0)],
    );
    out.push(("plate_with_holes", m));
    // the CLI's default bracket (lines, arcs and a B-spline edge, three holes)
    let text = include_str!("../../../cli/src/defaults/bracket.json");
    let (m, _) = knotwork_io::json::parse_model(text, "bracket.json").unwrap();
    out.push(("bracket", m));
    // an open shell: a trimmed B-spline sheet with holes (edges given only in uv)
    let mut m = new_model();
    let mut loops = vec![knotwork_tests::rectangle_loop(DVec2::ZERO, DVec2::ONE)];
    for (x, y, r) in [(0.3, 0.3, 0.1), (0.7, 0.6, 0.15)] {
        loops.push(vec![circle_uv(DVec2::new(x, y), r, true).unwrap()]);
    }
    let f = faces::add_trimmed_face(
        &mut m,
        SurfaceGeom::Nurbs(knotwork_tests::bumpy_sheet()),
        &loops,
    )
    .unwrap();
    m.add_shell(vec![f]).unwrap();
    out.push(("trimmed_sheet", m));
    // the teapot's 32 patches sewn into one open shell
    let text = include_str!("../../data/teapot.bpt");
    let (m, _) = knotwork_tests::workloads::teapot_model(text).unwrap();
    out.push(("teapot", m));
    out
}

fn faces(m: &Model) -> Vec<FaceId> {
    (0..m.counts().faces).map(FaceId::from_index).collect()
}

fn area(m: &Model) -> f64 {
    faces(m)
        .iter()
        .map(|&f| mass::face_area(m, f).unwrap())
        .sum()
}

fn volume(m: &Model) -> f64 {
    let mut v = 0.0;
    for s in 0..m.counts().solids {
        let solid = m.solid(knotwork::topology::SolidId::from_index(s)).unwrap();
        for &sh in &solid.shells {
            v += mass::shell_volume(m, sh).unwrap();
        }
    }
    v
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

fn roundtrip(name: &str, m: &Model, units: Units) -> (String, StepModel) {
    let options = WriteOptions {
        units,
        ..WriteOptions::default()
    };
    let text = write_step(m, &Bodies::all(m), &options).unwrap();
    let back = read_step("roundtrip.step", &text).unwrap_or_else(|e| {
        let path = std::env::temp_dir().join(format!("knotwork-roundtrip-{name}.step"));
        let _ = std::fs::write(&path, &text);
        panic!("{name}: {e} (file kept in {})", path.display())
    });
    (text, back)
}

#[test]
fn every_model_reads_back_with_the_same_counts_area_and_volume() {
    for (name, m) in cases() {
        let (_, back) = roundtrip(name, &m, Units::Mm);
        let r = &back.model;
        let (f0, s0) = (m.counts().faces, m.counts().solids);
        let (f1, s1) = (r.counts().faces, r.counts().solids);
        assert_eq!((f1, s1), (f0, s0), "{name}: faces and solids");
        assert_eq!(
            knotwork_tests::used_vertices_and_edges(r),
            knotwork_tests::used_vertices_and_edges(&m),
            "{name}: vertices and edges in use"
        );
        assert!(
            back.unsupported.is_empty(),
            "{name}: {:?}",
            back.unsupported
        );
        let (a0, a1) = (area(&m), area(r));
        assert!(rel(a1, a0) <= 1e-9, "{name}: area {a1} vs {a0}");
        if s0 > 0 {
            let (w0, w1) = (volume(&m), volume(r));
            assert!(rel(w1, w0) <= 1e-9, "{name}: volume {w1} vs {w0}");
            for s in &back.solids {
                for &sh in &r.solid(*s).unwrap().shells {
                    assert!(
                        check::check_closed_shell(r, sh).unwrap().is_empty(),
                        "{name}"
                    );
                }
            }
        } else {
            assert!(
                !back.shells.is_empty(),
                "{name}: the open shell is read back"
            );
        }
    }
}

#[test]
fn nurbs_geometry_reads_back_bit_for_bit() {
    for (name, m) in cases() {
        let (_, back) = roundtrip(name, &m, Units::Mm);
        let r = &back.model;
        let read: Vec<&SurfaceGeom> = faces(r)
            .iter()
            .map(|&f| r.surface(r.face(f).unwrap().surface).unwrap())
            .collect();
        for f in faces(&m) {
            let s0 = m.surface(m.face(f).unwrap().surface).unwrap();
            if let SurfaceGeom::Nurbs(_) = s0 {
                assert!(read.contains(&s0), "{name}: face {f:?}'s B-spline surface");
            }
        }
        let curves: Vec<&NurbsCurve3> = (0..r.counts().edges)
            .filter_map(|e| {
                let e = r.edge(knotwork::topology::EdgeId::from_index(e)).unwrap();
                match r.curve(e.curve).unwrap() {
                    CurveGeom::Nurbs(c) => Some(c),
                    _ => None,
                }
            })
            .collect();
        for e in knotwork_tests::used_edges(&m) {
            let e = m.edge(e).unwrap();
            if let CurveGeom::Nurbs(c) = m.curve(e.curve).unwrap() {
                let p = c.control_points();
                if p.iter().all(|q| *q == p[0]) {
                    // a pole: STEP has no curve for it, the reader makes its own
                    continue;
                }
                assert!(
                    curves.contains(&c),
                    "{name}: a B-spline edge curve did not come back exactly"
                );
            }
        }
    }
}

#[test]
fn json_to_step_to_json_keeps_nurbs_geometry() {
    let text = include_str!("../../../cli/src/defaults/bracket.json");
    let (m, units) = knotwork_io::json::parse_model(text, "bracket.json").unwrap();
    let (_, back) = roundtrip("units", &m, units);
    assert_eq!(back.units, units);
    let again = knotwork_io::json::model_to_json(&back.model, back.units).unwrap();
    let (m2, _) = knotwork_io::json::parse_model(&again, "again.json").unwrap();
    assert_eq!(m2, back.model, "JSON of the STEP model reads back equal");
    let read: Vec<&SurfaceGeom> = faces(&m2)
        .iter()
        .map(|&f| m2.surface(m2.face(f).unwrap().surface).unwrap())
        .collect();
    let mut nurbs = 0;
    for f in faces(&m) {
        let s0 = m.surface(m.face(f).unwrap().surface).unwrap();
        if let SurfaceGeom::Nurbs(_) = s0 {
            assert!(read.contains(&s0), "face {f:?}'s B-spline surface");
            nurbs += 1;
        }
    }
    assert!(nurbs > 0, "the bracket has B-spline faces");
}

#[test]
fn units_and_tolerance_are_written() {
    let mut m = Model::new(Tolerance::new(1e-5).unwrap());
    primitives::add_box(&mut m, DVec3::ZERO, DVec3::ONE).unwrap();
    for units in [Units::Mm, Units::M, Units::Inch] {
        let (text, back) = roundtrip("units", &m, units);
        assert_eq!(back.units, units);
        assert_eq!(back.model.tolerance().get(), 1e-5);
        assert!(text.contains("AUTOMOTIVE_DESIGN"));
        assert!(text.contains("PRODUCT_DEFINITION_SHAPE"));
    }
}

#[test]
fn writing_nothing_is_an_error() {
    let m = new_model();
    let e = write_step(&m, &Bodies::all(&m), &WriteOptions::default()).unwrap_err();
    assert!(e.to_string().contains("nothing to write"), "{e}");
}

/// The knotwork side of the live OCCT round trip: every model above, every OCCT fixture
/// part, every Boolean fixture result, every file in `tests/data/step` and every file of the corpus of other
/// exporters that reads (where the corpus is on this machine), written by knotwork into `$KNOTWORK_STEP_OUT` (a temp dir without it)
/// with `manifest.json` holding knotwork's counts, area and volume of each;
/// `tests/reference/step_parts.py --import DIR` then imports them in OCCT.
#[test]
fn export_for_occt() {
    let dir = match std::env::var_os("KNOTWORK_STEP_OUT") {
        Some(d) => std::path::PathBuf::from(d),
        None => std::env::temp_dir().join(format!("knotwork-step-out-{}", std::process::id())),
    };
    std::fs::create_dir_all(&dir).unwrap();
    // each model with the unit it is in
    let mut models: Vec<(String, Model, Units)> = cases()
        .into_iter()
        .map(|(n, m)| (n.to_string(), m, Units::Mm))
        .collect();
    // OCCT's parts, and the files made by hand or by OCCT in tests/data/step
    for (folder, prefix) in [("reference/fixtures/step", "occt"), ("data/step", "data")] {
        let folder = format!("{}/{folder}", env!("CARGO_MANIFEST_DIR"));
        let mut names: Vec<_> = std::fs::read_dir(&folder)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|x| x == "step"))
            .collect();
        names.sort();
        for p in names {
            let text = std::fs::read(&p).unwrap();
            let stem = p.file_stem().unwrap().to_string_lossy().into_owned();
            let r = read_step(&stem, &text).unwrap();
            models.push((format!("{prefix}_{stem}"), r.model, r.units));
        }
    }
    // the files of other exporters that read (where the corpus is on this machine):
    // `convert`'s half of their live check
    for (name, bytes) in knotwork_tests::step_corpus_files() {
        // (a file that reads but whose figures do not compute is the corpus test's)
        let figured = |m: &Model| {
            faces(m).iter().all(|&f| mass::face_area(m, f).is_ok())
                && (0..m.counts().shells).all(|s| {
                    mass::shell_volume(m, knotwork::topology::ShellId::from_index(s)).is_ok()
                })
        };
        if let Some(r) = read_step(&name, &bytes).ok().filter(|r| figured(&r.model)) {
            let stem = name.trim_end_matches(".step");
            models.push((format!("corpus_{stem}"), r.model, r.units));
        }
    }
    // every result of the Boolean fixture that knotwork computes (the live check that
    // OCCT reads each back valid, with its area and volume)
    for c in crate::boolean::fixture_cases() {
        let name = c["name"].as_str().unwrap();
        if crate::boolean::COMPUTED.contains(&name) || name == "drill_plate_100" {
            let (m, solids) = crate::boolean::run_fixture_case(&c).unwrap();
            if !solids.is_empty() {
                models.push((format!("boolean_{name}"), m, Units::Mm));
            }
        }
    }
    let mut manifest = Vec::new();
    for (name, m, units) in &models {
        let options = WriteOptions {
            name: name.clone(),
            units: *units,
            ..WriteOptions::default()
        };
        let path = dir.join(format!("{name}.step"));
        knotwork_io::step::write_step_file(&path, m, &Bodies::all(m), &options).unwrap();
        let solids = m.counts().solids;
        // in mm, as OCCT reads every file
        let k = units.mm();
        manifest.push(serde_json::json!({
            "name": name,
            "solids": solids,
            "faces": m.counts().faces,
            "area": area(m) * k * k,
            "volume": if solids > 0 { Some(volume(m) * k * k * k) } else { None },
        }));
    }
    let doc = serde_json::json!({ "cases": manifest });
    std::fs::write(dir.join("manifest.json"), doc.to_string()).unwrap();
    if std::env::var_os("KNOTWORK_STEP_OUT").is_none() {
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

/// A Boolean's hole tangent to the box wall: the top and bottom faces' loop passes the
/// tangent vertex twice, and is written as two bounds each (the square, the circle),
/// as OCCT holds such a face; it reads back valid with the same faces and volume.
#[test]
fn a_loop_touching_itself_is_written_as_one_bound_per_closed_piece() {
    let case = crate::boolean::fixture_cases()
        .into_iter()
        .find(|c| c["name"] == "cut_tangent_cylinder")
        .unwrap();
    let (m, solids) = crate::boolean::run_fixture_case(&case).unwrap();
    assert_eq!(solids.len(), 1);
    let (text, back) = roundtrip("tangent", &m, Units::Mm);
    // 9 faces, the top and bottom with two bounds each
    let bounds = text.matches("FACE_OUTER_BOUND(").count() + text.matches("FACE_BOUND(").count();
    assert_eq!(bounds, 11, "{text}");
    assert_eq!(text.matches("FACE_OUTER_BOUND(").count(), 9);
    let r = &back.model;
    assert_eq!(r.counts().faces, 9);
    let want = 32.0 - 2.0 * std::f64::consts::PI;
    let mut v = 0.0;
    for s in r.solids() {
        for &sh in &r.solid(s).unwrap().shells {
            assert!(check::check_closed_shell(r, sh).unwrap().is_empty());
            v += mass::shell_volume(r, sh).unwrap();
        }
    }
    assert!(rel(v, want) <= 1e-9, "{v} vs {want}");
}
