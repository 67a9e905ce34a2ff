//! Mitsuba 3's `principled` and `principledthin` BSDFs (`src/bsdfs/principled.cpp`,
//! `principledthin.cpp`, `principledhelpers.h`, 3.9): Burley's "Physically Based Shading at
//! Disney" (SIGGRAPH 2012 course notes, §5 and appendix B) extended to a BSDF as in Burley,
//! "Extending the Disney BRDF to a BSDF with Integrated Subsurface Scattering" (SIGGRAPH 2015
//! course notes, §3–4), with the lobes, constants and sampling weights that Mitsuba 3 uses.
//!
//! Conventions: `wo` is Mitsuba's `si.wi` (the camera side), `wi` Mitsuba's sampled `wo`. Below,
//! cos θo = wo.z, cos θi = wi.z; values are given *without* the cosine (Mitsuba's `eval` returns
//! f·|cos θi|, which is divided out here). Schlick's weight is S(c) = (1 − clamp(c, 0, 1))⁵ and
//! the Schlick Fresnel of a normal-incidence reflectance R0 at the facet cosine c for relative
//! index η is R0 + (1 − R0)·S(|c|) when the relative index in the direction of travel exceeds 1,
//! else R0 + (1 − R0)·S(cos θt) with Snell's transmitted cosine (0 under total internal
//! reflection). R0(η) = ((η − 1)/(η + 1))². The tint colour is base_color / luminance(base_color)
//! (1 for a black base; Mitsuba's Rec. 709 luminance).
//!
//! Shared lobes (both models):
//! * main specular: anisotropic GGX with α_x = max(10⁻³, r²/a), α_y = max(10⁻³, r²·a),
//!   a = √(1 − 0.9·anisotropic) (Burley 2012's anisotropic aspect; Mitsuba's
//!   `calc_dist_params`), separable Smith G, visible-normal sampling ([`super::microfacet`]);
//! * Burley diffuse with retro-reflection: with F_o = S(|cos θi|), F_i = S(|cos θo|),
//!   cos θd = h·wi and R_r = 2·roughness·cos²θd, f = base/π·((1 − F_i/2)(1 − F_o/2) +
//!   R_r(F_o + F_i + F_o F_i (R_r − 1))), blended by `flatness` towards the Hanrahan–Krueger-like
//!   f_ss = 1.25 (F_ss (1/(|cos θo| + |cos θi|) − ½) + ½), F_ss = lerp(1, R_r/2, F_o)·lerp(1,
//!   R_r/2, F_i) (the retro-reflection and flatness forms of Burley 2015);
//! * sheen: sheen·S(|cos θd|)·lerp(1, tint, sheen_tint), without 1/π, as Burley 2012.
//!
//! `principled` (front side = cos θo > 0, η = `eta`, or 2/(1 − √(0.08·specular)) − 1 from
//! `specular`; brdf = (1 − metallic)(1 − spec_trans), bsdf = (1 − metallic)·spec_trans):
//! * main specular reflection F_p D G / (4 |cos θo| |cos θi|) with, on the front side,
//!   F_p = (1 − metallic)(1 − spec_tint) F_dielectric(wo·h, η) + metallic·Schlick(base_color)
//!   + (1 − metallic)·spec_tint·Schlick(tint·R0(η')), and bsdf·F_dielectric from inside;
//! * main specular transmission √base_color · bsdf · (1 − F) D G η'² |wo·h| |wi·h| /
//!   (|cos θo| |cos θi| (wo·h + η' wi·h)²), times 1/η'² for radiance (as `roughdielectric`,
//!   Walter et al. 2007 eq. 21), with η' = η from the front and 1/η from inside;
//! * clearcoat 0.25·clearcoat·Schlick(0.04)·D_GTR1(h)·G1(wo)G1(wi) with Burley's GTR1
//!   distribution D = (α² − 1)/(π ln α² (1 + (α² − 1) cos²θh)), α = lerp(0.1, 0.001,
//!   clearcoat_gloss), and Smith GGX G1 with α = 0.25. Mitsuba's clearcoat has no
//!   1/(4 cos θo cos θi) microfacet factor; it is kept so, as that is what Mitsuba renders;
//! * diffuse (weight brdf) and sheen (weight 1 − metallic) from the front only.
//!
//! Lobe selection (front): diffuse ∝ brdf·diffuse_reflectance_sampling_rate, clearcoat ∝
//! 0.25·clearcoat·clearcoat_sampling_rate, main specular ∝ main_specular_sampling_rate, split
//! into transmission with probability bsdf·(1 − F(wo·m)) at the sampled normal m and
//! reflection otherwise; from inside, reflection with probability F and transmission 1 − F.
//! Diffuse directions are cosine-weighted, clearcoat normals are drawn from D_GTR1 cos θh.
//! The reported density is the whole mixture's and the weight f·|cos θi|/pdf, as in Mitsuba.
//!
//! `principledthin` (symmetric: a query from below is mirrored to the front; η = `eta`, a
//! texture; dt = diff_trans/2 ∈ [0, 1]): the specular lobes carry weight spec_trans —
//! reflection spec_trans·lerp(F_dielectric, Schlick(tint·R0(η)), spec_tint)·D G / (4 cos θo cos θi)
//! and a "transmission" that reflects about a facet of the distribution with roughness
//! (0.65η − 0.35)·roughness (Burley 2015 fig. 15) and mirrors the result to the other side,
//! spec_trans·base_color·(1 − F)·D' G' / (4 cos θo |cos θi|), with h from wi mirrored up; diffuse
//! and sheen carry (1 − spec_trans)(1 − dt), the Lambertian transmission (1 − spec_trans)·dt·
//! base_color/π. Lobe selection ∝ spec_trans·rate/2 for each specular lobe,
//! (1 − spec_trans)(1 − dt)·rate and (1 − spec_trans)·dt·rate for the diffuse ones.
//!
//! Parameters are clamped to the ranges Mitsuba documents ([0, 1]; [0, 2] for diff_trans), which
//! the loader enforces for constants; Mitsuba leaves out-of-range values unchecked. One choice
//! between Mitsuba's variants: `principled`'s sheen is added wherever its own mask holds (the
//! vectorised `llvm`/`cuda` variants, which make the references); the scalar variant adds it
//! only where the diffuse lobe is active too (they differ only for spec_trans = 1).

