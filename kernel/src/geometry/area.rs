//! Surface area by Gauss-Legendre quadrature over every knot span.

use crate::math::gauss_legendre;
use crate::nurbs::NurbsSurface3;
use crate::Result;

impl NurbsSurface3 {
    /// The area `∫∫ |S_u x S_v| du dv` over the whole domain: each knot span split into
    /// `cells` x `cells` cells, each integrated with the `order`-point rule in u and v.
    pub fn area_with(&self, order: usize, cells: usize) -> Result<f64> {
        let (x, w) = gauss_legendre(order);
        let cells = cells.max(1);
        let pieces = |k: &crate::nurbs::KnotVector| -> Vec<(f64, f64)> {
            let (a, b) = k.domain();
            let mut out = Vec::new();
            for s in k.distinct().windows(2) {
                let (lo, hi) = (s[0].0.max(a), s[1].0.min(b));
                if hi > lo {
                    for c in 0..cells {
                        let h = (hi - lo) / cells as f64;
                        out.push((lo + h * c as f64, lo + h * (c + 1) as f64));
                    }
                }
            }
            out
        };
        let (pu, pv) = (pieces(self.knots_u()), pieces(self.knots_v()));
        let nodes = |ps: &[(f64, f64)]| -> (Vec<f64>, Vec<f64>) {
            let mut t = Vec::new();
            let mut wt = Vec::new();
            for &(lo, hi) in ps {
                let (m, h) = (0.5 * (lo + hi), 0.5 * (hi - lo));
                for (xi, wi) in x.iter().zip(&w) {
                    t.push(m + h * xi);
                    wt.push(h * wi);
                }
            }
            (t, wt)
        };
        let ((us, wu), (vs, wv)) = (nodes(&pu), nodes(&pv));
        let mut area = 0.0;
        // |S_u x S_v| from the grid normals' unnormalized form is not exposed, so use
        // derivatives per node (exact partials, no division shortcuts).
        for (a, &u) in us.iter().enumerate() {
            let mut row = 0.0;
            for (b, &v) in vs.iter().enumerate() {
                let d = self.derivatives(u, v, 1)?;
                row += wv[b] * d[1][0].cross(d[0][1]).length();
            }
            area += wu[a] * row;
        }
        Ok(area)
    }

    /// The area with a rule accurate to about 1e-12 relative on smooth surfaces
    /// (12 points, 4 x 4 cells per knot span).
    pub fn area(&self) -> Result<f64> {
        self.area_with(12, 4)
    }
}
