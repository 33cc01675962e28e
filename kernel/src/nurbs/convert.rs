//! The classic curve forms converted to exact NURBS: power basis, cubic Hermite (and
//! Hermite splines), Catmull-Rom splines, uniform cubic B-splines, the four-point form.

use super::curve::NurbsCurve;
use super::knots::KnotVector;
use crate::math::{binomial, ControlPoint, Homogeneous};
use crate::{Error, Result};

fn finite<P: ControlPoint>(pts: &[P]) -> Result<()> {
    match pts.iter().position(|p| !p.is_finite()) {
        Some(index) => Err(Error::PointNotFinite { index }),
        None => Ok(()),
    }
}

fn polynomial<H: Homogeneous>(
    knots: Vec<f64>,
    degree: usize,
    pts: Vec<H::Point>,
) -> Result<NurbsCurve<H>> {
    NurbsCurve::new(degree, knots, pts, None)
}

/// `C(u) = sum a_i u^i` on `[start, end]` as a Bezier-form NURBS curve of degree
/// `coefficients.len() - 1` (change of basis through the local parameter).
pub fn from_power_basis<H: Homogeneous>(
    coefficients: &[H::Point],
    start: f64,
    end: f64,
) -> Result<NurbsCurve<H>> {
    finite(coefficients)?;
    if coefficients.len() < 2 {
        return Err(Error::TooFewPoints {
            what: "power basis",
            min: 2,
            count: coefficients.len(),
        });
    }
    if !(start.is_finite() && end.is_finite() && end > start) {
        return Err(Error::EmptyDomain { start, end });
    }
    let n = coefficients.len() - 1;
    let h = end - start;
    // Coefficients in t = (u - start) / h: c_i = h^i sum_{j>=i} C(j, i) start^(j-i) a_j.
    let mut c = vec![<H::Point as ControlPoint>::ZERO; n + 1];
    for i in 0..=n {
        let mut acc = <H::Point as ControlPoint>::ZERO;
        for j in i..=n {
            acc = acc + coefficients[j] * (binomial(j, i) * start.powi((j - i) as i32));
        }
        c[i] = acc * h.powi(i as i32);
    }
    // Power to Bezier: P_k = sum_{i<=k} C(k, i) / C(n, i) c_i.
    let pts = (0..=n)
        .map(|k| {
            (0..=k).fold(<H::Point as ControlPoint>::ZERO, |acc, i| {
                acc + c[i] * (binomial(k, i) / binomial(n, i))
            })
        })
        .collect();
    let mut knots = vec![start; n + 1];
    knots.extend(std::iter::repeat_n(end, n + 1));
    polynomial(knots, n, pts)
}

/// The cubic Hermite segment on `[0, 1]` from `p0` with tangent `t0` to `p1` with tangent `t1`.
pub fn hermite<H: Homogeneous>(
    p0: H::Point,
    t0: H::Point,
    p1: H::Point,
    t1: H::Point,
) -> Result<NurbsCurve<H>> {
    hermite_spline(&[p0, p1], &[t0, t1], None)
}