use super::fresnel::fresnel_dielectric64;
use super::microfacet::{Microfacet, MicrofacetDistribution, dot3, dv};
use super::{BsdfSample, TransportMode};
use crate::math::{Rgb, Vec2, Vec3};
use crate::sampling::warp::square_to_cosine_hemisphere;
use crate::texture::{Texture, luminance};
use std::f64::consts::PI;

/// Mitsuba's `principled` (see the module documentation). Every parameter but `eta` and the
/// sampling rates is a texture, read as a scalar except `base_color`.
#[derive(Clone, Debug)]
pub struct Principled {
    /// Base colour (default 0.5).
    pub base_color: Texture,
    /// Roughness of the main specular lobes and the retro-reflection (default 0.5).
    pub roughness: Texture,
    /// Anisotropy of the main specular lobes (default 0).
    pub anisotropic: Texture,
    /// Metallic blend (default 0).
    pub metallic: Texture,
    /// Blend of the transmissive main lobe against the diffuse one (default 0).
    pub spec_trans: Texture,
    /// Tint of the dielectric specular reflection towards the base colour (default 0).
    pub spec_tint: Texture,
    /// Sheen weight (default 0).
    pub sheen: Texture,
    /// Tint of the sheen towards the base colour (default 0).
    pub sheen_tint: Texture,
    /// Blend of the diffuse lobe towards the fake subsurface lobe (default 0).
    pub flatness: Texture,
    /// Clearcoat weight (default 0).
    pub clearcoat: Texture,
    /// Clearcoat glossiness (default 0).
    pub clearcoat_gloss: Texture,
    /// Relative index of refraction, interior over exterior (default 1.5, from specular 0.5).
    pub eta: f32,
    /// Mitsuba's `main_specular_sampling_rate` (default 1).
    pub main_specular_sampling_rate: f32,
    /// Mitsuba's `clearcoat_sampling_rate` (default 1).
    pub clearcoat_sampling_rate: f32,
    /// Mitsuba's `diffuse_reflectance_sampling_rate` (default 1).
    pub diffuse_reflectance_sampling_rate: f32,
}

/// Mitsuba's `principledthin` (see the module documentation).
#[derive(Clone, Debug)]
pub struct PrincipledThin {
    /// Base colour (default 0.5).
    pub base_color: Texture,
    /// Roughness (default 0.5).
    pub roughness: Texture,
    /// Anisotropy (default 0).
    pub anisotropic: Texture,
    /// Weight of the specular lobes (default 0).
    pub spec_trans: Texture,
    /// Tint of the specular reflection towards the base colour (default 0).
    pub spec_tint: Texture,
    /// Sheen weight (default 0).
    pub sheen: Texture,
    /// Tint of the sheen (default 0).
    pub sheen_tint: Texture,
    /// Blend of the diffuse lobe towards the fake subsurface lobe (default 0).
    pub flatness: Texture,
    /// Diffuse transmission in [0, 2] (default 0).
    pub diff_trans: Texture,
    /// Relative index of refraction of the sheet (default 1.5; textured, unbounded).
    pub eta: Texture,
    /// Mitsuba's `specular_reflectance_sampling_rate` (default 1).
    pub specular_reflectance_sampling_rate: f32,
    /// Mitsuba's `specular_transmittance_sampling_rate` (default 1).
    pub specular_transmittance_sampling_rate: f32,
    /// Mitsuba's `diffuse_reflectance_sampling_rate` (default 1).
    pub diffuse_reflectance_sampling_rate: f32,
    /// Mitsuba's `diffuse_transmittance_sampling_rate` (default 1).
    pub diffuse_transmittance_sampling_rate: f32,
}

