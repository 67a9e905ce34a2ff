//! Rough dielectric interface (Mitsuba `roughdielectric`, `src/bsdfs/roughdielectric.cpp`):
//! microfacet reflection and refraction (Walter, Marschner, Li, Torrance 2007, "Microfacet Models
//! for Refraction through Rough Surfaces").
//!
//! η = int_ior/ext_ior; for a query from outside (cos θo > 0) the relative index in the direction
//! of travel is η, from inside 1/η (written η' below). With the generalised half vector
//! h = ±normalize(wo + wi) for reflection and ±normalize(wo + η' wi) for refraction (Walter eq. 16),
//! oriented to the upper hemisphere, F = F(wo·h) the dielectric Fresnel reflectance, D and the
//! separable Smith G of [`super::microfacet`]:
//! * reflection (wo, wi on the same side): f = R·F D G / (4 |cos θo| |cos θi|) (eq. 20);
//! * refraction: f = T·(1 − F) D G η'² |wo·h| |wi·h| / (|cos θo| |cos θi| (wo·h + η' wi·h)²)
//!   (eq. 21), times 1/η'² for radiance transport (Mitsuba's `scale`; Veach 1997 §5.2), times 1
//!   for importance;
//! * both need wo·h and wi·h on the sides of their directions (the facet is seen from the front).
//!
//! Sampling draws a microfacet normal (upper hemisphere) for wo, negated when it is below (as
//! Mitsuba's `mulsign(wi, cos θi)`, so the normals visible from −wo are the ones wo sees from
//! below), chooses reflection with
//! probability F and refraction otherwise, and the density is p(h)·F·|∂h/∂wi| with
//! |∂h/∂wi| = 1/(4|wi·h|) for reflection (eq. 14) and η'²|wi·h|/(wo·h + η' wi·h)² for refraction
//! (eq. 17); pdf(wo, wi) re-derives h from the two directions. The weight is f·|cos θi|/pdf.
//! R and T are `specular_reflectance` and `specular_transmittance`.

use super::fresnel::fresnel_dielectric;
use super::microfacet::{Microfacet, MicrofacetDistribution};
use super::microfacet::{dot3, dv};
use super::{BsdfSample, TransportMode};
use crate::math::{Rgb, Vec2, Vec3};
use crate::texture::Texture;

/// Mitsuba's rough dielectric.
#[derive(Clone, Debug)]
pub struct RoughDielectric {
    /// The normal distribution function.
    pub distribution: MicrofacetDistribution,
    /// Roughness along the tangent (local x), a texture as in Mitsuba 3.
    pub alpha_u: Texture,
    /// Roughness along the bitangent (local y), a texture as in Mitsuba 3.
    pub alpha_v: Texture,
    /// Sample visible normals (Mitsuba's `sample_visible`, default true).
    pub sample_visible: bool,
    /// Relative index of refraction, interior over exterior.
    pub eta: f32,
    /// Factor on reflection (textured).
    pub specular_reflectance: Texture,
    /// Factor on refraction (textured).
    pub specular_transmittance: Texture,
}

/// What eval and pdf share: the half vector and the terms around it.
struct Geometry {
    reflect: bool,
    /// Relative index in the direction of travel (η').
    eta: f64,
    h: [f64; 3],
    oh: f64,
    ih: f64,
}

impl RoughDielectric {
    /// A rough dielectric with roughnesses along the tangent and bitangent.
    pub fn new(
        distribution: MicrofacetDistribution,
        alpha_u: Texture,
        alpha_v: Texture,
        sample_visible: bool,
        eta: f32,
        specular_reflectance: Texture,
        specular_transmittance: Texture,
    ) -> Self {
        Self {
            distribution,
            alpha_u,
            alpha_v,
            sample_visible,
            eta,
            specular_reflectance,
            specular_transmittance,
        }
    }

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

    fn geometry(&self, wo: Vec3, wi: Vec3) -> Option<Geometry> {
        let (o, i) = (dv(wo), dv(wi));
        if o[2] == 0.0 || i[2] == 0.0 || !(self.eta > 0.0) {
            return None;
        }
        let reflect = o[2] * i[2] > 0.0;
        let eta = if o[2] > 0.0 {
            self.eta as f64
        } else {
            1.0 / self.eta as f64
        };
        let k = if reflect { 1.0 } else { eta };
        let mut h = [o[0] + i[0] * k, o[1] + i[1] * k, o[2] + i[2] * k];
        let l = dot3(h, h).sqrt();
        if !(l > 0.0 && l.is_finite()) {
            return None;
        }
        let s = if h[2] < 0.0 { -1.0 } else { 1.0 };
        h = [s * h[0] / l, s * h[1] / l, s * h[2] / l];
        let (oh, ih) = (dot3(o, h), dot3(i, h));
        // The facet must be seen from the front by both directions.
        if !(oh * o[2] > 0.0 && ih * i[2] > 0.0) {
            return None;
        }
        Some(Geometry {
            reflect,
            eta,
            h,
            oh,
            ih,
        })
    }

