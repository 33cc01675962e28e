//! Tensor-product NURBS surfaces over homogeneous control nets.

use super::basis::{
    basis_derivatives, basis_functions, basis_low_derivatives, derivative_table, MAX_DEGREE,
};
use super::curve::{check_homogeneous, to_homogeneous};
use super::knots::KnotVector;
use crate::math::{binomial, ControlPoint, DVec3, DVec4, Homogeneous};
use crate::{Direction, Error, Result};
use std::sync::OnceLock;

/// A NURBS surface. The control net is stored row-major: `points[i * count_v + j]` is the
/// control point with u index `i` and v index `j`, in homogeneous form `(w P, w)`.
///
/// Invariants: both knot vectors valid for their degree and counts, every weight finite
/// and positive, every coordinate finite.
#[derive(Debug, Clone)]
pub struct NurbsSurface<H: Homogeneous> {
    pub(crate) knots_u: KnotVector,
    pub(crate) knots_v: KnotVector,
    pub(crate) points: Vec<H>,
    /// The Cartesian net as given, or the projection of `points` on first use (see
    /// [`NurbsCurve`](super::NurbsCurve)).
    cartesian: OnceLock<Vec<H::Point>>,
}

/// Surfaces are equal when their knots, Cartesian control points and weights are.
impl<H: Homogeneous> PartialEq for NurbsSurface<H> {
    fn eq(&self, other: &Self) -> bool {
        self.knots_u == other.knots_u
            && self.knots_v == other.knots_v
            && self.cartesian_net() == other.cartesian_net()
            && self
                .points
                .iter()
                .map(|h| h.weight())
                .eq(other.points.iter().map(|h| h.weight()))
    }
}

/// A surface in model space.
pub type NurbsSurface3 = NurbsSurface<DVec4>;

/// Validates both directions' degree, knots and count, and the net's length.
fn layout(
    (degree_u, knots_u, count_u): (usize, Vec<f64>, usize),
    (degree_v, knots_v, count_v): (usize, Vec<f64>, usize),
    len: usize,
) -> Result<(KnotVector, KnotVector)> {
    let ku = KnotVector::for_control_points(knots_u, degree_u, count_u)
        .map_err(|e| e.in_direction(Direction::U))?;
    let kv = KnotVector::for_control_points(knots_v, degree_v, count_v)
        .map_err(|e| e.in_direction(Direction::V))?;
    if Some(len) != count_u.checked_mul(count_v) {
        return Err(Error::LengthMismatch {
            what: "control net",
            expected: count_u.saturating_mul(count_v),
            found: len,
        });
    }
    Ok((ku, kv))
}

