//! Geometry entities: surfaces in their STEP kind and parametrization, B-spline curves
//! and surfaces, 3D curves of edges given only on a surface, and 2D pcurves.

use super::*;
use knotwork::nurbs::KnotVector;

/// How a surface's kernel parameters map to its STEP parameters: `(su u, sv v)`. STEP's
/// cone runs v along the axis where the kernel's runs along the generatrix, and STEP's
/// semi-angle is positive (a negative one is written with the axis flipped).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct UvMap {
    pub(super) su: f64,
    pub(super) sv: f64,
    /// Added to u after scaling: where the written surface's seam is turned.
    pub(super) du: f64,
}

impl UvMap {
    const IDENTITY: UvMap = UvMap {
        su: 1.0,
        sv: 1.0,
        du: 0.0,
    };
    pub(super) fn apply(&self, p: DVec2) -> DVec2 {
        DVec2::new(self.su * p.x + self.du, self.sv * p.y)
    }
    pub(super) fn scales(&self) -> bool {
        self.su != 1.0 || self.sv != 1.0
    }
}

/// A 3D curve in its STEP form; its parameter is the kernel edge's.
pub(super) enum Curve3 {
    Line { origin: DVec3, velocity: DVec3 },
    Conic { ellipse: Ellipse },
    Nurbs(NurbsCurve3),
}

/// A circle (or its arc) at `centre` in the plane of the unit, orthogonal `e1`, `e2`,
/// at angle `phase + rate t` from `e1` towards `e2`, `rate` = +-1: as an angle-
/// parametrized conic whose parameter is `t`.
pub(super) fn circle(
    centre: DVec3,
    e1: DVec3,
    e2: DVec3,
    radius: f64,
    phase: f64,
    rate: f64,
) -> Option<Curve3> {
    if (rate.abs() - 1.0).abs() > 1e-12 || radius <= 0.0 {
        return None;
    }
    let x = e1 * phase.cos() + e2 * phase.sin();
    let z = e1.cross(e2) * rate.signum();
    let frame = Frame::new(centre, z, x).ok()?;
    Some(Curve3::Conic {
        ellipse: Ellipse::circle(frame, radius).ok()?,
    })
}

impl<'m> Writer<'m> {
    /// STEP's knot lists: multiplicities and distinct values.
    pub(super) fn knot_lists(knots: &KnotVector) -> (Vec<usize>, Vec<f64>) {
        knots.distinct().into_iter().map(|(v, m)| (m, v)).unzip()
    }

    /// A B-spline curve from its degree, knots, control point ids and weights.
    pub(super) fn bspline_curve(
        &mut self,
        degree: usize,
        knots: &KnotVector,
        points: &[u64],
        closed: bool,
        weights: Option<Vec<f64>>,
    ) -> u64 {
        let (mults, values) = Self::knot_lists(knots);
        let closed = if closed { ".T." } else { ".F." };
        let id = self.begin();
        match weights {
            None => {
                let _ = write!(self.out, "B_SPLINE_CURVE_WITH_KNOTS('',{degree},");
                self.refs(points);
                let _ = write!(self.out, ",.UNSPECIFIED.,{closed},.F.,");
                self.ints(&mults);
                self.out.push(',');
                self.reals(values);
                self.out.push_str(",.UNSPECIFIED.)");
            }
            Some(w) => {
                let _ = write!(self.out, "( BOUNDED_CURVE() B_SPLINE_CURVE({degree},");
                self.refs(points);
                let _ = write!(
                    self.out,
                    ",.UNSPECIFIED.,{closed},.F.) B_SPLINE_CURVE_WITH_KNOTS("
                );
                self.ints(&mults);
                self.out.push(',');
                self.reals(values);
                self.out.push_str(",.UNSPECIFIED.) CURVE() GEOMETRIC_REPRESENTATION_ITEM() RATIONAL_B_SPLINE_CURVE(");
                self.reals(w);
                self.out.push_str(") REPRESENTATION_ITEM('') )");
            }
        }
        self.end();
        id
    }

