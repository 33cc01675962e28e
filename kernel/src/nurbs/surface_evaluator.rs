//! Many-point surface evaluation over a parameter box: each knot span's patch in the box
//! is converted once to a polynomial in two local parameters (Taylor form about the
//! patch's middle, homogeneous, as [`CurveEvaluator`](super::CurveEvaluator) does for a
//! curve's spans), then evaluated by Horner's rule in v and then in u. An evaluation
//! needs no basis functions, so none of their divisions: meshing and projection
//! evaluate one face's surface thousands of times.

use super::basis::{basis_derivatives, derivative_table, MAX_DEGREE};
use super::surface::{rational_low_derivatives, NurbsSurface};
use crate::math::Homogeneous;

/// Evaluates a surface at many parameters, with every span polynomial over a parameter
/// box made up front (so it can be shared between threads); parameters outside the box
/// are evaluated by the surface itself.
///
/// ```
/// use knotwork::nurbs::NurbsSurface3;
/// use knotwork::math::DVec3;
/// let net = vec![DVec3::ZERO, DVec3::Y, DVec3::X, DVec3::new(1.0, 1.0, 1.0)];
/// let k = vec![0.0, 0.0, 1.0, 1.0];
/// let s = NurbsSurface3::new(1, 1, k.clone(), k, 2, 2, net, None).unwrap();
/// let ev = s.evaluator_over((0.0, 1.0), (0.0, 1.0));
/// let d = ev.derivatives1_clamped(0.5, 0.5);
/// assert!((d[0][0] - DVec3::new(0.5, 0.5, 0.25)).length() < 1e-15);
/// ```
pub struct SurfaceEvaluator<'a, H: Homogeneous> {
    surface: &'a NurbsSurface<H>,
    domain: ((f64, f64), (f64, f64)),
    /// The first span index held in u and in v, and how many are held in each.
    first: (usize, usize),
    count: (usize, usize),
    /// Per span (row-major, u outer): the middle `(u, v)` and the reciprocal widths;
    /// an empty span (a repeated knot) is never looked up.
    frames: Vec<[f64; 4]>,
    /// Per span, `(p + 1)(q + 1)` Taylor coefficients in `t = (u - mid) / width`:
    /// `coef[k * (q + 1) + l] = d^(k+l) A / du^k dv^l (mid) wu^k wv^l / (k! l!)`.
    coef: Vec<H>,
}

impl<H: Homogeneous> NurbsSurface<H> {
    /// An evaluator for many evaluations in the parameter box `u.0..u.1` x `v.0..v.1`
    /// (clamped into the domain): [`SurfaceEvaluator`].
    pub fn evaluator_over(&self, u: (f64, f64), v: (f64, f64)) -> SurfaceEvaluator<'_, H> {
        SurfaceEvaluator::new(self, u, v)
    }
}

impl<'a, H: Homogeneous> SurfaceEvaluator<'a, H> {
    fn new(surface: &'a NurbsSurface<H>, u: (f64, f64), v: (f64, f64)) -> Self {
        let ((u0, u1), (v0, v1)) = surface.domain();
        let clamp = |x: f64, a: f64, b: f64| if x.is_nan() { a } else { x.clamp(a, b) };
        let (ua, ub) = (clamp(u.0.min(u.1), u0, u1), clamp(u.0.max(u.1), u0, u1));
        let (va, vb) = (clamp(v.0.min(v.1), v0, v1), clamp(v.0.max(v.1), v0, v1));
        let first = (surface.knots_u.find_span(ua), surface.knots_v.find_span(va));
        let last = (surface.knots_u.find_span(ub), surface.knots_v.find_span(vb));
        let count = (last.0 + 1 - first.0, last.1 + 1 - first.1);
        let (p, q) = (surface.degree_u(), surface.degree_v());
        let mut ev = SurfaceEvaluator {
            surface,
            domain: surface.domain(),
            first,
            count,
            frames: Vec::with_capacity(count.0 * count.1),
            coef: Vec::with_capacity(count.0 * count.1 * (p + 1) * (q + 1)),
        };
        for su in first.0..=last.0 {
            for sv in first.1..=last.1 {
                ev.push_span(su, sv);
            }
        }
        ev
    }

