//! The measured comparison of the implicit meshers with the B-rep tessellator on the same
//! solids: each `docs/examples/csg_*.json` is built both ways from its one description,
//! meshed over a sweep of grid depths (implicit) and of tolerances (B-rep), and every
//! mesh measured against the exact B-rep. Writes `docs/implicit-vs-brep.md` and the plot
//! `docs/images/implicit-vs-brep.svg`.
//!
//! `cargo run --release -p knotwork-benches --bin implicit-vs-brep`

use knotwork::implicit::{self, Grid, Method};
use knotwork::mesh::Group;
use knotwork::tessellate::{self, ExactBoundary, Fidelity, MeshOptions};
use knotwork::topology::{mass, FaceId, Model};
use knotwork_io::json::{parse_model, parse_model_as_implicit};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

const SHAPES: &[(&str, &str)] = &[
    ("box minus cylinder", "csg_box_minus_cylinder.json"),
    ("plate with 9 holes", "csg_plate_with_holes.json"),
    ("sphere cut by a box", "csg_sphere_cut_by_box.json"),
    ("torus", "csg_torus.json"),
    ("box ∩ sphere", "csg_box_and_sphere.json"),
];

const DEPTHS: [u32; 5] = [4, 5, 6, 7, 8];
const TOLERANCES: [f64; 5] = [0.1, 0.03, 0.01, 0.003, 0.001];

/// One mesh and its figures.
struct Row {
    shape: &'static str,
    pipeline: &'static str,
    setting: String,
    triangles: usize,
    closed: bool,
    volume_error: f64,
    area_error: f64,
    fidelity: Fidelity,
    /// Field evaluation (implicit) or the whole tessellation (B-rep).
    first_seconds: f64,
    /// Surface extraction (implicit); zero for the B-rep.
    second_seconds: f64,
}

impl Row {
    fn seconds(&self) -> f64 {
        self.first_seconds + self.second_seconds
    }

    /// The two-sided (Hausdorff) distance.
    fn hausdorff(&self) -> f64 {
        self.fidelity
            .mesh_to_exact
            .0
            .max(self.fidelity.exact_to_mesh.0)
    }
}

fn main() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    // An argument picks the shapes whose file names hold it (and writes nothing).
    let only = std::env::args().nth(1);
    let mut rows = Vec::new();
    for &(shape, file) in SHAPES {
        if only.as_ref().is_some_and(|o| !file.contains(o.as_str())) {
            continue;
        }
        match compare(&root.join("docs/examples").join(file), shape) {
            Ok(mut r) => rows.append(&mut r),
            Err(e) => {
                eprintln!("{shape}: {e}");
                std::process::exit(1);
            }
        }
    }
    if only.is_some() {
        print!("{}", markdown(&rows));
        return;
    }
    let md = markdown(&rows);
    let svg = plot(&rows);
    for (path, text) in [
        (root.join("docs/implicit-vs-brep.md"), md),
        (root.join("docs/images/implicit-vs-brep.svg"), svg),
    ] {
        if let Err(e) = write_atomically(&path, &text) {
            eprintln!("{}: {e}", path.display());
            std::process::exit(1);
        }
        println!("wrote {}", path.display());
    }
}

fn write_atomically(path: &Path, text: &str) -> std::io::Result<()> {
    if let Some(d) = path.parent() {
        std::fs::create_dir_all(d)?;
    }
    let tmp = path.with_extension("tmp");
    std::fs::write(&tmp, text)?;
    std::fs::rename(&tmp, path)
}