impl Default for Principled {
    /// Mitsuba's defaults.
    fn default() -> Self {
        Self {
            base_color: 0.5.into(),
            roughness: 0.5.into(),
            anisotropic: 0.0.into(),
            metallic: 0.0.into(),
            spec_trans: 0.0.into(),
            spec_tint: 0.0.into(),
            sheen: 0.0.into(),
            sheen_tint: 0.0.into(),
            flatness: 0.0.into(),
            clearcoat: 0.0.into(),
            clearcoat_gloss: 0.0.into(),
            eta: eta_from_specular(0.5),
            main_specular_sampling_rate: 1.0,
            clearcoat_sampling_rate: 1.0,
            diffuse_reflectance_sampling_rate: 1.0,
        }
    }
}

impl Default for PrincipledThin {
    /// Mitsuba's defaults.
    fn default() -> Self {
        Self {
            base_color: 0.5.into(),
            roughness: 0.5.into(),
            anisotropic: 0.0.into(),
            spec_trans: 0.0.into(),
            spec_tint: 0.0.into(),
            sheen: 0.0.into(),
            sheen_tint: 0.0.into(),
            flatness: 0.0.into(),
            diff_trans: 0.0.into(),
            eta: 1.5.into(),
            specular_reflectance_sampling_rate: 1.0,
            specular_transmittance_sampling_rate: 1.0,
            diffuse_reflectance_sampling_rate: 1.0,
            diffuse_transmittance_sampling_rate: 1.0,
        }
    }
}

/// Mitsuba's map from `specular` to the relative index: η = 2/(1 − √(0.08·specular)) − 1
/// (the inverse of specular = R0(η)/0.08), in single precision as Mitsuba computes it.
pub fn eta_from_specular(specular: f32) -> f32 {
    2.0 / (1.0 - (0.08 * specular).sqrt()) - 1.0
}

// ---------------------------------------------------------------------------------------------
// Shared terms.

#[inline]
fn unit(x: f32) -> f64 {
    if x > 0.0 { x.min(1.0) as f64 } else { 0.0 }
}

#[inline]
fn lerp(a: f64, b: f64, t: f64) -> f64 {
    a + (b - a) * t
}

/// Schlick's weight (1 − c)⁵, c clamped to [0, 1].
#[inline]
fn schlick_weight(c: f64) -> f64 {
    let m = (1.0 - c).clamp(0.0, 1.0);
    let m2 = m * m;
    m2 * m2 * m
}

/// The Schlick weight Mitsuba's `calc_schlick` applies at facet cosine `c` for relative index
/// `eta`: S(|c|) when the index in the direction of travel exceeds 1, else S(cos θt).
fn schlick_weight_eta(c: f64, eta: f64) -> f64 {
    let (eta_it, eta_ti) = if c >= 0.0 {
        (eta, 1.0 / eta)
    } else {
        (1.0 / eta, eta)
    };
    if eta_it > 1.0 {
        schlick_weight(c.abs())
    } else {
        let ct2 = 1.0 - (1.0 - c * c) * eta_ti * eta_ti;
        schlick_weight(ct2.max(0.0).sqrt())
    }
}

/// R0 + (1 − R0)·w per channel.
#[inline]
fn schlick_rgb(r0: Rgb, w: f64) -> Rgb {
    r0 + (Rgb::ONE - r0) * w as f32
}

/// R0(η) = ((η − 1)/(η + 1))².
#[inline]
fn r0_of_eta(eta: f64) -> f64 {
    let r = (eta - 1.0) / (eta + 1.0);
    r * r
}

/// base_color / luminance, or white for a black base.
#[inline]
fn tint(base: Rgb) -> Rgb {
    let lum = luminance(base);
    if lum > 0.0 { base / lum } else { Rgb::ONE }
}

/// Mitsuba's `calc_dist_params`: the GGX roughnesses of the main lobe.
fn main_ggx(anisotropic: f64, roughness: f64) -> Microfacet {
    let r2 = roughness * roughness;
    let aspect = (1.0 - 0.9 * anisotropic).sqrt();
    let (ax, ay) = ((r2 / aspect).max(1e-3), (r2 * aspect).max(1e-3));
    Microfacet::new(MicrofacetDistribution::Ggx, ax as f32, ay as f32, true)
}

/// Both directions see the facet `h` from the side of `wo` (reflection) or `wi` from the other
/// side (transmission) — Mitsuba's `mac_mic_compatibility`, with `side` the sign of cos θo.
#[inline]
fn compatible(oh: f64, ih: f64, side: f64, reflection: bool) -> bool {
    oh * side > 0.0
        && if reflection {
            ih * side > 0.0
        } else {
            ih * side < 0.0
        }
}

/// Burley diffuse with retro-reflection and the flatness blend, divided by π and times `base`
/// (the lobe weight is applied by the caller). `cos_o`, `cos_i` are |cos θ| of the two
/// directions, `cos_d` the cosine of either with the half vector.
fn burley_diffuse(
    base: Rgb,
    roughness: f64,
    flatness: f64,
    cos_o: f64,
    cos_i: f64,
    cos_d: f64,
) -> Rgb {
    // Mitsuba's Fo belongs to its wo (our wi), Fi to its wi (our wo); the expression is symmetric.
    let (f_o, f_i) = (schlick_weight(cos_i), schlick_weight(cos_o));
    let f_diff = (1.0 - 0.5 * f_i) * (1.0 - 0.5 * f_o);
    let rr = 2.0 * roughness * cos_d * cos_d;
    let f_retro = rr * (f_o + f_i + f_o * f_i * (rr - 1.0));
    let mut f = f_diff + f_retro;
    if flatness > 0.0 {
        let fss90 = rr / 2.0;
        let fss = lerp(1.0, fss90, f_o) * lerp(1.0, fss90, f_i);
        let f_ss = 1.25 * (fss * (1.0 / (cos_o + cos_i) - 0.5) + 0.5);
        f = lerp(f, f_ss, flatness);
    }
    base * (f / PI) as f32
}

