//! Textures: spatially varying BSDF parameters looked up by surface uv, as Mitsuba 3's `bitmap`,
//! `checkerboard` and constant textures (`src/textures/bitmap.cpp`, `checkerboard.cpp`).
//!
//! Conventions, all Mitsuba 3's:
//! * uv is first mapped by the optional affine `to_uv` transform (the 2×2 linear part and the
//!   translation of the 4×4 matrix written in the scene, [`UvTransform`]).
//! * A bitmap of W×H pixels covers uv ∈ [0, 1]²; pixel row 0 is the first row of the file (the top
//!   of the picture) and is reached at v ≈ 0 — no flip here; mesh loaders flip v as Mitsuba's do.
//! * Bilinear lookup: continuous pixel coordinate p = uv·(W, H) − ½, the four texels around p
//!   weighted by the fractional parts (texel centres sit at (i + ½)/W). Nearest: texel ⌊uv·(W, H)⌋.
//!   The integer texel indices are wrapped (repeat, mirror with period 2W, clamp).
//! * 8- and 16-bit images are sRGB-decoded to linear unless `raw`; EXR/HDR are linear. RGBA images
//!   lose their alpha (Mitsuba converts RGBA to RGB); one-channel images stay scalar.
//! * A scalar lookup ([`Texture::eval_f`]) follows Mitsuba's `eval_1`: a bitmap gives its
//!   luminance (its one channel if grey), a constant colour the mean of its three channels.
//!   [`Texture::mean`] follows Mitsuba's `mean` the same way (used by lobe-sampling weights).
//! * `checkerboard`: with (u, v) = to_uv(uv), colour0 where (frac(u) > ½) == (frac(v) > ½), else
//!   colour1. Mitsuba 3's scalar lookup (`eval_1`, used for roughness, opacity and blend
//!   weights) tests the opposite parity — colour0 where the two differ — and reads each
//!   colour's channel mean; [`Texture::eval_f`] does the same so that scenes render as in
//!   Mitsuba (checked against mitsuba 3.9.1's `Checkerboard::eval_1`).
//!
//! Evaluation never allocates and never panics: non-finite uv gives texel (0, 0).

mod bitmap;

pub use bitmap::{BitmapImage, FilterType, WrapMode};

use crate::math::{Rgb, Vec2};
use std::sync::Arc;

/// Luminance with the Rec. 709 weights Mitsuba 3 uses (`luminance()` in `core/spectrum.h`).
#[inline]
pub fn luminance(c: Rgb) -> f32 {
    0.212671 * c.x + 0.715160 * c.y + 0.072169 * c.z
}

/// The mean of the three channels (Mitsuba's `eval_1` and `mean` of a constant colour).
#[inline]
fn channel_mean(c: Rgb) -> f32 {
    (c.x + c.y + c.z) / 3.0
}

/// An affine map of texture coordinates: uv' = M·uv + t.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UvTransform {
    /// Rows of the 2×2 linear part followed by the translation: `[[m00, m01, tx], [m10, m11, ty]]`.
    pub m: [[f32; 3]; 2],
}

