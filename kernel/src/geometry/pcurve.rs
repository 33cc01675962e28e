//! Curves in a face's parameter plane (pcurves): NURBS, or the analytic lines and circles
//! that edges of analytic faces have (a circle edge on a plane is a circle in uv
//! parametrized by angle, which no NURBS is; STEP and OCCT store them so).

use crate::math::DVec2;
use crate::nurbs::NurbsCurve2;
use crate::{Error, Result};
use std::f64::consts::FRAC_PI_2;

/// A pcurve, parametrized like its edge's 3D curve over the edge's range. The analytic
/// forms are built only through their checked constructors.
#[derive(Debug, Clone, PartialEq)]
pub enum Pcurve {
    /// A NURBS curve in the parameter plane.
    Nurbs(NurbsCurve2),
    /// A line.
    Line(UvLine),
    /// A circle parametrized by angle.
    Circle(UvCircle),
}

/// `origin + t direction` for `t` in `domain`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UvLine {
    origin: DVec2,
    direction: DVec2,
    domain: (f64, f64),
}

impl UvLine {
    /// The point at `t = 0`.
    pub fn origin(&self) -> DVec2 {
        self.origin
    }
    /// The velocity `d/dt`.
    pub fn direction(&self) -> DVec2 {
        self.direction
    }
}

/// `center + radius (cos a, sin a)` with `a = phase + rate t` for `t` in `domain`
/// (`rate` negative: clockwise).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UvCircle {
    center: DVec2,
    radius: f64,
    phase: f64,
    rate: f64,
    domain: (f64, f64),
}

impl UvCircle {
    /// The centre.
    pub fn center(&self) -> DVec2 {
        self.center
    }
    /// The radius (positive).
    pub fn radius(&self) -> f64 {
        self.radius
    }
    /// The angle at `t = 0`.
    pub fn phase(&self) -> f64 {
        self.phase
    }
    /// The angle's rate of change `da/dt` (non-zero; negative: clockwise).
    pub fn rate(&self) -> f64 {
        self.rate
    }
}

impl From<NurbsCurve2> for Pcurve {
    fn from(c: NurbsCurve2) -> Self {
        Pcurve::Nurbs(c)
    }
}

fn check_domain((a, b): (f64, f64)) -> Result<()> {
    if a.is_finite() && b.is_finite() && a < b {
        Ok(())
    } else {
        Err(Error::EmptyDomain { start: a, end: b })
    }
}

impl Pcurve {
    /// A validated line pcurve.
    pub fn line(origin: DVec2, direction: DVec2, domain: (f64, f64)) -> Result<Self> {
        if !(origin.is_finite() && direction.is_finite()) {
            return Err(Error::NotFinite {
                what: "line pcurve",
            });
        }
        check_domain(domain)?;
        Ok(Pcurve::Line(UvLine {
            origin,
            direction,
            domain,
        }))
    }

    /// The straight pcurve from `a` to `b` over `range`, as a degree-1 B-spline (the
    /// form every reader and writer takes).
    pub fn segment(a: DVec2, b: DVec2, range: (f64, f64)) -> Result<Self> {
        let knots = vec![range.0, range.0, range.1, range.1];
        Ok(Pcurve::Nurbs(NurbsCurve2::new(1, knots, vec![a, b], None)?))
    }

    /// A validated circle pcurve (`radius > 0`, `rate != 0`).
    pub fn circle(
        center: DVec2,
        radius: f64,
        phase: f64,
        rate: f64,
        domain: (f64, f64),
    ) -> Result<Self> {
        if !(center.is_finite() && phase.is_finite() && rate.is_finite()) {
            return Err(Error::NotFinite {
                what: "circle pcurve",
            });
        }
        if !(radius.is_finite() && radius > 0.0) || rate == 0.0 {
            return Err(Error::Degenerate {
                what: "circle pcurve",
                why: "the radius must be positive and the rate not zero",
            });
        }
        check_domain(domain)?;
        Ok(Pcurve::Circle(UvCircle {
            center,
            radius,
            phase,
            rate,
            domain,
        }))
    }

    /// `(origin, direction)` of `origin + t direction` when the pcurve is a straight line
    /// (analytic, or a degree-1 NURBS segment, the form [`Pcurve::segment`] builds).
    pub fn as_line(&self) -> Option<(DVec2, DVec2)> {
        match self {
            Pcurve::Line(l) => Some((l.origin, l.direction)),
            Pcurve::Nurbs(n)
                if n.degree() == 1 && n.control_points().len() == 2 && !n.is_rational() =>
            {
                let (a, b) = n.domain();
                let c = n.control_points();
                let d = (c[1] - c[0]) / (b - a);
                Some((c[0] - d * a, d))
            }
            _ => None,
        }
    }

