//! `knotwork mesh`: tessellates a model to a chordal tolerance and writes STL, OBJ, PLY
//! or glb (by the output's extension), atomically; prints the mesh report.

use crate::model_input::load_either;
use crate::output::print;
use crate::Failure;
use knotwork::tessellate;
use knotwork::tessellate::MeshOptions;
use serde_json::json;
use std::path::PathBuf;
use std::time::Instant;

#[derive(clap::Args)]
#[command(after_help = "Examples:
  knotwork mesh -o bracket.stl
  knotwork mesh docs/examples/drilled_block.json -o drilled.obj --tolerance 0.001 --json")]
pub struct MeshArgs {
    /// A STEP file or a JSON model (or surface) document; the embedded default model
    /// without it.
    file: Option<PathBuf>,
    /// An embedded example model in place of a file (`knotwork examples` lists them).
    #[arg(long, conflicts_with = "file")]
    example: Option<String>,
    /// The mesh file to write: .stl, .obj, .ply or .glb.
    #[arg(short, long)]
    output: PathBuf,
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
    if knotwork_io::mesh::MeshFormat::from_path(&a.output).is_none() {
        return Err(Failure::Input(format!(
            "{}: the output must end in .stl, .obj, .ply or .glb",
            a.output.display()
        )));
    }
    let mut options = MeshOptions::new(a.tolerance, a.angle.to_radians())
        .map_err(|e| Failure::Input(format!("--tolerance/--angle: {e}")))?;
    if a.best_effort {
        options = options.with_best_effort();
    }
    let l = load_either(a.file.as_deref(), a.example.as_deref())?;
    let faces = l.faces();
    let start = Instant::now();
    let mesh = tessellate::mesh_faces(&l.model, &faces, &options)
        .map_err(|e| Failure::Input(format!("{}: {e}", l.name)))?;
    let seconds = start.elapsed().as_secs_f64();
    knotwork_io::mesh::write_mesh(&a.output, &mesh).map_err(|e| Failure::Input(e.to_string()))?;
    let r = mesh
        .report(&l.model)
        .map_err(|e| Failure::Input(format!("{}: {e}", l.name)))?;
    let faces_where = |pick: fn(&knotwork::tessellate::RefineWork) -> bool| -> Vec<usize> {
        mesh.groups
            .iter()
            .filter(|f| pick(&f.work))
            .map(|f| f.face.index())
            .collect()
    };
    let waived = faces_where(|w| w.angle_waived > 0);
    let unmet = faces_where(|w| w.unmet > 0);
    // faces whose edges or vertices are looser than the tolerance asked for
    let widened: Vec<(usize, f64)> = mesh
        .groups
        .iter()
        .filter(|f| f.tolerance > options.tolerance.get())
        .map(|f| (f.face.index(), f.tolerance))
        .collect();
    if a.json {
        let doc = json!({
            "input": l.name,
            "output": a.output.display().to_string(),
            "tolerance": a.tolerance,
            "triangles": r.triangles,
            "vertices": r.vertices,
            "max_deviation": r.max_deviation,
            "max_tolerance_ratio": r.max_tolerance_ratio,
            "edges_used_once": r.edges_used_once,
            "edges_used_more": r.edges_used_more,
            "area": r.area,
            "volume": r.volume,
            "seconds": seconds,
            "angle_waived_faces": waived,
            "unmet_faces": unmet,
            "widened_faces": widened
                .iter()
                .map(|&(face, tolerance)| json!({"face": face, "tolerance": tolerance}))
                .collect::<Vec<_>>(),
        });
        print(&format!("{doc:#}\n"));
    } else {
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
        if !waived.is_empty() {
            notes += &format!(
                "  angle not met at corners of zero angle (triangles there below the tolerance in size) on faces {}\n",
                list(&waived)
            );
        }
        if !widened.is_empty() {
            let ids: Vec<usize> = widened.iter().map(|w| w.0).collect();
            let widest = widened.iter().map(|w| w.1).fold(0.0, f64::max);
            notes += &format!(
                "  next to edges with tolerances of their own, within the tolerance plus theirs (up to {widest:.3e}) on faces {}\n",
                list(&ids)
            );
        }
        if !unmet.is_empty() {
            notes += &format!(
                "  best effort: faces {} are not within the tolerances\n",
                list(&unmet)
            );
        }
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
            } else if r.max_deviation > a.tolerance {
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
    }
    Ok(())
}
