//! Rough conductor (Mitsuba `roughconductor`, `src/bsdfs/roughconductor.cpp`): microfacet
//! reflection with conductor Fresnel (Walter, Marschner, Li, Torrance 2007, "Microfacet Models
//! for Refraction through Rough Surfaces", eq. 20).
//!
//! For wo and wi above the surface, with h = normalize(wo + wi):
//! f(wo, wi) = specular_reflectance · F(wo·h; η + iκ) · D(h) · G1(wo, h) G1(wi, h)
//!             / (4 cos θo cos θi),
//! and 0 when either cosine is ≤ 0 (one-sided, as in Mitsuba). D, G1 and the normal sampling are
//! in [`super::microfacet`]. Sampling draws a normal m (visible normals for GGX when
//! `sample_visible`, D(m) cos θm otherwise) and reflects wo about it; the Jacobian of the
//! reflection gives pdf(wi) = p(m) / (4 |wo·m|) (Walter 2007 eq. 14), and samples below the
//! surface are discarded (`None`), so ∫ pdf ≤ 1. Weights: F·G1(wi, m) for visible normals,
//! F·G·(wo·m)/(cos θo cos θm) otherwise (times specular_reflectance).

use super::BsdfSample;
use super::MicrofacetDistribution;
use super::fresnel::fresnel_conductor_rgb;
use super::microfacet::Microfacet;
use super::microfacet::{dot3, dv, half_vector};
use crate::math::{Rgb, Vec2, Vec3};
use crate::texture::Texture;

/// Microfacet metal; `alpha_u`, `alpha_v` are the roughnesses along the shading tangent and
/// bitangent (equal for isotropic), both textures as in Mitsuba 3 (scalar lookups).
#[derive(Clone, Debug)]
pub struct RoughConductor {
    /// The normal distribution function.
    pub distribution: MicrofacetDistribution,
    /// Roughness along the tangent (local x); clamped to ≥ 10⁻⁴ as in Mitsuba.
    pub alpha_u: Texture,
    /// Roughness along the bitangent (local y); clamped to ≥ 10⁻⁴ as in Mitsuba.
    pub alpha_v: Texture,
    /// Real part η of the relative index of refraction.
    pub eta: Rgb,
    /// Imaginary part κ of the relative index of refraction.
    pub k: Rgb,
    /// Factor on the reflectance (1 for physical realism; textured).
    pub specular_reflectance: Texture,
    /// Sample visible normals (Mitsuba's `sample_visible`, default true).
    pub sample_visible: bool,
}

#[inline]
fn finite_or_zero(c: Rgb) -> Rgb {
    if c.is_finite() { c } else { Rgb::ZERO }
}

impl RoughConductor {
    /// The microfacet distribution at texture coordinates `uv` (roughness clamped as in
    /// Mitsuba).
    #[inline]
    pub fn microfacet(&self, uv: Vec2) -> Microfacet {
        Microfacet::at_uv(
            self.distribution,
            &self.alpha_u,
            &self.alpha_v,
            self.sample_visible,
            uv,
        )
    }

    /// f(wo, wi) without the cosine (see the module documentation).
    pub fn eval(&self, uv: Vec2, wo: Vec3, wi: Vec3) -> Rgb {
        if !(wo.z > 0.0 && wi.z > 0.0) {
            return Rgb::ZERO;
        }
        let Some(h) = half_vector(wo, wi) else {
            return Rgb::ZERO;
        };
        let mf = self.microfacet(uv);
        let d = mf.d64(h);
        if d == 0.0 {
            return Rgb::ZERO;
        }
        let (o, i) = (dv(wo), dv(wi));
        let g = mf.g1_64(o, h) * mf.g1_64(i, h);
        let scalar = d * g / (4.0 * o[2] * i[2]);
        let f = fresnel_conductor_rgb(dot3(o, h) as f32, self.eta, self.k);
        finite_or_zero(self.specular_reflectance.eval(uv) * f * scalar as f32)
    }

    /// Solid-angle density with which [`RoughConductor::sample`] produces `wi`.
    pub fn pdf_solid_angle(&self, uv: Vec2, wo: Vec3, wi: Vec3) -> f32 {
        if !(wo.z > 0.0 && wi.z > 0.0) {
            return 0.0;
        }
        let Some(h) = half_vector(wo, wi) else {
            return 0.0;
        };
        let (o, i) = (dv(wo), dv(wi));
        let (oh, ih) = (dot3(o, h), dot3(i, h));
        if !(oh > 0.0 && ih > 0.0) {
            return 0.0;
        }
        let p = self.microfacet(uv).pdf_normal64(o, h) / (4.0 * oh);
        if p.is_finite() { p as f32 } else { 0.0 }
    }

    /// Samples a microfacet normal and reflects `wo` about it; `None` from below the surface or
    /// when the reflected direction goes below the surface.
    pub fn sample(&self, uv: Vec2, wo: Vec3, u: Vec2) -> Option<BsdfSample> {
        if !(wo.z > 0.0) || !wo.is_finite() {
            return None;
        }
        let mf = self.microfacet(uv);
        let o = dv(wo);
        let (m, pdf_m) = mf.sample_normal64(o, [u.x as f64, u.y as f64])?;
        let om = dot3(o, m);
        if !(om > 0.0) {
            return None;
        }
        let i = [
            2.0 * om * m[0] - o[0],
            2.0 * om * m[1] - o[1],
            2.0 * om * m[2] - o[2],
        ];
        if !(i[2] > 0.0) {
            return None;
        }
        let pdf = pdf_m / (4.0 * om);
        let g1_i = mf.g1_64(i, m);
        let scalar = if mf.samples_visible_normals() {
            g1_i
        } else {
            g1_i * mf.g1_64(o, m) * om / (o[2] * m[2])
        };
        let f = fresnel_conductor_rgb(om as f32, self.eta, self.k);
        let weight = self.specular_reflectance.eval(uv) * f * scalar as f32;
        let pdf = pdf as f32;
        let wi = Vec3::new(i[0] as f32, i[1] as f32, i[2] as f32);
        if !(pdf > 0.0) || !pdf.is_finite() || !weight.is_finite() || !(wi.z > 0.0) {
            return None;
        }
        Some(BsdfSample {
            wi,
            weight,
            pdf,
            is_delta: false,
            eta: 1.0,
        })
    }
}
