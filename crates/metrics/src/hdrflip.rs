//! HDR-FLIP: Andersson, Nilsson, Shirley and Akenine-Möller 2021, "Visualizing Errors in Rendered
//! High Dynamic Range Images", Eurographics 2021 Short Papers.
//!
//! The HDR images are tone mapped at a sequence of exposures and LDR-FLIP ([`crate::flip`]) is
//! evaluated on each tone-mapped pair; the HDR-FLIP error of a pixel is its largest LDR-FLIP error
//! over the exposures (Section 3). The exposure range comes from the reference (Section 3.1): with
//! the tone curve t(x), x_t is the input that t maps to 0.85;
//! `c_start = log₂(x_t / Y_max)` brings the brightest reference luminance and
//! `c_stop = log₂(x_t / Y_median)` the median one to 0.85 (Y_median: the sorted luminance at
//! index ⌊n/2⌋ of n pixels, the upper middle one for even n, as NVIDIA's code takes it). The number of exposures is
//! `max(2, ⌈c_stop − c_start⌉)`, evenly spaced from c_start to c_stop. An exposure c scales the
//! linear image by 2^c before the tone curve; the result is clamped to [0, 1].
//!
//! Tone curves are rational: t(x) = (k₀x² + k₁x + k₂)/(k₃x² + k₄x + k₅) per channel, except
//! Reinhard, which divides by 1 + luminance. The default is the ACES filmic fit of Narkowicz
//! (2016), a·x(x·2.51 + 0.03)/(x(2.43x + 0.59) + 0.14) applied to 0.6·x (the pre-exposure folded
//! into the coefficients), as in the paper and NVIDIA's flip-evaluator. Hable's (Uncharted 2)
//! curve uses A..F = 0.15, 0.50, 0.10, 0.20, 0.02, 0.30, white point W = 11.2 and the exposure
//! bias 2 folded into the coefficients.

use crate::color::Col;
use crate::flip::Flip;
use serde::Serialize;

/// The tone mapper applied at each exposure.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ToneMapper {
    /// Narkowicz's ACES filmic approximation (the HDR-FLIP default).
    #[default]
    Aces,
    /// Hable's filmic curve (Uncharted 2), white point 11.2.
    Hable,
    /// Reinhard: c / (1 + Y) with Y the luminance.
    Reinhard,
}

impl ToneMapper {
    /// Parses `aces`, `hable` or `reinhard` (case-insensitive).
    pub fn parse(s: &str) -> Option<Self> {
        match s.to_ascii_lowercase().as_str() {
            "aces" => Some(Self::Aces),
            "hable" => Some(Self::Hable),
            "reinhard" => Some(Self::Reinhard),
            _ => None,
        }
    }

    /// Rational coefficients k₀..k₅ (Reinhard's channel curve x/(1 + x) is used for the
    /// exposure computation only).
    fn coefficients(self) -> [f64; 6] {
        match self {
            ToneMapper::Aces => [
                0.6 * 0.6 * 2.51,
                0.6 * 0.03,
                0.0,
                0.6 * 0.6 * 2.43,
                0.6 * 0.59,
                0.14,
            ],
            ToneMapper::Hable => {
                let (a, b, c, d, e, f) = (0.15, 0.50, 0.10, 0.20, 0.02, 0.30);
                let k = [
                    a * f - a * e,
                    c * b * f - b * e,
                    0.0,
                    a * f,
                    b * f,
                    d * f * f,
                ];
                let w: f64 = 11.2;
                let white_scale =
                    (k[3] * w * w + k[4] * w + k[5]) / (k[0] * w * w + k[1] * w + k[2]);
                [
                    4.0 * k[0] * white_scale,
                    2.0 * k[1] * white_scale,
                    k[2] * white_scale,
                    4.0 * k[3],
                    2.0 * k[4],
                    k[5],
                ]
            }
            ToneMapper::Reinhard => [0.0, 1.0, 0.0, 0.0, 1.0, 1.0],
        }
    }

    /// Tone maps linear RGB already scaled by the exposure; clamped to [0, 1].
    pub fn apply(self, c: Col) -> Col {
        match self {
            ToneMapper::Reinhard => {
                let y = 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
                c.map(|v| (v / (1.0 + y)).clamp(0.0, 1.0))
            }
            _ => {
                let k = self.coefficients().map(|v| v as f32);
                c.map(|x| {
                    let num = k[0] * x * x + k[1] * x + k[2];
                    let den = k[3] * x * x + k[4] * x + k[5];
                    if den.is_finite() && den != 0.0 {
                        (num / den).clamp(0.0, 1.0)
                    } else if x > 0.0 {
                        1.0
                    } else {
                        0.0
                    }
                })
            }
        }
    }

