//! Microfacet distributions (Beckmann, GGX) with Smith shadowing, as Mitsuba 3 defines them
//! (`include/mitsuba/render/microfacet.h`).
//!
//! Sources for the formulas:
//! * D(m): Walter, Marschner, Li, Torrance 2007, "Microfacet Models for Refraction through Rough
//!   Surfaces", eq. 25 (Beckmann) and eq. 33 (GGX), in their anisotropic form with roughness
//!   α_u along the tangent (x) and α_v along the bitangent (y) (Heitz 2014, "Understanding the
//!   Masking-Shadowing Function in Microfacet-Based BRDFs", eqs. 80 and 85).
//! * G1: Smith masking. GGX uses the exact G1 = 2 / (1 + √(1 + α²tan²θ)) (Walter 2007 eq. 34 with
//!   the projected roughness α² = α_u² cos²φ + α_v² sin²φ, Heitz 2014 §5.3). Beckmann uses, as
//!   Mitsuba does, Walter 2007's rational approximation of eq. 27 (eq. 27's right-hand side with
//!   a = 1/(α tan θ): G1 ≈ (3.535a + 2.181a²)/(1 + 2.276a + 2.577a²) for a < 1.6, else 1). G1 is
//!   zero when (v·m)·cos θ_v ≤ 0 (the back of a facet is never seen), 1 at normal incidence.
//! * G: the separable product G1(wi, m)·G1(wo, m) (Walter 2007 eq. 23), Mitsuba's choice — not the
//!   height-correlated form.
//! * Sampling the distribution of visible normals D_wo(m) = G1(wo) max(0, wo·m) D(m) / cos θo
//!   (Heitz & d'Eon 2014, "Importance Sampling Microfacet-Based BSDFs using the Distribution of
//!   Visible Normals", eq. 2) for GGX by Heitz 2018, "Sampling the GGX Distribution of Visible
//!   Normals" (JCGT 7(4), Listing 1): stretch, sample the projected hemisphere, unstretch. Its
//!   density is exact because GGX's G1 is exact.
//! * Sampling D(m) cos θm (Walter 2007 eqs. 28–29 and 35–36), used for Beckmann and whenever
//!   `sample_visible` is off. We sample the slopes directly: in normalised slope space
//!   (x/α_u, y/α_v) the slope density is radially symmetric, e^{-r²}/π for Beckmann and
//!   1/(π(1 + r²)²) for GGX, so r² = −ln(1 − u₁) or u₁/(1 − u₁) and φ = 2πu₂ invert it exactly,
//!   for isotropic and anisotropic roughness alike.
//!
//! Deviation from Mitsuba, on purpose: Mitsuba samples Beckmann's visible normals by a numerical
//! inversion (Jakob 2014) whose density it reports with the *approximate* rational G1, so its pdf
//! is not exactly the density of its samples. Here Beckmann always samples D(m) cos θm, whose pdf
//! is exact. The BSDF value (and so the image's expectation) is Mitsuba's; only the variance
//! differs.

use crate::math::{Vec2, Vec3};
use crate::texture::Texture;
use std::f64::consts::PI;

/// The stretched view `vh` of the visible-normal sampler and its tangents `t1`, `t2`
/// ([`Microfacet::visible_frame`]), shared by every sample for one view.
#[derive(Clone, Copy, Debug)]
pub(crate) struct VisibleFrame {
    vh: [f64; 3],
    t1: [f64; 3],
    t2: [f64; 3],
}

/// Which normal distribution function.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MicrofacetDistribution {
    /// Beckmann (Gaussian slopes); α is the RMS slope times √2.
    Beckmann,
    /// GGX / Trowbridge–Reitz (long-tailed).
    Ggx,
}

/// Mitsuba's lower bound on the roughness (`configure()` clamps α to 10⁻⁴).
pub const MIN_ALPHA: f32 = 1e-4;

