//! Many-point curve evaluation: each knot span's piece is converted once to a polynomial
//! in a local parameter (Taylor form about the span's midpoint, homogeneous), then
//! evaluated by Horner's rule. Sorted parameters touch each span once.

use super::basis::{basis_derivatives, derivative_table};
use super::curve::{rational_derivatives, NurbsCurve};
use crate::math::{ControlPoint, Homogeneous};
use crate::Result;

/// Evaluates a curve at many parameters, caching the current span's polynomial.
///
/// ```
/// use knotwork::nurbs::NurbsCurve3;
/// use knotwork::math::DVec3;
/// let c = NurbsCurve3::new(1, vec![0., 0., 1., 1.], vec![DVec3::ZERO, DVec3::X], None).unwrap();
/// let mut ev = c.evaluator();
/// assert_eq!(ev.point(0.25).unwrap(), DVec3::new(0.25, 0., 0.));
/// ```
pub struct CurveEvaluator<'a, H: Homogeneous> {
    curve: &'a NurbsCurve<H>,
    span: usize,
    lo: f64,
    hi: f64,
    mid: f64,
    inv_h: f64,
    /// Taylor coefficients in the local parameter `t = (u - mid) / h`:
    /// `coef[j] = A^(j)(mid) h^j / j!`.
    coef: Vec<H>,
    /// Coefficients of the first and second derivative in `u` as polynomials in `t`.
    d1: Vec<H>,
    d2: Vec<H>,
}

impl<'a, H: Homogeneous> CurveEvaluator<'a, H> {
    pub(crate) fn new(curve: &'a NurbsCurve<H>) -> Self {
        let p = curve.degree();
        let mut ev = CurveEvaluator {
            curve,
            span: usize::MAX,
            lo: f64::INFINITY,
            hi: f64::NEG_INFINITY,
            mid: 0.0,
            inv_h: 0.0,
            coef: vec![H::ZERO; p + 1],
            d1: vec![H::ZERO; p.max(1)],
            d2: vec![H::ZERO; p.saturating_sub(1).max(1)],
        };
        let (a, _) = curve.domain();
        ev.load(curve.knots.find_span(a));
        ev
    }

    fn load(&mut self, span: usize) {
        let c = self.curve;
        let p = c.degree();
        let k = c.knots.as_slice();
        let (lo, hi) = (k[span], k[span + 1]);
        let h = hi - lo;
        let mid = 0.5 * (lo + hi);
        let mut ders = derivative_table(p);
        basis_derivatives(k, span, mid, p, p, &mut ders);
        let mut scale = 1.0;
        for (j, row) in ders.iter().enumerate() {
            let mut a = H::ZERO;
            for i in 0..=p {
                a = a + c.points[span - p + i] * row[i];
            }
            if j > 0 {
                scale *= h / j as f64;
            }
            self.coef[j] = a * scale;
        }
        let ih = 1.0 / h;
        for j in 0..p {
            self.d1[j] = self.coef[j + 1] * ((j + 1) as f64 * ih);
        }
        self.d2.iter_mut().for_each(|c| *c = H::ZERO);
        for j in 0..p.saturating_sub(1) {
            self.d2[j] = self.coef[j + 2] * (((j + 1) * (j + 2)) as f64 * ih * ih);
        }
        self.span = span;
        self.lo = lo;
        self.hi = hi;
        self.mid = mid;
        self.inv_h = 1.0 / h;
    }

    #[inline(always)]
    fn local(&mut self, u: f64) -> f64 {
        if !(u >= self.lo && u < self.hi) {
            let s = self.curve.knots.find_span(u);
            if s != self.span {
                self.load(s);
            }
        }
        (u - self.mid) * self.inv_h
    }

    /// The homogeneous point at `u`, without a domain check (the span is clamped).
    #[inline]
    pub fn homogeneous_point(&mut self, u: f64) -> H {
        let t = self.local(u);
        horner(&self.coef, t)
    }

    /// The point at `u`, without a domain check: a parameter outside the domain
    /// extrapolates the end span's polynomial.
    #[inline]
    pub fn point_unchecked(&mut self, u: f64) -> H::Point {
        self.homogeneous_point(u).project()
    }

    /// The point at `u`.
    pub fn point(&mut self, u: f64) -> Result<H::Point> {
        self.curve.knots.check_parameter(u)?;
        Ok(self.point_unchecked(u))
    }

    /// Point, first and second derivative at `u`, without a domain check.
    #[inline(always)]
    pub fn d2_unchecked(&mut self, u: f64) -> [H::Point; 3] {
        let t = self.local(u);
        // Three independent Horner chains (value, first, second derivative).
        rational_d2([
            horner(&self.coef, t),
            horner(&self.d1, t),
            horner(&self.d2, t),
        ])
    }