impl<H: Homogeneous> NurbsSurface<H> {
    /// Builds a surface from a flat row-major net of Cartesian points (`count_u x count_v`)
    /// and optional weights, validating degrees, knots, coordinates and weights.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        degree_u: usize,
        degree_v: usize,
        knots_u: Vec<f64>,
        knots_v: Vec<f64>,
        count_u: usize,
        count_v: usize,
        points: Vec<H::Point>,
        weights: Option<Vec<f64>>,
    ) -> Result<Self> {
        let (knots_u, knots_v) = layout(
            (degree_u, knots_u, count_u),
            (degree_v, knots_v, count_v),
            points.len(),
        )?;
        let homogeneous = to_homogeneous(&points, weights.as_deref())?;
        Ok(NurbsSurface {
            knots_u,
            knots_v,
            points: homogeneous,
            cartesian: OnceLock::from(points),
        })
    }

    /// Builds a surface from nested rows `net[i][j]` (u index i, v index j).
    pub fn from_net(
        degree_u: usize,
        degree_v: usize,
        knots_u: Vec<f64>,
        knots_v: Vec<f64>,
        net: &[Vec<H::Point>],
        weights: Option<&[Vec<f64>]>,
    ) -> Result<Self> {
        let nu = net.len();
        let nv = net.first().map_or(0, |r| r.len());
        let mut flat = Vec::with_capacity(nu * nv);
        for (row, r) in net.iter().enumerate() {
            if r.len() != nv {
                return Err(Error::RaggedControlNet {
                    row,
                    expected: nv,
                    found: r.len(),
                });
            }
            flat.extend_from_slice(r);
        }
        let w = match weights {
            None => None,
            Some(ws) => {
                if ws.len() != nu {
                    return Err(Error::LengthMismatch {
                        what: "weight rows",
                        expected: nu,
                        found: ws.len(),
                    });
                }
                let mut f = Vec::with_capacity(nu * nv);
                for (row, r) in ws.iter().enumerate() {
                    if r.len() != nv {
                        return Err(Error::RaggedControlNet {
                            row,
                            expected: nv,
                            found: r.len(),
                        });
                    }
                    f.extend_from_slice(r);
                }
                Some(f)
            }
        };
        Self::new(degree_u, degree_v, knots_u, knots_v, nu, nv, flat, w)
    }

    /// A tensor-product Bezier patch on `[0, 1] x [0, 1]` from its net `net[i][j]`
    /// (degrees `net.len() - 1` and `net[0].len() - 1`) and optional weights.
    ///
    /// ```
    /// use knotwork::nurbs::NurbsSurface3;
    /// use knotwork::math::DVec3;
    /// let net = vec![
    ///     vec![DVec3::ZERO, DVec3::new(0., 1., 0.)],
    ///     vec![DVec3::new(1., 0., 0.), DVec3::new(1., 1., 1.)],
    /// ];
    /// let s = NurbsSurface3::bezier_patch(&net, None).unwrap();
    /// assert_eq!(s.point(0.5, 0.5).unwrap(), DVec3::new(0.5, 0.5, 0.25));
    /// ```
    pub fn bezier_patch(net: &[Vec<H::Point>], weights: Option<&[Vec<f64>]>) -> Result<Self> {
        let nu = net.len();
        let nv = net.first().map_or(0, |r| r.len());
        let (p, q) = (nu.saturating_sub(1), nv.saturating_sub(1));
        let clamped01 = |d: usize| {
            let mut k = vec![0.0; d + 1];
            k.extend(std::iter::repeat_n(1.0, d + 1));
            k
        };
        Self::from_net(p, q, clamped01(p), clamped01(q), net, weights)
    }

    /// Builds a surface from a flat homogeneous net.
    pub fn from_homogeneous(
        degree_u: usize,
        degree_v: usize,
        knots_u: Vec<f64>,
        knots_v: Vec<f64>,
        count_u: usize,
        count_v: usize,
        points: Vec<H>,
    ) -> Result<Self> {
        let (knots_u, knots_v) = layout(
            (degree_u, knots_u, count_u),
            (degree_v, knots_v, count_v),
            points.len(),
        )?;
        check_homogeneous(&points, 0)?;
        Ok(NurbsSurface::from_parts(knots_u, knots_v, points))
    }

    pub(crate) fn from_parts(knots_u: KnotVector, knots_v: KnotVector, points: Vec<H>) -> Self {
        debug_assert_eq!(
            knots_u.control_point_count() * knots_v.control_point_count(),
            points.len()
        );
        NurbsSurface {
            knots_u,
            knots_v,
            points,
            cartesian: OnceLock::new(),
        }
    }

    /// The Cartesian net, row-major.
    pub fn cartesian_net(&self) -> &[H::Point] {
        self.cartesian
            .get_or_init(|| self.points.iter().map(|h| h.project()).collect())
    }

    /// Degree in u.
    pub fn degree_u(&self) -> usize {
        self.knots_u.degree()
    }
    /// Degree in v.
    pub fn degree_v(&self) -> usize {
        self.knots_v.degree()
    }
    /// Knot vector in u.
    pub fn knots_u(&self) -> &KnotVector {
        &self.knots_u
    }
    /// Knot vector in v.
    pub fn knots_v(&self) -> &KnotVector {
        &self.knots_v
    }
    /// Number of control points in u.
    pub fn count_u(&self) -> usize {
        self.knots_u.control_point_count()
    }
    /// Number of control points in v.
    pub fn count_v(&self) -> usize {
        self.knots_v.control_point_count()
    }
    /// The homogeneous net, row-major.
    pub fn homogeneous_points(&self) -> &[H] {
        &self.points
    }
    /// The Cartesian control point `(i, j)`.
    pub fn control_point(&self, i: usize, j: usize) -> H::Point {
        self.cartesian_net()[i * self.count_v() + j]
    }
    /// The weight of control point `(i, j)`.
    pub fn weight(&self, i: usize, j: usize) -> f64 {
        self.points[i * self.count_v() + j].weight()
    }
    /// True when some weight differs from 1.
    pub fn is_rational(&self) -> bool {
        self.points.iter().any(|h| h.weight() != 1.0)
    }
    /// The parameter domain `((u0, u1), (v0, v1))`.
    pub fn domain(&self) -> ((f64, f64), (f64, f64)) {
        (self.knots_u.domain(), self.knots_v.domain())
    }

    /// Checks that `(u, v)` lies in the knot domain.
    pub fn check_parameters(&self, u: f64, v: f64) -> Result<()> {
        self.knots_u
            .check_parameter(u)
            .map_err(|e| e.in_direction(Direction::U))?;
        self.knots_v
            .check_parameter(v)
            .map_err(|e| e.in_direction(Direction::V))
    }

    pub(crate) fn homogeneous_point(&self, u: f64, v: f64) -> H {
        let (p, q) = (self.degree_u(), self.degree_v());
        let nv = self.count_v();
        let su = self.knots_u.find_span(u);
        let sv = self.knots_v.find_span(v);
        let mut bu = [0.0; MAX_DEGREE + 1];
        let mut bv = [0.0; MAX_DEGREE + 1];
        basis_functions(self.knots_u.as_slice(), su, u, p, &mut bu);
        basis_functions(self.knots_v.as_slice(), sv, v, q, &mut bv);
        let mut s = H::ZERO;
        for k in 0..=p {
            let row = (su - p + k) * nv + sv - q;
            let mut t = H::ZERO;
            for l in 0..=q {
                t = t + self.points[row + l] * bv[l];
            }
            s = s + t * bu[k];
        }
        s
    }

    /// The point at `(u, v)` (The NURBS Book, A4.3).
    pub fn point(&self, u: f64, v: f64) -> Result<H::Point> {
        self.check_parameters(u, v)?;
        Ok(self.cartesian_point(u, v))
    }

    /// The point at `(u, v)`, which the caller has checked lies in the domain.
    pub(crate) fn cartesian_point(&self, u: f64, v: f64) -> H::Point {
        self.homogeneous_point(u, v).project()
    }

    /// Homogeneous partial derivatives up to total order `d` (A3.6) of the patch of the
    /// given knot spans: `out[k][l]` is `d^(k+l) A / du^k dv^l`.
    pub(crate) fn homogeneous_derivatives_in_spans(
        &self,
        u: f64,
        v: f64,
        d: usize,
        (su, sv): (usize, usize),
    ) -> Vec<Vec<H>> {
        let (p, q) = (self.degree_u(), self.degree_v());
        let nv = self.count_v();
        let du = d.min(p);
        let dv = d.min(q);
        let mut nu_d = derivative_table(du);
        let mut nv_d = derivative_table(dv);
        basis_derivatives(self.knots_u.as_slice(), su, u, p, du, &mut nu_d);
        basis_derivatives(self.knots_v.as_slice(), sv, v, q, dv, &mut nv_d);
        let mut out = vec![vec![H::ZERO; d + 1]; d + 1];
        let mut temp = vec![H::ZERO; q + 1];
        for k in 0..=du {
            for (s, t) in temp.iter_mut().enumerate() {
                let mut acc = H::ZERO;
                for r in 0..=p {
                    acc = acc + self.points[(su - p + r) * nv + sv - q + s] * nu_d[k][r];
                }
                *t = acc;
            }
            let dd = (d - k).min(dv);
            for l in 0..=dd {
                let mut acc = H::ZERO;
                for (s, t) in temp.iter().enumerate() {
                    acc = acc + *t * nv_d[l][s];
                }
                out[k][l] = acc;
            }
        }
        out
    }

    /// Partial derivatives up to total order `d` (A3.6 + A4.4): `out[k][l]` is
    /// `d^(k+l) S / du^k dv^l` for `k + l <= d` (entries beyond are zero).
    pub fn derivatives(&self, u: f64, v: f64, d: usize) -> Result<Vec<Vec<H::Point>>> {
        self.check_parameters(u, v)?;
        let spans = (self.knots_u.find_span(u), self.knots_v.find_span(v));
        Ok(self.derivatives_in_spans(u, v, d, spans))
    }

    /// Partial derivatives of the patch of knot spans `spans` at `(u, v)` (unchecked).
    pub(crate) fn derivatives_in_spans(
        &self,
        u: f64,
        v: f64,
        d: usize,
        spans: (usize, usize),
    ) -> Vec<Vec<H::Point>> {
        let a = self.homogeneous_derivatives_in_spans(u, v, d, spans);
        let w00 = a[0][0].weight();
        let mut skl = vec![vec![<H::Point as ControlPoint>::ZERO; d + 1]; d + 1];
        for k in 0..=d {
            for l in 0..=d - k {
                let mut v = a[k][l].weighted_part();
                for j in 1..=l {
                    v = v - skl[k][l - j] * (binomial(l, j) * a[0][j].weight());
                }
                for i in 1..=k {
                    v = v - skl[k - i][l] * (binomial(k, i) * a[i][0].weight());
                    let mut v2 = <H::Point as ControlPoint>::ZERO;
                    for j in 1..=l {
                        v2 = v2 + skl[k - i][l - j] * (binomial(l, j) * a[i][j].weight());
                    }
                    v = v - v2 * binomial(k, i);
                }
                skl[k][l] = v * (1.0 / w00);
            }
        }
        skl
    }

    /// Point and partial derivatives up to total order 2, `d[k][l] = d^(k+l) S / du^k dv^l`
    /// (`k + l <= 2`, other entries zero), with the parameters clamped into the domain and
    /// no allocation: the evaluation tessellation and projection run per sample.
    pub fn derivatives2_clamped(&self, u: f64, v: f64) -> [[H::Point; 3]; 3] {
        self.low_derivatives_clamped(u, v, 2)
    }

    /// Point and first partial derivatives (`d[0][0]`, `d[1][0]`, `d[0][1]`) as
    /// [`NurbsSurface::derivatives2_clamped`] gives them, the second ones left out.
    pub fn derivatives1_clamped(&self, u: f64, v: f64) -> [[H::Point; 3]; 3] {
        self.low_derivatives_clamped(u, v, 1)
    }

    fn low_derivatives_clamped(&self, u: f64, v: f64, order: usize) -> [[H::Point; 3]; 3] {
        let ((u0, u1), (v0, v1)) = self.domain();
        let (u, v) = (u.clamp(u0, u1), v.clamp(v0, v1));
        let spans = (self.knots_u.find_span(u), self.knots_v.find_span(v));
        let (p, q) = (self.degree_u(), self.degree_v());
        // bicubic (the common case of meshing) with the degrees and order known to the
        // compiler, so the loops unroll
        match (p, q, order) {
            (3, 3, 1) => self.derivatives2_with::<4>(u, v, spans, 3, 3, 1),
            (3, 3, 2) => self.derivatives2_with::<4>(u, v, spans, 3, 3, 2),
            _ if p < 8 && q < 8 => self.derivatives2_with::<8>(u, v, spans, p, q, order),
            _ => self.derivatives2_with::<{ MAX_DEGREE + 1 }>(u, v, spans, p, q, order),
        }
    }

    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn derivatives2_with<const M: usize>(
        &self,
        u: f64,
        v: f64,
        (su, sv): (usize, usize),
        p: usize,
        q: usize,
        order: usize,
    ) -> [[H::Point; 3]; 3] {
        let nv = self.count_v();
        let mut bu = [[0.0; M]; 3];
        let mut bv = [[0.0; M]; 3];
        basis_low_derivatives::<M>(self.knots_u.as_slice(), su, u, p, order, &mut bu);
        basis_low_derivatives::<M>(self.knots_v.as_slice(), sv, v, q, order, &mut bv);
        // homogeneous derivatives a[k][l], then the quotient rule (A4.4) for order <= 2
        let mut a = [[H::ZERO; 3]; 3];
        for r in 0..=p {
            let row = (su - p + r) * nv + sv - q;
            let mut t = [H::ZERO; 3];
            for s in 0..=q {
                let pt = self.points[row + s];
                for l in 0..=order {
                    t[l] = t[l] + pt * bv[l][s];
                }
            }
            for k in 0..=order {
                let b = bu[k][r];
                for l in 0..=order - k {
                    a[k][l] = a[k][l] + t[l] * b;
                }
            }
        }
        rational_low_derivatives(&a, order)
    }

    /// Maps every Cartesian control point through `f`, keeping weights (exact for affine maps).
    pub fn map_points(&self, f: impl Fn(H::Point) -> H::Point) -> Result<Self> {
        let cart: Vec<H::Point> = self.cartesian_net().iter().map(|&p| f(p)).collect();
        let w: Vec<f64> = self.points.iter().map(|h| h.weight()).collect();
        let pts = to_homogeneous(&cart, Some(&w))?;
        Ok(NurbsSurface {
            knots_u: self.knots_u.clone(),
            knots_v: self.knots_v.clone(),
            points: pts,
            cartesian: OnceLock::from(cart),
        })
    }

    /// Largest control point distance from the origin (a size for relative checks).
    pub fn size(&self) -> f64 {
        self.points
            .iter()
            .map(|h| h.project().norm())
            .fold(0.0, f64::max)
    }
}