    /// A NURBS curve in 3D or 2D (`point` writes its control points).
    pub(super) fn nurbs<H: Homogeneous>(
        &mut self,
        c: &NurbsCurve<H>,
        point: fn(&mut Self, H::Point) -> u64,
    ) -> u64 {
        let cp = c.control_points();
        let pts: Vec<u64> = cp.iter().map(|&p| point(self, p)).collect();
        let closed = cp.first() == cp.last();
        let w = c.is_rational().then(|| c.weights());
        self.bspline_curve(c.degree(), c.knots(), &pts, closed, w)
    }

    pub(super) fn nurbs_surface(&mut self, s: &NurbsSurface3) -> u64 {
        let (nu, nv) = (s.count_u(), s.count_v());
        let mut rows: Vec<Vec<u64>> = Vec::with_capacity(nu);
        for i in 0..nu {
            rows.push(
                (0..nv)
                    .map(|j| self.point3(s.control_point(i, j)))
                    .collect(),
            );
        }
        let (mu, ku) = Self::knot_lists(s.knots_u());
        let (mv, kv) = Self::knot_lists(s.knots_v());
        let (du, dv) = (s.degree_u(), s.degree_v());
        let id = self.begin();
        let rational = s.is_rational();
        if rational {
            let _ = write!(self.out, "( BOUNDED_SURFACE() B_SPLINE_SURFACE({du},{dv},(");
        } else {
            let _ = write!(self.out, "B_SPLINE_SURFACE_WITH_KNOTS('',{du},{dv},(");
        }
        for (k, r) in rows.iter().enumerate() {
            if k > 0 {
                self.out.push(',');
            }
            self.refs(r);
        }
        self.out.push_str("),.UNSPECIFIED.,.F.,.F.,.F.");
        if rational {
            self.out.push_str(") B_SPLINE_SURFACE_WITH_KNOTS(");
        } else {
            self.out.push(',');
        }
        self.ints(&mu);
        self.out.push(',');
        self.ints(&mv);
        self.out.push(',');
        self.reals(ku);
        self.out.push(',');
        self.reals(kv);
        self.out.push_str(",.UNSPECIFIED.)");
        if rational {
            self.out
                .push_str(" GEOMETRIC_REPRESENTATION_ITEM() RATIONAL_B_SPLINE_SURFACE((");
            for i in 0..nu {
                if i > 0 {
                    self.out.push(',');
                }
                self.reals((0..nv).map(|j| s.weight(i, j)));
            }
            self.out.push_str(")) REPRESENTATION_ITEM('') SURFACE() )");
        }
        self.end();
        id
    }

    pub(super) fn surface(&mut self, sid: SurfaceId) -> Result<(u64, UvMap), IoError> {
        if let Some(&s) = self.surfaces.get(&sid) {
            return Ok(s);
        }
        let m = self.model;
        let s = m
            .surface(sid)
            .map_err(kernel(format!("surface {}", sid.index())))?;
        let mut map = UvMap::IDENTITY;
        let id = match s {
            SurfaceGeom::Plane(p) => {
                let f = self.frame(&p.frame);
                self.entity(&format!("PLANE('',#{f})"))
            }
            SurfaceGeom::Cylinder(c) => {
                let f = self.frame(c.frame());
                let id = self.begin();
                let _ = write!(self.out, "CYLINDRICAL_SURFACE('',#{f},");
                self.real(c.radius());
                self.out.push(')');
                self.end();
                id
            }
            SurfaceGeom::Cone(c) => {
                let a = c.semi_angle();
                let fr = c.frame();
                let flip = if a < 0.0 { -1.0 } else { 1.0 };
                map = UvMap {
                    su: flip,
                    sv: flip * a.cos(),
                    du: 0.0,
                };
                let f = self.placement3(fr.origin(), fr.z() * flip, fr.x());
                let id = self.begin();
                let _ = write!(self.out, "CONICAL_SURFACE('',#{f},");
                self.real(c.radius());
                self.out.push(',');
                self.real(a.abs());
                self.out.push(')');
                self.end();
                id
            }
            SurfaceGeom::Sphere(sp) => {
                let fr = sp.frame();
                let f = match self.sphere_seam(sid)? {
                    Some(turn) => {
                        // a turn added keeps the faces' u positive, as OCCT reads best
                        map.du = std::f64::consts::TAU - turn;
                        let x = fr.x() * turn.cos() + fr.y() * turn.sin();
                        self.placement3(fr.origin(), fr.z(), x)
                    }
                    None => self.frame(fr),
                };
                let id = self.begin();
                let _ = write!(self.out, "SPHERICAL_SURFACE('',#{f},");
                self.real(sp.radius());
                self.out.push(')');
                self.end();
                id
            }
            SurfaceGeom::Torus(t) => {
                let f = self.frame(t.frame());
                let id = self.begin();
                let _ = write!(self.out, "TOROIDAL_SURFACE('',#{f},");
                self.real(t.major_radius());
                self.out.push(',');
                self.real(t.minor_radius());
                self.out.push(')');
                self.end();
                id
            }
            SurfaceGeom::Nurbs(n) => self.nurbs_surface(n),
        };
        self.surfaces.insert(sid, (id, map));
        Ok((id, map))
    }

