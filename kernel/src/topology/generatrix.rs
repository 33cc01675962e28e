//! What one profile curve sweeps when it turns about an axis. A straight curve sweeps a
//! plane, cylinder or cone and a circular arc a sphere or torus (the analytic cases of
//! OCCT's BRepSweep_Rotation), so the side keeps its analytic type and meets other
//! analytic surfaces in closed form; any other curve sweeps the NURBS surface of
//! revolution. Each case gives the curve's edge, its pcurve in the profile's half-plane
//! and its pcurve on the swept side.

use crate::geometry::{circular_arc_of, straight_direction, Sphere, SurfaceGeom, Torus};
use crate::geometry::{Cone, CurveGeom, Cylinder, Ellipse, Frame, Line, Pcurve, Plane};
use crate::math::{DVec2, DVec3};
use crate::nurbs::NurbsCurve3;
use crate::Result;
use std::f64::consts::FRAC_PI_2;

/// The half-plane a profile lies in: `(r, h)` coordinates, `r` from the axis along
/// `x`, `h` along the axis `z` from `origin`.
#[derive(Debug, Clone, Copy)]
pub(super) struct Meridian {
    pub origin: DVec3,
    pub z: DVec3,
    pub x: DVec3,
}

impl Meridian {
    /// The (r, h) coordinates of a point.
    pub fn rh(&self, p: DVec3) -> DVec2 {
        let d = p - self.origin;
        DVec2::new(d.dot(self.x), d.dot(self.z))
    }

    /// The frame at height `h` on the axis whose x axis is the half-plane's, turned by
    /// `angle`: every side's surface takes it, so their u is the angle of the turn.
    fn frame(&self, h: f64, angle: f64) -> Result<Frame> {
        let x = glam::DQuat::from_axis_angle(self.z, angle) * self.x;
        Frame::new(self.origin + self.z * h, self.z, x)
    }
}

/// A profile curve recognised by what it sweeps.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum Generatrix {
    /// On the axis: it sweeps nothing.
    Axis { a: DVec2, b: DVec2 },
    /// A straight segment from `a` to `b` in `(r, h)`, parametrized by length.
    Line { a: DVec2, b: DVec2 },
    /// A circular arc in `(r, h)`: the point at angle `t` is `centre + radius (cos t,
    /// sense sin t)` for `t` in `range` (`sense` +1 counter-clockwise, -1 clockwise).
    Arc {
        centre: DVec2,
        radius: f64,
        sense: f64,
        range: (f64, f64),
    },
    /// Any other curve: it sweeps a NURBS surface of revolution.
    Free,
}

impl Generatrix {
    /// What `c` is, within `tol`, in the half-plane `m`; `on_axis` tells whether all
    /// of its control points lie on the axis.
    pub fn recognise(c: &NurbsCurve3, m: &Meridian, tol: f64, on_axis: bool) -> Result<Self> {
        let (t0, t1) = c.domain();
        let (a, b) = (m.rh(c.point(t0)?), m.rh(c.point(t1)?));
        if on_axis {
            return Ok(Generatrix::Axis { a, b });
        }
        if straight_direction(c, tol).is_some() && (b - a).length() > tol {
            return Ok(Generatrix::Line { a, b });
        }
        Ok(circular(c, m, tol)?.unwrap_or(Generatrix::Free))
    }

    /// The curve's edge turned by `angle` about the axis, and its parameter range.
    pub fn edge(&self, m: &Meridian, angle: f64) -> Result<Option<(CurveGeom, (f64, f64))>> {
        let f = m.frame(0.0, angle)?;
        let at = |p: DVec2| f.point(p.x, 0.0, p.y);
        Ok(match *self {
            Generatrix::Axis { a, b } | Generatrix::Line { a, b } => {
                let line = Line::new(at(a), at(b) - at(a))?;
                Some((CurveGeom::Line(line), (0.0, (b - a).length())))
            }
            Generatrix::Arc {
                centre,
                radius,
                sense,
                range,
            } => {
                // x along the half-plane's r, y along sense * h: the angle is t
                let normal = f.x().cross(f.z()) * sense;
                let frame = Frame::new(at(centre), normal, f.x())?;
                Some((CurveGeom::Ellipse(Ellipse::circle(frame, radius)?), range))
            }
            Generatrix::Free => None,
        })
    }

