//! BSDFs: a closed set of models dispatched by `match`, evaluated in the local shading frame
//! (normal = +z).
//!
//! Conventions (pbrt's, stated once): `wo` points towards the camera side of the path (where
//! radiance leaves), `wi` towards the light side (where it arrives); both point away from the
//! surface. `eval` returns the BSDF value f(wo, wi) *without* the cosine; `sample` returns the
//! weight f·|cos θi| / pdf. Densities are per unit solid angle. Delta lobes (smooth conductor and
//! dielectric, the plastic coating, the pass-through of `mask`) evaluate to zero and are reached
//! only by sampling.
//!
//! Every query takes a [`ShadingContext`] (the surface uv) so that textured parameters
//! ([`crate::texture`]) are looked up where the surface is hit.
//!
//! `two_sided` mirrors Mitsuba's `twosided` plugin with one nested BSDF: a query from below the
//! surface is answered by flipping both directions to the upper side. A one-sided reflective
//! model is black from below, as in Mitsuba. `twosided` with two different BSDFs is
//! [`BsdfModel::TwoSided`].
//!
//! Nesting (`mask`, `blendbsdf`, two-sided pairs) holds the nested BSDFs in `Box`es: the model
//! stays a closed enum dispatched by `match`, the boxes are allocated once when the scene is
//! built, and a query only follows pointers — no allocation, no arena to thread through every
//! call, and nested BSDFs are cloned with their parent.
//!
//! Mixtures (`mask`, `blendbsdf`) sample one component with its selection probability and report
//! the density and weight of the whole mixture for non-delta samples (so `sample`, `pdf` and
//! `eval` stay mutually consistent for MIS); Mitsuba 3 reports the chosen component's own density
//! and weight instead. Both estimators have the same expectation.

pub mod conductor;
pub mod dielectric;
pub mod diffuse;
pub mod fresnel;
pub mod microfacet;
pub mod perturb;
pub mod plastic;
pub mod principled;
pub mod quadrature;
pub mod rough_conductor;
pub mod rough_dielectric;
pub mod rough_plastic;
pub mod thin_dielectric;
pub mod ward;

use crate::geometry::SurfacePoint;
use crate::math::{Rgb, Vec2, Vec3};
use crate::texture::Texture;

pub use conductor::Conductor;
pub use dielectric::Dielectric;
pub use diffuse::Diffuse;
pub use microfacet::MicrofacetDistribution;
pub use perturb::{Perturbation, Perturbed};
pub use plastic::Plastic;
pub use principled::{Principled, PrincipledThin};
pub use rough_conductor::RoughConductor;
pub use rough_dielectric::RoughDielectric;
pub use rough_plastic::RoughPlastic;
pub use thin_dielectric::ThinDielectric;
pub use ward::Ward;

/// Whether a path carries radiance (camera paths) or importance (light paths). Only refraction
/// treats them differently (the η² factor of non-symmetric scattering, Veach 1997 §5.2).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TransportMode {
    /// Camera paths.
    Radiance,
    /// Light paths.
    Importance,
}

/// Where on the surface a BSDF is queried: what textures need, and what a perturbed frame
/// ([`perturb`]) needs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadingContext {
    /// Surface texture coordinates (Mitsuba's uv convention).
    pub uv: Vec2,
    /// The unperturbed shading normal in the (perturbed) local shading frame the query's
    /// directions are in; +z where the frame is not perturbed. Only [`Perturbed`] reads it.
    pub base_n: Vec3,
}

impl Default for ShadingContext {
    fn default() -> Self {
        Self::new(Vec2::ZERO)
    }
}

impl ShadingContext {
    /// A context at texture coordinates `uv` in an unperturbed frame.
    pub const fn new(uv: Vec2) -> Self {
        Self {
            uv,
            base_n: Vec3::Z,
        }
    }

    /// A context at `uv` whose frame `shading` was perturbed away from the shading normal
    /// `ns_base` (world): the base normal is carried over into the local frame.
    pub fn perturbed(uv: Vec2, shading: &crate::math::Frame, ns_base: Vec3) -> Self {
        let b = shading.to_local(ns_base).normalize_or_zero();
        Self {
            uv,
            base_n: if b == Vec3::ZERO { Vec3::Z } else { b },
        }
    }
}

