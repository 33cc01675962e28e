//! `knotwork`: the command-line tool of the knotwork kernel. One file per subcommand.

mod batch;
mod boolean;
mod convert;
mod csg;
mod eval;
mod examples;
mod info;
mod mesh;
mod model_input;
mod output;
mod progress;
mod render;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "knotwork",
    version,
    about = "knotwork: a B-rep CAD kernel with trimmed NURBS",
    after_help = "Examples:
  knotwork mesh -o bracket.stl
  knotwork info docs/examples/drilled_block.json
  knotwork convert docs/examples/drilled_block.json -o drilled.step
  knotwork boolean difference docs/examples/block.json docs/examples/drill.json -o drilled.json
  knotwork csg docs/examples/csg_box_minus_cylinder.json -o part.stl
  knotwork render --example teapot -o teapot.png --edges
  knotwork examples
  knotwork mesh --example teapot -o teapot.stl

Each command's --help lists its options and more examples."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// No progress bars (they show only on a terminal, for work of more than a second).
    #[arg(long, short, global = true)]
    quiet: bool,
}

#[derive(Subcommand)]
enum Command {
    /// Evaluate a curve or surface file (or the embedded examples) at parameters.
    Eval(eval::EvalArgs),
    /// Counts, area, volume, bounding box and validity of a model.
    Info(info::InfoArgs),
    /// Check a model's solids; exits 1 and lists the problems when one is invalid.
    Check(info::CheckArgs),
    /// Convert a model between JSON and STEP (formats by extension), writing atomically.
    Convert(convert::ConvertArgs),
    /// Mesh a model (or the embedded default model) to a tolerance and write it.
    Mesh(mesh::MeshArgs),
    /// Union, difference or intersection of the solids of several files, written
    /// atomically.
    Boolean(boolean::BooleanArgs),
    /// Mesh an implicit scene (or a model's CSG features) by dual contouring or
    /// marching cubes, written atomically.
    Csg(csg::CsgArgs),
    /// A shaded picture of a model, surface, implicit scene or curve (PNG; SVG for
    /// curves), written atomically.
    Render(render::RenderArgs),
    /// List the embedded example models, print one, or write one out as JSON or STEP.
    Examples(examples::ExamplesArgs),
}

/// How a command failed: bad input (exit 2) or a failed check (exit 1).
pub enum Failure {
    Input(String),
    /// The model was read but is invalid (the problems were printed).
    Check,
    /// The file was read but holds nothing to work on.
    NoShape(String),
    /// The operation refused its input or could not handle it (the message says which).
    Refused(String),
    /// Some inputs of a batch failed (each said why on its line).
    Batch,
}

impl Failure {
    /// What went wrong, in one line.
    pub fn message(&self) -> String {
        match self {
            Failure::Input(m) | Failure::NoShape(m) | Failure::Refused(m) => m.clone(),
            Failure::Check => "the model is invalid".to_string(),
            Failure::Batch => "some inputs failed".to_string(),
        }
    }
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    progress::set_quiet(cli.quiet);
    let r = match cli.command {
        Command::Eval(a) => eval::run(a),
        Command::Info(a) => info::run_info(a),
        Command::Check(a) => info::run_check(a),
        Command::Mesh(a) => mesh::run(a),
        Command::Convert(a) => convert::run(a),
        Command::Boolean(a) => boolean::run(a),
        Command::Csg(a) => csg::run(a),
        Command::Render(a) => render::run(a),
        Command::Examples(a) => examples::run(a),
    };
    match r {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Input(msg)) => {
            eprintln!("error: {msg}");
            ExitCode::from(2)
        }
        Err(Failure::Check) | Err(Failure::Batch) => ExitCode::from(1),
        Err(Failure::NoShape(msg)) | Err(Failure::Refused(msg)) => {
            eprintln!("error: {msg}");
            ExitCode::from(1)
        }
    }
}
