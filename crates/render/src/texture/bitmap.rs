//! Decoded bitmap images and their nearest / bilinear lookups with wrap modes (see the module
//! documentation of [`super`] for the conventions).

use crate::math::{Rgb, Vec2};
use std::path::Path;

/// How texels are interpolated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FilterType {
    /// The texel containing the lookup point.
    Nearest,
    /// Bilinear interpolation of the four nearest texel centres (Mitsuba's default).
    Bilinear,
}

/// What a lookup outside [0, 1]² reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WrapMode {
    /// Tile the image (Mitsuba's default).
    Repeat,
    /// Tile with every other copy mirrored.
    Mirror,
    /// Repeat the edge texels.
    Clamp,
}

/// A linear image with one (grey) or three (RGB) channels, row 0 at the top.
#[derive(Clone, Debug, PartialEq)]
pub struct BitmapImage {
    width: u32,
    height: u32,
    channels: u8,
    texels: Texels,
    mean: f32,
}

/// How the channel values are stored, row-major, `channels` per texel.
#[derive(Clone, Debug, PartialEq)]
enum Texels {
    /// Linear values.
    Linear(Vec<f32>),
    /// 8-bit codes and the linear value of each code. An 8-bit image keeps its codes: a
    /// quarter of the memory of floats, so more of a large texture stays in the caches that
    /// its random lookups go through, and the table gives the very floats decoding to linear
    /// would have stored.
    Coded8 {
        codes: Vec<u8>,
        linear: Box<[f32; 256]>,
    },
}

/// Rec. 709 / sRGB electro-optical transfer function (code value in [0, 1] → linear).
#[inline]
fn srgb_to_linear(x: f32) -> f32 {
    if x <= 0.04045 {
        x / 12.92
    } else {
        ((x + 0.055) / 1.055).powf(2.4)
    }
}

#[inline]
fn wrap(i: i64, n: u32, mode: WrapMode) -> usize {
    let n = n as i64;
    let r = match mode {
        WrapMode::Clamp => i.clamp(0, n - 1),
        WrapMode::Repeat => i.rem_euclid(n),
        WrapMode::Mirror => {
            let m = i.rem_euclid(2 * n);
            if m >= n { 2 * n - 1 - m } else { m }
        }
    };
    r as usize
}

impl BitmapImage {
    /// An image from linear pixel values, `channels` (1 or 3) per pixel, row-major from the top.
    /// `None` when the sizes disagree, a dimension is zero or a value is not finite.
    pub fn from_linear(width: u32, height: u32, channels: u8, data: Vec<f32>) -> Option<Self> {
        if data.iter().any(|v| !v.is_finite()) {
            return None;
        }
        Self::with_texels(width, height, channels, data.len(), Texels::Linear(data))
    }

    /// An image from 8-bit codes, `channels` (1 or 3) per pixel, row-major from the top, whose
    /// linear values are `linear[code]`. `None` when the sizes disagree, a dimension is zero or
    /// a table value is not finite.
    pub fn from_codes(
        width: u32,
        height: u32,
        channels: u8,
        codes: Vec<u8>,
        linear: [f32; 256],
    ) -> Option<Self> {
        if linear.iter().any(|v| !v.is_finite()) {
            return None;
        }
        let len = codes.len();
        let texels = Texels::Coded8 {
            codes,
            linear: Box::new(linear),
        };
        Self::with_texels(width, height, channels, len, texels)
    }

    /// The image over `texels` (`len` values), its sizes checked and its mean computed.
    fn with_texels(
        width: u32,
        height: u32,
        channels: u8,
        len: usize,
        texels: Texels,
    ) -> Option<Self> {
        if width == 0
            || height == 0
            || !(channels == 1 || channels == 3)
            || len as u64 != width as u64 * height as u64 * channels as u64
        {
            return None;
        }
        let mut image = Self {
            width,
            height,
            channels,
            texels,
            mean: 0.0,
        };
        let (w, h) = (width as usize, height as usize);
        let sum: f64 = (0..h)
            .flat_map(|y| (0..w).map(move |x| (x, y)))
            .map(|(x, y)| {
                let t = image.texel(x, y);
                if channels == 1 {
                    t.x as f64
                } else {
                    super::luminance(t) as f64
                }
            })
            .sum();
        image.mean = (sum / (w * h) as f64) as f32;
        Some(image)
    }

    /// Reads PNG, JPEG, HDR (RGBE) or OpenEXR (by extension) from a regular file; see
    /// [`Self::decode`]. The error is a one-line message naming the file.
    pub fn load(path: &Path, raw: bool) -> Result<Self, String> {
        let is_exr = path
            .extension()
            .and_then(|e| e.to_str())
            .is_some_and(|e| e.eq_ignore_ascii_case("exr"));
        let bytes = crate::image_io::files::read_regular_file(path)
            .map_err(|e| format!("{}: {e}", path.display()))?;
        Self::decode(&bytes, is_exr, raw).map_err(|e| format!("{}: {e}", path.display()))
    }

