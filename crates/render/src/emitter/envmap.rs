//! Mitsuba's `envmap` emitter: an environment given as a latitude–longitude image.
//!
//! **Orientation** (Mitsuba 3.9, `envmap.cpp`; confirmed by evaluating the 3.9.1 plugin): a
//! local direction `v` maps to `u = atan2(v.x, −v.z)/2π`, `v = acos(v.y)/π`, so +y is the top
//! row and the image centre (`u = ½`) looks along +z; `to_world` rotates local directions into
//! the world. **Lookup**: bilinear on a grid whose columns sit at `u = (i + ½)/W` (periodic in
//! u) and whose rows sit at `θ = j·π/(H − 1)` (first row at the north pole, last at the south
//! pole), times `scale`.
//!
//! **Sampling**: the `W × (H − 1)` cells between those grid points get the weight
//! (mean luminance of their four corners) × sin θ at the cell centre, and a piecewise-constant
//! 2D distribution ([`super::distribution2d::Distribution2D`], marginal over rows and
//! conditional within a row, Pharr et al., *PBRT* 3rd ed. §13.6.7 and §14.2.4, both drawn by
//! the alias method) picks a point in (u, v); the solid-angle density is
//! `p(u, v) / (2π² sin θ)`. The grid is stored for the sampler's access pattern (see
//! `Texel`): a light sample reads one alias slot and one cell record, whose loads overlap,
//! and an escaped ray's lookup and density read one cell record. A cell where all four corners
//! are black has zero radiance everywhere, so the density is positive wherever light arrives.
//! (Mitsuba uses a piecewise-bilinear warp instead; both are unbiased estimators of the same
//! integral.)
//!
//! **Power**: the radiance integral ∫ L dω is exact for the bilinear interpolant: per cell,
//! with A and C the means of the upper and lower corner pairs,
//! `Δφ/Δθ · (A·I_A + C·I_C)`, `I_A = Δθ cos θ₀ − (sin θ₁ − sin θ₀)`,
//! `I_C = (sin θ₁ − sin θ₀) − Δθ cos θ₁`; the power through the bounding disc is πR²·∫ L dω.

use super::distribution2d::Distribution2D;
use super::{DirectSample, EmissionSample, SceneSphere};
use crate::math::{Mat3, Mat4, Rgb, Vec2, Vec3, luminance};
use crate::sampling::huge::prefetch;
use rayon::prelude::*;
use std::f32::consts::PI;

/// Grid point `(i, j)` of the lookup grid stored with the point below it and the sampling
/// density of cell `(i, j)`: the two records `(i, j)` and `(i + 1, j)` are the four corners of a
/// bilinear cell and its pmf, 64 contiguous bytes (one cache line for even `i`, two adjacent
/// ones otherwise) where the row-major image put the lower corners a whole row (`12·W` bytes,
/// several pages) away and the pmf in a third table — three cache and TLB misses per lookup on
/// a 2048 × 1024 map, which dominated the living-room profile. Rows carry a copy of column 0
/// as column `W`, so the periodic neighbour needs no wrap. The image costs 32 bytes per pixel
/// instead of 12.
#[derive(Clone, Copy, Debug, Default)]
#[repr(C, align(32))]
struct Texel {
    /// Pixel `(i, j)`.
    top: [f32; 3],
    /// Pixel `(i, j + 1)`.
    bottom: [f32; 3],
    /// [`Distribution2D::cell_pmf`] of cell `(i mod W, j)` (0 without a distribution).
    pmf: f32,
}