    /// Converts the span `(su, sv)` (A2.3's basis derivatives at its middle, contracted
    /// with its control points, scaled to the local parameters).
    fn push_span(&mut self, su: usize, sv: usize) {
        let s = self.surface;
        let (ku, kv) = (s.knots_u.as_slice(), s.knots_v.as_slice());
        let (p, q) = (s.degree_u(), s.degree_v());
        let (wu, wv) = (ku[su + 1] - ku[su], kv[sv + 1] - kv[sv]);
        if wu <= 0.0 || wv <= 0.0 {
            self.frames.push([f64::NAN; 4]);
            self.coef
                .extend(std::iter::repeat_n(H::ZERO, (p + 1) * (q + 1)));
            return;
        }
        let (mu, mv) = (0.5 * (ku[su] + ku[su + 1]), 0.5 * (kv[sv] + kv[sv + 1]));
        let mut du = derivative_table(p);
        let mut dv = derivative_table(q);
        basis_derivatives(ku, su, mu, p, p, &mut du);
        basis_derivatives(kv, sv, mv, q, q, &mut dv);
        // the Taylor factors w^k / k!
        let factors = |n: usize, w: f64| {
            let mut f = [1.0; MAX_DEGREE + 1];
            for k in 1..=n {
                f[k] = f[k - 1] * w / k as f64;
            }
            f
        };
        let (fu, fv) = (factors(p, wu), factors(q, wv));
        let nv = s.count_v();
        // rows[r][l]: the v-derivative l of row r of the span's net
        let mut rows = vec![H::ZERO; (p + 1) * (q + 1)];
        for r in 0..=p {
            let net = &s.points[(su - p + r) * nv + sv - q..][..=q];
            for l in 0..=q {
                let mut t = H::ZERO;
                for (c, &b) in net.iter().zip(&dv[l]) {
                    t = t + *c * b;
                }
                rows[r * (q + 1) + l] = t;
            }
        }
        for k in 0..=p {
            for l in 0..=q {
                let mut t = H::ZERO;
                for r in 0..=p {
                    t = t + rows[r * (q + 1) + l] * du[k][r];
                }
                self.coef.push(t * (fu[k] * fv[l]));
            }
        }
        self.frames.push([mu, mv, 1.0 / wu, 1.0 / wv]);
    }

    /// Point and partial derivatives up to total order 2, as
    /// [`NurbsSurface::derivatives2_clamped`] gives them.
    pub fn derivatives2_clamped(&self, u: f64, v: f64) -> [[H::Point; 3]; 3] {
        self.low_derivatives::<2>(u, v)
            .unwrap_or_else(|| self.surface.derivatives2_clamped(u, v))
    }

    /// Point and first partial derivatives, as
    /// [`NurbsSurface::derivatives1_clamped`] gives them.
    pub fn derivatives1_clamped(&self, u: f64, v: f64) -> [[H::Point; 3]; 3] {
        self.low_derivatives::<1>(u, v)
            .unwrap_or_else(|| self.surface.derivatives1_clamped(u, v))
    }

    /// The derivatives up to total order `ORDER` from the span polynomial, or `None`
    /// outside the box.
    #[inline]
    fn low_derivatives<const ORDER: usize>(&self, u: f64, v: f64) -> Option<[[H::Point; 3]; 3]> {
        let s = self.surface;
        let ((u0, u1), (v0, v1)) = self.domain;
        let (u, v) = (u.clamp(u0, u1), v.clamp(v0, v1));
        let iu = s.knots_u.find_span(u).checked_sub(self.first.0)?;
        let iv = s.knots_v.find_span(v).checked_sub(self.first.1)?;
        if iu >= self.count.0 || iv >= self.count.1 {
            return None;
        }
        let span = iu * self.count.1 + iv;
        let [mu, mv, iwu, iwv] = self.frames[span];
        let (tu, tv) = ((u - mu) * iwu, (v - mv) * iwv);
        let (p, q) = (s.degree_u(), s.degree_v());
        let n = (p + 1) * (q + 1);
        let coef = &self.coef[span * n..][..n];
        // bicubic (the common case) with the degrees known to the compiler
        let a = if p == 3 && q == 3 {
            horner2::<H, 4, ORDER>(coef, 3, 3, tu, tv)
        } else {
            horner2::<H, { MAX_DEGREE + 1 }, ORDER>(coef, p, q, tu, tv)
        };
        // from the local parameters' derivatives to the surface's
        let mut a = a;
        for (k, row) in a.iter_mut().enumerate() {
            for (l, d) in row.iter_mut().enumerate() {
                if k + l <= ORDER {
                    *d = *d * (iwu.powi(k as i32) * iwv.powi(l as i32));
                }
            }
        }
        Some(rational_low_derivatives(&a, ORDER))
    }
}