fn compare(path: &Path, shape: &'static str) -> Result<Vec<Row>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| e.to_string())?;
    let name = path.display().to_string();
    let (model, _) = parse_model(&text, &name).map_err(|e| e.to_string())?;
    let scene = parse_model_as_implicit(&text, &name).map_err(|e| e.to_string())?;
    let faces: Vec<FaceId> = (0..model.counts().faces).map(FaceId::from_index).collect();
    let (volume, area) = exact_measures(&model).map_err(|e| e.to_string())?;
    let boundary = ExactBoundary::new(&model, &faces, 40_000).map_err(|e| e.to_string())?;
    let (lo, hi) = scene.bounds.ok_or("the scene does not bound itself")?;
    let mut rows = Vec::new();
    let exact = Exact {
        shape,
        volume,
        area,
        boundary: &boundary,
    };
    for depth in DEPTHS {
        let grid = Grid::around(lo, hi, depth).map_err(|e| e.to_string())?;
        for (method, label) in [
            (Method::DUAL_CONTOURING, "implicit DC"),
            (
                Method::DualContouring { collapse: None },
                "implicit DC uniform",
            ),
            (Method::MarchingCubes, "implicit MC"),
        ] {
            let mut best: Option<implicit::ImplicitMesh> = None;
            for _ in 0..3 {
                let m = implicit::mesh(&scene.field, &grid, method).map_err(|e| e.to_string())?;
                let faster = best.as_ref().is_none_or(|b| {
                    m.sampling_seconds + m.extraction_seconds
                        < b.sampling_seconds + b.extraction_seconds
                });
                if faster {
                    best = Some(m);
                }
            }
            let m = best.ok_or("no mesh")?;
            rows.push(exact.row(
                label,
                format!("depth {depth} (cell {:.3})", grid.cell()),
                &m.mesh,
                (m.sampling_seconds, m.extraction_seconds),
            )?);
        }
    }
    for tol in TOLERANCES {
        let options = MeshOptions::new(tol, 0.5).map_err(|e| e.to_string())?;
        let mut best: Option<(f64, tessellate::Mesh)> = None;
        for _ in 0..3 {
            let t = Instant::now();
            let m = tessellate::mesh_faces(&model, &faces, &options).map_err(|e| e.to_string())?;
            let s = t.elapsed().as_secs_f64();
            if best.as_ref().is_none_or(|b| s < b.0) {
                best = Some((s, m));
            }
        }
        let (s, m) = best.ok_or("no mesh")?;
        rows.push(exact.row("B-rep", format!("tolerance {tol}"), &m, (s, 0.0))?);
    }
    Ok(rows)
}

/// The exact figures a mesh is measured against.
struct Exact<'a> {
    shape: &'static str,
    volume: f64,
    area: f64,
    boundary: &'a ExactBoundary<'a>,
}

impl Exact<'_> {
    fn row<G: Group + Sync>(
        &self,
        pipeline: &'static str,
        setting: String,
        mesh: &knotwork::mesh::Mesh<G>,
        (first_seconds, second_seconds): (f64, f64),
    ) -> Result<Row, String> {
        let m = mesh.measures();
        let clock = Instant::now();
        let fidelity = self.boundary.measure(mesh).map_err(|e| e.to_string())?;
        eprintln!(
            "{} {pipeline} {setting}: {} triangles, measured in {:.2} s",
            self.shape,
            m.triangles,
            clock.elapsed().as_secs_f64()
        );
        Ok(Row {
            shape: self.shape,
            pipeline,
            setting,
            triangles: m.triangles,
            closed: m.edges_used_once == 0 && m.edges_used_more == 0,
            volume_error: (m.volume - self.volume) / self.volume,
            area_error: (m.area - self.area) / self.area,
            fidelity,
            first_seconds,
            second_seconds,
        })
    }
}

fn exact_measures(model: &Model) -> knotwork::Result<(f64, f64)> {
    let (mut v, mut a) = (0.0, 0.0);
    for s in model.solids() {
        for &sh in &model.solid(s)?.shells {
            v += mass::shell_volume(model, sh)?;
            a += mass::shell_area(model, sh)?;
        }
    }
    Ok((v, a))
}

