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

/// Tangent planes accumulated for one vertex, as the sums of the normal equations
/// (so the planes of several cells merge by addition), taken about an origin near them
/// so that the sums keep their precision.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Qef {
    origin: DVec3,
    /// The upper triangle of `Σ n nᵀ`: xx, xy, xz, yy, yz, zz.
    ata: [f64; 6],
    /// `Σ n (n · p)`.
    atb: DVec3,
    /// `Σ (n · p)²`.
    btb: f64,
    mass: DVec3,
    normals: DVec3,
    count: u32,
}

impl Qef {
    /// No planes yet, their points to be taken about `origin`.
    pub(crate) fn about(origin: DVec3) -> Qef {
        Qef {
            origin,
            ..Qef::default()
        }
    }

    /// Adds the tangent plane through `p` with unit normal `n`.
    pub(crate) fn add(&mut self, p: DVec3, n: DVec3) {
        let q = p - self.origin;
        let d = n.dot(q);
        let a = &mut self.ata;
        a[0] += n.x * n.x;
        a[1] += n.x * n.y;
        a[2] += n.x * n.z;
        a[3] += n.y * n.y;
        a[4] += n.y * n.z;
        a[5] += n.z * n.z;
        self.atb += n * d;
        self.btb += d * d;
        self.mass += q;
        self.normals += n;
        self.count += 1;
    }

    /// Adds the planes of `other`, taken about the same origin.
    pub(crate) fn merge(&mut self, other: &Qef) {
        debug_assert!(self.origin == other.origin);
        for (a, b) in self.ata.iter_mut().zip(other.ata) {
            *a += b;
        }
        self.atb += other.atb;
        self.btb += other.btb;
        self.mass += other.mass;
        self.normals += other.normals;
        self.count += other.count;
    }

    /// How many planes there are.
    pub(crate) fn count(&self) -> u32 {
        self.count
    }

    fn mass_relative(&self) -> DVec3 {
        self.mass / self.count.max(1) as f64
    }

    /// The mean of the normals, normalized (`fallback` where they cancel).
    pub(crate) fn normal(&self, fallback: DVec3) -> DVec3 {
        let n = self.normals.normalize_or_zero();
        if n == DVec3::ZERO {
            fallback
        } else {
            n
        }
    }

    fn matrix(&self) -> Matrix3<f64> {
        let a = &self.ata;
        Matrix3::new(a[0], a[1], a[2], a[1], a[3], a[4], a[2], a[4], a[5])
    }

    /// The sum of the squared distances from `x` to the planes.
    pub(crate) fn error(&self, x: DVec3) -> f64 {
        let q = x - self.origin;
        let qv = Vector3::new(q.x, q.y, q.z);
        let e = qv.dot(&(self.matrix() * qv)) - 2.0 * q.dot(self.atb) + self.btb;
        e.max(0.0)
    }

    /// The minimizer and whether it lies in the box `[lo, hi]` (the cell). Where it
    /// does not (nearly parallel planes near a corner of the cell), the planes whose
    /// normals barely differ are taken as one, which keeps the point near the crossings;
    /// either way the point returned is in the box.
    pub(crate) fn solve(&self, lo: DVec3, hi: DVec3) -> (DVec3, bool) {
        let m = self.mass_relative();
        let a = self.matrix();
        let rhs =
            Vector3::new(self.atb.x, self.atb.y, self.atb.z) - a * Vector3::new(m.x, m.y, m.z);
        let m = self.origin + m;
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

    #[test]
    fn merged_planes_are_the_planes_added_together_and_the_error_is_their_squared_distance() {
        let origin = DVec3::new(10.0, 20.0, 30.0);
        let planes = [
            (DVec3::new(10.3, 20.1, 30.2), DVec3::X),
            (DVec3::new(10.9, 20.6, 30.7), DVec3::Y),
            (DVec3::new(10.1, 20.2, 30.45), DVec3::Z),
        ];
        let (mut all, mut first, mut rest) =
            (Qef::about(origin), Qef::about(origin), Qef::about(origin));
        for (k, &(p, n)) in planes.iter().enumerate() {
            all.add(p, n);
            if k == 0 {
                first.add(p, n)
            } else {
                rest.add(p, n)
            }
        }
        first.merge(&rest);
        let lo = origin;
        let hi = origin + DVec3::ONE;
        let (a, b) = (all.solve(lo, hi), first.solve(lo, hi));
        assert!(a.1 && b.1 && (a.0 - b.0).length() < 1e-12, "{a:?} {b:?}");
        assert!(all.error(a.0) < 1e-24, "{}", all.error(a.0));
        // 0.1 off the x plane, 0.2 off the z plane.
        let off = a.0 + DVec3::new(0.1, 0.0, -0.2);
        assert!(
            (first.error(off) - 0.05).abs() < 1e-12,
            "{}",
            first.error(off)
        );
        assert_eq!(first.count(), 3);
    }
}
