//! The film: size, reconstruction filter, and the accumulated image.
//!
//! Pixel values are filtered with Mitsuba's reconstruction filters (box, tent, gaussian, with
//! Mitsuba's default radii). Instead of splatting each sample into several pixels and dividing by
//! the summed weights, as Mitsuba does, every sample's film position is drawn from the filter
//! itself around the pixel centre (filter importance sampling, as pbrt-v4 does), so each sample
//! has weight 1. Both estimate the same filtered value `∫ w(x) L(x) dx / ∫ w`, and each pixel is
//! computed independently, which keeps renders deterministic under any thread count.

use crate::math::{Rgb, Vec2};

/// A separable reconstruction filter; radii in pixels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ReconstructionFilter {
    /// Uniform over [−radius, radius]² (Mitsuba default radius 0.5).
    Box { radius: f32 },
    /// 1 − |x|/radius per axis (Mitsuba default radius 1).
    Tent { radius: f32 },
    /// exp(−x²/2σ²) − exp(−r²/2σ²) per axis, clipped at r (Mitsuba: σ = 0.5, r = 4σ).
    Gaussian { stddev: f32, radius: f32 },
}

impl Default for ReconstructionFilter {
    /// Mitsuba 3's default film filter is the Gaussian.
    fn default() -> Self {
        ReconstructionFilter::Gaussian {
            stddev: 0.5,
            radius: 2.0,
        }
    }
}

impl ReconstructionFilter {
    /// Unnormalised 1D weight at offset `x` (pixels).
    pub fn eval_1d(&self, x: f32) -> f32 {
        match *self {
            ReconstructionFilter::Box { radius } => {
                if x.abs() <= radius {
                    1.0
                } else {
                    0.0
                }
            }
            ReconstructionFilter::Tent { radius } => (1.0 - x.abs() / radius).max(0.0),
            ReconstructionFilter::Gaussian { stddev, radius } => {
                let a = -1.0 / (2.0 * stddev * stddev);
                if x.abs() > radius {
                    0.0
                } else {
                    ((a * x * x).exp() - (a * radius * radius).exp()).max(0.0)
                }
            }
        }
    }

    /// Draws a 1D offset distributed as the filter. `next` supplies uniform numbers; the
    /// Gaussian uses a few by rejection (bounded; the acceptance rate is above 99%).
    pub fn sample_1d(&self, mut next: impl FnMut() -> f32) -> f32 {
        match *self {
            ReconstructionFilter::Box { radius } => radius * (2.0 * next() - 1.0),
            ReconstructionFilter::Tent { radius } => {
                crate::sampling::warp::interval_to_tent(next(), radius)
            }
            ReconstructionFilter::Gaussian { stddev, radius } => {
                // Proposal: normal truncated to [−r, r] (Box–Muller, rejecting outside);
                // accept with (g(x) − g(r)) / g(x) to obtain the shifted, clipped Gaussian.
                let a = -1.0 / (2.0 * stddev * stddev);
                let bias = (a * radius * radius).exp();
                for _ in 0..64 {
                    let u1 = 1.0 - next();
                    let u2 = next();
                    let x =
                        stddev * (-2.0 * u1.ln()).sqrt() * (2.0 * std::f32::consts::PI * u2).cos();
                    if x.abs() > radius {
                        continue;
                    }
                    let g = (a * x * x).exp();
                    if next() * g <= g - bias {
                        return x;
                    }
                }
                0.0
            }
        }
    }

    /// A 2D offset (pixels) drawn from the separable filter.
    pub fn sample(&self, mut next: impl FnMut() -> f32) -> Vec2 {
        let x = self.sample_1d(&mut next);
        let y = self.sample_1d(&mut next);
        Vec2::new(x, y)
    }
}

/// Film size and filter as described by the scene.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FilmDesc {
    pub width: u32,
    pub height: u32,
    pub filter: ReconstructionFilter,
}

impl Default for FilmDesc {
    fn default() -> Self {
        // Mitsuba's hdrfilm defaults.
        Self {
            width: 768,
            height: 576,
            filter: ReconstructionFilter::default(),
        }
    }
}

/// A rendered image: per-pixel mean and the variance of that mean, row-major from the top-left.
#[derive(Clone, Debug)]
pub struct Image {
    pub width: u32,
    pub height: u32,
    pub pixels: Vec<Rgb>,
    /// Variance of each pixel's mean (per channel); empty when not estimated.
    pub variance: Vec<Rgb>,
}

impl Image {
    pub fn new(width: u32, height: u32) -> Self {
        Self {
            width,
            height,
            pixels: vec![Rgb::ZERO; (width * height) as usize],
            variance: Vec::new(),
        }
    }

    #[inline]
    pub fn get(&self, x: u32, y: u32) -> Rgb {
        self.pixels[(y * self.width + x) as usize]
    }

    /// Mean over all pixels and channels.
    pub fn mean(&self) -> f64 {
        let s: f64 = self.pixels.iter().map(|p| (p.x + p.y + p.z) as f64).sum();
        s / (3.0 * self.pixels.len().max(1) as f64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::Pcg32;

    /// Histogram of filter samples against the normalised filter weight, for each filter.
    #[test]
    fn filter_samples_follow_filter_weights() {
        let filters = [
            ReconstructionFilter::Box { radius: 0.5 },
            ReconstructionFilter::Tent { radius: 1.0 },
            ReconstructionFilter::Gaussian {
                stddev: 0.5,
                radius: 2.0,
            },
        ];
        for f in filters {
            let r = match f {
                ReconstructionFilter::Box { radius }
                | ReconstructionFilter::Tent { radius }
                | ReconstructionFilter::Gaussian { radius, .. } => radius,
            };
            let bins = 40usize;
            let n = 400_000usize;
            let mut hist = vec![0usize; bins];
            let mut rng = Pcg32::new(11, 5);
            for _ in 0..n {
                let x = f.sample_1d(|| rng.next_f32());
                assert!(x.abs() <= r);
                let b = (((x + r) / (2.0 * r)) * bins as f32) as usize;
                hist[b.min(bins - 1)] += 1;
            }
            // Expected bin probabilities by fine quadrature of the weight.
            let fine = 200;
            let mut expected = vec![0.0f64; bins];
            for (b, e) in expected.iter_mut().enumerate() {
                for k in 0..fine {
                    let x =
                        -r + 2.0 * r * (b as f32 + (k as f32 + 0.5) / fine as f32) / bins as f32;
                    *e += f.eval_1d(x) as f64;
                }
            }
            let total: f64 = expected.iter().sum();
            let (stat, dof) = expected
                .iter()
                .zip(&hist)
                .fold((0.0, 0), |(s, d), (e, &o)| {
                    let e = e / total * n as f64;
                    if e < 5.0 {
                        (s, d)
                    } else {
                        (s + (o as f64 - e).powi(2) / e, d + 1)
                    }
                });
            // χ² with ≤ 39 degrees of freedom: the 0.999 quantile is below 73.4.
            assert!(stat < 73.4, "{f:?}: chi2 = {stat} over {dof} bins");
        }
    }
}
