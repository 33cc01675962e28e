//! `knotwork eval`: points and derivatives of a curve or surface.

use crate::Failure;
use knotwork::math::ControlPoint;
use knotwork_io::json::{parse_geometry, read_geometry, Geometry};
use serde_json::{json, Value};
use std::fmt::Write as _;
use std::path::PathBuf;

const DEFAULT_CURVE: &str = include_str!("defaults/curve.json");
const DEFAULT_SURFACE: &str = include_str!("defaults/surface.json");

#[derive(clap::Args)]
#[command(after_help = "Examples:
  knotwork eval
  knotwork eval --samples 3 --derivatives 1
  knotwork eval cli/src/defaults/curve.json --at 0,0.5,1 --json
  knotwork eval --example pipe --at 0:0,0.5:0.5 --derivatives 1")]
pub struct EvalArgs {
    /// A JSON curve or surface file; without it, the embedded example curve (a full
    /// circle) and surface (a rational bicubic-by-quadratic patch) are evaluated.
    file: Option<PathBuf>,
    /// An embedded example surface in place of a file (`ruled` or `pipe`).
    #[arg(long, conflicts_with = "file")]
    example: Option<String>,
    /// Parameters: `u,u,...` for a curve, `u:v,u:v,...` for a surface.
    #[arg(long, allow_hyphen_values = true)]
    at: Option<String>,
    /// Evenly spaced samples over the domain (per direction for surfaces) when --at is absent.
    #[arg(long, default_value_t = 5)]
    samples: usize,
    /// Highest derivative order to print (0 = points only).
    #[arg(long, default_value_t = 0)]
    derivatives: usize,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
}

fn parse_list(s: &str) -> Result<Vec<f64>, Failure> {
    s.split(',')
        .map(|t| {
            t.trim()
                .parse::<f64>()
                .map_err(|_| Failure::Input(format!("--at: `{t}` is not a number")))
        })
        .collect()
}

fn parse_pairs(s: &str) -> Result<Vec<(f64, f64)>, Failure> {
    s.split(',')
        .map(|t| {
            let (a, b) = t
                .split_once(':')
                .ok_or_else(|| Failure::Input(format!("--at: `{t}` is not a u:v pair")))?;
            let pa = a.trim().parse::<f64>();
            let pb = b.trim().parse::<f64>();
            match (pa, pb) {
                (Ok(u), Ok(v)) => Ok((u, v)),
                _ => Err(Failure::Input(format!(
                    "--at: `{t}` is not a u:v pair of numbers"
                ))),
            }
        })
        .collect()
}

fn even(a: f64, b: f64, n: usize) -> Vec<f64> {
    let n = n.max(2);
    (0..n)
        .map(|i| (a + (b - a) * i as f64 / (n - 1) as f64).min(b))
        .collect()
}

fn coords<P: ControlPoint>(p: &P) -> Vec<f64> {
    (0..P::DIM).map(|i| p.coord(i)).collect()
}

fn fmt_point(v: &[f64]) -> String {
    // + 0.0 turns -0.0 into 0.0, and tiny negatives round to -0.000000000 otherwise
    let parts: Vec<String> = v
        .iter()
        .map(|x| {
            let s = format!("{:.9}", x + 0.0);
            if s == "-0.000000000" {
                "0.000000000".into()
            } else {
                s
            }
        })
        .collect();
    format!("({})", parts.join(", "))
}

fn kernel(e: knotwork::Error) -> Failure {
    Failure::Input(e.to_string())
}

fn eval_curve<H: knotwork::math::Homogeneous>(
    c: &knotwork::nurbs::NurbsCurve<H>,
    args: &EvalArgs,
) -> Result<Value, Failure> {
    let (a, b) = c.domain();
    let us = match &args.at {
        Some(s) => parse_list(s)?,
        None => even(a, b, args.samples),
    };
    let mut rows = Vec::new();
    for u in us {
        let d = c.derivatives(u, args.derivatives).map_err(kernel)?;
        rows.push(json!({
            "u": u,
            "point": coords(&d[0]),
            "derivatives": d[1..].iter().map(coords).collect::<Vec<_>>(),
        }));
    }
    Ok(json!({
        "type": "nurbs_curve",
        "degree": c.degree(),
        "control_points": c.homogeneous_points().len(),
        "rational": c.is_rational(),
        "domain": [a, b],
        "evaluations": rows,
    }))
}