impl Default for UvTransform {
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl UvTransform {
    /// The identity map.
    pub const IDENTITY: Self = Self {
        m: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
    };

    /// Scale then translate: uv' = uv·s + t.
    pub fn scale_translate(s: Vec2, t: Vec2) -> Self {
        Self {
            m: [[s.x, 0.0, t.x], [0.0, s.y, t.y]],
        }
    }

    /// Applies the map.
    #[inline]
    pub fn apply(&self, uv: Vec2) -> Vec2 {
        let [a, b] = self.m;
        Vec2::new(
            a[0] * uv.x + a[1] * uv.y + a[2],
            b[0] * uv.x + b[1] * uv.y + b[2],
        )
    }
}

/// A bitmap texture: a shared image with its lookup settings.
#[derive(Clone, Debug)]
pub struct BitmapTexture {
    /// The decoded, linear image (shared between textures naming the same file).
    pub image: Arc<BitmapImage>,
    /// Nearest or bilinear lookups.
    pub filter: FilterType,
    /// What happens outside [0, 1]².
    pub wrap: WrapMode,
    /// Map applied to uv first.
    pub to_uv: UvTransform,
}

/// Mitsuba's `checkerboard` texture.
#[derive(Clone, Debug, PartialEq)]
pub struct Checkerboard {
    /// Colour of the squares where both fractional parts are on the same side of ½ (default 0.4).
    pub color0: Rgb,
    /// Colour of the other squares (default 0.2).
    pub color1: Rgb,
    /// Map applied to uv first.
    pub to_uv: UvTransform,
}

/// A texture: the closed set of what BSDF parameters may be.
#[derive(Clone, Debug)]
pub enum Texture {
    /// The same value everywhere.
    Constant(Rgb),
    /// An image.
    Bitmap(BitmapTexture),
    /// Two colours in a checker pattern.
    Checkerboard(Checkerboard),
}

impl From<Rgb> for Texture {
    fn from(c: Rgb) -> Self {
        Texture::Constant(c)
    }
}

impl From<f32> for Texture {
    fn from(v: f32) -> Self {
        Texture::Constant(Rgb::splat(v))
    }
}

impl Texture {
    /// The colour at `uv`.
    #[inline]
    pub fn eval(&self, uv: Vec2) -> Rgb {
        match self {
            Texture::Constant(c) => *c,
            Texture::Bitmap(b) => b.image.lookup(b.to_uv.apply(uv), b.filter, b.wrap),
            Texture::Checkerboard(c) => {
                let p = c.to_uv.apply(uv);
                let fu = p.x - p.x.floor() > 0.5;
                let fv = p.y - p.y.floor() > 0.5;
                if fu == fv { c.color0 } else { c.color1 }
            }
        }
    }

    /// The scalar value at `uv` (luminance of a colour; the value of a one-channel image).
    #[inline]
    pub fn eval_f(&self, uv: Vec2) -> f32 {
        match self {
            Texture::Constant(c) => channel_mean(*c),
            Texture::Bitmap(b) => {
                let v = b.image.lookup(b.to_uv.apply(uv), b.filter, b.wrap);
                if b.image.channels() == 1 {
                    v.x
                } else {
                    luminance(v)
                }
            }
            Texture::Checkerboard(c) => {
                let p = c.to_uv.apply(uv);
                let fu = p.x - p.x.floor() > 0.5;
                let fv = p.y - p.y.floor() > 0.5;
                // Mitsuba's eval_1 parity, the opposite of `eval` (see the module docs).
                channel_mean(if fu != fv { c.color0 } else { c.color1 })
            }
        }
    }

    /// The gradient (∂/∂u, ∂/∂v) of [`Self::eval_f`] with respect to the surface uv (before
    /// `to_uv`), as Mitsuba 3's `eval_1_grad` that `bumpmap` reads: zero for constants and
    /// checkerboards (piecewise constant) and for nearest-filtered bitmaps; for a bilinear bitmap
    /// the exact derivative of its interpolation, in texels scaled by the resolution and carried
    /// through the linear part of `to_uv` (chain rule: ∂f/∂u = W·m00·∂f/∂x + H·m10·∂f/∂y).
    /// Mitsuba 3.9.1 scales by (W, H) after the transpose instead, which differs only for a
    /// non-square image under a rotating or shearing `to_uv`.
    #[inline]
    pub fn eval_f_grad(&self, uv: Vec2) -> Vec2 {
        match self {
            Texture::Constant(_) | Texture::Checkerboard(_) => Vec2::ZERO,
            Texture::Bitmap(b) => {
                let (dx, dy) = b
                    .image
                    .lookup_pixel_gradient(b.to_uv.apply(uv), b.filter, b.wrap);
                let scalar = |c: Rgb| {
                    if b.image.channels() == 1 {
                        c.x
                    } else {
                        luminance(c)
                    }
                };
                // ∂f/∂u' and ∂f/∂v' in the mapped coordinates, then through the linear part.
                let du = scalar(dx) * b.image.width() as f32;
                let dv = scalar(dy) * b.image.height() as f32;
                let [r0, r1] = b.to_uv.m;
                let g = Vec2::new(r0[0] * du + r1[0] * dv, r0[1] * du + r1[1] * dv);
                if g.is_finite() { g } else { Vec2::ZERO }
            }
        }
    }

    /// Mean luminance over the texture's domain (Mitsuba's `Texture::mean`).
    pub fn mean(&self) -> f32 {
        match self {
            Texture::Constant(c) => channel_mean(*c),
            Texture::Bitmap(b) => b.image.mean(),
            Texture::Checkerboard(c) => 0.5 * (channel_mean(c.color0) + channel_mean(c.color1)),
        }
    }