/// Horner's rule with derivatives up to `ORDER` in `tv` along each row of coefficients,
/// then in `tu` across the rows: `a[k][l] = d^(k+l) / dtu^k dtv^l` of the polynomial.
#[inline(always)]
fn horner2<H: Homogeneous, const M: usize, const ORDER: usize>(
    coef: &[H],
    p: usize,
    q: usize,
    tu: f64,
    tv: f64,
) -> [[H; 3]; 3] {
    let z = H::ZERO;
    // value and derivatives of one polynomial (coefficients `c`, lowest first) at `t`
    let with_derivatives = |c: &mut dyn Iterator<Item = H>, t: f64| {
        let (mut b0, mut b1, mut b2) = (z, z, z);
        for c in c {
            if ORDER >= 2 {
                b2 = b2 * t + b1;
            }
            b1 = b1 * t + b0;
            b0 = b0 * t + c;
        }
        [b0, b1, b2 * 2.0]
    };
    let mut rows = [[z; 3]; M];
    for (k, row) in rows.iter_mut().enumerate().take(p + 1) {
        let c = &coef[k * (q + 1)..][..=q];
        *row = with_derivatives(&mut c.iter().rev().copied(), tv);
    }
    let mut a = [[z; 3]; 3];
    for l in 0..=ORDER {
        let d = with_derivatives(&mut rows[..=p].iter().rev().map(|r| r[l]), tu);
        for (k, dk) in d.into_iter().enumerate().take(ORDER + 1 - l) {
            a[k][l] = dk;
        }
    }
    a
}

#[cfg(test)]
mod tests {
    use crate::math::DVec3;
    use crate::nurbs::NurbsSurface3;

    use crate::math::stream::Stream;

    /// Clamped knots for `count` points of degree `p`, some interior knots repeated.
    fn knots(s: &mut Stream, p: usize, count: usize) -> Vec<f64> {
        let mut k = vec![0.0; p + 1];
        let mut t = 0.0;
        let mut run = 0;
        for _ in 0..count - p - 1 {
            if run == p || t == 0.0 || s.next() > 0.2 {
                t += 0.05 + s.next();
                run = 0;
            }
            run += 1;
            k.push(t);
        }
        let end = t + 0.05 + s.next();
        k.extend(std::iter::repeat_n(end, p + 1));
        k
    }

    #[test]
    fn the_span_polynomials_give_the_de_boor_derivatives() {
        let mut s = Stream(11);
        let mut compared = 0;
        for case in 0..200 {
            let (p, q) = (1 + case % 5, 1 + (case / 5) % 4);
            let (nu, nv) = (p + 1 + case % 6, q + 1 + (case / 3) % 5);
            let (ku, kv) = (knots(&mut s, p, nu), knots(&mut s, q, nv));
            let net: Vec<DVec3> = (0..nu * nv)
                .map(|_| DVec3::new(s.next(), s.next(), s.next()) * 10.0)
                .collect();
            let weights = (case % 2 == 0).then(|| (0..nu * nv).map(|_| 0.3 + s.next()).collect());
            let surface = NurbsSurface3::new(p, q, ku, kv, nu, nv, net, weights).unwrap();
            let ((u0, u1), (v0, v1)) = surface.domain();
            // a box covering part of the domain; parameters inside, outside and past it
            let bu = (
                u0 + 0.3 * (u1 - u0) * s.next(),
                u1 - 0.3 * (u1 - u0) * s.next(),
            );
            let bv = (
                v0 + 0.3 * (v1 - v0) * s.next(),
                v1 - 0.3 * (v1 - v0) * s.next(),
            );
            let ev = surface.evaluator_over(bu, bv);
            for _ in 0..40 {
                let u = u0 - 0.1 + (u1 - u0 + 0.2) * s.next();
                let v = v0 - 0.1 + (v1 - v0 + 0.2) * s.next();
                let exact = surface.derivatives2_clamped(u, v);
                let fast = ev.derivatives2_clamped(u, v);
                let first = ev.derivatives1_clamped(u, v);
                let scale = exact
                    .iter()
                    .flatten()
                    .map(|d| d.length())
                    .fold(1.0, f64::max);
                for k in 0..3 {
                    for l in 0..3 - k {
                        let e = (fast[k][l] - exact[k][l]).length();
                        assert!(e <= 1e-13 * scale, "case {case} ({u}, {v}) d{k}{l}: {e}");
                    }
                }
                for (k, l) in [(0, 0), (1, 0), (0, 1)] {
                    assert_eq!(first[k][l], fast[k][l], "case {case}: d{k}{l}");
                }
                compared += 1;
            }
        }
        assert_eq!(compared, 8000);
    }
}
