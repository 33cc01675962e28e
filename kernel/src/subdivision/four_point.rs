//! The four-point interpolating scheme (Dyn, Levin and Gregory): the polygon's points
//! stay, and between `P_i` and `P_(i+1)` comes `(1/2 + w)(P_i + P_(i+1)) - w(P_(i-1) +
//! P_(i+2))`. With the tension `w = 1/16` the new point is the cubic through the four
//! at the middle of their middle interval, so points on a cubic stay on it; an open
//! polygon's end intervals take the cubic through its first (last) four points, so the
//! ends keep that too.

use super::{check_polygon, count_after, Polygon};
use crate::math::DVec3;
use crate::{Error, Result};

/// The tension that reproduces cubics (the scheme's limit is C1 for `0 < w < 1/8`).
pub const CUBIC_TENSION: f64 = 1.0 / 16.0;

/// The polygon after `levels` levels of the four-point scheme with tension `w` (in
/// `0..1/8`, where the limit is smooth). An open polygon of `n >= 4` points becomes one
/// of `2 n - 1`; a closed one of `n >= 3`, one of `2 n`. An open polygon's end
/// intervals take the cubic through the four points at that end, whatever `w`.
pub fn four_point_scheme(
    points: &[DVec3],
    polygon: Polygon,
    levels: usize,
    w: f64,
) -> Result<Vec<DVec3>> {
    if !(w > 0.0 && w < 0.125) {
        return Err(Error::TensionOutOfRange { value: w });
    }
    let min = match polygon {
        Polygon::Open => 4,
        Polygon::Closed => 3,
    };
    check_polygon(points, min, "the four-point scheme")?;
    count_after(points.len(), levels, |n| match polygon {
        Polygon::Open => 2 * n - 1,
        Polygon::Closed => 2 * n,
    })?;
    let mut current = points.to_vec();
    for _ in 0..levels {
        let n = current.len();
        let p = |i: isize| current[i.rem_euclid(n as isize) as usize];
        let rule = |i: isize| (0.5 + w) * (p(i) + p(i + 1)) - w * (p(i - 1) + p(i + 2));
        // the cubic through the first four points at the middle of the first interval
        let end =
            |a: DVec3, b: DVec3, c: DVec3, d: DVec3| (5.0 * a + 15.0 * b - 5.0 * c + d) / 16.0;
        let mut next = Vec::with_capacity(2 * n);
        match polygon {
            Polygon::Closed => {
                for i in 0..n as isize {
                    next.push(p(i));
                    next.push(rule(i));
                }
            }
            Polygon::Open => {
                let last = n as isize - 1;
                for i in 0..last {
                    next.push(p(i));
                    next.push(if i == 0 {
                        end(p(0), p(1), p(2), p(3))
                    } else if i == last - 1 {
                        end(p(last), p(last - 1), p(last - 2), p(last - 3))
                    } else {
                        rule(i)
                    });
                }
                next.push(p(last));
            }
        }
        current = next;
    }
    Ok(current)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nurbs::NurbsCurve3;

    #[test]
    fn points_on_a_cubic_stay_on_it() {
        // a non-planar cubic of the NURBS core, sampled at equal parameter steps
        let cubic = NurbsCurve3::new(
            3,
            vec![0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0],
            vec![
                DVec3::new(0.0, 0.0, 0.0),
                DVec3::new(1.0, 3.0, 1.0),
                DVec3::new(3.0, -2.0, 2.0),
                DVec3::new(4.0, 1.0, -1.0),
            ],
            None,
        )
        .unwrap();
        let n = 7;
        let samples: Vec<DVec3> = (0..n)
            .map(|i| cubic.point(i as f64 / (n - 1) as f64).unwrap())
            .collect();
        let levels = 6;
        let q = four_point_scheme(&samples, Polygon::Open, levels, CUBIC_TENSION).unwrap();
        let steps = (n - 1) << levels;
        assert_eq!(q.len(), steps + 1);
        for (j, x) in q.iter().enumerate() {
            let exact = cubic.point(j as f64 / steps as f64).unwrap();
            assert!((*x - exact).length() < 1e-12, "point {j}: {x} vs {exact}");
        }
    }

    #[test]
    fn a_circle_is_approached_at_fourth_order_in_the_first_spacing() {
        // a circle sampled at equal angles: the points the scheme inserts lie on it to
        // O(h^4) of the first spacing
        let angle = |t: f64| 2.0 * std::f64::consts::PI * t;
        let mut errors = Vec::new();
        for n in [8usize, 16, 32, 64] {
            let samples: Vec<DVec3> = (0..n)
                .map(|i| {
                    let a = angle(i as f64 / n as f64);
                    DVec3::new(2.0 * a.cos(), 2.0 * a.sin(), 0.0)
                })
                .collect();
            let q = four_point_scheme(&samples, Polygon::Closed, 5, CUBIC_TENSION).unwrap();
            let radial = q
                .iter()
                .map(|x| (x.length() - 2.0).abs())
                .fold(0.0, f64::max);
            errors.push(radial);
        }
        for w in errors.windows(2) {
            let order = (w[0] / w[1]).log2();
            assert!(order > 3.7 && order < 4.3, "order {order} ({errors:?})");
        }
    }

    #[test]
    fn bad_input_is_refused() {
        let p = vec![DVec3::ZERO, DVec3::X, DVec3::Y];
        assert!(matches!(
            four_point_scheme(&p, Polygon::Open, 1, CUBIC_TENSION),
            Err(Error::TooFewPoints {
                min: 4,
                count: 3,
                ..
            })
        ));
        for w in [0.2, 0.0, f64::NAN] {
            assert!(matches!(
                four_point_scheme(&p, Polygon::Closed, 1, w),
                Err(Error::TensionOutOfRange { .. })
            ));
        }
        assert_eq!(
            four_point_scheme(&p, Polygon::Closed, 2, CUBIC_TENSION)
                .unwrap()
                .len(),
            12
        );
    }
}
