//! Rough plastic (Mitsuba `roughplastic`, `src/bsdfs/roughplastic.cpp`): a diffuse base under a
//! rough dielectric coating (Weidlich & Wilkie 2007, in Mitsuba's simplified form).
//!
//! With η = int_ior/ext_ior, a microfacet distribution D (Beckmann or GGX, isotropic α) with
//! separable Smith G, and h = normalize(wo + wi), for wo and wi above the surface:
//! * coating: f_s = specular_reflectance · F(wo·h, η) D(h) G(wo, wi, h) / (4 cos θo cos θi)
//!   (Walter et al. 2007 eq. 20 with dielectric Fresnel);
//! * base: f_d = ρ' T(cos θo) T(cos θi) / (η² π), with ρ' = ρ / (1 − R_int) or, with `nonlinear`,
//!   ρ / (1 − ρ R_int);
//! * T(μ) is the single-scattering energy the coating alone refracts into the layer for a
//!   direction at cosine μ: the mean over visible normals m of (1 − F(o·m)) G1(t, m), t the
//!   refracted direction ([`coating_quadrature`], Mitsuba's `eval_transmittance`). It is *not*
//!   1 − R(μ) with R the coating's albedo: the energy masked after one scattering is lost from
//!   both, and 1 − R counted it as transmitted (the diffuse lobe of GGX α 0.2 was then up to
//!   31 % too bright at grazing angles against Mitsuba 3's values).
//!   R_int = 2·mean_k R(μ_k, 1/η) μ_k is the coating's diffuse reflectance seen from inside, R the
//!   mean over visible normals of F(o·m) G1(i, m) (Mitsuba's `eval_reflectance`). As in
//!   Mitsuba, both use 64 cosines μ_k = max(10⁻⁶, k/63), T is interpolated linearly between
//!   them, and each value is a tensor-product Gauss–Legendre quadrature (32² nodes for η > 1,
//!   128² for η < 1) over the unit square of a visible-normal sampler, whatever
//!   `sample_visible` says.
//! * lobe choice: with s = mean(specular)/(mean(diffuse) + mean(specular)), P(coating) =
//!   (1 − T(cos θo)) s / ((1 − T(cos θo)) s + T(cos θo)(1 − s)); the coating samples a microfacet
//!   normal ([`Microfacet`]) and reflects, the base samples cos θi/π, and the density is the
//!   mixture of both. The sample weight is f·cos θi / pdf of the whole BSDF (as Mitsuba).

use super::BsdfSample;
use super::fresnel::{fresnel_dielectric, fresnel_dielectric64};
use super::microfacet::{Microfacet, MicrofacetDistribution};
use super::microfacet::{dot3, dv, half_vector};
use super::quadrature::gauss_legendre;
use crate::math::{Rgb, Vec2, Vec3};
use crate::sampling::warp::{cosine_hemisphere_pdf_solid_angle, square_to_cosine_hemisphere};
use crate::texture::Texture;
use rayon::prelude::*;
use std::f32::consts::FRAC_1_PI;

/// Resolution of the transmittance table (Mitsuba's `MI_ROUGH_TRANSMITTANCE_RES`).
pub const TRANSMITTANCE_RES: usize = 64;

/// Mitsuba's rough plastic.
#[derive(Clone, Debug)]
pub struct RoughPlastic {
    /// The coating's microfacet distribution (isotropic).
    pub microfacet: Microfacet,
    /// Relative index of refraction of the coating, interior over exterior.
    pub eta: f32,
    /// Base-layer reflectance ρ (textured).
    pub diffuse_reflectance: Texture,
    /// Factor on the coating's reflection (textured).
    pub specular_reflectance: Texture,
    /// Mitsuba's `nonlinear`.
    pub nonlinear: bool,
    /// Boxed to keep the BSDF enum small (one indirection per lookup).
    external_transmittance: Box<[f32; TRANSMITTANCE_RES]>,
    internal_reflectance: f32,
    specular_sampling_weight: f32,
}

