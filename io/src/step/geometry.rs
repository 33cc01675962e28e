//! STEP geometry entities mapped to kernel geometry: points, directions, placements,
//! lines, circles, ellipses, B-spline curves and surfaces (simple and complex rational
//! forms), planes, cylinders, cones, spheres and tori. Every error names the instance it
//! is about and its line; references are followed to a bounded depth, so a reference
//! cycle is an error, not a stack overflow.

use super::conics::UnboundedConic;
use super::part21::{Exchange, Instance, Param};
use crate::IoError;
use knotwork::geometry::{Cone, Cylinder, Ellipse, Frame, Line, Plane, Sphere, Torus};
use knotwork::geometry::{CurveGeom, SurfaceGeom};
use knotwork::math::{DVec2, DVec3};
use knotwork::nurbs::{NurbsCurve2, NurbsCurve3, NurbsSurface3};

/// How deep geometry may refer to geometry (a curve's placement's point, ...).
const MAX_DEPTH: usize = 32;
/// Control points of one B-spline curve or surface more than this are refused.
pub const MAX_CONTROL_POINTS: usize = 1 << 22;

/// A 3D curve and how its parameter relates to the file's: `t_kernel = scale * t_step`
/// (a STEP line runs `p + t v` with `|v|` the vector's magnitude; the kernel's lines are
/// parametrized by length).
#[derive(Debug, Clone, PartialEq)]
pub struct StepCurve {
    pub geom: CurveGeom,
    pub scale: f64,
}

/// Reads geometry out of an exchange structure.
pub struct StepGeometry<'a> {
    pub x: &'a Exchange,
    pub path: &'a str,
    /// Multiplies plane-angle values into radians (1 for a file in radians).
    pub angle_unit: f64,
    /// Multiplies the file's lengths into the model's unit (1 unless the context being
    /// read has another length unit than the model).
    pub length: f64,
}

fn kind(p: &Param) -> &'static str {
    match p {
        Param::Ref(_) => "a reference",
        Param::Integer(_) => "an integer",
        Param::Real(_) => "a real",
        Param::String(_) => "a string",
        Param::Enum(_) => "an enumeration",
        Param::Binary(_) => "a binary",
        Param::List(_) => "a list",
        Param::Typed(..) => "a typed value",
        Param::Unset => "$",
        Param::Derived => "*",
    }
}

impl<'a> StepGeometry<'a> {
    pub fn new(x: &'a Exchange, path: &'a str) -> Self {
        StepGeometry {
            x,
            path,
            angle_unit: 1.0,
            length: 1.0,
        }
    }

    /// An error about instance `i`.
    pub fn error(&self, i: &Instance, message: impl Into<String>) -> IoError {
        IoError::Entity {
            path: self.path.to_string(),
            id: i.id,
            line: i.line,
            message: message.into(),
            fault: crate::EntityFault::Malformed,
        }
    }

