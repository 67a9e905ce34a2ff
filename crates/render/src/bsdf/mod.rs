//! BSDFs: a closed set of models dispatched by `match`, evaluated in the local shading frame
//! (normal = +z).
//!
//! Conventions (pbrt's, stated once): `wo` points towards the camera side of the path (where
//! radiance leaves), `wi` towards the light side (where it arrives); both point away from the
//! surface. `eval` returns the BSDF value f(wo, wi) *without* the cosine; `sample` returns the
//! weight f·|cos θi| / pdf. Densities are per unit solid angle. Delta lobes (smooth conductor and
//! dielectric) evaluate to zero and are reached only by sampling.
//!
//! `two_sided` mirrors Mitsuba's `twosided` plugin: a query from below the surface is answered
//! by flipping both directions to the upper side. A one-sided reflective model is black from
//! below, as in Mitsuba.

pub mod conductor;
pub mod dielectric;
pub mod diffuse;
pub mod fresnel;
pub mod microfacet;
pub mod rough_conductor;

use crate::math::{Rgb, Vec2, Vec3};

pub use conductor::Conductor;
pub use dielectric::Dielectric;
pub use diffuse::Diffuse;
pub use microfacet::MicrofacetDistribution;
pub use rough_conductor::RoughConductor;

/// Whether a path carries radiance (camera paths) or importance (light paths). Only refraction
/// treats them differently (the η² factor of non-symmetric scattering, Veach 1997 §5.2).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TransportMode {
    Radiance,
    Importance,
}

/// The result of sampling a BSDF.
#[derive(Clone, Copy, Debug)]
pub struct BsdfSample {
    /// Sampled direction, local shading frame.
    pub wi: Vec3,
    /// f(wo, wi)·|cos θi| / pdf (for delta lobes: the lobe's weight, pdf taken as the lobe's
    /// selection probability).
    pub weight: Rgb,
    /// Solid-angle density of `wi`; for a delta lobe the probability of having chosen it.
    pub pdf: f32,
    /// Whether `wi` came from a delta lobe.
    pub is_delta: bool,
    /// Relative index of refraction crossed (η_transmitted / η_incident); 1 for reflection.
    pub eta: f32,
}

/// The scattering model, without the side handling.
#[derive(Clone, Debug)]
pub enum BsdfModel {
    Diffuse(Diffuse),
    Conductor(Conductor),
    RoughConductor(RoughConductor),
    Dielectric(Dielectric),
}

/// A BSDF as attached to a shape.
#[derive(Clone, Debug)]
pub struct Bsdf {
    pub model: BsdfModel,
    /// Mitsuba's `twosided` wrapper.
    pub two_sided: bool,
}

impl Bsdf {
    pub fn new(model: BsdfModel) -> Self {
        Self {
            model,
            two_sided: false,
        }
    }

    /// Flips a below-surface query to the upper side for two-sided BSDFs.
    #[inline]
    fn side(&self, wo: Vec3) -> f32 {
        if self.two_sided && wo.z < 0.0 {
            -1.0
        } else {
            1.0
        }
    }

    /// f(wo, wi) without the cosine; zero for delta lobes.
    pub fn eval(&self, wo: Vec3, wi: Vec3, mode: TransportMode) -> Rgb {
        let s = self.side(wo);
        let (wo, wi) = (flip_z(wo, s), flip_z(wi, s));
        match &self.model {
            BsdfModel::Diffuse(b) => b.eval(wo, wi),
            BsdfModel::Conductor(_) => Rgb::ZERO,
            BsdfModel::RoughConductor(b) => b.eval(wo, wi),
            BsdfModel::Dielectric(b) => b.eval(wo, wi, mode),
        }
    }

    /// Solid-angle density with which `sample` produces `wi` (non-delta part only).
    pub fn pdf_solid_angle(&self, wo: Vec3, wi: Vec3) -> f32 {
        let s = self.side(wo);
        let (wo, wi) = (flip_z(wo, s), flip_z(wi, s));
        match &self.model {
            BsdfModel::Diffuse(b) => b.pdf_solid_angle(wo, wi),
            BsdfModel::Conductor(_) => 0.0,
            BsdfModel::RoughConductor(b) => b.pdf_solid_angle(wo, wi),
            BsdfModel::Dielectric(b) => b.pdf_solid_angle(wo, wi),
        }
    }

    /// Samples `wi` given `wo` from uniform numbers (`u_lobe` picks a lobe, `u` the direction).
    pub fn sample(
        &self,
        wo: Vec3,
        u_lobe: f32,
        u: Vec2,
        mode: TransportMode,
    ) -> Option<BsdfSample> {
        let s = self.side(wo);
        let wo = flip_z(wo, s);
        let mut bs = match &self.model {
            BsdfModel::Diffuse(b) => b.sample(wo, u),
            BsdfModel::Conductor(b) => b.sample(wo),
            BsdfModel::RoughConductor(b) => b.sample(wo, u),
            BsdfModel::Dielectric(b) => b.sample(wo, u_lobe, mode),
        }?;
        bs.wi = flip_z(bs.wi, s);
        Some(bs)
    }

    /// True when every lobe is a Dirac delta (no point in light sampling or virtual lights here).
    pub fn is_delta(&self) -> bool {
        matches!(
            self.model,
            BsdfModel::Conductor(_) | BsdfModel::Dielectric(_)
        )
    }

    /// Diffuse albedo of the model (zero for models without a diffuse lobe); used for the classic
    /// diffuse-only VPL emission.
    pub fn diffuse_reflectance(&self) -> Rgb {
        match &self.model {
            BsdfModel::Diffuse(b) => b.reflectance,
            _ => Rgb::ZERO,
        }
    }
}

#[inline]
fn flip_z(v: Vec3, s: f32) -> Vec3 {
    Vec3::new(v.x, v.y, v.z * s)
}