    /// Point, first and second derivative at `u`.
    pub fn d2(&mut self, u: f64) -> Result<[H::Point; 3]> {
        self.curve.knots.check_parameter(u)?;
        Ok(self.d2_unchecked(u))
    }

    /// Length of the run of parameters from `us[0]` that fall in the current span
    /// (loading the span of `us[0]` first).
    #[inline]
    fn run_length(&mut self, us: &[f64]) -> usize {
        self.local(us[0]);
        let (lo, hi) = (self.lo, self.hi);
        let last_span = self.hi >= self.curve.domain().1;
        us.iter()
            .position(|&u| !(u >= lo && (u < hi || last_span)))
            .unwrap_or(us.len())
    }

    /// Points at every parameter of `us` into `out` (same length), without domain checks.
    /// Runs of parameters in one span are evaluated in a tight loop the compiler
    /// vectorizes across points.
    pub fn points_into(&mut self, us: &[f64], out: &mut [H::Point]) {
        let mut i = 0;
        while i < us.len() {
            let n = self.run_length(&us[i..]).max(1);
            let (mid, ih) = (self.mid, self.inv_h);
            let (us, out) = (&us[i..i + n], &mut out[i..i + n]);
            match self.coef.len() - 1 {
                1 => points_kernel::<H, 2>(&self.coef, mid, ih, us, out),
                2 => points_kernel::<H, 3>(&self.coef, mid, ih, us, out),
                3 => points_kernel::<H, 4>(&self.coef, mid, ih, us, out),
                4 => points_kernel::<H, 5>(&self.coef, mid, ih, us, out),
                5 => points_kernel::<H, 6>(&self.coef, mid, ih, us, out),
                _ => {
                    for (o, &u) in out.iter_mut().zip(us) {
                        *o = horner(&self.coef, (u - mid) * ih).project();
                    }
                }
            }
            i += n;
        }
    }

    /// Point, first and second derivative at every parameter of `us` into `out`, without
    /// domain checks (see [`CurveEvaluator::points_into`]).
    pub fn d2_into(&mut self, us: &[f64], out: &mut [[H::Point; 3]]) {
        let mut i = 0;
        while i < us.len() {
            let n = self.run_length(&us[i..]).max(1);
            let (mid, ih) = (self.mid, self.inv_h);
            let (us, out) = (&us[i..i + n], &mut out[i..i + n]);
            let c = [&self.coef[..], &self.d1[..], &self.d2[..]];
            match self.coef.len() - 1 {
                2 => d2_kernel::<H, 3>(c, mid, ih, us, out),
                3 => d2_kernel::<H, 4>(c, mid, ih, us, out),
                4 => d2_kernel::<H, 5>(c, mid, ih, us, out),
                5 => d2_kernel::<H, 6>(c, mid, ih, us, out),
                _ => {
                    for (o, &u) in out.iter_mut().zip(us) {
                        let t = (u - mid) * ih;
                        *o = rational_d2([horner(c[0], t), horner(c[1], t), horner(c[2], t)]);
                    }
                }
            }
            i += n;
        }
    }

    /// Derivatives up to order `n` at `u` from the span polynomial.
    pub fn derivatives(&mut self, u: f64, n: usize) -> Result<Vec<H::Point>> {
        self.curve.knots.check_parameter(u)?;
        let t = self.local(u);
        let c = &self.coef;
        let p = c.len() - 1;
        // k-th derivative of sum c_j t^j is sum_{j>=k} c_j j!/(j-k)! t^(j-k), times h^-k.
        let mut hd = Vec::with_capacity(n + 1);
        let mut ihk = 1.0;
        for k in 0..=n {
            let mut r = H::ZERO;
            if k <= p {
                for j in (k..=p).rev() {
                    let mut f = 1.0;
                    for m in (j - k + 1)..=j {
                        f *= m as f64;
                    }
                    r = r * t + c[j] * f;
                }
            }
            hd.push(r * ihk);
            ihk *= self.inv_h;
        }
        let mut out = Vec::with_capacity(n + 1);
        rational_derivatives(&hd, &mut out);
        Ok(out)
    }
}

#[inline(always)]
fn horner<H: Homogeneous>(c: &[H], t: f64) -> H {
    let mut r = c[c.len() - 1];
    for j in (0..c.len() - 1).rev() {
        r = r * t + c[j];
    }
    r
}

