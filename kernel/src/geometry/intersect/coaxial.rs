//! Surfaces of revolution about one axis (planes across it, spheres centred on it,
//! cylinders, cones and tori around it) meet in circles about that axis: where their
//! meridians meet in the (radius, height) plane. Each meridian is drawn with its mirror
//! image across the axis (a cylinder is two lines, a cone the two lines of its nappes,
//! a torus two circles), so every crossing at a positive radius is one section circle
//! and a crossing on the axis is a point (an apex, a pole).

use super::{SectionCurve, SurfaceIntersection, PARALLEL_SINE};
use crate::geometry::{CurveGeom, Ellipse, Frame, SurfaceGeom};
use crate::math::{DVec2, DVec3};
use crate::Result;

/// A piece of a meridian in (radius, height) coordinates.
#[derive(Debug, Clone, Copy)]
enum Meridian {
    /// `p + s d`, `d` unit.
    Line { p: DVec2, d: DVec2 },
    /// Centre and radius.
    Circle { c: DVec2, r: f64 },
}

/// The common axis: origin, unit direction and a unit x axis orthogonal to it.
#[derive(Debug, Clone, Copy)]
pub(super) struct Axis {
    origin: DVec3,
    z: DVec3,
    x: DVec3,
}

impl Axis {
    /// The axis of a cylinder, cone or torus.
    pub(super) fn of(s: &SurfaceGeom) -> Option<Axis> {
        let f = match s {
            SurfaceGeom::Cylinder(c) => c.frame(),
            SurfaceGeom::Cone(c) => c.frame(),
            SurfaceGeom::Torus(t) => t.frame(),
            _ => return None,
        };
        Some(Axis {
            origin: f.origin(),
            z: f.z(),
            x: f.x(),
        })
    }

    /// Height along the axis, and distance from it.
    fn height(&self, p: DVec3) -> f64 {
        (p - self.origin).dot(self.z)
    }
    fn off_axis(&self, p: DVec3) -> f64 {
        let d = p - self.origin;
        (d - self.z * d.dot(self.z)).length()
    }
    fn along(&self, z: DVec3) -> Option<f64> {
        (z.cross(self.z).length() <= PARALLEL_SINE).then(|| z.dot(self.z).signum())
    }
}

/// The meridian of `s` about `axis` with its mirror image, or `None` when `s` is not a
/// surface of revolution about it.
fn meridian(s: &SurfaceGeom, axis: &Axis, tol: f64) -> Option<Vec<Meridian>> {
    let up = DVec2::new(0.0, 1.0);
    Some(match s {
        SurfaceGeom::Plane(p) => {
            axis.along(p.frame.z())?;
            let h = axis.height(p.frame.origin());
            vec![Meridian::Line {
                p: DVec2::new(0.0, h),
                d: DVec2::new(1.0, 0.0),
            }]
        }
        SurfaceGeom::Sphere(sp) => {
            let c = sp.frame().origin();
            if axis.off_axis(c) > tol {
                return None;
            }
            vec![Meridian::Circle {
                c: DVec2::new(0.0, axis.height(c)),
                r: sp.radius(),
            }]
        }
        SurfaceGeom::Cylinder(cy) => {
            let f = cy.frame();
            axis.along(f.z())?;
            if axis.off_axis(f.origin()) > tol {
                return None;
            }
            let r = cy.radius();
            vec![
                Meridian::Line {
                    p: DVec2::new(r, 0.0),
                    d: up,
                },
                Meridian::Line {
                    p: DVec2::new(-r, 0.0),
                    d: up,
                },
            ]
        }
        SurfaceGeom::Cone(co) => {
            let f = co.frame();
            let sign = axis.along(f.z())?;
            if axis.off_axis(f.origin()) > tol {
                return None;
            }
            let (sa, ca) = co.semi_angle().sin_cos();
            let h = axis.height(f.origin());
            let r = co.radius();
            vec![
                Meridian::Line {
                    p: DVec2::new(r, h),
                    d: DVec2::new(sa, ca * sign),
                },
                Meridian::Line {
                    p: DVec2::new(-r, h),
                    d: DVec2::new(-sa, ca * sign),
                },
            ]
        }
        SurfaceGeom::Torus(t) => {
            let f = t.frame();
            axis.along(f.z())?;
            if axis.off_axis(f.origin()) > tol {
                return None;
            }
            let h = axis.height(f.origin());
            let (big, small) = (t.major_radius(), t.minor_radius());
            vec![
                Meridian::Circle {
                    c: DVec2::new(big, h),
                    r: small,
                },
                Meridian::Circle {
                    c: DVec2::new(-big, h),
                    r: small,
                },
            ]
        }
        SurfaceGeom::Nurbs(_) => return None,
    })
}