    /// Decodes OpenEXR bytes (`exr`) or PNG, JPEG or HDR bytes, within the readers' size
    /// guards ([`crate::image_io::decode_exr`], [`crate::image_io::decode_dynamic`]). 8- and
    /// 16-bit data are decoded from sRGB unless `raw`; alpha is dropped; grey images keep one
    /// channel.
    pub fn decode(bytes: &[u8], exr: bool, raw: bool) -> Result<Self, String> {
        if exr {
            let img = crate::image_io::decode_exr(bytes)?;
            let data = img.pixels.iter().flat_map(|p| [p.x, p.y, p.z]).collect();
            return Self::from_linear(img.width, img.height, 3, data)
                .ok_or_else(|| "empty image or non-finite pixels".to_string());
        }
        let img = crate::image_io::decode_dynamic(bytes)?;
        let (w, h) = (img.width(), img.height());
        let grey = !img.color().has_color();
        let float = matches!(
            img.color(),
            image::ColorType::Rgb32F | image::ColorType::Rgba32F
        );
        let channels: u8 = if grey { 1 } else { 3 };
        let data: Vec<f32> = if float {
            img.to_rgb32f().into_raw()
        } else if img.color().bytes_per_pixel() / img.color().channel_count() > 1 {
            let decode = |c: u16| {
                let x = c as f32 / 65535.0;
                if raw { x } else { srgb_to_linear(x) }
            };
            if grey {
                img.to_luma16().into_raw().into_iter().map(decode).collect()
            } else {
                img.to_rgb16().into_raw().into_iter().map(decode).collect()
            }
        } else {
            let mut lut = [0f32; 256];
            for (i, v) in lut.iter_mut().enumerate() {
                let x = i as f32 / 255.0;
                *v = if raw { x } else { srgb_to_linear(x) };
            }
            let codes = if grey {
                img.to_luma8().into_raw()
            } else {
                img.to_rgb8().into_raw()
            };
            return Self::from_codes(w, h, channels, codes, lut)
                .ok_or_else(|| "empty image".to_string());
        };
        Self::from_linear(w, h, channels, data)
            .ok_or_else(|| "empty image or non-finite pixels".to_string())
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// 1 (grey) or 3 (RGB).
    pub fn channels(&self) -> u8 {
        self.channels
    }

    /// Mean luminance (mean value for grey images).
    pub fn mean(&self) -> f32 {
        self.mean
    }

    /// Texel (x, y) (row y from the top), grey replicated to RGB; indices must be in range.
    #[inline]
    pub fn texel(&self, x: usize, y: usize) -> Rgb {
        let i = y * self.width as usize + x;
        match &self.texels {
            Texels::Linear(data) => {
                if self.channels == 1 {
                    Rgb::splat(data.get(i).copied().unwrap_or(0.0))
                } else {
                    match data.get(3 * i..3 * i + 3) {
                        Some(p) => Rgb::new(p[0], p[1], p[2]),
                        None => Rgb::ZERO,
                    }
                }
            }
            Texels::Coded8 { codes, linear } => {
                let v = |c: u8| linear[c as usize];
                if self.channels == 1 {
                    Rgb::splat(codes.get(i).map_or(0.0, |&c| v(c)))
                } else {
                    match codes.get(3 * i..3 * i + 3) {
                        Some(p) => Rgb::new(v(p[0]), v(p[1]), v(p[2])),
                        None => Rgb::ZERO,
                    }
                }
            }
        }
    }

    /// The derivative of [`Self::lookup`] with respect to the continuous pixel coordinates
    /// (x, y) = uv·(W, H) − ½ at `uv` (already mapped by `to_uv`): the derivative of the bilinear
    /// interpolation inside the texel cell around `uv`, per channel, as `(∂/∂x, ∂/∂y)`; zero for
    /// nearest lookups (piecewise constant). On a cell boundary it is the derivative of the cell
    /// above/right of the boundary (the one `lookup` interpolates in), as Mitsuba 3's
    /// `BitmapTexture::eval_1_grad` takes it.
    #[inline]
    pub fn lookup_pixel_gradient(
        &self,
        uv: Vec2,
        filter: FilterType,
        wrap_mode: WrapMode,
    ) -> (Rgb, Rgb) {
        if filter == FilterType::Nearest {
            return (Rgb::ZERO, Rgb::ZERO);
        }
        let uv = if uv.is_finite() { uv } else { Vec2::ZERO };
        let lim = 1.6e7f32;
        let fx = (uv.x * self.width as f32).clamp(-lim, lim) - 0.5;
        let fy = (uv.y * self.height as f32).clamp(-lim, lim) - 0.5;
        let (x0, y0) = (fx.floor(), fy.floor());
        let (wx, wy) = (fx - x0, fy - y0);
        let (x0, y0) = (x0 as i64, y0 as i64);
        let xa = wrap(x0, self.width, wrap_mode);
        let xb = wrap(x0 + 1, self.width, wrap_mode);
        let ya = wrap(y0, self.height, wrap_mode);
        let yb = wrap(y0 + 1, self.height, wrap_mode);
        let (f00, f10) = (self.texel(xa, ya), self.texel(xb, ya));
        let (f01, f11) = (self.texel(xa, yb), self.texel(xb, yb));
        // f = (1−wy)·[(1−wx)f00 + wx·f10] + wy·[(1−wx)f01 + wx·f11], differentiated in wx, wy.
        let d_dx = (f10 - f00) * (1.0 - wy) + (f11 - f01) * wy;
        let d_dy = (f01 - f00) * (1.0 - wx) + (f11 - f10) * wx;
        (d_dx, d_dy)
    }

    /// The filtered value at `uv` (already mapped by `to_uv`).
    #[inline]
    pub fn lookup(&self, uv: Vec2, filter: FilterType, wrap_mode: WrapMode) -> Rgb {
        let uv = if uv.is_finite() { uv } else { Vec2::ZERO };
        // Keep the integer conversion far from overflow; wrap modes are periodic or clamp, so any
        // coordinate beyond ±2²⁴ texels is already meaningless in f32.
        let lim = 1.6e7f32;
        let px = (uv.x * self.width as f32).clamp(-lim, lim);
        let py = (uv.y * self.height as f32).clamp(-lim, lim);
        match filter {
            FilterType::Nearest => {
                let x = wrap(px.floor() as i64, self.width, wrap_mode);
                let y = wrap(py.floor() as i64, self.height, wrap_mode);
                self.texel(x, y)
            }
            FilterType::Bilinear => {
                let (fx, fy) = (px - 0.5, py - 0.5);
                let (x0, y0) = (fx.floor(), fy.floor());
                let (wx, wy) = (fx - x0, fy - y0);
                let (x0, y0) = (x0 as i64, y0 as i64);
                let xa = wrap(x0, self.width, wrap_mode);
                let xb = wrap(x0 + 1, self.width, wrap_mode);
                let ya = wrap(y0, self.height, wrap_mode);
                let yb = wrap(y0 + 1, self.height, wrap_mode);
                let top = self.texel(xa, ya) * (1.0 - wx) + self.texel(xb, ya) * wx;
                let bottom = self.texel(xa, yb) * (1.0 - wx) + self.texel(xb, yb) * wx;
                top * (1.0 - wy) + bottom * wy
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::Pcg32;

    /// An image kept as 8-bit codes reads exactly as the same image decoded to floats: every
    /// texel, the mean, and lookups at 2 000 random points (Pcg32 seed (9, 10), some outside
    /// [0, 1]²) for each filter and wrap mode, grey and RGB, bit for bit.
    #[test]
    fn coded_texels_read_as_their_decoded_floats() {
        let mut linear = [0f32; 256];
        for (i, v) in linear.iter_mut().enumerate() {
            *v = srgb_to_linear(i as f32 / 255.0);
        }
        let mut rng = Pcg32::new(9, 10);
        for channels in [1u8, 3] {
            let (w, h) = (7u32, 5u32);
            let codes: Vec<u8> = (0..w * h * channels as u32)
                .map(|_| rng.next_u32() as u8)
                .collect();
            let floats = codes.iter().map(|&c| linear[c as usize]).collect();
            let coded = BitmapImage::from_codes(w, h, channels, codes, linear).unwrap();
            let decoded = BitmapImage::from_linear(w, h, channels, floats).unwrap();
            assert_eq!(coded.mean().to_bits(), decoded.mean().to_bits());
            for y in 0..h as usize {
                for x in 0..w as usize {
                    assert_eq!(coded.texel(x, y), decoded.texel(x, y), "texel ({x}, {y})");
                }
            }
            for _ in 0..2000 {
                let uv = Vec2::new(rng.next_f32() * 3.0 - 1.0, rng.next_f32() * 3.0 - 1.0);
                for filter in [FilterType::Nearest, FilterType::Bilinear] {
                    for wrap in [WrapMode::Repeat, WrapMode::Mirror, WrapMode::Clamp] {
                        assert_eq!(
                            coded.lookup(uv, filter, wrap),
                            decoded.lookup(uv, filter, wrap),
                            "{uv} {filter:?} {wrap:?}"
                        );
                    }
                }
            }
        }
        assert!(BitmapImage::from_codes(2, 2, 3, vec![0; 11], linear).is_none());
    }
}
