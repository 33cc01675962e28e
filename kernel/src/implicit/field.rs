//! Fields: an expression with what its value means (an exact signed distance, a bound
//! on it, or only a sign), and the operators of implicit modelling on them.

use super::expr::Expr;
use crate::math::{DMat3, DVec3};
use crate::{Error, Result};

/// What a field's value means. Inside is where the value is negative.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Distance {
    /// The signed Euclidean distance to the surface.
    Exact,
    /// A bound: the sign is right and `|value|` is at most the distance to the surface
    /// (min and max of distances are bounds, not distances).
    Bound,
    /// Only the sign and the zero set mean anything (blends, morphs, blobby fields,
    /// algebraic surfaces): never read the value as a length.
    Sign,
}

/// A scalar field whose zero set is a surface, negative inside.
#[derive(Debug, Clone)]
pub struct Field {
    /// The expression.
    pub expr: Expr,
    /// What its value means.
    pub distance: Distance,
}

impl Field {
    /// A field from an expression and what its value means.
    pub fn new(expr: Expr, distance: Distance) -> Field {
        Field { expr, distance }
    }

    /// The union of fields (their minimum).
    pub fn union(fields: &[Field]) -> Result<Field> {
        Field::fold(fields, "a union", |a, b| a.min(b))
    }

    /// The intersection of fields (their maximum).
    pub fn intersection(fields: &[Field]) -> Result<Field> {
        Field::fold(fields, "an intersection", |a, b| a.max(b))
    }

    /// The first field minus all the others: `max(a, -b, -c, ...)`.
    pub fn difference(fields: &[Field]) -> Result<Field> {
        let Some((first, rest)) = fields.split_first() else {
            return Err(Error::TooFewPoints {
                what: "a difference's operands",
                min: 1,
                count: 0,
            });
        };
        let mut cut: Vec<Field> = vec![first.clone()];
        cut.extend(rest.iter().map(|f| Field::new(-&f.expr, f.distance)));
        Field::intersection(&cut)
    }

    fn fold(
        fields: &[Field],
        what: &'static str,
        f: impl Fn(&Expr, &Expr) -> Expr,
    ) -> Result<Field> {
        let Some(first) = fields.first() else {
            return Err(Error::TooFewPoints {
                what,
                min: 1,
                count: 0,
            });
        };
        if fields.len() == 1 {
            return Ok(first.clone());
        }
        // a balanced tree keeps the interval pruning's regions deep, not a long chain
        fn tree(e: &[Expr], f: &dyn Fn(&Expr, &Expr) -> Expr) -> Expr {
            if e.len() == 1 {
                return e[0].clone();
            }
            let (a, b) = e.split_at(e.len() / 2);
            f(&tree(a, f), &tree(b, f))
        }
        let exprs: Vec<Expr> = fields.iter().map(|f| f.expr.clone()).collect();
        let distance = fields
            .iter()
            .map(|f| f.distance)
            .max()
            .unwrap_or(Distance::Sign)
            .max(Distance::Bound);
        Ok(Field::new(tree(&exprs, &f), distance))
    }

    /// The smooth union of two fields with the polynomial smooth minimum of radius
    /// `k > 0`: `min(a, b) - h^2 k / 4` with `h = max(k - |a - b|, 0) / k`.
    pub fn smooth_union(&self, o: &Field, k: f64) -> Result<Field> {
        positive(k, "a smooth union's radius")?;
        let (a, b) = (&self.expr, &o.expr);
        let h = (k - (a - b).abs()).max(&Expr::constant(0.0)) * (1.0 / k);
        Ok(Field::new(
            a.min(b) - h.square() * (k / 4.0),
            Distance::Sign,
        ))
    }

    /// The smooth difference `self - o` with the polynomial smooth maximum of radius
    /// `k > 0`.
    pub fn smooth_difference(&self, o: &Field, k: f64) -> Result<Field> {
        let neg = |f: &Field| Field::new(-&f.expr, f.distance);
        Ok(neg(&neg(self).smooth_union(o, k)?))
    }

    /// The exponential blend of two fields with radius `k > 0`:
    /// `-k ln(e^(-a/k) + e^(-b/k))`, computed as `min(a, b) - k ln(1 + e^(-|a-b|/k))`
    /// so that it neither overflows nor cancels.
    pub fn exponential_union(&self, o: &Field, k: f64) -> Result<Field> {
        positive(k, "an exponential blend's radius")?;
        let (a, b) = (&self.expr, &o.expr);
        let tail = (((a - b).abs() * (-1.0 / k)).exp() + 1.0).ln() * k;
        Ok(Field::new(a.min(b) - tail, Distance::Sign))
    }

    /// The linear morph `(1 - t) self + t o`.
    pub fn morph(&self, o: &Field, t: f64) -> Result<Field> {
        if !t.is_finite() {
            return Err(Error::NotFinite {
                what: "a morph's weight",
            });
        }
        Ok(Field::new(
            &self.expr * (1.0 - t) + &o.expr * t,
            Distance::Sign,
        ))
    }

    /// The field moved by the affine map `p -> linear p + shift` (evaluated through the
    /// inverse map). A rotation keeps the kind of distance; a uniform scale keeps it with
    /// the value scaled; any other map leaves only the sign.
    pub fn transformed(&self, linear: DMat3, shift: DVec3) -> Result<Field> {
        let det = linear.determinant();
        if !det.is_finite() || det.abs() <= 1e-300 || !shift.is_finite() {
            return Err(Error::Degenerate {
                what: "an implicit transform",
                why: "its linear part is singular or not finite",
            });
        }
        let inv = linear.inverse();
        let [x, y, z] = Expr::axes();
        let q = [&x - shift.x, &y - shift.y, &z - shift.z];
        let row = |r: DVec3| &q[0] * r.x + &q[1] * r.y + &q[2] * r.z;
        let t = inv.transpose();
        let e = self
            .expr
            .remap(&row(t.x_axis), &row(t.y_axis), &row(t.z_axis));
        // a similarity's columns are orthogonal and of one length
        let s = linear.x_axis.length();
        let m = linear.transpose() * linear;
        let similar = (m - DMat3::IDENTITY * (s * s))
            .to_cols_array()
            .iter()
            .all(|v| v.abs() <= 1e-12 * s * s);
        Ok(if similar {
            Field::new(
                if (s - 1.0).abs() <= 1e-12 { e } else { e * s },
                self.distance,
            )
        } else {
            Field::new(e, Distance::Sign)
        })
    }

    /// The field moved by `shift`.
    pub fn translated(&self, shift: DVec3) -> Result<Field> {
        self.transformed(DMat3::IDENTITY, shift)
    }

    /// The solid grown by `r` (shrunk for `r < 0`): only an exact distance has offsets.
    /// Growing an exact distance gives an exact distance; shrinking gives a bound.
    pub fn offset(&self, r: f64) -> Result<Field> {
        if !r.is_finite() {
            return Err(Error::NotFinite {
                what: "an offset distance",
            });
        }
        if self.distance != Distance::Exact {
            return Err(Error::Unsupported {
                what: "an offset of a field that is not an exact distance",
                why: "only an exact signed distance has its offsets as level sets; offset the primitives before combining them",
            });
        }
        let distance = if r >= 0.0 {
            Distance::Exact
        } else {
            Distance::Bound
        };
        Ok(Field::new(&self.expr - r, distance))
    }
}

pub(crate) fn positive(v: f64, what: &'static str) -> Result<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else if v.is_finite() {
        Err(Error::InvalidRadius { value: v })
    } else {
        Err(Error::NotFinite { what })
    }
}