/// The sheen lobe without its weight: S(|cos θd|)·lerp(1, tint, sheen_tint).
fn sheen_term(base: Rgb, sheen_tint: f64, cos_d: f64) -> Rgb {
    let c = Rgb::ONE + (tint(base) - Rgb::ONE) * sheen_tint as f32;
    c * schlick_weight(cos_d.abs()) as f32
}

/// Burley's GTR1 (γ = 1) distribution of the clearcoat normals, isotropic with roughness α.
#[derive(Clone, Copy, Debug)]
struct Gtr1 {
    alpha: f64,
}

impl Gtr1 {
    /// α = lerp(0.1, 0.001, clearcoat_gloss).
    fn from_gloss(gloss: f64) -> Self {
        Self {
            alpha: lerp(0.1, 0.001, gloss),
        }
    }

    fn d(&self, cos_h: f64) -> f64 {
        let a2 = self.alpha * self.alpha;
        let r = (a2 - 1.0) / (PI * a2.ln() * (1.0 + (a2 - 1.0) * cos_h * cos_h));
        if r.is_finite() && r * cos_h > 1e-20 {
            r
        } else {
            0.0
        }
    }

    /// Density of [`Gtr1::sample`] per solid angle of normals, D(m)·cos θm.
    fn pdf(&self, m: [f64; 3]) -> f64 {
        if m[2] < 0.0 { 0.0 } else { m[2] * self.d(m[2]) }
    }

    /// Inverts the CDF of D cos θ: cos²θ = (1 − α^{2(1 − u₂)})/(1 − α²), φ = 2π u₁.
    fn sample(&self, u: Vec2) -> [f64; 3] {
        let a2 = self.alpha * self.alpha;
        let phi = 2.0 * PI * u.x as f64;
        let cos2 = (1.0 - a2.powf(1.0 - u.y as f64)) / (1.0 - a2);
        let sin = (1.0 - cos2).max(0.0).sqrt();
        let cos = cos2.max(0.0).sqrt();
        [phi.cos() * sin, phi.sin() * sin, cos]
    }
}

/// Smith's G1 of isotropic GGX with roughness α for direction `v` and facet `h` (Mitsuba's
/// `smith_ggx1`, used by the clearcoat with α = 0.25).
fn smith_ggx1(v: [f64; 3], h: [f64; 3], alpha: f64) -> f64 {
    if dot3(v, h) * v[2] <= 0.0 {
        return 0.0;
    }
    if v[2] == 1.0 {
        return 1.0;
    }
    let c2 = v[2] * v[2];
    let tan2 = (1.0 - c2) / c2;
    2.0 / (1.0 + (1.0 + alpha * alpha * tan2).sqrt())
}

/// `wo` reflected about the unit normal `m`.
#[inline]
fn reflect(o: [f64; 3], m: [f64; 3]) -> [f64; 3] {
    let c = 2.0 * dot3(o, m);
    [c * m[0] - o[0], c * m[1] - o[1], c * m[2] - o[2]]
}

#[inline]
fn normalize(a: [f64; 3]) -> Option<[f64; 3]> {
    let l = dot3(a, a).sqrt();
    (l > 0.0 && l.is_finite()).then(|| [a[0] / l, a[1] / l, a[2] / l])
}

#[inline]
fn vec3(a: [f64; 3]) -> Vec3 {
    Vec3::new(a[0] as f32, a[1] as f32, a[2] as f32)
}

#[inline]
fn finite_or_zero(c: Rgb) -> Rgb {
    if c.is_finite() { c } else { Rgb::ZERO }
}

/// Weight f·|cos θi|/pdf of a sampled direction; `None` unless finite and the pdf positive.
fn finish(wi: Vec3, f: Rgb, pdf: f32, eta: f32) -> Option<BsdfSample> {
    if !(pdf > 0.0) || !pdf.is_finite() {
        return None;
    }
    let weight = f * (wi.z.abs() / pdf);
    weight.is_finite().then_some(BsdfSample {
        wi,
        weight,
        pdf,
        is_delta: false,
        eta,
    })
}

// ---------------------------------------------------------------------------------------------
// principled

/// The parameters of [`Principled`] at one surface point.
struct PrincipledAt {
    base: Rgb,
    roughness: f64,
    metallic: f64,
    spec_trans: f64,
    clearcoat: f64,
    mf: Microfacet,
}

/// Lobe probabilities of [`Principled`]; `spec` is the main specular lobe (reflection and
/// transmission together on the front side).
struct PrincipledProbs {
    diffuse: f64,
    clearcoat: f64,
    spec: f64,
}

