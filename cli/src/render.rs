//! `knotwork render`: a shaded picture of a model, surface, implicit scene or curve,
//! written atomically as PNG (or, for curves, SVG).

use crate::model_input::{load_shape, Shape};
use crate::output::print;
use crate::Failure;
use knotwork::geometry::SurfaceGeom;
use knotwork::implicit::{Grid, Method};
use knotwork::tessellate::{self, MeshOptions};
use knotwork::topology::bbox;
use knotwork_io::render::{render, svg, Camera, Scene, View};
use serde_json::json;
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(clap::Args)]
#[command(after_help = "Examples:
  knotwork render -o bracket.png --edges
  knotwork render --example teapot -o teapot.png --view front --size 1200x900
  knotwork render --example ruled -o ruled.png --control --edges
  knotwork render docs/examples/csg_torus.json -o torus.png --view top
  knotwork render cli/src/defaults/curve.json -o circle.svg --control")]
pub struct RenderArgs {
    /// A STEP file, a JSON model, surface, curve or implicit scene, or a .bpt patch
    /// file; the embedded default model without it.
    file: Option<PathBuf>,
    /// An embedded example model in place of a file (`knotwork examples` lists them).
    #[arg(long, conflicts_with = "file")]
    example: Option<String>,
    /// The picture to write: .png, or .svg for a curve.
    #[arg(short, long)]
    output: PathBuf,
    /// Where to look from: iso, top, bottom, front, back, left, right, or a direction
    /// x,y,z towards the viewer (+Z is up) [default: iso; top for a curve in z = 0].
    #[arg(long, allow_hyphen_values = true)]
    view: Option<String>,
    /// The picture's size in pixels, WIDTHxHEIGHT.
    #[arg(long, default_value = "800x600")]
    size: String,
    /// Draw the edges of faces: sharp ones dark, smooth ones (tangent, seams) lighter.
    #[arg(long)]
    edges: bool,
    /// Draw the control nets of NURBS faces and the control polygon of a curve.
    #[arg(long)]
    control: bool,
    /// The mesh's chordal tolerance, in model units [default: half a pixel].
    #[arg(long, allow_negative_numbers = true)]
    tolerance: Option<f64>,
    /// Print the report as JSON.
    #[arg(long)]
    json: bool,
}

/// Largest angle between the normals at a triangle's corners for a picture, in radians:
/// finer than meshing's default, so that shading looks smooth.
const RENDER_ANGLE: f64 = 0.3;
/// Smallest mesh tolerance a default picture uses, as a multiple of the model's own.
const TOLERANCE_FLOOR: f64 = 10.0;

/// `WIDTHxHEIGHT` as two sides, each 1 to the largest side.
fn parse_size(s: &str) -> Result<(u32, u32), Failure> {
    let bad = || {
        Failure::Input(format!(
            "--size {s}: give WIDTHxHEIGHT in pixels, e.g. 800x600"
        ))
    };
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(bad)?;
    let size = (
        w.trim().parse::<u32>().map_err(|_| bad())?,
        h.trim().parse::<u32>().map_err(|_| bad())?,
    );
    knotwork_io::render::check_size(size).map_err(|e| Failure::Input(format!("--size: {e}")))?;
    Ok(size)
}

enum Format {
    Png,
    Svg,
}

fn format_of(p: &Path) -> Option<Format> {
    match p.extension()?.to_str()?.to_ascii_lowercase().as_str() {
        "png" => Some(Format::Png),
        "svg" => Some(Format::Svg),
        _ => None,
    }
}

/// What went into a picture, for the report.
#[derive(Default)]
struct Contents {
    faces: usize,
    triangles: usize,
    tolerance: Option<f64>,
    feature_edges: usize,
    smooth_edges: usize,
    control_nets: usize,
    curve_points: usize,
    /// Faces the mesher could not bring within the tolerances (drawn from its best mesh).
    unmet: Vec<usize>,
}

