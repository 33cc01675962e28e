//! `knotwork convert`: a model from JSON or STEP to JSON or STEP, by the files'
//! extensions (`.json`, `.step`/`.stp`); the output is written atomically.

use crate::batch::{self, is_batch};
use crate::model_input::{is_step, load_either, Loaded};
use crate::output::print;
use crate::Failure;
use knotwork::topology::Model;
use knotwork_io::json::Units;
use knotwork_io::step::{write_step_file, Bodies, WriteOptions};
use std::path::{Path, PathBuf};

#[derive(clap::Args)]
#[command(after_help = "Examples:
  knotwork convert docs/examples/drilled_block.json -o drilled.step
  knotwork convert drilled.step -o drilled.json
  knotwork convert tests/reference/fixtures/step -o models --to json")]
pub struct ConvertArgs {
    /// STEP files, JSON models, .bpt patch files, or directories of them (one line per
    /// file); the embedded default model without any.
    files: Vec<PathBuf>,
    /// An embedded example model in place of a file (`knotwork examples` lists them).
    #[arg(long, conflicts_with = "files")]
    example: Option<String>,
    /// The file to write: .json, .step or .stp; with several inputs, the directory to
    /// write them into (each named after its input).
    #[arg(short, long)]
    output: PathBuf,
    /// With several inputs: the format to write, json or step.
    #[arg(long)]
    to: Option<String>,
    /// Print the report as JSON.
    #[arg(long)]
    json: bool,
}

/// Now as an ISO 8601 UTC time stamp (`2026-12-12T10:00:00`), for the STEP header.
fn timestamp() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs()) as i64;
    let (days, rem) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    // civil date from days since 1970-01-01 (H. Hinnant's algorithm)
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!(
        "{year:04}-{month:02}-{day:02}T{:02}:{:02}:{:02}",
        rem / 3600,
        rem / 60 % 60,
        rem % 60
    )
}

/// Refuses an output path that is neither `.json` nor `.step`/`.stp`.
pub fn check_output_extension(path: &Path) -> Result<(), Failure> {
    let to_json = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("json"));
    if is_step(path) || to_json {
        Ok(())
    } else {
        Err(Failure::Input(format!(
            "{}: the output must end in .json, .step or .stp",
            path.display()
        )))
    }
}

/// Writes a model to `path` atomically: STEP or JSON by its extension.
pub fn write_model(path: &Path, model: &Model, units: Units) -> Result<(), Failure> {
    check_output_extension(path)?;
    let out = path.display().to_string();
    if is_step(path) {
        let name = path
            .file_stem()
            .map_or("knotwork part".into(), |s| s.to_string_lossy().into_owned());
        let options = WriteOptions {
            units,
            name,
            timestamp: timestamp(),
        };
        write_step_file(path, model, &Bodies::all(model), &options)
            .map_err(|e| Failure::Input(format!("{out}: {e}")))
    } else {
        let text = knotwork_io::json::model_to_json(model, units)
            .map_err(|e| Failure::Input(format!("{out}: {e}")))?;
        knotwork_io::atomic::write_atomic(path, text.as_bytes())
            .map_err(|e| Failure::Input(e.to_string()))
    }
}

pub fn run(a: ConvertArgs) -> Result<(), Failure> {
    if is_batch(&a.files) {
        let ext = match a.to.as_deref().map(str::to_ascii_lowercase).as_deref() {
            Some("json") => "json",
            Some("step") | Some("stp") => "step",
            _ => {
                return Err(Failure::Input(
                    "--to: with several inputs, give the format to write: json or step".into(),
                ))
            }
        };
        return batch::run_writing(&a.files, &a.output, ext, a.json, |l, output| {
            write_model(output, &l.model, l.units)?;
            let c = l.model.counts();
            let line = format!(
                "{} -> {}: {} solids, {} shells, {} faces",
                l.name,
                output.display(),
                c.solids,
                c.shells,
                c.faces
            );
            Ok((line, report_json(l, output)))
        });
    }
    if a.to.is_some() {
        return Err(Failure::Input(
            "--to: with one input the output's extension names the format".into(),
        ));
    }
    check_output_extension(&a.output)?;
    let l = load_either(a.files.first().map(PathBuf::as_path), a.example.as_deref())?;
    let out = a.output.display().to_string();
    write_model(&a.output, &l.model, l.units)?;
    if a.json {
        print(&format!("{:#}\n", report_json(&l, &a.output)));
        return Ok(());
    }
    let c = l.model.counts();
    let (v, e, f, sh, so) = (c.vertices, c.edges, c.faces, c.shells, c.solids);
    let mut msg = format!(
        "{} -> {out}: {so} solids, {sh} shells, {f} faces, {e} edges, {v} vertices\n",
        l.name
    );
    for (name, n) in &l.unsupported {
        msg.push_str(&format!("skipped {n} x {name} (not supported)\n"));
    }
    for r in &l.repairs {
        msg.push_str(&format!("{}\n", crate::model_input::repair_line(r)));
    }
    if let Some(note) = l.tolerance_note() {
        msg.push_str(&format!("{note}\n"));
    }
    print(&msg);
    Ok(())
}

/// What a conversion wrote, and what the reader skipped and repaired.
fn report_json(l: &Loaded, output: &Path) -> serde_json::Value {
    let c = l.model.counts();
    serde_json::json!({
        "input": l.name,
        "output": output.display().to_string(),
        "solids": c.solids, "shells": c.shells, "faces": c.faces,
        "edges": c.edges, "vertices": c.vertices,
        "skipped": l.unsupported.iter().map(|(n, c)| (n.clone(), serde_json::json!(c))).collect::<serde_json::Map<_, _>>(),
        "repairs": l.repairs.iter().map(|r| serde_json::json!({
            "what": r.what, "count": r.count, "entities": r.entities, "line": r.line,
        })).collect::<Vec<_>>(),
    })
}