/// Smith's G1 of Beckmann in its exact form 2 / (1 + erf(a) + e^{−a²}/(a√π)), a = 1/(α tan θ)
/// (Walter et al. 2007 eq. 27), for an isotropic α and a direction at cosine `mu` (v·m > 0).
fn beckmann_g1_exact(alpha: f64, mu: f64) -> f64 {
    let tan = (1.0 - mu * mu).max(0.0).sqrt() / mu;
    if !(tan > 0.0) {
        return 1.0;
    }
    let a = 1.0 / (alpha * tan);
    // Abramowitz & Stegun 7.1.26 (absolute error below 1.5·10⁻⁷), a > 0.
    let t = 1.0 / (1.0 + 0.3275911 * a);
    let poly = t
        * (0.254829592
            + t * (-0.284496736 + t * (1.421413741 + t * (-1.453152027 + t * 1.061405429))));
    let erf = 1.0 - poly * (-a * a).exp();
    2.0 / (1.0 + erf + (-a * a).exp() / (a * std::f64::consts::PI.sqrt()))
}

/// What [`coating_quadrature`] integrates over the visible normals.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CoatingFlux {
    /// Reflected: F(o·m) G1(i, m) with i the mirror direction (Mitsuba's `eval_reflectance`).
    Reflected,
    /// Refracted: (1 − F(o·m)) G1(t, m) with t the refracted direction, below the surface
    /// (Mitsuba's `eval_transmittance`).
    Refracted,
}

/// The single-scattering energy a rough dielectric interface of relative index `eta` reflects or
/// refracts for light arriving at cosine `mu` (in the xz plane): the mean, over the visible
/// normals m of direction o (density D_o(m) = G1(o, m) (o·m) D(m) / cos θo, Heitz & d'Eon 2014
/// eq. 2), of the Fresnel fraction leaving along that facet times the Smith masking of the
/// outgoing direction. This is what Mitsuba 3 tabulates for `roughplastic`
/// (`include/mitsuba/render/microfacet.h`, `eval_reflectance` / `eval_transmittance`), by the
/// same tensor-product Gauss–Legendre rule over the unit square of the normal sampler.
///
/// The refracted flux is not 1 − the reflected one: the energy masked after one scattering is
/// lost from both. Our Beckmann sampler draws D(m) cos θm (not visible normals), so each node is
/// weighted by D_o(m) / pdf(m) with the exact Beckmann G1 in D_o — the density of Mitsuba's
/// numerically inverted visible-normal sampler — so that both quadratures converge to the same
/// integral (GGX samples visible normals and the weight is 1 up to rounding).
pub fn coating_quadrature(
    mf: &Microfacet,
    mu: f64,
    eta: f32,
    nodes: &(Vec<f64>, Vec<f64>),
    flux: CoatingFlux,
) -> f64 {
    // Mitsuba's tables always sample visible normals, whatever the BSDF's `sample_visible`.
    let mf = Microfacet {
        sample_visible: true,
        ..*mf
    };
    let o = [(1.0 - mu * mu).max(0.0).sqrt(), 0.0, mu];
    let (x, w) = nodes;
    // GGX samples visible normals: the view's frame once, and the disk's radius and angle once
    // per node coordinate (what `sample_normal_direction64` computes per node, the same values).
    let frame = match mf.distribution {
        MicrofacetDistribution::Ggx => match mf.visible_frame(o) {
            Some(f) => Some(f),
            None => return 0.0,
        },
        MicrofacetDistribution::Beckmann => None,
    };
    let radius: Vec<f64> = x.iter().map(|xa| (0.5 * xa + 0.5).sqrt()).collect();
    let angle: Vec<(f64, f64)> = x
        .iter()
        .map(|xb| {
            let phi = 2.0 * std::f64::consts::PI * (0.5 * xb + 0.5);
            (phi.cos(), phi.sin())
        })
        .collect();
    let mut acc = 0.0;
    for (a, (xa, wa)) in x.iter().zip(w).enumerate() {
        for (b, (xb, wb)) in x.iter().zip(w).enumerate() {
            let u = [0.5 * xa + 0.5, 0.5 * xb + 0.5];
            let sampled = match (mf.distribution, &frame) {
                // The sampler's density is D_o itself, so the weight D_o/pdf is 1 (computing both
                // cost a third of the table); the same nodes are kept: those where the density
                // is positive, i.e. D(m) > 0 and o·m > 0.
                (MicrofacetDistribution::Ggx, Some(frame)) => {
                    let (r, (c, s)) = (radius[a], angle[b]);
                    mf.visible_normal(frame, r * c, r * s)
                        .filter(|&m| mf.d64(m) > 0.0)
                        .map(|m| (m, 1.0))
                }
                (MicrofacetDistribution::Ggx, None) => None,
                (MicrofacetDistribution::Beckmann, _) => {
                    mf.sample_normal64(o, u).map(|(m, pdf_m)| {
                        // The projected cosine of o about the facet's tilt plane is o's own.
                        let g1_o = beckmann_g1_exact(mf.alpha_u as f64, o[2]);
                        (m, g1_o * dot3(o, m) * mf.d64(m) / (o[2] * pdf_m))
                    })
                }
            };
            let Some((m, visible)) = sampled else {
                continue;
            };
            let om = dot3(o, m);
            if !(om > 0.0) {
                continue;
            }
            let (f, cos_t, _, eta_ti) = fresnel_dielectric64(om, eta as f64);
            let v = match flux {
                CoatingFlux::Reflected => {
                    let i = [
                        2.0 * om * m[0] - o[0],
                        2.0 * om * m[1] - o[1],
                        2.0 * om * m[2] - o[2],
                    ];
                    if !(i[2] > 0.0) {
                        continue;
                    }
                    f * mf.g1_64(i, m)
                }
                CoatingFlux::Refracted => {
                    // t = m (o·m η_ti + cos θt) − o η_ti, cos θt ≤ 0 on the far side of m.
                    let k = om * eta_ti + cos_t;
                    let t = [
                        m[0] * k - o[0] * eta_ti,
                        m[1] * k - o[1] * eta_ti,
                        m[2] * k - o[2] * eta_ti,
                    ];
                    if !(t[2] < 0.0) {
                        continue;
                    }
                    (1.0 - f) * mf.g1_64(t, m)
                }
            };
            let v = v * visible;
            if v.is_finite() {
                acc += v * wa * wb;
            }
        }
    }
    acc * 0.25
}

