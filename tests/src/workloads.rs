//! The geometry of the anchor workloads (`../shared/anchors/WORKLOADS.md`): fixtures of
//! the tests, and what the `workloads` binary and the criterion benches measure.

use knotwork::geometry::circle_uv;
use knotwork::geometry::SurfaceGeom;
use knotwork::math::{DVec2, DVec3, DVec4, Tolerance};
use knotwork::nurbs::{KnotVector, NurbsCurve2, NurbsCurve3, NurbsSurface3};
use knotwork::topology::faces;
use knotwork::topology::{FaceId, Model};

/// The rational cubic curve of `curve_eval`: 64 control points on a widening helix.
pub fn workload_curve() -> NurbsCurve3 {
    let pts: Vec<DVec4> = (0..64)
        .map(|i| {
            let i = i as f64;
            let r = 1.0 + 0.1 * i;
            let w = 1.0 + 0.5 * i.sin();
            DVec4::new(
                r * (0.3 * i).cos() * w,
                r * (0.3 * i).sin() * w,
                0.05 * i * w,
                w,
            )
        })
        .collect();
    let knots = KnotVector::clamped_uniform(3, 61).expect("61 spans of degree 3 are valid");
    NurbsCurve3::from_homogeneous(3, knots.as_slice().to_vec(), pts)
        .expect("workload curve is valid by construction")
}

/// The rational bicubic surface of `surface_eval`: 32 x 32 control points.
pub fn workload_surface() -> NurbsSurface3 {
    let mut pts = Vec::with_capacity(32 * 32);
    let mut ws = Vec::with_capacity(32 * 32);
    for i in 0..32 {
        for j in 0..32 {
            let (fi, fj) = (i as f64, j as f64);
            pts.push(DVec3::new(
                10.0 * fi / 31.0,
                10.0 * fj / 31.0,
                (0.4 * fi).sin() * (0.3 * fj).cos(),
            ));
            ws.push(1.0 + 0.25 * (fi + fj).sin());
        }
    }
    let k = KnotVector::clamped_uniform(3, 29)
        .expect("29 spans of degree 3 are valid")
        .as_slice()
        .to_vec();
    NurbsSurface3::new(3, 3, k.clone(), k, 32, 32, pts, Some(ws))
        .expect("workload surface is valid by construction")
}

/// `n` parameters evenly spaced on [0, 1]: `k / (n - 1)`.
pub fn unit_params(n: usize) -> Vec<f64> {
    (0..n).map(|k| k as f64 / (n - 1) as f64).collect()
}

/// The bicubic B-spline of `mesh_trimmed`: 8 x 8 control points on a bumpy sheet.
pub fn workload_trimmed_surface() -> NurbsSurface3 {
    let mut pts = Vec::with_capacity(64);
    for i in 0..8 {
        for j in 0..8 {
            let (fi, fj) = (i as f64, j as f64);
            pts.push(DVec3::new(
                10.0 * fi / 7.0,
                10.0 * fj / 7.0,
                1.5 * (0.9 * fi).sin() * (0.7 * fj).cos(),
            ));
        }
    }
    let k = KnotVector::clamped_uniform(3, 5)
        .expect("5 spans of degree 3 are valid")
        .as_slice()
        .to_vec();
    NurbsSurface3::new(3, 3, k.clone(), k, 8, 8, pts, None)
        .expect("workload surface is valid by construction")
}

/// The boundary of the uv rectangle `lo..hi` as four straight pcurves on `[0, 1]`,
/// counter-clockwise from `lo`.
pub fn rectangle_loop(lo: DVec2, hi: DVec2) -> knotwork::Result<Vec<NurbsCurve2>> {
    let c = [lo, DVec2::new(hi.x, lo.y), hi, DVec2::new(lo.x, hi.y)];
    (0..4)
        .map(|k| {
            NurbsCurve2::new(
                1,
                vec![0.0, 0.0, 1.0, 1.0],
                vec![c[k], c[(k + 1) % 4]],
                None,
            )
        })
        .collect()
}

