//! The plane the face is triangulated in: its parameters stretched per axis, piecewise
//! linearly, so rows of points become near-isotropic; plus a slight shear.

use super::*;

/// A monotone piecewise-linear map of one parameter axis: breakpoints `t` to `c`.
#[derive(Debug, Clone)]
pub(super) struct AxisMap {
    t: Vec<f64>,
    c: Vec<f64>,
    /// Where in `c` to start looking for a value, by equal steps of `c`: refinement
    /// unmaps a point per measured edge and triangle, and a bisection costs its
    /// mispredicted branches or its chain of loads.
    near: Vec<u32>,
    near_scale: f64,
    /// Per segment `k - 1 .. k`, `dt / dc` (zero where `c` does not move).
    slope: Vec<f64>,
}

/// Steps of [`AxisMap::near`] per breakpoint.
const NEAR_PER_BREAKPOINT: usize = 2;

impl AxisMap {
    fn new(t: Vec<f64>, c: Vec<f64>) -> Self {
        let n = c.len();
        let (lo, hi) = (c[0], c[n - 1]);
        let steps = NEAR_PER_BREAKPOINT * n;
        let near_scale = if hi > lo {
            steps as f64 / (hi - lo)
        } else {
            0.0
        };
        let near = (0..steps)
            .map(|b| c.partition_point(|&x| x < lo + b as f64 / near_scale) as u32)
            .collect();
        let slope = (1..n)
            .map(|k| {
                let dc = c[k] - c[k - 1];
                if dc > 0.0 {
                    (t[k] - t[k - 1]) / dc
                } else {
                    0.0
                }
            })
            .collect();
        AxisMap {
            t,
            c,
            near,
            near_scale,
            slope,
        }
    }

    pub(super) fn identity() -> Self {
        AxisMap::new(vec![0.0, 1.0], vec![0.0, 1.0])
    }

    /// `c.partition_point(|&x| x < y)`, walked to from the nearest step (exact whatever
    /// the step's rounding: the walk goes either way).
    fn segment_of(&self, y: f64) -> usize {
        let c = &self.c;
        let step = ((y - c[0]) * self.near_scale).clamp(0.0, (self.near.len() - 1) as f64);
        // NaN casts to step 0, and the walk leaves it where a bisection would
        let mut k = self.near[step as usize] as usize;
        while k > 0 && c[k - 1].partial_cmp(&y) != Some(std::cmp::Ordering::Less) {
            k -= 1;
        }
        while k < c.len() && c[k] < y {
            k += 1;
        }
        k
    }

    /// The inverse of [`AxisMap::map`] (the map is increasing).
    pub(super) fn unmap(&self, y: f64) -> f64 {
        let n = self.c.len();
        let k = self.segment_of(y).clamp(1, n - 1);
        self.t[k - 1] + self.slope[k - 1] * (y - self.c[k - 1])
    }

    pub(super) fn map(&self, x: f64) -> f64 {
        let n = self.t.len();
        let k = self.t.partition_point(|&t| t < x).clamp(1, n - 1);
        let (t0, t1) = (self.t[k - 1], self.t[k]);
        let (c0, c1) = (self.c[k - 1], self.c[k]);
        if t1 > t0 {
            c0 + (c1 - c0) * (x - t0) / (t1 - t0)
        } else {
            c0
        }
    }
}

/// The plane the triangulation runs in: each parameter axis stretched so that the
/// sample spacing the surface needs (along and across rows) is as close to the same in
/// both directions as a separable map allows (their ratio fitted as a product of a
/// function of u and one of v). Delaunay triangles of the rows are then well shaped; in
/// raw uv, a sphere's rows near the poles are so stretched that Delaunay would connect
/// every other row. Axis-aligned boundaries (seams, poles, iso-curves) stay straight.
#[derive(Debug, Clone)]
pub(super) struct PlaneMap {
    pub(super) u: AxisMap,
    pub(super) v: AxisMap,
}