    /// The parameter range.
    pub fn domain(&self) -> (f64, f64) {
        match self {
            Pcurve::Nurbs(c) => c.domain(),
            Pcurve::Line(l) => l.domain,
            Pcurve::Circle(c) => c.domain,
        }
    }

    fn check(&self, t: f64) -> Result<()> {
        let (a, b) = self.domain();
        if t.is_finite() && t >= a && t <= b {
            Ok(())
        } else {
            Err(Error::ParameterOutOfDomain {
                value: t,
                start: a,
                end: b,
            })
        }
    }

    /// The point at `t`.
    pub fn point(&self, t: f64) -> Result<DVec2> {
        match self {
            Pcurve::Nurbs(c) => c.point(t),
            Pcurve::Line(UvLine {
                origin, direction, ..
            }) => {
                self.check(t)?;
                Ok(*origin + *direction * t)
            }
            Pcurve::Circle(UvCircle {
                center,
                radius,
                phase,
                rate,
                ..
            }) => {
                self.check(t)?;
                let (s, c) = (phase + rate * t).sin_cos();
                Ok(*center + DVec2::new(c, s) * *radius)
            }
        }
    }

    /// The point and its derivatives up to order `n`.
    pub fn derivatives(&self, t: f64, n: usize) -> Result<Vec<DVec2>> {
        match self {
            Pcurve::Nurbs(c) => c.derivatives(t, n),
            Pcurve::Line(UvLine {
                origin, direction, ..
            }) => {
                self.check(t)?;
                let mut out = vec![*origin + *direction * t];
                for k in 1..=n {
                    out.push(if k == 1 { *direction } else { DVec2::ZERO });
                }
                Ok(out)
            }
            Pcurve::Circle(UvCircle {
                center,
                radius,
                phase,
                rate,
                ..
            }) => {
                self.check(t)?;
                let a = phase + rate * t;
                let mut out = Vec::with_capacity(n + 1);
                let mut scale = *radius;
                for k in 0..=n {
                    // d^k/dt^k (cos a, sin a) = rate^k (cos(a + k pi/2), sin(a + k pi/2))
                    let (s, c) = (a + k as f64 * FRAC_PI_2).sin_cos();
                    out.push(DVec2::new(c, s) * scale + if k == 0 { *center } else { DVec2::ZERO });
                    scale *= rate;
                }
                Ok(out)
            }
        }
    }

    /// Parameters inside the domain where the curve is only piecewise smooth (NURBS
    /// knots), or where a circle passes a quarter turn (so samples per piece see at most
    /// a quarter of it).
    pub fn breakpoints(&self) -> Vec<f64> {
        match self {
            Pcurve::Nurbs(c) => c.knots().interior_breakpoints(),
            Pcurve::Line(UvLine { .. }) => Vec::new(),
            Pcurve::Circle(UvCircle { rate, domain, .. }) => {
                let (a, b) = *domain;
                let turns = ((b - a) * rate.abs() / FRAC_PI_2).ceil() as usize;
                (1..turns.min(64))
                    .map(|k| crate::math::sample_param(a, b, k, turns))
                    .collect()
            }
        }
    }

    /// The same curve run backwards over the same domain: `t -> a + b - t`.
    pub fn reversed(&self) -> Self {
        match self {
            Pcurve::Nurbs(c) => Pcurve::Nurbs(c.reversed()),
            Pcurve::Line(UvLine {
                origin,
                direction,
                domain,
            }) => Pcurve::Line(UvLine {
                origin: *origin + *direction * (domain.0 + domain.1),
                direction: -*direction,
                domain: *domain,
            }),
            Pcurve::Circle(UvCircle {
                center,
                radius,
                phase,
                rate,
                domain,
            }) => Pcurve::Circle(UvCircle {
                center: *center,
                radius: *radius,
                phase: phase + rate * (domain.0 + domain.1),
                rate: -rate,
                domain: *domain,
            }),
        }
    }

