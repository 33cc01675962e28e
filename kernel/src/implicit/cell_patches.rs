//! The surface patches inside one grid cell: for each sign configuration of its eight
//! corners, and each way its ambiguous faces are resolved, the closed loops of crossing
//! edges the surface follows through the cell.
//!
//! The loops are built face by face, so two cells that share a face and resolve it the
//! same way (the asymptotic decider on the face's four values, which does not depend on
//! the cell asking) join up: the patches of all cells form one closed, oriented surface.
//! Marching cubes fans each loop into triangles; dual contouring puts one vertex in each.
//!
//! Numbering: corner `x | y << 1 | z << 2`; the edge along axis `a` whose other two
//! coordinates (axes `a + 1`, `a + 2`, cyclically) are the bits `b`, `c` is `4a + b + 2c`.

use std::sync::OnceLock;

/// The loops of one cell: `count` loops, loop `l` being `edges[starts[l]..starts[l + 1]]`
/// in order, oriented counter-clockwise seen from outside (the surface normal points to
/// where the field is positive); `loop_of[e]` is the loop through edge `e` (or
/// [`NONE`]).
#[derive(Debug, Clone, Copy)]
pub(crate) struct CellPatches {
    pub count: u8,
    pub starts: [u8; 5],
    pub edges: [u8; 12],
    pub loop_of: [u8; 12],
}

/// No loop.
pub(crate) const NONE: u8 = u8::MAX;

/// The corner with the axis bits `bits` set (`bits[a]` for axis `a`).
fn corner(bits: [u8; 3]) -> u8 {
    bits[0] | bits[1] << 1 | bits[2] << 2
}

/// The edge from corner `from` to corner `to` (which differ in one bit).
pub(crate) fn edge_between(from: u8, to: u8) -> u8 {
    let d = from ^ to;
    let a = d.trailing_zeros() as u8;
    let low = from & !d;
    let b = (low >> ((a + 1) % 3)) & 1;
    let c = (low >> ((a + 2) % 3)) & 1;
    4 * a + b + 2 * c
}

/// The two corners of edge `e`, the low end first.
pub(crate) fn edge_corners(e: u8) -> (u8, u8) {
    let a = e / 4;
    let mut bits = [0u8; 3];
    bits[((a + 1) % 3) as usize] = e & 1;
    bits[((a + 2) % 3) as usize] = (e >> 1) & 1;
    let low = corner(bits);
    (low, low | 1 << a)
}

/// The four corners of face `f` (axis `f / 2`, side `f % 2`) counter-clockwise seen
/// from outside the cell.
pub(crate) fn face_corners(f: u8) -> [u8; 4] {
    FACE_CORNERS[f as usize]
}

const FACE_CORNERS: [[u8; 4]; 6] = {
    let mut table = [[0u8; 4]; 6];
    let mut f = 0;
    while f < 6 {
        let (a, side) = (f / 2, (f % 2) as u8);
        let (b, c) = ((a + 1) % 3, (a + 2) % 3);
        let walk: [(u8, u8); 4] = if side == 1 {
            [(0, 0), (1, 0), (1, 1), (0, 1)]
        } else {
            [(0, 0), (0, 1), (1, 1), (1, 0)]
        };
        let mut k = 0;
        while k < 4 {
            let (u, v) = walk[k];
            table[f][k] = side << a | u << b | v << c;
            k += 1;
        }
        f += 1;
    }
    table
};

/// The faces ambiguous under `config` (bit `k` set: corner `k` inside), bit `f` for
/// face `f`: those whose inside corners are the two ends of one diagonal.
pub(crate) fn ambiguous_faces(config: u8) -> u8 {
    AMBIGUOUS_FACES[config as usize]
}