    /// The instance `#id`, referred to by `from`.
    pub fn get(&self, from: &Instance, id: u64) -> Result<&'a Instance, IoError> {
        self.x.get(id).ok_or_else(|| {
            self.error(
                from,
                format!("refers to #{id}, which the file does not define"),
            )
        })
    }

    /// The single record of a simple instance, checked for its name and attribute count.
    pub fn simple<'b>(
        &self,
        i: &'b Instance,
        name: &str,
        count: usize,
    ) -> Result<&'b [Param], IoError> {
        let p = i
            .record(name)
            .ok_or_else(|| self.error(i, format!("expected {name}")))?;
        if p.len() != count {
            return Err(self.error(
                i,
                format!("{name} has {} attributes, expected {count}", p.len()),
            ));
        }
        Ok(p)
    }

    pub fn real(&self, i: &Instance, p: &Param, what: &str) -> Result<f64, IoError> {
        let x = match p {
            Param::Real(x) => *x,
            Param::Integer(n) => *n as f64,
            Param::Typed(_, inner) => return self.real(i, inner, what),
            other => {
                return Err(self.error(i, format!("{what} must be a number, found {}", kind(other))))
            }
        };
        if x.is_finite() {
            Ok(x)
        } else {
            Err(self.error(i, format!("{what} is not finite")))
        }
    }

    pub fn int(&self, i: &Instance, p: &Param, what: &str) -> Result<i64, IoError> {
        match p {
            Param::Integer(n) => Ok(*n),
            other => Err(self.error(
                i,
                format!("{what} must be an integer, found {}", kind(other)),
            )),
        }
    }

    pub fn list<'b>(&self, i: &Instance, p: &'b Param, what: &str) -> Result<&'b [Param], IoError> {
        match p {
            Param::List(l) => Ok(l),
            other => Err(self.error(i, format!("{what} must be a list, found {}", kind(other)))),
        }
    }

    pub fn reference(&self, i: &Instance, p: &Param, what: &str) -> Result<u64, IoError> {
        match p {
            Param::Ref(r) => Ok(*r),
            other => Err(self.error(
                i,
                format!("{what} must be a reference, found {}", kind(other)),
            )),
        }
    }

    fn coords(&self, i: &Instance, p: &Param, n: usize) -> Result<Vec<f64>, IoError> {
        let l = self.list(i, p, "the coordinates")?;
        if l.len() != n {
            return Err(self.error(i, format!("has {} coordinates, expected {n}", l.len())));
        }
        l.iter().map(|c| self.real(i, c, "a coordinate")).collect()
    }

    /// `CARTESIAN_POINT` in 3D, in the model's unit.
    pub fn point3(&self, id: u64, from: &Instance) -> Result<DVec3, IoError> {
        let i = self.get(from, id)?;
        let p = self.simple(i, "CARTESIAN_POINT", 2)?;
        let c = self.coords(i, &p[1], 3)?;
        Ok(DVec3::new(c[0], c[1], c[2]) * self.length)
    }

    /// A length (a radius, a magnitude) in the model's unit.
    pub fn length(&self, i: &Instance, p: &Param, what: &str) -> Result<f64, IoError> {
        Ok(self.real(i, p, what)? * self.length)
    }

    /// `CARTESIAN_POINT` in 2D (a pcurve's).
    pub fn point2(&self, id: u64, from: &Instance) -> Result<DVec2, IoError> {
        let i = self.get(from, id)?;
        let p = self.simple(i, "CARTESIAN_POINT", 2)?;
        let c = self.coords(i, &p[1], 2)?;
        Ok(DVec2::new(c[0], c[1]))
    }

    fn direction(&self, id: u64, from: &Instance, n: usize) -> Result<Vec<f64>, IoError> {
        let i = self.get(from, id)?;
        let p = self.simple(i, "DIRECTION", 2)?;
        let c = self.coords(i, &p[1], n)?;
        let len = c.iter().map(|x| x * x).sum::<f64>().sqrt();
        if !(len > 0.0 && len.is_finite()) {
            return Err(self.error(i, "a direction of zero length"));
        }
        Ok(c.iter().map(|x| x / len).collect())
    }

    /// `DIRECTION` in 3D, normalized.
    pub fn direction3(&self, id: u64, from: &Instance) -> Result<DVec3, IoError> {
        let c = self.direction(id, from, 3)?;
        Ok(DVec3::new(c[0], c[1], c[2]))
    }

    /// `DIRECTION` in 2D, normalized.
    pub fn direction2(&self, id: u64, from: &Instance) -> Result<DVec2, IoError> {
        let c = self.direction(id, from, 2)?;
        Ok(DVec2::new(c[0], c[1]))
    }

    /// `VECTOR(name, direction, magnitude)` as (unit direction, magnitude).
    fn vector<T>(
        &self,
        id: u64,
        from: &Instance,
        dir: impl Fn(&Self, u64, &Instance) -> Result<T, IoError>,
    ) -> Result<(T, f64), IoError> {
        let i = self.get(from, id)?;
        let p = self.simple(i, "VECTOR", 3)?;
        let d = dir(self, self.reference(i, &p[1], "the orientation")?, i)?;
        let m = self.real(i, &p[2], "the magnitude")?;
        if m <= 0.0 {
            return Err(self.error(
                i,
                format!("a vector's magnitude must be positive, found {m}"),
            ));
        }
        Ok((d, m))
    }

    /// `AXIS2_PLACEMENT_3D(name, location, axis, ref_direction)`, with OCCT's defaults
    /// for a missing axis (z) or reference direction (`gp_Ax2`'s rule).
    pub fn placement3(&self, id: u64, from: &Instance) -> Result<Frame, IoError> {
        let i = self.get(from, id)?;
        let p = self.simple(i, "AXIS2_PLACEMENT_3D", 4)?;
        let o = self.point3(self.reference(i, &p[1], "the location")?, i)?;
        let z = match &p[2] {
            Param::Unset => DVec3::Z,
            q => self.direction3(self.reference(i, q, "the axis")?, i)?,
        };
        let frame = match &p[3] {
            Param::Unset => Frame::from_normal(o, z),
            q => Frame::new(
                o,
                z,
                self.direction3(self.reference(i, q, "the reference direction")?, i)?,
            ),
        };
        frame.map_err(|e| self.error(i, e.to_string()))
    }

    /// A 3D curve: `LINE`, `CIRCLE`, `ELLIPSE`, a B-spline curve (simple, Bezier, uniform,
    /// quasi-uniform or complex rational), or the 3D curve of a `SURFACE_CURVE` /
    /// `SEAM_CURVE`.
    pub fn curve3(&self, id: u64, from: &Instance) -> Result<StepCurve, IoError> {
        self.curve3_at(id, from, 0)
    }

    fn curve3_at(&self, id: u64, from: &Instance, depth: usize) -> Result<StepCurve, IoError> {
        let i = self.get(from, id)?;
        if depth > MAX_DEPTH {
            return Err(self.error(i, "curves refer to curves too deeply (a reference cycle?)"));
        }
        let name = i.records[0].0.as_str();
        let plain = |g| {
            Ok(StepCurve {
                geom: g,
                scale: 1.0,
            })
        };
        match name {
            "LINE" if !i.is_complex() => {
                let p = self.simple(i, "LINE", 3)?;
                let o = self.point3(self.reference(i, &p[1], "the point")?, i)?;
                let (d, m) =
                    self.vector(self.reference(i, &p[2], "the vector")?, i, Self::direction3)?;
                let line = Line::from_unit(o, d).map_err(|e| self.error(i, e.to_string()))?;
                Ok(StepCurve {
                    geom: CurveGeom::Line(line),
                    scale: m * self.length,
                })
            }
            "CIRCLE" if !i.is_complex() => {
                let p = self.simple(i, "CIRCLE", 3)?;
                let f = self.placement3(self.reference(i, &p[1], "the position")?, i)?;
                let r = self.length(i, &p[2], "the radius")?;
                plain(CurveGeom::Ellipse(
                    Ellipse::circle(f, r).map_err(|e| self.error(i, e.to_string()))?,
                ))
            }
            "ELLIPSE" if !i.is_complex() => {
                let p = self.simple(i, "ELLIPSE", 4)?;
                let f = self.placement3(self.reference(i, &p[1], "the position")?, i)?;
                let (a, b) = (
                    self.length(i, &p[2], "semi_axis_1")?,
                    self.length(i, &p[3], "semi_axis_2")?,
                );
                plain(CurveGeom::Ellipse(
                    Ellipse::new(f, a, b).map_err(|e| self.error(i, e.to_string()))?,
                ))
            }
            "SURFACE_CURVE" | "SEAM_CURVE" if !i.is_complex() => {
                let p = self.simple(i, name, 4)?;
                self.curve3_at(self.reference(i, &p[1], "curve_3d")?, i, depth + 1)
            }
            // an edge's vertices bound it, so a trimmed curve is its basis curve
            "TRIMMED_CURVE" if !i.is_complex() => {
                let p = self.simple(i, name, 6)?;
                self.curve3_at(self.reference(i, &p[1], "the basis curve")?, i, depth + 1)
            }
            _ if is_bspline_curve(i) => {
                let (degree, pts, knots, weights) = self.bspline_curve(i, 3)?;
                let pts: Vec<DVec3> = pts
                    .iter()
                    .map(|c| DVec3::new(c[0], c[1], c[2]) * self.length)
                    .collect();
                let c = NurbsCurve3::new(degree, knots, pts, weights)
                    .map_err(|e| self.error(i, e.to_string()))?;
                plain(CurveGeom::Nurbs(c))
            }
            "HYPERBOLA" | "PARABOLA" => Err(self.error(
                i,
                format!("a {name} is read only as an edge's curve, bounded by its vertices"),
            )),
            other => Err(self.error(i, format!("{other} is not a supported 3D curve"))),
        }
    }

    /// The `HYPERBOLA` or `PARABOLA` an edge's curve is (through `SURFACE_CURVE`,
    /// `SEAM_CURVE` and `TRIMMED_CURVE`), if it is one.
    pub fn unbounded_conic(
        &self,
        id: u64,
        from: &Instance,
    ) -> Result<Option<UnboundedConic>, IoError> {
        let (mut id, mut from) = (id, from);
        for _ in 0..MAX_DEPTH {
            let i = self.get(from, id)?;
            let name = i.records[0].0.as_str();
            return match name {
                "SURFACE_CURVE" | "SEAM_CURVE" | "TRIMMED_CURVE" if !i.is_complex() => {
                    let p = &i.records[0].1;
                    let Some(next) = p.get(1) else {
                        return Err(self.error(i, format!("{name} has no curve")));
                    };
                    id = self.reference(i, next, "the curve")?;
                    from = i;
                    continue;
                }
                "HYPERBOLA" if !i.is_complex() => {
                    let p = self.simple(i, name, 4)?;
                    let frame = self.placement3(self.reference(i, &p[1], "the position")?, i)?;
                    let a = self.length(i, &p[2], "semi_axis")?;
                    let b = self.length(i, &p[3], "semi_imag_axis")?;
                    if !(a > 0.0 && b > 0.0) {
                        return Err(self.error(i, "a hyperbola's semi-axes must be positive"));
                    }
                    Ok(Some(UnboundedConic::Hyperbola { frame, a, b }))
                }
                "PARABOLA" if !i.is_complex() => {
                    let p = self.simple(i, name, 3)?;
                    let frame = self.placement3(self.reference(i, &p[1], "the position")?, i)?;
                    let focal = self.length(i, &p[2], "focal_dist")?;
                    if focal == 0.0 {
                        return Err(self.error(i, "a parabola's focal distance must not be 0"));
                    }
                    Ok(Some(UnboundedConic::Parabola { frame, focal }))
                }
                _ => Ok(None),
            };
        }
        Err(self.error(
            from,
            "curves refer to curves too deeply (a reference cycle?)",
        ))
    }

    /// A pcurve's 2D curve, in the file's parameters: `LINE`, `CIRCLE` (as an
    /// angle-parametrized [`knotwork::geometry::Pcurve`] over `domain`), a B-spline curve, or the basis of a
    /// `TRIMMED_CURVE`. `None` for 2D curves a pcurve cannot hold (ellipses, ...).
    pub fn curve2(
        &self,
        id: u64,
        from: &Instance,
        domain: (f64, f64),
    ) -> Result<Option<knotwork::geometry::Pcurve>, IoError> {
        use knotwork::geometry::Pcurve;
        let mut id = id;
        let mut from = from;
        for _ in 0..MAX_DEPTH {
            let i = self.get(from, id)?;
            let name = i.records[0].0.as_str();
            let wrap = |r: knotwork::Result<Pcurve>| r.map_err(|e| self.error(i, e.to_string()));
            return match name {
                "LINE" if !i.is_complex() => {
                    let p = self.simple(i, "LINE", 3)?;
                    let o = self.point2(self.reference(i, &p[1], "the point")?, i)?;
                    let (d, m) =
                        self.vector(self.reference(i, &p[2], "the vector")?, i, Self::direction2)?;
                    wrap(Pcurve::line(o, d * m, domain)).map(Some)
                }
                "CIRCLE" if !i.is_complex() => {
                    let p = self.simple(i, "CIRCLE", 3)?;
                    let a = self.get(i, self.reference(i, &p[1], "the position")?)?;
                    let ap = self.simple(a, "AXIS2_PLACEMENT_2D", 3)?;
                    let c = self.point2(self.reference(a, &ap[1], "the location")?, a)?;
                    let x = match &ap[2] {
                        Param::Unset => DVec2::X,
                        q => {
                            self.direction2(self.reference(a, q, "the reference direction")?, a)?
                        }
                    };
                    let r = self.real(i, &p[2], "the radius")?;
                    wrap(Pcurve::circle(c, r, x.y.atan2(x.x), 1.0, domain)).map(Some)
                }
                "TRIMMED_CURVE" if !i.is_complex() => {
                    let p = self.simple(i, name, 6)?;
                    from = i;
                    id = self.reference(i, &p[1], "the basis curve")?;
                    continue;
                }
                _ if is_bspline_curve(i) => self.bspline2(i).map(|c| Some(Pcurve::Nurbs(c))),
                _ => Ok(None),
            };
        }
        Err(self.error(from, "trimmed curves nest too deeply (a reference cycle?)"))
    }

    /// A B-spline curve in 2D (a pcurve's B-spline).
    pub fn bspline2(&self, i: &Instance) -> Result<NurbsCurve2, IoError> {
        let (degree, pts, knots, weights) = self.bspline_curve(i, 2)?;
        let pts: Vec<DVec2> = pts.iter().map(|c| DVec2::new(c[0], c[1])).collect();
        NurbsCurve2::new(degree, knots, pts, weights).map_err(|e| self.error(i, e.to_string()))
    }

    /// Degree, control points (as coordinate lists of `dim`), the flat knot vector and
    /// the weights of a B-spline curve instance in any of its forms.
    #[allow(clippy::type_complexity)]
    fn bspline_curve(
        &self,
        i: &Instance,
        dim: usize,
    ) -> Result<(usize, Vec<Vec<f64>>, Vec<f64>, Option<Vec<f64>>), IoError> {
        // simple forms carry everything in one record after the name; complex ones split
        // it into B_SPLINE_CURVE, B_SPLINE_CURVE_WITH_KNOTS and RATIONAL_B_SPLINE_CURVE
        let (base, with_knots, rational): (Vec<&Param>, Option<Vec<&Param>>, Option<&Param>) =
            if let Some(b) = i.record("B_SPLINE_CURVE") {
                (
                    b.iter().collect(),
                    i.record("B_SPLINE_CURVE_WITH_KNOTS")
                        .map(|k| k.iter().collect()),
                    i.record("RATIONAL_B_SPLINE_CURVE").and_then(|r| r.first()),
                )
            } else {
                let (name, p) = &i.records[0];
                if p.is_empty() {
                    return Err(self.error(i, format!("{name} has no attributes")));
                }
                let rest: Vec<&Param> = p[1..].iter().collect();
                match name.as_str() {
                    "B_SPLINE_CURVE_WITH_KNOTS" if rest.len() == 8 => {
                        (rest[..5].to_vec(), Some(rest[5..].to_vec()), None)
                    }
                    "BEZIER_CURVE" | "UNIFORM_CURVE" | "QUASI_UNIFORM_CURVE" if rest.len() == 5 => {
                        (rest, None, None)
                    }
                    other => {
                        return Err(self.error(i, format!("{other} has {} attributes", p.len())))
                    }
                }
            };
        if base.len() != 5 {
            return Err(self.error(
                i,
                format!("B_SPLINE_CURVE has {} attributes, expected 5", base.len()),
            ));
        }
        let degree = self.int(i, base[0], "the degree")?;
        if !(1..=knotwork::nurbs::MAX_DEGREE as i64).contains(&degree) {
            return Err(self.error(
                i,
                format!(
                    "degree {degree} is outside 1..={}",
                    knotwork::nurbs::MAX_DEGREE
                ),
            ));
        }
        let degree = degree as usize;
        let refs = self.list(i, base[1], "the control points")?;
        if refs.len() > MAX_CONTROL_POINTS {
            return Err(self.error(
                i,
                format!(
                    "{} control points is above the limit {MAX_CONTROL_POINTS}",
                    refs.len()
                ),
            ));
        }
        let mut pts = Vec::with_capacity(refs.len());
        for r in refs {
            let pi = self.get(i, self.reference(i, r, "a control point")?)?;
            let p = self.simple(pi, "CARTESIAN_POINT", 2)?;
            pts.push(self.coords(pi, &p[1], dim)?);
        }
        let n = pts.len();
        let knots = match with_knots {
            Some(k) => {
                if k.len() != 3 {
                    return Err(self.error(
                        i,
                        "B_SPLINE_CURVE_WITH_KNOTS needs multiplicities, knots and a knot type",
                    ));
                }
                let mults = self.list(i, k[0], "the multiplicities")?;
                let vals = self.list(i, k[1], "the knots")?;
                if mults.len() != vals.len() {
                    return Err(self.error(
                        i,
                        format!("{} multiplicities for {} knots", mults.len(), vals.len()),
                    ));
                }
                let mut flat = Vec::new();
                for (m, v) in mults.iter().zip(vals) {
                    let m = self.int(i, m, "a multiplicity")?;
                    if m < 1 || m as usize > degree + 1 {
                        return Err(self
                            .error(i, format!("multiplicity {m} is outside 1..={}", degree + 1)));
                    }
                    let v = self.real(i, v, "a knot")?;
                    flat.extend(std::iter::repeat_n(v, m as usize));
                    if flat.len() > n + degree + 1 {
                        break;
                    }
                }
                flat
            }
            None => {
                let kind = implicit_kind(i, "CURVE")
                    .ok_or_else(|| self.error(i, "a B-spline curve without knots"))?;
                implicit_knots(kind, n, degree).map_err(|m| self.error(i, m))?
            }
        };
        let weights = match rational {
            Some(w) => {
                let w = self.list(i, w, "the weights")?;
                Some(
                    w.iter()
                        .map(|x| self.real(i, x, "a weight"))
                        .collect::<Result<Vec<_>, _>>()?,
                )
            }
            None => None,
        };
        Ok((degree, pts, knots, weights))
    }

    /// A surface: `PLANE`, `CYLINDRICAL_SURFACE`, `CONICAL_SURFACE`, `SPHERICAL_SURFACE`,
    /// `TOROIDAL_SURFACE`, or a B-spline surface with knots (simple or complex rational).
    pub fn surface(&self, id: u64, from: &Instance) -> Result<SurfaceGeom, IoError> {
        let i = self.get(from, id)?;
        let name = i.records[0].0.as_str();
        let wrap = |r: knotwork::Result<SurfaceGeom>| r.map_err(|e| self.error(i, e.to_string()));
        match name {
            "PLANE" if !i.is_complex() => {
                let p = self.simple(i, "PLANE", 2)?;
                let frame = self.placement3(self.reference(i, &p[1], "the position")?, i)?;
                Ok(SurfaceGeom::Plane(Plane { frame }))
            }
            "CYLINDRICAL_SURFACE" if !i.is_complex() => {
                let p = self.simple(i, name, 3)?;
                let f = self.placement3(self.reference(i, &p[1], "the position")?, i)?;
                let r = self.length(i, &p[2], "the radius")?;
                wrap(Cylinder::new(f, r).map(SurfaceGeom::Cylinder))
            }
            "CONICAL_SURFACE" if !i.is_complex() => {
                let p = self.simple(i, name, 4)?;
                let f = self.placement3(self.reference(i, &p[1], "the position")?, i)?;
                let r = self.length(i, &p[2], "the radius")?;
                let a = self.real(i, &p[3], "the semi-angle")? * self.angle_unit;
                wrap(Cone::new(f, r, a).map(SurfaceGeom::Cone))
            }
            "SPHERICAL_SURFACE" if !i.is_complex() => {
                let p = self.simple(i, name, 3)?;
                let f = self.placement3(self.reference(i, &p[1], "the position")?, i)?;
                let r = self.length(i, &p[2], "the radius")?;
                wrap(Sphere::new(f, r).map(SurfaceGeom::Sphere))
            }
            "TOROIDAL_SURFACE" if !i.is_complex() => {
                let p = self.simple(i, name, 4)?;
                let f = self.placement3(self.reference(i, &p[1], "the position")?, i)?;
                let (a, b) = (
                    self.length(i, &p[2], "the major radius")?,
                    self.length(i, &p[3], "the minor radius")?,
                );
                wrap(Torus::new(f, a, b).map(SurfaceGeom::Torus))
            }
            _ if i.record("B_SPLINE_SURFACE").is_some()
                || matches!(
                    name,
                    "B_SPLINE_SURFACE_WITH_KNOTS"
                        | "BEZIER_SURFACE"
                        | "UNIFORM_SURFACE"
                        | "QUASI_UNIFORM_SURFACE"
                ) =>
            {
                self.bspline_surface(i).map(SurfaceGeom::Nurbs)
            }
            other => Err(self.error(i, format!("{other} is not a supported surface"))),
        }
    }

    /// True for the swept surfaces, which are unbounded or need the extent of the face
    /// on them: `SURFACE_OF_LINEAR_EXTRUSION`, `SURFACE_OF_REVOLUTION`.
    pub fn is_swept(&self, id: u64, from: &Instance) -> Result<bool, IoError> {
        let i = self.get(from, id)?;
        Ok(matches!(
            i.records[0].0.as_str(),
            "SURFACE_OF_LINEAR_EXTRUSION" | "SURFACE_OF_REVOLUTION"
        ))
    }

    /// A swept surface as a NURBS surface covering `points` (samples of the face's
    /// edges). An extrusion `C(u) + v V` of a B-spline keeps the file's parameters
    /// exactly (v over a range found from the points and `C`'s control points, which
    /// bound it); an extruded conic and a surface of revolution (u around the axis, a
    /// rational arc over the whole turn) do not, so their pcurves are projected: the
    /// flag says whether the file's parameters still hold.
    pub fn swept_surface(
        &self,
        id: u64,
        from: &Instance,
        points: &[DVec3],
    ) -> Result<(SurfaceGeom, bool), IoError> {
        let i = self.get(from, id)?;
        let name = i.records[0].0.as_str();
        let wrap = |r: knotwork::Result<NurbsSurface3>| {
            r.map(SurfaceGeom::Nurbs)
                .map_err(|e| self.error(i, e.to_string()))
        };
        let basis = |p: &Param| -> Result<(NurbsCurve3, bool), IoError> {
            let c = self.curve3(self.reference(i, p, "the swept curve")?, i)?;
            match c.geom {
                CurveGeom::Nurbs(n) => Ok((n, true)),
                CurveGeom::Ellipse(e) => e
                    .to_nurbs(0.0, std::f64::consts::TAU)
                    .map(|n| (n, false))
                    .map_err(|e| self.error(i, e.to_string())),
                _ => Err(self.error(i, "a swept line (write the plane as a PLANE)")),
            }
        };
        match name {
            "SURFACE_OF_LINEAR_EXTRUSION" if !i.is_complex() => {
                let p = self.simple(i, name, 3)?;
                let (c, keeps) = basis(&p[1])?;
                let (d, m) = self.vector(
                    self.reference(i, &p[2], "the extrusion axis")?,
                    i,
                    Self::direction3,
                )?;
                let m = m * self.length;
                let v = d * m;
                let along = |q: DVec3| q.dot(d) / m;
                let (cmin, cmax) = c
                    .control_points()
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), q| {
                        (a.min(along(*q)), b.max(along(*q)))
                    });
                let (mut v0, mut v1) = (f64::INFINITY, f64::NEG_INFINITY);
                for q in points {
                    v0 = v0.min(along(*q) - cmax);
                    v1 = v1.max(along(*q) - cmin);
                }
                // no points (a face with no edge loop): some range, the loops decide
                if v0.partial_cmp(&v1) != Some(std::cmp::Ordering::Less) {
                    (v0, v1) = (0.0, 1.0);
                }
                let n = c.control_points().len();
                let mut net = Vec::with_capacity(2 * n);
                for q in c.control_points() {
                    net.push(*q + v * v0);
                    net.push(*q + v * v1);
                }
                let w = c.is_rational().then(|| {
                    c.weights()
                        .iter()
                        .flat_map(|&x| [x, x])
                        .collect::<Vec<f64>>()
                });
                wrap(NurbsSurface3::new(
                    c.degree(),
                    1,
                    c.knots().as_slice().to_vec(),
                    vec![v0, v0, v1, v1],
                    n,
                    2,
                    net,
                    w,
                ))
                .map(|s| (s, keeps))
            }
            "SURFACE_OF_REVOLUTION" if !i.is_complex() => {
                let p = self.simple(i, name, 3)?;
                let (c, _) = basis(&p[1])?;
                let a = self.get(i, self.reference(i, &p[2], "the axis")?)?;
                let ap = self.simple(a, "AXIS1_PLACEMENT", 3)?;
                let o = self.point3(self.reference(a, &ap[1], "the location")?, a)?;
                let z = match &ap[2] {
                    Param::Unset => DVec3::Z,
                    q => self.direction3(self.reference(a, q, "the axis")?, a)?,
                };
                let axis = knotwork::construct::Axis::new(o, z)
                    .map_err(|e| self.error(a, e.to_string()))?;
                wrap(knotwork::construct::revolve(
                    &c,
                    &axis,
                    std::f64::consts::TAU,
                ))
                .map(|s| (s, false))
            }
            other => Err(self.error(i, format!("{other} is not a swept surface"))),
        }
    }

    fn bspline_surface(&self, i: &Instance) -> Result<NurbsSurface3, IoError> {
        // knots given (B_SPLINE_SURFACE_WITH_KNOTS), or implied by the form (Bezier,
        // uniform, quasi-uniform)
        let (base, with_knots, rational): (Vec<&Param>, Option<Vec<&Param>>, Option<&Param>) =
            if let Some(b) = i.record("B_SPLINE_SURFACE") {
                (
                    b.iter().collect(),
                    i.record("B_SPLINE_SURFACE_WITH_KNOTS")
                        .map(|k| k.iter().collect()),
                    i.record("RATIONAL_B_SPLINE_SURFACE")
                        .and_then(|r| r.first()),
                )
            } else {
                let (name, p) = &i.records[0];
                match (name.as_str(), p.len()) {
                    ("B_SPLINE_SURFACE_WITH_KNOTS", 13) => (
                        p[1..8].iter().collect(),
                        Some(p[8..].iter().collect()),
                        None,
                    ),
                    ("BEZIER_SURFACE" | "UNIFORM_SURFACE" | "QUASI_UNIFORM_SURFACE", 8) => {
                        (p[1..8].iter().collect(), None, None)
                    }
                    (name, n) => {
                        return Err(self.error(i, format!("{name} has {n} attributes")));
                    }
                }
            };
        if base.len() != 7 || with_knots.as_ref().is_some_and(|k| k.len() != 5) {
            return Err(self.error(i, "a B-spline surface needs 7 base and 5 knot attributes"));
        }
        let du = self.int(i, base[0], "the u degree")?;
        let dv = self.int(i, base[1], "the v degree")?;
        let max = knotwork::nurbs::MAX_DEGREE as i64;
        if !(1..=max).contains(&du) || !(1..=max).contains(&dv) {
            return Err(self.error(i, format!("degrees ({du}, {dv}) outside 1..={max}")));
        }
        let rows = self.list(i, base[2], "the control points")?;
        let mut net: Vec<Vec<DVec3>> = Vec::with_capacity(rows.len());
        let mut total = 0usize;
        for row in rows {
            let row = self.list(i, row, "a row of control points")?;
            total += row.len();
            if total > MAX_CONTROL_POINTS {
                return Err(self.error(i, format!("more than {MAX_CONTROL_POINTS} control points")));
            }
            let mut r = Vec::with_capacity(row.len());
            for q in row {
                r.push(self.point3(self.reference(i, q, "a control point")?, i)?);
            }
            net.push(r);
        }
        let flat = |m: &Param, k: &Param, what: &str, degree: i64| -> Result<Vec<f64>, IoError> {
            let m = self.list(i, m, what)?;
            let k = self.list(i, k, what)?;
            if m.len() != k.len() {
                return Err(self.error(
                    i,
                    format!("{what}: {} multiplicities for {} knots", m.len(), k.len()),
                ));
            }
            let mut out = Vec::new();
            for (mm, kk) in m.iter().zip(k) {
                let mm = self.int(i, mm, "a multiplicity")?;
                if mm < 1 || mm > degree + 1 {
                    return Err(self.error(
                        i,
                        format!("{what}: multiplicity {mm} outside 1..={}", degree + 1),
                    ));
                }
                out.extend(std::iter::repeat_n(
                    self.real(i, kk, "a knot")?,
                    mm as usize,
                ));
                if out.len() > MAX_CONTROL_POINTS {
                    return Err(self.error(i, format!("{what}: too many knots")));
                }
            }
            Ok(out)
        };
        let (ku, kv) = match with_knots {
            Some(k) => (
                flat(k[0], k[2], "u knots", du)?,
                flat(k[1], k[3], "v knots", dv)?,
            ),
            None => {
                let kind = implicit_kind(i, "SURFACE")
                    .ok_or_else(|| self.error(i, "a B-spline surface without knots"))?;
                let nu = net.len();
                let nv = net.first().map_or(0, Vec::len);
                let e = |m: String| self.error(i, m);
                (
                    implicit_knots(kind, nu, du as usize).map_err(e)?,
                    implicit_knots(kind, nv, dv as usize).map_err(e)?,
                )
            }
        };
        let weights = match rational {
            Some(w) => {
                let rows = self.list(i, w, "the weights")?;
                let mut out = Vec::with_capacity(rows.len());
                for row in rows {
                    let row = self.list(i, row, "a row of weights")?;
                    out.push(
                        row.iter()
                            .map(|x| self.real(i, x, "a weight"))
                            .collect::<Result<Vec<_>, _>>()?,
                    );
                }
                Some(out)
            }
            None => None,
        };
        NurbsSurface3::from_net(du as usize, dv as usize, ku, kv, &net, weights.as_deref())
            .map_err(|e| self.error(i, e.to_string()))
    }
}

