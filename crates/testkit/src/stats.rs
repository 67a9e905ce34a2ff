//! Small statistics helpers for Monte Carlo tests.

/// Sample mean and standard error of the mean of `values` (Welford's algorithm, so it is stable
/// for large counts). Returns `(0, 0)` for an empty input and a zero error for a single value.
pub fn mean_and_stderr(values: impl IntoIterator<Item = f64>) -> (f64, f64) {
    let mut n = 0u64;
    let mut mean = 0.0f64;
    let mut m2 = 0.0f64;
    for x in values {
        n += 1;
        let d = x - mean;
        mean += d / n as f64;
        m2 += d * (x - mean);
    }
    if n < 2 {
        return (mean, 0.0);
    }
    let var = m2 / (n - 1) as f64;
    (mean, (var / n as f64).sqrt())
}

/// Šidák-corrected per-test significance for a suite of `test_count` tests with family-wise
/// significance `significance`: 1 − (1 − significance)^(1/test_count).
pub fn sidak(significance: f64, test_count: usize) -> f64 {
    1.0 - (1.0 - significance).powf(1.0 / test_count.max(1) as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mean_and_error_of_known_values() {
        let (m, se) = mean_and_stderr([1.0, 2.0, 3.0, 4.0]);
        assert!((m - 2.5).abs() < 1e-12);
        // Sample variance 5/3, standard error sqrt(5/3/4).
        assert!((se - (5.0f64 / 12.0).sqrt()).abs() < 1e-12);
        assert_eq!(mean_and_stderr(std::iter::empty()), (0.0, 0.0));
    }

    #[test]
    fn sidak_correction() {
        assert!((sidak(0.01, 1) - 0.01).abs() < 1e-15);
        let a = sidak(0.01, 50);
        assert!((1.0 - (1.0 - a).powi(50) - 0.01).abs() < 1e-12);
    }
}