const AMBIGUOUS_FACES: [u8; 256] = {
    let mut table = [0u8; 256];
    let mut config = 0;
    while config < 256 {
        let mut f = 0;
        while f < 6 {
            let k = FACE_CORNERS[f];
            let (b0, b1, b2, b3) = (
                config >> k[0] & 1,
                config >> k[1] & 1,
                config >> k[2] & 1,
                config >> k[3] & 1,
            );
            if b0 == b2 && b1 == b3 && b0 != b1 {
                table[config] |= 1 << f;
            }
            f += 1;
        }
        config += 1;
    }
    table
};

/// Whether the inside corners of an ambiguous face are joined across it, from its four
/// values in walking order: the bilinear saddle lies inside exactly when the product of
/// the inside diagonal's values exceeds the other's (both factors of the inside one are
/// negative). The products do not depend on where the walk starts or which way it goes,
/// so both cells on the face decide alike.
pub(crate) fn inside_joined(values: [f64; 4], first_inside: bool) -> bool {
    let (p02, p13) = (values[0] * values[2], values[1] * values[3]);
    if first_inside {
        p02 > p13
    } else {
        p13 > p02
    }
}

/// The patches for `config` with `joined` (bit `f`: the inside corners of face `f` are
/// joined across it; read only for ambiguous faces).
pub(crate) fn patches(config: u8, joined: u8) -> &'static CellPatches {
    static TABLE: OnceLock<Vec<CellPatches>> = OnceLock::new();
    let table = TABLE.get_or_init(|| {
        (0..256 * 64)
            .map(|i| build(((i >> 6) & 0xff) as u8, (i & 63) as u8))
            .collect()
    });
    &table[(config as usize) << 6 | (joined & 63) as usize]
}

/// Builds one entry: on every face a segment from each entry edge (walking from an
/// outside corner to an inside one) to an exit edge; each crossing edge is an entry on
/// one of its faces and an exit on the other, so following the segments closes loops.
fn build(config: u8, joined: u8) -> CellPatches {
    let inside = |k: u8| config >> k & 1 == 1;
    let mut next = [NONE; 12];
    for f in 0..6u8 {
        let fc = face_corners(f);
        let edge = |k: usize| edge_between(fc[k % 4], fc[(k + 1) % 4]);
        let entries: Vec<usize> = (0..4)
            .filter(|&k| !inside(fc[k]) && inside(fc[(k + 1) % 4]))
            .collect();
        if entries.len() == 1 {
            let k = entries[0];
            let exit = (1..4)
                .map(|d| (k + d) % 4)
                .find(|&j| inside(fc[j]) && !inside(fc[(j + 1) % 4]))
                .unwrap_or(k);
            next[edge(k) as usize] = edge(exit);
        } else if entries.len() == 2 {
            let join = joined >> f & 1 == 1;
            for k in entries {
                // Entry k arrives at inside corner k + 1. Apart, the segment cuts that
                // corner off (exit k + 1); joined, it runs on to the exit before k.
                let exit = if join { (k + 3) % 4 } else { (k + 1) % 4 };
                next[edge(k) as usize] = edge(exit);
            }
        }
    }
    let mut p = CellPatches {
        count: 0,
        starts: [0; 5],
        edges: [0; 12],
        loop_of: [NONE; 12],
    };
    let mut n = 0usize;
    for start in 0..12u8 {
        if next[start as usize] == NONE || p.loop_of[start as usize] != NONE {
            continue;
        }
        let l = p.count;
        let mut e = start;
        while p.loop_of[e as usize] == NONE {
            p.loop_of[e as usize] = l;
            p.edges[n] = e;
            n += 1;
            e = next[e as usize];
        }
        p.count += 1;
        p.starts[p.count as usize] = n as u8;
    }
    p
}

#[cfg(test)]
mod tests {
    use super::*;

    fn corner_point(k: u8) -> [f64; 3] {
        [(k & 1) as f64, (k >> 1 & 1) as f64, (k >> 2 & 1) as f64]
    }

    fn edge_middle(e: u8) -> [f64; 3] {
        let (a, b) = edge_corners(e);
        let (p, q) = (corner_point(a), corner_point(b));
        [0, 1, 2].map(|i| 0.5 * (p[i] + q[i]))
    }

