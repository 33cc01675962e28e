//! Distances from points to a mesh's triangles: what measuring a mesh against exact
//! geometry needs (how far exact edges and surfaces lie from the mesh).
//!
//! Triangles are bucketed on a uniform grid of about one triangle per bucket; a query
//! visits shells of buckets around its point until no nearer triangle can remain.

use super::{Group, Mesh};
use crate::math::DVec3;

/// The triangles of a mesh, bucketed for nearest-point queries.
#[derive(Debug, Clone)]
pub struct TriangleLocator {
    triangles: Vec<[DVec3; 3]>,
    min: DVec3,
    cell: f64,
    dims: [usize; 3],
    start: Vec<u32>,
    items: Vec<u32>,
}

impl TriangleLocator {
    /// Buckets the triangles of `mesh`.
    pub fn new<G: Group>(mesh: &Mesh<G>) -> TriangleLocator {
        let triangles: Vec<[DVec3; 3]> = mesh
            .triangles()
            .map(|t| t.map(|i| mesh.positions[i as usize]))
            .collect();
        let (mut min, mut max) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
        for t in &triangles {
            for p in t {
                min = min.min(*p);
                max = max.max(*p);
            }
        }
        if triangles.is_empty() || !min.is_finite() || !max.is_finite() {
            return TriangleLocator {
                triangles,
                min: DVec3::ZERO,
                cell: 1.0,
                dims: [1; 3],
                start: vec![0, 0],
                items: Vec::new(),
            };
        }
        let extent = (max - min).max(DVec3::splat(1e-12));
        let cell = (extent.x * extent.y * extent.z / triangles.len() as f64)
            .cbrt()
            .max(extent.max_element() / 256.0);
        let dims = [0, 1, 2].map(|a| ((extent[a] / cell).ceil() as usize).clamp(1, 256));
        let index = |p: DVec3, a: usize| (((p[a] - min[a]) / cell) as usize).min(dims[a] - 1);
        let mut count = vec![0u32; dims[0] * dims[1] * dims[2] + 1];
        let span = |t: &[DVec3; 3]| {
            let lo = t[0].min(t[1]).min(t[2]);
            let hi = t[0].max(t[1]).max(t[2]);
            [0, 1, 2].map(|a| (index(lo, a), index(hi, a)))
        };
        let key = |i: usize, j: usize, k: usize| (k * dims[1] + j) * dims[0] + i;
        for t in &triangles {
            let s = span(t);
            for k in s[2].0..=s[2].1 {
                for j in s[1].0..=s[1].1 {
                    for i in s[0].0..=s[0].1 {
                        count[key(i, j, k) + 1] += 1;
                    }
                }
            }
        }
        for b in 1..count.len() {
            count[b] += count[b - 1];
        }
        let mut fill = count.clone();
        let mut items = vec![0u32; count[count.len() - 1] as usize];
        for (n, t) in triangles.iter().enumerate() {
            let s = span(t);
            for k in s[2].0..=s[2].1 {
                for j in s[1].0..=s[1].1 {
                    for i in s[0].0..=s[0].1 {
                        let b = key(i, j, k);
                        items[fill[b] as usize] = n as u32;
                        fill[b] += 1;
                    }
                }
            }
        }
        TriangleLocator {
            triangles,
            min,
            cell,
            dims,
            start: count,
            items,
        }
    }

    /// The distance from `p` to the nearest triangle (infinite for an empty mesh).
    pub fn distance(&self, p: DVec3) -> f64 {
        self.distance_within(p, f64::INFINITY)
    }

