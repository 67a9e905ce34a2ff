//! Rough conductor (Mitsuba `roughconductor`): microfacet reflection with conductor Fresnel.

use super::BsdfSample;
use super::MicrofacetDistribution;
use crate::math::{Rgb, Vec2, Vec3};

/// Microfacet metal; `alpha_u`, `alpha_v` are the roughnesses along the shading tangent and
/// bitangent (equal for isotropic).
#[derive(Clone, Debug)]
pub struct RoughConductor {
    pub distribution: MicrofacetDistribution,
    pub alpha_u: f32,
    pub alpha_v: f32,
    pub eta: Rgb,
    pub k: Rgb,
    pub specular_reflectance: Rgb,
    /// Sample visible normals (Mitsuba's `sample_visible`, default true).
    pub sample_visible: bool,
}

impl RoughConductor {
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