    /// The edge's pcurve in the `(r, h)` coordinates of a cap in the half-plane.
    pub fn cap_pcurve(&self) -> Result<Option<Pcurve>> {
        Ok(match *self {
            Generatrix::Axis { a, b } | Generatrix::Line { a, b } => {
                Some(Pcurve::segment(a, b, (0.0, (b - a).length()))?)
            }
            Generatrix::Arc {
                centre,
                radius,
                sense,
                range,
            } => Some(Pcurve::circle(centre, radius, 0.0, sense, range)?),
            Generatrix::Free => None,
        })
    }

    /// The analytic side it sweeps (`None` on the axis and for a free curve).
    pub fn side(&self, m: &Meridian, tol: f64) -> Result<Option<Side>> {
        Ok(Some(match *self {
            Generatrix::Line { a, b } => {
                let len = (b - a).length();
                let (dr, dh) = ((b.x - a.x) / len, (b.y - a.y) / len);
                if (b.y - a.y).abs() <= tol {
                    let plane = Plane {
                        frame: m.frame(a.y, 0.0)?,
                    };
                    Side {
                        surface: SurfaceGeom::Plane(plane),
                        range: (0.0, len),
                        map: SideMap::Polar {
                            r0: a.x.max(0.0),
                            rate: dr,
                        },
                    }
                } else if (b.x - a.x).abs() <= tol {
                    let cylinder = Cylinder::new(m.frame(0.0, 0.0)?, 0.5 * (a.x + b.x))?;
                    Side {
                        surface: SurfaceGeom::Cylinder(cylinder),
                        range: (0.0, len),
                        map: SideMap::Box { v0: a.y, rate: dh },
                    }
                } else {
                    // v along the generatrix away from the base, which has cos a > 0
                    let s = dh.signum();
                    let semi = (s * dr).atan2(s * dh);
                    let cone = Cone::new(m.frame(a.y, 0.0)?, a.x.max(0.0), semi)?;
                    Side {
                        surface: SurfaceGeom::Cone(cone),
                        range: (0.0, len),
                        map: SideMap::Box { v0: 0.0, rate: s },
                    }
                }
            }
            Generatrix::Arc {
                centre,
                radius,
                sense,
                range,
            } => {
                let frame = m.frame(centre.y, 0.0)?;
                // v is the arc's angle in (r, h): v = sense t
                let surface = if centre.x.abs() <= tol {
                    SurfaceGeom::Sphere(Sphere::new(frame, radius)?)
                } else {
                    SurfaceGeom::Torus(Torus::new(frame, centre.x, radius)?)
                };
                Side {
                    surface,
                    range,
                    map: SideMap::Box {
                        v0: 0.0,
                        rate: sense,
                    },
                }
            }
            Generatrix::Axis { .. } | Generatrix::Free => return Ok(None),
        }))
    }
}