/// An image-based environment light.
#[derive(Clone, Debug)]
pub struct EnvmapEmitter {
    width: usize,
    height: usize,
    /// The cells' corners and densities, [`Texel`]s row-major over `(W + 1) × (H − 1)`.
    texels: Vec<Texel>,
    /// Multiplier of every pixel (Mitsuba's `scale`).
    pub scale: f32,
    /// Local → world rotation (linear part of `to_world`).
    pub to_world: Mat3,
    /// World → local.
    pub to_local: Mat3,
    distribution: Option<Distribution2D>,
    /// ∫ L dω over the sphere (scale included).
    integral: Rgb,
    /// The scene's bounding sphere (set when the scene is compiled).
    pub sphere: SceneSphere,
}

impl EnvmapEmitter {
    /// An environment from a `width × height` image (row-major, top row first), `scale` and
    /// `to_world`. Negative and non-finite pixel values are set to zero. Fails when the image
    /// is smaller than 1 × 2 or the pixel count does not match.
    pub fn new(
        width: usize,
        height: usize,
        pixels: Vec<Rgb>,
        scale: f32,
        to_world: Mat4,
    ) -> Result<Self, String> {
        if width < 1 || height < 2 {
            return Err(format!(
                "the environment map must be at least 1 × 2 pixels, not {width} × {height}"
            ));
        }
        if pixels.len() != width * height {
            return Err("the environment map's pixel count does not match its size".into());
        }
        if !scale.is_finite() || scale < 0.0 {
            return Err("'scale' must be finite and non-negative".into());
        }
        let pixels: Vec<Rgb> = pixels
            .into_iter()
            .map(|p| {
                let c = |x: f32| if x.is_finite() && x > 0.0 { x } else { 0.0 };
                Rgb::new(c(p.x), c(p.y), c(p.z))
            })
            .collect();
        let lin = Mat3::from_mat4(to_world);
        let inv = lin.inverse();
        let (to_world, to_local) = if inv.is_finite() {
            (lin, inv)
        } else {
            (Mat3::IDENTITY, Mat3::IDENTITY)
        };
        let mut e = Self {
            width,
            height,
            texels: Vec::new(),
            scale,
            to_world,
            to_local,
            distribution: None,
            integral: Rgb::ZERO,
            sphere: SceneSphere::default(),
        };
        e.build(&pixels);
        Ok(e)
    }

    fn build(&mut self, pixels: &[Rgb]) {
        let (w, h) = (self.width, self.height);
        let px = |i: usize, j: usize| pixels[j * w + i % w];
        let rows = h - 1;
        let dtheta = PI as f64 / rows as f64;
        let dphi = 2.0 * std::f64::consts::PI / w as f64;
        // Rows in parallel (a 2048 × 1024 map is 2 M cells); the integral is summed row by row
        // in order, so it does not depend on the thread count.
        let mut weights = vec![0.0f32; w * rows];
        let row_integrals: Vec<[f64; 3]> = weights
            .par_chunks_mut(w)
            .enumerate()
            .map(|(j, out)| {
                let (t0, t1) = (j as f64 * dtheta, (j + 1) as f64 * dtheta);
                let sin_c = ((j as f64 + 0.5) * dtheta).sin();
                let ia = dtheta * t0.cos() - (t1.sin() - t0.sin());
                let ic = (t1.sin() - t0.sin()) - dtheta * t1.cos();
                let mut integral = [0.0f64; 3];
                for (i, weight) in out.iter_mut().enumerate() {
                    let (a, b) = (px(i, j), px(i + 1, j));
                    let (c, d) = (px(i, j + 1), px(i + 1, j + 1));
                    let lum =
                        (luminance(a) + luminance(b) + luminance(c) + luminance(d)) as f64 / 4.0;
                    *weight = (lum * sin_c) as f32;
                    let top = (a + b) * 0.5;
                    let bottom = (c + d) * 0.5;
                    for k in 0..3 {
                        integral[k] += dphi / dtheta * (top[k] as f64 * ia + bottom[k] as f64 * ic);
                    }
                }
                integral
            })
            .collect();
        let mut integral = [0.0f64; 3];
        for r in &row_integrals {
            for k in 0..3 {
                integral[k] += r[k];
            }
        }
        self.distribution = Distribution2D::new(&weights, w, rows);
        let d = self.distribution.as_ref();
        let mut texels = crate::sampling::huge::vec_with(rows * (w + 1), |_| Texel::default());
        texels
            .par_chunks_mut(w + 1)
            .enumerate()
            .for_each(|(j, out)| {
                for (i, t) in out.iter_mut().enumerate() {
                    *t = Texel {
                        top: px(i, j).to_array(),
                        bottom: px(i, j + 1).to_array(),
                        pmf: d.map_or(0.0, |d| d.cell_pmf(i % w, j)),
                    };
                }
            });
        self.texels = texels;
        let s = self.scale as f64;
        self.integral = Rgb::new(
            (integral[0] * s) as f32,
            (integral[1] * s) as f32,
            (integral[2] * s) as f32,
        );
    }

