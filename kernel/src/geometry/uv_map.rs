//! The change of parameters between two parametrizations of one surface, where it is
//! affine: coaxial cylinders or cones whose seams lie apart (a turn of u) or whose axes
//! run opposite ways (u or v mirrored), spheres and tori about one axis. A face's trim
//! on one is then its pcurves mapped onto the other exactly.

use super::{Pcurve, SurfaceGeom};
use crate::math::{nearest_turn, DVec2};
use crate::Result;

/// `uv -> scale * uv + offset`, each scale +1 or -1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UvMap {
    /// Per direction: +1, or -1 where the direction runs the other way.
    pub scale: DVec2,
    /// The parameters the origin maps to.
    pub offset: DVec2,
}

impl UvMap {
    /// The map that changes nothing.
    pub const IDENTITY: UvMap = UvMap {
        scale: DVec2::ONE,
        offset: DVec2::ZERO,
    };

    /// The image of `uv`.
    pub fn apply(&self, uv: DVec2) -> DVec2 {
        self.scale * uv + self.offset
    }

    /// Whether the map turns the parameter plane over (then the surfaces' normals
    /// `S_u x S_v` point opposite ways, and a loop runs the other way round).
    pub fn turns_over(&self) -> bool {
        self.scale.x * self.scale.y < 0.0
    }

    /// The image of a pcurve.
    pub fn pcurve(&self, c: &Pcurve) -> Result<Pcurve> {
        c.mapped(self.scale, self.offset)
    }
}

/// Sample steps in the parameter plane at which the map is found and checked.
const STEP: f64 = 0.5;

/// The affine map from the parameters of `from` to those of `to`, if both are one
/// surface and the change of parameters between them is affine (within `tol` in space,
/// at sample points over a region of `from` away from its poles); `None` otherwise.
pub fn uv_map(from: &SurfaceGeom, to: &SurfaceGeom, tol: f64) -> Option<UvMap> {
    if matches!(from, SurfaceGeom::Nurbs(_)) || matches!(to, SurfaceGeom::Nurbs(_)) {
        return None;
    }
    let (pu, pv) = to.periods();
    let point = |s: &SurfaceGeom, uv: DVec2| s.derivatives1_clamped(uv.x, uv.y)[0][0];
    let base = DVec2::new(0.3, 0.2);
    let image = |uv: DVec2| to.analytic_parameters(point(from, uv));
    let q0 = image(base)?;
    let turn = |q: DVec2| {
        DVec2::new(
            nearest_turn(q.x, q0.x, pu) - q0.x,
            nearest_turn(q.y, q0.y, pv) - q0.y,
        )
    };
    let du = turn(image(base + DVec2::new(STEP, 0.0))?) / STEP;
    let dv = turn(image(base + DVec2::new(0.0, STEP))?) / STEP;
    let unit = |x: f64| -> Option<f64> { [1.0, -1.0].into_iter().find(|s| (x - s).abs() <= 1e-6) };
    let scale = DVec2::new(unit(du.x)?, unit(dv.y)?);
    let map = UvMap {
        scale,
        offset: q0 - scale * base,
    };
    let checks = [
        base,
        base + DVec2::new(STEP, 0.0),
        base + DVec2::new(0.0, STEP),
        base + DVec2::new(2.1 * STEP, -0.7 * STEP),
        base + DVec2::new(-1.3 * STEP, 0.4 * STEP),
    ];
    checks
        .iter()
        .all(|&uv| (point(to, map.apply(uv)) - point(from, uv)).length() <= tol)
        .then_some(map)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Cylinder, Frame, Sphere};
    use crate::math::DVec3;

    #[test]
    fn coaxial_cylinders_map_by_a_turn_and_a_shift_and_turned_spheres_do_not() {
        let a = SurfaceGeom::Cylinder(Cylinder::new(Frame::WORLD, 2.0).unwrap());
        // the seam a third of a turn on, the origin one up, the axis the other way
        let f = Frame::new(
            DVec3::new(0.0, 0.0, 1.0),
            -DVec3::Z,
            DVec3::new(-0.5, 0.8, 0.0),
        )
        .unwrap();
        let b = SurfaceGeom::Cylinder(Cylinder::new(f, 2.0).unwrap());
        let m = uv_map(&b, &a, 1e-9).expect("one cylinder");
        assert_eq!(m.scale, DVec2::new(-1.0, -1.0));
        assert!(!m.turns_over());
        for uv in [DVec2::new(0.1, -3.0), DVec2::new(5.0, 2.5)] {
            let (p, q) = (b.point(uv.x, uv.y).unwrap(), m.apply(uv));
            assert!((a.point(q.x, q.y).unwrap() - p).length() <= 1e-12);
        }
        // another radius: not one surface
        let c = SurfaceGeom::Cylinder(Cylinder::new(f, 2.1).unwrap());
        assert_eq!(uv_map(&c, &a, 1e-9), None);
        // a sphere about another axis: one surface, but no affine change of parameters
        let s = SurfaceGeom::Sphere(Sphere::new(Frame::WORLD, 1.0).unwrap());
        let g = Frame::new(DVec3::ZERO, DVec3::new(0.0, 1.0, 1.0), DVec3::X).unwrap();
        let t = SurfaceGeom::Sphere(Sphere::new(g, 1.0).unwrap());
        assert_eq!(uv_map(&t, &s, 1e-9), None);
        // about the same axis, turned: u shifted
        let h = Frame::new(DVec3::ZERO, DVec3::Z, DVec3::Y).unwrap();
        let r = SurfaceGeom::Sphere(Sphere::new(h, 1.0).unwrap());
        let m = uv_map(&r, &s, 1e-9).expect("one sphere about one axis");
        assert_eq!(m.scale, DVec2::ONE);
        assert!((m.offset.x - std::f64::consts::FRAC_PI_2).abs() <= 1e-12);
    }
}
