//! The quadratic error function of dual contouring: the point closest, in the least
//! squares sense, to the tangent planes at a cell's crossings (Ju et al. 2002), solved
//! about the crossings' mass point with small eigenvalues dropped (Lindstrom's
//! regularization), so a flat patch gets the mass point moved onto its plane, a crease
//! a point on the crease line nearest the mass point, and a corner the corner.

use crate::math::DVec3;
use nalgebra::{Matrix3, Vector3};

/// Eigenvalues of the normal matrix below this fraction of the largest are dropped: only
/// directions the planes leave undetermined (along a crease, across a flat patch).
const RELATIVE_EIGENVALUE: f64 = 1e-4;

/// The fallback's cutoff: planes within about 18 degrees of each other count as one.
const NEARLY_PARALLEL: f64 = 0.1;

/// Tangent planes accumulated for one vertex.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Qef {
    points: [DVec3; 12],
    normals: [DVec3; 12],
    count: usize,
}

impl Qef {
    /// Adds the tangent plane through `p` with unit normal `n`.
    pub(crate) fn add(&mut self, p: DVec3, n: DVec3) {
        if self.count < 12 {
            self.points[self.count] = p;
            self.normals[self.count] = n;
            self.count += 1;
        }
    }

    /// The mass point of the crossings.
    pub(crate) fn mass_point(&self) -> DVec3 {
        let k = self.count.max(1) as f64;
        self.points[..self.count].iter().copied().sum::<DVec3>() / k
    }

    /// The mean of the normals, normalized (`fallback` where they cancel).
    pub(crate) fn normal(&self, fallback: DVec3) -> DVec3 {
        let n: DVec3 = self.normals[..self.count].iter().copied().sum();
        let n = n.normalize_or_zero();
        if n == DVec3::ZERO {
            fallback
        } else {
            n
        }
    }

    /// The minimizer and whether it lies in the box `[lo, hi]` (the cell). Where it
    /// does not (nearly parallel planes near a corner of the cell), the planes whose
    /// normals barely differ are taken as one, which keeps the point near the crossings;
    /// either way the point returned is in the box.
    pub(crate) fn solve(&self, lo: DVec3, hi: DVec3) -> (DVec3, bool) {
        let m = self.mass_point();
        let mut a = Matrix3::zeros();
        let mut rhs = Vector3::zeros();
        for (p, n) in self.points[..self.count]
            .iter()
            .zip(&self.normals[..self.count])
        {
            let nv = Vector3::new(n.x, n.y, n.z);
            a += nv * nv.transpose();
            rhs += nv * n.dot(*p - m);
        }
        let eig = a.symmetric_eigen();
        let top = eig.eigenvalues.iter().copied().fold(0.0, f64::max);
        if top.is_nan() || top <= 0.0 || !top.is_finite() {
            return (m.clamp(lo, hi), false);
        }
        let solve = |cutoff: f64| {
            let mut x = Vector3::zeros();
            for k in 0..3 {
                let l = eig.eigenvalues[k];
                if l > cutoff * top {
                    let v = eig.eigenvectors.column(k);
                    x += v * (v.dot(&rhs) / l);
                }
            }
            m + DVec3::new(x.x, x.y, x.z)
        };
        let margin = 1e-9 * (hi - lo).max_element();
        let p = solve(RELATIVE_EIGENVALUE);
        let inside = |p: DVec3| {
            p.is_finite()
                && p.cmpge(lo - DVec3::splat(margin)).all()
                && p.cmple(hi + DVec3::splat(margin)).all()
        };
        if inside(p) {
            return (p.clamp(lo, hi), true);
        }
        let p = solve(NEARLY_PARALLEL);
        if p.is_finite() {
            (p.clamp(lo, hi), false)
        } else {
            (m.clamp(lo, hi), false)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn three_planes_meet_in_their_corner_and_one_plane_takes_the_mass_point_onto_it() {
        let corner = DVec3::new(0.3, 0.6, 0.45);
        let mut q = Qef::default();
        for (p, n) in [
            (DVec3::new(0.3, 0.1, 0.2), DVec3::X),
            (DVec3::new(0.9, 0.6, 0.7), DVec3::Y),
            (DVec3::new(0.1, 0.2, 0.45), DVec3::Z),
        ] {
            q.add(p, n);
        }
        let (x, _) = q.solve(DVec3::ZERO, DVec3::ONE);
        assert!((x - corner).length() < 1e-12, "{x}");

        let mut flat = Qef::default();
        flat.add(DVec3::new(0.2, 0.1, 0.5), DVec3::Z);
        flat.add(DVec3::new(0.8, 0.3, 0.5), DVec3::Z);
        flat.add(DVec3::new(0.5, 0.9, 0.5), DVec3::Z);
        let (x, _) = flat.solve(DVec3::ZERO, DVec3::ONE);
        assert!(
            (x - DVec3::new(0.5, 13.0 / 30.0, 0.5)).length() < 1e-12,
            "{x}"
        );
    }

    #[test]
    fn the_vertex_stays_in_its_cell() {
        let mut q = Qef::default();
        // Two nearly parallel planes whose line lies far outside the unit cell.
        q.add(DVec3::new(0.5, 0.5, 0.5), DVec3::new(1.0, 0.0, 0.0));
        q.add(
            DVec3::new(0.6, 0.5, 0.5),
            DVec3::new(1.0, 0.4, 0.0).normalize(),
        );
        let (x, _) = q.solve(DVec3::ZERO, DVec3::ONE);
        assert!(
            x.cmpge(DVec3::ZERO).all() && x.cmple(DVec3::ONE).all(),
            "{x}"
        );
    }
}