    /// The input x > 0 that the channel curve maps to `t` (the positive root of
    /// (k₀ − t·k₃)x² + (k₁ − t·k₄)x + (k₂ − t·k₅) = 0).
    fn inverse(self, t: f64) -> f64 {
        let k = self.coefficients();
        let (a, b, c) = (k[0] - t * k[3], k[1] - t * k[4], k[2] - t * k[5]);
        if a.abs() < 1e-12 {
            return -c / b;
        }
        (-b + (b * b - 4.0 * a * c).sqrt()) / (2.0 * a)
    }
}

/// The exposure sweep of one HDR-FLIP evaluation.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Exposures {
    /// First exposure c_start (stops).
    pub start: f64,
    /// Last exposure c_stop (stops).
    pub stop: f64,
    /// Number of exposures, evenly spaced from start to stop.
    pub count: usize,
    /// The tone mapper.
    pub tone_mapper: ToneMapper,
}

impl Exposures {
    /// The exposure range of HDR-FLIP for `reference` (linear RGB; negative values count as 0).
    /// Degenerate references (all black) give the range [0, 0] with two exposures.
    pub fn from_reference(reference: &[Col], tone_mapper: ToneMapper) -> Self {
        let mut lum: Vec<f64> = reference
            .iter()
            .map(|c| (0.2126 * c[0] as f64 + 0.7152 * c[1] as f64 + 0.0722 * c[2] as f64).max(0.0))
            .collect();
        lum.sort_by(|a, b| a.total_cmp(b));
        let n = lum.len();
        // The median is the sorted luminance at index ⌊n/2⌋ (the upper middle one for even n), as
        // in NVIDIA's code.
        let (y_max, y_median) = if n == 0 {
            (0.0, 0.0)
        } else {
            (lum[n - 1], lum[n / 2])
        };
        let x = tone_mapper.inverse(0.85);
        let (start, stop) = if y_max <= 0.0 {
            (0.0, 0.0)
        } else {
            let start = (x / y_max).log2();
            // A median of zero (mostly black reference) is replaced by the smallest positive
            // luminance, which keeps the sweep finite.
            let med = if y_median > 0.0 {
                y_median
            } else {
                lum.iter().copied().find(|v| *v > 0.0).unwrap_or(y_max)
            };
            (start, (x / med).log2())
        };
        let count = ((stop - start).ceil() as usize).max(2);
        Self {
            start,
            stop,
            count,
            tone_mapper,
        }
    }

    /// The i-th exposure in stops.
    pub fn exposure(&self, i: usize) -> f64 {
        self.start + i as f64 * (self.stop - self.start) / (self.count.max(2) - 1) as f64
    }
}

/// Per-pixel HDR-FLIP error of `test` against `reference` (linear RGB, `width × height`) over the
/// exposure sweep `exposures`: the maximum over exposures of LDR-FLIP on the tone-mapped pair.
pub fn hdr_error_map(
    flip: &Flip,
    test: &[Col],
    reference: &[Col],
    width: usize,
    height: usize,
    exposures: &Exposures,
) -> Vec<f32> {
    let mut out = vec![0.0f32; width * height];
    for i in 0..exposures.count {
        let scale = 2f64.powf(exposures.exposure(i)) as f32;
        let tm = |img: &[Col]| -> Vec<Col> {
            img.iter()
                .map(|c| exposures.tone_mapper.apply(c.map(|v| v * scale)))
                .collect()
        };
        let e = flip.error_map(&tm(test), &tm(reference), width, height);
        for (o, v) in out.iter_mut().zip(e) {
            *o = o.max(v);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_tone_curve_hits_the_target() {
        for tm in [ToneMapper::Aces, ToneMapper::Hable] {
            let x = tm.inverse(0.85);
            let y = tm.apply([x as f32; 3])[0];
            assert!((y - 0.85).abs() < 1e-5, "{tm:?}: t({x}) = {y}");
        }
        // Reinhard channel curve x/(1+x) = 0.85 at x = 0.85/0.15.
        assert!((ToneMapper::Reinhard.inverse(0.85) - 0.85 / 0.15).abs() < 1e-9);
    }

    #[test]
    fn exposure_range_of_a_known_reference() {
        // Luminances 1, 2, 4 (grey): max 4, median 2.
        let r = [[1.0f32; 3], [2.0; 3], [4.0; 3]];
        let e = Exposures::from_reference(&r, ToneMapper::Aces);
        let x = ToneMapper::Aces.inverse(0.85);
        assert!((e.start - (x / 4.0).log2()).abs() < 1e-9);
        assert!((e.stop - (x / 2.0).log2()).abs() < 1e-9);
        assert_eq!(e.count, 2);
        assert!((e.exposure(1) - e.stop).abs() < 1e-12);
    }
}