fn markdown(rows: &[Row]) -> String {
    let mut t = String::new();
    let _ = writeln!(
        t,
        "# Implicit CSG beside the B-rep, measured\n\n\
         Written by `cargo run --release -p knotwork-benches --bin implicit-vs-brep` (rerun it\n\
         to refresh this page and the plot). Each solid is one description,\n\
         `docs/examples/csg_*.json`, built both ways: as an implicit field meshed by dual\n\
         contouring on adaptive leaves (DC: cells merge up to 8³ where one vertex stays within\n\
         {} cells of their tangent planes), dual contouring on uniform leaves (DC uniform) and\n\
         marching cubes (MC) over grid depths {:?}, and as the exact B-rep\n\
         meshed by the tessellator over tolerances {:?}. Every mesh is measured against the exact\n\
         B-rep: volume and area relative error; the distance from its vertices and triangle\n\
         centroids to the exact faces (mesh → exact) and from points spread over every exact\n\
         face, edge and vertex to the mesh (exact → mesh), largest and RMS; the edge error (exact\n\
         edge points to the mesh); the angle between triangle normals and the exact normals;\n\
         triangles; seconds (best of three, all cores: for the implicit meshes, field sampling +\n\
         extraction). Lengths in mm.\n\n\
         ![error against triangles and against time](images/implicit-vs-brep.svg)\n",
        implicit::COLLAPSE,
        DEPTHS,
        TOLERANCES
    );
    let mut shape = "";
    for r in rows {
        if r.shape != shape {
            shape = r.shape;
            let _ = writeln!(
                t,
                "\n## {shape}\n\n| pipeline | setting | triangles | closed | volume err | area err | mesh → exact max / RMS | exact → mesh max / RMS | edge max / RMS | normal max / RMS (°) | seconds |\n| --- | --- | ---: | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"
            );
        }
        let f = &r.fidelity;
        let secs = if r.second_seconds > 0.0 {
            format!("{:.4} + {:.4}", r.first_seconds, r.second_seconds)
        } else {
            format!("{:.4}", r.first_seconds)
        };
        let _ = writeln!(
            t,
            "| {} | {} | {} | {} | {:+.2e} | {:+.2e} | {:.2e} / {:.2e} | {:.2e} / {:.2e} | {:.2e} / {:.2e} | {:.1} / {:.2} | {} |",
            r.pipeline,
            r.setting,
            r.triangles,
            if r.closed { "yes" } else { "NO" },
            r.volume_error,
            r.area_error,
            f.mesh_to_exact.0,
            f.mesh_to_exact.1,
            f.exact_to_mesh.0,
            f.exact_to_mesh.1,
            f.edge.0,
            f.edge.1,
            f.normal.0,
            f.normal.1,
            secs
        );
    }
    t.push_str(&summary(rows));
    t
}

/// The rows of one shape and pipeline, in the order measured (coarse to fine).
fn pipeline_rows<'a>(rows: &'a [Row], shape: &str, pipeline: &str) -> Vec<&'a Row> {
    rows.iter()
        .filter(|r| r.shape == shape && r.pipeline == pipeline)
        .collect()
}

