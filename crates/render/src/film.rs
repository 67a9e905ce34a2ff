//! The film: size, reconstruction filter, and the accumulated image.
//!
//! Pixel values are filtered with Mitsuba's reconstruction filters (box, tent, gaussian, with
//! Mitsuba's default radii). Instead of splatting each sample into several pixels and dividing by
//! the summed weights, as Mitsuba does, every sample's film position is drawn from the filter
//! itself around the pixel centre (filter importance sampling, as pbrt-v4 does), so each sample
//! has weight 1. Both estimate the same filtered value `∫ w(x) L(x) dx / ∫ w` (over the part of
//! the footprint inside the film), and each pixel is computed independently, which keeps renders
//! deterministic under any thread count.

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

    /// Half-width of the filter's support in pixels.
    pub fn radius(&self) -> f32 {
        match *self {
            ReconstructionFilter::Box { radius }
            | ReconstructionFilter::Tent { radius }
            | ReconstructionFilter::Gaussian { radius, .. } => radius,
        }
    }

    /// Cumulative distribution of the normalised 1D filter at offset `x`.
    pub fn cdf_1d(&self, x: f64) -> f64 {
        let r = self.radius() as f64;
        if x <= -r {
            return 0.0;
        }
        if x >= r {
            return 1.0;
        }
        match *self {
            ReconstructionFilter::Box { .. } => (x + r) / (2.0 * r),
            ReconstructionFilter::Tent { .. } => {
                let t = x / r;
                if t < 0.0 {
                    0.5 * (1.0 + t) * (1.0 + t)
                } else {
                    1.0 - 0.5 * (1.0 - t) * (1.0 - t)
                }
            }
            ReconstructionFilter::Gaussian { stddev, .. } => {
                // ∫ exp(−x²/2σ²) − exp(−r²/2σ²) from −r to x, normalised.
                let s = stddev as f64;
                let k = s * (std::f64::consts::PI / 2.0).sqrt();
                let bias = (-r * r / (2.0 * s * s)).exp();
                let z = |x: f64| erf(x / (s * std::f64::consts::SQRT_2));
                let integral = |x: f64| k * (z(x) + z(r)) - bias * (x + r);
                integral(x) / integral(r)
            }
        }
    }

    /// Inverse of [`cdf_1d`](Self::cdf_1d): the offset whose CDF is `u` (closed form for box and
    /// tent, bisection for the Gaussian).
    pub fn quantile_1d(&self, u: f64) -> f64 {
        let r = self.radius() as f64;
        let u = u.clamp(0.0, 1.0);
        match *self {
            ReconstructionFilter::Box { .. } => r * (2.0 * u - 1.0),
            ReconstructionFilter::Tent { .. } => {
                if u < 0.5 {
                    r * ((2.0 * u).sqrt() - 1.0)
                } else {
                    r * (1.0 - (2.0 - 2.0 * u).sqrt())
                }
            }
            ReconstructionFilter::Gaussian { .. } => {
                let (mut lo, mut hi) = (-r, r);
                for _ in 0..40 {
                    let mid = 0.5 * (lo + hi);
                    if self.cdf_1d(mid) < u {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                0.5 * (lo + hi)
            }
        }
    }

    /// A film position around the centre of pixel (`px`, `py`) drawn from the filter restricted
    /// to the film [0, width) × [0, height), by inversion of each axis' CDF from the uniform
    /// pair `u` (so stratified `u` give stratified positions). Mitsuba only takes samples inside
    /// the film and normalises each pixel by the filter weight that reached it, so border pixels
    /// average over the part of their footprint inside the image; the truncated filter
    /// reproduces that.
    pub fn sample_film_position(&self, px: u32, py: u32, width: u32, height: u32, u: Vec2) -> Vec2 {
        let axis = |centre: f64, extent: f64, u: f32| -> f32 {
            let lo = self.cdf_1d(-centre);
            let hi = self.cdf_1d(extent - centre);
            let p = centre + self.quantile_1d(lo + (hi - lo) * u as f64);
            // Stay strictly inside the film.
            (p.clamp(0.0, extent) as f32).min((extent as f32).next_down())
        };
        Vec2::new(
            axis(px as f64 + 0.5, width as f64, u.x),
            axis(py as f64 + 0.5, height as f64, u.y),
        )
    }
}

impl ReconstructionFilter {
    /// ∫ [`eval_1d`](Self::eval_1d) over the support (closed forms).
    fn integral_1d(&self) -> f64 {
        match *self {
            ReconstructionFilter::Box { radius } => 2.0 * radius as f64,
            ReconstructionFilter::Tent { radius } => radius as f64,
            ReconstructionFilter::Gaussian { stddev, radius } => {
                let (s, r) = (stddev as f64, radius as f64);
                let k = s * (2.0 * std::f64::consts::PI).sqrt();
                k * erf(r / (s * std::f64::consts::SQRT_2))
                    - 2.0 * r * (-r * r / (2.0 * s * s)).exp()
            }
        }
    }

    /// The density (per pixel²) with which [`sample_film_position`](Self::sample_film_position)
    /// draws film position `pos` for pixel (`px`, `py`): the filter around the pixel centre,
    /// normalised over the part of its footprint inside the film. Light paths that reach the
    /// camera splat with it, so that their estimate of a pixel is the camera samples' one.
    pub fn film_density(&self, px: u32, py: u32, width: u32, height: u32, pos: Vec2) -> f32 {
        let x = self.eval_1d(pos.x - (px as f32 + 0.5)) as f64 * self.axis_scale(px, width);
        let y = self.eval_1d(pos.y - (py as f32 + 0.5)) as f64 * self.axis_scale(py, height);
        (x * y) as f32
    }

    /// 1 / ∫ of the 1D filter around pixel `index` over the film [0, `extent`): what turns
    /// [`eval_1d`](Self::eval_1d) into the density of one axis of
    /// [`film_density`](Self::film_density).
    pub fn axis_scale(&self, index: u32, extent: u32) -> f64 {
        let centre = index as f64 + 0.5;
        let inside = self.cdf_1d(extent as f64 - centre) - self.cdf_1d(-centre);
        if inside > 0.0 {
            1.0 / (self.integral_1d() * inside)
        } else {
            0.0
        }
    }
}

/// The error function, by Abramowitz & Stegun 7.1.26 (absolute error below 1.5·10⁻⁷), enough
/// for filter sampling where it is inverted numerically against itself.
fn erf(x: f64) -> f64 {
    let t = 1.0 / (1.0 + 0.3275911 * x.abs());
    let poly = t
        * (0.254829592
            + t * (-0.284496736 + t * (1.421413741 + t * (-1.453152027 + t * 1.061405429))));
    let y = 1.0 - poly * (-x * x).exp();
    if x >= 0.0 { y } else { -y }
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

    /// Histogram of filter samples (inverted from uniform numbers) against the normalised filter
    /// weight by quadrature, for each filter.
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
            let r = f.radius();
            let bins = 40usize;
            let n = 400_000usize;
            let mut hist = vec![0usize; bins];
            let mut rng = Pcg32::new(11, 5);
            for _ in 0..n {
                let x = f.quantile_1d(rng.next_f32() as f64) as f32;
                assert!(x.abs() <= r);
                let b = (((x + r) / (2.0 * r)) * bins as f32) as usize;
                hist[b.min(bins - 1)] += 1;
            }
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

    /// The density of film positions integrates to one over the film for every pixel, borders
    /// included (midpoint quadrature), for each filter.
    #[test]
    fn film_density_is_normalised_over_the_film() {
        let filters = [
            ReconstructionFilter::Box { radius: 0.5 },
            ReconstructionFilter::Tent { radius: 1.0 },
            ReconstructionFilter::Gaussian {
                stddev: 0.5,
                radius: 2.0,
            },
        ];
        let (w, h) = (5u32, 4u32);
        let steps = 400;
        for f in filters {
            for (px, py) in [(0, 0), (2, 1), (4, 3)] {
                let mut total = 0.0f64;
                for i in 0..steps * w {
                    for k in 0..steps * h {
                        let pos = Vec2::new(
                            (i as f32 + 0.5) / steps as f32,
                            (k as f32 + 0.5) / steps as f32,
                        );
                        total += f.film_density(px, py, w, h, pos) as f64;
                    }
                }
                total /= (steps * steps) as f64;
                assert!((total - 1.0).abs() < 2e-3, "{f:?} ({px}, {py}): {total}");
            }
        }
    }

    #[test]
    fn quantile_inverts_cdf_and_film_positions_stay_inside() {
        let f = ReconstructionFilter::Gaussian {
            stddev: 0.5,
            radius: 2.0,
        };
        for k in 1..100 {
            let u = k as f64 / 100.0;
            assert!((f.cdf_1d(f.quantile_1d(u)) - u).abs() < 1e-6);
        }
        for k in 0..1000 {
            let u = Vec2::new((k as f32 * 0.618).fract(), (k as f32 * 0.371).fract());
            let p = f.sample_film_position(0, 4, 5, 5, u);
            assert!((0.0..5.0).contains(&p.x) && (0.0..5.0).contains(&p.y) && p.x < 2.5);
        }
    }
}