impl Principled {
    fn at(&self, uv: Vec2) -> PrincipledAt {
        let roughness = unit(self.roughness.eval_f(uv));
        PrincipledAt {
            base: self.base_color.eval(uv).max(Rgb::ZERO),
            roughness,
            metallic: unit(self.metallic.eval_f(uv)),
            spec_trans: unit(self.spec_trans.eval_f(uv)),
            clearcoat: unit(self.clearcoat.eval_f(uv)),
            mf: main_ggx(unit(self.anisotropic.eval_f(uv)), roughness),
        }
    }

    /// Front-side lobe probabilities, normalised (they do not depend on the Fresnel term: the
    /// two main lobes share main_specular_sampling_rate).
    fn probs(&self, p: &PrincipledAt) -> Option<PrincipledProbs> {
        let brdf = (1.0 - p.metallic) * (1.0 - p.spec_trans);
        let diffuse = brdf * self.diffuse_reflectance_sampling_rate as f64;
        let clearcoat = 0.25 * p.clearcoat * self.clearcoat_sampling_rate as f64;
        let spec = self.main_specular_sampling_rate as f64;
        let total = diffuse + clearcoat + spec;
        (total > 0.0 && total.is_finite()).then(|| PrincipledProbs {
            diffuse: diffuse / total,
            clearcoat: clearcoat / total,
            spec: spec / total,
        })
    }

    /// The half vector (upper hemisphere) and η' for the pair, or `None` when degenerate.
    fn half(&self, o: [f64; 3], i: [f64; 3], reflect: bool) -> Option<([f64; 3], f64)> {
        let eta = self.eta as f64;
        let eta_path = if o[2] > 0.0 { eta } else { 1.0 / eta };
        let k = if reflect { 1.0 } else { eta_path };
        let h = normalize([o[0] + i[0] * k, o[1] + i[1] * k, o[2] + i[2] * k])?;
        let s = if h[2] < 0.0 { -1.0 } else { 1.0 };
        Some(([s * h[0], s * h[1], s * h[2]], eta_path))
    }

    /// f(wo, wi) without the cosine (see the module documentation).
    pub fn eval(&self, uv: Vec2, wo: Vec3, wi: Vec3, mode: TransportMode) -> Rgb {
        let (o, i) = (dv(wo), dv(wi));
        let (co, ci) = (o[2], i[2]);
        let reflect = co * ci > 0.0;
        let refract = co * ci < 0.0;
        if !(reflect || refract) || !(self.eta > 0.0) {
            return Rgb::ZERO;
        }
        let p = self.at(uv);
        let brdf = (1.0 - p.metallic) * (1.0 - p.spec_trans);
        let bsdf = (1.0 - p.metallic) * p.spec_trans;
        let front = co > 0.0;
        let side = if front { 1.0 } else { -1.0 };
        let Some((h, eta_path)) = self.half(o, i, reflect) else {
            return Rgb::ZERO;
        };
        let (oh, ih) = (dot3(o, h), dot3(i, h));
        let f_d = fresnel_dielectric64(oh, self.eta as f64).0;
        let (ao, ai) = (co.abs(), ci.abs());
        let mut v = Rgb::ZERO;

        if reflect && compatible(oh, ih, side, true) && f_d > 0.0 {
            let d = p.mf.d64(h);
            if d > 0.0 {
                let g = p.mf.g1_64(o, h) * p.mf.g1_64(i, h);
                let fp = if front {
                    let eta = self.eta as f64;
                    let eta_it = if oh >= 0.0 { eta } else { 1.0 / eta };
                    let w = schlick_weight_eta(oh, eta);
                    let spec_tint = unit(self.spec_tint.eval_f(uv));
                    let metal = schlick_rgb(p.base, w) * p.metallic as f32;
                    let tinted = schlick_rgb(tint(p.base) * r0_of_eta(eta_it) as f32, w)
                        * ((1.0 - p.metallic) * spec_tint) as f32;
                    Rgb::splat(((1.0 - p.metallic) * (1.0 - spec_tint) * f_d) as f32)
                        + metal
                        + tinted
                } else {
                    Rgb::splat((bsdf * f_d) as f32)
                };
                v += fp * (d * g / (4.0 * ao * ai)) as f32;
            }
        }

        if bsdf > 0.0 && refract && compatible(oh, ih, side, false) && f_d < 1.0 {
            let d = p.mf.d64(h);
            if d > 0.0 {
                let g = p.mf.g1_64(o, h) * p.mf.g1_64(i, h);
                let scale = match mode {
                    TransportMode::Radiance => 1.0 / (eta_path * eta_path),
                    TransportMode::Importance => 1.0,
                };
                let denom = oh + eta_path * ih;
                let s = (scale * (1.0 - f_d) * d * g * eta_path * eta_path * oh * ih
                    / (ao * ai * denom * denom))
                    .abs();
                let sqrt_base = Rgb::new(p.base.x.sqrt(), p.base.y.sqrt(), p.base.z.sqrt());
                v += sqrt_base * (bsdf * s) as f32;
            }
        }

        if front && reflect {
            if p.clearcoat > 0.0 && compatible(oh, ih, side, true) {
                let gtr1 = Gtr1::from_gloss(unit(self.clearcoat_gloss.eval_f(uv)));
                let fcc = lerp(schlick_weight_eta(oh, self.eta as f64), 1.0, 0.04);
                let g = smith_ggx1(o, h, 0.25) * smith_ggx1(i, h, 0.25);
                v += Rgb::splat((0.25 * p.clearcoat * fcc * gtr1.d(h[2]) * g) as f32);
            }
            let cos_d = ih;
            if brdf > 0.0 {
                let flatness = unit(self.flatness.eval_f(uv));
                v += burley_diffuse(p.base, p.roughness, flatness, ao, ai, cos_d) * brdf as f32;
            }
            let sheen = unit(self.sheen.eval_f(uv));
            if sheen > 0.0 && p.metallic < 1.0 {
                let sheen_tint = unit(self.sheen_tint.eval_f(uv));
                v += sheen_term(p.base, sheen_tint, cos_d) * (sheen * (1.0 - p.metallic)) as f32;
            }
        }
        finite_or_zero(v)
    }

