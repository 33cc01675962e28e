//! The STEP Part 21 exchange structure: a file OCCT wrote (via cadquery; made by
//! `tests/data/step/make_cut_box_cylinder.py`) parses whole, every lexical form reads
//! to the right value, and bad input gives an error naming the line and instance.

use knotwork_io::step::part21::{parse, Param};

const OCCT: &str = include_str!("../../data/step/cut_box_cylinder.step");

fn wrap(data: &str) -> String {
    format!("ISO-10303-21;\nHEADER;\nFILE_DESCRIPTION((''),'2;1');\nFILE_SCHEMA(('CONFIG_CONTROL_DESIGN'));\nENDSEC;\nDATA;\n{data}\nENDSEC;\nEND-ISO-10303-21;\n")
}

#[test]
fn an_occt_file_parses_whole() {
    let x = parse("cut_box_cylinder.step", OCCT).unwrap();
    assert_eq!(
        x.schemas(),
        vec!["AUTOMOTIVE_DESIGN { 1 0 10303 214 1 1 1 1 }".to_string()]
    );
    // as many instances as the file has `#n =` lines
    let n = OCCT
        .lines()
        .filter(|l| l.trim_start().starts_with('#') && l.contains('='))
        .count();
    assert_eq!(x.instances.len(), n);
    // ids ascend, every reference resolves
    fn refs(p: &Param, out: &mut Vec<u64>) {
        match p {
            Param::Ref(r) => out.push(*r),
            Param::List(l) => l.iter().for_each(|q| refs(q, out)),
            Param::Typed(_, q) => refs(q, out),
            _ => {}
        }
    }
    for i in &x.instances {
        let mut rs = Vec::new();
        for (_, ps) in &i.records {
            ps.iter().for_each(|p| refs(p, &mut rs));
        }
        for r in rs {
            assert!(x.get(r).is_some(), "#{} refers to missing #{r}", i.id);
        }
    }
    // the solid and its faces: a box with a hole has 7 faces
    let brep = x
        .instances
        .iter()
        .find(|i| i.records[0].0 == "MANIFOLD_SOLID_BREP")
        .unwrap();
    let Param::Ref(shell) = brep.records[0].1[1] else {
        panic!()
    };
    let Param::List(faces) = &x.get(shell).unwrap().records[0].1[1] else {
        panic!()
    };
    assert_eq!(faces.len(), 7);
    // complex instances keep their partial records in order
    let ctx = x.instances.iter().find(|i| i.is_complex()).unwrap();
    assert!(ctx.record("GEOMETRIC_REPRESENTATION_CONTEXT").is_some());
    // the unit: millimetres, as a complex (LENGTH_UNIT NAMED_UNIT SI_UNIT)
    assert!(x.instances.iter().any(|i| i.record("LENGTH_UNIT").is_some()
        && i.record("SI_UNIT")
            .map(|p| p.contains(&Param::Enum("MILLI".into())))
            .unwrap_or(false)));
}

#[test]
fn every_lexical_form_reads() {
    let text = wrap(
        "/* a comment\n over two lines */\n\
         #1 = A(1.,-2.5E-3,+3.E2,4E1,.5,0.25e+1,-7,'it''s','a\\X\\E9b','\\X2\\03B103B2\\X0\\',\n\
            '\\S\\a',\"0F\",.T.,.unspecified.,$,*,(),(#2,(1,2)),LENGTH_MEASURE(1.5));\n\
         #2 = ( B(1) C('x') );\n\
         #10=D( (  ) );",
    );
    let x = parse("forms.stp", &text).unwrap();
    let p = &x.get(1).unwrap().records[0].1;
    use Param::*;
    assert_eq!(p[0], Real(1.0));
    assert_eq!(p[1], Real(-2.5e-3));
    assert_eq!(p[2], Real(300.0));
    assert_eq!(p[3], Real(40.0));
    assert_eq!(p[4], Real(0.5));
    assert_eq!(p[5], Real(2.5));
    assert_eq!(p[6], Integer(-7));
    assert_eq!(p[7], String("it's".into()));
    assert_eq!(p[8], String("a\u{e9}b".into()));
    assert_eq!(p[9], String("\u{3b1}\u{3b2}".into()));
    assert_eq!(p[10], String("\u{e1}".into()));
    assert_eq!(p[11], Binary("0F".into()));
    assert_eq!(p[12], Enum("T".into()));
    assert_eq!(p[13], Enum("UNSPECIFIED".into()));
    assert_eq!(p[14], Unset);
    assert_eq!(p[15], Derived);
    assert_eq!(p[16], List(vec![]));
    assert_eq!(
        p[17],
        List(vec![Ref(2), List(vec![Integer(1), Integer(2)])])
    );
    assert_eq!(p[18], Typed("LENGTH_MEASURE".into(), Box::new(Real(1.5))));
    let c = x.get(2).unwrap();
    assert!(c.is_complex());
    assert_eq!(c.record("C"), Some(&[String("x".into())][..]));
    // 6 lines of wrapping, 2 of comment, #1 on two lines, #2: #10 on line 12
    assert_eq!(x.get(10).unwrap().line, 12);
    assert_eq!(x.get(1).unwrap().line, 9);
    // reals read exactly what was written (shortest round-trip text)
    for v in [0.1f64, 1.0 / 3.0, -1e-300, 6.02214076e23, 5e-324] {
        let t = wrap(&format!("#1=P({:?});", v).replace("e", "E"));
        let x = parse("r.stp", &t).unwrap();
        assert_eq!(x.get(1).unwrap().records[0].1[0], Real(v), "{v}");
    }
}

