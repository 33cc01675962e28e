//! Differential geometry of curves (Frenet frame, curvature, torsion) and surfaces
//! (fundamental forms, principal, mean and Gaussian curvature).

use crate::math::DVec3;
use crate::nurbs::{NurbsCurve3, NurbsSurface3};
use crate::{Error, Result};

/// The Frenet frame and curvatures of a curve at a parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurveFrame {
    /// The point.
    pub point: DVec3,
    /// Unit tangent `C' / |C'|`.
    pub tangent: DVec3,
    /// Principal normal, towards the centre of curvature.
    pub normal: DVec3,
    /// Binormal `T x N`.
    pub binormal: DVec3,
    /// Curvature `|C' x C''| / |C'|^3`.
    pub curvature: f64,
    /// Torsion `(C' x C'') . C''' / |C' x C''|^2`.
    pub torsion: f64,
}

impl NurbsCurve3 {
    /// The unit tangent at `u`; [`Error::SingularTangent`] where the derivative vanishes.
    pub fn unit_tangent(&self, u: f64) -> Result<DVec3> {
        let d = self.derivatives(u, 1)?;
        d[1].try_normalize().ok_or(Error::SingularTangent { t: u })
    }

    /// Curvature at `u` (0 on straight pieces).
    pub fn curvature(&self, u: f64) -> Result<f64> {
        let d = self.derivatives(u, 2)?;
        let l = d[1].length();
        if l == 0.0 {
            return Err(Error::SingularTangent { t: u });
        }
        Ok(d[1].cross(d[2]).length() / (l * l * l))
    }

    /// The Frenet frame at `u`; [`Error::ZeroCurvature`] where the curvature is zero (the
    /// normal is undefined there: straight pieces and inflections).
    pub fn frenet_frame(&self, u: f64) -> Result<CurveFrame> {
        let d = self.derivatives(u, 3)?;
        let c1 = d[1];
        let b = c1.cross(d[2]);
        let l = c1.length();
        let bl = b.length();
        if l == 0.0 {
            return Err(Error::SingularTangent { t: u });
        }
        if bl <= 1e-14 * l * d[2].length().max(l) {
            return Err(Error::ZeroCurvature { t: u });
        }
        let t = c1 / l;
        let bn = b / bl;
        Ok(CurveFrame {
            point: d[0],
            tangent: t,
            normal: bn.cross(t),
            binormal: bn,
            curvature: bl / (l * l * l),
            torsion: b.dot(d[3]) / (bl * bl),
        })
    }
}

/// Curvature of a surface at a point: fundamental forms and the curvatures they give.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceCurvature {
    /// The point.
    pub point: DVec3,
    /// Unit normal `S_u x S_v / |S_u x S_v|`.
    pub normal: DVec3,
    /// First fundamental form `(E, F, G)`.
    pub first: (f64, f64, f64),
    /// Second fundamental form `(L, M, N)` with respect to `normal`.
    pub second: (f64, f64, f64),
    /// Gaussian curvature `(LN - M^2) / (EG - F^2)`.
    pub gaussian: f64,
    /// Mean curvature `(EN - 2FM + GL) / (2 (EG - F^2))` (positive where the surface
    /// bends towards its normal).
    pub mean: f64,
    /// Principal curvatures, `k1 >= k2`.
    pub principal: (f64, f64),
    /// Unit principal directions in space for `k1` and `k2`.
    pub directions: (DVec3, DVec3),
}

impl NurbsSurface3 {
    /// Curvature at `(u, v)`; [`Error::SingularNormal`] where the normal is undefined.
    pub fn curvature(&self, u: f64, v: f64) -> Result<SurfaceCurvature> {
        let d = self.derivatives(u, v, 2)?;
        let (su, sv) = (d[1][0], d[0][1]);
        let n = su.cross(sv);
        let nl = n.length();
        if nl <= f64::MIN_POSITIVE {
            return Err(Error::SingularNormal { u, v });
        }
        let n = n / nl;
        let (e, f, g) = (su.dot(su), su.dot(sv), sv.dot(sv));
        let (l, m, nn) = (d[2][0].dot(n), d[1][1].dot(n), d[0][2].dot(n));
        let det = e * g - f * f;
        let gaussian = (l * nn - m * m) / det;
        let mean = (e * nn - 2.0 * f * m + g * l) / (2.0 * det);
        let disc = (mean * mean - gaussian).max(0.0).sqrt();
        let (k1, k2) = (mean + disc, mean - disc);
        // Principal direction for k: (L - kE) du + (M - kF) dv = 0, or the second row.
        let dir = |k: f64| -> DVec3 {
            let (a, b) = (l - k * e, m - k * f);
            let (c, dd) = (m - k * f, nn - k * g);
            let (du, dv) = if a.abs() + b.abs() >= c.abs() + dd.abs() {
                (-b, a)
            } else {
                (-dd, c)
            };
            let w = su * du + sv * dv;
            w.try_normalize().unwrap_or_else(|| su.normalize_or_zero())
        };
        let d1 = dir(k1);
        // For an umbilic every direction is principal; take the one orthogonal to d1.
        let d2 = if disc <= 1e-12 * mean.abs().max(1e-300) {
            n.cross(d1)
        } else {
            dir(k2)
        };
        Ok(SurfaceCurvature {
            point: d[0][0],
            normal: n,
            first: (e, f, g),
            second: (l, m, nn),
            gaussian,
            mean,
            principal: (k1, k2),
            directions: (d1, d2),
        })
    }
}