/// The trimmed face of `mesh_trimmed`: the unit uv square minus three circular holes.
pub fn workload_trimmed_face() -> knotwork::Result<(Model, FaceId)> {
    let mut m = Model::new(Tolerance::new(1e-7)?);
    let outer = rectangle_loop(DVec2::ZERO, DVec2::ONE)?;
    let mut loops = vec![outer];
    for (x, y, r) in [(0.3, 0.3, 0.12), (0.7, 0.35, 0.10), (0.5, 0.72, 0.15)] {
        loops.push(vec![circle_uv(DVec2::new(x, y), r, true)?]);
    }
    let f = faces::add_trimmed_face(
        &mut m,
        SurfaceGeom::Nurbs(workload_trimmed_surface()),
        &loops,
    )?;
    Ok((m, f))
}

/// The teapot of `mesh_teapot`: one face per patch, sewn into one shell.
pub fn teapot_model(text: &str) -> Result<(Model, knotwork::topology::SewReport), String> {
    knotwork_io::bpt::read_bpt_model("teapot.bpt", text).map_err(|e| e.to_string())
}

/// The `step_read` workload's file built from one OCCT-written part: `single` is a
/// complete STEP file of one solid (`tests/data/step/cut_box_cylinder.step`); its data
/// section is repeated 400 times with instance ids shifted apart and every 3D point moved
/// to its place on the 20 x 20 grid of pitch 30 (2D points, a pcurve's, stay).
pub fn step_read_file(single: &str) -> Option<String> {
    let (head, rest) = single.split_once("DATA;")?;
    let data = rest.split("ENDSEC;").next()?;
    let max_id: u64 = data
        .split('#')
        .skip(1)
        .filter_map(|s| {
            let d: String = s.chars().take_while(|c| c.is_ascii_digit()).collect();
            d.parse().ok()
        })
        .max()?;
    let mut out = String::with_capacity(single.len() * 401);
    out.push_str(head);
    out.push_str("DATA;\n");
    for k in 0..400u64 {
        let (dx, dy) = (30.0 * (k % 20) as f64, 30.0 * (k / 20) as f64);
        out.push_str(&shift_copy(data, k * max_id, dx, dy)?);
    }
    out.push_str("ENDSEC;\nEND-ISO-10303-21;\n");
    Some(out)
}

/// One copy of a data section: ids plus `offset`, 3D points moved by `(dx, dy)`.
fn shift_copy(data: &str, offset: u64, dx: f64, dy: f64) -> Option<String> {
    let mut out = String::with_capacity(data.len() + 1024);
    for stmt in data.split_inclusive(';') {
        let stmt = renumber(stmt, offset)?;
        match stmt.find("CARTESIAN_POINT(") {
            Some(at) => {
                let open = stmt[at..].find("(\'")? + at;
                let coords_start = stmt[open..].find(",(")? + open + 2;
                let coords_end = stmt[coords_start..].find(')')? + coords_start;
                let nums: Vec<f64> = stmt[coords_start..coords_end]
                    .split(',')
                    .map(|t| t.trim().parse::<f64>().ok())
                    .collect::<Option<_>>()?;
                let moved = if nums.len() == 3 {
                    vec![nums[0] + dx, nums[1] + dy, nums[2]]
                } else {
                    nums
                };
                let text: Vec<String> = moved
                    .iter()
                    .map(|x| format!("{x:?}").replace('e', "E"))
                    .collect();
                out.push_str(&stmt[..coords_start]);
                out.push_str(&text.join(","));
                out.push_str(&stmt[coords_end..]);
            }
            None => out.push_str(&stmt),
        }
    }
    Some(out)
}

fn renumber(s: &str, offset: u64) -> Option<String> {
    let b = s.as_bytes();
    let mut out = String::with_capacity(s.len() + 64);
    let mut i = 0;
    let mut in_string = false;
    while i < b.len() {
        let c = b[i];
        if c == b'\'' {
            in_string = !in_string;
        }
        if c == b'#' && !in_string {
            let mut j = i + 1;
            while j < b.len() && b[j].is_ascii_digit() {
                j += 1;
            }
            let n: u64 = s[i + 1..j].parse().ok()?;
            out.push('#');
            out.push_str(&(n + offset).to_string());
            i = j;
        } else {
            let ch = s[i..].chars().next()?;
            out.push(ch);
            i += ch.len_utf8();
        }
    }
    Some(out)
}

