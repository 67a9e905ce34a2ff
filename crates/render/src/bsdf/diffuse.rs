//! Lambertian reflection (Mitsuba `diffuse`, `src/bsdfs/diffuse.cpp`).
//!
//! f(wo, wi) = ρ/π when both directions are above the surface (cos θo > 0 and cos θi > 0), else
//! 0; `wi` is drawn cosine-weighted (Malley's method, [`square_to_cosine_hemisphere`]) so the
//! sample weight f·cos θi / pdf is ρ exactly.

use super::BsdfSample;
use crate::math::{Rgb, Vec2, Vec3};
use crate::sampling::warp::{cosine_hemisphere_pdf_solid_angle, square_to_cosine_hemisphere};
use crate::texture::Texture;
use std::f32::consts::FRAC_1_PI;

/// Ideal diffuse reflector: f = ρ/π on the upper hemisphere.
#[derive(Clone, Debug)]
pub struct Diffuse {
    /// Albedo ρ per RGB channel (textured).
    pub reflectance: Texture,
}

impl Diffuse {
    /// f(wo, wi) without the cosine: ρ/π when both directions are above the surface.
    pub fn eval(&self, uv: Vec2, wo: Vec3, wi: Vec3) -> Rgb {
        if wo.z > 0.0 && wi.z > 0.0 {
            self.reflectance.eval(uv) * FRAC_1_PI
        } else {
            Rgb::ZERO
        }
    }

    /// Solid-angle density of [`Diffuse::sample`]: cos θi/π for wo, wi above the surface.
    pub fn pdf_solid_angle(&self, wo: Vec3, wi: Vec3) -> f32 {
        if wo.z > 0.0 {
            cosine_hemisphere_pdf_solid_angle(wi)
        } else {
            0.0
        }
    }

    /// Cosine-weighted `wi`; weight ρ. `None` from below the surface or on a grazing draw.
    pub fn sample(&self, uv: Vec2, wo: Vec3, u: Vec2) -> Option<BsdfSample> {
        if !(wo.z > 0.0) {
            return None;
        }
        let wi = square_to_cosine_hemisphere(u);
        let pdf = cosine_hemisphere_pdf_solid_angle(wi);
        if !(pdf > 0.0) {
            return None;
        }
        Some(BsdfSample {
            wi,
            weight: self.reflectance.eval(uv),
            pdf,
            is_delta: false,
            eta: 1.0,
        })
    }
}