/// Whether an instance is a B-spline curve, in any of its simple or complex forms.
fn is_bspline_curve(i: &Instance) -> bool {
    i.record("B_SPLINE_CURVE").is_some()
        || matches!(
            i.records[0].0.as_str(),
            "B_SPLINE_CURVE_WITH_KNOTS" | "BEZIER_CURVE" | "UNIFORM_CURVE" | "QUASI_UNIFORM_CURVE"
        )
}

/// The B-spline forms whose knots are implied rather than listed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum ImplicitKnots {
    /// Clamped on [0, 1], one span.
    Bezier,
    /// 0, 1, 2, ... with the first `degree` knots below 0.
    Uniform,
    /// Clamped, with unit spacing inside.
    QuasiUniform,
}

/// The implicit-knot form of a curve or surface instance (`what` is `CURVE` or
/// `SURFACE`): its `BEZIER_`, `UNIFORM_` or `QUASI_UNIFORM_` record, simple or a part
/// of a complex instance.
fn implicit_kind(i: &Instance, what: &str) -> Option<ImplicitKnots> {
    let has = |prefix: &str| i.record(&format!("{prefix}_{what}")).is_some();
    if has("BEZIER") {
        Some(ImplicitKnots::Bezier)
    } else if has("QUASI_UNIFORM") {
        Some(ImplicitKnots::QuasiUniform)
    } else if has("UNIFORM") {
        Some(ImplicitKnots::Uniform)
    } else {
        None
    }
}

