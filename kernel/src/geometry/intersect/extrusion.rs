//! A plane across a surface of extrusion (a B-spline of degree 1 in v whose second row
//! of control points is its first moved by one vector, as `construct::extrude` makes
//! it): each ruling crosses the plane once, so the section is the profile slid along the
//! rulings onto the plane. That slide is affine, so the section is the B-spline of the
//! profile's moved control points, exact.

use super::{SectionCurve, SurfaceIntersection};
use crate::geometry::{CurveGeom, Plane};
use crate::math::DVec3;
use crate::nurbs::{NurbsCurve3, NurbsSurface3};
use crate::Result;

/// How far the plane's normal must be from square to the rulings, as the cosine of the
/// angle between them: nearer, the rulings run along the plane (no single crossing).
const ACROSS: f64 = 1e-9;

/// The direction of the rulings of `s` (its second row of control points less its
/// first, the same for every column to rounding, with equal weights), if it is a
/// surface of extrusion.
fn rulings(s: &NurbsSurface3) -> Option<DVec3> {
    if s.degree_v() != 1 || s.count_v() != 2 {
        return None;
    }
    let d = s.control_point(0, 1) - s.control_point(0, 0);
    let same = 1e-12 * s.size().max(1.0);
    (0..s.count_u())
        .all(|i| {
            let e = s.control_point(i, 1) - s.control_point(i, 0);
            (e - d).length() <= same && s.weight(i, 1) == s.weight(i, 0)
        })
        .then_some(d)
        .filter(|d| d.length() > same)
}

/// The section of `p` and `s`, if `s` is a surface of extrusion whose rulings cross the
/// plane: the profile (its first row) slid onto the plane along them.
pub(super) fn plane_across_extrusion(
    p: &Plane,
    s: &NurbsSurface3,
) -> Result<Option<SurfaceIntersection>> {
    let Some(d) = rulings(s) else {
        return Ok(None);
    };
    let n = p.frame.z();
    let along = n.dot(d);
    if along.abs() <= ACROSS * d.length() {
        return Ok(None);
    }
    let h = n.dot(p.frame.origin());
    let count = s.count_u();
    let moved: Vec<DVec3> = (0..count)
        .map(|i| {
            let q = s.control_point(i, 0);
            q + d * ((h - n.dot(q)) / along)
        })
        .collect();
    let weights = s
        .is_rational()
        .then(|| (0..count).map(|i| s.weight(i, 0)).collect());
    let curve = NurbsCurve3::new(
        s.degree_u(),
        s.knots_u().as_slice().to_vec(),
        moved,
        weights,
    )?;
    Ok(Some(SurfaceIntersection::Curves(vec![SectionCurve {
        curve: CurveGeom::Nurbs(curve),
        tangent: false,
        error: 0.0,
        pcurves: None,
    }])))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Frame;

    /// `S(u, v) = C(u) + v d` for a non-rational `C`: the net of its points and their
    /// images moved by `d`.
    fn extrude(c: &NurbsCurve3, d: DVec3) -> Result<NurbsSurface3> {
        let pts: Vec<DVec3> = c
            .control_points()
            .iter()
            .flat_map(|&p| [p, p + d])
            .collect();
        NurbsSurface3::new(
            c.degree(),
            1,
            c.knots().as_slice().to_vec(),
            vec![0.0, 0.0, 1.0, 1.0],
            c.control_points().len(),
            2,
            pts,
            None,
        )
    }

    #[test]
    fn a_slanted_plane_cuts_an_extruded_cubic_along_its_slid_profile() {
        let profile = NurbsCurve3::new(
            3,
            vec![0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0],
            vec![
                DVec3::new(10.0, 0.0, 0.0),
                DVec3::new(14.0, 4.0, 0.0),
                DVec3::new(6.0, 8.0, 0.0),
                DVec3::new(10.0, 12.0, 0.0),
            ],
            None,
        )
        .unwrap();
        let s = extrude(&profile, DVec3::new(1.0, 0.0, 5.0)).unwrap();
        let plane = Plane {
            frame: Frame::from_normal(DVec3::new(0.0, 0.0, 2.5), DVec3::new(0.02, 0.01, 1.0))
                .unwrap(),
        };
        let Some(SurfaceIntersection::Curves(c)) = plane_across_extrusion(&plane, &s).unwrap()
        else {
            panic!("no section");
        };
        let CurveGeom::Nurbs(c) = &c[0].curve else {
            panic!("not a B-spline");
        };
        for k in 0..=16 {
            let q = c.point(k as f64 / 16.0).unwrap();
            // on the plane, and on the surface: the profile's point slid along d
            let l = plane.frame.local(q);
            assert!(l.z.abs() < 1e-12, "{k}: {l}");
            let foot = s.closest_point(q).unwrap();
            assert!(
                (s.point(foot.u, foot.v).unwrap() - q).length() < 1e-9,
                "{k}"
            );
        }
        // rulings along the plane: no single crossing, left to the tracer
        let along = Plane {
            frame: Frame::from_normal(DVec3::ZERO, DVec3::Y).unwrap(),
        };
        let s = extrude(&profile, DVec3::new(0.0, 0.0, 5.0)).unwrap();
        assert!(plane_across_extrusion(&along, &s).unwrap().is_none());
    }
}
