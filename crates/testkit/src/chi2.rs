//! Pearson χ² goodness-of-fit test of a direction sampler against its solid-angle density, in
//! the style of the pbrt-v3 and Mitsuba test suites.
//!
//! Procedure ([`Chi2Test::run`]):
//! 1. Draw `sample_count` samples (`sample(u_lobe, [u1, u2])` with uniforms from the caller's
//!    generator, so seeds stay with the caller) and histogram the returned directions on a
//!    `theta_bins` × `phi_bins` grid over the whole sphere (θ from +z). Samples that return
//!    `None` are counted as absorbed.
//! 2. Integrate the density over every cell ([`crate::quadrature`], adaptive Gauss–Legendre with
//!    the sin θ Jacobian); expected count = `sample_count` × cell integral.
//! 3. Check that ∫ pdf ≤ 1 + ε and that the fraction of samples returned matches ∫ pdf (the pdf
//!    must describe the absorbed mass too), that every sample is a unit vector, and that no sample
//!    falls into a cell where the density integrates to exactly zero.
//! 4. Pool cells with expected count < 5 into one cell (folded into the smallest remaining cell if
//!    the pool itself stays below 5), compute Pearson's statistic with (cells − 1) degrees of
//!    freedom and its p-value from the χ² distribution (statrs), and reject when p is below the
//!    Šidák-corrected significance 1 − (1 − `significance`)^(1/`test_count`).
//!
//! On failure the observed and expected histograms are written as text matrices (one θ row per
//! line) into `std::env::temp_dir()` and their paths are part of the error message.

use crate::quadrature::{angles, integrate_sphere_grid};
use crate::stats::sidak;
use statrs::distribution::{ChiSquared, ContinuousCDF};
use std::f64::consts::PI;
use std::fmt::Write as _;

/// Configuration of one χ² test.
#[derive(Clone, Debug)]
pub struct Chi2Test {
    /// Name used in messages and failure file names.
    pub name: String,
    /// Number of θ bins over [0, π].
    pub theta_bins: usize,
    /// Number of φ bins over [0, 2π).
    pub phi_bins: usize,
    /// Number of samples drawn.
    pub sample_count: usize,
    /// Family-wise significance of the suite (before the Šidák correction).
    pub significance: f64,
    /// Number of tests in the suite (for the Šidák correction).
    pub test_count: usize,
    /// Absolute tolerance of the quadrature of the density per cell (probability units). The
    /// default 10⁻⁹ is 10⁻³ expected samples per cell at 10⁶ samples, far below the Poisson noise.
    pub quadrature_tolerance: f64,
    /// Allowed excess of ∫ pdf over 1 (quadrature error).
    pub integral_epsilon: f64,
}

/// Summary of a test that passed.
#[derive(Clone, Debug)]
pub struct Chi2Report {
    /// Pearson's statistic.
    pub chi2: f64,
    /// Degrees of freedom (pooled cells − 1).
    pub dof: usize,
    /// Probability of a statistic at least this large under the null hypothesis.
    pub p_value: f64,
    /// The Šidák-corrected rejection threshold on `p_value`.
    pub threshold: f64,
    /// ∫ pdf over the sphere (by quadrature).
    pub pdf_integral: f64,
    /// Fraction of the draws that returned a direction.
    pub returned_fraction: f64,
}

impl Chi2Test {
    /// A test with the suite defaults: 100 × 200 cells, 10⁶ samples, significance 0.01 corrected
    /// over `test_count` tests.
    pub fn new(name: impl Into<String>, test_count: usize) -> Self {
        Self {
            name: name.into(),
            theta_bins: 100,
            phi_bins: 200,
            sample_count: 1_000_000,
            significance: 0.01,
            test_count,
            quadrature_tolerance: 1e-9,
            integral_epsilon: 1e-3,
        }
    }