    /// Where to turn a sphere's seam, about its axis, when an edge of a face on it lies
    /// along the seam: to the middle of the widest span of angles no face on the sphere
    /// covers. OCCT's reader takes such a face (bounded by the seam from pole to pole)
    /// for its complement on the sphere; a seam away from every face reads as written.
    /// `None` keeps the seam where it is (no edge on it, or faces all round).
    pub(super) fn sphere_seam(&mut self, sid: SurfaceId) -> Result<Option<f64>, IoError> {
        let m = self.model;
        let what = || format!("surface {}", sid.index());
        let faces_on = self.faces_on.get_or_insert_with(|| {
            let mut by: HashMap<SurfaceId, Vec<FaceId>> = HashMap::new();
            for k in 0..m.counts().faces {
                let f = FaceId::from_index(k);
                if let Ok(face) = m.face(f) {
                    by.entry(face.surface).or_default().push(f);
                }
            }
            by
        });
        let faces = faces_on.get(&sid).cloned().unwrap_or_default();
        let turn = std::f64::consts::TAU;
        let on_seam = |x: f64| {
            let r = x.rem_euclid(turn);
            r.min(turn - r) <= 1e-9
        };
        let mut spans: Vec<(f64, f64)> = Vec::new();
        let mut seam_edge = false;
        for fid in faces {
            let f = m.face(fid).map_err(kernel(what()))?;
            for &lid in std::iter::once(&f.outer).chain(&f.holes) {
                let l = m.loop_(lid).map_err(kernel(what()))?;
                let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
                for c in &l.coedges {
                    let r = m.edge(c.edge).map_err(kernel(what()))?.range;
                    let (a, b) = knotwork::geometry::pcurve_fit::pcurve_box(&c.pcurve, r)
                        .map_err(kernel(what()))?;
                    lo = lo.min(a.x);
                    hi = hi.max(b.x);
                    let along_u = matches!(&c.pcurve, Pcurve::Line(l) if l.direction().x == 0.0)
                        || matches!(&c.pcurve, Pcurve::Nurbs(n) if n.control_points().iter().all(|q| on_seam(q.x)));
                    seam_edge |= along_u && on_seam(a.x) && !self.is_pole(c.edge)?;
                }
                spans.push((lo, hi));
            }
        }
        if !seam_edge {
            return Ok(None);
        }
        // the covered angles, each span taken round the circle from its start
        let mut covered: Vec<(f64, f64)> = Vec::new();
        for (lo, hi) in spans {
            if hi - lo >= turn - 1e-9 {
                return Ok(None);
            }
            let a = lo.rem_euclid(turn);
            covered.push((a, a + (hi - lo)));
        }
        covered.sort_by(|x, y| x.0.total_cmp(&y.0));
        // the widest gap between covered runs, the last run wrapping to the first
        let mut best: Option<(f64, f64)> = None;
        let mut end = covered.first().map_or(0.0, |c| c.1);
        let start = covered.first().map_or(0.0, |c| c.0);
        for &(a, b) in covered.iter().skip(1) {
            if a > end && best.is_none_or(|(g0, g1)| a - end > g1 - g0) {
                best = Some((end, a));
            }
            end = end.max(b);
        }
        if start + turn > end && best.is_none_or(|(g0, g1)| start + turn - end > g1 - g0) {
            best = Some((end, start + turn));
        }
        Ok(best
            .filter(|(g0, g1)| g1 - g0 > 1e-6)
            .map(|(g0, g1)| (0.5 * (g0 + g1)).rem_euclid(turn)))
    }

