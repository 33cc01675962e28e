//! Knot and degree operations on surfaces, in u or v. Each runs the curve algorithm once
//! with whole rows (or columns) of the control net as its "points".

use super::blocks::{transpose, Blocks};
use super::clamp::clamp;
use super::curve::NurbsCurve;
use super::elevate::elevate_degree;
use super::insert::{insert_knot, span_and_multiplicity};
use super::knots::KnotVector;
use super::refine::refine_knots;
use super::remove::{homogeneous_tolerance, remove_knot};
use super::split::split;
use super::surface::NurbsSurface;
use crate::math::{Homogeneous, Tolerance};
use crate::{Direction, Error, Result};

impl<H: Homogeneous> NurbsSurface<H> {
    /// The net as blocks along `dir`: for u, block i is row i (all v points); for v the
    /// net is transposed so block j is column j.
    fn blocks_along(&self, dir: Direction) -> Blocks<H> {
        match dir {
            Direction::U => Blocks::from_vec(self.points.clone(), self.count_v()),
            Direction::V => Blocks::from_vec(
                transpose(&self.points, self.count_u(), self.count_v()),
                self.count_u(),
            ),
        }
    }

    fn rebuild(&self, dir: Direction, knots: KnotVector, b: Blocks<H>) -> Self {
        match dir {
            Direction::U => NurbsSurface::from_parts(knots, self.knots_v.clone(), b.data),
            Direction::V => {
                let nv = knots.control_point_count();
                let data = transpose(&b.data, nv, self.count_u());
                NurbsSurface::from_parts(self.knots_u.clone(), knots, data)
            }
        }
    }

    fn knots_along(&self, dir: Direction) -> &KnotVector {
        match dir {
            Direction::U => &self.knots_u,
            Direction::V => &self.knots_v,
        }
    }

    /// The iso-parametric curve at `t` of direction `dir`: fixed u for `Direction::U` (a
    /// curve in v), fixed v for `Direction::V` (a curve in u). The blocks along `dir`
    /// are combined with that direction's basis functions at `t`.
    pub fn iso_curve(&self, dir: Direction, t: f64) -> Result<NurbsCurve<H>> {
        let kv = self.knots_along(dir);
        kv.check_parameter(t).map_err(|e| e.in_direction(dir))?;
        let p = kv.degree();
        let s = kv.find_span(t);
        let mut b = [0.0; super::basis::MAX_DEGREE + 1];
        super::basis::basis_functions(kv.as_slice(), s, t, p, &mut b);
        let blocks = self.blocks_along(dir);
        let mut pts = vec![H::ZERO; blocks.width];
        for k in 0..=p {
            for (q, c) in pts.iter_mut().zip(blocks.block(s - p + k)) {
                *q = *q + *c * b[k];
            }
        }
        let other = match dir {
            Direction::U => self.knots_v.clone(),
            Direction::V => self.knots_u.clone(),
        };
        Ok(NurbsCurve::from_parts(other, pts))
    }

    /// Inserts the knot `t` `times` times in direction `dir` (A5.3 by A5.1 on rows).
    pub fn insert_knot(&self, dir: Direction, t: f64, times: usize) -> Result<Self> {
        let kv = self.knots_along(dir);
        let (k, b) = insert_knot(
            kv.degree(),
            kv.as_slice(),
            &self.blocks_along(dir),
            t,
            times,
        )
        .map_err(|e| e.in_direction(dir))?;
        let k = KnotVector::new(k, kv.degree()).map_err(|e| e.in_direction(dir))?;
        Ok(self.rebuild(dir, k, b))
    }

    /// Inserts the sorted knots `x` in direction `dir` (A5.5 by A5.4 on rows).
    pub fn refine_knots(&self, dir: Direction, x: &[f64]) -> Result<Self> {
        let kv = self.knots_along(dir);
        let (k, b) = refine_knots(kv.degree(), kv.as_slice(), &self.blocks_along(dir), x)
            .map_err(|e| e.in_direction(dir))?;
        Ok(self.rebuild(dir, k, b))
    }

    /// The same surface clamped in both directions (end knots of multiplicity `p + 1`).
    pub fn clamped(&self) -> Result<Self> {
        let mut s = self.clone();
        for dir in [Direction::U, Direction::V] {
            let kv = s.knots_along(dir);
            if !kv.is_clamped() {
                let (k, b) = clamp(kv.degree(), kv.as_slice(), &s.blocks_along(dir))
                    .map_err(|e| e.in_direction(dir))?;
                let k = KnotVector::new(k, kv.degree()).map_err(|e| e.in_direction(dir))?;
                s = s.rebuild(dir, k, b);
            }
        }
        Ok(s)
    }

    /// Raises the degree in direction `dir` by `by` (A5.10 by A5.9 on rows); an
    /// unclamped surface is clamped first.
    pub fn elevate_degree(&self, dir: Direction, by: usize) -> Result<Self> {
        let kv = self.knots_along(dir);
        let p = kv.degree();
        super::curve::check_degree(p + by).map_err(|e| e.in_direction(dir))?;
        let c = if kv.is_clamped() {
            self.clone()
        } else {
            self.clamped()?
        };
        let kv = c.knots_along(dir);
        let (k, b) = elevate_degree(p, kv.as_slice(), &c.blocks_along(dir), by);
        let k = KnotVector::new(k, p + by).map_err(|e| e.in_direction(dir))?;
        Ok(c.rebuild(dir, k, b))
    }