    /// The value when constant, `None` when it varies over the surface.
    pub fn as_constant(&self) -> Option<Rgb> {
        match self {
            Texture::Constant(c) => Some(*c),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 5×3 RGB and a 4×4 grey image of arbitrary values (fixed, not smooth).
    fn images() -> Vec<(Arc<BitmapImage>, u32)> {
        let mut x = 0.37f32;
        let mut next = || {
            x = (x * 3.7 + 0.13).fract();
            x
        };
        let rgb: Vec<f32> = (0..5 * 3 * 3).map(|_| next()).collect();
        let grey: Vec<f32> = (0..16).map(|_| next()).collect();
        vec![
            (Arc::new(BitmapImage::from_linear(5, 3, 3, rgb).unwrap()), 0),
            (
                Arc::new(BitmapImage::from_linear(4, 4, 1, grey).unwrap()),
                1,
            ),
        ]
    }

    #[test]
    fn bitmap_gradient_matches_finite_differences_of_its_own_lookup() {
        let transforms = [
            UvTransform::IDENTITY,
            UvTransform::scale_translate(Vec2::new(2.0, 0.5), Vec2::new(0.1, -0.3)),
            // A rotation and shear: the chain rule through the full linear part.
            UvTransform {
                m: [[0.8, -0.6, 0.2], [0.7, 1.1, 0.05]],
            },
        ];
        let h = 1e-3f32;
        let mut checked = 0;
        for (image, _) in images() {
            for wrap in [WrapMode::Repeat, WrapMode::Mirror, WrapMode::Clamp] {
                for to_uv in transforms {
                    let t = Texture::Bitmap(BitmapTexture {
                        image: image.clone(),
                        filter: FilterType::Bilinear,
                        wrap,
                        to_uv,
                    });
                    for k in 0..40 {
                        let uv = Vec2::new(
                            (k as f32 * 0.1234).fract() * 1.6 - 0.3,
                            (k as f32 * 0.3779).fract() * 1.6 - 0.3,
                        );
                        // Central differences in f64 of the f32 lookup, inside one texel cell
                        // (skip points whose stencil crosses a cell boundary: the gradient
                        // jumps there).
                        let cell = |p: Vec2| {
                            let q = to_uv.apply(p);
                            (
                                (q.x * image.width() as f32 - 0.5).floor(),
                                (q.y * image.height() as f32 - 0.5).floor(),
                            )
                        };
                        let stencil = [
                            uv + Vec2::new(h, 0.0),
                            uv - Vec2::new(h, 0.0),
                            uv + Vec2::new(0.0, h),
                            uv - Vec2::new(0.0, h),
                        ];
                        if stencil.iter().any(|&p| cell(p) != cell(uv)) {
                            continue;
                        }
                        let f = |p: Vec2| t.eval_f(p) as f64;
                        let fd = Vec2::new(
                            ((f(stencil[0]) - f(stencil[1])) / (2.0 * h as f64)) as f32,
                            ((f(stencil[2]) - f(stencil[3])) / (2.0 * h as f64)) as f32,
                        );
                        let g = t.eval_f_grad(uv);
                        // f32 lookups of values ≤ 1 differ by ~1e-7; over 2h that is ~1e-4,
                        // times the texel scale (≤ 10 here).
                        let tol = 2e-3 * (1.0 + g.length());
                        assert!(
                            (g - fd).length() < tol,
                            "{wrap:?} {to_uv:?} at {uv:?}: {g:?} vs {fd:?}"
                        );
                        checked += 1;
                    }
                }
            }
        }
        assert!(checked > 300, "{checked} points checked");
    }

    #[test]
    fn piecewise_constant_textures_have_zero_gradient() {
        let (image, _) = images().remove(0);
        let nearest = Texture::Bitmap(BitmapTexture {
            image,
            filter: FilterType::Nearest,
            wrap: WrapMode::Repeat,
            to_uv: UvTransform::IDENTITY,
        });
        let checker = Texture::Checkerboard(Checkerboard {
            color0: Rgb::splat(0.4),
            color1: Rgb::splat(0.2),
            to_uv: UvTransform::IDENTITY,
        });
        for t in [Texture::from(0.3), checker, nearest] {
            for uv in [Vec2::new(0.3, 0.7), Vec2::new(-2.2, 5.1)] {
                assert_eq!(t.eval_f_grad(uv), Vec2::ZERO);
            }
        }
    }
}
