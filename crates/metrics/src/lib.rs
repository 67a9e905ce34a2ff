//! Measuring the difference between a rendered image and a reference: scalar metrics, false-colour
//! error maps and self-contained HTML reports.
//!
//! - [`pixel`]: MSE, RMSE, relMSE, SMAPE, PSNR (definitions there) and the block-mean bias check;
//! - [`flip`]: LDR-FLIP (Andersson et al. 2020, "FLIP: A Difference Evaluator for Alternating
//!   Images"); [`hdrflip`]: HDR-FLIP (Andersson et al. 2021, "Visualizing Errors in Rendered High
//!   Dynamic Range Images"), an exposure sweep over LDR-FLIP; both checked against NVIDIA's
//!   `flip-evaluator` (see `tests/data/README.md`);
//! - [`colormap`], [`glyphs`], [`errormap`]: false-colour maps with a labelled colour bar, as PNG;
//! - [`report`]: one HTML file with the images, exposure control, synchronised zoom and pan,
//!   flipping, error maps, worst-region crops, a metrics table and error-versus-time plots.
//!
//! [`compare`] validates a pair (same size, finite values) and computes every metric at once.

#![deny(missing_docs)]

pub mod block_test;
pub mod color;
pub mod colormap;
pub mod encode;
pub mod errormap;
pub mod flip;
pub mod glyphs;
pub mod hdrflip;
pub mod pixel;
pub mod report;

use crate::color::Col;
use crate::hdrflip::{Exposures, ToneMapper};
use crate::pixel::{Bias, PixelMeans, PixelMetric};
use render::film::Image;
use serde::Serialize;

/// Errors of the metrics: invalid inputs and failed writes.
#[derive(Debug, thiserror::Error)]
pub enum MetricsError {
    /// The two images differ in size.
    #[error("image sizes differ: test is {test_w}×{test_h}, reference is {ref_w}×{ref_h}")]
    SizeMismatch {
        /// Test width.
        test_w: u32,
        /// Test height.
        test_h: u32,
        /// Reference width.
        ref_w: u32,
        /// Reference height.
        ref_h: u32,
    },
    /// An image has NaN or infinite values.
    #[error(
        "{which} image has {count} non-finite (NaN or Inf) pixel values, the first at pixel ({x}, {y})"
    )]
    NonFinite {
        /// "test" or "reference" (or a label).
        which: String,
        /// Number of non-finite channel values.
        count: usize,
        /// Column of the first.
        x: u32,
        /// Row of the first.
        y: u32,
    },
    /// An image has no pixels, or its pixel buffer does not match its size.
    #[error("{which} image is empty or malformed ({width}×{height}, {len} pixels stored)")]
    Malformed {
        /// "test" or "reference" (or a label).
        which: String,
        /// Declared width.
        width: u32,
        /// Declared height.
        height: u32,
        /// Stored pixels.
        len: usize,
    },
    /// Writing an output failed.
    #[error("{path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// What went wrong.
        message: String,
    },
}

/// Which FLIP applies: LDR-FLIP for display-referred (8-bit sRGB) inputs, HDR-FLIP for linear
/// radiance (EXR).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum FlipMode {
    /// LDR-FLIP on the sRGB encoding of the values clamped to [0, 1].
    Ldr,
    /// HDR-FLIP with the exposure sweep from the reference.
    Hdr,
}

/// Options of [`compare`].
#[derive(Clone, Copy, Debug)]
pub struct CompareOptions {
    /// LDR- or HDR-FLIP.
    pub flip_mode: FlipMode,
    /// Pixels per degree of visual angle (default ≈ 67.02, see [`flip::default_pixels_per_degree`]).
    pub pixels_per_degree: f32,
    /// HDR-FLIP tone mapper (default ACES).
    pub tone_mapper: ToneMapper,
    /// Block edge of the bias check (default 8).
    pub bias_block: u32,
}

impl Default for CompareOptions {
    fn default() -> Self {
        Self {
            flip_mode: FlipMode::Hdr,
            pixels_per_degree: flip::default_pixels_per_degree(),
            tone_mapper: ToneMapper::Aces,
            bias_block: 8,
        }
    }
}

/// Every metric of one test image against the reference.
#[derive(Clone, Debug, Serialize)]
pub struct Metrics {
    /// Image width.
    pub width: u32,
    /// Image height.
    pub height: u32,
    /// MSE, RMSE, relMSE, SMAPE, PSNR.
    #[serde(flatten)]
    pub means: PixelMeans,
    /// Mean FLIP error over pixels.
    pub flip: f64,
    /// Which FLIP.
    pub flip_mode: FlipMode,
    /// The exposure sweep (HDR-FLIP only).
    pub flip_exposures: Option<Exposures>,
    /// Pixels per degree used by FLIP.
    pub flip_ppd: f32,
    /// Bias checks.
    pub bias: Bias,
}