    /// Removes the interior knot `t` in direction `dir` up to `times` times while no
    /// point of the surface moves more than `tolerance`.
    pub fn remove_knot(
        &self,
        dir: Direction,
        t: f64,
        times: usize,
        tolerance: Tolerance,
    ) -> Result<(Self, usize)> {
        let kv = self.knots_along(dir);
        let (a, b) = kv.domain();
        let (r, s) = span_and_multiplicity(kv.as_slice(), t);
        if !(t > a && t < b) || s == 0 {
            return Err(Error::NotAnInteriorKnot { value: t }.in_direction(dir));
        }
        let tol = homogeneous_tolerance(&self.points, tolerance.get());
        let (n, k, bl) = remove_knot(
            kv.degree(),
            kv.as_slice(),
            &self.blocks_along(dir),
            t,
            r,
            s,
            times.min(s),
            tol,
        );
        if n == 0 {
            return Err(Error::KnotRemovalFailed {
                value: t,
                requested: times,
                removed: 0,
                tolerance: tolerance.get(),
            }
            .in_direction(dir));
        }
        let k = KnotVector::new(k, kv.degree()).map_err(|e| e.in_direction(dir))?;
        Ok((self.rebuild(dir, k, bl), n))
    }

    /// Splits at the interior parameter `t` of direction `dir` into two surfaces.
    pub fn split(&self, dir: Direction, t: f64) -> Result<(Self, Self)> {
        let kv = self.knots_along(dir);
        let ((lk, l), (rk, r)) =
            split(kv.degree(), kv, &self.blocks_along(dir), t).map_err(|e| e.in_direction(dir))?;
        Ok((self.rebuild(dir, lk, l), self.rebuild(dir, rk, r)))
    }

    /// The surface with direction `dir` reversed.
    pub fn reversed(&self, dir: Direction) -> Self {
        let kv = self.knots_along(dir);
        let (a, b) = kv.domain();
        let k: Vec<f64> = kv.as_slice().iter().rev().map(|&x| a + b - x).collect();
        let mut bl = self.blocks_along(dir);
        let w = bl.width;
        let n = bl.count();
        let mut data = Vec::with_capacity(bl.data.len());
        for i in (0..n).rev() {
            data.extend_from_slice(&bl.data[i * w..(i + 1) * w]);
        }
        bl.data = data;
        // Reversal keeps every gap and multiplicity of a valid vector.
        self.rebuild(dir, KnotVector::from_trusted(k, kv.degree()), bl)
    }

    /// The surface with both directions swapped (u becomes v).
    pub fn transposed(&self) -> Self {
        NurbsSurface::from_parts(
            self.knots_v.clone(),
            self.knots_u.clone(),
            transpose(&self.points, self.count_u(), self.count_v()),
        )
    }

    /// Reparametrizes direction `dir` onto `[start, end]`.
    pub fn reparametrized(&self, dir: Direction, start: f64, end: f64) -> Result<Self> {
        let kv = self.knots_along(dir);
        let c = NurbsCurve::<H>::from_parts(kv.clone(), vec![H::ZERO; kv.control_point_count()]);
        let k = c
            .reparametrized(start, end)
            .map_err(|e| e.in_direction(dir))?
            .knots
            .clone();
        Ok(match dir {
            Direction::U => NurbsSurface::from_parts(k, self.knots_v.clone(), self.points.clone()),
            Direction::V => NurbsSurface::from_parts(self.knots_u.clone(), k, self.points.clone()),
        })
    }

    /// The Bezier patches of the surface, row-major by span (u outer, v inner).
    pub fn bezier_patches(&self) -> Result<Vec<Self>> {
        let mut s = self.clamped()?;
        for dir in [Direction::U, Direction::V] {
            let kv = s.knots_along(dir).clone();
            let p = kv.degree();
            let (a, b) = kv.domain();
            let mut x = Vec::new();
            for (v, m) in kv.distinct() {
                if v > a && v < b && m < p {
                    x.extend(std::iter::repeat_n(v, p - m));
                }
            }
            s = s.refine_knots(dir, &x)?;
        }
        let (p, q) = (s.degree_u(), s.degree_v());
        let (ku, kv) = (s.knots_u.as_slice(), s.knots_v.as_slice());
        let nv = s.count_v();
        // As for curves: the patch on spans (a, b) has control points a-p..=a x b-q..=b.
        let spans = |k: &[f64], d: usize| -> Vec<usize> {
            (d..k.len() - d - 1).filter(|&i| k[i + 1] > k[i]).collect()
        };
        let mut out = Vec::new();
        for a in spans(ku, p) {
            for b in spans(kv, q) {
                let mut pts = Vec::with_capacity((p + 1) * (q + 1));
                for i in a - p..=a {
                    pts.extend_from_slice(&s.points[i * nv + b - q..=i * nv + b]);
                }
                let mut pk = vec![ku[a]; p + 1];
                pk.extend(std::iter::repeat_n(ku[a + 1], p + 1));
                let mut qk = vec![kv[b]; q + 1];
                qk.extend(std::iter::repeat_n(kv[b + 1], q + 1));
                out.push(NurbsSurface::from_parts(
                    KnotVector::new(pk, p)?,
                    KnotVector::new(qk, q)?,
                    pts,
                ));
            }
        }
        Ok(out)
    }
}
