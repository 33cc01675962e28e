//! `knotwork mesh`: tessellates a model to a chordal tolerance and writes STL, OBJ, PLY
//! or glb (by the output's extension), atomically; prints the mesh report.

use crate::batch::{self, is_batch};
use crate::model_input::{load_either, Loaded};
use crate::output::print;
use crate::progress::Progress;
use crate::Failure;
use knotwork::tessellate::{self, Mesh, MeshOptions, MeshReport};
use knotwork_io::mesh::MeshFormat;
use serde_json::json;
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(clap::Args)]
#[command(after_help = "Examples:
  knotwork mesh -o bracket.stl
  knotwork mesh docs/examples/drilled_block.json -o drilled.obj --tolerance 0.001 --json
  knotwork mesh tests/reference/fixtures/step -o meshes --format glb")]
pub struct MeshArgs {
    /// STEP files, JSON models (or surfaces), .bpt patch files, or directories of them
    /// (one line per file); the embedded default model without any.
    files: Vec<PathBuf>,
    /// An embedded example model in place of a file (`knotwork examples` lists them).
    #[arg(long, conflicts_with = "files")]
    example: Option<String>,
    /// The mesh file to write: .stl, .obj, .ply or .glb; with several inputs, the
    /// directory to write them into (each named after its input).
    #[arg(short, long)]
    output: PathBuf,
    /// With several inputs: the format of the meshes written (stl, obj, ply or glb).
    #[arg(long, default_value = "stl")]
    format: String,
    /// Largest distance from the mesh to the surfaces, in model units.
    #[arg(long, default_value_t = 0.01)]
    tolerance: f64,
    /// Largest angle between the normals at a triangle's corners, in degrees.
    #[arg(long, default_value_t = 28.6479)]
    angle: f64,
    /// Where a face cannot be brought within the tolerances, write the best mesh found
    /// and report its measured deviation, instead of failing.
    #[arg(long)]
    best_effort: bool,
    /// Print the report as JSON.
    #[arg(long)]
    json: bool,
}

