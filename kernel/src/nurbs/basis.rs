//! B-spline basis functions and their derivatives (The NURBS Book, A2.2 and A2.3).
//!
//! Scratch space lives on the stack: degrees are bounded by [`MAX_DEGREE`].

/// The highest degree the kernel supports (OCCT's limit is 25).
pub const MAX_DEGREE: usize = 32;
const W: usize = MAX_DEGREE + 1;

/// The `p + 1` non-zero basis functions `N_{span-p..=span, p}(u)` into `out` (A2.2).
#[inline]
pub fn basis_functions(knots: &[f64], span: usize, u: f64, p: usize, out: &mut [f64]) {
    let mut left = [0.0; W];
    let mut right = [0.0; W];
    out[0] = 1.0;
    for j in 1..=p {
        left[j] = u - knots[span + 1 - j];
        right[j] = knots[span + j] - u;
        let mut saved = 0.0;
        for r in 0..j {
            let temp = out[r] / (right[r + 1] + left[j - r]);
            out[r] = saved + right[r + 1] * temp;
            saved = left[j - r] * temp;
        }
        out[j] = saved;
    }
}

/// Basis functions and their first `order` (1 or 2) derivatives by the derivative
/// formula (The NURBS Book, eq. 2.9) on the lower-degree functions the A2.2 recurrence
/// passes through: cheaper than A2.3 when only low orders are needed. `out[k][j]` is the
/// k-th derivative of `N_{span-p+j, p}`; requires `p < M`.
#[inline(always)]
pub fn basis_low_derivatives<const M: usize>(
    knots: &[f64],
    span: usize,
    u: f64,
    p: usize,
    order: usize,
    out: &mut [[f64; M]; 3],
) {
    let mut left = [0.0; M];
    let mut right = [0.0; M];
    let mut n = [0.0; M];
    // degree p-1 and p-2 values, kept on the way up
    let mut n1 = [0.0; M];
    let mut n2 = [0.0; M];
    n[0] = 1.0;
    if p == 2 {
        n2[0] = 1.0;
    }
    if p == 1 {
        n1[0] = 1.0;
    }
    for j in 1..=p {
        left[j] = u - knots[span + 1 - j];
        right[j] = knots[span + j] - u;
        let mut saved = 0.0;
        for r in 0..j {
            let temp = n[r] / (right[r + 1] + left[j - r]);
            n[r] = saved + right[r + 1] * temp;
            saved = left[j - r] * temp;
        }
        n[j] = saved;
        // whole-array copies: fixed size, so no call to memcpy
        if j + 2 == p {
            n2 = n;
        }
        if j + 1 == p {
            n1 = n;
        }
    }
    out[0] = n;
    out[1] = [0.0; M];
    out[2] = [0.0; M];
    if p == 0 {
        return;
    }
    // d/du of degree-q functions N_{span-q+r, q} from the degree q-1 values `lower`
    // (indexed from N_{span-q+1, q-1})
    // (eq. 2.9: N'_r = q (t_{r-1} - t_r), t_r = N_{r+1, q-1} / (u_{r+q+1} - u_{r+1}),
    // each quotient shared by the two functions beside it)
    let derive = |q: usize, lower: &[f64; M], dst: &mut [f64; M]| {
        let qf = q as f64;
        let mut before = 0.0;
        for r in 0..=q {
            let mut t = 0.0;
            if r < q {
                let den = knots[span + r + 1] - knots[span + r + 1 - q];
                if den != 0.0 {
                    t = lower[r] / den;
                }
            }
            dst[r] = qf * (before - t);
            before = t;
        }
    };
    let mut d1 = [0.0; M];
    derive(p, &n1, &mut d1);
    out[1] = d1;
    if order >= 2 && p >= 2 {
        let mut d1q = [0.0; M];
        derive(p - 1, &n2, &mut d1q);
        let mut d2 = [0.0; M];
        derive(p, &d1q, &mut d2);
        out[2] = d2;
    }
}