/// Names accepted by [`Metrics::get`], in display order.
pub const METRIC_NAMES: [&str; 9] = [
    "mse",
    "rmse",
    "relmse",
    "smape",
    "psnr",
    "relerr-p999",
    "flip",
    "bias-block",
    "bias-mean",
];

impl Metrics {
    /// One metric by name (see [`METRIC_NAMES`]; `_` and `-` are interchangeable).
    pub fn get(&self, name: &str) -> Option<f64> {
        Some(match name.to_ascii_lowercase().replace('_', "-").as_str() {
            "mse" => self.means.mse,
            "rmse" => self.means.rmse,
            "relmse" => self.means.relmse,
            "smape" => self.means.smape,
            "psnr" => self.means.psnr,
            "relerr-p999" => self.means.rel_error_p999,
            "flip" => self.flip,
            "bias-block" => self.bias.block_max,
            "bias-mean" => self.bias.mean,
            _ => return None,
        })
    }
}

/// The result of [`compare`]: the metrics and the per-pixel FLIP map they came from.
#[derive(Clone, Debug)]
pub struct Comparison {
    /// Scalar metrics.
    pub metrics: Metrics,
    /// Per-pixel FLIP error, row-major.
    pub flip_map: Vec<f32>,
}

/// Checks that an image is well formed and finite; `which` names it in the error.
pub fn validate(image: &Image, which: &str) -> Result<(), MetricsError> {
    let n = image.width as usize * image.height as usize;
    if n == 0 || image.pixels.len() != n {
        return Err(MetricsError::Malformed {
            which: which.into(),
            width: image.width,
            height: image.height,
            len: image.pixels.len(),
        });
    }
    let mut count = 0;
    let mut first = None;
    for (i, p) in image.pixels.iter().enumerate() {
        let bad = p.to_array().iter().filter(|v| !v.is_finite()).count();
        if bad > 0 {
            count += bad;
            first.get_or_insert(i);
        }
    }
    if let Some(i) = first {
        return Err(MetricsError::NonFinite {
            which: which.into(),
            count,
            x: (i % image.width as usize) as u32,
            y: (i / image.width as usize) as u32,
        });
    }
    Ok(())
}

/// Validates both images and that they have the same size.
pub fn validate_pair(test: &Image, reference: &Image) -> Result<(), MetricsError> {
    validate(test, "test")?;
    validate(reference, "reference")?;
    if (test.width, test.height) != (reference.width, reference.height) {
        return Err(MetricsError::SizeMismatch {
            test_w: test.width,
            test_h: test.height,
            ref_w: reference.width,
            ref_h: reference.height,
        });
    }
    Ok(())
}

fn cols(image: &Image) -> Vec<Col> {
    image.pixels.iter().map(|p| p.to_array()).collect()
}

/// The per-pixel FLIP map of a validated pair, with the exposure sweep for HDR-FLIP.
pub fn flip_map(
    test: &Image,
    reference: &Image,
    options: &CompareOptions,
) -> Result<(Vec<f32>, Option<Exposures>), MetricsError> {
    validate_pair(test, reference)?;
    let f = flip::Flip::new(options.pixels_per_degree);
    let (w, h) = (test.width as usize, test.height as usize);
    let (t, r) = (cols(test), cols(reference));
    Ok(match options.flip_mode {
        FlipMode::Ldr => (f.error_map(&t, &r, w, h), None),
        FlipMode::Hdr => {
            let e = Exposures::from_reference(&r, options.tone_mapper);
            (hdrflip::hdr_error_map(&f, &t, &r, w, h, &e), Some(e))
        }
    })
}

/// Per-pixel values of `metric` for a validated pair (FLIP as in `options`).
pub fn pixel_map(
    test: &Image,
    reference: &Image,
    metric: PixelMetric,
    options: &CompareOptions,
) -> Result<Vec<f32>, MetricsError> {
    validate_pair(test, reference)?;
    if metric == PixelMetric::Flip {
        return Ok(flip_map(test, reference, options)?.0);
    }
    Ok(test
        .pixels
        .iter()
        .zip(&reference.pixels)
        .map(|(x, r)| metric.eval(x.to_array(), r.to_array()).unwrap_or(0.0))
        .collect())
}

/// Validates the pair and computes every metric.
pub fn compare(
    test: &Image,
    reference: &Image,
    options: &CompareOptions,
) -> Result<Comparison, MetricsError> {
    validate_pair(test, reference)?;
    let (flip_map, exposures) = flip_map(test, reference, options)?;
    let flip = flip_map.iter().map(|v| *v as f64).sum::<f64>() / flip_map.len() as f64;
    Ok(Comparison {
        metrics: Metrics {
            width: test.width,
            height: test.height,
            means: pixel::pixel_means(test, reference),
            flip,
            flip_mode: options.flip_mode,
            flip_exposures: exposures,
            flip_ppd: options.pixels_per_degree,
            bias: pixel::bias(test, reference, options.bias_block),
        },
        flip_map,
    })
}
