//! False-colour error maps: per-pixel errors through the [`magma`](crate::colormap::magma) map,
//! with a colour bar and its numeric scale drawn beside the map, written as PNG.
//!
//! The scale runs from 0 to a maximum chosen by [`scale_max`]: 1 for FLIP (its range), and for
//! the other measures the 99.5th percentile of the map (falling back to the maximum when that is
//! zero), so that a few fireflies do not turn the rest black; values above it take the top colour.

use crate::MetricsError;
use crate::colormap::magma_u8;
use crate::glyphs::{GLYPH_H, draw_text, format_value, text_width};
use crate::pixel::PixelMetric;

/// An 8-bit sRGB image, row-major, three bytes per pixel.
#[derive(Clone, Debug, PartialEq)]
pub struct Rgb8 {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `3 · width · height` bytes.
    pub data: Vec<u8>,
}

impl Rgb8 {
    /// A `width × height` image filled with `colour`.
    pub fn filled(width: u32, height: u32, colour: [u8; 3]) -> Self {
        let mut data = Vec::with_capacity(3 * (width * height) as usize);
        for _ in 0..width * height {
            data.extend_from_slice(&colour);
        }
        Self {
            width,
            height,
            data,
        }
    }

    /// The colour at (x, y).
    pub fn get(&self, x: u32, y: u32) -> [u8; 3] {
        let i = 3 * (y * self.width + x) as usize;
        [self.data[i], self.data[i + 1], self.data[i + 2]]
    }

    fn set(&mut self, x: u32, y: u32, c: [u8; 3]) {
        if x < self.width && y < self.height {
            let i = 3 * (y * self.width + x) as usize;
            self.data[i..i + 3].copy_from_slice(&c);
        }
    }

    /// Encodes as PNG.
    pub fn to_png(&self) -> Result<Vec<u8>, MetricsError> {
        crate::encode::png_rgb8(self.width, self.height, &self.data)
    }
}

/// The top of the colour scale for a map of `metric` (see the module docs).
pub fn scale_max(values: &[f32], metric: PixelMetric) -> f32 {
    if metric == PixelMetric::Flip {
        return 1.0;
    }
    let mut v: Vec<f32> = values.iter().copied().filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return 1.0;
    }
    v.sort_by(|a, b| a.total_cmp(b));
    let p = v[((v.len() - 1) as f64 * 0.995).round() as usize];
    let m = if p > 0.0 { p } else { v[v.len() - 1] };
    if m > 0.0 { m } else { 1.0 }
}

/// Maps per-pixel `values` (row-major, `width × height`) to magma colours, `max` at the top.
pub fn false_colour(values: &[f32], width: u32, height: u32, max: f32) -> Rgb8 {
    let mut img = Rgb8::filled(width, height, [0, 0, 0]);
    let inv = if max > 0.0 { 1.0 / max } else { 1.0 };
    for (i, v) in values.iter().enumerate().take((width * height) as usize) {
        let c = magma_u8(v * inv);
        img.data[3 * i..3 * i + 3].copy_from_slice(&c);
    }
    img
}

/// A vertical colour bar `bar_w × height` with tick labels from 0 (bottom) to `max` (top) and
/// `title` above, on a white background, `width` wide in all.
pub fn colour_bar(height: u32, max: f32, title: &str, scale: u32) -> Rgb8 {
    let bar_w = 6 * scale;
    let pad = 2 * scale;
    let ticks = if height >= 40 * scale { 5 } else { 3 };
    let labels: Vec<String> = (0..ticks)
        .map(|k| format_value(max as f64 * k as f64 / (ticks - 1) as f64))
        .collect();
    let label_w = labels
        .iter()
        .map(|l| text_width(l, scale))
        .max()
        .unwrap_or(0);
    let title_w = text_width(title, scale);
    let width = (bar_w + 2 * pad + 2 * scale + label_w).max(title_w + 2 * pad);
    let top = GLYPH_H * scale + 2 * pad + GLYPH_H * scale / 2 + scale; // title + half a label
    let bottom = GLYPH_H * scale / 2 + pad;
    let total_h = height.max(top + bottom + 10);
    let mut img = Rgb8::filled(width, total_h, [255, 255, 255]);
    draw_text(
        &mut img.data,
        width,
        total_h,
        (pad as i64, pad as i64),
        title,
        scale,
        [0, 0, 0],
    );
    let bar_h = total_h - top - bottom;
    for y in 0..bar_h {
        let t = 1.0 - y as f32 / (bar_h - 1).max(1) as f32;
        let c = magma_u8(t);
        for x in 0..bar_w {
            img.set(pad + x, top + y, c);
        }
    }
    for (k, label) in labels.iter().enumerate() {
        let y =
            top + bar_h - 1 - ((bar_h - 1) as f32 * k as f32 / (ticks - 1) as f32).round() as u32;
        // The label's middle row sits at the value's height (no tick: it would read as a minus).
        let ty = y as i64 - (GLYPH_H * scale / 2) as i64;
        draw_text(
            &mut img.data,
            width,
            total_h,
            ((pad + bar_w + 2 * scale) as i64, ty),
            label,
            scale,
            [0, 0, 0],
        );
    }
    img
}

