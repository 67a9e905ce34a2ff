//! Thin dielectric sheet (Mitsuba `thindielectric`, `src/bsdfs/thindielectric.cpp`): a slab so
//! thin that light leaves it where it entered, either reflected or straight through.
//!
//! With R₀ = F(|cos θo|, η) the Fresnel reflectance of one interface, summing the geometric series
//! of inter-reflections gives R = R₀ + (1 − R₀)² R₀ / (1 − R₀²) and T = 1 − R. `sample` reflects
//! (wi = mirror of wo, weight `specular_reflectance`, pdf R) when u_lobe < R and otherwise passes
//! straight through (wi = −wo, weight `specular_transmittance`, pdf T). Both lobes are deltas, the
//! relative index crossed is 1, and the model is the same from both sides.

use super::fresnel::fresnel_dielectric;
use super::{BsdfSample, reflect_z};
use crate::math::{Vec2, Vec3};
use crate::texture::Texture;

/// Mitsuba's thin dielectric.
#[derive(Clone, Debug)]
pub struct ThinDielectric {
    /// Relative index of refraction, interior over exterior.
    pub eta: f32,
    /// Factor on the reflected lobe (textured).
    pub specular_reflectance: Texture,
    /// Factor on the transmitted lobe (textured).
    pub specular_transmittance: Texture,
}

impl ThinDielectric {
    /// Total reflectance R of the sheet for a direction at cosine `cos_theta`.
    pub fn reflectance(&self, cos_theta: f32) -> f32 {
        let r0 = fresnel_dielectric(cos_theta.abs(), self.eta).reflectance;
        let t0 = 1.0 - r0;
        if t0 > 0.0 {
            r0 + t0 * t0 * r0 / (1.0 - r0 * r0)
        } else {
            r0
        }
    }

    /// Reflection with probability R, straight transmission otherwise.
    pub fn sample(&self, uv: Vec2, wo: Vec3, u_lobe: f32) -> Option<BsdfSample> {
        if !wo.is_finite() || !(self.eta > 0.0) {
            return None;
        }
        let r = self.reflectance(wo.z);
        if u_lobe < r {
            Some(BsdfSample {
                wi: reflect_z(wo),
                weight: self.specular_reflectance.eval(uv),
                pdf: r,
                is_delta: true,
                eta: 1.0,
            })
        } else {
            let t = 1.0 - r;
            (t > 0.0).then(|| BsdfSample {
                wi: -wo,
                weight: self.specular_transmittance.eval(uv),
                pdf: t,
                is_delta: true,
                eta: 1.0,
            })
        }
    }
}