impl RoughPlastic {
    /// A rough plastic; precomputes the transmittance table, R_int and the sampling weight.
    pub fn new(
        distribution: MicrofacetDistribution,
        alpha: f32,
        sample_visible: bool,
        eta: f32,
        diffuse_reflectance: Texture,
        specular_reflectance: Texture,
        nonlinear: bool,
    ) -> Self {
        let microfacet = Microfacet::new(distribution, alpha, alpha, sample_visible);
        let nodes_ext = gauss_legendre(if eta > 1.0 { 32 } else { 128 });
        let nodes_int = gauss_legendre(if 1.0 / eta > 1.0 { 32 } else { 128 });
        // The 64 cosines in parallel (about 10⁶ quadrature nodes per BSDF, most of a scene's
        // loading time with a few rough plastics); summed in order, so the result does not
        // depend on the thread count.
        let rows: Vec<(f32, f64)> = (0..TRANSMITTANCE_RES)
            .into_par_iter()
            .map(|k| {
                let mu = (k as f64 / (TRANSMITTANCE_RES - 1) as f64).max(1e-6);
                let t =
                    coating_quadrature(&microfacet, mu, eta, &nodes_ext, CoatingFlux::Refracted);
                let r = coating_quadrature(
                    &microfacet,
                    mu,
                    1.0 / eta,
                    &nodes_int,
                    CoatingFlux::Reflected,
                );
                (t as f32, r * mu)
            })
            .collect();
        let mut external_transmittance = [0f32; TRANSMITTANCE_RES];
        let mut internal = 0.0f64;
        for (t, &(tk, rk)) in external_transmittance.iter_mut().zip(&rows) {
            *t = tk;
            internal += rk;
        }
        let internal_reflectance = (2.0 * internal / TRANSMITTANCE_RES as f64) as f32;
        let (d, s) = (diffuse_reflectance.mean(), specular_reflectance.mean());
        let w = s / (d + s);
        Self {
            microfacet,
            eta,
            diffuse_reflectance,
            specular_reflectance,
            nonlinear,
            external_transmittance: Box::new(external_transmittance),
            internal_reflectance,
            specular_sampling_weight: if w.is_finite() { w } else { 0.5 },
        }
    }

