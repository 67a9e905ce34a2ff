//! Smooth conductor (Mitsuba `conductor`, `src/bsdfs/conductor.cpp`): a delta reflection weighted
//! by the conductor Fresnel term.
//!
//! For wo above the surface, wi = (−wo.x, −wo.y, wo.z) with weight
//! `specular_reflectance · F_conductor(cos θo, η + iκ)` ([`fresnel_conductor_rgb`], exact complex
//! Fresnel, unpolarised), pdf 1 (the only lobe) and `is_delta`. From below it is black (one-sided,
//! as in Mitsuba). `eta = 0, k = 1` (Mitsuba's `none` material) is a perfect mirror, F = 1.

use super::BsdfSample;
use super::fresnel::fresnel_conductor_rgb;
use crate::math::{Rgb, Vec2, Vec3};
use crate::texture::Texture;

/// Perfectly smooth metal with complex index of refraction η + iκ (per RGB channel).
#[derive(Clone, Debug)]
pub struct Conductor {
    /// Real part η of the relative index of refraction.
    pub eta: Rgb,
    /// Imaginary part κ (absorption) of the relative index of refraction.
    pub k: Rgb,
    /// Factor on the reflectance (1 for physical realism; textured).
    pub specular_reflectance: Texture,
}

impl Conductor {
    /// The mirror direction with weight F·specular_reflectance; `None` from below the surface.
    pub fn sample(&self, uv: Vec2, wo: Vec3) -> Option<BsdfSample> {
        if !(wo.z > 0.0) || !wo.is_finite() {
            return None;
        }
        let f = fresnel_conductor_rgb(wo.z, self.eta, self.k);
        Some(BsdfSample {
            wi: Vec3::new(-wo.x, -wo.y, wo.z),
            weight: self.specular_reflectance.eval(uv) * f,
            pdf: 1.0,
            is_delta: true,
            eta: 1.0,
        })
    }
}
