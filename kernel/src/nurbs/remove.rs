//! Knot removal within a tolerance (The NURBS Book, A5.8).

use super::blocks::{Blocks, Width};
use crate::math::{ControlPoint, Homogeneous};

/// Tries to remove the knot `u` (last index `r`, multiplicity `s`) up to `num` times
/// from a spline of degree `p`. Control points are compared in the space they live in
/// with tolerance `tol`. Returns how many times it was removed, with the new knots and
/// blocks.
pub(crate) fn remove_knot<P: ControlPoint, W: Width>(
    p: usize,
    knots: &[f64],
    pts: &Blocks<P, W>,
    u: f64,
    r: usize,
    s: usize,
    num: usize,
    tol: f64,
) -> (usize, Vec<f64>, Blocks<P, W>) {
    let mut uu = knots.to_vec();
    let mut pw = pts.clone();
    let n = pts.count() as isize - 1;
    let m = n + p as isize + 1;
    let (p, r, s) = (p as isize, r as isize, s as isize);
    let ord = p + 1;
    let fout = (2 * r - s - p) / 2;
    let mut last = r - s;
    let mut first = r - p;
    let mut temp = Blocks::zeros((2 * p + 1) as usize, pw.width);
    let mut t = 0isize;
    let kn = |i: isize| uu_at(knots, i);
    while (t as usize) < num {
        let off = first - 1;
        if off < 0 || last + 1 > n || (last + 1 - off) as usize >= temp.count() {
            break;
        }
        temp.set(0, pw.block(off as usize));
        temp.set((last + 1 - off) as usize, pw.block((last + 1) as usize));
        let (mut i, mut j) = (first, last);
        let (mut ii, mut jj) = (1isize, last - off);
        while j - i > t {
            let alfi = (u - kn(i)) / (kn(i + ord + t) - kn(i));
            let alfj = (u - kn(j - t)) / (kn(j + ord) - kn(j - t));
            for c in 0..pw.width.get() {
                let a = (pw.block(i as usize)[c] - temp.block((ii - 1) as usize)[c] * (1.0 - alfi))
                    * (1.0 / alfi);
                temp.data[ii as usize * pw.width.get() + c] = a;
            }
            for c in 0..pw.width.get() {
                let b = (pw.block(j as usize)[c] - temp.block((jj + 1) as usize)[c] * alfj)
                    * (1.0 / (1.0 - alfj));
                temp.data[jj as usize * pw.width.get() + c] = b;
            }
            i += 1;
            ii += 1;
            j -= 1;
            jj -= 1;
        }
        let removable = if j - i < t {
            temp.distance((ii - 1) as usize, &temp, (jj + 1) as usize) <= tol
        } else {
            let alfi = (u - kn(i)) / (kn(i + ord + t) - kn(i));
            let mut d = 0.0f64;
            for c in 0..pw.width.get() {
                let blend = temp.block((ii + t + 1) as usize)[c] * alfi
                    + temp.block((ii - 1) as usize)[c] * (1.0 - alfi);
                d = d.max((pw.block(i as usize)[c] - blend).norm());
            }
            d <= tol
        };
        if !removable {
            break;
        }
        let (mut i, mut j) = (first, last);
        while j - i > t {
            let bi = temp.block((i - off) as usize).to_vec();
            pw.set(i as usize, &bi);
            let bj = temp.block((j - off) as usize).to_vec();
            pw.set(j as usize, &bj);
            i += 1;
            j -= 1;
        }
        first -= 1;
        last += 1;
        t += 1;
    }
    if t == 0 {
        return (0, uu, pw);
    }
    for k in r + 1..=m {
        uu[(k - t) as usize] = uu[k as usize];
    }
    uu.truncate((m + 1 - t) as usize);
    let mut j = fout;
    let mut i = j;
    for k in 1..t {
        if k % 2 == 1 {
            i += 1;
        } else {
            j -= 1;
        }
    }
    for k in i + 1..=n {
        pw.copy(j as usize, k as usize);
        j += 1;
    }
    pw.truncate((n + 1 - t) as usize);
    (t as usize, uu, pw)
}

#[inline]
fn uu_at(knots: &[f64], i: isize) -> f64 {
    knots[i as usize]
}

/// The homogeneous-space tolerance that bounds the Cartesian deviation by `d`
/// (The NURBS Book, eq. 5.30): `d w_min / (1 + max |P|)`.
pub(crate) fn homogeneous_tolerance<H: Homogeneous>(pts: &[H], d: f64) -> f64 {
    let wmin = pts.iter().map(|h| h.weight()).fold(f64::INFINITY, f64::min);
    let pmax = pts.iter().map(|h| h.project().norm()).fold(0.0, f64::max);
    d * wmin / (1.0 + pmax)
}
