//! Kernel model to STEP AP214 (ISO 10303-21 text, `AUTOMOTIVE_DESIGN` schema): the
//! product chain OCCT needs to import anything, units and uncertainty, solids as
//! `MANIFOLD_SOLID_BREP` (`BREP_WITH_VOIDS` with inner shells) in an
//! `ADVANCED_BREP_SHAPE_REPRESENTATION`, free shells in a `SHELL_BASED_SURFACE_MODEL`.
//!
//! Geometry keeps its kind: planes, cylinders, cones, spheres and tori as their STEP
//! entities, lines, circles and ellipses as theirs, NURBS as B-spline entities (rational
//! ones as complex instances with partial records in alphabetical order). Every edge is
//! an `EDGE_CURVE` on a `SURFACE_CURVE` (or `SEAM_CURVE` where one face uses it twice)
//! with one `PCURVE` per face use, parametrized like the 3D curve. Edges given only on a
//! surface (a trim edge, a side of a closed face) get their 3D curve exactly where it is
//! an iso-curve of a line, circle or B-spline, and by a fit within half the model
//! tolerance otherwise. Degenerate edges (poles) are left out, as STEP has no curve for
//! them; a face bounded by a seam alone (a whole sphere) gets a `VERTEX_LOOP`.
//!
//! REALs are written in their shortest form that reads back to the same f64, always
//! with a '.'.

use crate::json::Units;
use crate::IoError;
use knotwork::construct::approximate_curve;
use knotwork::geometry::{CurveGeom, CurveOnSurface, Pcurve, SurfaceGeom};
use knotwork::geometry::{Ellipse, Frame};
use knotwork::math::Homogeneous;
use knotwork::math::{DVec2, DVec3, Tolerance};
use knotwork::nurbs::{NurbsCurve, NurbsCurve2, NurbsCurve3, NurbsSurface3};
use knotwork::topology::components;
use knotwork::topology::{EdgeId, FaceId, Model, ShellId, SolidId, SurfaceId, VertexId};
use knotwork::Direction;
use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::Path;

/// What goes into the file's header and how lengths are labelled.
#[derive(Debug, Clone, PartialEq)]
pub struct WriteOptions {
    /// The length unit of the model's coordinates.
    pub units: Units,
    /// The product's name (also the file name in the header).
    pub name: String,
    /// ISO 8601 time stamp for the header, e.g. `2026-12-12T10:00:00`.
    pub timestamp: String,
}

impl Default for WriteOptions {
    fn default() -> Self {
        WriteOptions {
            units: Units::Mm,
            name: "knotwork part".into(),
            timestamp: "2026-01-01T00:00:00".into(),
        }
    }
}

/// The bodies a file holds.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Bodies {
    pub solids: Vec<SolidId>,
    /// Shells written as surface models (open or closed, outside any solid).
    pub shells: Vec<ShellId>,
}

impl Bodies {
    /// Every solid of the model, and every shell no solid uses.
    pub fn all(model: &Model) -> Bodies {
        let (nshells, nsolids) = (model.counts().shells, model.counts().solids);
        let solids: Vec<SolidId> = (0..nsolids).map(SolidId::from_index).collect();
        let mut used = vec![false; nshells];
        for &s in &solids {
            if let Ok(s) = model.solid(s) {
                for sh in &s.shells {
                    if let Some(u) = used.get_mut(sh.index()) {
                        *u = true;
                    }
                }
            }
        }
        let shells = (0..nshells)
            .filter(|&k| !used[k])
            .map(ShellId::from_index)
            .collect();
        Bodies { solids, shells }
    }
}

/// Writes `bodies` of `model` as a STEP file's text.
pub fn write_step(
    model: &Model,
    bodies: &Bodies,
    options: &WriteOptions,
) -> Result<String, IoError> {
    let mut w = Writer::new(model);
    w.header(options);
    w.data(bodies, options)?;
    Ok(w.out)
}

/// [`write_step`] to `path`, atomically (a temporary file renamed over the target).
pub fn write_step_file(
    path: &Path,
    model: &Model,
    bodies: &Bodies,
    options: &WriteOptions,
) -> Result<(), IoError> {
    let text = write_step(model, bodies, options)?;
    crate::atomic::write_atomic(path, text.as_bytes())
}

/// The scratch buffer [`push_real`] formats into.
pub type RealBuffer = zmij::Buffer;

