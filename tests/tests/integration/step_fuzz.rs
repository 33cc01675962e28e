//! Mutated STEP files (OCCT's and knotwork's): reading gives a model or a typed error,
//! never a panic; a model that reads is written, and what is written reads back. The
//! mutations are the ones real files suffer: bytes changed, spans cut or repeated,
//! references pointed elsewhere (dangling, cycles), numbers made huge, tiny or zero.
//! Runs `PROPTEST_CASES` cases (256 by default) over the committed files, and
//! `KNOTWORK_STEP_FUZZ_CASES` (8 by default) per file of the corpus of other exporters
//! where it is on this machine.

use knotwork::topology::check;
use knotwork_io::step::read_step;
use knotwork_io::step::{write_step, Bodies, WriteOptions};
use proptest::prelude::*;

fn inputs() -> Vec<(String, Vec<u8>)> {
    let dir = format!("{}/reference/fixtures/step", env!("CARGO_MANIFEST_DIR"));
    let mut out: Vec<(String, Vec<u8>)> = [
        "plate_holes",
        "sphere_cut",
        "torus",
        "loft",
        "sphere_corner_cut",
        "torus_box_cut",
        "slotted_plate",
    ]
    .iter()
    .map(|n| {
        let path = format!("{dir}/{n}.step");
        (n.to_string(), std::fs::read(path).unwrap())
    })
    .collect();
    // one of knotwork's own: the bracket (lines, arcs, B-splines, three holes)
    let (m, _) = knotwork_io::json::parse_model(
        include_str!("../../../cli/src/defaults/bracket.json"),
        "bracket.json",
    )
    .unwrap();
    let text = write_step(&m, &Bodies::all(&m), &WriteOptions::default()).unwrap();
    out.push(("bracket".into(), text.into_bytes()));
    out
}