#[test]
fn bad_input_names_line_and_instance() {
    let cases = [
        ("", "line 1"),
        ("ISO-10303-21;\nHEADER;\n", "ends"),
        (&wrap("#1 = A(1,2;") as &str, "#1"),
        (&wrap("#1 = A('open);") as &str, "not closed"),
        (&wrap("#1 = A(1);\n#1 = B(2);") as &str, "defined twice"),
        (&wrap("#1 = A(1..5);") as &str, "#1"),
        (&wrap("#1 = A(1E999);") as &str, "range"),
        (&wrap("#1 = A(.T);") as &str, "enumeration"),
        (&wrap("#x = A(1);") as &str, "instance number"),
        (&wrap("#1 = ();") as &str, "no records"),
        (
            &wrap(&format!("#1 = A({}1{});", "(".repeat(100), ")".repeat(100))) as &str,
            "nested",
        ),
        (&wrap("#1 = A(1) /* never closed") as &str, "comment"),
        ("ISO-10303-22;", "starts with"),
    ];
    for (text, needle) in cases {
        let e = parse("bad.stp", text).unwrap_err().to_string();
        assert!(e.contains(needle), "{needle}: {e}");
        assert!(e.starts_with("bad.stp: line "), "{e}");
    }
    // the line of the error is the line of the problem
    let e = parse("bad.stp", wrap("#1 = A(1);\n#2 = B(\n  2,\n  @);"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("line 10") && e.contains("#2"), "{e}");
}

mod read {
    use super::OCCT;
    use knotwork::tessellate::{self, MeshOptions};
    use knotwork::topology::{check, mass};
    use knotwork_io::step::read_step;

    #[test]
    fn the_occt_part_reads_into_a_valid_solid_with_exact_mass() {
        let r = read_step("cut_box_cylinder.step", OCCT).unwrap();
        assert_eq!(r.solids.len(), 1);
        assert!(r.unsupported.is_empty(), "{:?}", r.unsupported);
        let m = &r.model;
        let shell = m.solid(r.solids[0]).unwrap().shells[0];
        assert_eq!(check::check_closed_shell(m, shell).unwrap(), vec![]);
        let c = m.counts();
        let (v, e, f) = (c.vertices, c.edges, c.faces);
        // OCCT's counts of the box with a hole: 7 faces, 15 edges, 10 vertices
        assert_eq!((f, e, v), (7, 15, 10));
        let exact = 4000.0 - 90.0 * std::f64::consts::PI;
        let vol = mass::shell_volume(m, shell).unwrap();
        assert!((vol - exact).abs() <= 1e-9 * exact, "{vol} vs {exact}");
        // area: 2 x (400 - 9 pi) + 4 x 200 + 2 pi 3 x 10
        let area = 2.0 * (400.0 - 9.0 * std::f64::consts::PI) + 800.0 + 60.0 * std::f64::consts::PI;
        let a = mass::shell_area(m, shell).unwrap();
        assert!((a - area).abs() <= 1e-9 * area, "{a} vs {area}");
        let mesh = tessellate::mesh_shell(m, shell, &MeshOptions::new(0.01, 0.5).unwrap()).unwrap();
        let rep = mesh.report(m).unwrap();
        assert_eq!((rep.edges_used_once, rep.edges_used_more), (0, 0));
    }

    #[test]
    fn truncated_and_mutated_files_never_panic() {
        // every cut of the file is an error (it ends early), never a panic
        let bytes = OCCT.as_bytes();
        for k in (0..bytes.len()).step_by(97) {
            let cut = &bytes[..k];
            assert!(read_step("cut.stp", cut).is_err(), "cut at {k}");
        }
        // single-character mutations: a value or an error
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        let alphabet = b"0123456789.,;()#$*'E-+AZ \n";
        for _ in 0..400 {
            let mut m = bytes.to_vec();
            for _ in 0..3 {
                let at = (next() % m.len() as u64) as usize;
                m[at] = alphabet[(next() % alphabet.len() as u64) as usize];
            }
            let text = &m;
            if let Ok(r) = read_step("mutated.stp", text) {
                for &s in &r.solids {
                    let shell = r.model.solid(s).unwrap().shells[0];
                    let _ = check::check_closed_shell(&r.model, shell);
                    let _ = mass::shell_volume(&r.model, shell);
                }
            }
        }
    }
}
