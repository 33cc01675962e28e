//! `knotwork examples`: the embedded example models, listed one per line, printed, or
//! one written out as JSON or STEP; `--example NAME` reads one in place of a file.

use crate::convert::{check_output_extension, write_model};
use crate::model_input::{load_either, DEFAULT_MODEL};
use crate::output::print;
use crate::Failure;
use std::path::PathBuf;

/// An embedded example: its name, what it shows, the file it stands for (its
/// extension says how it is read) and its text.
pub struct Example {
    pub name: &'static str,
    pub about: &'static str,
    pub file: &'static str,
    pub text: &'static str,
}

pub const EXAMPLES: [Example; 8] = [
    Example {
        name: "bracket",
        about: "a trimmed plate with three holes, outlined by lines, arcs and a B-spline edge, extruded (the default model)",
        file: "bracket.json",
        text: DEFAULT_MODEL,
    },
    Example {
        name: "teapot",
        about: "the Utah teapot: 32 bicubic Bezier patches sewn into one shell, its lid and bottom degenerate at their centres",
        file: "teapot.bpt",
        text: include_str!("examples/teapot.bpt"),
    },
    Example {
        name: "revolved",
        about: "a flanged bushing: a profile of lines turned a full turn about an axis (planes, cylinders)",
        file: "revolved.json",
        text: include_str!("examples/revolved.json"),
    },
    Example {
        name: "ruled",
        about: "a ruled surface between a line and a parabolic arc",
        file: "ruled.json",
        text: include_str!("examples/ruled.json"),
    },
    Example {
        name: "loft",
        about: "a solid lofted through three circles, capped by planes",
        file: "loft.json",
        text: include_str!("examples/loft.json"),
    },
    Example {
        name: "pipe",
        about: "a pipe wall: a circle swept along a quarter arc with rotation-minimizing frames",
        file: "pipe.json",
        text: include_str!("examples/pipe.json"),
    },
    Example {
        name: "drilled",
        about: "a block with a hole drilled through: one Boolean feature",
        file: "drilled.json",
        text: include_str!("examples/drilled_block.json"),
    },
    Example {
        name: "csg",
        about: "a box minus a cylinder, as CSG features: a B-rep for every command, an implicit field for `knotwork csg`",
        file: "csg.json",
        text: include_str!("examples/csg_part.json"),
    },
];

/// The example called `name`, or an error listing the names there are.
pub fn find(name: &str) -> Result<&'static Example, Failure> {
    EXAMPLES.iter().find(|e| e.name == name).ok_or_else(|| {
        let names: Vec<&str> = EXAMPLES.iter().map(|e| e.name).collect();
        Failure::Input(format!(
            "no example `{name}`; the examples are {} (`knotwork examples` lists them)",
            names.join(", ")
        ))
    })
}

#[derive(clap::Args)]
#[command(after_help = "Examples:
  knotwork examples
  knotwork examples teapot -o teapot.step
  knotwork examples revolved -o revolved.json
  knotwork examples ruled")]
pub struct ExamplesArgs {
    /// The example to print (its source) or, with --output, to write; without it, the
    /// examples are listed.
    name: Option<String>,
    /// The file to write the example's model to: .json, .step or .stp.
    #[arg(short, long, requires = "name")]
    output: Option<PathBuf>,
}

pub fn run(a: ExamplesArgs) -> Result<(), Failure> {
    let Some(name) = a.name else {
        let width = EXAMPLES.iter().map(|e| e.name.len()).max().unwrap_or(0);
        let mut t = String::new();
        for e in &EXAMPLES {
            t.push_str(&format!("{:width$}  {}\n", e.name, e.about));
        }
        print(&t);
        return Ok(());
    };
    let e = find(&name)?;
    let Some(output) = a.output else {
        print(e.text);
        return Ok(());
    };
    check_output_extension(&output)?;
    let l = load_either(None, Some(&name))?;
    write_model(&output, &l.model, l.units)?;
    let c = l.model.counts();
    print(&format!(
        "example {name} -> {}: {} solids, {} shells, {} faces\n",
        output.display(),
        c.solids,
        c.shells,
        c.faces
    ));
    Ok(())
}