    /// T(μ): the coating's transmittance for a direction at cosine `mu` (table, linear).
    pub fn transmittance(&self, mu: f32) -> f32 {
        let x = mu.clamp(0.0, 1.0) * (TRANSMITTANCE_RES - 1) as f32;
        let i = (x as usize).min(TRANSMITTANCE_RES - 2);
        let t = x - i as f32;
        let tab = &self.external_transmittance;
        tab[i] * (1.0 - t) + tab[i + 1] * t
    }

    /// R_int: the coating's diffuse reflectance seen from inside.
    pub fn internal_reflectance(&self) -> f32 {
        self.internal_reflectance
    }

    fn prob_coating(&self, wo: Vec3) -> f32 {
        let t = self.transmittance(wo.z);
        let s = self.specular_sampling_weight;
        let ps = (1.0 - t) * s;
        let pd = t * (1.0 - s);
        if ps + pd > 0.0 { ps / (ps + pd) } else { 0.0 }
    }

    /// f(wo, wi) without the cosine (coating plus base).
    pub fn eval(&self, uv: Vec2, wo: Vec3, wi: Vec3) -> Rgb {
        if !(wo.z > 0.0 && wi.z > 0.0) {
            return Rgb::ZERO;
        }
        let mut value = Rgb::ZERO;
        if let Some(h) = half_vector(wo, wi) {
            let (o, i) = (dv(wo), dv(wi));
            let mf = &self.microfacet;
            let d = mf.d64(h);
            if d > 0.0 {
                let f = fresnel_dielectric(dot3(o, h) as f32, self.eta).reflectance as f64;
                let g = mf.g1_64(o, h) * mf.g1_64(i, h);
                let s = (f * d * g / (4.0 * o[2] * i[2])) as f32;
                value += self.specular_reflectance.eval(uv) * s;
            }
        }
        let rho = self.diffuse_reflectance.eval(uv);
        let denom = if self.nonlinear {
            Rgb::ONE - rho * self.internal_reflectance
        } else {
            Rgb::splat(1.0 - self.internal_reflectance)
        };
        let k =
            self.transmittance(wo.z) * self.transmittance(wi.z) * FRAC_1_PI / (self.eta * self.eta);
        value += rho / denom * k;
        if value.is_finite() { value } else { Rgb::ZERO }
    }

    /// Solid-angle density of [`RoughPlastic::sample`].
    pub fn pdf_solid_angle(&self, wo: Vec3, wi: Vec3) -> f32 {
        if !(wo.z > 0.0 && wi.z > 0.0) {
            return 0.0;
        }
        let pc = self.prob_coating(wo);
        let mut spec = 0.0f64;
        if let Some(h) = half_vector(wo, wi) {
            let oh = dot3(dv(wo), h);
            if oh > 0.0 {
                spec = self.microfacet.pdf_normal64(dv(wo), h) / (4.0 * oh);
            }
        }
        let p = pc as f64 * spec + (1.0 - pc as f64) * cosine_hemisphere_pdf_solid_angle(wi) as f64;
        if p.is_finite() { p as f32 } else { 0.0 }
    }