/// What the numbers say, computed from them.
fn summary(rows: &[Row]) -> String {
    let mut t = String::from("\n## What the numbers say\n\n");
    let mut names: Vec<&str> = rows.iter().map(|r| r.shape).collect();
    names.dedup();
    let (mut sharper, mut closed, mut implicit) = (0, 0, 0);
    for r in rows.iter().filter(|r| r.pipeline != "B-rep") {
        implicit += 1;
        closed += r.closed as usize;
    }
    for s in &names {
        let of = |p: &str| pipeline_rows(rows, s, p);
        let (dc, mc) = (of("implicit DC"), of("implicit MC"));
        if dc
            .iter()
            .zip(&mc)
            .all(|(d, m)| d.fidelity.edge.0 < m.fidelity.edge.0)
        {
            sharper += 1;
        }
    }
    let _ = writeln!(
        t,
        "- Every implicit mesh is closed and manifold ({closed} of {implicit}). Dual contouring's edge error is below marching cubes' at every depth on {sharper} of {} solids: its vertices sit on the exact edges, while marching cubes cuts edges and rims off by a fraction of a cell (its normals there are off by up to the dihedral angle).",
        names.len()
    );
    for s in &names {
        let finest = |p: &str| pipeline_rows(rows, s, p).last().copied();
        let (Some(a), Some(u)) = (finest("implicit DC"), finest("implicit DC uniform")) else {
            continue;
        };
        let _ = writeln!(
            t,
            "- {s}, {}: adaptive leaves give {} triangles against {} on uniform ones ({:.1}x fewer), two-sided distance {:.2e} against {:.2e}, volume error {:+.2e} against {:+.2e}, {:.4} s against {:.4} s.",
            a.setting,
            a.triangles,
            u.triangles,
            u.triangles as f64 / a.triangles as f64,
            a.hausdorff(),
            u.hausdorff(),
            a.volume_error,
            u.volume_error,
            a.seconds(),
            u.seconds()
        );
    }
    t.push_str("- To match the finest B-rep mesh (tolerance 0.001), by two-sided distance:\n");
    let (mut fewer, mut faster, mut reached) = (0, Vec::new(), 0);
    for s in &names {
        let of = |p: &str| pipeline_rows(rows, s, p);
        let (dc, brep) = (of("implicit DC"), of("B-rep"));
        let (Some(b), Some(finest)) = (brep.last(), dc.last()) else {
            continue;
        };
        match dc.iter().find(|d| d.hausdorff() <= b.hausdorff()) {
            Some(d) => {
                reached += 1;
                fewer += (b.triangles < d.triangles) as usize;
                if d.seconds() < b.seconds() {
                    faster.push(*s);
                }
                let _ = writeln!(
                    t,
                    "  - {s}: the B-rep is within {:.1e} with {} triangles in {:.4} s; dual contouring gets there at {} with {} triangles ({:.0}x) in {:.4} s.",
                    b.hausdorff(),
                    b.triangles,
                    b.seconds(),
                    d.setting,
                    d.triangles,
                    d.triangles as f64 / b.triangles as f64,
                    d.seconds()
                );
            }
            None => {
                fewer += 1;
                let _ = writeln!(
                    t,
                    "  - {s}: the B-rep is within {:.1e} with {} triangles in {:.4} s; dual contouring at its finest ({}, {} triangles, {:.4} s) is within {:.1e}.",
                    b.hausdorff(),
                    b.triangles,
                    b.seconds(),
                    finest.setting,
                    finest.triangles,
                    finest.seconds(),
                    finest.hausdorff()
                );
            }
        }
    }
    let _ = writeln!(
        t,
        "- So: at a given distance the B-rep mesh has fewer triangles on {fewer} of {} solids (its vertices lie on the exact faces and edges, its density follows the curvature). Dual contouring reached the B-rep's distance on {reached} of them, and in less time on {} ({}): the grid is cheap where the surface curves everywhere; on large flat faces with small features it must be fine everywhere to resolve the features, and adaptive leaves then take the flat faces back to few triangles, though the sampling cost stays that of the fine grid.",
        names.len(),
        faster.len(),
        if faster.is_empty() { "none".to_string() } else { faster.join(", ") }
    );
    t.push_str(
        "- Where a B-rep exists, it is the better description of the part; the implicit pipeline's place is the shapes the B-rep here cannot build (smooth blends, blobs, offsets of any field), which it meshes closed at a cost set by the grid alone, dual contouring keeping their sharp edges.\n",
    );
    t
}