    /// The distance from `p` to the nearest triangle where it is below `limit`, and
    /// `limit` or more otherwise (the search stops where nothing nearer can remain).
    pub fn distance_within(&self, p: DVec3, limit: f64) -> f64 {
        if self.triangles.is_empty() {
            return f64::INFINITY;
        }
        let centre = [0, 1, 2].map(|a| {
            let x = ((p[a] - self.min[a]) / self.cell).floor();
            x.clamp(0.0, (self.dims[a] - 1) as f64) as i64
        });
        // How far outside the buckets' box p lies: shells nearer than that hold nothing.
        let hi = self.min
            + DVec3::new(
                self.dims[0] as f64,
                self.dims[1] as f64,
                self.dims[2] as f64,
            ) * self.cell;
        let outside = (self.min - p).max(p - hi).max(DVec3::ZERO).length();
        let mut best = limit;
        let reach = *self.dims.iter().max().unwrap_or(&1) as i64;
        for r in 0..=reach {
            // Every triangle not yet visited lies at least (r - 1) cells away, and no
            // nearer than the buckets' box.
            if best <= outside.max((r as f64 - 1.0) * self.cell) {
                break;
            }
            for k in centre[2] - r..=centre[2] + r {
                for j in centre[1] - r..=centre[1] + r {
                    for i in centre[0] - r..=centre[0] + r {
                        let shell = (i - centre[0])
                            .abs()
                            .max((j - centre[1]).abs())
                            .max((k - centre[2]).abs());
                        if shell != r {
                            continue;
                        }
                        let c = [i, j, k];
                        if (0..3).any(|a| c[a] < 0 || c[a] >= self.dims[a] as i64) {
                            continue;
                        }
                        let b =
                            (k as usize * self.dims[1] + j as usize) * self.dims[0] + i as usize;
                        for &t in &self.items[self.start[b] as usize..self.start[b + 1] as usize] {
                            let q = closest_on_triangle(p, &self.triangles[t as usize]);
                            best = best.min((q - p).length());
                        }
                    }
                }
            }
        }
        best
    }
}

/// The point of triangle `t` nearest `p` (Ericson, Real-Time Collision Detection 5.1.5).
pub fn closest_on_triangle(p: DVec3, t: &[DVec3; 3]) -> DVec3 {
    let [a, b, c] = *t;
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(ap), ac.dot(ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return a;
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(bp), ac.dot(bp));
    if d3 >= 0.0 && d4 <= d3 {
        return b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return a + ab * (d1 / (d1 - d3));
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(cp), ac.dot(cp));
    if d6 >= 0.0 && d5 <= d6 {
        return c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return a + ac * (d2 / (d2 - d6));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    }
    let denom = va + vb + vc;
    if denom.abs() < f64::MIN_POSITIVE || !denom.is_finite() {
        // A degenerate triangle: its nearest edge end.
        return [a, b, c]
            .into_iter()
            .min_by(|x, y| {
                (*x - p)
                    .length_squared()
                    .total_cmp(&(*y - p).length_squared())
            })
            .unwrap_or(a);
    }
    a + ab * (vb / denom) + ac * (vc / denom)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::TriangleGroup;

    #[test]
    fn the_locator_agrees_with_every_triangle_tried() {
        // A fan of thin triangles about the z axis, and points all around it.
        let mut positions = vec![DVec3::ZERO];
        let mut triangles = Vec::new();
        for k in 0..40 {
            let a = k as f64 * 0.157;
            positions.push(DVec3::new(a.cos(), a.sin(), 0.1 * (k % 3) as f64));
            if k > 0 {
                triangles.push([0, k as u32, k as u32 + 1]);
            }
        }
        let mesh = Mesh {
            groups: vec![TriangleGroup {
                vertices: (0..positions.len() as u32).collect(),
                normals: vec![DVec3::Z; positions.len()],
                triangles,
            }],
            positions,
        };
        let loc = TriangleLocator::new(&mesh);
        for i in 0..200 {
            let s = i as f64;
            let p = DVec3::new(
                (s * 0.37).sin() * 2.0,
                (s * 0.91).cos() * 2.0,
                (s * 0.13).sin(),
            );
            let brute = mesh
                .triangles()
                .map(|t| {
                    let t = t.map(|i| mesh.positions[i as usize]);
                    (closest_on_triangle(p, &t) - p).length()
                })
                .fold(f64::INFINITY, f64::min);
            assert!((loc.distance(p) - brute).abs() < 1e-12, "{p}");
        }
    }
}