/// Appends `x` as a Part 21 REAL: the shortest digits that read back to the same f64,
/// with the '.' the grammar requires (`1.`, `0.5`, `1.E-07`).
pub fn push_real(out: &mut String, buf: &mut RealBuffer, x: f64) {
    // the model is validated finite; a non-finite value would be a kernel bug, and
    // writing 0. keeps the file parseable rather than silently corrupt: refuse instead
    let s = buf.format_finite(if x.is_finite() { x } else { 0.0 });
    match s.find('e') {
        Some(k) => {
            let (m, e) = (&s[..k], &s[k + 1..]);
            out.push_str(m);
            if !m.contains('.') {
                out.push('.');
            }
            out.push('E');
            out.push_str(e);
        }
        None => match s.strip_suffix(".0") {
            Some(int) => {
                out.push_str(int);
                out.push('.');
            }
            None => {
                out.push_str(s);
                if !s.contains('.') {
                    out.push('.');
                }
            }
        },
    }
}

/// Appends `s` as a Part 21 string: quotes and backslashes doubled, characters outside
/// printable ASCII as `\X2\` UTF-16 hex.
pub fn push_string(out: &mut String, s: &str) {
    out.push('\'');
    for c in s.chars() {
        match c {
            '\'' => out.push_str("''"),
            '\\' => out.push_str("\\\\"),
            ' '..='~' => out.push(c),
            _ => {
                let mut units = [0u16; 2];
                out.push_str("\\X2\\");
                for u in c.encode_utf16(&mut units) {
                    let _ = write!(out, "{u:04X}");
                }
                out.push_str("\\X0\\");
            }
        }
    }
    out.push('\'');
}

/// How a surface's kernel parameters map to its STEP parameters: `(su u, sv v)`. STEP's
/// cone runs v along the axis where the kernel's runs along the generatrix, and STEP's
/// semi-angle is positive (a negative one is written with the axis flipped).
#[derive(Debug, Clone, Copy, PartialEq)]
struct UvMap {
    su: f64,
    sv: f64,
    /// Added to u after scaling: where the written surface's seam is turned.
    du: f64,
}

impl UvMap {
    const IDENTITY: UvMap = UvMap {
        su: 1.0,
        sv: 1.0,
        du: 0.0,
    };
    fn apply(&self, p: DVec2) -> DVec2 {
        DVec2::new(self.su * p.x + self.du, self.sv * p.y)
    }
    fn scales(&self) -> bool {
        self.su != 1.0 || self.sv != 1.0
    }
}

/// A 3D curve in its STEP form; its parameter is the kernel edge's.
enum Curve3 {
    Line { origin: DVec3, velocity: DVec3 },
    Conic { ellipse: Ellipse },
    Nurbs(NurbsCurve3),
}

/// One use of an edge by a written face.
struct EdgeUse {
    surface: SurfaceId,
    pcurve: Pcurve,
    face: FaceId,
}

struct Writer<'m> {
    m: &'m Model,
    out: String,
    next: u64,
    num: zmij::Buffer,
    surfaces: HashMap<SurfaceId, (u64, UvMap)>,
    vertices: HashMap<VertexId, u64>,
    edges: HashMap<EdgeId, u64>,
    uses: HashMap<EdgeId, Vec<EdgeUse>>,
    /// Whether each edge asked about is a pole (asked once per use otherwise).
    degenerate: HashMap<EdgeId, bool>,
    /// The model's faces on each surface, gathered when a sphere's seam is placed.
    faces_on: Option<HashMap<SurfaceId, Vec<FaceId>>>,
    ctx2d: u64,
}

fn unwritable(what: impl Into<String>, message: impl Into<String>) -> IoError {
    IoError::Unwritable {
        what: what.into(),
        message: message.into(),
    }
}

fn kernel(what: String) -> impl Fn(knotwork::Error) -> IoError {
    move |e| unwritable(what.clone(), e.to_string())
}