impl From<&SurfacePoint> for ShadingContext {
    /// An unperturbed frame (its normal is the base normal, as for every BSDF but `bumpmap` and
    /// `normalmap`, and for those where the perturbation vanishes) gets `base_n = +z` exactly,
    /// without the projection and normalisation (two per path vertex, ~1.5% of a diffuse
    /// path's time).
    #[inline]
    fn from(sp: &SurfacePoint) -> Self {
        if sp.shading.n == sp.ns_base {
            Self::new(sp.uv)
        } else {
            Self::perturbed(sp.uv, &sp.shading, sp.ns_base)
        }
    }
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

impl BsdfSample {
    /// A sample `wi` (upper hemisphere) of a non-delta reflection lobe whose BSDF value there is
    /// `f` and whose density is `pdf`: weight f·cos θi / pdf; `None` unless that is finite.
    #[inline]
    pub(crate) fn reflection(wi: Vec3, f: Rgb, pdf: f32) -> Option<BsdfSample> {
        let weight = f * (wi.z / pdf);
        weight.is_finite().then_some(BsdfSample {
            wi,
            weight,
            pdf,
            is_delta: false,
            eta: 1.0,
        })
    }
}

/// Mitsuba's `mask`: the nested BSDF with probability `opacity`, a pass-through (wi = −wo,
/// weight 1, a delta lobe) otherwise. Opacity is clamped to [0, 1].
#[derive(Clone, Debug)]
pub struct Mask {
    /// Opacity (scalar texture; a colour texture contributes its luminance, as Mitsuba's `eval_1`).
    pub opacity: Texture,
    /// The BSDF where the surface is opaque.
    pub nested: Box<Bsdf>,
}

/// Mitsuba's `blendbsdf`: (1 − w)·f₀ + w·f₁ with the weight w from a texture, clamped to [0, 1].
#[derive(Clone, Debug)]
pub struct Blend {
    /// The blend weight w (weight of `b`).
    pub weight: Texture,
    /// The BSDF weighted 1 − w (Mitsuba's first nested BSDF).
    pub a: Box<Bsdf>,
    /// The BSDF weighted w (the second).
    pub b: Box<Bsdf>,
}

/// Mitsuba's `twosided` with a different BSDF on each side.
#[derive(Clone, Debug)]
pub struct TwoSided {
    /// Used when wo is above the surface.
    pub front: Box<Bsdf>,
    /// Used, with both directions mirrored to the upper side, when wo is below.
    pub back: Box<Bsdf>,
}

/// The scattering model, without the side handling.
///
/// `Null` is Mitsuba's `null`: the surface only bounds a shape (an interface with no effect),
/// and light crosses it unchanged: the pass-through of [`Mask`] with opacity 0 (a delta lobe
/// wi = −wo of weight 1; no smooth part).
#[derive(Clone, Debug)]
pub enum BsdfModel {
    /// `diffuse` (and `roughdiffuse`, mapped to it by the loader).
    Diffuse(Diffuse),
    /// `conductor`.
    Conductor(Conductor),
    /// `roughconductor`.
    RoughConductor(RoughConductor),
    /// `dielectric`.
    Dielectric(Dielectric),
    /// `thindielectric`.
    ThinDielectric(ThinDielectric),
    /// `roughdielectric`.
    RoughDielectric(RoughDielectric),
    /// `plastic`.
    Plastic(Plastic),
    /// `roughplastic`.
    RoughPlastic(RoughPlastic),
    /// Ward's anisotropic model (not a Mitsuba 3 plugin).
    Ward(Ward),
    /// `principled` (boxed: eleven textures).
    Principled(Box<Principled>),
    /// `principledthin` (boxed).
    PrincipledThin(Box<PrincipledThin>),
    /// `mask`.
    Mask(Mask),
    /// `blendbsdf`.
    Blend(Blend),
    /// `twosided` with two BSDFs.
    TwoSided(TwoSided),
    /// `null`.
    Null,
    /// `bumpmap` or `normalmap`: the nested BSDF in a perturbed frame (set up by
    /// [`crate::scene::Scene::surface_point`], see [`perturb`]).
    Perturbed(Perturbed),
}

impl Bsdf {
    /// The frame perturbation of a `bumpmap` or `normalmap` at the top of this BSDF, which
    /// [`crate::scene::Scene::surface_point`] applies to the points of its shapes.
    pub fn perturbation(&self) -> Option<&Perturbation> {
        match &self.model {
            BsdfModel::Perturbed(p) => Some(&p.perturbation),
            _ => None,
        }
    }
}

/// A BSDF as attached to a shape.
#[derive(Clone, Debug)]
pub struct Bsdf {
    /// The model.
    pub model: BsdfModel,
    /// Mitsuba's `twosided` wrapper (one BSDF on both sides).
    pub two_sided: bool,
}

#[inline]
fn clamp01(x: f32) -> f32 {
    if x > 0.0 { x.min(1.0) } else { 0.0 }
}

impl Bsdf {
    /// A one-sided BSDF.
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
    pub fn eval(&self, ctx: &ShadingContext, wo: Vec3, wi: Vec3, mode: TransportMode) -> Rgb {
        let s = self.side(wo);
        let (wo, wi) = (flip_z(wo, s), flip_z(wi, s));
        let uv = ctx.uv;
        match &self.model {
            BsdfModel::Diffuse(b) => b.eval(uv, wo, wi),
            BsdfModel::Conductor(_) | BsdfModel::ThinDielectric(_) | BsdfModel::Null => Rgb::ZERO,
            BsdfModel::RoughConductor(b) => b.eval(uv, wo, wi),
            BsdfModel::Dielectric(b) => b.eval(wo, wi, mode),
            BsdfModel::RoughDielectric(b) => b.eval(uv, wo, wi, mode),
            BsdfModel::Plastic(b) => b.eval(uv, wo, wi),
            BsdfModel::RoughPlastic(b) => b.eval(uv, wo, wi),
            BsdfModel::Ward(b) => b.eval(uv, wo, wi),
            BsdfModel::Principled(b) => b.eval(uv, wo, wi, mode),
            BsdfModel::PrincipledThin(b) => b.eval(uv, wo, wi),
            BsdfModel::Mask(m) => m.nested.eval(ctx, wo, wi, mode) * clamp01(m.opacity.eval_f(uv)),
            BsdfModel::Blend(bl) => {
                let w = clamp01(bl.weight.eval_f(uv));
                bl.a.eval(ctx, wo, wi, mode) * (1.0 - w) + bl.b.eval(ctx, wo, wi, mode) * w
            }
            BsdfModel::TwoSided(t) => {
                if wo.z >= 0.0 {
                    t.front.eval(ctx, wo, wi, mode)
                } else {
                    t.back.eval(ctx, flip_z(wo, -1.0), flip_z(wi, -1.0), mode)
                }
            }
            BsdfModel::Perturbed(p) => p.eval(ctx, wo, wi, mode),
        }
    }