/// The knot vector of `n` control points of `degree` in an implicit-knot form.
fn implicit_knots(kind: ImplicitKnots, n: usize, degree: usize) -> Result<Vec<f64>, String> {
    if n <= degree {
        return Err(format!(
            "{n} control points are too few for degree {degree}"
        ));
    }
    let m = n + degree + 1;
    Ok(match kind {
        ImplicitKnots::Uniform => (0..m).map(|k| k as f64 - degree as f64).collect(),
        ImplicitKnots::QuasiUniform => {
            let spans = n - degree;
            (0..m)
                .map(|k| (k as f64 - degree as f64).clamp(0.0, spans as f64))
                .collect()
        }
        ImplicitKnots::Bezier => {
            if n != degree + 1 {
                return Err(format!(
                    "a Bezier form of degree {degree} needs {} control points, has {n}",
                    degree + 1
                ));
            }
            let mut k = vec![0.0; degree + 1];
            k.extend(std::iter::repeat_n(1.0, degree + 1));
            k
        }
    })
}

#[cfg(test)]
mod tests {
    use super::StepGeometry;
    use crate::step::part21::parse;

    const OCCT: &str = include_str!("../../../tests/data/step/cut_box_cylinder.step");

    fn wrap(data: &str) -> String {
        format!("ISO-10303-21;\nHEADER;\nFILE_DESCRIPTION((''),'2;1');\nFILE_SCHEMA(('CONFIG_CONTROL_DESIGN'));\nENDSEC;\nDATA;\n{data}\nENDSEC;\nEND-ISO-10303-21;\n")
    }
    use crate::step::part21::Param;
    use knotwork::geometry::{CurveGeom, SurfaceGeom};