/// Where two meridian pieces meet: points with whether they touch there, or `None` when
/// they are one curve.
fn meet(a: Meridian, b: Meridian, tol: f64) -> Option<Vec<(DVec2, bool)>> {
    use Meridian::*;
    match (a, b) {
        (Line { p, d }, Line { p: q, d: e }) => {
            let cross = d.perp_dot(e);
            if cross.abs() <= PARALLEL_SINE {
                return if (q - p).perp_dot(d).abs() <= tol {
                    None
                } else {
                    Some(Vec::new())
                };
            }
            let s = (q - p).perp_dot(e) / cross;
            Some(vec![(p + d * s, false)])
        }
        (Line { p, d }, Circle { c, r }) | (Circle { c, r }, Line { p, d }) => {
            let foot = p + d * (c - p).dot(d);
            let miss = (c - foot).length();
            if miss > r + tol {
                return Some(Vec::new());
            }
            if r - miss <= tol {
                return Some(vec![(foot, true)]);
            }
            let h = (r * r - miss * miss).sqrt();
            Some(vec![(foot - d * h, false), (foot + d * h, false)])
        }
        (Circle { c, r }, Circle { c: k, r: s }) => {
            let dist = (k - c).length();
            if dist <= tol {
                return if (r - s).abs() <= tol {
                    None
                } else {
                    Some(Vec::new())
                };
            }
            if dist > r + s + tol || dist < (r - s).abs() - tol {
                return Some(Vec::new());
            }
            let u = (k - c) / dist;
            let a = (dist * dist + r * r - s * s) / (2.0 * dist);
            if (dist - (r + s)).abs() <= tol || (dist - (r - s).abs()).abs() <= tol {
                return Some(vec![(c + u * a, true)]);
            }
            let h = (r * r - a * a).max(0.0).sqrt();
            let v = DVec2::new(-u.y, u.x);
            Some(vec![(c + u * a + v * h, false), (c + u * a - v * h, false)])
        }
    }
}

/// The intersection of two surfaces of revolution about `axis`, or `None` when one of
/// them is not one about it.
pub(super) fn coaxial(
    a: &SurfaceGeom,
    b: &SurfaceGeom,
    axis: &Axis,
    tol: f64,
) -> Result<Option<SurfaceIntersection>> {
    let (Some(ma), Some(mb)) = (meridian(a, axis, tol), meridian(b, axis, tol)) else {
        return Ok(None);
    };
    let mut found: Vec<(DVec2, bool)> = Vec::new();
    for &x in &ma {
        for &y in &mb {
            match meet(x, y, tol) {
                None => return Ok(Some(SurfaceIntersection::Coincident)),
                Some(points) => {
                    for (q, tangent) in points {
                        let q = if q.x.abs() <= tol {
                            DVec2::new(0.0, q.y)
                        } else {
                            q
                        };
                        if q.x < 0.0 {
                            continue; // the mirror image of a crossing at q.x > 0
                        }
                        if !found.iter().any(|(f, _)| (*f - q).length() <= tol) {
                            found.push((q, tangent));
                        }
                    }
                }
            }
        }
    }
    found.sort_by(|p, q| p.0.y.total_cmp(&q.0.y).then(p.0.x.total_cmp(&q.0.x)));
    let points: Vec<DVec3> = found
        .iter()
        .filter(|(q, _)| q.x == 0.0)
        .map(|(q, _)| axis.origin + axis.z * q.y)
        .collect();
    let mut curves = Vec::new();
    for &(q, tangent) in found.iter().filter(|(q, _)| q.x > 0.0) {
        let centre = axis.origin + axis.z * q.y;
        curves.push(SectionCurve {
            curve: CurveGeom::Ellipse(Ellipse::circle(Frame::new(centre, axis.z, axis.x)?, q.x)?),
            tangent,
            error: 0.0,
            pcurves: None,
        });
    }
    Ok(Some(match (curves.is_empty(), points.is_empty()) {
        (true, true) => SurfaceIntersection::Empty,
        (true, false) => SurfaceIntersection::Points(points),
        (false, _) => SurfaceIntersection::Curves(curves),
    }))
}