/// One `boolean` workload of `WORKLOADS.md`: its name, the operation, the operands (one
/// solid each, in a model of their own) and the result's volume in closed form.
pub struct BooleanWorkload {
    /// The workload's `op` name.
    pub name: &'static str,
    /// The operation.
    pub op: knotwork::boolean::Operation,
    /// The operands, each a model holding one solid.
    pub operands: Vec<Model>,
    /// The exact volume of the result.
    pub volume: f64,
}

/// The `boolean` workloads: fuse_boxes, cut_box_cylinder, common_box_sphere and
/// drill_plate_100 (one difference with 101 operands).
pub fn boolean_workloads() -> knotwork::Result<Vec<BooleanWorkload>> {
    use knotwork::boolean::Operation;
    use knotwork::geometry::Frame;
    use knotwork::topology::primitives;
    use std::f64::consts::PI;
    let tol = Tolerance::new(1e-7)?;
    let solid = |f: &dyn Fn(&mut Model) -> knotwork::Result<knotwork::topology::SolidId>| {
        let mut m = Model::new(tol);
        f(&mut m).map(|_| m)
    };
    let block = |lo: DVec3, hi: DVec3| solid(&|m| primitives::add_box(m, lo, hi));
    let drill = |x: f64, y: f64, z: f64, r: f64, h: f64| {
        solid(&|m| {
            let f = Frame::new(DVec3::new(x, y, z), DVec3::Z, DVec3::X)?;
            primitives::add_cylinder(m, f, r, h)
        })
    };
    let mut plate = vec![block(DVec3::ZERO, DVec3::new(100.0, 100.0, 5.0))?];
    for i in 0..10 {
        for j in 0..10 {
            let (x, y) = (5.0 + 10.0 * i as f64, 5.0 + 10.0 * j as f64);
            plate.push(drill(x, y, -1.0, 2.0, 7.0)?);
        }
    }
    Ok(vec![
        BooleanWorkload {
            name: "fuse_boxes",
            op: Operation::Union,
            operands: vec![
                block(DVec3::ZERO, DVec3::splat(10.0))?,
                block(DVec3::splat(5.0), DVec3::splat(15.0))?,
            ],
            volume: 1875.0,
        },
        BooleanWorkload {
            name: "cut_box_cylinder",
            op: Operation::Difference,
            operands: vec![
                block(DVec3::ZERO, DVec3::new(20.0, 20.0, 10.0))?,
                drill(10.0, 10.0, -1.0, 3.0, 12.0)?,
            ],
            volume: 4000.0 - 90.0 * PI,
        },
        BooleanWorkload {
            name: "common_box_sphere",
            op: Operation::Intersection,
            operands: vec![
                block(DVec3::ZERO, DVec3::splat(10.0))?,
                solid(&|m| primitives::add_sphere(m, Frame::WORLD, 8.0))?,
            ],
            volume: 256.0 * PI / 3.0,
        },
        BooleanWorkload {
            name: "drill_plate_100",
            op: Operation::Difference,
            operands: plate,
            volume: 50_000.0 - 2000.0 * PI,
        },
    ])
}

/// `implicit_cut_box_cylinder`: the cut_box_cylinder part as the anchors' implicit field,
/// max(box, −cylinder) with the box as the max of its six planes and the cylinder
/// unbounded, with its exact volume 4000 − 90π and the cube it is meshed in (side 22
/// centred at (10, 10, 5)).
pub fn implicit_cut_box_cylinder() -> (knotwork::implicit::Field, f64, DVec3, f64) {
    use knotwork::implicit::{Distance, Expr, Field};
    let [x, y, z] = Expr::axes();
    let planes = [x.neg(), &x - 20.0, y.neg(), &y - 20.0, z.neg(), &z - 10.0];
    let bx = planes[1..]
        .iter()
        .fold(planes[0].clone(), |acc, p| acc.max(p));
    let cylinder = ((&x - 10.0).square() + (&y - 10.0).square()).sqrt() - 3.0;
    let part = Field::new(bx.max(&cylinder.neg()), Distance::Bound);
    let exact = 4000.0 - 90.0 * std::f64::consts::PI;
    (part, exact, DVec3::new(10.0, 10.0, 5.0), 22.0)
}