    /// Image size (width, height).
    pub fn size(&self) -> (usize, usize) {
        (self.width, self.height)
    }

    /// ∫ L dω over the sphere.
    pub fn radiance_integral(&self) -> Rgb {
        self.integral
    }

    /// Mitsuba's (u, v) of a local direction (need not be unit), u in [0, 1).
    pub fn direction_to_uv(v: Vec3) -> Vec2 {
        let v = v.normalize_or_zero();
        let mut u = v.x.atan2(-v.z) * (0.5 / PI);
        u -= u.floor();
        Vec2::new(u, v.y.clamp(-1.0, 1.0).acos() / PI)
    }

    /// The local direction of (u, v) and sin θ.
    pub fn uv_to_direction(uv: Vec2) -> (Vec3, f32) {
        let (sin_t, cos_t) = (uv.y * PI).sin_cos();
        let (sin_p, cos_p) = (uv.x * 2.0 * PI).sin_cos();
        (Vec3::new(sin_p * sin_t, cos_t, -cos_p * sin_t), sin_t)
    }

    /// Grid coordinates (continuous, in `[0, W) × [0, H − 1]`) of texture coordinates `uv`.
    fn grid_of_uv(&self, uv: Vec2) -> Vec2 {
        let w = self.width as f32;
        let mut x = uv.x - 0.5 / w;
        x -= x.floor();
        Vec2::new(
            (x * w).clamp(0.0, w),
            (uv.y * (self.height - 1) as f32).clamp(0.0, (self.height - 1) as f32),
        )
    }

    /// The two records of the cell holding grid point `g` (the cell's corners and pmf) and the
    /// offsets of `g` within the cell.
    #[inline]
    fn cell(&self, g: Vec2) -> (&[Texel; 2], f32, f32) {
        let i = (g.x as usize).min(self.width - 1);
        let j = (g.y as usize).min(self.height - 2);
        let fx = (g.x - i as f32).clamp(0.0, 1.0);
        let fy = (g.y - j as f32).clamp(0.0, 1.0);
        let k = j * (self.width + 1) + i;
        let pair = self.texels[k..k + 2].try_into().expect("two records");
        (pair, fx, fy)
    }

    /// Bilinear interpolation within a cell (scale included).
    #[inline]
    fn interpolate(&self, t: &[Texel; 2], fx: f32, fy: f32) -> Rgb {
        let [a, b] = t;
        let top = Rgb::from(a.top) * (1.0 - fx) + Rgb::from(b.top) * fx;
        let bottom = Rgb::from(a.bottom) * (1.0 - fx) + Rgb::from(b.bottom) * fx;
        (top * (1.0 - fy) + bottom * fy) * self.scale
    }

    /// Bilinear lookup at grid point `g` (scale included).
    fn lookup(&self, g: Vec2) -> Rgb {
        let (t, fx, fy) = self.cell(g);
        self.interpolate(t, fx, fy)
    }

