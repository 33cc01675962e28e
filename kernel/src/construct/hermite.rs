//! Bicubic Hermite patches and Ferguson (zero-twist) spline surfaces, as exact NURBS.

use crate::math::DVec3;
use crate::nurbs::NurbsSurface3;
use crate::{Error, Result};

/// Corner data of a bicubic Hermite patch: point, `S_u`, `S_v` and twist `S_uv`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HermiteCorner {
    /// The corner point.
    pub point: DVec3,
    /// The u derivative `S_u`.
    pub du: DVec3,
    /// The v derivative `S_v`.
    pub dv: DVec3,
    /// The twist `S_uv`.
    pub twist: DVec3,
}

/// The bicubic Hermite patch on `[0, 1]^2` with corner data `c[i][j]` at `(u, v) = (i, j)`,
/// as its Bezier form (a cubic in u and v): the inner control points are the corners
/// moved by a third of the derivatives, the central ones by a ninth of the twists.
pub fn hermite_patch(c: [[HermiteCorner; 2]; 2]) -> Result<NurbsSurface3> {
    for row in &c {
        for k in row {
            if !(k.point.is_finite() && k.du.is_finite() && k.dv.is_finite() && k.twist.is_finite())
            {
                return Err(Error::NotFinite {
                    what: "Hermite corner data",
                });
            }
        }
    }
    let mut net = vec![vec![DVec3::ZERO; 4]; 4];
    for (i, row) in c.iter().enumerate() {
        for (j, k) in row.iter().enumerate() {
            // direction signs: +1 moving inward from the 0 end, -1 from the 1 end
            let (su, sv) = (
                if i == 0 { 1.0 } else { -1.0 },
                if j == 0 { 1.0 } else { -1.0 },
            );
            let (a, b) = (3 * i, 3 * j);
            let (ai, bi) = (
                (a as i64 + su as i64) as usize,
                (b as i64 + sv as i64) as usize,
            );
            net[a][b] = k.point;
            net[ai][b] = k.point + k.du * (su / 3.0);
            net[a][bi] = k.point + k.dv * (sv / 3.0);
            net[ai][bi] =
                k.point + k.du * (su / 3.0) + k.dv * (sv / 3.0) + k.twist * (su * sv / 9.0);
        }
    }
    NurbsSurface3::bezier_patch(&net, None)
}

/// The Ferguson surface through a grid `points[i][j]` with derivatives `du[i][j]` and
/// `dv[i][j]` (per unit step of the grid index), zero twists: bicubic Hermite patches
/// joined C1, on `[0, rows - 1] x [0, cols - 1]`, with double interior knots.
pub fn ferguson_surface(
    points: &[Vec<DVec3>],
    du: &[Vec<DVec3>],
    dv: &[Vec<DVec3>],
) -> Result<NurbsSurface3> {
    let nu = points.len();
    let nv = points.first().map_or(0, |r| r.len());
    if nu < 2 || nv < 2 {
        return Err(Error::TooFewPoints {
            what: "Ferguson surface grid",
            min: 2,
            count: nu.min(nv),
        });
    }
    for (what, g) in [("u derivatives", du), ("v derivatives", dv)] {
        if g.len() != nu || g.iter().any(|r| r.len() != nv) {
            return Err(Error::LengthMismatch {
                what,
                expected: nu * nv,
                found: g.iter().map(|r| r.len()).sum(),
            });
        }
    }
    if let Some(row) = points.iter().position(|r| r.len() != nv) {
        return Err(Error::RaggedControlNet {
            row,
            expected: nv,
            found: points[row].len(),
        });
    }
    // Net of 3(n-1)+1 points per direction: patch (a, b) occupies indices 3a..=3a+3.
    let (mu, mv) = (3 * (nu - 1) + 1, 3 * (nv - 1) + 1);
    let mut net = vec![vec![DVec3::ZERO; mv]; mu];
    for a in 0..nu - 1 {
        for b in 0..nv - 1 {
            let corner = |i: usize, j: usize| HermiteCorner {
                point: points[i][j],
                du: du[i][j],
                dv: dv[i][j],
                twist: DVec3::ZERO,
            };
            let p = hermite_patch([
                [corner(a, b), corner(a, b + 1)],
                [corner(a + 1, b), corner(a + 1, b + 1)],
            ])?;
            for i in 0..4 {
                for j in 0..4 {
                    net[3 * a + i][3 * b + j] = p.control_point(i, j);
                }
            }
        }
    }
    let knots = |n: usize| {
        let mut k = vec![0.0; 4];
        for s in 1..n - 1 {
            k.extend([s as f64; 3]);
        }
        k.extend([(n - 1) as f64; 4]);
        k
    };
    NurbsSurface3::from_net(3, 3, knots(nu), knots(nv), &net, None)
}
