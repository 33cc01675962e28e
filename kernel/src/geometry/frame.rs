//! Right-handed orthonormal frames: an origin and three unit axes.

use crate::math::DVec3;
use crate::{Error, Result};

/// A right-handed orthonormal frame. Invariant: `x`, `y`, `z` are unit, pairwise
/// orthogonal, `z = x × y`, all finite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    origin: DVec3,
    x: DVec3,
    y: DVec3,
    z: DVec3,
}

impl Frame {
    /// The world frame at the origin.
    pub const WORLD: Frame = Frame {
        origin: DVec3::ZERO,
        x: DVec3::X,
        y: DVec3::Y,
        z: DVec3::Z,
    };

    /// A frame with normal `z` and x axis along the part of `x_hint` orthogonal to it.
    pub fn new(origin: DVec3, normal: DVec3, x_hint: DVec3) -> Result<Self> {
        if !(origin.is_finite() && normal.is_finite() && x_hint.is_finite()) {
            return Err(Error::NotFinite { what: "frame" });
        }
        let z = normal.try_normalize().ok_or(Error::Degenerate {
            what: "frame",
            why: "the normal has zero length",
        })?;
        let x = (x_hint - z * x_hint.dot(z))
            .try_normalize()
            .ok_or(Error::Degenerate {
                what: "frame",
                why: "the x direction is parallel to the normal",
            })?;
        Ok(Frame {
            origin,
            x,
            y: z.cross(x),
            z,
        })
    }

    /// A frame with normal `z` and the x axis OCCT's `gp_Ax2(P, N)` picks: orthogonal to
    /// the normal with a zero in the coordinate where the normal is smallest, so frames
    /// from STEP files and OCCT agree.
    pub fn from_normal(origin: DVec3, normal: DVec3) -> Result<Self> {
        let n = normal.try_normalize().ok_or(Error::Degenerate {
            what: "frame",
            why: "the normal has zero length",
        })?;
        let (a, b, c) = (n.x, n.y, n.z);
        let (aa, ba, ca) = (a.abs(), b.abs(), c.abs());
        let x = if ba <= aa && ba <= ca {
            if aa > ca {
                DVec3::new(-c, 0.0, a)
            } else {
                DVec3::new(c, 0.0, -a)
            }
        } else if aa <= ba && aa <= ca {
            if ba > ca {
                DVec3::new(0.0, -c, b)
            } else {
                DVec3::new(0.0, c, -b)
            }
        } else if aa > ba {
            DVec3::new(-b, a, 0.0)
        } else {
            DVec3::new(b, -a, 0.0)
        };
        Frame::new(origin, n, x)
    }

    /// A frame from axes that are already unit and orthogonal (within 1e-12), kept bit
    /// for bit (`y = z × x`): how a frame written to a file reads back unchanged.
    pub fn from_axes(origin: DVec3, z: DVec3, x: DVec3) -> Result<Self> {
        if !(origin.is_finite() && z.is_finite() && x.is_finite()) {
            return Err(Error::NotFinite { what: "frame" });
        }
        let unit = |v: DVec3| (v.length() - 1.0).abs() <= 1e-12;
        if !(unit(z) && unit(x) && z.dot(x).abs() <= 1e-12) {
            return Err(Error::Degenerate {
                what: "frame",
                why: "its z and x axes must be unit and orthogonal",
            });
        }
        Ok(Frame {
            origin,
            x,
            y: z.cross(x),
            z,
        })
    }

    /// The origin.
    pub fn origin(&self) -> DVec3 {
        self.origin
    }
    /// The x axis.
    pub fn x(&self) -> DVec3 {
        self.x
    }
    /// The y axis.
    pub fn y(&self) -> DVec3 {
        self.y
    }
    /// The z axis (normal).
    pub fn z(&self) -> DVec3 {
        self.z
    }

    /// The frame coordinates `(a, b, c)` of the world point `p` (the inverse of
    /// [`Frame::point`]).
    pub fn local(&self, p: DVec3) -> DVec3 {
        let d = p - self.origin;
        DVec3::new(d.dot(self.x), d.dot(self.y), d.dot(self.z))
    }

    /// The world point with frame coordinates `(a, b, c)`.
    pub fn point(&self, a: f64, b: f64, c: f64) -> DVec3 {
        self.origin + self.x * a + self.y * b + self.z * c
    }
}