    /// The 3D curve of a curve given on a surface.
    pub(super) fn curve_on_surface(
        &self,
        c: &CurveOnSurface,
        range: (f64, f64),
        what: &str,
    ) -> Result<Curve3, IoError> {
        let exact = match (&c.surface, &c.pcurve) {
            (SurfaceGeom::Plane(pl), Pcurve::Circle(k)) => {
                let f = &pl.frame;
                let center = k.center();
                circle(
                    f.point(center.x, center.y, 0.0),
                    f.x(),
                    f.y(),
                    k.radius(),
                    k.phase(),
                    k.rate(),
                )
            }
            (SurfaceGeom::Plane(pl), Pcurve::Nurbs(n)) => {
                let f = &pl.frame;
                let pts: Vec<DVec3> = n
                    .control_points()
                    .iter()
                    .map(|p| f.point(p.x, p.y, 0.0))
                    .collect();
                let w = n.is_rational().then(|| n.weights());
                let c = NurbsCurve3::new(n.degree(), n.knots().as_slice().to_vec(), pts, w)
                    .map_err(kernel(what.to_string()))?;
                Some(Curve3::Nurbs(c))
            }
            (s, p) => p.as_line().and_then(|(o, d)| iso_curve(s, o, d)),
        };
        if let Some(c) = exact {
            return Ok(c);
        }
        // no closed form: a C1 cubic fit, with the parameter kept
        let tol =
            Tolerance::new(0.5 * self.model.tolerance().get()).map_err(kernel(what.to_string()))?;
        let (fit, report) = approximate_curve(
            |t| c.derivatives2(t).map(|d| d[0]).unwrap_or(DVec3::NAN),
            |t| c.derivatives2(t).map(|d| d[1]).unwrap_or(DVec3::NAN),
            range,
            tol,
        )
        .map_err(kernel(what.to_string()))?;
        if report.max_error > tol.get() {
            return Err(unwritable(
                what,
                format!(
                    "its curve on the surface has no closed form, and a fit reached only {:.3e}",
                    report.max_error
                ),
            ));
        }
        Ok(Curve3::Nurbs(fit))
    }

    /// A pcurve as a 2D STEP curve in the surface's STEP parameters.
    pub(super) fn pcurve2(&mut self, p: &Pcurve, map: UvMap, what: &str) -> Result<u64, IoError> {
        Ok(match p {
            Pcurve::Line(l) => {
                let o = self.point2(map.apply(l.origin()));
                let d = map.apply(l.direction());
                let speed = d.length();
                let dir = self.direction2(d / speed);
                let vid = self.begin();
                let _ = write!(self.out, "VECTOR('',#{dir},");
                self.real(speed);
                self.out.push(')');
                self.end();
                self.entity(&format!("LINE('',#{o},#{vid})"))
            }
            Pcurve::Circle(k) => {
                let (center, radius, phase, rate) = (k.center(), k.radius(), k.phase(), k.rate());
                if (rate - 1.0).abs() > 1e-12 || map.scales() {
                    return Err(unwritable(
                        what,
                        "a circle pcurve not at unit angular rate, or on a scaled parameter plane",
                    ));
                }
                let c = self.point2(map.apply(center));
                let d = self.direction2(DVec2::new(phase.cos(), phase.sin()));
                let ax = self.entity(&format!("AXIS2_PLACEMENT_2D('',#{c},#{d})"));
                let id = self.begin();
                let _ = write!(self.out, "CIRCLE('',#{ax},");
                self.real(radius);
                self.out.push(')');
                self.end();
                id
            }
            Pcurve::Nurbs(n) => {
                if map == UvMap::IDENTITY {
                    self.nurbs(n, Self::point2)
                } else {
                    let pts: Vec<DVec2> =
                        n.control_points().iter().map(|&q| map.apply(q)).collect();
                    let w = n.is_rational().then(|| n.weights());
                    let c = NurbsCurve2::new(n.degree(), n.knots().as_slice().to_vec(), pts, w)
                        .map_err(kernel(what.to_string()))?;
                    self.nurbs(&c, Self::point2)
                }
            }
        })
    }
}

