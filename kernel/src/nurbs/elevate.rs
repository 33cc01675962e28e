//! Degree elevation (The NURBS Book, A5.9), for clamped splines.

use super::blocks::{Blocks, Width};
use crate::math::{binomial, ControlPoint};

/// Raises the degree of a clamped spline from `p` to `p + t`. Interior knots of
/// multiplicity `p + 1` (where the spline may jump) split it into pieces that are elevated
/// one by one (A5.9 assumes multiplicities of at most `p` inside) and joined again with
/// multiplicity `p + t + 1`. Returns new knots and blocks.
pub(crate) fn elevate_degree<P: ControlPoint, W: Width>(
    p: usize,
    knots: &[f64],
    pts: &Blocks<P, W>,
    t: usize,
) -> (Vec<f64>, Blocks<P, W>) {
    let m = knots.len() - 1;
    // index of the first copy of each interior knot of multiplicity p + 1
    let mut cuts = Vec::new();
    let mut i = p + 1;
    while i < m - p {
        let mut j = i;
        while j < m && knots[j + 1] == knots[i] {
            j += 1;
        }
        if j - i + 1 == p + 1 && j < m - p {
            cuts.push(i);
        }
        i = j + 1;
    }
    if cuts.is_empty() {
        return elevate_piece(p, knots, pts, t);
    }
    let w = pts.width.get();
    let mut out_k: Vec<f64> = Vec::new();
    let mut out_p: Vec<P> = Vec::new();
    let mut start = 0; // first knot index of the current piece
    for end in cuts.into_iter().chain(std::iter::once(m + 1)) {
        // piece knots: knots[start .. end + p + 1) (clamped at both ends by construction)
        let stop = if end == m + 1 { m + 1 } else { end + p + 1 };
        let pk = &knots[start..stop];
        let first_point = start; // a piece starting at knot index s starts at point s
        let np = pk.len() - p - 1;
        let piece = Blocks::from_vec(
            pts.data[first_point * w..(first_point + np) * w].to_vec(),
            pts.width,
        );
        let (k, q) = elevate_piece(p, pk, &piece, t);
        if out_k.is_empty() {
            out_k = k;
        } else {
            out_k.extend_from_slice(&k[p + t + 1..]);
        }
        out_p.extend_from_slice(&q.data);
        start = end;
    }
    (out_k, Blocks::from_vec(out_p, pts.width))
}