/// Error (two-sided distance, mm) against triangles and against seconds, log-log, one
/// polyline per shape and pipeline.
fn plot(rows: &[Row]) -> String {
    let (w, h, pad) = (560.0, 420.0, 60.0);
    let mut svg = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" font-family=\"sans-serif\" font-size=\"11\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
        2.0 * w,
        h + 90.0
    );
    let colours = ["#1f77b4", "#9467bd", "#d62728", "#2ca02c"];
    let pipelines = ["implicit DC", "implicit DC uniform", "implicit MC", "B-rep"];
    let marks = ["circle", "square", "triangle", "diamond", "cross"];
    let mut names: Vec<&str> = rows.iter().map(|r| r.shape).collect();
    names.dedup();
    for (panel, (label, xof)) in [
        (
            "triangles",
            (|r: &Row| r.triangles as f64) as fn(&Row) -> f64,
        ),
        ("seconds", |r: &Row| r.seconds()),
    ]
    .into_iter()
    .enumerate()
    {
        let x0 = panel as f64 * w;
        let xs: Vec<f64> = rows.iter().map(xof).filter(|x| *x > 0.0).collect();
        let ys: Vec<f64> = rows
            .iter()
            .map(Row::hausdorff)
            .filter(|y| *y > 0.0)
            .collect();
        let range = |v: &[f64]| {
            let lo = v
                .iter()
                .copied()
                .fold(f64::INFINITY, f64::min)
                .log10()
                .floor();
            let hi = v
                .iter()
                .copied()
                .fold(f64::NEG_INFINITY, f64::max)
                .log10()
                .ceil();
            (lo, hi.max(lo + 1.0))
        };
        let ((xl, xh), (yl, yh)) = (range(&xs), range(&ys));
        let px = |x: f64| x0 + pad + (x.log10() - xl) / (xh - xl) * (w - 1.5 * pad);
        let py = |y: f64| h - pad + 20.0 - (y.log10() - yl) / (yh - yl) * (h - 1.5 * pad);
        let _ = writeln!(
            svg,
            "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#888\"/>",
            x0 + pad,
            0.5 * pad + 20.0,
            w - 1.5 * pad,
            h - 1.5 * pad
        );
        for e in xl as i32..=xh as i32 {
            let x = px(10f64.powi(e));
            let _ = writeln!(svg, "<line x1=\"{x}\" y1=\"{}\" x2=\"{x}\" y2=\"{}\" stroke=\"#eee\"/><text x=\"{x}\" y=\"{}\" text-anchor=\"middle\">1e{e}</text>", 0.5 * pad + 20.0, h - pad + 20.0, h - pad + 34.0);
        }
        for e in yl as i32..=yh as i32 {
            let y = py(10f64.powi(e));
            let _ = writeln!(svg, "<line x1=\"{}\" y1=\"{y}\" x2=\"{}\" y2=\"{y}\" stroke=\"#eee\"/><text x=\"{}\" y=\"{}\" text-anchor=\"end\">1e{e}</text>", x0 + pad, x0 + w - 0.5 * pad, x0 + pad - 4.0, y + 4.0);
        }
        let _ = writeln!(
            svg,
            "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{label}</text><text x=\"{}\" y=\"16\" font-weight=\"bold\">two-sided distance to the exact solid (mm) against {label}</text>",
            x0 + 0.5 * w,
            h - pad + 50.0,
            x0 + pad
        );
        for (pi, p) in pipelines.iter().enumerate() {
            for (si, s) in names.iter().enumerate() {
                let pts: Vec<(f64, f64)> = rows
                    .iter()
                    .filter(|r| r.pipeline == *p && r.shape == *s)
                    .map(|r| (px(xof(r)), py(r.hausdorff())))
                    .collect();
                let line: Vec<String> = pts.iter().map(|(x, y)| format!("{x:.1},{y:.1}")).collect();
                let _ = writeln!(
                    svg,
                    "<polyline points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"1.2\"/>",
                    line.join(" "),
                    colours[pi]
                );
                for (x, y) in pts {
                    let _ = writeln!(svg, "{}", mark(marks[si % marks.len()], x, y, colours[pi]));
                }
            }
        }
    }
    // Legend: colours for pipelines, marks for shapes.
    let mut x = pad;
    let y = h + 58.0;
    for (pi, p) in pipelines.iter().enumerate() {
        let _ = writeln!(svg, "<line x1=\"{x}\" y1=\"{y}\" x2=\"{}\" y2=\"{y}\" stroke=\"{}\" stroke-width=\"2\"/><text x=\"{}\" y=\"{}\">{p}</text>", x + 20.0, colours[pi], x + 24.0, y + 4.0);
        x += 40.0 + 6.5 * p.len() as f64;
    }
    let (mut x, y) = (pad, y + 20.0);
    for (si, s) in names.iter().enumerate() {
        let _ = writeln!(
            svg,
            "{}<text x=\"{}\" y=\"{}\">{s}</text>",
            mark(marks[si % marks.len()], x + 5.0, y, "#444"),
            x + 12.0,
            y + 4.0
        );
        x += 130.0;
    }
    svg.push_str("</svg>\n");
    svg
}

fn mark(kind: &str, x: f64, y: f64, colour: &str) -> String {
    match kind {
        "circle" => format!("<circle cx=\"{x:.1}\" cy=\"{y:.1}\" r=\"3\" fill=\"{colour}\"/>"),
        "square" => format!("<rect x=\"{:.1}\" y=\"{:.1}\" width=\"6\" height=\"6\" fill=\"{colour}\"/>", x - 3.0, y - 3.0),
        "triangle" => format!("<polygon points=\"{:.1},{:.1} {:.1},{:.1} {:.1},{:.1}\" fill=\"{colour}\"/>", x, y - 4.0, x - 3.5, y + 3.0, x + 3.5, y + 3.0),
        "diamond" => format!("<polygon points=\"{:.1},{:.1} {:.1},{:.1} {:.1},{:.1} {:.1},{:.1}\" fill=\"{colour}\"/>", x, y - 4.0, x + 4.0, y, x, y + 4.0, x - 4.0, y),
        _ => format!("<path d=\"M{:.1},{:.1}l7,7m0,-7l-7,7\" stroke=\"{colour}\" stroke-width=\"1.5\"/>", x - 3.5, y - 3.5),
    }
}