    /// Runs the test (see the module documentation); `Err` carries a message naming the files
    /// with the observed and expected histograms.
    pub fn run(
        &self,
        mut uniform: impl FnMut() -> f64,
        mut sample: impl FnMut(f64, [f64; 2]) -> Option<[f64; 3]>,
        pdf: impl Fn([f64; 3]) -> f64,
    ) -> Result<Chi2Report, String> {
        let (nt, np) = (self.theta_bins, self.phi_bins);
        let n = self.sample_count;
        let mut observed = vec![0.0f64; nt * np];
        let mut returned = 0usize;
        for _ in 0..n {
            let u_lobe = uniform();
            let u = [uniform(), uniform()];
            let Some(w) = sample(u_lobe, u) else { continue };
            let len = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
            if !(len - 1.0).abs().le(&1e-3) {
                return Err(format!(
                    "{}: sampler returned a non-unit direction {w:?}",
                    self.name
                ));
            }
            returned += 1;
            let (theta, phi) = angles(w);
            let i = ((theta / PI * nt as f64) as usize).min(nt - 1);
            let j = ((phi / (2.0 * PI) * np as f64) as usize).min(np - 1);
            observed[i * np + j] += 1.0;
        }

        let cell_prob = integrate_sphere_grid(
            |w| {
                let p = pdf(w);
                if p.is_finite() { p } else { f64::NAN }
            },
            nt,
            np,
            self.quadrature_tolerance,
        );
        if cell_prob.iter().any(|p| !p.is_finite() || *p < 0.0) {
            return Err(format!(
                "{}: the pdf is negative or not finite somewhere",
                self.name
            ));
        }
        let expected: Vec<f64> = cell_prob.iter().map(|p| p * n as f64).collect();
        let integral: f64 = cell_prob.iter().sum();
        let returned_fraction = returned as f64 / n as f64;

        let fail = |why: String| -> String {
            let (o, e) = self.write_histograms(&observed, &expected);
            format!(
                "{}: {why}\n  observed histogram: {o}\n  expected histogram: {e}",
                self.name
            )
        };

        if integral > 1.0 + self.integral_epsilon {
            return Err(fail(format!("∫ pdf dω = {integral} > 1")));
        }
        // Binomial error of the returned fraction (5σ) plus the quadrature error.
        let p = integral.clamp(0.0, 1.0);
        let tol = 5.0 * (p * (1.0 - p) / n as f64).sqrt() + self.integral_epsilon;
        if (returned_fraction - integral).abs() > tol {
            return Err(fail(format!(
                "fraction of samples returned {returned_fraction} differs from ∫ pdf dω = {integral}"
            )));
        }
        if let Some(c) = (0..nt * np).find(|&c| expected[c] == 0.0 && observed[c] > 0.0) {
            return Err(fail(format!(
                "{} samples in cell (θ bin {}, φ bin {}) where the pdf is zero",
                observed[c],
                c / np,
                c % np
            )));
        }

        // Pool low-expectation cells.
        let mut order: Vec<usize> = (0..nt * np).collect();
        order.sort_by(|&a, &b| expected[a].total_cmp(&expected[b]));
        let (mut pool_o, mut pool_e) = (0.0, 0.0);
        let mut cells: Vec<(f64, f64)> = Vec::new();
        for &c in &order {
            if expected[c] < 5.0 {
                pool_o += observed[c];
                pool_e += expected[c];
            } else {
                cells.push((observed[c], expected[c]));
            }
        }
        if pool_e >= 5.0 {
            cells.push((pool_o, pool_e));
        } else if let Some(first) = cells.first_mut() {
            first.0 += pool_o;
            first.1 += pool_e;
        }
        if cells.len() < 2 {
            return Err(fail(
                "fewer than two cells with enough expected samples".into(),
            ));
        }
        let chi2: f64 = cells.iter().map(|&(o, e)| (o - e) * (o - e) / e).sum();
        let dof = cells.len() - 1;
        let dist = ChiSquared::new(dof as f64).map_err(|e| format!("{}: {e}", self.name))?;
        let p_value = dist.sf(chi2);
        let threshold = sidak(self.significance, self.test_count);
        if !(p_value >= threshold) {
            return Err(fail(format!(
                "χ² = {chi2:.1} with {dof} dof, p = {p_value:.3e} < {threshold:.3e} \
                 ({} samples, significance {} Šidák-corrected over {} tests)",
                n, self.significance, self.test_count
            )));
        }
        Ok(Chi2Report {
            chi2,
            dof,
            p_value,
            threshold,
            pdf_integral: integral,
            returned_fraction,
        })
    }

    /// [`Chi2Test::run`], panicking with its message on failure.
    pub fn assert(
        &self,
        uniform: impl FnMut() -> f64,
        sample: impl FnMut(f64, [f64; 2]) -> Option<[f64; 3]>,
        pdf: impl Fn([f64; 3]) -> f64,
    ) -> Chi2Report {
        self.run(uniform, sample, pdf)
            .unwrap_or_else(|e| panic!("{e}"))
    }

