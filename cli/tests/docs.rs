//! The documents show real runs. Every `$ ` line in a fenced block of `README.md` and
//! `docs/cli.md` runs as written (in a scratch directory that sees the repository's
//! folders, with `knotwork` on the PATH), and prints what the document shows below it,
//! timings aside. The README's main command runs too. The pictures in `docs/images/`
//! are what `knotwork render` makes of the examples now.
//!
//! `scripts/docs` (this test with `KNOTWORK_BLESS=1`) rewrites the shown output and the
//! pictures from the runs.

use std::path::{Path, PathBuf};
use std::process::Command;

/// The repository's root.
fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("cli/ sits in the repository")
        .to_path_buf()
}

fn blessing() -> bool {
    std::env::var_os("KNOTWORK_BLESS").is_some_and(|v| v != "0")
}

/// A scratch directory holding links to the repository's folders and files (not its
/// build output), so commands read the repository's files and write their own.
fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("kw-docs-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    for entry in std::fs::read_dir(root()).unwrap() {
        let entry = entry.unwrap();
        let file = entry.file_name();
        if file == "target" || file == ".git" {
            continue;
        }
        std::os::unix::fs::symlink(entry.path(), d.join(&file)).unwrap();
    }
    d
}

/// Marks the start of each command's output in a block's script.
const MARK: &str = "@@knotwork-docs@@";