/// A slight shear of the triangulation plane: rows of points straight above each other
/// (a cylinder's two rims) make every four of them cocircular, which sends Delaunay's
/// in-circle test to exact arithmetic; sheared, the rectangles are parallelograms with a
/// clear shorter diagonal. Straight lines stay straight.
pub(super) const SHEAR: f64 = 0.0625;

/// How far (natural log) the fitted anisotropy may stray from its mean: the map stays
/// finite at poles, where the ratio goes to zero.
pub(super) const ANISOTROPY_LOG_CAP: f64 = 3.0;

impl PlaneMap {
    pub(super) fn identity() -> Self {
        PlaneMap {
            u: AxisMap::identity(),
            v: AxisMap::identity(),
        }
    }

    /// Whether each axis is stretched by one factor (straight lines stay straight).
    pub(super) fn is_linear(&self) -> bool {
        self.u.t.len() <= 2 && self.v.t.len() <= 2
    }

    /// The map with each axis stretched uniformly over its range as this one stretches
    /// it overall.
    pub(super) fn linear(&self) -> Self {
        let ends = |a: &AxisMap| {
            let (n, m) = (a.t.len() - 1, a.c.len() - 1);
            AxisMap::new(vec![a.t[0], a.t[n]], vec![a.c[0], a.c[m]])
        };
        PlaneMap {
            u: ends(&self.u),
            v: ends(&self.v),
        }
    }

    pub(super) fn map(&self, uv: DVec2) -> Point2<f64> {
        let (x, y) = (self.u.map(uv.x), self.v.map(uv.y));
        // spade refuses coordinates nearer zero than 2^-142 (a boundary point off an axis
        // by rounding): they are zero
        let flush = |c: f64| {
            if c.abs() < spade::MIN_ALLOWED_VALUE {
                0.0
            } else {
                c
            }
        };
        Point2::new(flush(x + SHEAR * y), flush(y))
    }

    pub(super) fn unmap(&self, p: Point2<f64>) -> DVec2 {
        DVec2::new(self.u.unmap(p.x - SHEAR * p.y), self.v.unmap(p.y))
    }

    /// From sample densities (per unit parameter, along u and along v) at `us x vs`
    /// (`speeds[j][i]` at `(us[i], vs[j])`).
    pub(super) fn fit(us: &[f64], vs: &[f64], speeds: &[Vec<(f64, f64)>]) -> Self {
        let (nu, nv) = (us.len(), vs.len());
        let mut logr = vec![vec![0.0; nu]; nv];
        let mut sum = 0.0;
        let mut count = 0usize;
        for j in 0..nv {
            for i in 0..nu {
                let (su, sv) = speeds[j][i];
                let r = (su.max(1e-300) / sv.max(1e-300)).ln();
                if r.is_finite() {
                    logr[j][i] = r;
                    sum += r;
                    count += 1;
                }
            }
        }
        if count == 0 {
            return PlaneMap::identity();
        }
        let mean = sum / count as f64;
        for row in logr.iter_mut() {
            for x in row.iter_mut() {
                *x = (*x - mean).clamp(-ANISOTROPY_LOG_CAP, ANISOTROPY_LOG_CAP);
            }
        }
        // log(|S_u|/|S_v|) - mean ~ a(u) - b(v): stretch u by e^{mean/2 + ...}
        let a: Vec<f64> = (0..nu)
            .map(|i| (0..nv).map(|j| logr[j][i]).sum::<f64>() / nv as f64)
            .collect();
        let b: Vec<f64> = (0..nv)
            .map(|j| -(logr[j].iter().sum::<f64>() / nu as f64))
            .collect();
        let half = 0.5 * mean;
        let du: Vec<f64> = a.iter().map(|&x| (x + half).exp()).collect();
        let dv: Vec<f64> = b.iter().map(|&x| (x - half).exp()).collect();
        PlaneMap {
            u: AxisMap::new(us.to_vec(), cumulative(us, &du)),
            v: AxisMap::new(vs.to_vec(), cumulative(vs, &dv)),
        }
    }
}
