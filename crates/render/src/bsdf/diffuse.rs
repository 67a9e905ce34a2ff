//! Lambertian reflection (Mitsuba `diffuse`).

use super::BsdfSample;
use crate::math::{Rgb, Vec2, Vec3};

/// Ideal diffuse reflector: f = ρ/π on the upper hemisphere.
#[derive(Clone, Debug)]
pub struct Diffuse {
    pub reflectance: Rgb,
}

impl Diffuse {
    pub fn eval(&self, wo: Vec3, wi: Vec3) -> Rgb {
        let _ = (wo, wi);
        todo!()
    }
    pub fn pdf_solid_angle(&self, wo: Vec3, wi: Vec3) -> f32 {
        let _ = (wo, wi);
        todo!()
    }
    pub fn sample(&self, wo: Vec3, u: Vec2) -> Option<BsdfSample> {
        let _ = (wo, u);
        todo!()
    }
}
