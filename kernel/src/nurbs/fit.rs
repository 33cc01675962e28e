//! Curves through or near data points: global interpolation (The NURBS Book, A9.1) and
//! least-squares approximation with fixed end points (A9.7), with the error measured.

use super::convert::clamped;
use super::curve::NurbsCurve;
use super::knots::KnotVector;
use crate::math::{solve_banded, solve_dense, ControlPoint, Homogeneous};
use crate::{Error, Result};

/// Interpolation systems up to this size are solved dense with pivoting; larger ones
/// by the banded elimination, whose cost is linear in the size rather than cubic.
const DENSE_MAX: usize = 256;

/// How data points are assigned parameters (The NURBS Book, sec. 9.2.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Parametrization {
    /// Equally spaced.
    Uniform,
    /// Proportional to chord length (eq. 9.5).
    ChordLength,
    /// Proportional to the square root of chord length (eq. 9.6).
    Centripetal,
}

/// How far a fitted curve is from its data.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitReport {
    /// Largest distance from a data point to the curve at the point's parameter.
    pub max_error: f64,
    /// Root mean square of those distances.
    pub rms_error: f64,
}

fn check_points<P: ControlPoint>(what: &'static str, pts: &[P], min: usize) -> Result<()> {
    if pts.len() < min {
        return Err(Error::TooFewPoints {
            what,
            min,
            count: pts.len(),
        });
    }
    if let Some(index) = pts.iter().position(|p| !p.is_finite()) {
        return Err(Error::PointNotFinite { index });
    }
    Ok(())
}

/// Parameters in `[0, 1]` for the data points.
pub fn parameters<P: ControlPoint>(points: &[P], method: Parametrization) -> Result<Vec<f64>> {
    let n = points.len();
    if n < 2 {
        return Err(Error::TooFewPoints {
            what: "parametrization",
            min: 2,
            count: n,
        });
    }
    let gaps: Vec<f64> = match method {
        Parametrization::Uniform => vec![1.0; n - 1],
        Parametrization::ChordLength | Parametrization::Centripetal => {
            let mut g = Vec::with_capacity(n - 1);
            for i in 1..n {
                let d = (points[i] - points[i - 1]).norm();
                if d == 0.0 {
                    return Err(Error::CoincidentPoints {
                        first: i - 1,
                        second: i,
                    });
                }
                g.push(if method == Parametrization::Centripetal {
                    d.sqrt()
                } else {
                    d
                });
            }
            g
        }
    };
    let total: f64 = gaps.iter().sum();
    let mut u = Vec::with_capacity(n);
    u.push(0.0);
    let mut acc = 0.0;
    for g in &gaps[..n - 2] {
        acc += g;
        u.push(acc / total);
    }
    u.push(1.0);
    Ok(u)
}

/// The `p + 1` basis functions that do not vanish at `u` and the index of the first.
fn basis_run(knots: &[f64], p: usize, u: f64) -> (usize, [f64; super::basis::MAX_DEGREE + 1]) {
    let span = super::knots::find_span(knots, p, u);
    let mut n = [0.0; super::basis::MAX_DEGREE + 1];
    super::basis::basis_functions(knots, span, u, p, &mut n);
    (span - p, n)
}

fn basis_row(knots: &[f64], p: usize, u: f64, count: usize) -> Vec<f64> {
    let (first, n) = basis_run(knots, p, u);
    let mut row = vec![0.0; count];
    row[first..=first + p].copy_from_slice(&n[..=p]);
    row
}

fn report<H: Homogeneous>(c: &NurbsCurve<H>, pts: &[H::Point], u: &[f64]) -> FitReport {
    let mut max: f64 = 0.0;
    let mut sq = 0.0;
    for (p, &t) in pts.iter().zip(u) {
        let d = (c.homogeneous_point(t).project() - *p).norm();
        max = max.max(d);
        sq += d * d;
    }
    FitReport {
        max_error: max,
        rms_error: (sq / pts.len() as f64).sqrt(),
    }
}

/// Control points of the spline with knot vector `knots` that takes the value `data[k]`
/// at `params[k]` (the collocation system of A9.1, one dense pivoted solve for all
/// coordinates). Works in any control-point space, so homogeneous data interpolates
/// rational sections (skinning).
pub fn interpolate_points<P: ControlPoint>(
    data: &[P],
    params: &[f64],
    knots: &KnotVector,
) -> Result<Vec<P>> {
    let n = knots.control_point_count();
    if data.len() != n || params.len() != n {
        return Err(Error::LengthMismatch {
            what: "interpolation data",
            expected: n,
            found: data.len().min(params.len()),
        });
    }
    for &t in params {
        knots.check_parameter(t)?;
    }
    let p = knots.degree();
    let rhs: Vec<Vec<f64>> = (0..P::DIM)
        .map(|d| data.iter().map(|q| q.coord(d)).collect())
        .collect();
    let x = if n <= DENSE_MAX {
        let mut a = Vec::with_capacity(n * n);
        for &t in params {
            a.extend(basis_row(knots.as_slice(), p, t, n));
        }
        solve_dense("spline interpolation", n, &a, &rhs)?
    } else {
        let (mut first, mut rows) = (Vec::with_capacity(n), Vec::with_capacity(n));
        for &t in params {
            let (f, b) = basis_run(knots.as_slice(), p, t);
            first.push(f);
            rows.push(b[..=p].to_vec());
        }
        solve_banded("spline interpolation", &first, &rows, &rhs)?
    };
    Ok((0..n)
        .map(|i| {
            let c: Vec<f64> = (0..P::DIM).map(|d| x[d][i]).collect();
            P::from_coords(&c)
        })
        .collect())
}