/// Cartesian point, first and second derivative from homogeneous ones (A4.2, order 2).
#[inline(always)]
fn rational_d2<H: Homogeneous>(h: [H; 3]) -> [H::Point; 3] {
    let inv_w = 1.0 / h[0].weight();
    let c0 = h[0].weighted_part() * inv_w;
    let c1 = (h[1].weighted_part() - c0 * h[1].weight()) * inv_w;
    let c2 = (h[2].weighted_part() - c1 * (2.0 * h[1].weight()) - c0 * h[2].weight()) * inv_w;
    [c0, c1, c2]
}

/// Coefficients by coordinate: `soa[d][j]` is coordinate `d` of coefficient `j`.
#[inline(always)]
fn by_coordinate<H: Homogeneous, const N: usize>(c: &[H]) -> [[f64; N]; 4] {
    let mut soa = [[0.0; N]; 4];
    for (j, h) in c.iter().enumerate().take(N) {
        for (d, row) in soa.iter_mut().enumerate().take(H::DIM) {
            row[j] = h.coord(d);
        }
    }
    soa
}

/// Horner on one coordinate with a degree known at compile time.
#[inline(always)]
fn horner_n<const N: usize>(c: &[f64; N], t: f64) -> f64 {
    horner_len(c, N, t)
}

/// Horner on the first `len` coefficients (`len` a compile-time constant after inlining).
#[inline(always)]
fn horner_len<const N: usize>(c: &[f64; N], len: usize, t: f64) -> f64 {
    let mut r = c[len - 1];
    for j in (0..len - 1).rev() {
        r = r * t + c[j];
    }
    r
}

/// Points per block of [`d2_kernel`].
const D2_BLOCK: usize = 128;

/// Point, first and second derivative of one span for degree `N - 1 >= 2`, straight-line
/// per point so the loop vectorizes across points. A block of points is evaluated into
/// one array per derivative order, then copied out point by point: stored in place,
/// each of the nine coordinates of a point's three vectors is scattered (the vectorized
/// loop's lanes are points 72 bytes apart), which costs more than the arithmetic; three
/// arrays of points are stored without scatters.
#[inline(always)]
fn d2_kernel<H: Homogeneous, const N: usize>(
    c: [&[H]; 3],
    mid: f64,
    ih: f64,
    us: &[f64],
    out: &mut [[H::Point; 3]],
) {
    let s0 = by_coordinate::<H, N>(c[0]);
    let s1 = by_coordinate::<H, N>(c[1]);
    let s2 = by_coordinate::<H, N>(c[2]);
    let wd = H::DIM - 1;
    let z = <H::Point as ControlPoint>::ZERO;
    // per derivative order, the block's values
    let mut buf = [[z; D2_BLOCK]; 3];
    for (us, out) in us.chunks(D2_BLOCK).zip(out.chunks_mut(D2_BLOCK)) {
        for (k, &u) in us.iter().enumerate() {
            let t = (u - mid) * ih;
            let w0 = horner_len(&s0[wd], N, t);
            let w1 = horner_len(&s1[wd], N - 1, t);
            let w2 = horner_len(&s2[wd], N - 2, t);
            let inv_w = 1.0 / w0;
            let mut r = [[0.0; 4]; 3];
            for d in 0..wd {
                let a0 = horner_len(&s0[d], N, t);
                let a1 = horner_len(&s1[d], N - 1, t);
                let a2 = horner_len(&s2[d], N - 2, t);
                let c0 = a0 * inv_w;
                let c1 = (a1 - c0 * w1) * inv_w;
                let c2 = (a2 - c1 * (2.0 * w1) - c0 * w2) * inv_w;
                r[0][d] = c0;
                r[1][d] = c1;
                r[2][d] = c2;
            }
            buf[0][k] = <H::Point as ControlPoint>::from_coords(&r[0][..wd]);
            buf[1][k] = <H::Point as ControlPoint>::from_coords(&r[1][..wd]);
            buf[2][k] = <H::Point as ControlPoint>::from_coords(&r[2][..wd]);
        }
        for (k, o) in out.iter_mut().enumerate() {
            *o = [buf[0][k], buf[1][k], buf[2][k]];
        }
    }
}

/// Points of one span for `N - 1` = degree; straight-line per point so the loop
/// vectorizes across points.
#[inline(always)]
fn points_kernel<H: Homogeneous, const N: usize>(
    coef: &[H],
    mid: f64,
    ih: f64,
    us: &[f64],
    out: &mut [H::Point],
) {
    let soa = by_coordinate::<H, N>(coef);
    let wd = H::DIM - 1;
    for (o, &u) in out.iter_mut().zip(us) {
        let t = (u - mid) * ih;
        let inv_w = 1.0 / horner_n(&soa[wd], t);
        let mut c = [0.0; 4];
        for d in 0..wd {
            c[d] = horner_n(&soa[d], t) * inv_w;
        }
        *o = <H::Point as ControlPoint>::from_coords(&c[..wd]);
    }
}
