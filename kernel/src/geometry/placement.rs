//! Rigid placements: the motion that carries one frame onto another (how an assembly
//! puts a part where it belongs, STEP's `ITEM_DEFINED_TRANSFORMATION`).

use super::Frame;
use crate::math::DVec3;

/// The rigid motion taking frame `from` onto frame `to`: a point with coordinates
/// `(a, b, c)` in `from` goes to the point with those coordinates in `to`. Both frames
/// are right-handed and orthonormal, so it is a rotation and a translation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placement {
    from: Frame,
    to: Frame,
}

impl Placement {
    /// The motion carrying `from` onto `to`.
    pub fn new(from: Frame, to: Frame) -> Self {
        Placement { from, to }
    }

    /// No motion.
    pub const IDENTITY: Placement = Placement {
        from: Frame::WORLD,
        to: Frame::WORLD,
    };

    /// First `self`, then `then`.
    pub fn then(&self, then: &Placement) -> Placement {
        let f = &self.from;
        // the frame `from` of the whole is `self.from`; it lands where `then` takes
        // `self.to`'s image of it
        let image = |p: DVec3| then.point(self.point(p));
        let o = image(f.origin());
        let x = then.vector(self.vector(f.x()));
        let z = then.vector(self.vector(f.z()));
        // rotations keep the axes orthonormal to rounding, which `new` re-normalizes
        let to = Frame::new(o, z, x).unwrap_or(self.to);
        Placement { from: *f, to }
    }

    /// Where the point `p` goes.
    pub fn point(&self, p: DVec3) -> DVec3 {
        let l = self.from.local(p);
        self.to.point(l.x, l.y, l.z)
    }

    /// Where the direction `v` goes (rotated, not moved).
    pub fn vector(&self, v: DVec3) -> DVec3 {
        self.to.x() * v.dot(self.from.x())
            + self.to.y() * v.dot(self.from.y())
            + self.to.z() * v.dot(self.from.z())
    }

    /// Where the frame `f` goes (still right-handed and orthonormal, to rounding).
    pub fn frame(&self, f: &Frame) -> crate::Result<Frame> {
        Frame::new(
            self.point(f.origin()),
            self.vector(f.z()),
            self.vector(f.x()),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn composition_is_applying_one_after_the_other() {
        let a = Placement::new(
            Frame::WORLD,
            Frame::new(
                DVec3::new(1.0, 2.0, 3.0),
                DVec3::new(0.0, 1.0, 1.0),
                DVec3::X,
            )
            .unwrap(),
        );
        let b = Placement::new(
            Frame::new(
                DVec3::new(-1.0, 0.5, 0.0),
                DVec3::Z,
                DVec3::new(1.0, 1.0, 0.0),
            )
            .unwrap(),
            Frame::new(DVec3::ZERO, DVec3::new(1.0, -2.0, 0.5), DVec3::Y).unwrap(),
        );
        let ab = a.then(&b);
        for p in [
            DVec3::ZERO,
            DVec3::new(3.0, -1.0, 2.0),
            DVec3::new(-5.0, 4.0, 0.25),
        ] {
            assert!((ab.point(p) - b.point(a.point(p))).length() < 1e-12);
            // rigid: distances from the origin's image are kept
            assert!(((ab.point(p) - ab.point(DVec3::ZERO)).length() - p.length()).abs() < 1e-12);
        }
        assert!((ab.vector(DVec3::Z) - b.vector(a.vector(DVec3::Z))).length() < 1e-12);
        assert_eq!(
            Placement::IDENTITY.point(DVec3::new(1.0, 2.0, 3.0)),
            DVec3::new(1.0, 2.0, 3.0)
        );
    }
}
