//! The geometry of the anchor workloads (`../shared/anchors/WORKLOADS.md`), shared by the
//! `workloads` binary and the criterion benches.

use knotwork::geometry::circle_uv;
use knotwork::math::{DVec2, DVec3, DVec4, Tolerance};
use knotwork::nurbs::{KnotVector, NurbsCurve2, NurbsCurve3, NurbsSurface3};
use knotwork::topology::{FaceId, Model, SurfaceGeom};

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

/// The trimmed face of `mesh_trimmed`: the unit uv square minus three circular holes.
pub fn workload_trimmed_face() -> knotwork::Result<(Model, FaceId)> {
    let mut m = Model::new(Tolerance::new(1e-7)?);
    let c = [
        DVec2::ZERO,
        DVec2::new(1.0, 0.0),
        DVec2::new(1.0, 1.0),
        DVec2::new(0.0, 1.0),
    ];
    let outer = (0..4)
        .map(|k| {
            NurbsCurve2::new(
                1,
                vec![0.0, 0.0, 1.0, 1.0],
                vec![c[k], c[(k + 1) % 4]],
                None,
            )
        })
        .collect::<knotwork::Result<Vec<_>>>()?;
    let mut loops = vec![outer];
    for (x, y, r) in [(0.3, 0.3, 0.12), (0.7, 0.35, 0.10), (0.5, 0.72, 0.15)] {
        loops.push(vec![circle_uv(DVec2::new(x, y), r, true)?]);
    }
    let f = m.add_trimmed_face(SurfaceGeom::Nurbs(workload_trimmed_surface()), &loops)?;
    Ok((m, f))
}

/// The teapot of `mesh_teapot`: one face per patch, sewn into one shell.
pub fn teapot_model(text: &str) -> Result<(Model, knotwork::topology::SewReport), String> {
    let patches = knotwork_io::bpt::read_bpt("teapot.bpt", text).map_err(|e| e.to_string())?;
    let mut m = Model::new(Tolerance::new(1e-6).map_err(|e| e.to_string())?);
    let mut faces = Vec::with_capacity(patches.len());
    for (n, p) in patches.into_iter().enumerate() {
        faces.push(
            m.add_face_on_natural_boundary(SurfaceGeom::Nurbs(p))
                .map_err(|e| format!("patch {n}: {e}"))?,
        );
    }
    let report = m.sew(&faces, 1e-6).map_err(|e| e.to_string())?;
    Ok((m, report))
}