    /// Solid-angle density with which `sample` produces `wi` (non-delta part only).
    pub fn pdf_solid_angle(&self, ctx: &ShadingContext, wo: Vec3, wi: Vec3) -> f32 {
        let s = self.side(wo);
        let (wo, wi) = (flip_z(wo, s), flip_z(wi, s));
        let uv = ctx.uv;
        match &self.model {
            BsdfModel::Diffuse(b) => b.pdf_solid_angle(wo, wi),
            BsdfModel::Conductor(_) | BsdfModel::ThinDielectric(_) | BsdfModel::Null => 0.0,
            BsdfModel::RoughConductor(b) => b.pdf_solid_angle(uv, wo, wi),
            BsdfModel::Dielectric(b) => b.pdf_solid_angle(wo, wi),
            BsdfModel::RoughDielectric(b) => b.pdf_solid_angle(uv, wo, wi),
            BsdfModel::Plastic(b) => b.pdf_solid_angle(uv, wo, wi),
            BsdfModel::RoughPlastic(b) => b.pdf_solid_angle(wo, wi),
            BsdfModel::Ward(b) => b.pdf_solid_angle(uv, wo, wi),
            BsdfModel::Principled(b) => b.pdf_solid_angle(uv, wo, wi),
            BsdfModel::PrincipledThin(b) => b.pdf_solid_angle(uv, wo, wi),
            BsdfModel::Mask(m) => {
                m.nested.pdf_solid_angle(ctx, wo, wi) * clamp01(m.opacity.eval_f(uv))
            }
            BsdfModel::Blend(bl) => {
                let w = clamp01(bl.weight.eval_f(uv));
                bl.a.pdf_solid_angle(ctx, wo, wi) * (1.0 - w)
                    + bl.b.pdf_solid_angle(ctx, wo, wi) * w
            }
            BsdfModel::TwoSided(t) => {
                if wo.z >= 0.0 {
                    t.front.pdf_solid_angle(ctx, wo, wi)
                } else {
                    t.back
                        .pdf_solid_angle(ctx, flip_z(wo, -1.0), flip_z(wi, -1.0))
                }
            }
            BsdfModel::Perturbed(p) => p.pdf_solid_angle(ctx, wo, wi),
        }
    }

