//! Smooth plastic (Mitsuba `plastic`, `src/bsdfs/plastic.cpp`): a diffuse base under a smooth
//! dielectric coating (Weidlich & Wilkie 2007, "Arbitrarily layered micro-facet surfaces", in
//! Mitsuba's simplified form).
//!
//! With η = int_ior/ext_ior, F(μ) the dielectric Fresnel reflectance, ρ the base reflectance and
//! F_dr,int = F_dr(1/η) the diffuse Fresnel reflectance of the coating seen from inside
//! ([`fresnel_diffuse_reflectance`]):
//! * coating: a delta reflection with weight F(cos θo)·specular_reflectance (sampled only);
//! * base: f(wo, wi) = ρ' (1 − F(cos θo))(1 − F(cos θi)) / (η² π) with ρ' = ρ / (1 − F_dr,int)
//!   or, with `nonlinear`, ρ' = ρ / (1 − ρ·F_dr,int) (internal inter-reflections that darken and
//!   saturate the colour);
//! * lobe choice: with the sampling weight s = mean(specular)/(mean(diffuse) + mean(specular)),
//!   P(coating) = F(cos θo)·s / (F(cos θo)·s + (1 − F(cos θo))(1 − s)); the base is sampled
//!   cosine-weighted, so pdf(wi) = (1 − P(coating))·cos θi/π.
//!
//! One-sided: black for wo or wi below the surface.

use super::fresnel::{fresnel_dielectric, fresnel_diffuse_reflectance};
use super::{BsdfSample, reflect_z};
use crate::math::{Rgb, Vec2, Vec3};
use crate::sampling::warp::{cosine_hemisphere_pdf_solid_angle, square_to_cosine_hemisphere};
use crate::texture::Texture;
use std::f32::consts::FRAC_1_PI;

/// Mitsuba's smooth plastic.
#[derive(Clone, Debug)]
pub struct Plastic {
    /// Relative index of refraction of the coating, interior over exterior.
    pub eta: f32,
    /// Base-layer reflectance ρ (textured).
    pub diffuse_reflectance: Texture,
    /// Factor on the coating's reflection (1 for physical realism; textured).
    pub specular_reflectance: Texture,
    /// Mitsuba's `nonlinear`: account for the colour shift of internal scattering.
    pub nonlinear: bool,
    fdr_int: f32,
    specular_sampling_weight: f32,
}

impl Plastic {
    /// A plastic; derives F_dr,int and the lobe-sampling weight from the parameters.
    pub fn new(
        eta: f32,
        diffuse_reflectance: Texture,
        specular_reflectance: Texture,
        nonlinear: bool,
    ) -> Self {
        let fdr_int = fresnel_diffuse_reflectance(1.0 / eta);
        let (d, s) = (diffuse_reflectance.mean(), specular_reflectance.mean());
        let w = s / (d + s);
        Self {
            eta,
            diffuse_reflectance,
            specular_reflectance,
            nonlinear,
            fdr_int,
            specular_sampling_weight: if w.is_finite() { w } else { 0.5 },
        }
    }

    /// F_dr(1/η), the coating's diffuse reflectance from inside.
    pub fn internal_reflectance(&self) -> f32 {
        self.fdr_int
    }

    fn prob_coating(&self, f_o: f32) -> f32 {
        let s = self.specular_sampling_weight;
        let ps = f_o * s;
        let pd = (1.0 - f_o) * (1.0 - s);
        if ps + pd > 0.0 { ps / (ps + pd) } else { 0.0 }
    }

    fn base(&self, uv: Vec2) -> Rgb {
        let rho = self.diffuse_reflectance.eval(uv);
        let denom = if self.nonlinear {
            Rgb::ONE - rho * self.fdr_int
        } else {
            Rgb::splat(1.0 - self.fdr_int)
        };
        rho / denom
    }

    /// f(wo, wi) without the cosine: the base layer (the coating is a delta lobe).
    pub fn eval(&self, uv: Vec2, wo: Vec3, wi: Vec3) -> Rgb {
        if !(wo.z > 0.0 && wi.z > 0.0) {
            return Rgb::ZERO;
        }
        let f_o = fresnel_dielectric(wo.z, self.eta).reflectance;
        let f_i = fresnel_dielectric(wi.z, self.eta).reflectance;
        let v = self.base(uv) * ((1.0 - f_o) * (1.0 - f_i) * FRAC_1_PI / (self.eta * self.eta));
        if v.is_finite() { v } else { Rgb::ZERO }
    }

    /// Solid-angle density of the base-layer samples.
    pub fn pdf_solid_angle(&self, uv: Vec2, wo: Vec3, wi: Vec3) -> f32 {
        let _ = uv;
        if !(wo.z > 0.0 && wi.z > 0.0) {
            return 0.0;
        }
        let f_o = fresnel_dielectric(wo.z, self.eta).reflectance;
        (1.0 - self.prob_coating(f_o)) * cosine_hemisphere_pdf_solid_angle(wi)
    }

    /// The coating's mirror direction (probability P(coating)) or a cosine-weighted base sample.
    pub fn sample(&self, uv: Vec2, wo: Vec3, u_lobe: f32, u: Vec2) -> Option<BsdfSample> {
        if !(wo.z > 0.0) || !wo.is_finite() {
            return None;
        }
        let f_o = fresnel_dielectric(wo.z, self.eta).reflectance;
        let pc = self.prob_coating(f_o);
        if u_lobe < pc {
            return Some(BsdfSample {
                wi: reflect_z(wo),
                weight: self.specular_reflectance.eval(uv) * (f_o / pc),
                pdf: pc,
                is_delta: true,
                eta: 1.0,
            });
        }
        let wi = square_to_cosine_hemisphere(u);
        let pdf = (1.0 - pc) * cosine_hemisphere_pdf_solid_angle(wi);
        if !(pdf > 0.0 && wi.z > 0.0) {
            return None;
        }
        BsdfSample::reflection(wi, self.eval(uv, wo, wi), pdf)
    }
}
