//! Ward's anisotropic model (Ward 1992, "Measuring and Modeling Anisotropic Reflection"), as used
//! in many-light papers (tests: docs/algorithms.md §8.1). Not a Mitsuba 3 plugin.
//!
//! With h = normalize(wo + wi) and roughnesses α_x (tangent) and α_y (bitangent), for wo and wi
//! above the surface:
//! f = ρ_d/π + ρ_s · exp(−((h_x/α_x)² + (h_y/α_y)²)/h_z²) / (4π α_x α_y √(cos θo cos θi)).
//! Sampling (Walter 2005, "Notes on the Ward BRDF"): the specular lobe with probability
//! p_s = lum(ρ_s)/(lum(ρ_d) + lum(ρ_s)) draws h with the density
//! p_h(h) = exp(−tan²θ_h (cos²φ_h/α_x² + sin²φ_h/α_y²)) / (π α_x α_y cos³θ_h) — Gaussian slopes
//! (h_x/h_z, h_y/h_z), drawn exactly in normalised slope space — and reflects wo about it, so
//! pdf(wi) = p_h/(4 wo·h); the diffuse lobe is cosine-weighted. Samples below the surface are
//! discarded. The classic normalisation is reciprocal but not energy-bounded at grazing angles.

use super::BsdfSample;
use super::microfacet::half_vector;
use crate::math::{Rgb, Vec2, Vec3};
use crate::sampling::warp::{cosine_hemisphere_pdf_solid_angle, square_to_cosine_hemisphere};
use crate::texture::{Texture, luminance};
use std::f64::consts::PI;

/// Ward's anisotropic BRDF.
#[derive(Clone, Debug)]
pub struct Ward {
    /// Roughness along the tangent (local x), at least 10⁻⁴.
    pub alpha_u: f32,
    /// Roughness along the bitangent (local y), at least 10⁻⁴.
    pub alpha_v: f32,
    /// Diffuse reflectance ρ_d (textured).
    pub diffuse_reflectance: Texture,
    /// Specular reflectance ρ_s (textured).
    pub specular_reflectance: Texture,
}

impl Ward {
    fn alphas(&self) -> (f64, f64) {
        let c = |a: f32| if a >= 1e-4 { a as f64 } else { 1e-4 };
        (c(self.alpha_u), c(self.alpha_v))
    }

    /// The exponential term and its normalisation: p_h(h) (density of h per solid angle).
    fn p_h(&self, h: [f64; 3]) -> f64 {
        if !(h[2] > 0.0) {
            return 0.0;
        }
        let (ax, ay) = self.alphas();
        let e = ((h[0] / ax).powi(2) + (h[1] / ay).powi(2)) / (h[2] * h[2]);
        let v = (-e).exp() / (PI * ax * ay * h[2].powi(3));
        if v.is_finite() { v } else { 0.0 }
    }

    fn spec_prob(&self, uv: Vec2) -> f32 {
        let d = luminance(self.diffuse_reflectance.eval(uv)).max(0.0);
        let s = luminance(self.specular_reflectance.eval(uv)).max(0.0);
        if d + s > 0.0 { s / (d + s) } else { 0.5 }
    }

    /// f(wo, wi) without the cosine.
    pub fn eval(&self, uv: Vec2, wo: Vec3, wi: Vec3) -> Rgb {
        if !(wo.z > 0.0 && wi.z > 0.0) {
            return Rgb::ZERO;
        }
        let mut v = self.diffuse_reflectance.eval(uv) * std::f32::consts::FRAC_1_PI;
        if let Some(h) = half_vector(wo, wi) {
            // ρ_s e^{…}/(4π α_x α_y √(cos θo cos θi)) = ρ_s p_h h_z³ / (4 √(cos θo cos θi)).
            let s = self.p_h(h) * h[2].powi(3) / (4.0 * (wo.z as f64 * wi.z as f64).sqrt());
            if s.is_finite() {
                v += self.specular_reflectance.eval(uv) * s as f32;
            }
        }
        v
    }

    /// Solid-angle density of [`Ward::sample`].
    pub fn pdf_solid_angle(&self, uv: Vec2, wo: Vec3, wi: Vec3) -> f32 {
        if !(wo.z > 0.0 && wi.z > 0.0) {
            return 0.0;
        }
        let ps = self.spec_prob(uv) as f64;
        let mut spec = 0.0;
        if let Some(h) = half_vector(wo, wi) {
            let oh = wo.x as f64 * h[0] + wo.y as f64 * h[1] + wo.z as f64 * h[2];
            if oh > 0.0 {
                spec = self.p_h(h) / (4.0 * oh);
            }
        }
        let p = ps * spec + (1.0 - ps) * cosine_hemisphere_pdf_solid_angle(wi) as f64;
        if p.is_finite() { p as f32 } else { 0.0 }
    }

    /// The specular lobe (reflection about a Gaussian-slope half vector) or the diffuse lobe.
    pub fn sample(&self, uv: Vec2, wo: Vec3, u_lobe: f32, u: Vec2) -> Option<BsdfSample> {
        if !(wo.z > 0.0) || !wo.is_finite() {
            return None;
        }
        let wi = if u_lobe < self.spec_prob(uv) {
            let (ax, ay) = self.alphas();
            let r = (-(1.0 - u.x as f64).ln()).sqrt();
            let phi = 2.0 * PI * u.y as f64;
            let (sx, sy) = (ax * r * phi.cos(), ay * r * phi.sin());
            let l = (sx * sx + sy * sy + 1.0).sqrt();
            if !l.is_finite() {
                return None;
            }
            let h = [-sx / l, -sy / l, 1.0 / l];
            let o = [wo.x as f64, wo.y as f64, wo.z as f64];
            let oh = o[0] * h[0] + o[1] * h[1] + o[2] * h[2];
            Vec3::new(
                (2.0 * oh * h[0] - o[0]) as f32,
                (2.0 * oh * h[1] - o[1]) as f32,
                (2.0 * oh * h[2] - o[2]) as f32,
            )
        } else {
            square_to_cosine_hemisphere(u)
        };
        if !(wi.z > 0.0) {
            return None;
        }
        let pdf = self.pdf_solid_angle(uv, wo, wi);
        if !(pdf > 0.0) {
            return None;
        }
        BsdfSample::reflection(wi, self.eval(uv, wo, wi), pdf)
    }
}