/// What each of `commands` prints (stdout and stderr as one stream, as in a terminal),
/// run one after another by one `sh` in `dir` (so `$?` and `cd` carry over, as in the
/// session shown), with `knotwork` first on the PATH.
fn run_session(commands: &[&str], dir: &Path) -> Vec<String> {
    let bin = Path::new(env!("CARGO_BIN_EXE_knotwork")).parent().unwrap();
    let path = format!(
        "{}:{}",
        bin.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let mut script = String::from("exec 2>&1\n");
    for c in commands {
        // the mark keeps the previous command's exit status for `$?`
        script.push_str(&format!(
            "__kw=$?; printf '\\n{MARK}\\n'; (exit $__kw)\n{c}\n"
        ));
    }
    let out = Command::new("sh")
        .arg("-c")
        .arg(script)
        .current_dir(dir)
        .env("PATH", path)
        .output()
        .expect("sh runs");
    let text = String::from_utf8_lossy(&out.stdout).into_owned();
    let mut parts: Vec<String> = text
        .split(&format!("\n{MARK}\n"))
        .map(str::to_string)
        .collect();
    // before the first mark: nothing
    parts.remove(0);
    assert_eq!(parts.len(), commands.len(), "{text}");
    parts
}

/// What one command prints, run as [`run_session`] runs it.
fn run(command: &str, dir: &Path) -> String {
    run_session(&[command], dir).remove(0)
}

/// A line with its timings (a number followed by ` s`, or the value of a JSON
/// `seconds` field) replaced by `#`: they differ from run to run.
fn mask(line: &str) -> String {
    let chars: Vec<char> = line.chars().collect();
    let mut out = String::new();
    let mut i = 0;
    while i < chars.len() {
        let starts_number = chars[i].is_ascii_digit()
            && (i == 0 || !(chars[i - 1].is_alphanumeric() || chars[i - 1] == '.'));
        if starts_number {
            let mut j = i;
            while j < chars.len() && (chars[j].is_ascii_digit() || chars[j] == '.') {
                j += 1;
            }
            let after: String = chars[j..].iter().take(3).collect();
            let seconds = after.starts_with(" s")
                && after.chars().nth(2).is_none_or(|c| !c.is_alphanumeric());
            let json_seconds = {
                let before: String = chars[..i].iter().collect();
                before.trim_end().ends_with("seconds\":")
            };
            if seconds || json_seconds {
                out.push('#');
            } else {
                out.extend(&chars[i..j]);
            }
            i = j;
        } else {
            out.push(chars[i]);
            i += 1;
        }
    }
    out
}

/// A line's numbers and the text between them; digits inside a word stay text.
fn tokens(line: &str) -> Vec<Result<f64, String>> {
    let chars: Vec<char> = line.chars().collect();
    let mut out: Vec<Result<f64, String>> = Vec::new();
    let mut text = String::new();
    let mut i = 0;
    while i < chars.len() {
        let word_before = i > 0 && (chars[i - 1].is_alphanumeric() || chars[i - 1] == '_');
        let digit_at = |k: usize| chars.get(k).is_some_and(|c| c.is_ascii_digit());
        let starts = !word_before && (digit_at(i) || (chars[i] == '-' && digit_at(i + 1)));
        if !starts {
            text.push(chars[i]);
            i += 1;
            continue;
        }
        let mut j = i + 1;
        while j < chars.len() && (chars[j].is_ascii_digit() || chars[j] == '.') {
            j += 1;
        }
        if j + 1 < chars.len() && (chars[j] == 'e' || chars[j] == 'E') {
            let k = if chars[j + 1] == '-' || chars[j + 1] == '+' {
                j + 2
            } else {
                j + 1
            };
            if digit_at(k) {
                j = k;
                while digit_at(j) {
                    j += 1;
                }
            }
        }
        let number: String = chars[i..j].iter().collect();
        match number.parse::<f64>() {
            Ok(v) => {
                if !text.is_empty() {
                    out.push(Err(std::mem::take(&mut text)));
                }
                out.push(Ok(v));
            }
            Err(_) => text.push_str(&number),
        }
        i = j;
    }
    if !text.is_empty() {
        out.push(Err(text));
    }
    out
}

/// Relative difference at which two printed numbers are the same figure: the last
/// digits of a sum move with the order it was added in.
const SAME_FIGURE: f64 = 1e-9;
/// Absolute difference below which two printed numbers are the same figure (a zero
/// that came out as a rounding error of either sign).
const SAME_ZERO: f64 = 1e-12;

/// True when the lines say the same, timings aside, numbers to [`SAME_FIGURE`].
fn same_line(shown: &str, printed: &str) -> bool {
    let (a, b) = (tokens(&mask(shown)), tokens(&mask(printed)));
    a.len() == b.len()
        && a.iter().zip(&b).all(|(x, y)| match (x, y) {
            (Ok(x), Ok(y)) => {
                let d = (x - y).abs();
                d <= SAME_ZERO || d <= SAME_FIGURE * x.abs().max(y.abs())
            }
            (Err(x), Err(y)) => x == y,
            _ => false,
        })
}

/// A shown command: the line it is on (0-based), its text, and the lines shown below it
/// (up to the next command or the end of its block).
struct Shown {
    line: usize,
    command: String,
    output: std::ops::Range<usize>,
}

/// The commands of each fenced block whose first line is a `$ ` command.
fn sessions(lines: &[&str]) -> Vec<Vec<Shown>> {
    let mut blocks = Vec::new();
    let mut k = 0;
    while k < lines.len() {
        if !lines[k].starts_with("```") {
            k += 1;
            continue;
        }
        let open = k;
        let mut close = k + 1;
        while close < lines.len() && !lines[close].starts_with("```") {
            close += 1;
        }
        if lines.get(open + 1).is_some_and(|l| l.starts_with("$ ")) {
            let mut shown = Vec::new();
            let mut c = open + 1;
            while c < close {
                let mut e = c + 1;
                while e < close && !lines[e].starts_with("$ ") {
                    e += 1;
                }
                shown.push(Shown {
                    line: c,
                    command: lines[c][2..].to_string(),
                    output: c + 1..e,
                });
                c = e;
            }
            blocks.push(shown);
        }
        k = close + 1;
    }
    blocks
}

/// Runs a document's sessions; returns the mismatches, or (blessing) rewrites it.
fn check_document(name: &str) -> Vec<String> {
    let path = root().join(name);
    let text = std::fs::read_to_string(&path).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let dir = scratch(&name.replace('/', "-"));
    let mut problems = Vec::new();
    let mut rewritten: Vec<String> = Vec::new();
    let mut next = 0;
    for block in sessions(&lines) {
        let commands: Vec<&str> = block.iter().map(|s| s.command.as_str()).collect();
        let outputs = run_session(&commands, &dir);
        for (s, printed) in block.iter().zip(outputs) {
            let printed: Vec<&str> = printed.lines().collect();
            let shown = &lines[s.output.clone()];
            let same = shown.len() == printed.len()
                && shown.iter().zip(&printed).all(|(a, b)| same_line(a, b));
            if !same {
                problems.push(format!(
                    "{name}:{}: `{}` printed\n{}\nbut the document shows\n{}",
                    s.line + 1,
                    s.command,
                    printed.join("\n"),
                    shown.join("\n")
                ));
            }
            rewritten.extend(lines[next..s.output.start].iter().map(|l| l.to_string()));
            rewritten.extend(printed.iter().map(|l| l.to_string()));
            next = s.output.end;
        }
    }
    rewritten.extend(lines[next..].iter().map(|l| l.to_string()));
    std::fs::remove_dir_all(&dir).unwrap();
    if blessing() {
        // the whole run, timings too, so the document shows one real session
        std::fs::write(&path, rewritten.join("\n") + "\n").unwrap();
        return Vec::new();
    }
    problems
}

#[test]
fn documented_sessions_print_what_the_documents_show() {
    let mut problems = Vec::new();
    for name in ["README.md", "docs/cli.md"] {
        problems.extend(check_document(name));
    }
    assert!(
        problems.is_empty(),
        "{} shown sessions differ from real runs (scripts/docs rewrites them):\n\n{}",
        problems.len(),
        problems.join("\n\n")
    );
}

#[test]
fn the_readme_main_command_runs_as_written() {
    let text = std::fs::read_to_string(root().join("README.md")).unwrap();
    let section = text
        .split("## Two commands")
        .nth(1)
        .and_then(|s| s.split("\n## ").next())
        .expect("the README has a `Two commands` section");
    let commands: Vec<&str> = section
        .split("```")
        .skip(1)
        .step_by(2)
        .map(|block| block.trim())
        .collect();
    assert_eq!(commands.len(), 2, "{section}");
    // the test command is what runs this test; the main command runs through cargo, which
    // built the binary it runs
    assert_eq!(commands[1], "scripts/test");
    assert!(root().join(commands[1]).is_file());
    let cargo_run = "cargo run --release -p knotwork-cli -- ";
    let args = commands[0]
        .strip_prefix(cargo_run)
        .unwrap_or_else(|| panic!("the main command is `{cargo_run}...`: {}", commands[0]));
    let dir = scratch("readme-main");
    let printed = run(&format!("knotwork {args}"), &dir);
    let output = args
        .split_whitespace()
        .skip_while(|a| *a != "-o")
        .nth(1)
        .expect("the main command writes a file");
    assert!(dir.join(output).is_file(), "{printed}");
    assert!(printed.contains("closed and manifold"), "{printed}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn masking_hides_timings_only() {
    assert_eq!(
        mask("  1072 triangles in 0.0028 s"),
        "  1072 triangles in # s"
    );
    assert_eq!(
        mask("  0.095 s (0.051 s sampling, 0.043 s extraction)"),
        "  # s (# s sampling, # s extraction)"
    );
    assert_eq!(mask("  \"seconds\": 0.25,"), "  \"seconds\": #,");
    assert_eq!(
        mask("  \"sampling_seconds\": 0.5"),
        "  \"sampling_seconds\": #"
    );
    assert_eq!(mask("volume 22108.182334 mm^3"), "volume 22108.182334 mm^3");
    assert_eq!(mask("6 sides"), "6 sides");
    assert_eq!(mask("face2 s"), "face2 s");
}

#[test]
fn figures_compare_to_their_last_digits_and_counts_exactly() {
    assert!(same_line(
        "area 7273.735996, 1072 triangles",
        "area 7273.735994, 1072 triangles"
    ));
    assert!(!same_line(
        "area 7273.735996, 1072 triangles",
        "area 7273.735996, 1073 triangles"
    ));
    assert!(!same_line("area 7273.7360", "area 7273.7359"));
    assert!(same_line(
        "max deviation 8.985e-3",
        "max deviation 8.985e-3"
    ));
    assert!(!same_line(
        "max deviation 8.985e-3",
        "max deviation 8.986e-3"
    ));
    assert!(!same_line("edge#1 face#2", "edge#1 face#3"));
    assert!(!same_line("-> a.stl", "-> b.stl"));
    assert!(same_line("in 0.0028 s", "in 0.0041 s"));
}

/// The pictures in `docs/images/`: file name and `knotwork render` arguments.
const PICTURES: [(&str, &[&str]); 10] = [
    ("bracket.png", &["--example", "bracket", "--edges"]),
    ("teapot.png", &["--example", "teapot", "--edges"]),
    ("teapot-control.png", &["--example", "teapot", "--control"]),
    ("revolved.png", &["--example", "revolved", "--edges"]),
    ("ruled.png", &["--example", "ruled", "--edges", "--control"]),
    ("loft.png", &["--example", "loft", "--edges"]),
    ("pipe.png", &["--example", "pipe", "--edges"]),
    ("drilled.png", &["--example", "drilled", "--edges"]),
    ("csg.png", &["--example", "csg", "--edges"]),
    ("circle.svg", &["cli/src/defaults/curve.json", "--control"]),
];

/// The pictures' size.
const PICTURE_SIZE: &str = "480x360";

/// Share of a picture's pixels that may differ from the committed one (by more than
/// [`PIXEL_SLACK`] in a channel) before it counts as stale: a last-bit difference in a
/// mesh point moves an edge's antialiasing, not the picture.
const STALE_SHARE: f64 = 0.002;
/// Largest difference in one channel that is no difference.
const PIXEL_SLACK: u8 = 24;

fn decode(bytes: &[u8]) -> (u32, u32, Vec<u8>) {
    let mut reader = png::Decoder::new(std::io::Cursor::new(bytes))
        .read_info()
        .unwrap();
    let mut rgb = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut rgb).unwrap();
    rgb.truncate(info.buffer_size());
    (info.width, info.height, rgb)
}

/// Why a fresh picture is not the committed one, if it is not.
fn differs(file: &str, fresh: &[u8], committed: &[u8]) -> Option<String> {
    if file.ends_with(".svg") {
        return (fresh != committed).then(|| format!("{file}: the drawing changed"));
    }
    let (w, h, a) = decode(fresh);
    let (cw, ch, b) = decode(committed);
    if (w, h) != (cw, ch) {
        return Some(format!("{file}: {w}x{h}, committed {cw}x{ch}"));
    }
    let changed = a
        .chunks(3)
        .zip(b.chunks(3))
        .filter(|(p, q)| p.iter().zip(*q).any(|(x, y)| x.abs_diff(*y) > PIXEL_SLACK))
        .count();
    let share = changed as f64 / (w as f64 * h as f64);
    (share > STALE_SHARE).then(|| format!("{file}: {changed} pixels changed ({share:.4})"))
}

#[test]
fn the_pictures_in_docs_images_are_current() {
    let dir = scratch("pictures");
    let images = root().join("docs/images");
    let mut problems = Vec::new();
    for (file, args) in PICTURES {
        let out = dir.join(file);
        let mut all = vec!["render"];
        all.extend_from_slice(args);
        all.extend(["--size", PICTURE_SIZE, "-o", out.to_str().unwrap()]);
        let status = Command::new(env!("CARGO_BIN_EXE_knotwork"))
            .args(&all)
            .current_dir(&dir)
            .output()
            .unwrap();
        assert!(status.status.success(), "{all:?}: {status:?}");
        let fresh = std::fs::read(&out).unwrap();
        let committed = std::fs::read(images.join(file)).ok();
        let problem = match &committed {
            Some(c) => differs(file, &fresh, c),
            None => Some(format!("{file}: not in docs/images")),
        };
        if let Some(p) = problem {
            if blessing() {
                std::fs::write(images.join(file), &fresh).unwrap();
            } else {
                problems.push(p);
            }
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
    assert!(
        problems.is_empty(),
        "stale pictures (scripts/docs makes them again):\n{}",
        problems.join("\n")
    );
}