/// Knots for interpolation at `params` by averaging (The NURBS Book, eq. 9.8), clamped on
/// `[params[0], params[n-1]]`.
pub fn averaged_knots(params: &[f64], degree: usize) -> Result<KnotVector> {
    let n = params.len();
    if n < degree + 1 {
        return Err(Error::TooFewPoints {
            what: "knot averaging",
            min: degree + 1,
            count: n,
        });
    }
    let interior: Vec<f64> = (1..n - degree)
        .map(|j| params[j..j + degree].iter().sum::<f64>() / degree as f64)
        .collect();
    clamped(degree, &interior, params[0], params[n - 1])
}

/// The degree-`degree` curve through every point (A9.1): parameters by `method`, knots
/// by averaging (eq. 9.8), one dense pivoted solve for all coordinates.
pub fn interpolate<H: Homogeneous>(
    points: &[H::Point],
    degree: usize,
    method: Parametrization,
) -> Result<NurbsCurve<H>> {
    super::curve::check_degree(degree)?;
    check_points("interpolation", points, degree + 1)?;
    let n = points.len();
    let u = parameters(points, method)?;
    let interior: Vec<f64> = (1..n - degree)
        .map(|j| u[j..j + degree].iter().sum::<f64>() / degree as f64)
        .collect();
    let kv = clamped(degree, &interior, 0.0, 1.0)?;
    let mut a = Vec::with_capacity(n * n);
    for &t in &u {
        a.extend(basis_row(kv.as_slice(), degree, t, n));
    }
    let dim = <H::Point as ControlPoint>::DIM;
    let rhs: Vec<Vec<f64>> = (0..dim)
        .map(|d| points.iter().map(|p| p.coord(d)).collect())
        .collect();
    let x = solve_dense("curve interpolation", n, &a, &rhs)?;
    let cps: Vec<H::Point> = (0..n)
        .map(|i| {
            let c: Vec<f64> = (0..dim).map(|d| x[d][i]).collect();
            <H::Point as ControlPoint>::from_coords(&c)
        })
        .collect();
    NurbsCurve::new(degree, kv.as_slice().to_vec(), cps, None)
}

/// A curve of `count` control points near the data, through the first and last point,
/// minimizing the sum of squared distances at the data parameters (A9.7; knots by
/// eq. 9.69). Returns the curve and its measured error.
pub fn fit_least_squares<H: Homogeneous>(
    points: &[H::Point],
    degree: usize,
    count: usize,
    method: Parametrization,
) -> Result<(NurbsCurve<H>, FitReport)> {
    super::curve::check_degree(degree)?;
    if count < degree + 1 {
        return Err(Error::TooFewControlPoints { degree, count });
    }
    check_points("least-squares fit", points, count + 1)?;
    let m = points.len() - 1;
    let n = count - 1;
    let u = parameters(points, method)?;
    let d = (m + 1) as f64 / (n - degree + 1) as f64;
    let interior: Vec<f64> = (1..=n - degree)
        .map(|j| {
            let jd = j as f64 * d;
            let i = jd.floor() as usize;
            let alpha = jd - i as f64;
            (1.0 - alpha) * u[i - 1] + alpha * u[i]
        })
        .collect();
    let kv = clamped(degree, &interior, 0.0, 1.0)?;
    let k = kv.as_slice();
    let q0 = points[0];
    let qm = points[m];
    let dim = <H::Point as ControlPoint>::DIM;
    if n == 1 {
        let c = NurbsCurve::new(degree, k.to_vec(), vec![q0, qm], None)?;
        let r = report(&c, points, &u);
        return Ok((c, r));
    }
    // Unknowns P_1..P_{n-1}; rows for data points 1..m-1 (eq. 9.63-9.67).
    let unknowns = n - 1;
    let rows: Vec<Vec<f64>> = (1..m).map(|i| basis_row(k, degree, u[i], n + 1)).collect();
    let mut ntn = vec![0.0; unknowns * unknowns];
    let mut rhs = vec![vec![0.0; unknowns]; dim];
    for (r, row) in rows.iter().enumerate() {
        let i = r + 1;
        let rk = points[i] - q0 * row[0] - qm * row[n];
        for a in 0..unknowns {
            let na = row[a + 1];
            if na == 0.0 {
                continue;
            }
            for b in 0..unknowns {
                ntn[a * unknowns + b] += na * row[b + 1];
            }
            for (dd, r) in rhs.iter_mut().enumerate() {
                r[a] += na * rk.coord(dd);
            }
        }
    }
    let x = solve_dense("least-squares fit", unknowns, &ntn, &rhs)?;
    let mut cps = vec![q0];
    for i in 0..unknowns {
        let c: Vec<f64> = (0..dim).map(|dd| x[dd][i]).collect();
        cps.push(<H::Point as ControlPoint>::from_coords(&c));
    }
    cps.push(qm);
    let c = NurbsCurve::new(degree, k.to_vec(), cps, None)?;
    let r = report(&c, points, &u);
    Ok((c, r))
}
