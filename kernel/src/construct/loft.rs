//! Lofting (skinning) through section curves (The NURBS Book, sec. 10.3).

use super::compat::make_compatible;
use crate::math::DVec4;
use crate::nurbs::{averaged_knots, interpolate_points, NurbsCurve3, NurbsSurface3};
use crate::{Error, Result};

/// The surface through every section: u along the sections (made compatible, on
/// `[0, 1]`), v across them with degree `min(degree, sections - 1)` (at most 3),
/// interpolating section k at `v_k` (averaged chord lengths between corresponding control
/// points, eq. 10.8, normalized to `[0, 1]`). Rational sections interpolate in homogeneous
/// form. Sections must be all closed or all open (within `closure` distance).
pub fn loft(sections: &[NurbsCurve3], degree: usize, closure: f64) -> Result<NurbsSurface3> {
    Ok(loft_with_parameters(sections, degree, closure)?.0)
}

/// [`loft`], also returning the v parameter of each section.
pub(crate) fn loft_with_parameters(
    sections: &[NurbsCurve3],
    degree: usize,
    closure: f64,
) -> Result<(NurbsSurface3, Vec<f64>)> {
    if sections.len() < 2 {
        return Err(Error::TooFewPoints {
            what: "loft sections",
            min: 2,
            count: sections.len(),
        });
    }
    let closed = |c: &NurbsCurve3| -> Result<bool> {
        let (a, b) = c.domain();
        Ok((c.point(a)? - c.point(b)?).length() <= closure)
    };
    let first = closed(&sections[0])?;
    let name = |c: bool| if c { "closed" } else { "open" };
    for (index, s) in sections.iter().enumerate().skip(1) {
        let c = closed(s)?;
        if c != first {
            return Err(Error::IncompatibleSections {
                index,
                expected: name(first),
                found: name(c),
            });
        }
    }
    let secs = make_compatible(sections)?;
    let k = secs.len();
    let q = degree.clamp(1, 3).min(k - 1);
    let n = secs[0].homogeneous_points().len();
    // v parameters: average over control-point columns of normalized chord lengths
    let mut v = vec![0.0; k];
    let mut columns = 0;
    for i in 0..n {
        let pts: Vec<_> = secs.iter().map(|s| s.control_points()[i]).collect();
        let total: f64 = pts.windows(2).map(|w| (w[1] - w[0]).length()).sum();
        if total == 0.0 {
            continue; // a column collapsed to one point carries no spacing
        }
        columns += 1;
        let mut acc = 0.0;
        for j in 1..k {
            acc += (pts[j] - pts[j - 1]).length();
            v[j] += acc / total;
        }
    }
    if columns == 0 {
        return Err(Error::CoincidentPoints {
            first: 0,
            second: 1,
        });
    }
    for x in v.iter_mut() {
        *x /= columns as f64;
    }
    v[k - 1] = 1.0;
    if let Some(j) = (1..k).find(|&j| v[j] <= v[j - 1]) {
        return Err(Error::CoincidentPoints {
            first: j - 1,
            second: j,
        });
    }
    let kv = averaged_knots(&v, q)?;
    let mut net = vec![DVec4::ZERO; n * k];
    for i in 0..n {
        let col: Vec<DVec4> = secs.iter().map(|s| s.homogeneous_points()[i]).collect();
        let ctrl = interpolate_points(&col, &v, &kv)?;
        for (j, c) in ctrl.into_iter().enumerate() {
            net[i * k + j] = c;
        }
    }
    let s = NurbsSurface3::from_homogeneous(
        secs[0].degree(),
        q,
        secs[0].knots().as_slice().to_vec(),
        kv.as_slice().to_vec(),
        n,
        k,
        net,
    )?;
    Ok((s, v))
}