    #[test]
    fn the_occt_parts_geometry_maps() {
        let x = parse("cut_box_cylinder.step", OCCT).unwrap();
        let g = StepGeometry::new(&x, "cut_box_cylinder.step");
        let (mut lines, mut circles, mut planes, mut cylinders, mut splines) = (0, 0, 0, 0, 0);
        for i in &x.instances {
            match i.records[0].0.as_str() {
                "EDGE_CURVE" => {
                    let Param::Ref(c) = i.records[0].1[3] else {
                        panic!()
                    };
                    let curve = g.curve3(c, i).unwrap();
                    match curve.geom {
                        CurveGeom::Line(_) => {
                            lines += 1;
                            assert_eq!(curve.scale, 1.0);
                        }
                        CurveGeom::Ellipse(e) => {
                            circles += 1;
                            // the hole: radius 3 about the axis through (10, 10)
                            assert_eq!(e.radii(), (3.0, 3.0));
                            let o = e.frame().origin();
                            assert!((o.x - 10.0).abs() < 1e-12 && (o.y - 10.0).abs() < 1e-12);
                        }
                        other => panic!("unexpected {other:?}"),
                    }
                }
                "ADVANCED_FACE" => {
                    let Param::Ref(s) = i.records[0].1[2] else {
                        panic!()
                    };
                    match g.surface(s, i).unwrap() {
                        SurfaceGeom::Plane(p) => {
                            planes += 1;
                            let f = p.frame;
                            assert!(
                                (f.z().length() - 1.0).abs() < 1e-15
                                    && f.z().dot(f.x()).abs() < 1e-15
                            );
                        }
                        SurfaceGeom::Cylinder(c) => {
                            cylinders += 1;
                            assert_eq!(c.radius(), 3.0);
                        }
                        other => panic!("unexpected {other:?}"),
                    }
                }
                _ if i.record("RATIONAL_B_SPLINE_CURVE").is_some() => {
                    // OCCT's pcurves of the hole on the planes: circles of radius 3 in uv
                    let c = g.bspline2(i).unwrap();
                    let (a, b) = c.domain();
                    for k in 0..=16 {
                        let p = c.point(a + (b - a) * k as f64 / 16.0).unwrap();
                        let r = (p - knotwork::math::DVec2::new(10.0, 10.0)).length();
                        assert!((r - 3.0).abs() < 1e-9, "{r}");
                    }
                    splines += 1;
                }
                _ => {}
            }
        }
        assert_eq!((lines, circles, planes, cylinders), (13, 2, 6, 1));
        assert_eq!(splines, 2);
    }

