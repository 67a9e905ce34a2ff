//! Gauss–Legendre quadrature nodes and weights (Abramowitz & Stegun 25.4.29), computed by Newton
//! iteration on the Legendre polynomial P_n from the Tricomi initial guesses; used to precompute
//! the albedo tables of `roughplastic` as Mitsuba 3 does with `quad::gauss_legendre`.

/// The `n` nodes in (−1, 1) (ascending) and their weights (summing to 2), in f64.
pub fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut nodes = vec![0.0; n];
    let mut weights = vec![0.0; n];
    for i in 0..n {
        // Initial guess for the i-th root counted from +1.
        let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            // P_n(x) and P_n'(x) by the three-term recurrence.
            let (mut p0, mut p1) = (1.0f64, x);
            for k in 2..=n {
                let k = k as f64;
                let p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
                p0 = p1;
                p1 = p2;
            }
            let pn = if n == 0 {
                1.0
            } else if n == 1 {
                x
            } else {
                p1
            };
            let pm = if n == 1 { 1.0 } else { p0 };
            dp = n as f64 * (x * pn - pm) / (x * x - 1.0);
            let dx = pn / dp;
            x -= dx;
            if dx.abs() < 1e-15 {
                break;
            }
        }
        nodes[n - 1 - i] = x;
        weights[n - 1 - i] = 2.0 / ((1.0 - x * x) * dp * dp);
    }
    (nodes, weights)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integrates_polynomials_exactly() {
        for n in [1usize, 2, 5, 32, 128] {
            let (x, w) = gauss_legendre(n);
            assert!((w.iter().sum::<f64>() - 2.0).abs() < 1e-12, "n {n}");
            // Exact up to degree 2n − 1.
            let deg = (2 * n - 1).min(20) as i32;
            let got: f64 = x
                .iter()
                .zip(&w)
                .map(|(x, w)| w * x.powi(deg - deg % 2))
                .sum();
            let want = 2.0 / ((deg - deg % 2) as f64 + 1.0);
            assert!((got - want).abs() < 1e-10, "n {n}: {got} vs {want}");
            assert!(x.windows(2).all(|p| p[0] < p[1]));
        }
    }
}