    fn write_histograms(&self, observed: &[f64], expected: &[f64]) -> (String, String) {
        let safe: String = self
            .name
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                    c
                } else {
                    '_'
                }
            })
            .collect();
        let dir = std::env::temp_dir();
        let write = |suffix: &str, data: &[f64]| -> String {
            let path = dir.join(format!("chi2_{safe}_{suffix}.txt"));
            let mut s = String::new();
            let _ = writeln!(
                s,
                "# {} histogram, {} θ rows (from +z) × {} φ columns",
                suffix, self.theta_bins, self.phi_bins
            );
            for row in data.chunks(self.phi_bins) {
                let line: Vec<String> = row.iter().map(|v| format!("{v:.3}")).collect();
                let _ = writeln!(s, "{}", line.join(" "));
            }
            match std::fs::write(&path, s) {
                Ok(()) => path.display().to_string(),
                Err(e) => format!("(could not write {}: {e})", path.display()),
            }
        };
        (write("observed", observed), write("expected", expected))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// SplitMix64, enough for the self-tests (render's Pcg32 is not reachable from here).
    struct SplitMix(u64);
    impl SplitMix {
        fn next(&mut self) -> f64 {
            self.0 = self.0.wrapping_add(0x9e3779b97f4a7c15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58476d1ce4e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d049bb133111eb);
            ((z ^ (z >> 31)) >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
        }
    }

    fn cosine_sample(_: f64, u: [f64; 2]) -> Option<[f64; 3]> {
        let r = u[0].sqrt();
        let phi = 2.0 * PI * u[1];
        Some([r * phi.cos(), r * phi.sin(), (1.0 - u[0]).max(0.0).sqrt()])
    }

    fn cosine_pdf(w: [f64; 3]) -> f64 {
        w[2].max(0.0) / PI
    }

    fn small(name: &str) -> Chi2Test {
        let mut t = Chi2Test::new(name, 4);
        t.sample_count = 200_000;
        t.theta_bins = 50;
        t.phi_bins = 100;
        t
    }

    #[test]
    fn accepts_a_correct_cosine_sampler() {
        let mut rng = SplitMix(1);
        let r = small("self_cosine")
            .run(|| rng.next(), cosine_sample, cosine_pdf)
            .unwrap();
        assert!((r.pdf_integral - 1.0).abs() < 1e-6);
    }

    #[test]
    fn rejects_cosine_samples_judged_by_a_uniform_hemisphere_pdf() {
        let mut rng = SplitMix(2);
        let err = small("self_wrong_pdf")
            .run(
                || rng.next(),
                cosine_sample,
                |w| if w[2] > 0.0 { 1.0 / (2.0 * PI) } else { 0.0 },
            )
            .unwrap_err();
        assert!(
            err.contains("χ²") && err.contains("observed histogram"),
            "{err}"
        );
    }

    #[test]
    fn rejects_a_subtly_wrong_exponent() {
        // Samples ∝ cos^1.1 judged against cos: a 10 % change in the lobe shape.
        let mut rng = SplitMix(3);
        let err = small("self_subtle")
            .run(
                || rng.next(),
                |_, u| {
                    let z = u[0].powf(1.0 / 2.1);
                    let r = (1.0 - z * z).max(0.0).sqrt();
                    let phi = 2.0 * PI * u[1];
                    Some([r * phi.cos(), r * phi.sin(), z])
                },
                cosine_pdf,
            )
            .unwrap_err();
        assert!(err.contains("χ²"), "{err}");
    }

    #[test]
    fn rejects_absorption_the_pdf_does_not_account_for() {
        let mut rng = SplitMix(4);
        let err = small("self_absorbed")
            .run(
                || rng.next(),
                |l, u| if l < 0.1 { None } else { cosine_sample(l, u) },
                cosine_pdf,
            )
            .unwrap_err();
        assert!(err.contains("fraction of samples returned"), "{err}");
    }

    #[test]
    fn rejects_samples_where_the_pdf_is_zero() {
        let mut rng = SplitMix(5);
        let err = small("self_support")
            .run(
                || rng.next(),
                |l, u| {
                    let w = cosine_sample(l, u)?;
                    // A few samples mirrored below the horizon.
                    if l < 1e-3 {
                        Some([w[0], w[1], -w[2]])
                    } else {
                        Some(w)
                    }
                },
                cosine_pdf,
            )
            .unwrap_err();
        assert!(
            err.contains("pdf is zero") || err.contains("fraction"),
            "{err}"
        );
    }
}