/// A5.9 on a clamped spline without interior knots of multiplicity `p + 1`.
fn elevate_piece<P: ControlPoint, W: Width>(
    p: usize,
    knots: &[f64],
    pts: &Blocks<P, W>,
    t: usize,
) -> (Vec<f64>, Blocks<P, W>) {
    if t == 0 {
        return (knots.to_vec(), pts.clone());
    }
    let w = pts.width;
    let wn = w.get();
    let n = pts.count() - 1;
    let m = n + p + 1;
    let ph = p + t;
    let ph2 = ph / 2;
    // Bezier degree-elevation coefficients.
    let mut bezalfs = vec![vec![0.0; p + 1]; ph + 1];
    bezalfs[0][0] = 1.0;
    bezalfs[ph][p] = 1.0;
    for i in 1..=ph2 {
        let inv = 1.0 / binomial(ph, i);
        for j in i.saturating_sub(t)..=p.min(i) {
            bezalfs[i][j] = inv * binomial(p, j) * binomial(t, i - j);
        }
    }
    for i in ph2 + 1..ph {
        for j in i.saturating_sub(t)..=p.min(i) {
            bezalfs[i][j] = bezalfs[ph - i][p - j];
        }
    }
    let segments = {
        let mut c = 1;
        for i in p + 1..m - p {
            if knots[i] != knots[i + 1] {
                c += 1;
            }
        }
        c
    };
    let cap = n + 1 + t * segments + 1;
    let mut qw = Blocks::zeros(cap, w);
    let mut uh = vec![0.0; cap + ph + 1];
    let mut bpts = Blocks::zeros(p + 1, w);
    let mut ebpts = Blocks::zeros(ph + 1, w);
    let mut next = Blocks::zeros(p.max(1), w);
    let mut alfs = vec![0.0; p.max(1)];

    let mut mh = ph;
    let mut kind = ph + 1;
    let mut r: isize = -1;
    let mut a = p;
    let mut b = p + 1;
    let mut cind = 1;
    let mut ua = knots[0];
    qw.set(0, pts.block(0));
    uh[..=ph].iter_mut().for_each(|x| *x = ua);
    for i in 0..=p {
        bpts.set(i, pts.block(i));
    }
    while b < m {
        let i0 = b;
        while b < m && knots[b] == knots[b + 1] {
            b += 1;
        }
        let mul = b - i0 + 1;
        mh += mul + t;
        let ub = knots[b];
        let oldr = r;
        r = p as isize - mul as isize;
        let lbz = if oldr > 0 {
            ((oldr + 2) / 2) as usize
        } else {
            1
        };
        let rbz = if r > 0 {
            ph - ((r + 1) / 2) as usize
        } else {
            ph
        };
        if r > 0 {
            let numer = ub - ua;
            for k in (mul + 1..=p).rev() {
                alfs[k - mul - 1] = numer / (knots[a + k] - ua);
            }
            for j in 1..=r as usize {
                let save = r as usize - j;
                let s = mul + j;
                for k in (s..=p).rev() {
                    let al = alfs[k - s];
                    bpts.combine(k, al, k, 1.0 - al, k - 1);
                }
                next.set(save, bpts.block(p));
            }
        }
        for i in lbz..=ph {
            let dst = &mut ebpts.data[i * wn..(i + 1) * wn];
            dst.iter_mut().for_each(|x| *x = P::ZERO);
            for j in i.saturating_sub(t)..=p.min(i) {
                let f = bezalfs[i][j];
                for (c, d) in dst.iter_mut().enumerate() {
                    *d = *d + bpts.data[j * wn + c] * f;
                }
            }
        }
        if oldr > 1 {
            let mut first = kind - 2;
            let mut last = kind;
            let den = ub - ua;
            let bet = (ub - uh[kind - 1]) / den;
            for tr in 1..oldr as usize {
                let (mut i, mut j) = (first, last);
                let mut kj = j as isize - kind as isize + 1;
                while j - i > tr {
                    if i < cind {
                        let alf = (ub - uh[i]) / (ua - uh[i]);
                        qw.combine(i, alf, i, 1.0 - alf, i - 1);
                    }
                    if j >= lbz {
                        let kju = kj as usize;
                        if (j - tr) as isize <= kind as isize - ph as isize + oldr {
                            let gam = (ub - uh[j - tr]) / den;
                            ebpts.combine(kju, gam, kju, 1.0 - gam, kju + 1);
                        } else {
                            ebpts.combine(kju, bet, kju, 1.0 - bet, kju + 1);
                        }
                    }
                    i += 1;
                    j -= 1;
                    kj -= 1;
                }
                first -= 1;
                last += 1;
            }
        }
        if a != p {
            for _ in 0..(ph as isize - oldr) as usize {
                uh[kind] = ua;
                kind += 1;
            }
        }
        for j in lbz..=rbz {
            qw.set(cind, ebpts.block(j));
            cind += 1;
        }
        if b < m {
            for j in 0..r.max(0) as usize {
                bpts.set(j, next.block(j));
            }
            for j in r.max(0) as usize..=p {
                bpts.set(j, pts.block(b - p + j));
            }
            a = b;
            b += 1;
            ua = ub;
        } else {
            for i in 0..=ph {
                uh[kind + i] = ub;
            }
        }
    }
    let nh = mh - ph - 1;
    qw.truncate(nh + 1);
    uh.truncate(nh + ph + 2);
    (uh, qw)
}
