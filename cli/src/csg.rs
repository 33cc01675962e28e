//! `knotwork csg`: meshes an implicit scene (or a JSON model's CSG features read as
//! one) by marching cubes or dual contouring, writes the mesh atomically, and prints its
//! report; where the scene is also a B-rep, its volume and area against the exact ones.

use crate::output::print;
use crate::Failure;
use knotwork::implicit::{mesh, Grid, Method, MAX_DEPTH};
use knotwork::tessellate::ExactBoundary;
use knotwork::topology::{mass, FaceId};
use knotwork_io::json::{parse_implicit, parse_model_as_implicit};
use serde_json::json;
use std::path::PathBuf;
use std::time::Instant;

/// The mesher.
#[derive(Clone, Copy, PartialEq, clap::ValueEnum)]
pub enum MethodArg {
    /// Marching cubes.
    Mc,
    /// Manifold dual contouring (keeps sharp edges).
    Dc,
}

#[derive(clap::Args)]
#[command(after_help = "Examples:
  knotwork csg docs/examples/csg_box_minus_cylinder.json -o part.stl
  knotwork csg docs/examples/csg_torus.json -o torus.obj --depth 6 --method mc --json
  knotwork csg docs/examples/csg_plate_with_holes.json -o plate.ply --cell 0.5
  knotwork csg docs/examples/csg_box_minus_cylinder.json -o fine.stl --depth 7 --collapse 0
  knotwork csg --example drilled -o drilled.stl --depth 6")]
pub struct CsgArgs {
    /// An implicit scene document, or a JSON model whose features are primitives and
    /// Booleans.
    #[arg(required_unless_present = "example")]
    file: Option<PathBuf>,
    /// An embedded example in place of a file (`csg`, or any model of primitives and
    /// Booleans: `drilled`).
    #[arg(long, conflicts_with = "file")]
    example: Option<String>,
    /// The mesh file to write: .stl, .obj, .ply or .glb.
    #[arg(short, long)]
    output: PathBuf,
    /// Cells per side of the grid: 2^depth.
    #[arg(long, conflicts_with = "cell")]
    depth: Option<u32>,
    /// The largest cell side wanted, in model units (the depth is chosen for it).
    #[arg(long)]
    cell: Option<f64>,
    /// mc (marching cubes) or dc (dual contouring).
    #[arg(long, value_enum, default_value = "dc")]
    method: MethodArg,
    /// For dc: cells merge into larger leaves where one vertex lies within this many
    /// cells (RMS) of their tangent planes; 0 keeps every cell a leaf [default: 0.001].
    #[arg(long, allow_negative_numbers = true)]
    collapse: Option<f64>,
    /// Print the report as JSON.
    #[arg(long)]
    json: bool,
}

/// Points spread over the exact faces to measure the mesh from.
const EXACT_SAMPLES: usize = 20_000;

/// The grid depth when neither `--depth` nor `--cell` is given (and of pictures).
pub const DEFAULT_DEPTH: u32 = 7;

