//! Surface evaluation for meshing: points with unit normals oriented like the face, and
//! the second fundamental form that sets how densely a region must be sampled.

use crate::geometry::SurfaceGeom;
use crate::math::{DVec2, DVec3, DVec4};
use crate::nurbs::SurfaceEvaluator;

/// How far towards the face's middle a normal is taken where the partial derivatives
/// are parallel (a pole), relative to the face's parameter extent.
const POLE_NUDGE: f64 = 1e-7;

/// Newton's iterations in [`Sampler::closest`] stop once a step moves the parameters
/// by less than this, relative to their size.
const NEWTON_STEP: f64 = 1e-13;

/// Within this cosine of a sphere's axis, [`Sampler::nearest`] leaves the sphere to
/// its parameters (about 8 degrees from a pole, a hundredth of its area).
const POLE_CAP: f64 = 0.99;

/// A surface seen through one face: its orientation and the middle of its trimmed domain.
pub(super) struct Sampler<'a> {
    surface: &'a SurfaceGeom,
    flip: bool,
    center: DVec2,
    /// The sign relating the closed-form normal ([`Sampler::nearest`]) to the
    /// parametric one over the face's parameter box, or zero where that box has both
    /// (a sphere's parameters past a pole turn its `S_u x S_v` inward) or no closed form.
    closed_form: f64,
    /// A NURBS surface's span polynomials over the face's parameter box.
    spans: Option<SurfaceEvaluator<'a, DVec4>>,
}

/// The surface's shape at a point: the second fundamental form `l, m, n` (second
/// derivatives along the normal), the speeds `|S_u|`, `|S_v|`, and the tangential parts
/// of `S_uu` and `S_vv` across their iso-curves (`gu`, `gv`: how the iso-curves bend
/// within the tangent plane).
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct Local {
    pub l: f64,
    pub m: f64,
    pub n: f64,
    pub su: f64,
    pub sv: f64,
    pub gu: f64,
    pub gv: f64,
}

/// A surface sample: position and unit normal (face-oriented).
#[derive(Debug, Clone, Copy)]
pub(super) struct Sample {
    pub point: DVec3,
    pub normal: DVec3,
}

impl<'a> Sampler<'a> {
    pub fn new(surface: &'a SurfaceGeom, flip: bool, center: DVec2) -> Self {
        Sampler {
            surface,
            flip,
            center,
            closed_form: 0.0,
            spans: None,
        }
    }

    /// The sampler evaluating a NURBS surface through its span polynomials over the
    /// parameter box `lo..hi` (where a face's points are), converted once.
    pub fn with_span_polynomials(mut self, lo: DVec2, hi: DVec2) -> Self {
        if let SurfaceGeom::Nurbs(n) = self.surface {
            self.spans = Some(n.evaluator_over((lo.x, hi.x), (lo.y, hi.y)));
        }
        self
    }

    /// The sampler with [`Sampler::nearest`] on, for points near the part of the
    /// surface over the parameter box `lo..hi`, if the closed-form normal agrees with
    /// the parametric one (up to one sign) at its corners and middle.
    pub fn with_closed_form(mut self, lo: DVec2, hi: DVec2) -> Self {
        let probes = [
            lo,
            hi,
            DVec2::new(lo.x, hi.y),
            DVec2::new(hi.x, lo.y),
            0.5 * (lo + hi),
        ];
        let mut sign = 0.0;
        for uv in probes {
            let s = self.sample(uv);
            let Some((_, n)) = self.surface.nearest_normal(s.point) else {
                return self;
            };
            let dot = self.oriented(n).dot(s.normal);
            let here = if dot > 0.5 {
                1.0
            } else if dot < -0.5 {
                -1.0
            } else {
                return self;
            };
            if sign != 0.0 && here != sign {
                return self;
            }
            sign = here;
        }
        self.closed_form = sign;
        self
    }

    pub fn d2(&self, uv: DVec2) -> [[DVec3; 3]; 3] {
        match &self.spans {
            Some(e) => e.derivatives2_clamped(uv.x, uv.y),
            None => self.surface.derivatives2_clamped(uv.x, uv.y),
        }
    }

    fn d1(&self, uv: DVec2) -> [[DVec3; 3]; 3] {
        match &self.spans {
            Some(e) => e.derivatives1_clamped(uv.x, uv.y),
            None => self.surface.derivatives1_clamped(uv.x, uv.y),
        }
    }

    fn oriented(&self, n: DVec3) -> DVec3 {
        if self.flip {
            -n
        } else {
            n
        }
    }

    /// The unit normal from first derivatives, or `None` where they are parallel.
    fn unit_normal(su: DVec3, sv: DVec3) -> Option<DVec3> {
        let n = su.cross(sv);
        let scale = su.length_squared().max(sv.length_squared());
        if n.length_squared() <= 1e-24 * scale * scale || !n.is_finite() {
            None
        } else {
            Some(n.normalize())
        }
    }

    /// Position and face-oriented unit normal at `uv`; at a pole the normal is the limit
    /// taken a little towards the middle of the face.
    pub fn sample(&self, uv: DVec2) -> Sample {
        let d = self.d1(uv);
        let n = Self::unit_normal(d[1][0], d[0][1]).unwrap_or_else(|| {
            let toward = uv + (self.center - uv) * POLE_NUDGE;
            let e = self.d1(toward);
            Self::unit_normal(e[1][0], e[0][1]).unwrap_or(DVec3::Z)
        });
        Sample {
            point: d[0][0],
            normal: self.oriented(n),
        }
    }