/// `c` as a circular arc in the half-plane, if it is a rational quadratic whose samples
/// lie on one circle within `tol` and that circle sweeps a sphere (centre on the axis,
/// the arc off its far side) or a ring torus (the circle clear of the axis).
fn circular(c: &NurbsCurve3, m: &Meridian, tol: f64) -> Result<Option<Generatrix>> {
    let Some((arc, sweep)) = circular_arc_of(c, tol)? else {
        return Ok(None);
    };
    let f = arc.frame();
    let centre = m.rh(f.origin());
    let radius = arc.radii().0;
    // counter-clockwise in (r, h) turns about x cross z
    let sense = f.z().dot(m.x.cross(m.z)).signum();
    let start = sense * f.x().dot(m.z).atan2(f.x().dot(m.x));
    let sphere = centre.x.abs() <= tol;
    if sphere {
        // on the near side of the axis: the latitude v = sense t stays in [-pi/2, pi/2]
        let (lo, hi) = {
            let (p, q) = (start * sense, (start + sweep) * sense);
            (p.min(q), p.max(q))
        };
        let slack = tol / radius;
        if lo < -FRAC_PI_2 - slack || hi > FRAC_PI_2 + slack {
            return Ok(None);
        }
    } else if centre.x <= radius + tol {
        // a circle reaching the axis sweeps a self-touching (horn or spindle) torus
        return Ok(None);
    }
    let range = if sphere {
        snap_poles(start, sweep, sense)
    } else {
        (start, start + sweep)
    };
    Ok(Some(Generatrix::Arc {
        centre: if sphere {
            DVec2::new(0.0, centre.y)
        } else {
            centre
        },
        radius,
        sense,
        range,
    }))
}

/// The angle range of an arc on a sphere, with ends within rounding of a pole put on
/// it (the pole is then exactly where every meridian meets).
fn snap_poles(start: f64, sweep: f64, sense: f64) -> (f64, f64) {
    let snap = |t: f64| {
        let v = t * sense;
        if (v.abs() - FRAC_PI_2).abs() <= 1e-12 {
            FRAC_PI_2.copysign(v) * sense
        } else {
            t
        }
    };
    (snap(start), snap(start + sweep))
}

/// A side swept by one profile curve: its surface and how the surface's uv follows the
/// turn's parameter `u` and the curve's parameter `t` (in `range`).
#[derive(Debug, Clone)]
pub(super) struct Side {
    pub surface: SurfaceGeom,
    pub range: (f64, f64),
    pub map: SideMap,
}

/// uv on a side as a function of the turn's parameter `u` and the curve's `t`.
#[derive(Debug, Clone, Copy)]
pub(super) enum SideMap {
    /// `(u, v0 + rate t)`.
    Box { v0: f64, rate: f64 },
    /// `r (cos u, sin u)` with `r = r0 + rate t`: a plane across the axis.
    Polar { r0: f64, rate: f64 },
}

impl Side {
    /// uv of the point at turn `u`, curve parameter `t`.
    fn uv(&self, u: f64, t: f64) -> DVec2 {
        match self.map {
            SideMap::Box { v0, rate } => DVec2::new(u, v0 + rate * t),
            SideMap::Polar { r0, rate } => {
                let r = r0 + rate * (t - self.range.0);
                DVec2::new(r * u.cos(), r * u.sin())
            }
        }
    }

    /// The pcurve of the profile edge at turn `u`.
    pub fn along_profile(&self, u: f64) -> Result<Pcurve> {
        let (a, b) = self.range;
        Pcurve::segment(self.uv(u, a), self.uv(u, b), self.range)
    }

    /// The pcurve of the arc (or pole) at curve parameter `t`, over the turn `(0, turn)`;
    /// `None` where a plane reaches the axis (no edge there).
    pub fn across(&self, t: f64, turn: f64) -> Result<Option<Pcurve>> {
        match self.map {
            SideMap::Box { .. } => Ok(Some(Pcurve::segment(
                self.uv(0.0, t),
                self.uv(turn, t),
                (0.0, turn),
            )?)),
            SideMap::Polar { r0, rate } => {
                let r = r0 + rate * (t - self.range.0);
                if r <= 0.0 {
                    return Ok(None);
                }
                Ok(Some(Pcurve::circle(DVec2::ZERO, r, 0.0, 1.0, (0.0, turn))?))
            }
        }
    }

    /// Whether the loop bottom arc, far profile edge, top arc, near profile edge (in
    /// the turn's and the curve's directions) runs counter-clockwise in uv: the surface's
    /// normal then points out of a solid whose profile runs counter-clockwise in `(r, h)`.
    pub fn counter_clockwise(&self) -> bool {
        match self.map {
            SideMap::Box { rate, .. } => rate > 0.0,
            SideMap::Polar { rate, .. } => rate < 0.0,
        }
    }
}