pub fn run(a: RenderArgs) -> Result<(), Failure> {
    let format = format_of(&a.output).ok_or_else(|| {
        Failure::Input(format!(
            "{}: the output must end in .png (or .svg for a curve)",
            a.output.display()
        ))
    })?;
    let size = parse_size(&a.size)?;
    let view: Option<View> = a
        .view
        .as_deref()
        .map(|v| {
            v.parse()
                .map_err(|e| Failure::Input(format!("--view: {e}")))
        })
        .transpose()?;
    if let Some(t) = a.tolerance {
        if !(t.is_finite() && t > 0.0) {
            return Err(Failure::Input(
                "--tolerance: must be finite and positive".into(),
            ));
        }
    }
    let start = Instant::now();
    let shape = load_shape(a.file.as_deref(), a.example.as_deref())?;
    let mut scene = Scene::new();
    let mut c = Contents::default();
    let (name, flat) = match shape {
        Shape::Curve(curve, name) => {
            c.curve_points = scene
                .add_curve(&curve, a.control)
                .map_err(|e| Failure::Input(format!("{name}: {e}")))?;
            let flat = curve.control_points().iter().all(|p| p.z == 0.0);
            (name, flat)
        }
        Shape::Implicit(implicit, name) => {
            if matches!(format, Format::Svg) {
                return Err(svg_is_for_curves(&name));
            }
            let Some((lo, hi)) = implicit.bounds else {
                return Err(Failure::Input(format!(
                    "{name}: the scene's shape does not bound itself; give \"bounds\""
                )));
            };
            let grid = Grid::around(lo, hi, crate::csg::DEFAULT_DEPTH)
                .map_err(|e| Failure::Input(format!("{name}: {e}")))?;
            let m = knotwork::implicit::mesh(&implicit.field, &grid, Method::DUAL_CONTOURING)
                .map_err(|e| Failure::Refused(format!("{name}: {e}")))?;
            if m.mesh.triangle_count() == 0 {
                return Err(Failure::NoShape(format!(
                    "{name}: the field has no surface inside its bounds (an empty solid)"
                )));
            }
            scene.add_mesh(&m.mesh);
            c.triangles = m.mesh.triangle_count();
            (name, false)
        }
        Shape::Model(l) => {
            if matches!(format, Format::Svg) {
                return Err(svg_is_for_curves(&l.name));
            }
            let faces = l.faces();
            let b = bbox::bounding_box(&l.model, &faces)
                .map_err(|e| Failure::Input(format!("{}: {e}", l.name)))?;
            let tolerance = match a.tolerance {
                Some(t) => t,
                None => {
                    let diagonal = (b.max - b.min).length();
                    let pixel = diagonal / size.0.min(size.1) as f64;
                    (0.5 * pixel).max(TOLERANCE_FLOOR * l.model.tolerance().get())
                }
            };
            let options = MeshOptions::new(tolerance, RENDER_ANGLE)
                .map_err(|e| Failure::Input(format!("--tolerance: {e}")))?
                .with_best_effort();
            let mesh = tessellate::mesh_faces(&l.model, &faces, &options)
                .map_err(|e| Failure::Refused(format!("{}: {e}", l.name)))?;
            scene.add_mesh(&mesh);
            if a.edges {
                (c.feature_edges, c.smooth_edges) = scene.add_edges(&mesh);
            }
            if a.control {
                for &f in &faces {
                    let face = l
                        .model
                        .face(f)
                        .map_err(|e| Failure::Input(format!("{}: {e}", l.name)))?;
                    if let Ok(SurfaceGeom::Nurbs(s)) = l.model.surface(face.surface) {
                        scene.add_control_net(s);
                        c.control_nets += 1;
                    }
                }
            }
            c.faces = faces.len();
            c.triangles = mesh.triangle_count();
            c.tolerance = Some(tolerance);
            c.unmet = mesh
                .groups
                .iter()
                .filter(|g| g.work.unmet > 0)
                .map(|g| g.face.index())
                .collect();
            (l.name, false)
        }
    };
    let view = view.unwrap_or(if flat { View::Top } else { View::Iso });
    let camera = Camera::fit(view, size, scene.points());
    match format {
        Format::Png => render(&scene, &camera)
            .and_then(|image| image.write_png(&a.output))
            .map_err(|e| Failure::Input(e.to_string()))?,
        Format::Svg => {
            knotwork_io::atomic::write_atomic(&a.output, svg(&scene, &camera).as_bytes())
                .map_err(|e| Failure::Input(e.to_string()))?
        }
    }
    let seconds = start.elapsed().as_secs_f64();
    report(&a, &name, size, view, &c, seconds);
    Ok(())
}

fn svg_is_for_curves(name: &str) -> Failure {
    Failure::Input(format!(
        "{name}: SVG pictures are drawn for curves; write a picture of faces as .png"
    ))
}

fn report(a: &RenderArgs, name: &str, size: (u32, u32), view: View, c: &Contents, seconds: f64) {
    let out = a.output.display().to_string();
    if a.json {
        let doc = json!({
            "input": name,
            "output": out,
            "width": size.0,
            "height": size.1,
            "view": view.to_string(),
            "faces": c.faces,
            "triangles": c.triangles,
            "mesh_tolerance": c.tolerance,
            "feature_edges": c.feature_edges,
            "smooth_edges": c.smooth_edges,
            "control_nets": c.control_nets,
            "curve_points": c.curve_points,
            "unmet_faces": c.unmet,
            "seconds": seconds,
        });
        print(&format!("{doc:#}\n"));
        return;
    }
    let mut t = format!("{name} -> {out}: {}x{}, view {view}\n", size.0, size.1);
    if c.curve_points > 0 {
        t.push_str(&format!("  a curve of {} points\n", c.curve_points));
    } else {
        let tol = c
            .tolerance
            .map(|t| format!(" (mesh tolerance {t:.3e})"))
            .unwrap_or_default();
        let faces = if c.faces > 0 {
            format!("{} faces, ", c.faces)
        } else {
            String::new()
        };
        t.push_str(&format!("  {faces}{} triangles{tol}\n", c.triangles));
    }
    if a.edges && c.curve_points == 0 {
        t.push_str(&format!(
            "  edges: {} sharp and {} smooth segments\n",
            c.feature_edges, c.smooth_edges
        ));
    }
    if a.control && c.curve_points == 0 {
        t.push_str(&format!("  NURBS control nets: {}\n", c.control_nets));
    }
    if !c.unmet.is_empty() {
        let ids: Vec<String> = c.unmet.iter().map(|i| i.to_string()).collect();
        t.push_str(&format!(
            "  note: faces {} are drawn from their best mesh (not within the tolerances)\n",
            ids.join(", ")
        ));
    }
    t.push_str(&format!("  {seconds:.3} s\n"));
    print(&t);
}