    /// The distance from `p` to the surface and the face-oriented unit normal at the
    /// nearest surface point, where the surface gives them in closed form (analytic
    /// surfaces, away from their axes and centres) and [`Sampler::with_closed_form`]
    /// turned them on.
    pub fn nearest(&self, p: DVec3) -> Option<(f64, DVec3)> {
        if self.closed_form == 0.0 {
            return None;
        }
        let (d, n) = self.surface.nearest_normal(p)?;
        // near a sphere's poles its parameters crowd: chords there are measured, and
        // their points placed, through the parameters, like a NURBS surface's
        if let SurfaceGeom::Sphere(s) = self.surface {
            if n.dot(s.frame().z()).abs() > POLE_CAP {
                return None;
            }
        }
        Some((d, self.oriented(n) * self.closed_form))
    }

    /// The local shape at `uv` ([`Local`]); at a pole, the limit taken a little towards
    /// the middle of the face.
    pub fn local(&self, uv: DVec2) -> Local {
        let form = |d: &[[DVec3; 3]; 3]| {
            let (su, sv) = (d[1][0], d[0][1]);
            Self::unit_normal(su, sv).map(|n| {
                let across_u = n.cross(su).normalize_or_zero();
                let across_v = n.cross(sv).normalize_or_zero();
                Local {
                    l: d[2][0].dot(n),
                    m: d[1][1].dot(n),
                    n: d[0][2].dot(n),
                    su: su.length(),
                    sv: sv.length(),
                    gu: d[2][0].dot(across_u),
                    gv: d[0][2].dot(across_v),
                }
            })
        };
        let d = self.d2(uv);
        form(&d).unwrap_or_else(|| {
            let toward = uv + (self.center - uv) * POLE_NUDGE;
            form(&self.d2(toward)).unwrap_or(Local {
                su: d[1][0].length(),
                sv: d[0][1].length(),
                ..Local::default()
            })
        })
    }

    /// The distance from `p` to the surface, bounded above by Newton iterations from the
    /// parameter guess `uv` (every iterate is a surface point, so the smallest distance
    /// seen is an upper bound of the true one).
    pub fn distance_from(&self, p: DVec3, uv: DVec2) -> f64 {
        let (q, _) = self.closest(p, uv);
        (p - q).length()
    }

    /// `uv` clamped into a NURBS surface's domain; an analytic surface goes on (a face
    /// on a periodic surface may lie past its first period).
    fn on_surface(&self, uv: DVec2) -> DVec2 {
        match self.surface {
            SurfaceGeom::Nurbs(n) => {
                let ((u0, u1), (v0, v1)) = n.domain();
                DVec2::new(uv.x.clamp(u0, u1), uv.y.clamp(v0, v1))
            }
            _ => uv,
        }
    }

    /// One Gauss-Newton step from `uv` towards the parameters of the surface point
    /// nearest `p` (first derivatives only), and the sample there. From a point near
    /// the surface, the step leaves an offset along the surface of second order.
    pub fn foot_step(&self, p: DVec3, uv: DVec2) -> (DVec2, Sample) {
        let d = self.d1(uv);
        let (su, sv) = (d[1][0], d[0][1]);
        let r = p - d[0][0];
        let (a, b, c) = (su.dot(su), su.dot(sv), sv.dot(sv));
        let det = a * c - b * b;
        let (gu, gv) = (r.dot(su), r.dot(sv));
        let step = DVec2::new(c * gu - b * gv, a * gv - b * gu) / det;
        let next = self.on_surface(uv + step);
        if det.abs() <= 1e-300 || !next.is_finite() {
            return (uv, self.sample(uv));
        }
        (next, self.sample(next))
    }

    /// The surface point nearest `p` that Newton's method finds from `uv`, and its
    /// parameters (the best iterate).
    pub fn closest(&self, p: DVec3, uv: DVec2) -> (DVec3, DVec2) {
        let mut x = uv;
        let mut best = (f64::INFINITY, DVec3::splat(f64::NAN), uv);
        for _ in 0..8 {
            let d = self.d2(x);
            let r = d[0][0] - p;
            if r.length() < best.0 {
                best = (r.length(), d[0][0], x);
            }
            let (su, sv) = (d[1][0], d[0][1]);
            let g = DVec2::new(r.dot(su), r.dot(sv));
            let a = su.dot(su) + r.dot(d[2][0]);
            let b = su.dot(sv) + r.dot(d[1][1]);
            let c = sv.dot(sv) + r.dot(d[0][2]);
            let det = a * c - b * b;
            if det.abs() <= 1e-300 || det.is_nan() || best.0 == 0.0 {
                break;
            }
            let step = DVec2::new(c * g.x - b * g.y, a * g.y - b * g.x) / det;
            // converged: the step is rounding (the point at `x` is the best there is)
            if step.abs().max_element() <= NEWTON_STEP * (1.0 + x.abs().max_element()) {
                break;
            }
            x = self.on_surface(x - step);
            if !x.is_finite() {
                break;
            }
        }
        (best.1, best.2)
    }
}