    #[test]
    fn bad_geometry_names_the_instance_and_line() {
        // (data, the instance to map, a surface?, what the error must say)
        let cases = [
            ("#1=CARTESIAN_POINT('',(0.,0.));\n#2=CIRCLE('',#3,1.);", 2, false, "#2: refers to #3"),
            ("#1=DIRECTION('',(0.,0.,0.));\n#2=AXIS2_PLACEMENT_3D('',#3,#1,$);\n#3=CARTESIAN_POINT('',(0.,0.,0.));\n#4=PLANE('',#2);", 4, true, "#1: a direction of zero length"),
            ("#1=SURFACE_CURVE('',#1,(),.PCURVE_S1.);", 1, false, "too deeply"),
            ("#1=CARTESIAN_POINT('',(0.,0.,0.));\n#2=B_SPLINE_CURVE_WITH_KNOTS('',99,(#1,#1),.UNSPECIFIED.,.F.,.F.,(2,2),(0.,1.),.UNSPECIFIED.);", 2, false, "degree 99"),
            ("#1=CARTESIAN_POINT('',(0.,0.,0.));\n#2=B_SPLINE_CURVE_WITH_KNOTS('',1,(#1,#1),.UNSPECIFIED.,.F.,.F.,(2,3),(0.,1.),.UNSPECIFIED.);", 2, false, "multiplicity 3"),
            ("#1=CARTESIAN_POINT('',(0.,0.,0.));\n#2=CIRCLE('',#1);", 2, false, "CIRCLE has 2 attributes"),
            ("#1=CARTESIAN_POINT('',(0.,0.,0.));\n#2=LINE('',#1,#1);", 2, false, "expected VECTOR"),
            ("#1=CARTESIAN_POINT('',(0.,'x',0.));\n#3=LINE('',#1,#4);\n#4=VECTOR('',#5,1.);\n#5=DIRECTION('',(1.,0.,0.));", 3, false, "#1: a coordinate must be a number"),
            ("#1=CARTESIAN_POINT('',(0.,0.,0.));\n#2=LINE('',#1,#4);\n#4=VECTOR('',#5,-1.);\n#5=DIRECTION('',(1.,0.,0.));", 2, false, "magnitude must be positive"),
            ("#1=CARTESIAN_POINT('',(0.,0.,0.));\n#2=PLANE('',#1);", 2, true, "expected AXIS2_PLACEMENT_3D"),
            ("#1=CARTESIAN_POINT('',(0.,0.,0.));\n#2=CYLINDRICAL_SURFACE('',#3,-1.);\n#3=AXIS2_PLACEMENT_3D('',#1,$,$);", 2, true, "#2"),
            ("#1=CARTESIAN_POINT('',(0.,0.,0.));\n#2=KLEIN_BOTTLE('',#1);", 2, true, "KLEIN_BOTTLE is not a supported surface"),
        ];
        for (data, id, surface, needle) in cases {
            let text = wrap(data);
            let x = parse("bad.stp", &text).unwrap();
            let g = StepGeometry::new(&x, "bad.stp");
            let me = x.get(id).unwrap();
            let r = if surface {
                g.surface(id, me).map(|_| ())
            } else {
                g.curve3(id, me).map(|_| ())
            };
            let e = r.unwrap_err().to_string();
            assert!(e.contains(needle), "{needle}: {e}");
            assert!(e.starts_with("bad.stp: line "), "{e}");
        }
    }

