//! Chaikin's corner cutting: each edge `P_i P_(i+1)` of the polygon gives the points at
//! a quarter and three quarters along it. The polygons converge to the uniform
//! quadratic B-spline with the first polygon as its control polygon: each level is
//! that curve's control polygon after halving its knot spacing.

use super::{check_polygon, count_after, Polygon};
use crate::math::DVec3;
use crate::nurbs::NurbsCurve3;
use crate::Result;

/// The polygon after `levels` levels of corner cutting. An open polygon of `n >= 2`
/// points becomes one of `2 (n - 1)`; a closed one of `n >= 3`, one of `2 n`.
pub fn chaikin(points: &[DVec3], polygon: Polygon, levels: usize) -> Result<Vec<DVec3>> {
    let min = match polygon {
        Polygon::Open => 2,
        Polygon::Closed => 3,
    };
    check_polygon(points, min, "Chaikin subdivision")?;
    count_after(points.len(), levels, |n| match polygon {
        Polygon::Open => 2 * (n - 1),
        Polygon::Closed => 2 * n,
    })?;
    let mut current = points.to_vec();
    for _ in 0..levels {
        let n = current.len();
        let edges = match polygon {
            Polygon::Open => n - 1,
            Polygon::Closed => n,
        };
        let mut next = Vec::with_capacity(2 * edges);
        for i in 0..edges {
            let (a, b) = (current[i], current[(i + 1) % n]);
            next.push(0.75 * a + 0.25 * b);
            next.push(0.25 * a + 0.75 * b);
        }
        current = next;
    }
    Ok(current)
}

/// The curve the polygons converge to: the uniform quadratic B-spline on the polygon
/// (knots `0, 1, 2, ...`; domain from the middle of the first edge to the middle of the
/// last), a closed polygon's first two points repeated at its end.
pub fn chaikin_limit(points: &[DVec3], polygon: Polygon) -> Result<NurbsCurve3> {
    check_polygon(points, 3, "Chaikin's limit curve")?;
    let mut net = points.to_vec();
    if polygon == Polygon::Closed {
        net.extend_from_slice(&points[..2]);
    }
    let knots = (0..net.len() + 3).map(|k| k as f64).collect();
    NurbsCurve3::new(2, knots, net, None)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Error;

    fn polygon() -> Vec<DVec3> {
        (0..8)
            .map(|i| {
                let t = i as f64;
                DVec3::new(t, (0.9 * t).sin() * 3.0, 0.2 * t * t)
            })
            .collect()
    }

    /// The largest distance of a level's points from the limit curve at their Greville
    /// abscissae (a span's middle of the halved knots), over the points inside the
    /// domain.
    fn distance_to_limit(q: &[DVec3], limit: &NurbsCurve3, level: usize) -> f64 {
        let h = 0.5f64.powi(level as i32);
        let (a, _) = limit.domain();
        (1..q.len() - 1)
            .map(|j| (q[j] - limit.point(a + (j as f64 - 0.5) * h).unwrap()).length())
            .fold(0.0, f64::max)
    }

    #[test]
    fn the_polygons_converge_to_the_quadratic_b_spline_at_second_order() {
        for polygon_kind in [Polygon::Open, Polygon::Closed] {
            let p = polygon();
            let limit = chaikin_limit(&p, polygon_kind).unwrap();
            let mut errors = Vec::new();
            for level in [4, 8, 12, 14] {
                let q = chaikin(&p, polygon_kind, level).unwrap();
                errors.push((level, distance_to_limit(&q, &limit, level)));
            }
            // four levels halve the spacing 16 times: second order divides by 256
            for w in errors.windows(2) {
                let order = (w[0].1 / w[1].1).log2() / (w[1].0 - w[0].0) as f64;
                assert!(
                    (order - 2.0).abs() < 0.05,
                    "{polygon_kind:?}: order {order}"
                );
            }
            let size = p.iter().map(|x| x.length()).fold(0.0, f64::max);
            let (_, last) = errors[errors.len() - 1];
            assert!(last <= 1e-9 * size, "{polygon_kind:?}: {last}");
        }
    }

    #[test]
    fn bad_polygons_are_refused() {
        let p = polygon();
        assert!(matches!(
            chaikin(&p[..1], Polygon::Open, 1),
            Err(Error::TooFewPoints {
                min: 2,
                count: 1,
                ..
            })
        ));
        let mut bad = p.clone();
        bad[3].y = f64::NAN;
        assert!(matches!(
            chaikin(&bad, Polygon::Closed, 1),
            Err(Error::PointNotFinite { index: 3 })
        ));
        assert!(matches!(
            chaikin(&p, Polygon::Closed, 40),
            Err(Error::TooLarge { .. })
        ));
        assert_eq!(chaikin(&p, Polygon::Open, 0).unwrap(), p);
        assert_eq!(
            chaikin(&p, Polygon::Open, 2).unwrap().len(),
            2 * (2 * 7 - 1)
        );
    }
}