    /// Solid-angle density of [`Principled::sample`].
    pub fn pdf_solid_angle(&self, uv: Vec2, wo: Vec3, wi: Vec3) -> f32 {
        let (o, i) = (dv(wo), dv(wi));
        let (co, ci) = (o[2], i[2]);
        let reflect = co * ci > 0.0;
        let refract = co * ci < 0.0;
        if !(reflect || refract) || !(self.eta > 0.0) {
            return 0.0;
        }
        let p = self.at(uv);
        let bsdf = (1.0 - p.metallic) * p.spec_trans;
        let front = co > 0.0;
        if !front && !(bsdf > 0.0) {
            // Mitsuba samples nothing from inside an opaque principled surface.
            return 0.0;
        }
        let side = if front { 1.0 } else { -1.0 };
        let Some((h, eta_path)) = self.half(o, i, reflect) else {
            return 0.0;
        };
        let (oh, ih) = (dot3(o, h), dot3(i, h));
        let f_d = fresnel_dielectric64(oh, self.eta as f64).0;
        let (p_diffuse, p_cc, p_reflect, p_trans) = if front {
            let Some(pr) = self.probs(&p) else {
                return 0.0;
            };
            let p_trans = pr.spec * bsdf * (1.0 - f_d);
            (pr.diffuse, pr.clearcoat, pr.spec - p_trans, p_trans)
        } else {
            (0.0, 0.0, f_d, 1.0 - f_d)
        };
        let dwh_dwi = if reflect {
            1.0 / (4.0 * ih.abs())
        } else {
            let denom = oh + eta_path * ih;
            eta_path * eta_path * ih.abs() / (denom * denom)
        };
        let o_up = [o[0] * side, o[1] * side, o[2] * side];
        let mut pdf = 0.0;
        if reflect {
            if compatible(oh, ih, side, true) {
                pdf += p_reflect * p.mf.pdf_normal64(o_up, h) * dwh_dwi;
                if p_cc > 0.0 {
                    let gtr1 = Gtr1::from_gloss(unit(self.clearcoat_gloss.eval_f(uv)));
                    pdf += p_cc * gtr1.pdf(h) * dwh_dwi;
                }
            }
            pdf += p_diffuse * ci.abs() / PI;
        } else if compatible(oh, ih, side, false) {
            pdf += p_trans * p.mf.pdf_normal64(o_up, h) * dwh_dwi;
        }
        if pdf.is_finite() && pdf > 0.0 {
            pdf as f32
        } else {
            0.0
        }
    }

    /// Picks a lobe with `u_lobe` in Mitsuba's order (diffuse, clearcoat, specular
    /// transmission, specular reflection) and samples a direction from it with `u`.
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
        let p = self.at(uv);
        let bsdf = (1.0 - p.metallic) * p.spec_trans;
        let front = wo.z > 0.0;
        if !front && !(bsdf > 0.0) {
            return None;
        }
        let side = if front { 1.0 } else { -1.0 };
        let o = dv(wo);
        let o_up = [o[0] * side, o[1] * side, o[2] * side];
        let ul = u_lobe as f64;
        let (p_diffuse, p_cc, p_spec) = if front {
            let pr = self.probs(&p)?;
            (pr.diffuse, pr.clearcoat, pr.spec)
        } else {
            (0.0, 0.0, 1.0)
        };
        let mut eta_sample = 1.0;
        let i = if ul < p_diffuse {
            let w = square_to_cosine_hemisphere(u);
            [w.x as f64, w.y as f64, w.z as f64]
        } else if ul < p_diffuse + p_cc {
            let gtr1 = Gtr1::from_gloss(unit(self.clearcoat_gloss.eval_f(uv)));
            let m = gtr1.sample(u);
            let i = reflect(o, m);
            if !(i[2] > 0.0 && compatible(dot3(o, m), dot3(i, m), side, true)) {
                return None;
            }
            i
        } else {
            let (m, _) = p.mf.sample_normal64(o_up, [u.x as f64, u.y as f64])?;
            let om = dot3(o, m);
            let (f_d, cos_theta_t, eta_it, eta_ti) = fresnel_dielectric64(om, self.eta as f64);
            let p_trans = if front {
                p_spec * bsdf * (1.0 - f_d)
            } else {
                1.0 - f_d
            };
            let start = p_diffuse + p_cc;
            if ul < start + p_trans {
                let c = eta_ti * om + cos_theta_t;
                let i = [
                    c * m[0] - eta_ti * o[0],
                    c * m[1] - eta_ti * o[1],
                    c * m[2] - eta_ti * o[2],
                ];
                if !(i[2] * o[2] < 0.0 && compatible(om, dot3(i, m), side, false)) {
                    return None;
                }
                eta_sample = eta_it as f32;
                normalize(i)?
            } else {
                let i = reflect(o, m);
                if !(i[2] * o[2] > 0.0 && compatible(om, dot3(i, m), side, true)) {
                    return None;
                }
                i
            }
        };
        let wi = vec3(i);
        let pdf = self.pdf_solid_angle(uv, wo, wi);
        finish(wi, self.eval(uv, wo, wi, mode), pdf, eta_sample)
    }
}