    /// Chooses the coating (reflection about a sampled microfacet normal) or the base
    /// (cosine-weighted) with `u_lobe`; the weight is that of the whole BSDF.
    pub fn sample(&self, uv: Vec2, wo: Vec3, u_lobe: f32, u: Vec2) -> Option<BsdfSample> {
        if !(wo.z > 0.0) || !wo.is_finite() {
            return None;
        }
        let wi = if u_lobe < self.prob_coating(wo) {
            let o = dv(wo);
            // The normal's own density is not needed: the mixture's is computed below.
            let m = self
                .microfacet
                .sample_normal_direction64(o, [u.x as f64, u.y as f64])?;
            let om = dot3(o, m);
            let i = [
                2.0 * om * m[0] - o[0],
                2.0 * om * m[1] - o[1],
                2.0 * om * m[2] - o[2],
            ];
            Vec3::new(i[0] as f32, i[1] as f32, i[2] as f32)
        } else {
            square_to_cosine_hemisphere(u)
        };
        if !(wi.z > 0.0) {
            return None;
        }
        let pdf = self.pdf_solid_angle(wo, wi);
        if !(pdf > 0.0) {
            return None;
        }
        BsdfSample::reflection(wi, self.eval(uv, wo, wi), pdf)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The GGX table's shortcuts (the view's frame and the disk coordinates computed once, the
    /// weight D_o/pdf taken as 1) against the plain per-node evaluation through
    /// `sample_normal64`, for both fluxes, both sides of the interface and a range of cosines
    /// and roughnesses: equal to 10⁻¹² relative (the quotient is 1 up to rounding).
    #[test]
    fn ggx_table_shortcuts_match_the_per_node_quadrature() {
        let reference = |mf: &Microfacet, mu: f64, eta: f32, nodes: &(Vec<f64>, Vec<f64>), flux| {
            let mf = Microfacet {
                sample_visible: true,
                ..*mf
            };
            let o = [(1.0 - mu * mu).max(0.0).sqrt(), 0.0, mu];
            let mut acc = 0.0;
            for (xa, wa) in nodes.0.iter().zip(&nodes.1) {
                for (xb, wb) in nodes.0.iter().zip(&nodes.1) {
                    let Some((m, pdf_m)) = mf.sample_normal64(o, [0.5 * xa + 0.5, 0.5 * xb + 0.5])
                    else {
                        continue;
                    };
                    let om = dot3(o, m);
                    if !(om > 0.0) {
                        continue;
                    }
                    let visible = mf.g1_64(o, m) * om * mf.d64(m) / (o[2] * pdf_m);
                    let (f, cos_t, _, eta_ti) = fresnel_dielectric64(om, eta as f64);
                    let v = match flux {
                        CoatingFlux::Reflected => {
                            let i = [
                                2.0 * om * m[0] - o[0],
                                2.0 * om * m[1] - o[1],
                                2.0 * om * m[2] - o[2],
                            ];
                            if !(i[2] > 0.0) {
                                continue;
                            }
                            f * mf.g1_64(i, m)
                        }
                        CoatingFlux::Refracted => {
                            let k = om * eta_ti + cos_t;
                            let t = [
                                m[0] * k - o[0] * eta_ti,
                                m[1] * k - o[1] * eta_ti,
                                m[2] * k - o[2] * eta_ti,
                            ];
                            if !(t[2] < 0.0) {
                                continue;
                            }
                            (1.0 - f) * mf.g1_64(t, m)
                        }
                    };
                    let v = v * visible;
                    if v.is_finite() {
                        acc += v * wa * wb;
                    }
                }
            }
            acc * 0.25
        };
        let nodes = gauss_legendre(24);
        for alpha in [0.02f32, 0.15, 0.6] {
            let mf = Microfacet::new(MicrofacetDistribution::Ggx, alpha, alpha, false);
            for eta in [1.5f32, 1.0 / 1.5] {
                for mu in [1e-6, 0.05, 0.3, 0.7, 1.0] {
                    for flux in [CoatingFlux::Reflected, CoatingFlux::Refracted] {
                        let fast = coating_quadrature(&mf, mu, eta, &nodes, flux);
                        let slow = reference(&mf, mu, eta, &nodes, flux);
                        assert!(
                            (fast - slow).abs() <= 1e-12 * slow.abs().max(1e-3),
                            "α {alpha} η {eta} μ {mu} {flux:?}: {fast} vs {slow}"
                        );
                    }
                }
            }
        }
    }
}