/// A microfacet distribution with its roughness: D, Smith G1 and the normal sampling routines.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Microfacet {
    /// The normal distribution function.
    pub distribution: MicrofacetDistribution,
    /// Roughness along the tangent (local x), at least [`MIN_ALPHA`].
    pub alpha_u: f32,
    /// Roughness along the bitangent (local y), at least [`MIN_ALPHA`].
    pub alpha_v: f32,
    /// Sample visible normals (honoured for GGX; Beckmann always samples D cos θm).
    pub sample_visible: bool,
}

/// A vector in double precision (the microfacet terms are evaluated in f64).
#[inline]
pub(crate) fn dv(v: Vec3) -> [f64; 3] {
    [v.x as f64, v.y as f64, v.z as f64]
}

/// Dot product in double precision.
#[inline]
pub(crate) fn dot3(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The unit half vector of `wo` and `wi` in double precision; `None` when they cancel (or the
/// sum is not finite). Shared by the reflection lobes (rough conductor, rough plastic, Ward).
#[inline]
pub(crate) fn half_vector(wo: Vec3, wi: Vec3) -> Option<[f64; 3]> {
    let h = [
        wo.x as f64 + wi.x as f64,
        wo.y as f64 + wi.y as f64,
        wo.z as f64 + wi.z as f64,
    ];
    let l = dot3(h, h).sqrt();
    (l > 0.0 && l.is_finite()).then(|| [h[0] / l, h[1] / l, h[2] / l])
}

#[inline]
fn normalize3(a: [f64; 3]) -> Option<[f64; 3]> {
    let l = dot3(a, a).sqrt();
    if l > 0.0 && l.is_finite() {
        Some([a[0] / l, a[1] / l, a[2] / l])
    } else {
        None
    }
}

impl Microfacet {
    /// A distribution; roughnesses below [`MIN_ALPHA`] (or NaN) are clamped to it, as in Mitsuba.
    pub fn new(
        distribution: MicrofacetDistribution,
        alpha_u: f32,
        alpha_v: f32,
        sample_visible: bool,
    ) -> Self {
        let clamp = |a: f32| if a >= MIN_ALPHA { a } else { MIN_ALPHA };
        Self {
            distribution,
            alpha_u: clamp(alpha_u),
            alpha_v: clamp(alpha_v),
            sample_visible,
        }
    }

    /// The distribution at texture coordinates `uv` of textured roughnesses (scalar lookups).
    #[inline]
    pub fn at_uv(
        distribution: MicrofacetDistribution,
        alpha_u: &Texture,
        alpha_v: &Texture,
        sample_visible: bool,
        uv: Vec2,
    ) -> Self {
        Self::new(
            distribution,
            alpha_u.eval_f(uv),
            alpha_v.eval_f(uv),
            sample_visible,
        )
    }

    /// Whether [`Microfacet::sample_normal`] samples visible normals (rather than D cos θm).
    #[inline]
    pub fn samples_visible_normals(&self) -> bool {
        self.sample_visible && self.distribution == MicrofacetDistribution::Ggx
    }

    /// D(m), the microfacet normal density per unit projected area and solid angle
    /// (∫ D(m) cos θm dωm = 1); zero on the lower hemisphere.
    pub fn d(&self, m: Vec3) -> f32 {
        self.d64(dv(m)) as f32
    }

    pub(crate) fn d64(&self, m: [f64; 3]) -> f64 {
        let (au, av) = (self.alpha_u as f64, self.alpha_v as f64);
        let c = m[2];
        if !(c > 0.0) {
            return 0.0;
        }
        let c2 = c * c;
        let xu = m[0] / au;
        let yv = m[1] / av;
        let r = match self.distribution {
            MicrofacetDistribution::Beckmann => {
                (-(xu * xu + yv * yv) / c2).exp() / (PI * au * av * c2 * c2)
            }
            MicrofacetDistribution::Ggx => {
                let t = xu * xu + yv * yv + c2;
                1.0 / (PI * au * av * t * t)
            }
        };
        if r.is_finite() && r * c > 1e-20 {
            r
        } else {
            0.0
        }
    }

    /// Smith's masking function G1(v, m) for direction `v` and microfacet normal `m`.
    pub fn smith_g1(&self, v: Vec3, m: Vec3) -> f32 {
        self.g1_64(dv(v), dv(m)) as f32
    }

    pub(crate) fn g1_64(&self, v: [f64; 3], m: [f64; 3]) -> f64 {
        // Back of the facet seen from the front, or the other way round.
        if !(dot3(v, m) * v[2] > 0.0) {
            return 0.0;
        }
        let (au, av) = (self.alpha_u as f64, self.alpha_v as f64);
        let xy = (au * v[0]).powi(2) + (av * v[1]).powi(2);
        if xy == 0.0 {
            return 1.0;
        }
        let tan2 = xy / (v[2] * v[2]);
        match self.distribution {
            MicrofacetDistribution::Beckmann => {
                let a = 1.0 / tan2.sqrt();
                if a >= 1.6 {
                    1.0
                } else {
                    (3.535 * a + 2.181 * a * a) / (1.0 + 2.276 * a + 2.577 * a * a)
                }
            }
            MicrofacetDistribution::Ggx => 2.0 / (1.0 + (1.0 + tan2).sqrt()),
        }
    }

    /// Separable Smith shadowing-masking G1(wi, m)·G1(wo, m).
    pub fn g(&self, wi: Vec3, wo: Vec3, m: Vec3) -> f32 {
        (self.g1_64(dv(wi), dv(m)) * self.g1_64(dv(wo), dv(m))) as f32
    }

    /// Solid-angle density of the normal `m` produced by [`Microfacet::sample_normal`] for the
    /// view direction `wo` (only used when sampling visible normals).
    pub fn pdf_normal(&self, wo: Vec3, m: Vec3) -> f32 {
        self.pdf_normal64(dv(wo), dv(m)) as f32
    }

    pub(crate) fn pdf_normal64(&self, wo: [f64; 3], m: [f64; 3]) -> f64 {
        let d = self.d64(m);
        if d == 0.0 {
            return 0.0;
        }
        if self.samples_visible_normals() {
            if !(wo[2] > 0.0) {
                return 0.0;
            }
            d * self.g1_64(wo, m) * dot3(wo, m).max(0.0) / wo[2]
        } else {
            d * m[2]
        }
    }

    /// Samples a microfacet normal for the view direction `wo` (upper hemisphere) from uniform
    /// `u`; returns the normal and its solid-angle density, or `None` for a degenerate draw.
    pub fn sample_normal(&self, wo: Vec3, u: Vec2) -> Option<(Vec3, f32)> {
        let (m, pdf) = self.sample_normal64(dv(wo), [u.x as f64, u.y as f64])?;
        let mf = Vec3::new(m[0] as f32, m[1] as f32, m[2] as f32);
        Some((mf, pdf as f32))
    }

    pub(crate) fn sample_normal64(&self, wo: [f64; 3], u: [f64; 2]) -> Option<([f64; 3], f64)> {
        let m = self.sample_normal_direction64(wo, u)?;
        let pdf = self.pdf_normal64(wo, m);
        if pdf > 0.0 && pdf.is_finite() {
            Some((m, pdf))
        } else {
            None
        }
    }

    /// The view-dependent part of Heitz 2018's visible-normal sampler (Listing 1): the view
    /// stretched to the α = 1 configuration and its tangent frame. `None` below the horizon.
    pub(crate) fn visible_frame(&self, wo: [f64; 3]) -> Option<VisibleFrame> {
        if !(wo[2] > 0.0) {
            return None;
        }
        let (au, av) = (self.alpha_u as f64, self.alpha_v as f64);
        let vh = normalize3([au * wo[0], av * wo[1], wo[2]])?;
        let lensq = vh[0] * vh[0] + vh[1] * vh[1];
        let t1 = if lensq > 0.0 {
            let l = lensq.sqrt();
            [-vh[1] / l, vh[0] / l, 0.0]
        } else {
            [1.0, 0.0, 0.0]
        };
        // t2 = vh × t1.
        let t2 = [
            vh[1] * t1[2] - vh[2] * t1[1],
            vh[2] * t1[0] - vh[0] * t1[2],
            vh[0] * t1[1] - vh[1] * t1[0],
        ];
        Some(VisibleFrame { vh, t1, t2 })
    }

    /// The visible normal for the uniform disk point (`p1`, `p2`) in `frame`: the half of the
    /// disk the view partly hides is warped, the point lifted onto the hemisphere and the
    /// normal unstretched (Heitz 2018, Listing 1).
    #[inline]
    pub(crate) fn visible_normal(
        &self,
        frame: &VisibleFrame,
        p1: f64,
        p2: f64,
    ) -> Option<[f64; 3]> {
        let (au, av) = (self.alpha_u as f64, self.alpha_v as f64);
        let VisibleFrame { vh, t1, t2 } = frame;
        let s = 0.5 * (1.0 + vh[2]);
        let p2 = (1.0 - s) * (1.0 - p1 * p1).max(0.0).sqrt() + s * p2;
        let pz = (1.0 - p1 * p1 - p2 * p2).max(0.0).sqrt();
        let nh = [
            p1 * t1[0] + p2 * t2[0] + pz * vh[0],
            p1 * t1[1] + p2 * t2[1] + pz * vh[1],
            p1 * t1[2] + p2 * t2[2] + pz * vh[2],
        ];
        // Unstretch.
        normalize3([au * nh[0], av * nh[1], nh[2].max(0.0)])
    }

    /// The normal of [`Self::sample_normal64`] without its density, for callers that evaluate
    /// the density of the whole BSDF afterwards anyway (the density would be computed twice).
    /// Returns a normal where `sample_normal64` may still reject it for a zero density.
    pub(crate) fn sample_normal_direction64(&self, wo: [f64; 3], u: [f64; 2]) -> Option<[f64; 3]> {
        let (au, av) = (self.alpha_u as f64, self.alpha_v as f64);
        let m = if self.samples_visible_normals() {
            if !(wo[2] > 0.0) {
                return None;
            }
            let frame = self.visible_frame(wo)?;
            // Uniform point on the disk.
            let r = u[0].sqrt();
            let phi = 2.0 * PI * u[1];
            self.visible_normal(&frame, r * phi.cos(), r * phi.sin())?
        } else {
            // Radially symmetric normalised slopes: r² by inversion of its CDF, φ uniform.
            let u0 = u[0].clamp(0.0, 1.0);
            let r2 = match self.distribution {
                MicrofacetDistribution::Beckmann => -(1.0 - u0).ln(),
                MicrofacetDistribution::Ggx => u0 / (1.0 - u0),
            };
            if !r2.is_finite() {
                return None;
            }
            let r = r2.sqrt();
            let phi = 2.0 * PI * u[1];
            let (sx, sy) = (au * r * phi.cos(), av * r * phi.sin());
            normalize3([-sx, -sy, 1.0])?
        };
        Some(m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Integral of f(m) over the upper hemisphere of normals, by adaptive Gauss–Legendre in
    /// (θ, φ) (testkit); the horizon lies on a grid line.
    fn integrate_hemisphere(f: impl Fn([f64; 3]) -> f64) -> f64 {
        testkit::quadrature::integrate_sphere_adaptive(
            |w| if w[2] > 0.0 { f(w) } else { 0.0 },
            32,
            32,
            1e-9,
        )
    }

    fn models() -> Vec<Microfacet> {
        let mut v = Vec::new();
        for dist in [
            MicrofacetDistribution::Beckmann,
            MicrofacetDistribution::Ggx,
        ] {
            for (au, av) in [(0.05, 0.05), (0.2, 0.2), (0.5, 0.5), (1.0, 1.0), (0.1, 0.4)] {
                v.push(Microfacet::new(dist, au, av, true));
            }
        }
        v
    }

    #[test]
    fn projected_area_of_d_is_one() {
        for mf in models() {
            let i = integrate_hemisphere(|m| mf.d64(m) * m[2]);
            assert!((i - 1.0).abs() < 1e-4, "{mf:?}: ∫D cos = {i}");
        }
    }

    /// The "weak white furnace" (Heitz 2014 eq. 18): ∫ G1(wo, m) D(m) max(0, wo·m) dm = cos θo.
    /// Exact for GGX; Beckmann's rational G1 is within 0.35 % of the exact one (Walter 2007).
    #[test]
    fn weak_white_furnace() {
        for mf in models() {
            let tol = match mf.distribution {
                MicrofacetDistribution::Ggx => 2e-4,
                MicrofacetDistribution::Beckmann => 4e-3,
            };
            for theta_deg in [0.0f64, 30.0, 60.0, 85.0] {
                let t = theta_deg.to_radians();
                let phi = 0.7f64;
                let wo = [t.sin() * phi.cos(), t.sin() * phi.sin(), t.cos()];
                let i =
                    integrate_hemisphere(|m| mf.g1_64(wo, m) * mf.d64(m) * dot3(wo, m).max(0.0));
                let rel = (i - wo[2]).abs() / wo[2];
                assert!(rel < tol, "{mf:?} θo={theta_deg}: {i} vs {}", wo[2]);
            }
        }
    }

    #[test]
    fn g1_special_cases() {
        for dist in [
            MicrofacetDistribution::Beckmann,
            MicrofacetDistribution::Ggx,
        ] {
            let mf = Microfacet::new(dist, 0.3, 0.3, true);
            let n = Vec3::Z;
            assert_eq!(mf.smith_g1(Vec3::Z, n), 1.0, "normal incidence");
            let grazing = Vec3::new(1.0, 0.0, 0.0);
            assert_eq!(mf.smith_g1(grazing, n), 0.0);
            // Back-facing facet.
            let m = Vec3::new(0.8, 0.0, 0.6);
            let v = Vec3::new(-0.9, 0.0, (1.0f32 - 0.81).sqrt());
            assert_eq!(mf.smith_g1(v, m), 0.0);
            // Monotone decreasing towards grazing, up to Mitsuba's rational Beckmann fit, which
            // overshoots 1 by at most 6·10⁻⁵ just below a = 1.6 (kept: it is the model we match).
            let mut prev = 1.0;
            for i in 0..=89 {
                let t = (i as f32).to_radians();
                let g = mf.smith_g1(Vec3::new(t.sin(), 0.0, t.cos()), n);
                assert!(
                    g <= prev + 1e-4 && g > 0.0 && g < 1.0001,
                    "θ = {i}°: G1 = {g}"
                );
                prev = g;
            }
        }
    }

    #[test]
    fn clamps_tiny_roughness_and_survives_degenerate_input() {
        let mf = Microfacet::new(MicrofacetDistribution::Ggx, 0.0, f32::NAN, true);
        assert_eq!((mf.alpha_u, mf.alpha_v), (MIN_ALPHA, MIN_ALPHA));
        assert!(mf.d(Vec3::Z).is_finite());
        assert!(
            mf.sample_normal(Vec3::new(1.0, 0.0, 0.0), Vec2::splat(0.5))
                .is_none()
        );
        for dist in [
            MicrofacetDistribution::Beckmann,
            MicrofacetDistribution::Ggx,
        ] {
            let mf = Microfacet::new(dist, 0.3, 0.3, true);
            for u in [
                Vec2::ZERO,
                Vec2::new(0.9999999, 0.0),
                Vec2::new(0.5, 0.9999999),
            ] {
                if let Some((m, pdf)) = mf.sample_normal(Vec3::new(0.0, 0.99999, 0.0045), u) {
                    assert!(m.is_finite() && pdf.is_finite() && pdf > 0.0);
                }
            }
        }
    }
}