/// Basis functions and their derivatives up to order `n` (A2.3): `ders[k][j]` is the
/// k-th derivative of `N_{span-p+j, p}` at `u`; rows above `p` are zero.
/// `ders` must hold `n + 1` rows of at least `p + 1` entries.
pub fn basis_derivatives(
    knots: &[f64],
    span: usize,
    u: f64,
    p: usize,
    n: usize,
    ders: &mut [[f64; W]],
) {
    let mut ndu = [[0.0; W]; W];
    let mut left = [0.0; W];
    let mut right = [0.0; W];
    ndu[0][0] = 1.0;
    for j in 1..=p {
        left[j] = u - knots[span + 1 - j];
        right[j] = knots[span + j] - u;
        let mut saved = 0.0;
        for r in 0..j {
            // lower triangle: knot differences
            ndu[j][r] = right[r + 1] + left[j - r];
            let temp = ndu[r][j - 1] / ndu[j][r];
            ndu[r][j] = saved + right[r + 1] * temp;
            saved = left[j - r] * temp;
        }
        ndu[j][j] = saved;
    }
    for j in 0..=p {
        ders[0][j] = ndu[j][p];
    }
    for row in ders.iter_mut().take(n + 1).skip(1) {
        row[..=p].iter_mut().for_each(|v| *v = 0.0);
    }
    let mut a = [[0.0; W]; 2];
    for r in 0..=p {
        let (mut s1, mut s2) = (0usize, 1usize);
        a[0][0] = 1.0;
        for k in 1..=n.min(p) {
            let mut d = 0.0;
            let rk = r as isize - k as isize;
            let pk = p - k;
            if r >= k {
                a[s2][0] = a[s1][0] / ndu[pk + 1][rk as usize];
                d = a[s2][0] * ndu[rk as usize][pk];
            }
            let j1 = if rk >= -1 { 1 } else { (-rk) as usize };
            let j2 = if (r as isize - 1) <= pk as isize {
                k - 1
            } else {
                p - r
            };
            for j in j1..=j2 {
                let idx = (rk + j as isize) as usize;
                a[s2][j] = (a[s1][j] - a[s1][j - 1]) / ndu[pk + 1][idx];
                d += a[s2][j] * ndu[idx][pk];
            }
            if r <= pk {
                a[s2][k] = -a[s1][k - 1] / ndu[pk + 1][r];
                d += a[s2][k] * ndu[r][pk];
            }
            ders[k][r] = d;
            std::mem::swap(&mut s1, &mut s2);
        }
    }
    let mut factor = p as f64;
    for k in 1..=n.min(p) {
        for j in 0..=p {
            ders[k][j] *= factor;
        }
        factor *= (p - k) as f64;
    }
}

/// A zeroed derivative table for [`basis_derivatives`] with `n + 1` rows.
pub fn derivative_table(n: usize) -> Vec<[f64; W]> {
    vec![[0.0; W]; n + 1]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nurbs_book_example_2_3() {
        // U = {0,0,0,1,2,3,4,4,5,5,5}, p = 2, u = 5/2: N_{2..4,2} = 1/8, 6/8, 1/8.
        let k = [0., 0., 0., 1., 2., 3., 4., 4., 5., 5., 5.];
        let mut n = [0.0; 3];
        basis_functions(&k, 4, 2.5, 2, &mut n);
        assert!((n[0] - 0.125).abs() < 1e-15);
        assert!((n[1] - 0.75).abs() < 1e-15);
        assert!((n[2] - 0.125).abs() < 1e-15);
        let mut d = derivative_table(2);
        basis_derivatives(&k, 4, 2.5, 2, 2, &mut d);
        // N'_{2,2}(5/2) = -1/2, N'_{3,2} = 0, N'_{4,2} = 1/2; second derivatives 1, -2, 1.
        let want = [[0.125, 0.75, 0.125], [-0.5, 0.0, 0.5], [1.0, -2.0, 1.0]];
        for (row, w) in d.iter().zip(want) {
            for j in 0..3 {
                assert!((row[j] - w[j]).abs() < 1e-14, "{row:?}");
            }
        }
    }
}