    /// Radiance arriving from world direction `dir` (pointing towards the environment).
    pub fn eval(&self, dir: Vec3) -> Rgb {
        let uv = Self::direction_to_uv(self.to_local * dir);
        self.lookup(self.grid_of_uv(uv))
    }

    /// Solid-angle density of a point of grid-area density `pdf_grid` at polar angle sin θ.
    fn solid_angle_pdf(&self, pdf_grid: f32, sin_theta: f32) -> f32 {
        if !(sin_theta > 1e-6) {
            return 0.0;
        }
        let cells = (self.width * (self.height - 1)) as f32;
        pdf_grid * cells / (2.0 * PI * PI * sin_theta)
    }

    /// Solid-angle density of [`Self::sample_direct`] for world direction `dir`.
    pub fn pdf_direct(&self, dir: Vec3) -> f32 {
        let Some(d) = &self.distribution else {
            return 0.0;
        };
        let v = (self.to_local * dir).normalize_or_zero();
        let sin_theta = (v.x * v.x + v.z * v.z).sqrt();
        let g = self.grid_of_uv(Self::direction_to_uv(v));
        // The record's pmf is `d.pdf(g)`, stored beside the texels the lookup reads.
        debug_assert_eq!(self.cell(g).0[0].pmf, d.pdf(g));
        self.solid_angle_pdf(self.cell(g).0[0].pmf, sin_theta)
    }

    /// A world direction towards the environment with its radiance and solid-angle density.
    fn sample_dir(&self, u: Vec2) -> Option<(Vec3, Rgb, f32)> {
        let d = self.distribution.as_ref()?;
        // The grid density comes with the sample: it is `d.pdf(g)` (g lies inside its cell).
        let (g, pdf_grid) = d.sample_touching(u, |x, y| self.prefetch_cell(x, y));
        let w = self.width as f32;
        let mut tu = (g.x + 0.5) / w;
        tu -= tu.floor();
        let uv = Vec2::new(tu, g.y / (self.height - 1) as f32);
        let (local, sin_theta) = Self::uv_to_direction(uv);
        let pdf = self.solid_angle_pdf(pdf_grid, sin_theta);
        let dir = (self.to_world * local).normalize_or_zero();
        if !(pdf > 0.0) || !pdf.is_finite() || dir == Vec3::ZERO {
            return None;
        }
        Some((dir, self.lookup(g), pdf))
    }

    /// Starts loading the records of grid cell (`x`, `y`) (see [`Self::cell`]).
    #[inline]
    fn prefetch_cell(&self, x: usize, y: usize) {
        let k = y * (self.width + 1) + x;
        prefetch(&self.texels[k]);
        prefetch(&self.texels[k + 1]);
    }

    /// Starts loading what [`Self::sample_direct`] will read for the same `u` (its alias slot
    /// and the slot's own cell), so that a caller who knows `u` early can overlap those cache
    /// misses with other work. A hint only.
    #[inline]
    pub fn prefetch_direct(&self, u: Vec2) {
        if let Some(d) = &self.distribution {
            d.prefetch(u, |x, y| self.prefetch_cell(x, y));
        }
    }

    /// Direct-light sample by importance (luminance × sin θ); weight `L/pdf`.
    pub fn sample_direct(&self, u: Vec2) -> Option<DirectSample> {
        let (dir, radiance, pdf) = self.sample_dir(u)?;
        Some(DirectSample::infinite(dir, radiance, pdf))
    }

    /// An emitted ray entering the scene through the bounding disc; weight `L·πR²/pdf_dir`.
    pub fn sample_emission(&self, u_pos: Vec2, u_dir: Vec2) -> Option<EmissionSample> {
        let (towards_light, radiance, pdf) = self.sample_dir(u_dir)?;
        Some(self.sphere.emission(towards_light, radiance, pdf, u_pos))
    }

    /// Power through the bounding disc: πR²·∫ L dω.
    pub fn power(&self) -> Rgb {
        self.integral * self.sphere.disc_area()
    }
}
