//! The exact 3D curve of an iso-line of an analytic surface: a uv line `o + t d` along u
//! or along v is a line or a circle in space, whose own parameter is an affine function
//! of `t`.

use crate::geometry::{CurveGeom, Ellipse, Frame, Line, SurfaceGeom};
use crate::math::{DVec2, DVec3};

/// A circle of latitude smaller than this share of its surface's size is its pole.
const POLE_SHARE: f64 = 1e-12;

/// An iso-line's curve in closed form and how its parameter follows the uv line's.
#[derive(Debug, Clone, PartialEq)]
pub struct IsoCurve {
    /// A line (parametrized by length) or a circle (by angle).
    pub curve: CurveGeom,
    /// The curve's parameter at `t = 0`.
    pub offset: f64,
    /// The curve's parameter per unit of `t` (not zero).
    pub scale: f64,
}

impl IsoCurve {
    /// The uv line's parameter at the curve's parameter `s`.
    pub fn line_parameter(&self, s: f64) -> f64 {
        (s - self.offset) / self.scale
    }
}

fn line(origin: DVec3, velocity: DVec3) -> Option<IsoCurve> {
    let speed = velocity.length();
    Some(IsoCurve {
        curve: CurveGeom::Line(Line::new(origin, velocity).ok()?),
        offset: 0.0,
        scale: speed,
    })
}

/// The circle `centre + radius (cos s e1 + sin s e2)` with `s = offset + scale t`; a
/// negative radius is the circle turned half a turn.
fn circle(
    centre: DVec3,
    e1: DVec3,
    e2: DVec3,
    radius: f64,
    offset: f64,
    scale: f64,
) -> Option<IsoCurve> {
    let (radius, offset) = if radius < 0.0 {
        (-radius, offset + std::f64::consts::PI)
    } else {
        (radius, offset)
    };
    let frame = Frame::new(centre, e1.cross(e2), e1).ok()?;
    Some(IsoCurve {
        curve: CurveGeom::Ellipse(Ellipse::circle(frame, radius).ok()?),
        offset,
        scale,
    })
}

impl SurfaceGeom {
    /// The closed form of the uv line `o + t d` on the surface, when it runs along u or
    /// along v of an analytic surface (any direction on a plane), and does not collapse
    /// to a point (a sphere's pole, a cone's apex). `None` otherwise.
    pub fn iso_curve(&self, o: DVec2, d: DVec2) -> Option<IsoCurve> {
        let along_u = d.y == 0.0 && d.x != 0.0;
        let along_v = d.x == 0.0 && d.y != 0.0;
        let radial = |f: &Frame, u: f64| f.x() * u.cos() + f.y() * u.sin();
        match self {
            SurfaceGeom::Plane(p) => {
                let f = &p.frame;
                line(f.point(o.x, o.y, 0.0), f.x() * d.x + f.y() * d.y)
            }
            SurfaceGeom::Cylinder(c) => {
                let f = c.frame();
                if along_v {
                    line(self.point(o.x, o.y).ok()?, f.z() * d.y)
                } else if along_u {
                    circle(f.origin() + f.z() * o.y, f.x(), f.y(), c.radius(), o.x, d.x)
                } else {
                    None
                }
            }
            SurfaceGeom::Cone(c) => {
                let f = c.frame();
                let a = c.semi_angle();
                if along_v {
                    let e = radial(f, o.x);
                    line(
                        self.point(o.x, o.y).ok()?,
                        (e * a.sin() + f.z() * a.cos()) * d.y,
                    )
                } else if along_u {
                    let r = c.radius() + o.y * a.sin();
                    let centre = f.origin() + f.z() * (o.y * a.cos());
                    let size = c.radius() + o.y.abs();
                    (r.abs() > POLE_SHARE * size)
                        .then(|| circle(centre, f.x(), f.y(), r, o.x, d.x))?
                } else {
                    None
                }
            }
            SurfaceGeom::Sphere(s) => {
                let f = s.frame();
                let r = s.radius();
                if along_u {
                    let rho = r * o.y.cos();
                    let centre = f.origin() + f.z() * (r * o.y.sin());
                    (rho > POLE_SHARE * r).then(|| circle(centre, f.x(), f.y(), rho, o.x, d.x))?
                } else if along_v {
                    circle(f.origin(), radial(f, o.x), f.z(), r, o.y, d.y)
                } else {
                    None
                }
            }
            SurfaceGeom::Torus(t) => {
                let f = t.frame();
                let (big, small) = (t.major_radius(), t.minor_radius());
                if along_u {
                    let rho = big + small * o.y.cos();
                    let centre = f.origin() + f.z() * (small * o.y.sin());
                    (rho.abs() > POLE_SHARE * (big + small))
                        .then(|| circle(centre, f.x(), f.y(), rho, o.x, d.x))?
                } else if along_v {
                    let e = radial(f, o.x);
                    circle(f.origin() + e * big, e, f.z(), small, o.y, d.y)
                } else {
                    None
                }
            }
            SurfaceGeom::Nurbs(_) => None,
        }
    }
}
