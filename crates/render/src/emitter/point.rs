//! Mitsuba's `point` emitter: an isotropic point light of radiant intensity `I` (W/sr).
//!
//! Seen from a point at distance d it delivers irradiance `I/d²` (normal incidence); it emits
//! uniformly over the sphere, so emission samples use a uniform direction (pdf 1/4π) and carry
//! the weight `4π·I`, the total power.

use super::{DirectSample, DirectTarget, EmissionSample};
use crate::math::{Rgb, Vec2, Vec3};
use crate::sampling::warp::{UNIFORM_SPHERE_PDF_SOLID_ANGLE, square_to_uniform_sphere};
use std::f32::consts::PI;

/// An isotropic point light.
#[derive(Clone, Debug)]
pub struct PointEmitter {
    /// World-space position.
    pub position: Vec3,
    /// Radiant intensity (W/sr, per RGB channel).
    pub intensity: Rgb,
}

impl PointEmitter {
    /// Direct-light sample from `ref_p`: weight `I/d²`, delta.
    pub fn sample_direct(&self, ref_p: Vec3) -> Option<DirectSample> {
        let d = self.position - ref_p;
        let dist2 = d.length_squared();
        if !(dist2 > 0.0) || !dist2.is_finite() {
            return None;
        }
        let dist = dist2.sqrt();
        Some(DirectSample {
            dir: d / dist,
            dist,
            p: self.position,
            n: Vec3::ZERO,
            weight: self.intensity / dist2,
            pdf: 1.0,
            is_delta: true,
            target: DirectTarget::Point,
        })
    }

    /// An emitted ray in a uniform direction; weight `4π·I`.
    pub fn sample_emission(&self, u_dir: Vec2) -> Option<EmissionSample> {
        Some(EmissionSample {
            origin: self.position,
            surface_normal: None,
            dir: square_to_uniform_sphere(u_dir),
            weight: self.intensity * (4.0 * PI),
            pdf_pos: 1.0,
            pdf_dir: UNIFORM_SPHERE_PDF_SOLID_ANGLE,
        })
    }

    /// Total power Φ = 4π·I.
    pub fn power(&self) -> Rgb {
        4.0 * PI * self.intensity
    }
}