/// A C1 piecewise cubic through `points` with the given `tangents` at them, at
/// `params` (default 0, 1, 2, ...), as a NURBS with double interior knots.
pub fn hermite_spline<H: Homogeneous>(
    points: &[H::Point],
    tangents: &[H::Point],
    params: Option<&[f64]>,
) -> Result<NurbsCurve<H>> {
    finite(points)?;
    finite(tangents)?;
    if points.len() < 2 {
        return Err(Error::TooFewPoints {
            what: "Hermite spline",
            min: 2,
            count: points.len(),
        });
    }
    if tangents.len() != points.len() {
        return Err(Error::LengthMismatch {
            what: "tangents",
            expected: points.len(),
            found: tangents.len(),
        });
    }
    let owned: Vec<f64>;
    let u = match params {
        Some(u) => {
            if u.len() != points.len() {
                return Err(Error::LengthMismatch {
                    what: "parameters",
                    expected: points.len(),
                    found: u.len(),
                });
            }
            u
        }
        None => {
            owned = (0..points.len()).map(|i| i as f64).collect();
            &owned
        }
    };
    let mut pts = vec![points[0]];
    let mut knots = vec![u[0]; 4];
    for i in 0..points.len() - 1 {
        let h = u[i + 1] - u[i];
        if !(h.is_finite() && h > 0.0) {
            return Err(Error::ParametersNotSorted {
                index: i + 1,
                previous: u[i],
                value: u[i + 1],
            });
        }
        // Bezier form of the Hermite segment: inner points at p +- h t / 3.
        pts.push(points[i] + tangents[i] * (h / 3.0));
        pts.push(points[i + 1] - tangents[i + 1] * (h / 3.0));
        pts.push(points[i + 1]);
        if i + 2 < points.len() {
            knots.extend([u[i + 1]; 3]);
        }
    }
    knots.extend([u[u.len() - 1]; 4]);
    // Triple interior knots hold each segment's Bezier points; the shared tangents make
    // the joint C1, so one copy of each is removable exactly (A5.8), leaving double knots.
    let mut c: NurbsCurve<H> = polynomial(knots, 3, pts)?;
    let tol = crate::math::Tolerance::new(1e-12 * c.size().max(1.0))?;
    for &t in &u[1..u.len() - 1] {
        if let Ok((d, _)) = c.remove_knot(t, 1, tol) {
            c = d;
        }
    }
    Ok(c)
}

/// The uniform Catmull-Rom spline through `points[1..n-1]` (tangent at `P_i` is
/// `(P_{i+1} - P_{i-1}) / 2`), one segment per consecutive pair, on `[0, n - 3]`.
pub fn catmull_rom<H: Homogeneous>(points: &[H::Point]) -> Result<NurbsCurve<H>> {
    finite(points)?;
    if points.len() < 4 {
        return Err(Error::TooFewPoints {
            what: "Catmull-Rom spline",
            min: 4,
            count: points.len(),
        });
    }
    let inner = &points[1..points.len() - 1];
    let tangents: Vec<H::Point> = (1..points.len() - 1)
        .map(|i| (points[i + 1] - points[i - 1]) * 0.5)
        .collect();
    hermite_spline(inner, &tangents, None)
}

/// The uniform cubic B-spline with control points `points` (knots 0, 1, 2, ...,
/// unclamped; it does not interpolate its ends), as NURBS on `[0, n - 3]`.
pub fn uniform_cubic_bspline<H: Homogeneous>(points: &[H::Point]) -> Result<NurbsCurve<H>> {
    finite(points)?;
    if points.len() < 4 {
        return Err(Error::TooFewPoints {
            what: "uniform cubic B-spline",
            min: 4,
            count: points.len(),
        });
    }
    let knots: Vec<f64> = (0..points.len() + 4).map(|i| i as f64 - 3.0).collect();
    NurbsCurve::new(3, knots, points.to_vec(), None)
}

/// The cubic through four points at parameters 0, 1/3, 2/3, 1 (the four-point form).
pub fn four_point<H: Homogeneous>(points: [H::Point; 4]) -> Result<NurbsCurve<H>> {
    finite(&points)?;
    let [p0, p1, p2, p3] = points;
    // B(1/3) = (8 P0 + 12 B1 + 6 B2 + P3) / 27, B(2/3) = (P0 + 6 B1 + 12 B2 + 8 P3) / 27.
    let q1 = p1 * 27.0 - p0 * 8.0 - p3;
    let q2 = p2 * 27.0 - p0 - p3 * 8.0;
    let b1 = (q1 * 2.0 - q2) * (1.0 / 18.0);
    let b2 = (q2 * 2.0 - q1) * (1.0 / 18.0);
    polynomial(
        vec![0., 0., 0., 0., 1., 1., 1., 1.],
        3,
        vec![p0, b1, b2, p3],
    )
}

/// Knots for a clamped vector on `[a, b]` (private helper for fitting).
pub(crate) fn clamped(degree: usize, interior: &[f64], a: f64, b: f64) -> Result<KnotVector> {
    let mut k = vec![a; degree + 1];
    k.extend_from_slice(interior);
    k.extend(std::iter::repeat_n(b, degree + 1));
    KnotVector::new(k, degree)
}