impl NurbsSurface3 {
    /// The surface under the affine map `m` (exact, as for curves).
    pub fn transformed(&self, m: &glam::DAffine3) -> Result<Self> {
        self.map_points(|p| m.transform_point3(p))
    }

    /// The unit normal `S_u x S_v / |S_u x S_v|` at `(u, v)`; [`Error::SingularNormal`]
    /// where the partial derivatives are parallel (a pole or a cusp).
    pub fn normal(&self, u: f64, v: f64) -> Result<DVec3> {
        let d = self.derivatives(u, v, 1)?;
        let n = d[1][0].cross(d[0][1]);
        let len = n.length();
        if len <= f64::MIN_POSITIVE || !len.is_finite() {
            return Err(Error::SingularNormal { u, v });
        }
        Ok(n / len)
    }
}

/// Cartesian point and partial derivatives up to total order `order <= 2` from the
/// homogeneous ones `a[k][l] = d^(k+l) A / du^k dv^l` (the quotient rule, A4.4); entries
/// above the order are zero.
#[inline(always)]
pub(crate) fn rational_low_derivatives<H: Homogeneous>(
    a: &[[H; 3]; 3],
    order: usize,
) -> [[H::Point; 3]; 3] {
    let z = <H::Point as ControlPoint>::ZERO;
    let w = a[0][0].weight();
    let inv = 1.0 / w;
    let s00 = a[0][0].weighted_part() * inv;
    let s10 = (a[1][0].weighted_part() - s00 * a[1][0].weight()) * inv;
    let s01 = (a[0][1].weighted_part() - s00 * a[0][1].weight()) * inv;
    if order < 2 {
        return [[s00, s01, z], [s10, z, z], [z, z, z]];
    }
    let s20 =
        (a[2][0].weighted_part() - s10 * (2.0 * a[1][0].weight()) - s00 * a[2][0].weight()) * inv;
    let s02 =
        (a[0][2].weighted_part() - s01 * (2.0 * a[0][1].weight()) - s00 * a[0][2].weight()) * inv;
    let s11 = (a[1][1].weighted_part()
        - s10 * a[0][1].weight()
        - s01 * a[1][0].weight()
        - s00 * a[1][1].weight())
        * inv;
    [[s00, s01, s02], [s10, s11, z], [s20, z, z]]
}
