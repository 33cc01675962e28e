//! Surface integrals by adaptive Gauss-Legendre quadrature over the knot spans: area, and
//! the divergence-theorem term of enclosed volume.

use crate::math::{gauss_legendre, DVec3};
use crate::nurbs::NurbsSurface3;
use crate::Result;

/// Points of the rule used on every cell.
const ORDER: usize = 8;
/// Cells are split at most this many times (4^depth pieces of a knot-span patch).
const MAX_DEPTH: usize = 14;

struct Rule {
    x: Vec<f64>,
    w: Vec<f64>,
}

/// What is integrated, from the point and the partials at each node.
type Integrand = fn(DVec3, DVec3, DVec3) -> f64;

/// `|S_u x S_v|`: the area element.
fn area_element(_: DVec3, su: DVec3, sv: DVec3) -> f64 {
    su.cross(sv).length()
}

/// `S . (S_u x S_v) / 3`: the divergence theorem's volume element for the field `x / 3`.
fn volume_element(p: DVec3, su: DVec3, sv: DVec3) -> f64 {
    p.dot(su.cross(sv)) / 3.0
}

impl NurbsSurface3 {
    fn cell(
        &self,
        rule: &Rule,
        (u0, u1): (f64, f64),
        (v0, v1): (f64, f64),
        f: Integrand,
    ) -> Result<f64> {
        let (hu, hv) = (0.5 * (u1 - u0), 0.5 * (v1 - v0));
        let (mu, mv) = (0.5 * (u0 + u1), 0.5 * (v0 + v1));
        let mut s = 0.0;
        for (xi, wi) in rule.x.iter().zip(&rule.w) {
            for (xj, wj) in rule.x.iter().zip(&rule.w) {
                let d = self.derivatives(mu + hu * xi, mv + hv * xj, 1)?;
                s += wi * wj * f(d[0][0], d[1][0], d[0][1]);
            }
        }
        Ok(s * hu * hv)
    }

    /// Splits a cell in four while the children's sum disagrees with the parent's value
    /// by more than `tol` (an absolute error budget, halved for each child).
    #[allow(clippy::too_many_arguments)]
    fn adapt(
        &self,
        rule: &Rule,
        u: (f64, f64),
        v: (f64, f64),
        whole: f64,
        tol: f64,
        depth: usize,
        f: Integrand,
    ) -> Result<f64> {
        let (um, vm) = (0.5 * (u.0 + u.1), 0.5 * (v.0 + v.1));
        let cells = [
            ((u.0, um), (v.0, vm)),
            ((um, u.1), (v.0, vm)),
            ((u.0, um), (vm, v.1)),
            ((um, u.1), (vm, v.1)),
        ];
        let mut parts = [0.0; 4];
        for (p, &(cu, cv)) in parts.iter_mut().zip(&cells) {
            *p = self.cell(rule, cu, cv, f)?;
        }
        let sum: f64 = parts.iter().sum();
        if (sum - whole).abs() <= tol || depth >= MAX_DEPTH {
            return Ok(sum);
        }
        let mut total = 0.0;
        for (p, &(cu, cv)) in parts.iter().zip(&cells) {
            total += self.adapt(rule, cu, cv, *p, 0.5 * tol, depth + 1, f)?;
        }
        Ok(total)
    }

    /// `∫∫ f` over the whole domain to about `rel_tol` of the integral of `|f|`'s scale:
    /// each knot-span patch with an 8 x 8 Gauss rule, split adaptively where the
    /// integrand is not smooth at that scale (cusps, poles).
    fn integrate(&self, rel_tol: f64, f: Integrand) -> Result<f64> {
        let (x, w) = gauss_legendre(ORDER);
        let rule = Rule { x, w };
        let spans = |k: &crate::nurbs::KnotVector| -> Vec<(f64, f64)> {
            let (a, b) = k.domain();
            k.distinct()
                .windows(2)
                .map(|s| (s[0].0.max(a), s[1].0.min(b)))
                .filter(|(lo, hi)| hi > lo)
                .collect()
        };
        let (su, sv) = (spans(self.knots_u()), spans(self.knots_v()));
        let mut first = Vec::with_capacity(su.len() * sv.len());
        let mut scale = 0.0;
        for &u in &su {
            for &v in &sv {
                let a = self.cell(&rule, u, v, f)?;
                scale += a.abs();
                first.push((u, v, a));
            }
        }
        let tol = rel_tol.abs() * scale / first.len().max(1) as f64;
        let mut total = 0.0;
        for (u, v, a) in first {
            total += self.adapt(&rule, u, v, a, tol, 0, f)?;
        }
        Ok(total)
    }

    /// The area `∫∫ |S_u x S_v| du dv` over the whole domain to about `rel_tol` relative.
    pub fn area_to(&self, rel_tol: f64) -> Result<f64> {
        self.integrate(rel_tol, area_element)
    }

    /// The area to about 1e-12 relative (see [`Self::area_to`]).
    pub fn area(&self) -> Result<f64> {
        self.area_to(1e-12)
    }

    /// This surface's term `(1/3) ∫∫ S . (S_u x S_v) du dv` of the divergence theorem:
    /// summed over the faces of a closed, consistently oriented shell (normals
    /// `S_u x S_v` outward) it is the enclosed volume. To about 1e-12 relative.
    pub fn volume_term(&self) -> Result<f64> {
        self.integrate(1e-12, volume_element)
    }
}