    /// Samples `wi` given `wo` from uniform numbers (`u_lobe` picks a lobe, `u` the direction).
    /// [`Self::sample`] with the lobe choice and the direction drawn from `rng`, in that order:
    /// the one way every estimator samples a BSDF, so they all consume the same numbers.
    pub fn sample_rng(
        &self,
        ctx: &ShadingContext,
        wo: Vec3,
        rng: &mut crate::sampling::Pcg32,
        mode: TransportMode,
    ) -> Option<BsdfSample> {
        let u_lobe = rng.next_f32();
        let u = rng.next_2d();
        self.sample(ctx, wo, u_lobe, u, mode)
    }

    pub fn sample(
        &self,
        ctx: &ShadingContext,
        wo: Vec3,
        u_lobe: f32,
        u: Vec2,
        mode: TransportMode,
    ) -> Option<BsdfSample> {
        let s = self.side(wo);
        let wo = flip_z(wo, s);
        let uv = ctx.uv;
        let mut bs = match &self.model {
            BsdfModel::Diffuse(b) => b.sample(uv, wo, u),
            BsdfModel::Conductor(b) => b.sample(uv, wo),
            BsdfModel::RoughConductor(b) => b.sample(uv, wo, u),
            BsdfModel::Dielectric(b) => b.sample(uv, wo, u_lobe, mode),
            BsdfModel::ThinDielectric(b) => b.sample(uv, wo, u_lobe),
            BsdfModel::RoughDielectric(b) => b.sample(uv, wo, u_lobe, u, mode),
            BsdfModel::Plastic(b) => b.sample(uv, wo, u_lobe, u),
            BsdfModel::RoughPlastic(b) => b.sample(uv, wo, u_lobe, u),
            BsdfModel::Ward(b) => b.sample(uv, wo, u_lobe, u),
            BsdfModel::Principled(b) => b.sample(uv, wo, u_lobe, u, mode),
            BsdfModel::PrincipledThin(b) => b.sample(uv, wo, u_lobe, u),
            BsdfModel::Mask(m) => {
                let opacity = clamp01(m.opacity.eval_f(uv));
                if u_lobe < opacity {
                    let mut bs = m.nested.sample(ctx, wo, u_lobe / opacity, u, mode)?;
                    bs.pdf *= opacity;
                    Some(bs)
                } else {
                    pass_through(wo, 1.0 - opacity)
                }
            }
            BsdfModel::Null => pass_through(wo, 1.0),
            BsdfModel::Blend(bl) => {
                let w = clamp01(bl.weight.eval_f(uv));
                let (chosen, p, u_rest) = if u_lobe < w {
                    (&bl.b, w, u_lobe / w)
                } else {
                    (&bl.a, 1.0 - w, (u_lobe - w) / (1.0 - w))
                };
                let mut bs = chosen.sample(ctx, wo, u_rest.min(ONE_MINUS_EPS), u, mode)?;
                if bs.is_delta {
                    bs.pdf *= p;
                } else {
                    // The density and value of the whole mixture (both components' smooth parts).
                    let f = bl.a.eval(ctx, wo, bs.wi, mode) * (1.0 - w)
                        + bl.b.eval(ctx, wo, bs.wi, mode) * w;
                    let pdf = bl.a.pdf_solid_angle(ctx, wo, bs.wi) * (1.0 - w)
                        + bl.b.pdf_solid_angle(ctx, wo, bs.wi) * w;
                    if !(pdf > 0.0) || !pdf.is_finite() {
                        return None;
                    }
                    bs.pdf = pdf;
                    bs.weight = f * (bs.wi.z.abs() / pdf);
                }
                Some(bs)
            }
            BsdfModel::TwoSided(t) => {
                if wo.z >= 0.0 {
                    t.front.sample(ctx, wo, u_lobe, u, mode)
                } else {
                    let mut bs = t.back.sample(ctx, flip_z(wo, -1.0), u_lobe, u, mode)?;
                    bs.wi = flip_z(bs.wi, -1.0);
                    Some(bs)
                }
            }
            BsdfModel::Perturbed(p) => p.sample(ctx, wo, u_lobe, u, mode),
        }?;
        bs.wi = flip_z(bs.wi, s);
        Some(bs)
    }

