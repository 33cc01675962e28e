//! Gauss-Legendre quadrature nodes and weights on [-1, 1].

/// The `n`-point rule of [`gauss_legendre`] for `n` up to 32 (larger `n` is 32),
/// computed once per `n` and shared.
pub fn gauss_legendre_rule(n: usize) -> &'static (Vec<f64>, Vec<f64>) {
    static RULES: [std::sync::OnceLock<(Vec<f64>, Vec<f64>)>; 33] =
        [const { std::sync::OnceLock::new() }; 33];
    let n = n.clamp(1, 32);
    RULES[n].get_or_init(|| gauss_legendre(n))
}

/// The `n`-point Gauss-Legendre rule: nodes (ascending) and weights, exact for
/// polynomials of degree `2n - 1`. Nodes are the roots of `P_n`, found by Newton's
/// method from Chebyshev-like guesses (accurate to a few ulp for n up to 100s).
pub fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let n = n.max(1);
    let mut x = vec![0.0; n];
    let mut w = vec![0.0; n];
    for i in 0..n.div_ceil(2) {
        let mut z = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            // P_n(z) and P_n'(z) by the three-term recurrence
            let (mut p0, mut p1) = (1.0, z);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * z * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            let pn = if n == 1 { z } else { p1 };
            let pm = if n == 1 { 1.0 } else { p0 };
            dp = n as f64 * (z * pn - pm) / (z * z - 1.0);
            let step = pn / dp;
            z -= step;
            if step.abs() <= 1e-16 {
                break;
            }
        }
        x[i] = -z;
        x[n - 1 - i] = z;
        let wi = 2.0 / ((1.0 - z * z) * dp * dp);
        w[i] = wi;
        w[n - 1 - i] = wi;
    }
    (x, w)
}

#[cfg(test)]
mod tests {
    use super::gauss_legendre;

    #[test]
    fn integrates_polynomials_exactly() {
        for n in 1..=20 {
            let (x, w) = gauss_legendre(n);
            assert!((w.iter().sum::<f64>() - 2.0).abs() < 1e-14);
            // x^(2n-2) integrates to 2 / (2n - 1)
            let k = 2 * n - 2;
            let s: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(k as i32)).sum();
            assert!((s - 2.0 / (k + 1) as f64).abs() < 1e-13, "n {n}: {s}");
        }
    }
}
