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
//! conditional within a row, Pharr et al., *PBRT* 3rd ed. §13.6.7 and §14.2.4) picks a point in
//! (u, v); the solid-angle density is `p(u, v) / (2π² sin θ)`. A cell where all four corners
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
use std::f32::consts::PI;

/// An image-based environment light.
#[derive(Clone, Debug)]
pub struct EnvmapEmitter {
    width: usize,
    height: usize,
    /// Row-major pixels (top row first), non-negative and finite.
    pixels: Vec<Rgb>,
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
            pixels,
            scale,
            to_world,
            to_local,
            distribution: None,
            integral: Rgb::ZERO,
            sphere: SceneSphere::default(),
        };
        e.build();
        Ok(e)
    }

    fn px(&self, i: usize, j: usize) -> Rgb {
        self.pixels[j * self.width + i % self.width]
    }

    fn build(&mut self) {
        let (w, h) = (self.width, self.height);
        let rows = h - 1;
        let dtheta = PI as f64 / rows as f64;
        let dphi = 2.0 * std::f64::consts::PI / w as f64;
        let mut weights = Vec::with_capacity(w * rows);
        let mut integral = [0.0f64; 3];
        for j in 0..rows {
            let (t0, t1) = (j as f64 * dtheta, (j + 1) as f64 * dtheta);
            let sin_c = ((j as f64 + 0.5) * dtheta).sin();
            let ia = dtheta * t0.cos() - (t1.sin() - t0.sin());
            let ic = (t1.sin() - t0.sin()) - dtheta * t1.cos();
            for i in 0..w {
                let (a, b) = (self.px(i, j), self.px(i + 1, j));
                let (c, d) = (self.px(i, j + 1), self.px(i + 1, j + 1));
                let lum = (luminance(a) + luminance(b) + luminance(c) + luminance(d)) as f64 / 4.0;
                weights.push((lum * sin_c) as f32);
                let top = (a + b) * 0.5;
                let bottom = (c + d) * 0.5;
                for k in 0..3 {
                    integral[k] += dphi / dtheta * (top[k] as f64 * ia + bottom[k] as f64 * ic);
                }
            }
        }
        self.distribution = Distribution2D::new(&weights, w, rows);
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

    /// Bilinear lookup at grid point `g` (scale included).
    fn lookup(&self, g: Vec2) -> Rgb {
        let i = (g.x as usize).min(self.width - 1);
        let j = (g.y as usize).min(self.height - 2);
        let fx = (g.x - i as f32).clamp(0.0, 1.0);
        let fy = (g.y - j as f32).clamp(0.0, 1.0);
        let top = self.px(i, j) * (1.0 - fx) + self.px(i + 1, j) * fx;
        let bottom = self.px(i, j + 1) * (1.0 - fx) + self.px(i + 1, j + 1) * fx;
        (top * (1.0 - fy) + bottom * fy) * self.scale
    }

    /// Radiance arriving from world direction `dir` (pointing towards the environment).
    pub fn eval(&self, dir: Vec3) -> Rgb {
        let uv = Self::direction_to_uv(self.to_local * dir);
        self.lookup(self.grid_of_uv(uv))
    }

    /// Density of grid point `g` converted to solid angle at polar angle sin θ.
    fn pdf_of_grid(&self, g: Vec2, sin_theta: f32) -> f32 {
        let Some(d) = &self.distribution else {
            return 0.0;
        };
        if !(sin_theta > 1e-6) {
            return 0.0;
        }
        let cells = (self.width * (self.height - 1)) as f32;
        d.pdf(g) * cells / (2.0 * PI * PI * sin_theta)
    }

    /// Solid-angle density of [`Self::sample_direct`] for world direction `dir`.
    pub fn pdf_direct(&self, dir: Vec3) -> f32 {
        let v = (self.to_local * dir).normalize_or_zero();
        let sin_theta = (v.x * v.x + v.z * v.z).sqrt();
        let g = self.grid_of_uv(Self::direction_to_uv(v));
        self.pdf_of_grid(g, sin_theta)
    }

    /// A world direction towards the environment with its radiance and solid-angle density.
    fn sample_dir(&self, u: Vec2) -> Option<(Vec3, Rgb, f32)> {
        let d = self.distribution.as_ref()?;
        let (g, _) = d.sample(u);
        let w = self.width as f32;
        let mut tu = (g.x + 0.5) / w;
        tu -= tu.floor();
        let uv = Vec2::new(tu, g.y / (self.height - 1) as f32);
        let (local, sin_theta) = Self::uv_to_direction(uv);
        let pdf = self.pdf_of_grid(g, sin_theta);
        let dir = (self.to_world * local).normalize_or_zero();
        if !(pdf > 0.0) || !pdf.is_finite() || dir == Vec3::ZERO {
            return None;
        }
        Some((dir, self.lookup(g), pdf))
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
