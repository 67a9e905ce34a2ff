//! Smooth dielectric interface (Mitsuba `dielectric`): delta reflection and refraction chosen by
//! the Fresnel reflectance.

use super::{BsdfSample, TransportMode};
use crate::math::{Rgb, Vec3};

/// Smooth dielectric boundary; `eta` = interior IOR / exterior IOR.
#[derive(Clone, Debug)]
pub struct Dielectric {
    pub eta: f32,
    pub specular_reflectance: Rgb,
    pub specular_transmittance: Rgb,
}

impl Dielectric {
    pub fn eval(&self, wo: Vec3, wi: Vec3, mode: TransportMode) -> Rgb {
        let _ = (wo, wi, mode);
        Rgb::ZERO
    }
    pub fn pdf_solid_angle(&self, wo: Vec3, wi: Vec3) -> f32 {
        let _ = (wo, wi);
        0.0
    }
    pub fn sample(&self, wo: Vec3, u_lobe: f32, mode: TransportMode) -> Option<BsdfSample> {
        let _ = (wo, u_lobe, mode);
        todo!()
    }
}
