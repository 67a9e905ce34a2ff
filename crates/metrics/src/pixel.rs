//! Per-pixel error measures and their image means: MSE, RMSE, relMSE, SMAPE, PSNR of the
//! tone-mapped images, and the bias checks on block means.
//!
//! With x the test and r the reference value of one channel of one pixel, and means taken over
//! all pixels and the three channels:
//! - MSE = mean (x − r)², RMSE = √MSE;
//! - relMSE = mean (x − r)² / (r² + 0.01) (Rousselle et al. 2011's relative MSE, ε = 0.01);
//! - SMAPE = mean 2|x − r| / (|x| + |r| + 0.01), in [0, 2) (symmetric mean absolute percentage
//!   error; ε = 0.01 keeps black pixels finite);
//! - PSNR = 10·log₁₀(1 / MSE(T(x), T(r))) dB with the display tone map
//!   T(v) = clamp(sRGB(v), 0, 1) at exposure 0 (sRGB encoding of the linear value, then clamped
//!   to [0, 1]; peak 1); +∞ when the tone-mapped images are equal;
//! - block bias: the image is cut into 8×8-pixel blocks (partial blocks at the right and bottom
//!   edges included); for each block the relative difference of its means over pixels and
//!   channels, (m_x − m_r) / (|m_r| + 0.01); reported is the one of largest magnitude (signed)
//!   and its block's top-left pixel;
//! - mean bias: (μ_x − μ_r) / max(|μ_r|, 1e−10) with μ the mean over all pixels and channels.

use crate::color::srgb_encode;
use render::film::Image;
use serde::Serialize;

/// ε of relMSE's denominator r² + ε.
pub const RELMSE_EPSILON: f64 = 0.01;
/// ε of SMAPE's denominator |x| + |r| + ε.
pub const SMAPE_EPSILON: f64 = 0.01;
/// ε of the per-pixel relative error |x − r| / (|r| + ε) behind [`PixelMeans::rel_error_p999`].
pub const REL_ERROR_EPSILON: f64 = 0.01;
/// ε of the block-bias denominator |m_r| + ε.
pub const BLOCK_BIAS_EPSILON: f64 = 0.01;

/// A per-pixel error measure (averaged over the three channels) that an error map can show.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum PixelMetric {
    /// LDR- or HDR-FLIP (computed by [`crate::flip`], not per pixel independently).
    Flip,
    /// Squared error (x − r)².
    Se,
    /// Absolute error |x − r|.
    Abs,
    /// Relative squared error (x − r)² / (r² + 0.01).
    RelMse,
    /// 2|x − r| / (|x| + |r| + 0.01).
    Smape,
}

impl PixelMetric {
    /// Parses `flip`, `se` (or `mse`), `abs`, `relmse`, `smape`.
    pub fn parse(s: &str) -> Option<Self> {
        match s.to_ascii_lowercase().replace('-', "_").as_str() {
            "flip" => Some(Self::Flip),
            "se" | "mse" => Some(Self::Se),
            "abs" | "mae" => Some(Self::Abs),
            "relmse" => Some(Self::RelMse),
            "smape" => Some(Self::Smape),
            _ => None,
        }
    }

    /// Short display name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Flip => "FLIP",
            Self::Se => "squared error",
            Self::Abs => "absolute error",
            Self::RelMse => "relMSE",
            Self::Smape => "SMAPE",
        }
    }

    /// The channel-mean error of one pixel; `None` for FLIP, which needs neighbourhoods.
    pub fn eval(self, x: [f32; 3], r: [f32; 3]) -> Option<f32> {
        let f = |x: f64, r: f64| -> f64 {
            match self {
                Self::Se => (x - r).powi(2),
                Self::Abs => (x - r).abs(),
                Self::RelMse => (x - r).powi(2) / (r * r + RELMSE_EPSILON),
                Self::Smape => 2.0 * (x - r).abs() / (x.abs() + r.abs() + SMAPE_EPSILON),
                Self::Flip => 0.0,
            }
        };
        if self == Self::Flip {
            return None;
        }
        let s: f64 = (0..3).map(|c| f(x[c] as f64, r[c] as f64)).sum();
        Some((s / 3.0) as f32)
    }
}

/// The display tone map of PSNR: sRGB encoding, clamped to [0, 1].
pub fn display_tone_map(v: f32) -> f32 {
    srgb_encode(v.max(0.0)).clamp(0.0, 1.0)
}