    /// The Mitsuba plugin names of the model and its nesting, e.g. `twosided mask(roughplastic)`.
    pub fn describe(&self) -> String {
        let inner = match &self.model {
            BsdfModel::Diffuse(_) => "diffuse".to_string(),
            BsdfModel::Conductor(_) => "conductor".to_string(),
            BsdfModel::RoughConductor(_) => "roughconductor".to_string(),
            BsdfModel::Dielectric(_) => "dielectric".to_string(),
            BsdfModel::ThinDielectric(_) => "thindielectric".to_string(),
            BsdfModel::RoughDielectric(_) => "roughdielectric".to_string(),
            BsdfModel::Plastic(_) => "plastic".to_string(),
            BsdfModel::RoughPlastic(_) => "roughplastic".to_string(),
            BsdfModel::Ward(_) => "ward".to_string(),
            BsdfModel::Null => "null".to_string(),
            BsdfModel::Principled(_) => "principled".to_string(),
            BsdfModel::PrincipledThin(_) => "principledthin".to_string(),
            BsdfModel::Mask(m) => format!("mask({})", m.nested.describe()),
            BsdfModel::Blend(b) => format!("blendbsdf({}, {})", b.a.describe(), b.b.describe()),
            BsdfModel::TwoSided(t) => {
                format!("twosided({}, {})", t.front.describe(), t.back.describe())
            }
            BsdfModel::Perturbed(p) => {
                let name = match p.perturbation {
                    Perturbation::Bump { .. } => "bumpmap",
                    Perturbation::NormalMap { .. } => "normalmap",
                };
                format!("{name}({})", p.nested.describe())
            }
        };
        if self.two_sided {
            format!("twosided {inner}")
        } else {
            inner
        }
    }

    /// True when every lobe is a Dirac delta (no point in light sampling or virtual lights here).
    pub fn is_delta(&self) -> bool {
        match &self.model {
            BsdfModel::Conductor(_)
            | BsdfModel::Dielectric(_)
            | BsdfModel::ThinDielectric(_)
            | BsdfModel::Null => true,
            BsdfModel::Mask(m) => m.nested.is_delta(),
            BsdfModel::Perturbed(p) => p.nested.is_delta(),
            BsdfModel::Blend(b) => b.a.is_delta() && b.b.is_delta(),
            BsdfModel::TwoSided(t) => t.front.is_delta() && t.back.is_delta(),
            _ => false,
        }
    }

    /// True when the non-delta part is a plain Lambertian lobe (sampling it adds nothing to
    /// cone sampling of a virtual spherical light). Never for a perturbed frame: its
    /// shadowing term and side rules are not Lambertian.
    pub fn is_lambertian(&self) -> bool {
        match &self.model {
            BsdfModel::Diffuse(_) => true,
            BsdfModel::TwoSided(t) => t.front.is_lambertian() && t.back.is_lambertian(),
            _ => false,
        }
    }

    /// The reflectance ρ at `ctx` when, for this `wo` (local frame), the BSDF is Lambertian:
    /// f(wo, wi) = ρ/π for every wi strictly on wo's side of the shading plane and 0 on the
    /// other (what [`Self::eval`] returns for `diffuse`, one- or two-sided). `None` for other
    /// models and for a `wo` in the plane or on a one-sided diffuse's back.
    pub fn lambertian_reflectance(&self, ctx: &ShadingContext, wo: Vec3) -> Option<Rgb> {
        let wo = flip_z(wo, self.side(wo));
        match &self.model {
            BsdfModel::Diffuse(b) => (wo.z > 0.0).then(|| b.reflectance.eval(ctx.uv)),
            BsdfModel::TwoSided(t) => {
                if wo.z >= 0.0 {
                    t.front.lambertian_reflectance(ctx, wo)
                } else {
                    t.back.lambertian_reflectance(ctx, flip_z(wo, -1.0))
                }
            }
            _ => None,
        }
    }