fn eval_surface(s: &knotwork::nurbs::NurbsSurface3, args: &EvalArgs) -> Result<Value, Failure> {
    let ((u0, u1), (v0, v1)) = s.domain();
    let uv = match &args.at {
        Some(t) => parse_pairs(t)?,
        None => {
            let vs = even(v0, v1, args.samples);
            even(u0, u1, args.samples)
                .into_iter()
                .flat_map(|u| vs.iter().map(move |&v| (u, v)))
                .collect()
        }
    };
    let mut rows = Vec::new();
    for (u, v) in uv {
        let d = s.derivatives(u, v, args.derivatives).map_err(kernel)?;
        let mut partials = serde_json::Map::new();
        for k in 0..=args.derivatives {
            for l in 0..=args.derivatives - k {
                if k + l > 0 {
                    partials.insert(format!("d{k}{l}"), json!(coords(&d[k][l])));
                }
            }
        }
        let normal = s.normal(u, v).ok().map(|n| coords(&n));
        rows.push(json!({
            "u": u, "v": v,
            "point": coords(&d[0][0]),
            "normal": normal,
            "partials": partials,
        }));
    }
    Ok(json!({
        "type": "nurbs_surface",
        "degree": [s.degree_u(), s.degree_v()],
        "control_points": [s.count_u(), s.count_v()],
        "rational": s.is_rational(),
        "domain": [[u0, u1], [v0, v1]],
        "evaluations": rows,
    }))
}

fn print_text(out: &mut String, name: &str, v: &Value) {
    let t = v["type"].as_str().unwrap_or("");
    let _ = writeln!(
        out,
        "{name}: {t}, degree {}, {} control points{}, domain {}",
        v["degree"],
        v["control_points"],
        if v["rational"] == json!(true) {
            ", rational"
        } else {
            ""
        },
        v["domain"]
    );
    let empty = vec![];
    for e in v["evaluations"].as_array().unwrap_or(&empty) {
        let p: Vec<f64> = serde_json::from_value(e["point"].clone()).unwrap_or_default();
        let at = if e.get("v").is_some() {
            format!("u={} v={}", e["u"], e["v"])
        } else {
            format!("u={}", e["u"])
        };
        let mut line = format!("  {at:<24} point {}", fmt_point(&p));
        if let Some(ds) = e.get("derivatives").and_then(|d| d.as_array()) {
            for (k, d) in ds.iter().enumerate() {
                let d: Vec<f64> = serde_json::from_value(d.clone()).unwrap_or_default();
                line += &format!("  d{} {}", k + 1, fmt_point(&d));
            }
        }
        if let Some(n) = e.get("normal").filter(|n| !n.is_null()) {
            let n: Vec<f64> = serde_json::from_value(n.clone()).unwrap_or_default();
            line += &format!("  normal {}", fmt_point(&n));
        }
        if let Some(ps) = e.get("partials").and_then(|d| d.as_object()) {
            for (k, d) in ps {
                let d: Vec<f64> = serde_json::from_value(d.clone()).unwrap_or_default();
                line += &format!("  {k} {}", fmt_point(&d));
            }
        }
        let _ = writeln!(out, "{line}");
    }
}

pub fn run(args: EvalArgs) -> Result<(), Failure> {
    let inputs: Vec<(String, Geometry)> = match (&args.file, &args.example) {
        (_, Some(name)) => {
            let e = crate::examples::find(name)?;
            let what = format!("example {name}");
            vec![(
                what.clone(),
                parse_geometry(e.text, &what).map_err(|_| {
                    Failure::Input(format!(
                        "{what}: not a curve or surface document (eval takes `ruled` and `pipe`; the others are models)"
                    ))
                })?,
            )]
        }
        (Some(p), None) => vec![(
            p.display().to_string(),
            read_geometry(p).map_err(|e| Failure::Input(e.to_string()))?,
        )],
        (None, None) => {
            if args.at.is_some() {
                return Err(Failure::Input(
                    "--at needs a FILE (the embedded examples mix a curve and a surface)".into(),
                ));
            }
            vec![
                (
                    "example curve".into(),
                    parse_geometry(DEFAULT_CURVE, "embedded curve")
                        .map_err(|e| Failure::Input(e.to_string()))?,
                ),
                (
                    "example surface".into(),
                    parse_geometry(DEFAULT_SURFACE, "embedded surface")
                        .map_err(|e| Failure::Input(e.to_string()))?,
                ),
            ]
        }
    };
    let mut out = Vec::new();
    for (name, g) in &inputs {
        let v = match g {
            Geometry::Curve2(c) => eval_curve(c, &args)?,
            Geometry::Curve3(c) => eval_curve(c, &args)?,
            Geometry::Surface(s) => eval_surface(s, &args)?,
        };
        out.push((name.clone(), v));
    }
    if args.json {
        let docs: Vec<Value> = out.into_iter().map(|(_, v)| v).collect();
        let v = if docs.len() == 1 {
            docs.into_iter().next().unwrap_or(Value::Null)
        } else {
            Value::Array(docs)
        };
        crate::output::print(&(serde_json::to_string_pretty(&v).unwrap_or_default() + "\n"));
    } else {
        let mut text = String::new();
        for (name, v) in &out {
            print_text(&mut text, name, v);
        }
        crate::output::print(&text);
    }
    Ok(())
}