/// The error map with its colour bar to the right: small maps are magnified by an integer factor
/// (nearest neighbour) to at least 160 pixels tall, so the scale stays legible.
pub fn map_with_bar(values: &[f32], width: u32, height: u32, max: f32, title: &str) -> Rgb8 {
    let mag = 160u32.div_ceil(height.max(1)).clamp(1, 16);
    let map = false_colour(values, width, height, max);
    let (mw, mh) = (width * mag, height * mag);
    let font_scale = if mh >= 300 { 3 } else { 2 };
    let bar = colour_bar(mh, max, title, font_scale);
    let gap = 4;
    let total_h = mh.max(bar.height);
    let mut out = Rgb8::filled(mw + gap + bar.width, total_h, [255, 255, 255]);
    for y in 0..mh {
        for x in 0..mw {
            out.set(x, y, map.get(x / mag, y / mag));
        }
    }
    for y in 0..bar.height {
        for x in 0..bar.width {
            out.set(mw + gap + x, y, bar.get(x, y));
        }
    }
    out
}

/// Writes [`map_with_bar`] of `values` to `path` as PNG (atomically).
pub fn write_error_map(
    path: &std::path::Path,
    values: &[f32],
    width: u32,
    height: u32,
    metric: PixelMetric,
) -> Result<f32, MetricsError> {
    let max = scale_max(values, metric);
    let img = map_with_bar(values, width, height, max, metric.name());
    let png = img.to_png().map_err(|e| match e {
        MetricsError::Io { message, .. } => MetricsError::Io {
            path: path.display().to_string(),
            message,
        },
        other => other,
    })?;
    crate::encode::write_atomic(path, &png)?;
    Ok(max)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scale_uses_percentile_and_falls_back_to_max() {
        let mut v = vec![0.0f32; 1000];
        assert_eq!(scale_max(&v, PixelMetric::Se), 1.0);
        v[3] = 7.0;
        assert_eq!(scale_max(&v, PixelMetric::Se), 7.0);
        for (i, x) in v.iter_mut().enumerate() {
            *x = i as f32;
        }
        assert_eq!(scale_max(&v, PixelMetric::Se), 994.0);
        assert_eq!(scale_max(&v, PixelMetric::Flip), 1.0);
    }

    #[test]
    fn map_with_bar_has_the_map_bar_and_labels() {
        let (w, h) = (20u32, 10u32);
        let values: Vec<f32> = (0..w * h)
            .map(|i| (i % w) as f32 / (w - 1) as f32)
            .collect();
        let img = map_with_bar(&values, w, h, 1.0, "FLIP");
        let mag = 16; // 160 / 10
        assert!(img.height >= h * mag && img.width > w * mag);
        assert_eq!(img.get(0, 0), magma_u8(0.0));
        assert_eq!(img.get(w * mag - 1, 0), magma_u8(1.0));
        // Some black label pixels right of the map.
        let black = (0..img.height)
            .flat_map(|y| (w * mag..img.width).map(move |x| (x, y)))
            .filter(|&(x, y)| img.get(x, y) == [0, 0, 0])
            .count();
        assert!(black > 50, "only {black} label pixels");
        assert!(img.to_png().unwrap().starts_with(b"\x89PNG"));
    }
}