// ---------------------------------------------------------------------------------------------
// principledthin

/// The parameters of [`PrincipledThin`] at one surface point.
struct ThinAt {
    base: Rgb,
    roughness: f64,
    spec_trans: f64,
    diff_trans: f64,
    eta: f64,
    /// The main (reflection) distribution.
    mf: Microfacet,
    /// The distribution of the transmission lobe, roughness scaled by 0.65η − 0.35.
    mf_trans: Microfacet,
}

/// Normalised lobe probabilities of [`PrincipledThin`].
struct ThinProbs {
    spec_reflect: f64,
    spec_trans: f64,
    diffuse_reflect: f64,
    diffuse_trans: f64,
}

impl PrincipledThin {
    fn at(&self, uv: Vec2) -> ThinAt {
        let roughness = unit(self.roughness.eval_f(uv));
        let anisotropic = unit(self.anisotropic.eval_f(uv));
        let eta = self.eta.eval_f(uv) as f64;
        let dt = self.diff_trans.eval_f(uv);
        let diff_trans = if dt > 0.0 {
            dt.min(2.0) as f64 / 2.0
        } else {
            0.0
        };
        ThinAt {
            base: self.base_color.eval(uv).max(Rgb::ZERO),
            roughness,
            spec_trans: unit(self.spec_trans.eval_f(uv)),
            diff_trans,
            eta,
            mf: main_ggx(anisotropic, roughness),
            mf_trans: main_ggx(anisotropic, (0.65 * eta - 0.35) * roughness),
        }
    }

    fn probs(&self, p: &ThinAt) -> Option<ThinProbs> {
        let sr = p.spec_trans * self.specular_reflectance_sampling_rate as f64 / 2.0;
        let st = p.spec_trans * self.specular_transmittance_sampling_rate as f64 / 2.0;
        let dr = self.diffuse_reflectance_sampling_rate as f64
            * (1.0 - p.spec_trans)
            * (1.0 - p.diff_trans);
        let dt =
            self.diffuse_transmittance_sampling_rate as f64 * (1.0 - p.spec_trans) * p.diff_trans;
        let total = sr + st + dr + dt;
        (total > 0.0 && total.is_finite()).then(|| ThinProbs {
            spec_reflect: sr / total,
            spec_trans: st / total,
            diffuse_reflect: dr / total,
            diffuse_trans: dt / total,
        })
    }

    /// Both directions mirrored so that wo is on the front, and the half vector of wo and wi
    /// mirrored up.
    fn frame(wo: Vec3, wi: Vec3) -> Option<([f64; 3], [f64; 3], [f64; 3])> {
        let s = if wo.z < 0.0 { -1.0 } else { 1.0 };
        let (o, i) = (dv(wo), dv(wi));
        let o = [o[0] * s, o[1] * s, o[2] * s];
        let i = [i[0] * s, i[1] * s, i[2] * s];
        let h = normalize([o[0] + i[0], o[1] + i[1], o[2] + i[2].abs()])?;
        Some((o, i, h))
    }

