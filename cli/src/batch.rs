//! Many inputs in one command (`info`, `mesh`, `convert`): the files given and the model
//! files under the directories given, processed in parallel, one report line per file in
//! the order given, every file tried whatever the others do; exit 1 if any failed.

use crate::model_input::{load, Loaded};
use crate::output::print;
use crate::progress::Progress;
use crate::Failure;
use rayon::prelude::*;
use std::path::{Path, PathBuf};

/// Extensions of the files a directory contributes (any case).
const MODEL_EXTENSIONS: [&str; 4] = ["step", "stp", "json", "bpt"];

/// True when `files` asks for a batch: more than one path, or a directory.
pub fn is_batch(files: &[PathBuf]) -> bool {
    files.len() > 1 || files.iter().any(|f| f.is_dir())
}

/// One input of a batch: its path, and where under its directory it lies (for a file
/// found in a directory given), so outputs mirror the tree.
pub struct Input {
    pub path: PathBuf,
    pub relative: PathBuf,
}

/// The files given, and the model files under each directory given (recursively,
/// sorted by path).
pub fn inputs(files: &[PathBuf]) -> Result<Vec<Input>, Failure> {
    let mut out = Vec::new();
    for f in files {
        if f.is_dir() {
            let mut found = Vec::new();
            walk(f, &mut found)?;
            found.sort();
            for p in found {
                let relative = p.strip_prefix(f).unwrap_or(&p).to_path_buf();
                out.push(Input { path: p, relative });
            }
        } else {
            let relative = PathBuf::from(f.file_name().unwrap_or(f.as_os_str()));
            out.push(Input {
                path: f.clone(),
                relative,
            });
        }
    }
    if out.is_empty() {
        return Err(Failure::NoShape(format!(
            "no model files (.{}) in {}",
            MODEL_EXTENSIONS.join(", ."),
            files
                .iter()
                .map(|f| f.display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        )));
    }
    Ok(out)
}

fn walk(dir: &Path, found: &mut Vec<PathBuf>) -> Result<(), Failure> {
    let entries =
        std::fs::read_dir(dir).map_err(|e| Failure::Input(format!("{}: {e}", dir.display())))?;
    for entry in entries {
        let entry = entry.map_err(|e| Failure::Input(format!("{}: {e}", dir.display())))?;
        let p = entry.path();
        if p.is_dir() {
            walk(&p, found)?;
        } else if p
            .extension()
            .and_then(|e| e.to_str())
            .is_some_and(|e| MODEL_EXTENSIONS.iter().any(|m| e.eq_ignore_ascii_case(m)))
        {
            found.push(p);
        }
    }
    Ok(())
}

/// Where a batch writes an input's output: its path under `dir` (a file given: its
/// name; a file found in a directory: its path below it) with extension `ext`.
fn output_for(input: &Input, dir: &Path, ext: &str) -> PathBuf {
    dir.join(&input.relative).with_extension(ext)
}

/// Makes the output directory of a batch (a path that exists must be a directory).
fn output_dir(dir: &Path) -> Result<(), Failure> {
    if dir.exists() && !dir.is_dir() {
        return Err(Failure::Input(format!(
            "{}: with several inputs, -o names a directory to write into",
            dir.display()
        )));
    }
    std::fs::create_dir_all(dir).map_err(|e| Failure::Input(format!("{}: {e}", dir.display())))
}

/// What one input's job gave: a report line (or JSON object), or why it failed.
pub type Outcome = Result<(String, serde_json::Value), String>;

/// Runs `job` on every input in parallel and prints one line per input (or, with
/// `json`, one array of objects) in input order. Two inputs that would write the same
/// output are refused before any work (`output` says where each writes, if it does).
/// Returns [`Failure::Batch`] when any input failed.
pub fn run(
    inputs: &[Input],
    json: bool,
    what: &'static str,
    output: impl Fn(&Input) -> Option<PathBuf>,
    job: impl Fn(&Input) -> Outcome + Sync,
) -> Result<(), Failure> {
    let mut seen: std::collections::HashMap<PathBuf, &Path> = Default::default();
    for i in inputs {
        if let Some(o) = output(i) {
            if let Some(first) = seen.insert(o.clone(), &i.path) {
                return Err(Failure::Input(format!(
                    "{} and {} would both write {}",
                    first.display(),
                    i.path.display(),
                    o.display()
                )));
            }
        }
    }
    for o in seen.keys() {
        if let Some(parent) = o.parent() {
            std::fs::create_dir_all(parent)
                .map_err(|e| Failure::Input(format!("{}: {e}", parent.display())))?;
        }
    }
    let progress = Progress::outer(what, inputs.len());
    let outcomes: Vec<Outcome> = inputs
        .par_iter()
        .map(|i| {
            let o = job(i);
            progress.advance(1);
            o
        })
        .collect();
    progress.finish();
    let failed = outcomes.iter().filter(|o| o.is_err()).count();
    if json {
        let docs: Vec<serde_json::Value> = inputs
            .iter()
            .zip(&outcomes)
            .map(|(i, o)| match o {
                Ok((_, doc)) => doc.clone(),
                Err(e) => serde_json::json!({"input": i.path.display().to_string(), "error": e}),
            })
            .collect();
        print(&format!("{:#}\n", serde_json::Value::Array(docs)));
    } else {
        let mut text = String::new();
        for (i, o) in inputs.iter().zip(&outcomes) {
            match o {
                Ok((line, _)) => text.push_str(&format!("{line}\n")),
                Err(e) => {
                    // messages name their file first; the line does that once
                    let name = i.path.display().to_string();
                    let e = e.strip_prefix(&format!("{name}: ")).unwrap_or(e);
                    text.push_str(&format!("{name}: error: {e}\n"));
                }
            }
        }
        text.push_str(&format!(
            "{} files: {} done, {failed} failed\n",
            inputs.len(),
            inputs.len() - failed
        ));
        print(&text);
    }
    if failed > 0 {
        Err(Failure::Batch)
    } else {
        Ok(())
    }
}

/// A batch that writes one file per input into `dir`, named after the input with the
/// extension `ext`: each input is read, and `job` writes its output and reports it.
pub fn run_writing(
    files: &[PathBuf],
    dir: &Path,
    ext: &str,
    json: bool,
    job: impl Fn(&Loaded, &Path) -> Result<(String, serde_json::Value), Failure> + Sync,
) -> Result<(), Failure> {
    let inputs = inputs(files)?;
    output_dir(dir)?;
    let out = |i: &Input| output_for(i, dir, ext);
    run(
        &inputs,
        json,
        "files",
        |i| Some(out(i)),
        |i| {
            let l = load(Some(&i.path)).map_err(|f| f.message())?;
            job(&l, &out(i)).map_err(|f| f.message())
        },
    )
}