/// Means of the per-value measures over all pixels and channels.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct PixelMeans {
    /// Mean squared error.
    pub mse: f64,
    /// Root of the mean squared error.
    pub rmse: f64,
    /// Relative MSE with ε = 0.01.
    pub relmse: f64,
    /// SMAPE with ε = 0.01.
    pub smape: f64,
    /// PSNR (dB) of the display-tone-mapped images; +∞ (JSON null) when they are equal.
    pub psnr: f64,
    /// The 99.9th percentile over pixels of the relative error |x − r| / (|r| + 0.01), averaged
    /// over the three channels: how bad the worst 0.1% of pixels are (splotches, fireflies).
    pub rel_error_p999: f64,
}

/// Computes [`PixelMeans`] of two images of equal size (checked by the caller).
pub fn pixel_means(test: &Image, reference: &Image) -> PixelMeans {
    let n = (3 * test.pixels.len().max(1)) as f64;
    let (mut se, mut rel, mut sm, mut tm) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let mut pixel_rel = Vec::with_capacity(test.pixels.len());
    for (x, r) in test.pixels.iter().zip(&reference.pixels) {
        let e: f64 = x
            .to_array()
            .into_iter()
            .zip(r.to_array())
            .map(|(x, r)| (x as f64 - r as f64).abs() / ((r as f64).abs() + REL_ERROR_EPSILON))
            .sum::<f64>()
            / 3.0;
        pixel_rel.push(if e.is_nan() { f64::INFINITY } else { e });
        for (x, r) in x.to_array().into_iter().zip(r.to_array()) {
            let (xd, rd) = (x as f64, r as f64);
            let d2 = (xd - rd).powi(2);
            se += d2;
            rel += d2 / (rd * rd + RELMSE_EPSILON);
            sm += 2.0 * (xd - rd).abs() / (xd.abs() + rd.abs() + SMAPE_EPSILON);
            tm += ((display_tone_map(x) - display_tone_map(r)) as f64).powi(2);
        }
    }
    let mse = se / n;
    let tm_mse = tm / n;
    let rel_error_p999 = if pixel_rel.is_empty() {
        0.0
    } else {
        // Nearest rank: the smallest value with at least 99.9% of the pixels at or below it.
        let k = ((0.999 * pixel_rel.len() as f64).ceil() as usize).clamp(1, pixel_rel.len()) - 1;
        *pixel_rel.select_nth_unstable_by(k, f64::total_cmp).1
    };
    PixelMeans {
        rel_error_p999,
        mse,
        rmse: mse.sqrt(),
        relmse: rel / n,
        smape: sm / n,
        psnr: if tm_mse > 0.0 {
            -10.0 * tm_mse.log10()
        } else {
            f64::INFINITY
        },
    }
}

/// The bias checks on block means and on the image mean.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Bias {
    /// Block edge in pixels (8).
    pub block: u32,
    /// Signed relative difference (m_x − m_r)/(|m_r| + 0.01) of the block where it is largest in
    /// magnitude.
    pub block_max: f64,
    /// Top-left pixel (x, y) of that block.
    pub block_at: (u32, u32),
    /// (μ_x − μ_r) / max(|μ_r|, 1e−10) of the image means.
    pub mean: f64,
}

/// Computes [`Bias`] with square blocks of `block` pixels (≥ 1).
pub fn bias(test: &Image, reference: &Image, block: u32) -> Bias {
    let block = block.max(1);
    let (w, h) = (test.width, test.height);
    let mut best = Bias {
        block,
        ..Default::default()
    };
    let (mut sum_t, mut sum_r) = (0.0f64, 0.0f64);
    for by in (0..h).step_by(block as usize) {
        for bx in (0..w).step_by(block as usize) {
            let (mut st, mut sr, mut n) = (0.0f64, 0.0f64, 0usize);
            for y in by..(by + block).min(h) {
                for x in bx..(bx + block).min(w) {
                    let i = (y * w + x) as usize;
                    st += test.pixels[i]
                        .to_array()
                        .iter()
                        .map(|v| *v as f64)
                        .sum::<f64>();
                    sr += reference.pixels[i]
                        .to_array()
                        .iter()
                        .map(|v| *v as f64)
                        .sum::<f64>();
                    n += 3;
                }
            }
            sum_t += st;
            sum_r += sr;
            let (mt, mr) = (st / n as f64, sr / n as f64);
            let d = (mt - mr) / (mr.abs() + BLOCK_BIAS_EPSILON);
            if d.abs() > best.block_max.abs() {
                best.block_max = d;
                best.block_at = (bx, by);
            }
        }
    }
    let n = (3 * test.pixels.len().max(1)) as f64;
    let (mt, mr) = (sum_t / n, sum_r / n);
    best.mean = (mt - mr) / mr.abs().max(1e-10);
    best
}