    /// f(wo, wi) without the cosine (see the module documentation).
    pub fn eval(&self, uv: Vec2, wo: Vec3, wi: Vec3) -> Rgb {
        if wo.z == 0.0 || wi.z == 0.0 {
            return Rgb::ZERO;
        }
        let Some((o, i, h)) = Self::frame(wo, wi) else {
            return Rgb::ZERO;
        };
        let p = self.at(uv);
        let (co, ci) = (o[2], i[2]);
        let reflect = ci > 0.0;
        let (oh, ih) = (dot3(o, h), dot3(i, h));
        let ai = ci.abs();
        let mut v = Rgb::ZERO;
        if p.spec_trans > 0.0 {
            let f_d = fresnel_dielectric64(oh, p.eta).0;
            if reflect && compatible(oh, ih, 1.0, true) {
                let d = p.mf.d64(h);
                let g = p.mf.g1_64(o, h) * p.mf.g1_64(i, h);
                let spec_tint = unit(self.spec_tint.eval_f(uv));
                let schlick = if spec_tint > 0.0 {
                    let w = schlick_weight_eta(oh, p.eta);
                    schlick_rgb(tint(p.base) * r0_of_eta(p.eta) as f32, w)
                } else {
                    Rgb::ZERO
                };
                let f_thin =
                    Rgb::splat(f_d as f32) + (schlick - Rgb::splat(f_d as f32)) * spec_tint as f32;
                v += f_thin * (p.spec_trans * d * g / (4.0 * co * ai)) as f32;
            }
            if !reflect && compatible(oh, ih, 1.0, false) {
                let d = p.mf_trans.d64(h);
                let g = p.mf_trans.g1_64(o, h) * p.mf_trans.g1_64(i, h);
                v += p.base * (p.spec_trans * (1.0 - f_d) * d * g / (4.0 * co * ai)) as f32;
            }
        }
        if p.spec_trans < 1.0 {
            if reflect && p.diff_trans < 1.0 {
                let w = (1.0 - p.spec_trans) * (1.0 - p.diff_trans);
                let flatness = unit(self.flatness.eval_f(uv));
                v += burley_diffuse(p.base, p.roughness, flatness, co, ai, ih) * w as f32;
                let sheen = unit(self.sheen.eval_f(uv));
                if sheen > 0.0 {
                    let sheen_tint = unit(self.sheen_tint.eval_f(uv));
                    v += sheen_term(p.base, sheen_tint, ih) * (sheen * w) as f32;
                }
            }
            if !reflect && p.diff_trans > 0.0 {
                v += p.base * ((1.0 - p.spec_trans) * p.diff_trans / PI) as f32;
            }
        }
        finite_or_zero(v)
    }

    /// Solid-angle density of [`PrincipledThin::sample`].
    pub fn pdf_solid_angle(&self, uv: Vec2, wo: Vec3, wi: Vec3) -> f32 {
        if wo.z == 0.0 || wi.z == 0.0 {
            return 0.0;
        }
        let Some((o, i, h)) = Self::frame(wo, wi) else {
            return 0.0;
        };
        let p = self.at(uv);
        let Some(pr) = self.probs(&p) else {
            return 0.0;
        };
        let reflect = i[2] > 0.0;
        let (oh, ih) = (dot3(o, h), dot3(i, h));
        // |∂h/∂wi| of the reflection about h, 1/(4 |wi_r·h|) with wi_r = wi mirrored up (the
        // transmission lobe mirrors a reflection); wi_r·h = wo·h for this half vector.
        let dwh_dwi = 1.0 / (4.0 * oh.abs());
        let mut pdf = 0.0;
        if reflect {
            if pr.spec_reflect > 0.0 && compatible(oh, ih, 1.0, true) {
                pdf += pr.spec_reflect * p.mf.pdf_normal64(o, h) * dwh_dwi;
            }
            pdf += pr.diffuse_reflect * i[2] / PI;
        } else {
            if pr.spec_trans > 0.0 && compatible(oh, ih, 1.0, false) {
                pdf += pr.spec_trans * p.mf_trans.pdf_normal64(o, h) * dwh_dwi;
            }
            pdf += pr.diffuse_trans * -i[2] / PI;
        }
        if pdf.is_finite() && pdf > 0.0 {
            pdf as f32
        } else {
            0.0
        }
    }

    /// Picks a lobe with `u_lobe` in Mitsuba's order (specular reflection, specular
    /// transmission, diffuse reflection, diffuse transmission) and samples it with `u`.
    pub fn sample(&self, uv: Vec2, wo: Vec3, u_lobe: f32, u: Vec2) -> Option<BsdfSample> {
        if !wo.is_finite() || wo.z == 0.0 {
            return None;
        }
        let s = if wo.z < 0.0 { -1.0 } else { 1.0 };
        let o = dv(wo);
        let o = [o[0] * s, o[1] * s, o[2] * s];
        let p = self.at(uv);
        let pr = self.probs(&p)?;
        let ul = u_lobe as f64;
        let uu = [u.x as f64, u.y as f64];
        let i = if ul < pr.spec_reflect {
            let (m, _) = p.mf.sample_normal64(o, uu)?;
            let i = reflect(o, m);
            if !(i[2] > 0.0 && compatible(dot3(o, m), dot3(i, m), 1.0, true)) {
                return None;
            }
            i
        } else if ul < pr.spec_reflect + pr.spec_trans {
            let (m, _) = p.mf_trans.sample_normal64(o, uu)?;
            let r = reflect(o, m);
            let i = [r[0], r[1], -r[2]];
            if !(i[2] < 0.0 && compatible(dot3(o, m), dot3(i, m), 1.0, false)) {
                return None;
            }
            i
        } else {
            let w = square_to_cosine_hemisphere(u);
            let below = ul >= pr.spec_reflect + pr.spec_trans + pr.diffuse_reflect
                && pr.diffuse_trans > 0.0;
            // Mitsuba negates the whole cosine-weighted direction for the transmission.
            let k = if below { -1.0 } else { 1.0 };
            [k * w.x as f64, k * w.y as f64, k * w.z as f64]
        };
        let wi = vec3([i[0] * s, i[1] * s, i[2] * s]);
        let pdf = self.pdf_solid_angle(uv, wo, wi);
        finish(wi, self.eval(uv, wo, wi), pdf, 1.0)
    }
}