/// A circle (or its arc) at `centre` in the plane of the unit, orthogonal `e1`, `e2`,
/// at angle `phase + rate t` from `e1` towards `e2`, `rate` = +-1: as an angle-
/// parametrized conic whose parameter is `t`.
fn circle(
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

/// `origin + t direction` when a pcurve is such a line (analytic, or a degree 1 NURBS
/// segment, the form closed faces' sides have).
fn pcurve_line(p: &Pcurve) -> Option<(DVec2, DVec2)> {
    match p {
        Pcurve::Line(l) => Some((l.origin(), l.direction())),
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

impl<'m> Writer<'m> {
    fn new(m: &'m Model) -> Self {
        Writer {
            m,
            out: String::new(),
            next: 1,
            num: zmij::Buffer::new(),
            surfaces: HashMap::new(),
            vertices: HashMap::new(),
            edges: HashMap::new(),
            uses: HashMap::new(),
            degenerate: HashMap::new(),
            faces_on: None,
            ctx2d: 0,
        }
    }

    fn header(&mut self, o: &WriteOptions) {
        let out = &mut self.out;
        out.push_str("ISO-10303-21;\nHEADER;\nFILE_DESCRIPTION(('knotwork model'),'2;1');\n");
        out.push_str("FILE_NAME(");
        push_string(out, &o.name);
        out.push(',');
        push_string(out, &o.timestamp);
        out.push_str(",(''),(''),'knotwork ");
        out.push_str(env!("CARGO_PKG_VERSION"));
        out.push_str("','knotwork','');\n");
        out.push_str(
            "FILE_SCHEMA(('AUTOMOTIVE_DESIGN { 1 0 10303 214 1 1 1 1 }'));\nENDSEC;\nDATA;\n",
        );
    }

    /// Starts instance `#n=`; the caller writes its body and calls [`Writer::end`].
    fn begin(&mut self) -> u64 {
        let id = self.next;
        self.next += 1;
        let _ = write!(self.out, "#{id}=");
        id
    }

    fn end(&mut self) {
        self.out.push_str(";\n");
    }

    /// A whole instance from a body string.
    fn entity(&mut self, body: &str) -> u64 {
        let id = self.begin();
        self.out.push_str(body);
        self.end();
        id
    }

    fn real(&mut self, x: f64) {
        push_real(&mut self.out, &mut self.num, x);
    }

    fn reals(&mut self, xs: impl IntoIterator<Item = f64>) {
        self.out.push('(');
        for (k, x) in xs.into_iter().enumerate() {
            if k > 0 {
                self.out.push(',');
            }
            self.real(x);
        }
        self.out.push(')');
    }

    fn refs(&mut self, ids: &[u64]) {
        self.out.push('(');
        for (k, id) in ids.iter().enumerate() {
            if k > 0 {
                self.out.push(',');
            }
            let _ = write!(self.out, "#{id}");
        }
        self.out.push(')');
    }

    fn ints(&mut self, xs: &[usize]) {
        self.out.push('(');
        for (k, x) in xs.iter().enumerate() {
            if k > 0 {
                self.out.push(',');
            }
            let _ = write!(self.out, "{x}");
        }
        self.out.push(')');
    }

    fn point3(&mut self, p: DVec3) -> u64 {
        let id = self.begin();
        self.out.push_str("CARTESIAN_POINT('',");
        self.reals([p.x, p.y, p.z]);
        self.out.push(')');
        self.end();
        id
    }

    fn point2(&mut self, p: DVec2) -> u64 {
        let id = self.begin();
        self.out.push_str("CARTESIAN_POINT('',");
        self.reals([p.x, p.y]);
        self.out.push(')');
        self.end();
        id
    }

    fn direction3(&mut self, d: DVec3) -> u64 {
        let id = self.begin();
        self.out.push_str("DIRECTION('',");
        self.reals([d.x, d.y, d.z]);
        self.out.push(')');
        self.end();
        id
    }

    fn direction2(&mut self, d: DVec2) -> u64 {
        let id = self.begin();
        self.out.push_str("DIRECTION('',");
        self.reals([d.x, d.y]);
        self.out.push(')');
        self.end();
        id
    }

    fn placement3(&mut self, origin: DVec3, z: DVec3, x: DVec3) -> u64 {
        let (p, dz, dx) = (self.point3(origin), self.direction3(z), self.direction3(x));
        self.entity(&format!("AXIS2_PLACEMENT_3D('',#{p},#{dz},#{dx})"))
    }

    fn frame(&mut self, f: &Frame) -> u64 {
        self.placement3(f.origin(), f.z(), f.x())
    }

    /// `( name(...) ... )` knot lists: distinct values and their multiplicities.
    fn knot_lists(knots: &[f64]) -> (Vec<usize>, Vec<f64>) {
        let mut mults: Vec<usize> = Vec::new();
        let mut values: Vec<f64> = Vec::new();
        for &k in knots {
            if values.last() == Some(&k) {
                if let Some(m) = mults.last_mut() {
                    *m += 1;
                }
            } else {
                values.push(k);
                mults.push(1);
            }
        }
        (mults, values)
    }

    /// A B-spline curve from its degree, knots, control point ids and weights.
    fn bspline_curve(
        &mut self,
        degree: usize,
        knots: &[f64],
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
    fn nurbs<H: Homogeneous>(
        &mut self,
        c: &NurbsCurve<H>,
        point: fn(&mut Self, H::Point) -> u64,
    ) -> u64 {
        let cp = c.control_points();
        let pts: Vec<u64> = cp.iter().map(|&p| point(self, p)).collect();
        let closed = cp.first() == cp.last();
        let w = c.is_rational().then(|| c.weights());
        self.bspline_curve(c.degree(), c.knots().as_slice(), &pts, closed, w)
    }

    fn nurbs_surface(&mut self, s: &NurbsSurface3) -> u64 {
        let (nu, nv) = (s.count_u(), s.count_v());
        let mut rows: Vec<Vec<u64>> = Vec::with_capacity(nu);
        for i in 0..nu {
            rows.push(
                (0..nv)
                    .map(|j| self.point3(s.control_point(i, j)))
                    .collect(),
            );
        }
        let (mu, ku) = Self::knot_lists(s.knots_u().as_slice());
        let (mv, kv) = Self::knot_lists(s.knots_v().as_slice());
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

    fn surface(&mut self, sid: SurfaceId) -> Result<(u64, UvMap), IoError> {
        if let Some(&s) = self.surfaces.get(&sid) {
            return Ok(s);
        }
        let m = self.m;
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
    fn sphere_seam(&mut self, sid: SurfaceId) -> Result<Option<f64>, IoError> {
        let m = self.m;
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
                    let (a, b) =
                        crate::step::pcurves::pcurve_box(&c.pcurve, r).map_err(kernel(what()))?;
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

    fn vertex(&mut self, v: VertexId) -> Result<u64, IoError> {
        if let Some(&id) = self.vertices.get(&v) {
            return Ok(id);
        }
        let p = self
            .m
            .vertex(v)
            .map_err(kernel(format!("vertex {}", v.index())))?
            .point;
        let pt = self.point3(p);
        let id = self.entity(&format!("VERTEX_POINT('',#{pt})"));
        self.vertices.insert(v, id);
        Ok(id)
    }

    /// True when the edge is a point (a pole): closed on one vertex and nowhere away
    /// from it.
    fn degenerate(&mut self, e: EdgeId) -> Result<bool, IoError> {
        if let Some(&d) = self.degenerate.get(&e) {
            return Ok(d);
        }
        let d = self.is_pole(e)?;
        self.degenerate.insert(e, d);
        Ok(d)
    }

    fn is_pole(&self, e: EdgeId) -> Result<bool, IoError> {
        let what = || format!("edge {}", e.index());
        let edge = self.m.edge(e).map_err(kernel(what()))?;
        if edge.start != edge.end {
            return Ok(false);
        }
        let v = self.m.vertex(edge.start).map_err(kernel(what()))?;
        let c = self.m.curve(edge.curve).map_err(kernel(what()))?;
        let (a, b) = edge.range;
        for k in 1..8 {
            let t = knotwork::math::sample_param(a, b, k, 8);
            let p = c.point(t).map_err(kernel(what()))?;
            if (p - v.point).length() > v.tolerance {
                return Ok(false);
            }
        }
        Ok(true)
    }

    /// The 3D curve of a curve given on a surface.
    fn curve_on_surface(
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
            (s, p) => pcurve_line(p).and_then(|(o, d)| iso_curve(s, o, d)),
        };
        if let Some(c) = exact {
            return Ok(c);
        }
        // no closed form: a C1 cubic fit, with the parameter kept
        let tol =
            Tolerance::new(0.5 * self.m.tolerance().get()).map_err(kernel(what.to_string()))?;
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

    /// The edge's `EDGE_CURVE`, with its 3D curve and a pcurve per face use.
    fn edge(&mut self, e: EdgeId) -> Result<u64, IoError> {
        if let Some(&id) = self.edges.get(&e) {
            return Ok(id);
        }
        let what = format!("edge {}", e.index());
        let m = self.m;
        let edge = m.edge(e).map_err(kernel(what.clone()))?;
        let geom = m.curve(edge.curve).map_err(kernel(what.clone()))?;
        let curve = match geom {
            CurveGeom::Nurbs(n) => Curve3::Nurbs(n.clone()),
            CurveGeom::Line(l) => Curve3::Line {
                origin: l.origin(),
                velocity: l.direction(),
            },
            CurveGeom::Ellipse(el) => Curve3::Conic { ellipse: *el },
            CurveGeom::OnSurface(c) => self.curve_on_surface(c, edge.range, &what)?,
        };
        let uses = self.uses.remove(&e).unwrap_or_default();
        // a circle whose pcurve on a plane runs clockwise is written the other way round
        // (s = -t), since a 2D circle in STEP always runs counter-clockwise
        let clockwise = uses
            .iter()
            .filter_map(|u| match &u.pcurve {
                Pcurve::Circle(k) => Some(k.rate() < 0.0),
                _ => None,
            })
            .collect::<Vec<bool>>();
        let flip = clockwise.first().copied().unwrap_or(false);
        if clockwise.iter().any(|&c| c != flip) {
            return Err(unwritable(
                &what,
                "its circle pcurves run both ways round (one would need a reflected frame)",
            ));
        }
        let c3 = match &curve {
            Curve3::Line { origin, velocity } => {
                let p = self.point3(*origin);
                let speed = velocity.length();
                let d = self.direction3(*velocity / speed);
                let vid = self.begin();
                let _ = write!(self.out, "VECTOR('',#{d},");
                self.real(speed);
                self.out.push(')');
                self.end();
                self.entity(&format!("LINE('',#{p},#{vid})"))
            }
            Curve3::Conic { ellipse } => {
                let f = ellipse.frame();
                let (a, b) = ellipse.radii();
                let y_sign = if flip { -1.0 } else { 1.0 };
                let ax = self.placement3(f.origin(), f.z() * y_sign, f.x());
                let id = self.begin();
                if a == b {
                    let _ = write!(self.out, "CIRCLE('',#{ax},");
                    self.real(a);
                } else {
                    let _ = write!(self.out, "ELLIPSE('',#{ax},");
                    self.real(a);
                    self.out.push(',');
                    self.real(b);
                }
                self.out.push(')');
                self.end();
                id
            }
            Curve3::Nurbs(n) => {
                if flip {
                    return Err(unwritable(&what, "a B-spline edge with a circle pcurve"));
                }
                self.nurbs(n, Self::point3)
            }
        };
        let mut pcurves = Vec::with_capacity(uses.len());
        let mut faces: Vec<FaceId> = Vec::with_capacity(uses.len());
        for u in &uses {
            let (sid, map) = self.surface(u.surface)?;
            let p = if flip {
                flipped(&u.pcurve, edge.range).map_err(kernel(what.clone()))?
            } else {
                u.pcurve.clone()
            };
            let c2 = self.pcurve2(&p, map, &what)?;
            let ctx = self.ctx2d;
            let rep = self.entity(&format!("DEFINITIONAL_REPRESENTATION('',(#{c2}),#{ctx})"));
            pcurves.push(self.entity(&format!("PCURVE('',#{sid},#{rep})")));
            faces.push(u.face);
        }
        let seam = faces.len() == 2 && faces[0] == faces[1];
        let kind = if seam { "SEAM_CURVE" } else { "SURFACE_CURVE" };
        let id = self.begin();
        let _ = write!(self.out, "{kind}('',#{c3},");
        self.refs(&pcurves);
        self.out.push_str(",.PCURVE_S1.)");
        self.end();
        let sc = id;
        let (v1, v2) = (self.vertex(edge.start)?, self.vertex(edge.end)?);
        let same = if flip { ".F." } else { ".T." };
        let id = self.entity(&format!("EDGE_CURVE('',#{v1},#{v2},#{sc},{same})"));
        self.edges.insert(e, id);
        Ok(id)
    }

    /// A pcurve as a 2D STEP curve in the surface's STEP parameters.
    fn pcurve2(&mut self, p: &Pcurve, map: UvMap, what: &str) -> Result<u64, IoError> {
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

    /// A loop's bound: `EDGE_LOOP` of its edges (poles left out), or, on a whole
    /// sphere (`sphere`: one loop, and only a seam in it), a `VERTEX_LOOP` as OCCT
    /// writes it.
    fn bound(
        &mut self,
        lid: knotwork::topology::LoopId,
        outer: bool,
        sense: bool,
        sphere: bool,
    ) -> Result<u64, IoError> {
        let what = format!("loop {}", lid.index());
        let l = self.m.loop_(lid).map_err(kernel(what.clone()))?;
        let mut kept = Vec::with_capacity(l.coedges.len());
        for c in &l.coedges {
            if !self.degenerate(c.edge)? {
                kept.push((c.edge, c.reversed));
            }
        }
        if kept.is_empty() && !sphere {
            return Err(unwritable(
                &what,
                "every edge of it is degenerate (within its vertex's tolerance of it)",
            ));
        }
        let seam_only = kept.len() == 2 && kept[0].0 == kept[1].0;
        let loop_id = if sphere && (seam_only || kept.is_empty()) {
            let v = match kept.first() {
                Some(&(e, _)) => self.m.edge(e).map_err(kernel(what.clone()))?.start,
                None => {
                    let c = l
                        .coedges
                        .first()
                        .ok_or_else(|| unwritable(&what, "an empty loop"))?;
                    self.m.edge(c.edge).map_err(kernel(what.clone()))?.start
                }
            };
            let v = self.vertex(v)?;
            self.entity(&format!("VERTEX_LOOP('',#{v})"))
        } else {
            let mut oriented = Vec::with_capacity(kept.len());
            for (e, reversed) in kept {
                let ec = self.edge(e)?;
                let o = if reversed { ".F." } else { ".T." };
                oriented.push(self.entity(&format!("ORIENTED_EDGE('',*,*,#{ec},{o})")));
            }
            let id = self.begin();
            self.out.push_str("EDGE_LOOP('',");
            self.refs(&oriented);
            self.out.push(')');
            self.end();
            id
        };
        let kind = if outer {
            "FACE_OUTER_BOUND"
        } else {
            "FACE_BOUND"
        };
        let o = if sense { ".T." } else { ".F." };
        Ok(self.entity(&format!("{kind}('',#{loop_id},{o})")))
    }

    /// `flip` writes the face with its normal reversed (a void's shell, seen from the
    /// void).
    fn face(&mut self, fid: FaceId, flip: bool) -> Result<u64, IoError> {
        let f = self
            .m
            .face(fid)
            .map_err(kernel(format!("face {}", fid.index())))?
            .clone();
        let (sid, _) = self.surface(f.surface)?;
        let sphere =
            matches!(self.m.surface(f.surface), Ok(SurfaceGeom::Sphere(_))) && f.holes.is_empty();
        let same = f.reversed == flip;
        let mut bounds = vec![self.bound(f.outer, true, same, sphere)?];
        for &h in &f.holes {
            bounds.push(self.bound(h, false, same, false)?);
        }
        let id = self.begin();
        self.out.push_str("ADVANCED_FACE('',");
        self.refs(&bounds);
        let s = if same { ".T." } else { ".F." };
        let _ = write!(self.out, ",#{sid},{s})");
        self.end();
        Ok(id)
    }

    /// Records every use of an edge by `faces` (with the face's surface and the
    /// pcurve), and whether they close (every edge used twice).
    fn collect_uses(&mut self, faces: &[FaceId], what: &str) -> Result<bool, IoError> {
        let what = what.to_string();
        let m = self.m;
        let mut count: HashMap<EdgeId, usize> = HashMap::new();
        for &fid in faces {
            let f = m.face(fid).map_err(kernel(what.clone()))?;
            for lid in std::iter::once(&f.outer).chain(&f.holes) {
                let l = m.loop_(*lid).map_err(kernel(what.clone()))?;
                for c in &l.coedges {
                    if self.degenerate(c.edge)? {
                        continue;
                    }
                    *count.entry(c.edge).or_default() += 1;
                    self.uses.entry(c.edge).or_default().push(EdgeUse {
                        surface: f.surface,
                        pcurve: c.pcurve.clone(),
                        face: fid,
                    });
                }
            }
        }
        Ok(count.values().all(|&n| n == 2))
    }

    /// A shell's `CLOSED_SHELL` or `OPEN_SHELL`.
    fn shell(&mut self, shell: ShellId, flip: bool) -> Result<(u64, bool), IoError> {
        let what = format!("shell {}", shell.index());
        let faces = self
            .m
            .shell(shell)
            .map_err(kernel(what.clone()))?
            .faces
            .clone();
        self.shell_of(&faces, flip, &what)
    }

    /// The connected parts of a free shell, each its own STEP shell (OCCT splits a
    /// shell whose faces do not all connect, and warns).
    fn free_shells(&mut self, shell: ShellId) -> Result<Vec<u64>, IoError> {
        let what = format!("shell {}", shell.index());
        let m = self.m;
        let faces = m.shell(shell).map_err(kernel(what.clone()))?.faces.clone();
        // faces that share an edge other than a pole's
        let mut poles = std::collections::HashSet::new();
        for &fid in &faces {
            let f = m.face(fid).map_err(kernel(what.clone()))?;
            for lid in std::iter::once(&f.outer).chain(&f.holes) {
                for c in &m.loop_(*lid).map_err(kernel(what.clone()))?.coedges {
                    if self.degenerate(c.edge)? {
                        poles.insert(c.edge);
                    }
                }
            }
        }
        let parts = components::connected_faces(m, &faces, |e| !poles.contains(&e))
            .map_err(kernel(what.clone()))?;
        let mut out = Vec::with_capacity(parts.len());
        for part in parts {
            out.push(self.shell_of(&part, false, &what)?.0);
        }
        Ok(out)
    }

    fn shell_of(
        &mut self,
        faces: &[FaceId],
        flip: bool,
        what: &str,
    ) -> Result<(u64, bool), IoError> {
        let closed = self.collect_uses(faces, what)?;
        let mut ids = Vec::with_capacity(faces.len());
        for &f in faces {
            ids.push(self.face(f, flip)?);
        }
        let kind = if closed { "CLOSED_SHELL" } else { "OPEN_SHELL" };
        let id = self.begin();
        let _ = write!(self.out, "{kind}('',");
        self.refs(&ids);
        self.out.push(')');
        self.end();
        Ok((id, closed))
    }

    fn solid(&mut self, s: SolidId) -> Result<u64, IoError> {
        let what = format!("solid {}", s.index());
        let shells = self
            .m
            .solid(s)
            .map_err(kernel(what.clone()))?
            .shells
            .clone();
        let Some((&outer, voids)) = shells.split_first() else {
            return Err(unwritable(&what, "a solid without shells"));
        };
        let (o, closed) = self.shell(outer, false)?;
        if !closed {
            return Err(unwritable(&what, "its outer shell is open"));
        }
        if voids.is_empty() {
            return Ok(self.entity(&format!("MANIFOLD_SOLID_BREP('',#{o})")));
        }
        let mut vs = Vec::with_capacity(voids.len());
        for &v in voids {
            // STEP's void is a closed shell facing out of the void, used reversed
            let (id, closed) = self.shell(v, true)?;
            if !closed {
                return Err(unwritable(&what, "a void shell is open"));
            }
            vs.push(self.entity(&format!("ORIENTED_CLOSED_SHELL('',*,#{id},.F.)")));
        }
        let id = self.begin();
        let _ = write!(self.out, "BREP_WITH_VOIDS('',#{o},");
        self.refs(&vs);
        self.out.push(')');
        self.end();
        Ok(id)
    }

    /// Units, uncertainty and the 3D context; returns the context's id.
    fn context(&mut self, units: Units) -> u64 {
        let length = match units.si_prefix() {
            Ok(prefix) => {
                let prefix = prefix.map_or("$".to_string(), |p| format!(".{p}."));
                self.entity(&format!(
                    "( LENGTH_UNIT() NAMED_UNIT(*) SI_UNIT({prefix},.METRE.) )"
                ))
            }
            Err(mm_per_unit) => {
                let mm = self.entity("( LENGTH_UNIT() NAMED_UNIT(*) SI_UNIT(.MILLI.,.METRE.) )");
                let m = self.begin();
                self.out
                    .push_str("LENGTH_MEASURE_WITH_UNIT(LENGTH_MEASURE(");
                self.real(mm_per_unit);
                let _ = write!(self.out, "),#{mm})");
                self.end();
                let dim = self.entity("DIMENSIONAL_EXPONENTS(1.,0.,0.,0.,0.,0.,0.)");
                let name = match units {
                    Units::Ft => "FOOT",
                    Units::Yd => "YARD",
                    Units::Mil => "MIL",
                    _ => "INCH",
                };
                self.entity(&format!(
                    "( CONVERSION_BASED_UNIT('{name}',#{m}) LENGTH_UNIT() NAMED_UNIT(#{dim}) )"
                ))
            }
        };
        let angle = self.entity("( NAMED_UNIT(*) PLANE_ANGLE_UNIT() SI_UNIT($,.RADIAN.) )");
        let solid = self.entity("( NAMED_UNIT(*) SI_UNIT($,.STERADIAN.) SOLID_ANGLE_UNIT() )");
        let u = self.begin();
        self.out
            .push_str("UNCERTAINTY_MEASURE_WITH_UNIT(LENGTH_MEASURE(");
        self.real(self.m.tolerance().get());
        let _ = write!(
            self.out,
            "),#{length},'distance_accuracy_value','confusion accuracy')"
        );
        self.end();
        self.entity(&format!(
            "( GEOMETRIC_REPRESENTATION_CONTEXT(3) GLOBAL_UNCERTAINTY_ASSIGNED_CONTEXT((#{u})) \
             GLOBAL_UNIT_ASSIGNED_CONTEXT((#{length},#{angle},#{solid})) \
             REPRESENTATION_CONTEXT('Context #1','3D Context with UNIT and UNCERTAINTY') )"
        ))
    }

    fn data(&mut self, bodies: &Bodies, o: &WriteOptions) -> Result<(), IoError> {
        if bodies.solids.is_empty() && bodies.shells.is_empty() {
            return Err(unwritable(
                "the model",
                "nothing to write: no solids or shells",
            ));
        }
        let app = self
            .entity("APPLICATION_CONTEXT('core data for automotive mechanical design processes')");
        self.entity(&format!(
            "APPLICATION_PROTOCOL_DEFINITION('international standard','automotive_design',2000,#{app})"
        ));
        let pc = self.entity(&format!("PRODUCT_CONTEXT('',#{app},'mechanical')"));
        let id = self.begin();
        self.out.push_str("PRODUCT(");
        push_string(&mut self.out, &o.name);
        self.out.push(',');
        push_string(&mut self.out, &o.name);
        let _ = write!(self.out, ",'',(#{pc}))");
        self.end();
        let product = id;
        self.entity(&format!(
            "PRODUCT_RELATED_PRODUCT_CATEGORY('part',$,(#{product}))"
        ));
        let pdf = self.entity(&format!("PRODUCT_DEFINITION_FORMATION('','',#{product})"));
        let pdc = self.entity(&format!(
            "PRODUCT_DEFINITION_CONTEXT('part definition',#{app},'design')"
        ));
        let pd = self.entity(&format!("PRODUCT_DEFINITION('design','',#{pdf},#{pdc})"));
        let pds = self.entity(&format!("PRODUCT_DEFINITION_SHAPE('','',#{pd})"));
        let ctx = self.context(o.units);
        self.ctx2d = self.entity(
            "( GEOMETRIC_REPRESENTATION_CONTEXT(2) PARAMETRIC_REPRESENTATION_CONTEXT() \
             REPRESENTATION_CONTEXT('2D SPACE','') )",
        );
        let origin = self.placement3(DVec3::ZERO, DVec3::Z, DVec3::X);
        let mut solids = vec![origin];
        for &s in &bodies.solids {
            solids.push(self.solid(s)?);
        }
        let mut shells = Vec::new();
        for &s in &bodies.shells {
            shells.extend(self.free_shells(s)?);
        }
        let brep = (!bodies.solids.is_empty()).then(|| {
            let id = self.begin();
            self.out.push_str("ADVANCED_BREP_SHAPE_REPRESENTATION('',");
            self.refs(&solids);
            let _ = write!(self.out, ",#{ctx})");
            self.end();
            id
        });
        let surf = (!shells.is_empty()).then(|| {
            let id = self.begin();
            self.out.push_str("SHELL_BASED_SURFACE_MODEL('',");
            self.refs(&shells);
            self.out.push(')');
            self.end();
            self.entity(&format!(
                "MANIFOLD_SURFACE_SHAPE_REPRESENTATION('',(#{origin},#{id}),#{ctx})"
            ))
        });
        let rep = match (brep, surf) {
            (Some(r), None) | (None, Some(r)) => r,
            (Some(b), Some(s)) => {
                let top = self.entity(&format!("SHAPE_REPRESENTATION('',(#{origin}),#{ctx})"));
                for r in [b, s] {
                    self.entity(&format!(
                        "SHAPE_REPRESENTATION_RELATIONSHIP('','',#{top},#{r})"
                    ));
                }
                top
            }
            (None, None) => unreachable!("checked above: some solid or shell is written"),
        };
        self.entity(&format!("SHAPE_DEFINITION_REPRESENTATION(#{pds},#{rep})"));
        self.out.push_str("ENDSEC;\nEND-ISO-10303-21;\n");
        Ok(())
    }
}

/// `p(-s)` over `[-t1, -t0]`: the pcurve of an edge whose 3D curve is written the other
/// way round.
fn flipped(p: &Pcurve, (t0, t1): (f64, f64)) -> knotwork::Result<Pcurve> {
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
fn iso_curve(s: &SurfaceGeom, o: DVec2, d: DVec2) -> Option<Curve3> {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reals_have_a_point_and_read_back_exactly() {
        let mut out = String::new();
        let mut buf = zmij_buffer();
        for x in [
            0.0,
            -0.0,
            1.0,
            -2.5,
            100.0,
            1e-7,
            1.5e-300,
            6.02e23,
            std::f64::consts::PI,
            f64::MAX,
            f64::MIN_POSITIVE,
            5e-324,
        ] {
            out.clear();
            push_real(&mut out, &mut buf, x);
            assert!(out.contains('.'), "{out}");
            assert!(!out.contains('e'), "{out}: exponents are written E");
            let body = format!("#1=CARTESIAN_POINT('',({out},0.,0.));");
            let text = format!(
                "ISO-10303-21;\nHEADER;\nFILE_DESCRIPTION((''),'2;1');\nFILE_NAME('','',(''),(''),'','','');\nFILE_SCHEMA(('X'));\nENDSEC;\nDATA;\n{body}\nENDSEC;\nEND-ISO-10303-21;\n"
            );
            let x2 = crate::step::part21::parse("r.step", &text).unwrap();
            let p = &x2.instances[0].records[0].1[1];
            let crate::step::part21::Param::List(l) = p else {
                panic!("{p:?}")
            };
            let crate::step::part21::Param::Real(r) = l[0] else {
                panic!("{:?}", l[0])
            };
            assert_eq!(r.to_bits(), x.to_bits(), "{out}");
        }
    }

    fn zmij_buffer() -> RealBuffer {
        RealBuffer::new()
    }
}
