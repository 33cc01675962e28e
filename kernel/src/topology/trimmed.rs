//! Trimmed faces given in the parameter plane: a surface and loops of uv curves, each uv
//! curve becoming an edge whose 3D curve is the surface along it (exact, no fitting).

use super::ids::FaceId;
use super::model::{Coedge, Model};
use super::trim::{validate_loops, Traversal};
use crate::geometry::Pcurve;
use crate::geometry::{CurveGeom, CurveOnSurface, SurfaceGeom};
use crate::nurbs::NurbsCurve2;
use crate::Result;

impl Model {
    /// A face on `surface` inside `loops[0]` (counter-clockwise) and outside the other
    /// loops (clockwise holes). Each loop is a chain of pcurves, each running from the end
    /// of the one before it; the loops are validated before anything is added, so a bad
    /// loop leaves the model unchanged and the error names the loop and edge use.
    ///
    /// ```
    /// use knotwork::geometry::{circle_uv, Frame, Plane};
    /// use knotwork::math::{DVec2, Tolerance};
    /// use knotwork::nurbs::NurbsCurve2;
    /// use knotwork::topology::Model;
    /// use knotwork::geometry::SurfaceGeom;
    /// let side = |a: DVec2, b: DVec2| NurbsCurve2::new(1, vec![0.0, 0.0, 1.0, 1.0], vec![a, b], None);
    /// let c = [DVec2::ZERO, DVec2::new(2.0, 0.0), DVec2::new(2.0, 2.0), DVec2::new(0.0, 2.0)];
    /// let outer = (0..4).map(|k| side(c[k], c[(k + 1) % 4])).collect::<Result<Vec<_>, _>>()?;
    /// let hole = circle_uv(DVec2::new(1.0, 1.0), 0.5, true)?;
    /// let mut m = Model::new(Tolerance::new(1e-9)?);
    /// let plane = SurfaceGeom::Plane(Plane { frame: Frame::WORLD });
    /// let f = m.add_trimmed_face(plane, &[outer, vec![hole]])?;
    /// assert!((m.face_area(f)? - (4.0 - std::f64::consts::PI * 0.25)).abs() < 1e-9);
    /// # Ok::<(), knotwork::Error>(())
    /// ```
    pub fn add_trimmed_face(
        &mut self,
        surface: SurfaceGeom,
        loops: &[Vec<NurbsCurve2>],
    ) -> Result<FaceId> {
        let loops: Vec<Vec<Pcurve>> = loops
            .iter()
            .map(|l| l.iter().cloned().map(Pcurve::from).collect())
            .collect();
        self.add_trimmed_face_on(surface, &loops)
    }

    /// [`Model::add_trimmed_face`] with pcurves of any kind (analytic lines and circles
    /// too).
    pub fn add_trimmed_face_on(
        &mut self,
        surface: SurfaceGeom,
        loops: &[Vec<Pcurve>],
    ) -> Result<FaceId> {
        if loops.is_empty() {
            return Err(crate::error::TrimError::EmptyLoop { loop_index: 0 }.into());
        }
        let traversals: Vec<Vec<Traversal>> = loops
            .iter()
            .map(|l| {
                l.iter()
                    .map(|c| Traversal {
                        curve: c,
                        range: c.domain(),
                        reversed: false,
                    })
                    .collect()
            })
            .collect();
        validate_loops(&traversals, self.uv_gap(&surface))?;
        let mut loop_ids = Vec::with_capacity(loops.len());
        for l in loops {
            // a vertex where each pcurve starts; the last one ends at the first's start
            let mut vs = Vec::with_capacity(l.len());
            for c in l {
                let uv = c.point(c.domain().0)?;
                vs.push(self.add_vertex(surface.point(uv.x, uv.y)?)?);
            }
            let mut coedges = Vec::with_capacity(l.len());
            for (k, c) in l.iter().enumerate() {
                let curve = self.add_curve(CurveGeom::OnSurface(Box::new(CurveOnSurface {
                    surface: surface.clone(),
                    pcurve: c.clone(),
                })));
                let edge = self.add_edge(curve, c.domain(), vs[k], vs[(k + 1) % vs.len()])?;
                coedges.push(Coedge {
                    edge,
                    reversed: false,
                    pcurve: c.clone(),
                });
            }
            loop_ids.push(self.add_loop(coedges)?);
        }
        let sid = self.add_surface(surface);
        let outer = loop_ids[0];
        self.add_face(sid, outer, loop_ids[1..].to_vec(), false)
    }
}
