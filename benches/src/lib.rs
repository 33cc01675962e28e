//! The geometry of the anchor workloads (`../shared/anchors/WORKLOADS.md`), shared by the
//! `workloads` binary and the criterion benches.

use knotwork::math::{DVec3, DVec4};
use knotwork::nurbs::{KnotVector, NurbsCurve3, NurbsSurface3};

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