    #[test]
    fn one_inside_corner_gives_one_triangle_facing_away_from_it() {
        let p = patches(1, 0);
        assert_eq!(p.count, 1);
        let l = &p.edges[..p.starts[1] as usize];
        assert_eq!(l, &[0, 4, 8]);
        let [a, b, c] = [l[0], l[1], l[2]].map(edge_middle);
        let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let v = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
        let n = [
            u[1] * v[2] - u[2] * v[1],
            u[2] * v[0] - u[0] * v[2],
            u[0] * v[1] - u[1] * v[0],
        ];
        assert!(n.iter().all(|&x| x > 0.0), "{n:?}");
    }

    #[test]
    fn every_crossing_edge_lies_on_exactly_one_loop() {
        for config in 0..=255u8 {
            for joined in 0..64u8 {
                let p = patches(config, joined);
                for e in 0..12u8 {
                    let (a, b) = edge_corners(e);
                    let crosses = (config >> a & 1) != (config >> b & 1);
                    assert_eq!(p.loop_of[e as usize] != NONE, crosses, "{config} {e}");
                }
                assert_eq!(p.starts[p.count as usize] as u32, {
                    (0..12u8).filter(|&e| p.loop_of[e as usize] != NONE).count() as u32
                });
                for l in 0..p.count as usize {
                    assert!(p.starts[l + 1] - p.starts[l] >= 3);
                }
            }
        }
    }

    #[test]
    fn an_ambiguous_face_is_decided_alike_from_either_side() {
        let v = [-1.0, 0.5, -2.0, 3.0];
        let turned = [v[2], v[1], v[0], v[3]];
        assert_eq!(inside_joined(v, true), inside_joined(turned, true));
        let shifted = [v[1], v[2], v[3], v[0]];
        assert_eq!(inside_joined(v, true), inside_joined(shifted, false));
    }

    #[test]
    fn the_segments_of_two_cells_on_a_shared_face_run_opposite_ways() {
        // On the face they share, the two cells walk its corners in opposite senses, so
        // each segment one cell follows from p to q the other follows from q to p: the
        // patches join into one oriented surface.
        for config in 0..=255u8 {
            for joined in 0..64u8 {
                let low = patches(config, joined);
                // The cell above along x: its corners with x = 0 are ours with x = 1.
                let mut upper = 0u8;
                for k in 0..8u8 {
                    let ours = (k | 1) as usize;
                    if k & 1 == 0 && config >> ours & 1 == 1 {
                        upper |= 1 << k;
                    }
                }
                let up_joined = if joined >> 1 & 1 == 1 { 1 } else { 0 };
                let high = patches(upper, up_joined);
                let ours = segments_on(low, 1);
                let theirs = segments_on(high, 0);
                for (p, q) in &ours {
                    let (p, q) = (onto_upper(*p), onto_upper(*q));
                    assert!(theirs.contains(&(q, p)), "{config} {joined}");
                }
                assert_eq!(ours.len(), theirs.len());
            }
        }
    }

    /// The segments of `p` on face `f` as (from edge, to edge).
    fn segments_on(p: &CellPatches, f: u8) -> Vec<(u8, u8)> {
        let fc = face_corners(f);
        let on_face = |e: u8| {
            let (a, b) = edge_corners(e);
            fc.contains(&a) && fc.contains(&b)
        };
        let mut out = Vec::new();
        for l in 0..p.count as usize {
            let lp = &p.edges[p.starts[l] as usize..p.starts[l + 1] as usize];
            for i in 0..lp.len() {
                let (e, g) = (lp[i], lp[(i + 1) % lp.len()]);
                if on_face(e) && on_face(g) {
                    out.push((e, g));
                }
            }
        }
        out
    }

    /// An edge on the lower cell's face x = 1 as the upper cell names it on its x = 0
    /// face (an edge along y has x as its second bit, one along z as its first).
    fn onto_upper(e: u8) -> u8 {
        if e < 8 {
            e - 2
        } else {
            e - 1
        }
    }
}