pub fn run(a: MeshArgs) -> Result<(), Failure> {
    let mut options = MeshOptions::new(a.tolerance, a.angle.to_radians())
        .map_err(|e| Failure::Input(format!("--tolerance/--angle: {e}")))?;
    if a.best_effort {
        options = options.with_best_effort();
    }
    if is_batch(&a.files) {
        let ext = a.format.to_ascii_lowercase();
        if MeshFormat::from_extension(&ext).is_none() {
            return Err(Failure::Input(format!(
                "--format {}: the formats are {}",
                a.format,
                MeshFormat::EXTENSIONS.join(", ")
            )));
        }
        return batch::run_writing(&a.files, &a.output, &ext, a.json, |l, output| {
            let (mesh, r, seconds) = mesh_model(l, output, &options)?;
            let closed = if r.edges_used_once == 0 && r.edges_used_more == 0 {
                "closed and manifold".to_string()
            } else {
                format!(
                    "{} edges used once, {} more than twice",
                    r.edges_used_once, r.edges_used_more
                )
            };
            let line = format!(
                "{} -> {}: {} triangles, max deviation {:.3e} (tolerance {}), {closed}",
                l.name,
                output.display(),
                r.triangles,
                r.max_deviation,
                a.tolerance
            );
            Ok((line, report_json(l, output, &mesh, &r, seconds, &options)))
        });
    }
    if MeshFormat::from_path(&a.output).is_none() {
        return Err(Failure::Input(format!(
            "{}: the output must end in .stl, .obj, .ply or .glb",
            a.output.display()
        )));
    }
    let l = load_either(a.files.first().map(PathBuf::as_path), a.example.as_deref())?;
    let (mesh, r, seconds) = mesh_model(&l, &a.output, &options)?;
    if a.json {
        let doc = report_json(&l, &a.output, &mesh, &r, seconds, &options);
        print(&format!("{doc:#}\n"));
        return Ok(());
    }
    let n = FaceNotes::of(&mesh, &options);
    let closed = if r.edges_used_once == 0 && r.edges_used_more == 0 {
        " (closed and manifold)"
    } else {
        ""
    };
    let list = |v: &[usize]| {
        v.iter()
            .map(|i| i.to_string())
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut notes = String::new();
    if !n.waived.is_empty() {
        notes += &format!(
            "  angle not met at corners of zero angle (triangles there below the tolerance in size) on faces {}\n",
            list(&n.waived)
        );
    }
    if !n.widened.is_empty() {
        let ids: Vec<usize> = n.widened.iter().map(|w| w.0).collect();
        let widest = n.widened.iter().map(|w| w.1).fold(0.0, f64::max);
        notes += &format!(
            "  next to edges with tolerances of their own, within the tolerance plus theirs (up to {widest:.3e}) on faces {}\n",
            list(&ids)
        );
    }
    if !n.unmet.is_empty() {
        notes += &format!(
            "  best effort: faces {} are not within the tolerances\n",
            list(&n.unmet)
        );
    }
    let tolerance = options.tolerance.get();
    print(&format!(
        "{} -> {}\n  {} triangles, {} vertices in {:.4} s\n  max deviation {:.3e} (tolerance {}){}\n  mesh edges used once {}, used more than twice {}{}\n  mesh area {:.6}, volume {:.6}\n{notes}",
        l.name,
        a.output.display(),
        r.triangles,
        r.vertices,
        seconds,
        r.max_deviation,
        a.tolerance,
        if r.max_tolerance_ratio > 1.0 {
            ", above it"
        } else if r.max_deviation > tolerance {
            ", above it only where edges have wider tolerances"
        } else {
            ""
        },
        r.edges_used_once,
        r.edges_used_more,
        closed,
        r.area,
        r.volume
    ));
    Ok(())
}

/// Meshes a model's faces, writes the mesh to `output` and measures it: the mesh, its
/// report and the seconds meshing took.
fn mesh_model(
    l: &Loaded,
    output: &Path,
    options: &MeshOptions,
) -> Result<(Mesh, MeshReport, f64), Failure> {
    let faces = l.faces();
    let start = Instant::now();
    let progress = Progress::new("faces", faces.len());
    let mesh = tessellate::mesh_faces_with_progress(&l.model, &faces, options, &|done, total| {
        progress.set(done, total)
    })
    .map_err(|e| Failure::Input(format!("{}: {e}", l.name)))?;
    progress.finish();
    let seconds = start.elapsed().as_secs_f64();
    knotwork_io::mesh::write_mesh(output, &mesh).map_err(|e| Failure::Input(e.to_string()))?;
    let r = mesh
        .report(&l.model)
        .map_err(|e| Failure::Input(format!("{}: {e}", l.name)))?;
    Ok((mesh, r, seconds))
}

/// The faces a report names: angle waived at corners of zero angle, not within the
/// tolerances (best effort), and held to a wider tolerance next to loose edges.
struct FaceNotes {
    waived: Vec<usize>,
    unmet: Vec<usize>,
    widened: Vec<(usize, f64)>,
}

impl FaceNotes {
    fn of(mesh: &Mesh, options: &MeshOptions) -> FaceNotes {
        let faces_where = |pick: fn(&knotwork::tessellate::RefineWork) -> bool| -> Vec<usize> {
            mesh.groups
                .iter()
                .filter(|f| pick(&f.work))
                .map(|f| f.face.index())
                .collect()
        };
        FaceNotes {
            waived: faces_where(|w| w.angle_waived > 0),
            unmet: faces_where(|w| w.unmet > 0),
            widened: mesh
                .groups
                .iter()
                .filter(|f| f.tolerance > options.tolerance.get())
                .map(|f| (f.face.index(), f.tolerance))
                .collect(),
        }
    }
}

fn report_json(
    l: &Loaded,
    output: &Path,
    mesh: &Mesh,
    r: &MeshReport,
    seconds: f64,
    options: &MeshOptions,
) -> serde_json::Value {
    let n = FaceNotes::of(mesh, options);
    json!({
        "input": l.name,
        "output": output.display().to_string(),
        "tolerance": options.tolerance.get(),
        "triangles": r.triangles,
        "vertices": r.vertices,
        "max_deviation": r.max_deviation,
        "max_tolerance_ratio": r.max_tolerance_ratio,
        "edges_used_once": r.edges_used_once,
        "edges_used_more": r.edges_used_more,
        "area": r.area,
        "volume": r.volume,
        "seconds": seconds,
        "angle_waived_faces": n.waived,
        "unmet_faces": n.unmet,
        "widened_faces": n.widened
            .iter()
            .map(|&(face, tolerance)| json!({"face": face, "tolerance": tolerance}))
            .collect::<Vec<_>>(),
    })
}