    /// f(wo, wi) without the cosine.
    pub fn eval(&self, uv: Vec2, wo: Vec3, wi: Vec3, mode: TransportMode) -> Rgb {
        let Some(g) = self.geometry(wo, wi) else {
            return Rgb::ZERO;
        };
        let mf = self.microfacet(uv);
        let d = mf.d64(g.h);
        if d == 0.0 {
            return Rgb::ZERO;
        }
        let (o, i) = (dv(wo), dv(wi));
        let gg = mf.g1_64(o, g.h) * mf.g1_64(i, g.h);
        let f = fresnel_dielectric(g.oh as f32, self.eta).reflectance as f64;
        let v = if g.reflect {
            let s = f * d * gg / (4.0 * o[2].abs() * i[2].abs());
            self.specular_reflectance.eval(uv) * s as f32
        } else {
            let denom = g.oh + g.eta * g.ih;
            let scale = match mode {
                TransportMode::Radiance => 1.0 / (g.eta * g.eta),
                TransportMode::Importance => 1.0,
            };
            let s = scale * (1.0 - f) * d * gg * g.eta * g.eta * (g.oh * g.ih).abs()
                / (o[2].abs() * i[2].abs() * denom * denom);
            self.specular_transmittance.eval(uv) * s as f32
        };
        if v.is_finite() { v } else { Rgb::ZERO }
    }

    /// Solid-angle density of [`RoughDielectric::sample`].
    pub fn pdf_solid_angle(&self, uv: Vec2, wo: Vec3, wi: Vec3) -> f32 {
        let Some(g) = self.geometry(wo, wi) else {
            return 0.0;
        };
        let o = dv(wo);
        let o_up = if o[2] < 0.0 { [-o[0], -o[1], -o[2]] } else { o };
        let pdf_m = self.microfacet(uv).pdf_normal64(o_up, g.h);
        let f = fresnel_dielectric(g.oh as f32, self.eta).reflectance as f64;
        let p = if g.reflect {
            pdf_m * f / (4.0 * g.ih.abs())
        } else {
            let denom = g.oh + g.eta * g.ih;
            pdf_m * (1.0 - f) * g.eta * g.eta * g.ih.abs() / (denom * denom)
        };
        if p.is_finite() && p > 0.0 {
            p as f32
        } else {
            0.0
        }
    }

    /// Samples a microfacet normal, then reflection (probability F) or refraction.
    pub fn sample(
        &self,
        uv: Vec2,
        wo: Vec3,
        u_lobe: f32,
        u: Vec2,
        mode: TransportMode,
    ) -> Option<BsdfSample> {
        if !wo.is_finite() || wo.z == 0.0 || !(self.eta > 0.0) {
            return None;
        }
        let o = dv(wo);
        let o_up = if o[2] < 0.0 { [-o[0], -o[1], -o[2]] } else { o };
        let (m, _) = self
            .microfacet(uv)
            .sample_normal64(o_up, [u.x as f64, u.y as f64])?;
        let om = dot3(o, m);
        let fr = fresnel_dielectric(om as f32, self.eta);
        let chose_reflection = u_lobe < fr.reflectance;
        let i = if chose_reflection {
            [
                2.0 * om * m[0] - o[0],
                2.0 * om * m[1] - o[1],
                2.0 * om * m[2] - o[2],
            ]
        } else {
            if !(fr.reflectance < 1.0) {
                return None;
            }
            // Refraction about m (Walter eq. 40): wi = (η_ti (wo·m) + cos θt) m − η_ti wo.
            let eta_ti = fr.eta_ti as f64;
            let c = eta_ti * om + fr.cos_theta_t as f64;
            [
                c * m[0] - eta_ti * o[0],
                c * m[1] - eta_ti * o[1],
                c * m[2] - eta_ti * o[2],
            ]
        };
        let l = dot3(i, i).sqrt();
        if !(l > 0.0 && l.is_finite()) {
            return None;
        }
        let wi = Vec3::new((i[0] / l) as f32, (i[1] / l) as f32, (i[2] / l) as f32);
        let reflect = wi.z * wo.z > 0.0;
        // A reflection that leaves below the surface (or a refraction that stays above) has no
        // density in this lobe: discard it, as the model is zero there.
        if reflect != chose_reflection {
            return None;
        }
        let pdf = self.pdf_solid_angle(uv, wo, wi);
        if !(pdf > 0.0) {
            return None;
        }
        let weight = self.eval(uv, wo, wi, mode) * (wi.z.abs() / pdf);
        if !weight.is_finite() {
            return None;
        }
        Some(BsdfSample {
            wi,
            weight,
            pdf,
            is_delta: false,
            eta: if reflect { 1.0 } else { fr.eta_it },
        })
    }
}