    #[test]
    fn analytic_and_spline_surfaces_map() {
        use knotwork::math::DVec3;
        let data = "#1=CARTESIAN_POINT('',(1.,2.,3.));\n#2=DIRECTION('',(0.,0.,2.));\n#3=DIRECTION('',(1.,0.,0.));\n\
            #4=AXIS2_PLACEMENT_3D('',#1,#2,#3);\n#5=SPHERICAL_SURFACE('',#4,2.);\n#6=TOROIDAL_SURFACE('',#4,5.,1.);\n\
            #7=CONICAL_SURFACE('',#4,3.,0.5);\n\
            #10=CARTESIAN_POINT('',(0.,0.,0.));#11=CARTESIAN_POINT('',(0.,1.,0.));\n\
            #12=CARTESIAN_POINT('',(1.,0.,0.));#13=CARTESIAN_POINT('',(1.,1.,1.));\n\
            #14=(BOUNDED_SURFACE() B_SPLINE_SURFACE(1,1,((#10,#11),(#12,#13)),.UNSPECIFIED.,.F.,.F.,.F.)\n\
              B_SPLINE_SURFACE_WITH_KNOTS((2,2),(2,2),(0.,1.),(0.,1.),.UNSPECIFIED.) GEOMETRIC_REPRESENTATION_ITEM()\n\
              RATIONAL_B_SPLINE_SURFACE(((1.,1.),(1.,3.))) REPRESENTATION_ITEM('') SURFACE());\n\
            #15=B_SPLINE_SURFACE_WITH_KNOTS('',1,1,((#10,#11),(#12,#13)),.UNSPECIFIED.,.F.,.F.,.F.,(2,2),(2,2),(0.,1.),(0.,1.),.UNSPECIFIED.);";
        let x = parse("s.stp", wrap(data)).unwrap();
        let g = StepGeometry::new(&x, "s.stp");
        let at = |id: u64, u: f64, v: f64| {
            g.surface(id, x.get(id).unwrap())
                .unwrap()
                .point(u, v)
                .unwrap()
        };
        let o = DVec3::new(1.0, 2.0, 3.0);
        assert!((at(5, 0.0, 0.0) - (o + DVec3::X * 2.0)).length() < 1e-14);
        assert!((at(6, 0.0, 0.0) - (o + DVec3::X * 6.0)).length() < 1e-14);
        // the cone: radius 3 at v = 0, growing by sin(0.5) per unit of v
        assert!(
            (at(7, 0.0, 1.0) - (o + DVec3::X * (3.0 + 0.5f64.sin()) + DVec3::Z * 0.5f64.cos()))
                .length()
                < 1e-14
        );
        // bilinear patch: the plain one passes (0.5, 0.5, 0.25); the weighted one is pulled
        // towards the corner of weight 3: (1 + 3)/(1 + 1 + 1 + 3) of it at the middle
        assert!((at(15, 0.5, 0.5) - DVec3::new(0.5, 0.5, 0.25)).length() < 1e-14);
        let w = at(14, 0.5, 0.5);
        assert!(
            (w - DVec3::new(4.0 / 6.0, 4.0 / 6.0, 3.0 / 6.0)).length() < 1e-14,
            "{w}"
        );
    }
}