#[derive(Debug, Clone)]
enum Mutation {
    Byte(usize, u8),
    Cut(usize, usize),
    Repeat(usize, usize),
    Reference(usize, u32),
    Number(usize, &'static str),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let at = any::<usize>();
    prop_oneof![
        (
            at,
            prop::sample::select(b"0123456789.,;()#$*'E-+AZ \n".to_vec())
        )
            .prop_map(|(a, b)| Mutation::Byte(a, b)),
        (at, 1usize..200).prop_map(|(a, n)| Mutation::Cut(a, n)),
        (at, 1usize..200).prop_map(|(a, n)| Mutation::Repeat(a, n)),
        (at, 0u32..2000).prop_map(|(a, n)| Mutation::Reference(a, n)),
        (
            at,
            prop::sample::select(vec![
                "0.", "-0.", "1.E300", "-1.E300", "1.E-300", "3", "-1."
            ])
        )
            .prop_map(|(a, s)| Mutation::Number(a, s)),
    ]
}

/// Applies a mutation at a position taken modulo the file's length. Bytes, not text:
/// Part 21 files are 8-bit, and the reader takes bytes.
fn apply(text: &[u8], m: &Mutation) -> Vec<u8> {
    let n = text.len().max(1);
    let at = |k: usize| (k % n).min(text.len());
    let join = |parts: &[&[u8]]| parts.concat();
    match *m {
        Mutation::Byte(k, b) => {
            let k = at(k);
            let end = (k + 1).min(text.len());
            join(&[&text[..k], &[b], &text[end..]])
        }
        Mutation::Cut(k, len) => {
            let k = at(k);
            let e = (k + len).min(text.len());
            join(&[&text[..k], &text[e..]])
        }
        Mutation::Repeat(k, len) => {
            let k = at(k);
            let e = (k + len).min(text.len());
            join(&[&text[..e], &text[k..]])
        }
        Mutation::Reference(k, id) => {
            // the next '#n' reference after the position points at #id instead
            let k = at(k);
            match text[k..].iter().position(|&c| c == b'#') {
                Some(h) => {
                    let s = k + h + 1;
                    let e = s + text[s..].iter().take_while(|c| c.is_ascii_digit()).count();
                    join(&[&text[..s], id.to_string().as_bytes(), &text[e..]])
                }
                None => text.to_vec(),
            }
        }
        Mutation::Number(k, with) => {
            // the next real after the position becomes `with`
            let k = at(k);
            let b = text;
            let start = (k..b.len()).find(|&i| {
                b[i].is_ascii_digit()
                    && (i == 0 || !b[i - 1].is_ascii_alphanumeric() && b[i - 1] != b'#')
            });
            match start {
                Some(s) => {
                    let e = s + text[s..]
                        .iter()
                        .take_while(|c| {
                            c.is_ascii_digit() || matches!(c, b'.' | b'E' | b'-' | b'+')
                        })
                        .count();
                    join(&[&text[..s], with.as_bytes(), &text[e..]])
                }
                None => text.to_vec(),
            }
        }
    }
}

/// Reads a mutated file: a model or a typed error naming the file, never a panic; a
/// model that reads is checked, written, and what is written reads back.
fn read_or_fail_typed(name: &str, text: &[u8], ms: &[Mutation]) -> Result<(), TestCaseError> {
    let mut t = text.to_vec();
    for m in ms {
        t = apply(&t, m);
    }
    match read_step(name, &t) {
        Err(e) => {
            prop_assert!(e.to_string().starts_with(name), "{e}");
        }
        Ok(r) => {
            for &s in &r.solids {
                for &sh in &r.model.solid(s).unwrap().shells {
                    let _ = check::check_closed_shell(&r.model, sh);
                }
            }
            let bodies = Bodies {
                solids: r.solids.clone(),
                shells: r.shells.clone(),
            };
            if let Ok(out) = write_step(&r.model, &bodies, &WriteOptions::default()) {
                let back = read_step("again.step", &out);
                prop_assert!(
                    back.is_ok(),
                    "{name}: knotwork's file of what it read fails: {:?}",
                    back.err()
                );
            }
        }
    }
    Ok(())
}

/// Cases per corpus file: `KNOTWORK_STEP_FUZZ_CASES`, else 8 (the corpus holds files of
/// a megabyte and more).
fn corpus_cases() -> u32 {
    std::env::var("KNOTWORK_STEP_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(8)
}

#[test]
fn mutated_corpus_files_read_or_fail_typed() {
    let files = knotwork_tests::step_corpus_files();
    if files.is_empty() {
        eprintln!("no STEP corpus on this machine: the corpus is not fuzzed");
        return;
    }
    let cases = corpus_cases() * files.len() as u32;
    let mut runner = proptest::test_runner::TestRunner::new(ProptestConfig {
        cases,
        failure_persistence: None,
        ..ProptestConfig::default()
    });
    let strategy = (prop::collection::vec(mutation(), 1..4), 0usize..files.len());
    let result = runner.run(&strategy, |(ms, which)| {
        let (name, text) = &files[which];
        read_or_fail_typed(name, text, &ms)
    });
    if let Err(e) = result {
        panic!("{e}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig { failure_persistence: None, ..ProptestConfig::default() })]
    #[test]
    fn mutated_files_read_or_fail_typed(ms in prop::collection::vec(mutation(), 1..4), which in 0usize..64) {
        let files = inputs();
        let (name, text) = &files[which % files.len()];
        read_or_fail_typed(name, text, &ms)?;
    }
}

/// The fuzzer's case: an uncertainty of 1e300 made every point one, so a loop read back
/// from knotwork's own file of it ran the wrong way. A file's uncertainty above a tenth
/// of its extent is refused, naming the entity.
#[test]
fn an_uncertainty_coarser_than_the_model_is_refused_naming_its_entity() {
    let files = inputs();
    let (name, text) = files
        .iter()
        .find(|(n, _)| n == "sphere_corner_cut")
        .unwrap();
    let ms = [
        Mutation::Number(6270768986537838822, "3"),
        Mutation::Number(4011051052330382812, "1.E300"),
    ];
    let mut t = text.to_vec();
    for m in &ms {
        t = apply(&t, m);
    }
    let e = read_step(name, &t).unwrap_err().to_string();
    assert!(e.contains("#225") && e.contains("uncertainty 1e300"), "{e}");
    read_or_fail_typed(name, text, &ms).unwrap();
    // the file as OCCT wrote it still reads
    assert!(read_step(name, text).is_ok());
}
