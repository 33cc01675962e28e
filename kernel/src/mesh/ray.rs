//! Rays against triangles (Möller and Trumbore's test), and the normals of an indexed
//! triangle set: per face, and per vertex as the area-weighted mean of its faces'.

use crate::math::DVec3;

/// Where a ray meets a triangle: the ray's parameter `t` (the point is `origin + t
/// direction`) and the barycentric coordinates `u`, `v` of the point (weights of the
/// second and third corners).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RayHit {
    /// Along the ray, in units of its direction.
    pub t: f64,
    /// The second corner's weight.
    pub u: f64,
    /// The third corner's weight.
    pub v: f64,
}

/// Below this sine of the angle between the ray and the triangle's plane, the ray is
/// taken as parallel to it (it meets the plane nowhere, or everywhere).
const PARALLEL: f64 = 1e-12;

/// Where the ray from `origin` along `direction` meets the triangle `abc` at `t >= 0`,
/// either side, edges and corners included; `None` when it misses, runs parallel to the
/// triangle's plane, or the triangle has no area.
pub fn ray_triangle(origin: DVec3, direction: DVec3, [a, b, c]: [DVec3; 3]) -> Option<RayHit> {
    let (e1, e2) = (b - a, c - a);
    let p = direction.cross(e2);
    let det = e1.dot(p);
    let scale = e1.cross(e2).length() * direction.length();
    // NaN (a non-finite input) fails this too
    let crosses = det.abs() > PARALLEL * scale;
    if !crosses {
        return None;
    }
    let inv = 1.0 / det;
    let s = origin - a;
    let u = s.dot(p) * inv;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let q = s.cross(e1);
    let v = direction.dot(q) * inv;
    if v < 0.0 || u + v > 1.0 {
        return None;
    }
    let t = e2.dot(q) * inv;
    (t >= 0.0).then_some(RayHit { t, u, v })
}

/// Per triangle, its unit normal (counter-clockwise corners seen from where it points);
/// zero for a triangle without area.
pub fn face_normals(positions: &[DVec3], triangles: &[[u32; 3]]) -> Vec<DVec3> {
    triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| positions[i as usize]);
            (b - a).cross(c - a).normalize_or_zero()
        })
        .collect()
}

/// Per position, the unit mean of the normals of the triangles round it, each weighted
/// by its area; zero for a position no triangle with area uses.
pub fn vertex_normals(positions: &[DVec3], triangles: &[[u32; 3]]) -> Vec<DVec3> {
    let mut sum = vec![DVec3::ZERO; positions.len()];
    for t in triangles {
        let [a, b, c] = t.map(|i| positions[i as usize]);
        // twice the area times the unit normal
        let n = (b - a).cross(c - a);
        for &i in t {
            sum[i as usize] += n;
        }
    }
    sum.into_iter().map(DVec3::normalize_or_zero).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    const TRI: [DVec3; 3] = [DVec3::ZERO, DVec3::X, DVec3::Y];

    #[test]
    fn a_ray_meets_a_triangle_where_it_crosses_it() {
        let hit = ray_triangle(DVec3::new(0.25, 0.5, -2.0), DVec3::Z, TRI).unwrap();
        assert_eq!(
            hit,
            RayHit {
                t: 2.0,
                u: 0.25,
                v: 0.5
            }
        );
        // from the other side, and along a longer direction
        let hit = ray_triangle(DVec3::new(0.25, 0.5, 3.0), -2.0 * DVec3::Z, TRI).unwrap();
        assert_eq!(hit.t, 1.5);
        // on an edge and on a corner
        assert!(ray_triangle(DVec3::new(0.5, 0.5, -1.0), DVec3::Z, TRI).is_some());
        assert!(ray_triangle(DVec3::new(0.0, 0.0, -1.0), DVec3::Z, TRI).is_some());
        // past the long edge, behind the origin, parallel, and on a flat triangle
        assert!(ray_triangle(DVec3::new(0.6, 0.6, -1.0), DVec3::Z, TRI).is_none());
        assert!(ray_triangle(DVec3::new(0.25, 0.25, 1.0), DVec3::Z, TRI).is_none());
        assert!(ray_triangle(DVec3::new(0.25, 0.25, 0.0), DVec3::X, TRI).is_none());
        let flat = [DVec3::ZERO, DVec3::X, 2.0 * DVec3::X];
        assert!(ray_triangle(DVec3::new(0.5, 0.0, -1.0), DVec3::Z, flat).is_none());
        assert!(ray_triangle(DVec3::ZERO, DVec3::ZERO, TRI).is_none());
    }

    /// The octahedron with corners on the axes, counter-clockwise seen from outside.
    fn octahedron() -> (Vec<DVec3>, Vec<[u32; 3]>) {
        let p = vec![
            DVec3::X,
            -DVec3::X,
            DVec3::Y,
            -DVec3::Y,
            DVec3::Z,
            -DVec3::Z,
        ];
        let mut t = Vec::new();
        for (x, y) in [(0, 2), (2, 1), (1, 3), (3, 0)] {
            t.push([x, y, 4]);
            t.push([y, x, 5]);
        }
        (p, t)
    }

    #[test]
    fn the_octahedron_s_normals_are_its_symmetry_axes() {
        let (p, t) = octahedron();
        for (n, tri) in face_normals(&p, &t).iter().zip(&t) {
            let centre = tri.iter().map(|&i| p[i as usize]).sum::<DVec3>() / 3.0;
            // each face's normal points along its centre, at 1/sqrt 3 per axis
            assert!((*n - centre.normalize()).length() < 1e-15, "{n}");
        }
        for (n, q) in vertex_normals(&p, &t).iter().zip(&p) {
            assert!((*n - *q).length() < 1e-15, "{n} at {q}");
        }
        // a ray from the centre leaves through exactly one face; through the solid, two
        let out: usize = t
            .iter()
            .filter(|tri| {
                ray_triangle(
                    DVec3::ZERO,
                    DVec3::new(0.3, 0.2, 0.1),
                    tri.map(|i| p[i as usize]),
                )
                .is_some()
            })
            .count();
        assert_eq!(out, 1);
        let through = t
            .iter()
            .filter(|tri| {
                ray_triangle(
                    DVec3::new(0.1, 0.2, -5.0),
                    DVec3::Z,
                    tri.map(|i| p[i as usize]),
                )
                .is_some()
            })
            .count();
        assert_eq!(through, 2);
    }
}
