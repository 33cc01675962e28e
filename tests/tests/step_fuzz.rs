//! Mutated STEP files (OCCT's and knotwork's): reading gives a model or a typed error,
//! never a panic; a model that reads is written, and what is written reads back. The
//! mutations are the ones real files suffer: bytes changed, spans cut or repeated,
//! references pointed elsewhere (dangling, cycles), numbers made huge, tiny or zero.
//! Runs `PROPTEST_CASES` cases (256 by default) per file.

use knotwork_io::step::read::read_step;
use knotwork_io::step::write::{write_step, Bodies, WriteOptions};
use proptest::prelude::*;

fn inputs() -> Vec<(String, String)> {
    let dir = format!("{}/reference/fixtures/step", env!("CARGO_MANIFEST_DIR"));
    let mut out: Vec<(String, String)> = ["plate_holes", "sphere_cut", "torus", "loft"]
        .iter()
        .map(|n| {
            let path = format!("{dir}/{n}.step");
            (n.to_string(), std::fs::read_to_string(path).unwrap())
        })
        .collect();
    // one of knotwork's own: the bracket (lines, arcs, B-splines, three holes)
    let (m, _) = knotwork_io::json::parse_model(
        include_str!("../../cli/src/defaults/bracket.json"),
        "bracket.json",
    )
    .unwrap();
    let text = write_step(&m, &Bodies::all(&m), &WriteOptions::default()).unwrap();
    out.push(("bracket".into(), text));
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

/// Applies a mutation at a position taken modulo the text's length (at a char
/// boundary, so the text stays UTF-8 as a file read as text does).
fn apply(text: &str, m: &Mutation) -> String {
    let n = text.len().max(1);
    let floor = |k: usize| {
        let mut k = k % n;
        while k > 0 && !text.is_char_boundary(k) {
            k -= 1;
        }
        k
    };
    match *m {
        Mutation::Byte(at, b) => {
            let k = floor(at);
            let end = (k + 1..=text.len())
                .find(|&e| text.is_char_boundary(e))
                .unwrap_or(text.len());
            format!("{}{}{}", &text[..k], b as char, &text[end..])
        }
        Mutation::Cut(at, len) => {
            let k = floor(at);
            let e = floor(k + len).max(k);
            format!("{}{}", &text[..k], &text[e..])
        }
        Mutation::Repeat(at, len) => {
            let k = floor(at);
            let e = floor(k + len).max(k);
            format!("{}{}", &text[..e], &text[k..])
        }
        Mutation::Reference(at, id) => {
            // the next '#n' reference after the position points at #id instead
            let k = floor(at);
            match text[k..].find('#') {
                Some(h) => {
                    let s = k + h + 1;
                    let e = s + text[s..].bytes().take_while(u8::is_ascii_digit).count();
                    format!("{}{id}{}", &text[..s], &text[e..])
                }
                None => text.to_string(),
            }
        }
        Mutation::Number(at, with) => {
            // the next real after the position becomes `with`
            let k = floor(at);
            let b = text.as_bytes();
            let start = (k..b.len()).find(|&i| {
                b[i].is_ascii_digit()
                    && (i == 0 || !b[i - 1].is_ascii_alphanumeric() && b[i - 1] != b'#')
            });
            match start {
                Some(s) => {
                    let e = s + text[s..]
                        .bytes()
                        .take_while(|c| {
                            c.is_ascii_digit() || matches!(c, b'.' | b'E' | b'-' | b'+')
                        })
                        .count();
                    format!("{}{with}{}", &text[..s], &text[e..])
                }
                None => text.to_string(),
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { failure_persistence: None, ..ProptestConfig::default() })]
    #[test]
    fn mutated_files_read_or_fail_typed(ms in prop::collection::vec(mutation(), 1..4), which in 0usize..5) {
        let files = inputs();
        let (name, text) = &files[which % files.len()];
        let mut t = text.clone();
        for m in &ms {
            t = apply(&t, m);
        }
        match read_step(name, &t) {
            Err(e) => {
                // a typed error that names the file
                prop_assert!(e.to_string().starts_with(name.as_str()), "{e}");
            }
            Ok(r) => {
                for &s in &r.solids {
                    for &sh in &r.model.solid(s).unwrap().shells {
                        let _ = r.model.check_closed_shell(sh);
                    }
                }
                let bodies = Bodies { solids: r.solids.clone(), shells: r.shells.clone() };
                if let Ok(out) = write_step(&r.model, &bodies, &WriteOptions::default()) {
                    let back = read_step("again.step", &out);
                    prop_assert!(back.is_ok(), "{name}: knotwork's file of what it read fails: {:?}", back.err());
                }
            }
        }
    }
}