pub fn run(a: CsgArgs) -> Result<(), Failure> {
    if knotwork_io::mesh::MeshFormat::from_path(&a.output).is_none() {
        return Err(Failure::Input(format!(
            "{}: the output must end in .stl, .obj, .ply or .glb",
            a.output.display()
        )));
    }
    let (name, text) = match (&a.file, &a.example) {
        (_, Some(example)) => (
            format!("example {example}"),
            crate::examples::find(example)?.text.to_string(),
        ),
        (Some(file), None) => {
            let name = file.display().to_string();
            let text = std::fs::read_to_string(file)
                .map_err(|e| Failure::Input(format!("{name}: {e}")))?;
            (name, text)
        }
        (None, None) => return Err(Failure::Input("give FILE or --example NAME".into())),
    };
    let kind = serde_json::from_str::<serde_json::Value>(&text)
        .ok()
        .and_then(|v| v.get("type").and_then(|t| t.as_str()).map(String::from));
    let scene = match kind.as_deref() {
        Some("model") => parse_model_as_implicit(&text, &name),
        _ => parse_implicit(&text, &name),
    }
    .map_err(|e| Failure::Input(e.to_string()))?;
    let Some((lo, hi)) = scene.bounds else {
        return Err(Failure::Input(format!(
            "{name}: the scene's shape does not bound itself (blobs, algebraic fields, \
             half-spaces); give \"bounds\": {{\"min\": [...], \"max\": [...]}}"
        )));
    };
    let depth = match (a.depth, a.cell) {
        (Some(d), _) => d,
        (None, Some(h)) => {
            if !(h.is_finite() && h > 0.0) {
                return Err(Failure::Input("--cell: must be finite and positive".into()));
            }
            // The shallowest grid whose cells are no larger than asked.
            (1..=MAX_DEPTH)
                .find(|&d| Grid::around(lo, hi, d).is_ok_and(|g| g.cell() <= h))
                .unwrap_or(MAX_DEPTH)
        }
        (None, None) => DEFAULT_DEPTH,
    };
    let grid = Grid::around(lo, hi, depth).map_err(|e| Failure::Input(format!("--depth: {e}")))?;
    let method = match (a.method, a.collapse) {
        (MethodArg::Mc, None) => Method::MarchingCubes,
        (MethodArg::Mc, Some(_)) => {
            return Err(Failure::Input(
                "--collapse: only dual contouring (--method dc) merges cells".into(),
            ))
        }
        (MethodArg::Dc, None) => Method::DUAL_CONTOURING,
        (MethodArg::Dc, Some(0.0)) => Method::DualContouring { collapse: None },
        (MethodArg::Dc, Some(c)) if c.is_finite() && c > 0.0 => {
            Method::DualContouring { collapse: Some(c) }
        }
        (MethodArg::Dc, Some(_)) => {
            return Err(Failure::Input(
                "--collapse: must be 0 or a finite positive number of cells".into(),
            ))
        }
    };
    let start = Instant::now();
    let m =
        mesh(&scene.field, &grid, method).map_err(|e| Failure::Refused(format!("{name}: {e}")))?;
    let seconds = start.elapsed().as_secs_f64();
    if m.mesh.triangle_count() == 0 {
        return Err(Failure::NoShape(format!(
            "{name}: the field has no surface inside the grid (an empty solid)"
        )));
    }
    knotwork_io::mesh::write_mesh(&a.output, &m.mesh).map_err(|e| Failure::Input(e.to_string()))?;
    let r = m.mesh.measures();
    // The exact figures where the scene is a B-rep too.
    let exact = match scene.brep(&name) {
        Some(Ok(model)) => {
            let (mut v, mut s) = (0.0, 0.0);
            for sid in model.solids() {
                for &sh in &model
                    .solid(sid)
                    .map(|x| x.shells.clone())
                    .unwrap_or_default()
                {
                    v += mass::shell_volume(&model, sh).unwrap_or(f64::NAN);
                    s += mass::shell_area(&model, sh).unwrap_or(f64::NAN);
                }
            }
            let faces: Vec<FaceId> = (0..model.counts().faces).map(FaceId::from_index).collect();
            let fidelity = ExactBoundary::new(&model, &faces, EXACT_SAMPLES)
                .and_then(|b| b.measure(&m.mesh))
                .map_err(|e| {
                    eprintln!("note: the mesh could not be measured against the B-rep: {e}")
                })
                .ok();
            Some((v, s, fidelity))
        }
        Some(Err(e)) => {
            eprintln!("note: the B-rep of the scene could not be built: {e}");
            None
        }
        None => None,
    };
    let rel = |x: f64, e: f64| (x - e) / e;
    let out = a.output.display();
    if a.json {
        let mut doc = json!({
            "output": out.to_string(),
            "method": if method == Method::MarchingCubes { "mc" } else { "dc" },
            "collapse": match method {
                Method::DualContouring { collapse } => json!(collapse.unwrap_or(0.0)),
                Method::MarchingCubes => serde_json::Value::Null,
            },
            "depth": depth, "cell": grid.cell(),
            "triangles": r.triangles, "vertices": r.vertices,
            "edges_used_once": r.edges_used_once, "edges_used_more": r.edges_used_more,
            "volume": r.volume, "area": r.area, "seconds": seconds,
            "sampling_seconds": m.sampling_seconds, "extraction_seconds": m.extraction_seconds,
        });
        if let Some((v, s, f)) = exact {
            doc["brep_volume"] = json!(v);
            doc["brep_area"] = json!(s);
            doc["volume_rel_error"] = json!(rel(r.volume, v));
            doc["area_rel_error"] = json!(rel(r.area, s));
            if let Some(f) = f {
                doc["distance_max"] = json!(f.mesh_to_exact.0.max(f.exact_to_mesh.0));
                doc["mesh_to_exact"] = json!({"max": f.mesh_to_exact.0, "rms": f.mesh_to_exact.1});
                doc["exact_to_mesh"] = json!({"max": f.exact_to_mesh.0, "rms": f.exact_to_mesh.1});
                doc["edge_error"] = json!({"max": f.edge.0, "rms": f.edge.1});
                doc["normal_deviation_degrees"] = json!({"max": f.normal.0, "rms": f.normal.1});
            }
        }
        print(&format!("{doc:#}\n"));
    } else {
        let u = scene.units.name();
        let mut t = format!(
            "-> {out}: {} triangles, {} vertices, depth {depth} (cell {:.4} {u})\n  edges used once {}, used more than twice {}\n  volume {:.6} {u}^3\n  area {:.6} {u}^2\n  {seconds:.3} s ({:.3} s sampling, {:.3} s extraction)\n",
            r.triangles,
            r.vertices,
            grid.cell(),
            r.edges_used_once,
            r.edges_used_more,
            r.volume,
            r.area,
            m.sampling_seconds,
            m.extraction_seconds,
        );
        if let Some((v, s, f)) = exact {
            t.push_str(&format!(
                "  against the B-rep: volume {:+.3e}, area {:+.3e} (relative)\n",
                rel(r.volume, v),
                rel(r.area, s)
            ));
            if let Some(f) = f {
                t.push_str(&format!(
                    "  distance to the exact solid {:.3e} {u} (two-sided), edges {:.3e} {u}, normals within {:.1} degrees\n",
                    f.mesh_to_exact.0.max(f.exact_to_mesh.0),
                    f.edge.0,
                    f.normal.0
                ));
            }
        }
        print(&t);
    }
    Ok(())
}