/// `p(-s)` over `[-t1, -t0]`: the pcurve of an edge whose 3D curve is written the other
/// way round.
pub(super) fn flipped(p: &Pcurve, (t0, t1): (f64, f64)) -> knotwork::Result<Pcurve> {
    Ok(match p {
        Pcurve::Line(l) => Pcurve::line(l.origin(), -l.direction(), (-t1, -t0))?,
        Pcurve::Circle(k) => {
            Pcurve::circle(k.center(), k.radius(), k.phase(), -k.rate(), (-t1, -t0))?
        }
        Pcurve::Nurbs(n) => Pcurve::Nurbs(n.reversed().reparametrized(-t1, -t0)?),
    })
}

/// The exact 3D curve of the line `o + t d` in the parameter plane of an analytic or
/// B-spline surface, where it is an iso-curve with a closed form.
pub(super) fn iso_curve(s: &SurfaceGeom, o: DVec2, d: DVec2) -> Option<Curve3> {
    let along_u = d.y == 0.0;
    let along_v = d.x == 0.0;
    match s {
        SurfaceGeom::Plane(p) => {
            let f = &p.frame;
            Some(Curve3::Line {
                origin: f.point(o.x, o.y, 0.0),
                velocity: f.x() * d.x + f.y() * d.y,
            })
        }
        SurfaceGeom::Cylinder(c) => {
            let f = c.frame();
            if along_v {
                Some(Curve3::Line {
                    origin: s.point(o.x, o.y).ok()?,
                    velocity: f.z() * d.y,
                })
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
                let e = f.x() * o.x.cos() + f.y() * o.x.sin();
                Some(Curve3::Line {
                    origin: s.point(o.x, o.y).ok()?,
                    velocity: (e * a.sin() + f.z() * a.cos()) * d.y,
                })
            } else if along_u {
                let r = c.radius() + o.y * a.sin();
                circle(
                    f.origin() + f.z() * (o.y * a.cos()),
                    f.x(),
                    f.y(),
                    r,
                    o.x,
                    d.x,
                )
            } else {
                None
            }
        }
        SurfaceGeom::Sphere(sp) => {
            let f = sp.frame();
            let r = sp.radius();
            if along_u {
                circle(
                    f.origin() + f.z() * (r * o.y.sin()),
                    f.x(),
                    f.y(),
                    r * o.y.cos(),
                    o.x,
                    d.x,
                )
            } else if along_v {
                let e = f.x() * o.x.cos() + f.y() * o.x.sin();
                circle(f.origin(), e, f.z(), r, o.y, d.y)
            } else {
                None
            }
        }
        SurfaceGeom::Torus(t) => {
            let f = t.frame();
            let (big, small) = (t.major_radius(), t.minor_radius());
            if along_u {
                circle(
                    f.origin() + f.z() * (small * o.y.sin()),
                    f.x(),
                    f.y(),
                    big + small * o.y.cos(),
                    o.x,
                    d.x,
                )
            } else if along_v {
                let e = f.x() * o.x.cos() + f.y() * o.x.sin();
                circle(f.origin() + e * big, e, f.z(), small, o.y, d.y)
            } else {
                None
            }
        }
        SurfaceGeom::Nurbs(n) => {
            // an iso-curve at unit rate: the surface's own row, its knots shifted
            let ((u0, u1), (v0, v1)) = n.domain();
            if along_u && d.x == 1.0 {
                let c = n.iso_curve(Direction::V, o.y).ok()?;
                let c = if o.x == 0.0 {
                    c
                } else {
                    c.reparametrized(u0 - o.x, u1 - o.x).ok()?
                };
                Some(Curve3::Nurbs(c))
            } else if along_v && d.y == 1.0 {
                let c = n.iso_curve(Direction::U, o.x).ok()?;
                let c = if o.y == 0.0 {
                    c
                } else {
                    c.reparametrized(v0 - o.y, v1 - o.y).ok()?
                };
                Some(Curve3::Nurbs(c))
            } else {
                None
            }
        }
    }
}
