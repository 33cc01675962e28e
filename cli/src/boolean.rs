//! `knotwork boolean`: the union, difference or intersection of the solids of several
//! files (each file's solids are one operand), written by the output's extension, with
//! a report of the result.

use crate::convert::write_model;
use crate::model_input::load_either;
use crate::output::print;
use crate::progress::Progress;
use crate::Failure;
use knotwork::boolean::{boolean_with_progress, Operation};
use knotwork::topology::{check, mass};
use serde_json::json;
use std::path::PathBuf;

/// The operation, by its modeling name or OCCT's.
#[derive(Clone, Copy, clap::ValueEnum)]
pub enum Op {
    /// Everything inside any operand.
    #[value(alias = "fuse")]
    Union,
    /// The first operand minus all the others.
    #[value(alias = "cut")]
    Difference,
    /// What is inside every operand.
    #[value(alias = "common")]
    Intersection,
}

#[derive(clap::Args)]
#[command(after_help = "Examples:
  knotwork boolean difference docs/examples/block.json docs/examples/drill.json -o drilled.step
  knotwork boolean fuse docs/examples/block.json docs/examples/drill.json -o both.json --json
  knotwork boolean common --example drilled --example csg -o common.step")]
pub struct BooleanArgs {
    /// union (fuse), difference (cut) or intersection (common).
    op: Op,
    /// STEP files or JSON models, two or more with the examples; each file's solids are
    /// one operand.
    files: Vec<PathBuf>,
    /// An embedded example as one more operand, after the files (repeatable;
    /// `knotwork examples` lists them).
    #[arg(long = "example")]
    examples: Vec<String>,
    /// The file to write: .json, .step or .stp.
    #[arg(short, long)]
    output: PathBuf,
    /// Print the report as JSON.
    #[arg(long)]
    json: bool,
}

pub fn run(a: BooleanArgs) -> Result<(), Failure> {
    crate::convert::check_output_extension(&a.output)?;
    let clock = std::time::Instant::now();
    if a.files.len() + a.examples.len() < 2 {
        return Err(Failure::Input(
            "give two or more operands (files, or --example NAME)".into(),
        ));
    }
    let mut loaded = Vec::with_capacity(a.files.len() + a.examples.len());
    let sources = a
        .files
        .iter()
        .map(|f| (Some(f.as_path()), None))
        .chain(a.examples.iter().map(|e| (None, Some(e.as_str()))));
    for (file, example) in sources {
        let l = load_either(file, example)?;
        if l.model.solids().is_empty() {
            return Err(Failure::Input(format!(
                "{}: the file holds no solid to be an operand",
                l.name
            )));
        }
        loaded.push(l);
    }
    let units = loaded[0].units;
    if let Some(l) = loaded.iter().find(|l| l.units != units) {
        return Err(Failure::Input(format!(
            "{}: its units ({}) differ from the first operand's ({})",
            l.name,
            l.units.name(),
            units.name()
        )));
    }
    let op = match a.op {
        Op::Union => Operation::Union,
        Op::Difference => Operation::Difference,
        Op::Intersection => Operation::Intersection,
    };
    let solids: Vec<_> = loaded.iter().map(|l| l.model.solids()).collect();
    let operands: Vec<_> = loaded
        .iter()
        .zip(&solids)
        .map(|(l, s)| (&l.model, &s[..]))
        .collect();
    let progress = Progress::new("Boolean passes", operands.len() - 1);
    let m = boolean_with_progress(op, &operands, &|done, total| progress.set(done, total))
        .map_err(|e| {
            let names: Vec<&str> = loaded.iter().map(|l| l.name.as_str()).collect();
            Failure::Refused(format!("{}: {e}", names.join(", ")))
        })?;
    let bad = |e: knotwork::Error| Failure::Refused(format!("the result: {e}"));
    let (mut volume, mut area, mut valid) = (0.0, 0.0, true);
    for s in m.solids() {
        for &sh in &m.solid(s).map_err(bad)?.shells {
            valid &= check::check_closed_shell(&m, sh).map_err(bad)?.is_empty();
            volume += mass::shell_volume(&m, sh).map_err(bad)?;
            area += mass::shell_area(&m, sh).map_err(bad)?;
        }
    }
    write_model(&a.output, &m, units)?;
    let seconds = clock.elapsed().as_secs_f64();
    let c = m.counts();
    let out = a.output.display();
    if a.json {
        let doc = json!({
            "output": out.to_string(),
            "solids": c.solids, "shells": c.shells, "faces": c.faces,
            "edges": c.edges, "vertices": c.vertices,
            "volume": volume, "area": area, "valid": valid, "seconds": seconds,
        });
        print(&format!("{doc:#}\n"));
    } else {
        let u = units.name();
        print(&format!(
            "-> {out}: {} solids, {} shells, {} faces, {} edges, {} vertices\n  volume {volume:.6} {u}^3\n  area {area:.6} {u}^2\n  {}\n  {seconds:.3} s\n",
            c.solids,
            c.shells,
            c.faces,
            c.edges,
            c.vertices,
            if valid { "valid" } else { "invalid" }
        ));
    }
    Ok(())
}
