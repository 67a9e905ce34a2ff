//! Smooth dielectric interface (Mitsuba `dielectric`, `src/bsdfs/dielectric.cpp`): delta
//! reflection and refraction chosen by the Fresnel reflectance.
//!
//! With F the exact unpolarised Fresnel reflectance ([`fresnel_dielectric`]) at cos θo (wo.z > 0
//! is outside, where the relative index is `eta` = interior/exterior; from inside it is 1/`eta`),
//! `sample` reflects when `u_lobe < F` (pdf F, weight `specular_reflectance`) and refracts
//! otherwise (pdf 1 − F, weight `specular_transmittance`), so the expected weight is
//! F·R + (1 − F)·T. Refraction follows Snell's law, wi = (−wo.x·η_i/η_t, −wo.y·η_i/η_t, cos θt)
//! with cos θt on the other side; under total internal reflection F = 1 and only reflection
//! occurs. In [`TransportMode::Radiance`] the refraction weight is multiplied by (η_i/η_t)², the
//! radiance compression of non-symmetric scattering (Veach 1997, §5.2), as Mitsuba does
//! (`factor = eta_ti` squared); in [`TransportMode::Importance`] it is not. `BsdfSample::eta` is
//! η_t/η_i (Mitsuba's `eta_it`) for refraction and 1 for reflection.
//!
//! Only one deviation: Mitsuba picks reflection when `u_lobe <= F`; we use `<`, so an index-matched
//! interface (F = 0) never selects a zero-probability lobe. The two differ on a set of measure
//! zero.

use super::fresnel::fresnel_dielectric;
use super::{BsdfSample, TransportMode};
use crate::math::{Rgb, Vec2, Vec3};
use crate::texture::Texture;

/// Smooth dielectric boundary; `eta` = interior IOR / exterior IOR.
#[derive(Clone, Debug)]
pub struct Dielectric {
    /// Relative index of refraction, interior over exterior.
    pub eta: f32,
    /// Factor on the reflected lobe (1 for physical realism; textured).
    pub specular_reflectance: Texture,
    /// Factor on the transmitted lobe (1 for physical realism; textured).
    pub specular_transmittance: Texture,
}

impl Dielectric {
    /// Zero: both lobes are Dirac deltas.
    pub fn eval(&self, wo: Vec3, wi: Vec3, mode: TransportMode) -> Rgb {
        let _ = (wo, wi, mode);
        Rgb::ZERO
    }

    /// Zero: both lobes are Dirac deltas.
    pub fn pdf_solid_angle(&self, wo: Vec3, wi: Vec3) -> f32 {
        let _ = (wo, wi);
        0.0
    }

    /// The Fresnel reflectance this interface shows to `wo` (wo.z > 0: from outside).
    pub fn reflectance(&self, wo: Vec3) -> f32 {
        fresnel_dielectric(wo.z, self.eta).reflectance
    }

    /// Chooses reflection (probability F) or refraction (1 − F) with `u_lobe`; see the module
    /// documentation for the weights. `None` for a non-finite `wo` or an invalid `eta`.
    pub fn sample(
        &self,
        uv: Vec2,
        wo: Vec3,
        u_lobe: f32,
        mode: TransportMode,
    ) -> Option<BsdfSample> {
        if !wo.is_finite() || !(self.eta > 0.0) || !self.eta.is_finite() {
            return None;
        }
        let fr = fresnel_dielectric(wo.z, self.eta);
        let r = fr.reflectance;
        if u_lobe < r {
            Some(BsdfSample {
                wi: Vec3::new(-wo.x, -wo.y, wo.z),
                weight: self.specular_reflectance.eval(uv),
                pdf: r,
                is_delta: true,
                eta: 1.0,
            })
        } else {
            let t = 1.0 - r;
            if !(t > 0.0) {
                return None;
            }
            let wi = Vec3::new(-fr.eta_ti * wo.x, -fr.eta_ti * wo.y, fr.cos_theta_t);
            let scale = match mode {
                TransportMode::Radiance => fr.eta_ti * fr.eta_ti,
                TransportMode::Importance => 1.0,
            };
            Some(BsdfSample {
                wi,
                weight: self.specular_transmittance.eval(uv) * scale,
                pdf: t,
                is_delta: true,
                eta: fr.eta_it,
            })
        }
    }
}