    /// True when the non-delta part can carry light through the surface (rough dielectrics, the
    /// principled models with a transmissive lobe);
    /// a surface that does not may ignore light from behind its tangent plane.
    pub fn transmits(&self) -> bool {
        match &self.model {
            BsdfModel::RoughDielectric(_) => true,
            BsdfModel::Principled(b) => !is_constant_zero(&b.spec_trans),
            BsdfModel::PrincipledThin(b) => {
                !is_constant_zero(&b.spec_trans) || !is_constant_zero(&b.diff_trans)
            }
            BsdfModel::Mask(m) => m.nested.transmits(),
            BsdfModel::Perturbed(p) => p.nested.transmits(),
            BsdfModel::Blend(b) => b.a.transmits() || b.b.transmits(),
            BsdfModel::TwoSided(t) => t.front.transmits() || t.back.transmits(),
            _ => false,
        }
    }

    /// Diffuse albedo of the model seen from the side of `w` (local frame; zero for models
    /// without a diffuse lobe or for a black side); used for the classic diffuse-only VPL
    /// emission. Plastics report their base layer's reflectance, as Mitsuba's
    /// `eval_diffuse_reflectance`.
    pub fn diffuse_reflectance(&self, ctx: &ShadingContext, w: Vec3) -> Rgb {
        let w = flip_z(w, self.side(w));
        let uv = ctx.uv;
        match &self.model {
            // Mitsuba's `eval_diffuse_reflectance` of the thin sheet: its base colour, either side.
            BsdfModel::PrincipledThin(b) => b.base_color.eval(uv),
            _ if !(w.z > 0.0)
                && !matches!(self.model, BsdfModel::TwoSided(_) | BsdfModel::Perturbed(_)) =>
            {
                Rgb::ZERO
            }
            BsdfModel::Diffuse(b) => b.reflectance.eval(uv),
            BsdfModel::Plastic(b) => b.diffuse_reflectance.eval(uv),
            BsdfModel::RoughPlastic(b) => b.diffuse_reflectance.eval(uv),
            BsdfModel::Ward(b) => b.diffuse_reflectance.eval(uv),
            BsdfModel::Principled(b) => b.base_color.eval(uv),
            BsdfModel::Mask(m) => {
                m.nested.diffuse_reflectance(ctx, w) * clamp01(m.opacity.eval_f(uv))
            }
            // Mitsuba's adapters report the nested BSDF's (`eval_diffuse_reflectance`).
            BsdfModel::Perturbed(p) => p.diffuse_reflectance(ctx, w),
            BsdfModel::Blend(bl) => {
                let t = clamp01(bl.weight.eval_f(uv));
                bl.a.diffuse_reflectance(ctx, w) * (1.0 - t) + bl.b.diffuse_reflectance(ctx, w) * t
            }
            BsdfModel::TwoSided(t) => {
                if w.z >= 0.0 {
                    t.front.diffuse_reflectance(ctx, w)
                } else {
                    t.back.diffuse_reflectance(ctx, flip_z(w, -1.0))
                }
            }
            _ => Rgb::ZERO,
        }
    }
}

/// The pass-through lobe of `mask` and `null`, chosen with probability `pdf`: wi = −wo, weight 1.
fn pass_through(wo: Vec3, pdf: f32) -> Option<BsdfSample> {
    if !(pdf > 0.0) || !wo.is_finite() {
        return None;
    }
    Some(BsdfSample {
        wi: -wo,
        weight: Rgb::ONE,
        pdf,
        is_delta: true,
        eta: 1.0,
    })
}

/// Whether a texture is the constant 0 (a lobe weight that switches its lobe off everywhere).
fn is_constant_zero(t: &Texture) -> bool {
    t.as_constant() == Some(Rgb::ZERO)
}

/// The largest f32 below 1 (keeps rescaled lobe numbers in [0, 1)).
const ONE_MINUS_EPS: f32 = 1.0 - f32::EPSILON / 2.0;

#[inline]
fn flip_z(v: Vec3, s: f32) -> Vec3 {
    Vec3::new(v.x, v.y, v.z * s)
}

/// Mirror reflection about the normal (+z).
#[inline]
pub(crate) fn reflect_z(w: Vec3) -> Vec3 {
    Vec3::new(-w.x, -w.y, w.z)
}
