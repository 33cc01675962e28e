//! The plane `S(u, v) = O + u X + v Y` (OCCT's Geom_Plane).

use super::{check_range, AnalyticSurface, ParametricSurface};
use crate::geometry::Frame;
use crate::math::{DVec2, DVec3};
use crate::nurbs::NurbsSurface3;
use crate::Result;

/// A plane through the frame's origin, spanned by its x and y axes; normal z.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plane {
    /// The plane's frame: u along x, v along y.
    pub frame: Frame,
}

impl ParametricSurface for Plane {
    fn domain(&self) -> ((f64, f64), (f64, f64)) {
        let inf = (f64::NEG_INFINITY, f64::INFINITY);
        (inf, inf)
    }

    fn derivatives2(&self, u: f64, v: f64) -> [[DVec3; 3]; 3] {
        let z = DVec3::ZERO;
        [
            [self.frame.point(u, v, 0.0), self.frame.y(), z],
            [self.frame.x(), z, z],
            [z, z, z],
        ]
    }
}

impl AnalyticSurface for Plane {
    fn nearest_normal(&self, p: DVec3) -> Option<(f64, DVec3)> {
        let z = self.frame.z();
        Some(((p - self.frame.origin()).dot(z).abs(), z))
    }

    fn parameters(&self, p: DVec3) -> DVec2 {
        let l = self.frame.local(p);
        DVec2::new(l.x, l.y)
    }

    fn to_nurbs(&self, u: (f64, f64), v: (f64, f64)) -> Result<NurbsSurface3> {
        check_range("plane u range", u)?;
        check_range("plane v range", v)?;
        let f = &self.frame;
        let k = vec![0.0, 0.0, 1.0, 1.0];
        NurbsSurface3::new(
            1,
            1,
            k.clone(),
            k,
            2,
            2,
            vec![
                f.point(u.0, v.0, 0.0),
                f.point(u.0, v.1, 0.0),
                f.point(u.1, v.0, 0.0),
                f.point(u.1, v.1, 0.0),
            ],
            None,
        )
    }
}
