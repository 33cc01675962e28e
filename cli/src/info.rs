//! `knotwork info` and `knotwork check`: counts, mass properties, bounding box and the
//! validity of a model's solids.

use crate::batch::{self, inputs, is_batch};
use crate::model_input::{load, load_either, Loaded};
use crate::output::print;
use crate::Failure;
use knotwork::topology::bbox;
use knotwork::topology::check;
use knotwork::topology::mass;
use knotwork::topology::{ShellId, SolidId};
use serde_json::json;
use std::path::PathBuf;

#[derive(clap::Args)]
#[command(after_help = "Examples:
  knotwork info
  knotwork info docs/examples/drilled_block.json --json
  knotwork info tests/reference/fixtures/step docs/examples/block.json")]
pub struct InfoArgs {
    /// STEP files, JSON models (or surfaces), .bpt patch files, or directories of them
    /// (one line per file); the embedded default model without any.
    files: Vec<PathBuf>,
    /// An embedded example model in place of a file (`knotwork examples` lists them).
    #[arg(long, conflicts_with = "files")]
    example: Option<String>,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

#[derive(clap::Args)]
#[command(after_help = "Examples:
  knotwork check
  knotwork check docs/examples/drilled_block.json")]
pub struct CheckArgs {
    /// A STEP file or a JSON model (or surface) document; the embedded default model
    /// without it.
    file: Option<PathBuf>,
    /// An embedded example model in place of a file (`knotwork examples` lists them).
    #[arg(long, conflicts_with = "file")]
    example: Option<String>,
}

/// Problems of every solid's shells (they must be closed), one line each.
fn problems(l: &Loaded) -> Result<Vec<String>, Failure> {
    let m = &l.model;
    let mut out = Vec::new();
    for s in 0..m.counts().solids {
        let solid = m
            .solid(SolidId::from_index(s))
            .map_err(|e| Failure::Input(e.to_string()))?;
        for &sh in &solid.shells {
            for p in check::check_closed_shell(m, sh).map_err(|e| Failure::Input(e.to_string()))? {
                out.push(format!("solid#{s} {sh}: {p}"));
            }
        }
    }
    Ok(out)
}

struct Summary {
    area: f64,
    volume: Option<f64>,
    bbox: Option<([f64; 3], [f64; 3])>,
    problems: Vec<String>,
}

fn summarize(l: &Loaded) -> Result<Summary, Failure> {
    let m = &l.model;
    let bad = |e: knotwork::Error| Failure::Input(format!("{}: {e}", l.name));
    let faces = l.faces();
    let mut area = 0.0;
    for &f in &faces {
        area += mass::face_area(m, f).map_err(bad)?;
    }
    let problems = problems(l)?;
    let solids = m.counts().solids;
    let volume = if solids > 0 && problems.is_empty() {
        let mut v = 0.0;
        for s in 0..solids {
            let shells: Vec<ShellId> = m.solid(SolidId::from_index(s)).map_err(bad)?.shells.clone();
            for sh in shells {
                v += mass::shell_volume(m, sh).map_err(bad)?;
            }
        }
        Some(v)
    } else {
        None
    };
    let b = bbox::bounding_box(m, &faces).map_err(bad)?;
    let bbox = (!b.is_empty()).then(|| (b.min.to_array(), b.max.to_array()));
    Ok(Summary {
        area,
        volume,
        bbox,
        problems,
    })
}

pub fn run_info(a: InfoArgs) -> Result<(), Failure> {
    if is_batch(&a.files) {
        let inputs = inputs(&a.files)?;
        return batch::run(
            &inputs,
            a.json,
            "files",
            |_| None,
            |i| {
                let l = load(Some(&i.path)).map_err(|f| f.message())?;
                let s = summarize(&l).map_err(|f| f.message())?;
                Ok((info_line(&l, &s), info_json(&l, &s)))
            },
        );
    }
    let l = load_either(a.files.first().map(PathBuf::as_path), a.example.as_deref())?;
    let s = summarize(&l)?;
    if a.json {
        print(&format!("{:#}\n", info_json(&l, &s)));
    } else {
        print(&info_text(&l, &s));
    }
    Ok(())
}

/// A model's figures on one line, for a batch.
fn info_line(l: &Loaded, s: &Summary) -> String {
    let c = l.model.counts();
    let u = l.units.name();
    let volume = s.volume.map_or("volume none".to_string(), |v| {
        format!("volume {v:.6} {u}^3")
    });
    let validity = if s.problems.is_empty() {
        "valid".to_string()
    } else {
        format!("invalid ({} problems)", s.problems.len())
    };
    format!(
        "{}: {} faces, {} solids, area {:.6} {u}^2, {volume}, {validity}",
        l.name, c.faces, c.solids, s.area
    )
}

fn info_json(l: &Loaded, s: &Summary) -> serde_json::Value {
    let c = l.model.counts();
    json!({
        "name": l.name,
        "units": l.units.name(),
        "faces": c.faces, "edges": c.edges, "vertices": c.vertices,
        "shells": c.shells, "solids": c.solids,
        "area": s.area,
        "volume": s.volume,
        "bbox": s.bbox.map(|(lo, hi)| vec![lo, hi]),
        "valid": s.problems.is_empty(),
        "problems": s.problems,
        "tolerance": l.model.tolerance().get(),
        "file_uncertainty": l.widened_from,
        "repairs": l.repairs.iter().map(|r| json!({
            "what": r.what, "count": r.count, "entities": r.entities, "line": r.line,
        })).collect::<Vec<_>>(),
        "skipped": l.unsupported.iter().map(|(n, c)| (n.clone(), json!(c))).collect::<serde_json::Map<_, _>>(),
    })
}

fn info_text(l: &Loaded, s: &Summary) -> String {
    let c = l.model.counts();
    let (v, e, f, sh, so) = (c.vertices, c.edges, c.faces, c.shells, c.solids);
    let u = l.units.name();
    let mut t = format!(
        "{}\n  {f} faces, {e} edges, {v} vertices, {sh} shells, {so} solids\n  units {u}\n  area {:.6} {u}^2\n",
        l.name, s.area
    );
    match s.volume {
        Some(v) => t.push_str(&format!("  volume {v:.6} {u}^3\n")),
        None => t.push_str("  volume: none (no valid closed solid)\n"),
    }
    if let Some((lo, hi)) = s.bbox {
        // at six decimals, a rounding error below zero prints as 0, not -0
        let r = |x: f64| {
            let y = (x * 1e6).round() / 1e6;
            if y == 0.0 {
                0.0
            } else {
                y
            }
        };
        t.push_str(&format!(
            "  bbox [{:.6}, {:.6}, {:.6}] .. [{:.6}, {:.6}, {:.6}] {u}\n",
            r(lo[0]),
            r(lo[1]),
            r(lo[2]),
            r(hi[0]),
            r(hi[1]),
            r(hi[2])
        ));
    }
    for (name, n) in &l.unsupported {
        t.push_str(&format!("  skipped {n} x {name} (not supported)\n"));
    }
    for r in &l.repairs {
        t.push_str(&format!("  {}\n", crate::model_input::repair_line(r)));
    }
    if let Some(note) = l.tolerance_note() {
        t.push_str(&format!("  {note}\n"));
    }
    if s.problems.is_empty() {
        t.push_str("  valid\n");
    } else {
        t.push_str(&format!("  invalid: {} problems\n", s.problems.len()));
        for p in &s.problems {
            t.push_str(&format!("    {p}\n"));
        }
    }
    t
}

pub fn run_check(a: CheckArgs) -> Result<(), Failure> {
    let l = load_either(a.file.as_deref(), a.example.as_deref())?;
    let problems = problems(&l)?;
    if problems.is_empty() {
        print(&format!("{}: valid\n", l.name));
        Ok(())
    } else {
        let mut t = format!("{}: {} problems\n", l.name, problems.len());
        for p in &problems {
            t.push_str(&format!("  {p}\n"));
        }
        print(&t);
        Err(Failure::Check)
    }
}