    /// The same curve on `[start, end]` by an increasing affine change of parameter.
    pub fn reparametrized(&self, start: f64, end: f64) -> Result<Self> {
        check_domain((start, end))?;
        let (a, b) = self.domain();
        // t_old = a + (t_new - start) k
        let k = (b - a) / (end - start);
        Ok(match self {
            Pcurve::Nurbs(c) => Pcurve::Nurbs(c.reparametrized(start, end)?),
            Pcurve::Line(UvLine {
                origin, direction, ..
            }) => Pcurve::Line(UvLine {
                origin: *origin + *direction * (a - start * k),
                direction: *direction * k,
                domain: (start, end),
            }),
            Pcurve::Circle(UvCircle {
                center,
                radius,
                phase,
                rate,
                ..
            }) => Pcurve::Circle(UvCircle {
                center: *center,
                radius: *radius,
                phase: phase + rate * (a - start * k),
                rate: rate * k,
                domain: (start, end),
            }),
        })
    }

    /// The curve's image under `uv -> scale * uv + offset` with each scale +1 or -1 (the
    /// change of parameters between two frames of one surface).
    pub fn mapped(&self, scale: DVec2, offset: DVec2) -> Result<Self> {
        if !(scale.x.abs() == 1.0 && scale.y.abs() == 1.0 && offset.is_finite()) {
            return Err(Error::Degenerate {
                what: "pcurve map",
                why: "each scale must be +1 or -1, the offset finite",
            });
        }
        Ok(match self {
            Pcurve::Nurbs(n) => Pcurve::Nurbs(n.map_points(|q| scale * q + offset)?),
            Pcurve::Line(UvLine {
                origin,
                direction,
                domain,
            }) => Pcurve::Line(UvLine {
                origin: scale * *origin + offset,
                direction: scale * *direction,
                domain: *domain,
            }),
            // a mirror in u turns the angle to pi - angle, one in v to -angle
            Pcurve::Circle(UvCircle {
                center,
                radius,
                phase,
                rate,
                domain,
            }) => {
                let (mut phase, mut rate) = (*phase, *rate);
                if scale.x < 0.0 {
                    (phase, rate) = (std::f64::consts::PI - phase, -rate);
                }
                if scale.y < 0.0 {
                    (phase, rate) = (-phase, -rate);
                }
                Pcurve::Circle(UvCircle {
                    center: scale * *center + offset,
                    radius: *radius,
                    phase,
                    rate,
                    domain: *domain,
                })
            }
        })
    }

    /// The same curve moved by `d` in the parameter plane (a seam's other side is the
    /// curve moved by a period).
    pub fn translated(&self, d: DVec2) -> Result<Self> {
        Ok(match self {
            Pcurve::Nurbs(n) => Pcurve::Nurbs(n.map_points(|q| q + d)?),
            Pcurve::Line(UvLine {
                origin,
                direction,
                domain,
            }) => Pcurve::Line(UvLine {
                origin: *origin + d,
                direction: *direction,
                domain: *domain,
            }),
            Pcurve::Circle(UvCircle {
                center,
                radius,
                phase,
                rate,
                domain,
            }) => Pcurve::Circle(UvCircle {
                center: *center + d,
                radius: *radius,
                phase: *phase,
                rate: *rate,
                domain: *domain,
            }),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every form of pcurve maps point by point: a mirror in either direction, or both.
    #[test]
    fn a_mapped_pcurve_is_the_image_of_the_curve() {
        let curves = [
            Pcurve::circle(DVec2::new(1.0, 2.0), 0.5, 0.3, 2.0, (0.0, 1.5)).unwrap(),
            Pcurve::line(DVec2::new(1.0, -1.0), DVec2::new(0.5, 2.0), (-1.0, 2.0)).unwrap(),
            Pcurve::segment(DVec2::new(3.0, 1.0), DVec2::new(-1.0, 0.5), (0.0, 4.0)).unwrap(),
        ];
        let offset = DVec2::new(0.7, -2.0);
        for c in &curves {
            for scale in [
                DVec2::ONE,
                DVec2::new(-1.0, 1.0),
                DVec2::new(1.0, -1.0),
                DVec2::new(-1.0, -1.0),
            ] {
                let m = c.mapped(scale, offset).unwrap();
                let (a, b) = c.domain();
                for k in 0..=8 {
                    let t = a + (b - a) * k as f64 / 8.0;
                    let want = scale * c.point(t).unwrap() + offset;
                    assert!(
                        (m.point(t).unwrap() - want).length() <= 1e-14,
                        "{c:?} {scale}"
                    );
                }
            }
        }
        assert!(curves[0].mapped(DVec2::new(2.0, 1.0), offset).is_err());
    }
}
