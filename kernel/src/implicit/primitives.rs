//! Signed distance primitives, each an exact distance or a bound (said by its
//! [`Distance`]), and the blobby and algebraic fields of classic implicit modelling.

use super::expr::{Expr, Falloff};
use super::field::{positive, Distance, Field};
use crate::math::DVec3;
use crate::{Error, Result};

/// Coordinates in the frame at `origin` with orthonormal axes `u`, `v`, `w`.
fn local(origin: DVec3, u: DVec3, v: DVec3, w: DVec3) -> [Expr; 3] {
    let [x, y, z] = Expr::axes();
    let q = [&x - origin.x, &y - origin.y, &z - origin.z];
    [u, v, w].map(|a| &q[0] * a.x + &q[1] * a.y + &q[2] * a.z)
}

/// A unit axis and two unit vectors across it.
fn frame(axis: DVec3) -> Result<(DVec3, DVec3, DVec3)> {
    if !axis.is_finite() || axis.length() < 1e-300 {
        return Err(Error::ZeroLengthVector {
            what: "a primitive's axis",
        });
    }
    let w = axis.normalize();
    let (u, v) = w.any_orthonormal_pair();
    Ok((u, v, w))
}

fn finite(p: DVec3, what: &'static str) -> Result<DVec3> {
    if p.is_finite() {
        Ok(p)
    } else {
        Err(Error::NotFinite { what })
    }
}

fn length(e: &[Expr]) -> Expr {
    e.iter()
        .map(Expr::square)
        .reduce(|a, b| a + b)
        .unwrap_or_else(|| Expr::constant(0.0))
        .sqrt()
}

/// The sphere of `radius` about `centre` (exact).
pub fn sphere(centre: DVec3, radius: f64) -> Result<Field> {
    finite(centre, "a sphere's centre")?;
    positive(radius, "a sphere's radius")?;
    let q = local(centre, DVec3::X, DVec3::Y, DVec3::Z);
    Ok(Field::new(length(&q) - radius, Distance::Exact))
}

/// The exact distance of a box of half sizes `half` in local coordinates `q`.
fn box_distance(q: &[Expr; 3], half: DVec3) -> Expr {
    let d: Vec<Expr> = (0..3).map(|i| q[i].abs() - half[i]).collect();
    let zero = Expr::constant(0.0);
    let outside: Vec<Expr> = d.iter().map(|e| e.max(&zero)).collect();
    length(&outside) + d[0].max(&d[1]).max(&d[2]).min(&zero)
}

/// The axis-aligned box from `min` to `max` (exact).
pub fn cuboid(min: DVec3, max: DVec3) -> Result<Field> {
    finite(min, "a box's corner")?;
    finite(max, "a box's corner")?;
    let half = (max - min) * 0.5;
    if half.min_element() <= 0.0 {
        return Err(Error::Degenerate {
            what: "a box",
            why: "each side must be longer than zero",
        });
    }
    let q = local((min + max) * 0.5, DVec3::X, DVec3::Y, DVec3::Z);
    Ok(Field::new(box_distance(&q, half), Distance::Exact))
}

/// The box from `min` to `max` with its edges and corners rounded to `radius`, at most
/// half its shortest side (exact).
pub fn rounded_box(min: DVec3, max: DVec3, radius: f64) -> Result<Field> {
    positive(radius, "a rounded box's radius")?;
    if 2.0 * radius > (max - min).min_element() {
        return Err(Error::Degenerate {
            what: "a rounded box",
            why: "its radius is more than half its shortest side",
        });
    }
    finite(min, "a box's corner")?;
    finite(max, "a box's corner")?;
    let q = local((min + max) * 0.5, DVec3::X, DVec3::Y, DVec3::Z);
    let inner = (max - min) * 0.5 - DVec3::splat(radius);
    let inner = Field::new(box_distance(&q, inner), Distance::Exact);
    inner.offset(radius)
}

/// Radial and axial coordinates about the axis through `centre` along `axis`.
fn cylindrical(centre: DVec3, axis: DVec3) -> Result<(Expr, Expr)> {
    finite(centre, "a primitive's centre")?;
    let (u, v, w) = frame(axis)?;
    let [a, b, h] = local(centre, u, v, w);
    Ok((length(&[a, b]), h))
}

/// The cylinder of `radius` about the segment from `base` to `top`, with flat caps
/// (exact).
pub fn cylinder(base: DVec3, top: DVec3, radius: f64) -> Result<Field> {
    positive(radius, "a cylinder's radius")?;
    let half = 0.5 * (top - base).length();
    let (rho, h) = cylindrical((base + top) * 0.5, top - base)?;
    let (d0, d1) = (rho - radius, h.abs() - half);
    let zero = Expr::constant(0.0);
    let e = d0.max(&d1).min(&zero) + length(&[d0.max(&zero), d1.max(&zero)]);
    Ok(Field::new(e, Distance::Exact))
}

/// The cone frustum from `base` (radius `r_base`) to `top` (radius `r_top`), with flat
/// caps; one radius may be zero (a bound: the side is the distance to its line in the
/// meridian plane).
pub fn cone(base: DVec3, top: DVec3, r_base: f64, r_top: f64) -> Result<Field> {
    if !(r_base.is_finite() && r_top.is_finite()) || r_base < 0.0 || r_top < 0.0 {
        return Err(Error::InvalidRadius {
            value: r_base.min(r_top),
        });
    }
    if r_base.max(r_top) <= 0.0 {
        return Err(Error::InvalidRadius { value: 0.0 });
    }
    let half = 0.5 * (top - base).length();
    let (rho, h) = cylindrical((base + top) * 0.5, top - base)?;
    let mid = 0.5 * (r_base + r_top);
    let slope = (r_top - r_base) / (2.0 * half);
    let cos = 1.0 / (1.0 + slope * slope).sqrt();
    let side = (rho - mid - h.clone() * slope) * cos;
    Ok(Field::new(side.max(&(h.abs() - half)), Distance::Bound))
}

/// The ring torus about `centre` and `axis` with major radius `major` and tube radius
/// `minor < major` (exact).
pub fn torus(centre: DVec3, axis: DVec3, major: f64, minor: f64) -> Result<Field> {
    positive(major, "a torus's major radius")?;
    positive(minor, "a torus's minor radius")?;
    if minor >= major {
        return Err(Error::Degenerate {
            what: "a torus",
            why: "its tube radius must be less than its major radius (a ring torus)",
        });
    }
    let (rho, h) = cylindrical(centre, axis)?;
    Ok(Field::new(
        length(&[rho - major, h]) - minor,
        Distance::Exact,
    ))
}

/// The half-space `normal . p <= offset` (exact; its boundary is the plane).
pub fn half_space(normal: DVec3, offset: f64) -> Result<Field> {
    let (_, _, n) = frame(normal)?;
    if !offset.is_finite() {
        return Err(Error::NotFinite {
            what: "a half-space's offset",
        });
    }
    let [x, y, z] = Expr::axes();
    Ok(Field::new(
        x * n.x + y * n.y + z * n.z - offset,
        Distance::Exact,
    ))
}

/// The capsule of `radius` about the segment from `a` to `b` (exact).
pub fn capsule(a: DVec3, b: DVec3, radius: f64) -> Result<Field> {
    finite(a, "a capsule's end")?;
    finite(b, "a capsule's end")?;
    positive(radius, "a capsule's radius")?;
    let ab = b - a;
    let l2 = ab.length_squared();
    let q = local(a, DVec3::X, DVec3::Y, DVec3::Z);
    if l2 == 0.0 {
        return Ok(Field::new(length(&q) - radius, Distance::Exact));
    }
    let t = ((&q[0] * ab.x + &q[1] * ab.y + &q[2] * ab.z) * (1.0 / l2)).clamp(0.0, 1.0);
    let d: Vec<Expr> = (0..3).map(|i| &q[i] - &t * ab[i]).collect();
    Ok(Field::new(length(&d) - radius, Distance::Exact))
}

/// A blobby field: `iso - sum_i f_i(|p - c_i|^2)`, inside where the kernels' sum
/// exceeds `iso > 0` (Blinn's molecules, Nishimura's metaballs, Wyvill's soft objects,
/// or a mix).
pub fn blobby(blobs: &[(DVec3, Falloff)], iso: f64) -> Result<Field> {
    positive(iso, "a blobby field's iso-value")?;
    if blobs.is_empty() {
        return Err(Error::TooFewPoints {
            what: "a blobby field's centres",
            min: 1,
            count: 0,
        });
    }
    let mut sum = Vec::with_capacity(blobs.len());
    for &(c, f) in blobs {
        finite(c, "a blob's centre")?;
        let ok = match f {
            Falloff::Blinn { a, b } | Falloff::Nishimura { a, b } => {
                positive(a, "a blob's parameter").and(positive(b, "a blob's parameter"))
            }
            Falloff::Wyvill { radius } => positive(radius, "a blob's radius"),
        };
        ok?;
        let q = local(c, DVec3::X, DVec3::Y, DVec3::Z);
        let r2 = q
            .iter()
            .map(Expr::square)
            .reduce(|a, b| a + b)
            .unwrap_or_else(|| Expr::constant(0.0));
        sum.push(r2.falloff(f));
    }
    // a balanced sum: shallow for the interval pass, and no long chain to walk
    fn total(e: &[Expr]) -> Expr {
        if e.len() == 1 {
            return e[0].clone();
        }
        let (a, b) = e.split_at(e.len() / 2);
        total(a) + total(b)
    }
    Ok(Field::new(iso - total(&sum), Distance::Sign))
}

/// The algebraic surface `sum c x^i y^j z^k = 0` of the terms `(c, [i, j, k])`,
/// inside where the polynomial is negative.
pub fn algebraic(terms: &[(f64, [u32; 3])]) -> Result<Field> {
    let [x, y, z] = Expr::axes();
    let mut sum: Option<Expr> = None;
    for &(c, [i, j, k]) in terms {
        if !c.is_finite() {
            return Err(Error::NotFinite {
                what: "a polynomial's coefficient",
            });
        }
        if i + j + k > 64 {
            return Err(Error::DegreeTooHigh {
                degree: (i + j + k) as usize,
                max: 64,
            });
        }
        let t = x.powi(i) * y.powi(j) * z.powi(k) * c;
        sum = Some(match sum {
            Some(s) => s + t,
            None => t,
        });
    }
    match sum {
        Some(s) if s.constant_value().is_none() => Ok(Field::new(s, Distance::Sign)),
        _ => Err(Error::Degenerate {
            what: "an algebraic surface",
            why: "its polynomial is a constant",
        }),
    }
}
