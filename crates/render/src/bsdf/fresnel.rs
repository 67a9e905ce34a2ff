//! Fresnel reflectance of dielectric and conductor interfaces, unpolarised (the mean of the s- and
//! p-polarised reflectances), as Mitsuba 3 computes them (`include/mitsuba/render/fresnel.h`).
//!
//! * Dielectric: the exact Fresnel equations (Born & Wolf, *Principles of Optics*, §1.5.2) with
//!   Snell's law for the transmitted cosine and total internal reflection (F = 1) when
//!   sin θt > 1.
//! * Conductor: the exact reflectance of an interface with complex relative index η + iκ, in the
//!   closed form of Moeller, *Optics* (1988), which Mitsuba uses: with c = cos θi, s² = 1 − c²,
//!   t0 = η² − κ² − s², a² + b² = √(t0² + 4η²κ²), a = √((a² + b² + t0)/2),
//!   Rs = (a²+b² + c² − 2ac)/(a²+b² + c² + 2ac),
//!   Rp = Rs·((a²+b²)c² + s⁴ − 2ac·s²)/((a²+b²)c² + s⁴ + 2ac·s²), F = (Rs + Rp)/2.
//!   `η = 0, κ = 1` gives F = 1 at every angle (Mitsuba's `none` material, a perfect mirror).
//!
//! Everything is computed in `f64` internally (cheap, and it keeps grazing angles accurate).

use crate::math::Rgb;

/// Result of [`fresnel_dielectric`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DielectricFresnel {
    /// Unpolarised reflectance F ∈ [0, 1] (1 under total internal reflection).
    pub reflectance: f32,
    /// Cosine of the transmitted direction with the normal, with the sign *opposite* to
    /// `cos_theta_i` (the transmitted ray is on the other side); 0 under total internal
    /// reflection.
    pub cos_theta_t: f32,
    /// Relative index in the direction of travel, η_transmitted / η_incident.
    pub eta_it: f32,
    /// Its reciprocal η_incident / η_transmitted (the factor that scales the tangential
    /// components of the refracted direction).
    pub eta_ti: f32,
}

/// Unpolarised Fresnel reflectance of a dielectric interface.
///
/// `cos_theta_i` is the cosine of the incident direction with the normal (positive: arriving from
/// the outside, the side the normal points to); `eta` is the relative index interior/exterior.
/// Index-matched (`eta == 1`) gives F = 0; exactly grazing incidence gives F = 1.
pub fn fresnel_dielectric(cos_theta_i: f32, eta: f32) -> DielectricFresnel {
    let (reflectance, cos_theta_t, eta_it, eta_ti) =
        fresnel_dielectric64(cos_theta_i as f64, eta as f64);
    DielectricFresnel {
        reflectance: reflectance as f32,
        cos_theta_t: cos_theta_t as f32,
        eta_it: eta_it as f32,
        eta_ti: eta_ti as f32,
    }
}

/// [`fresnel_dielectric`] in double precision, for callers whose cosine is a double (near
/// total internal reflection a cosine rounded to single precision moves F visibly):
/// (reflectance, cos θt, η_it, η_ti).
pub fn fresnel_dielectric64(ci: f64, eta: f64) -> (f64, f64, f64, f64) {
    let outside = ci >= 0.0;
    let (eta_it, eta_ti) = if outside {
        (eta, 1.0 / eta)
    } else {
        (1.0 / eta, eta)
    };
    let ci_abs = ci.abs().min(1.0);
    // Snell: sin²θt = sin²θi · (η_i/η_t)².
    let cos_t2 = 1.0 - (1.0 - ci_abs * ci_abs) * eta_ti * eta_ti;
    let tir = !(cos_t2 > 0.0);
    let ct_abs = if tir { 0.0 } else { cos_t2.sqrt() };

    let reflectance = if eta == 1.0 {
        0.0
    } else if ci_abs == 0.0 || tir || !eta.is_finite() || eta <= 0.0 {
        1.0
    } else {
        let rs = (ci_abs - eta_it * ct_abs) / (ci_abs + eta_it * ct_abs);
        let rp = (ct_abs - eta_it * ci_abs) / (ct_abs + eta_it * ci_abs);
        (0.5 * (rs * rs + rp * rp)).clamp(0.0, 1.0)
    };
    let cos_theta_t = if outside { -ct_abs } else { ct_abs };
    (reflectance, cos_theta_t, eta_it, eta_ti)
}

/// The s- and p-polarised reflectances (Rs, Rp) of a conductor with complex relative index
/// `eta + i k`, for light arriving from outside at cosine `cos_theta_i` (clamped to [0, 1]).
pub fn fresnel_conductor_sp(cos_theta_i: f64, eta: f64, k: f64) -> (f64, f64) {
    let c = cos_theta_i.clamp(0.0, 1.0);
    let c2 = c * c;
    let s2 = 1.0 - c2;
    let s4 = s2 * s2;
    let t0 = eta * eta - k * k - s2;
    let a2b2 = (t0 * t0 + 4.0 * eta * eta * k * k).max(0.0).sqrt();
    let a = (0.5 * (a2b2 + t0)).max(0.0).sqrt();
    let term1 = a2b2 + c2;
    let term2 = 2.0 * c * a;
    let rs = if term1 + term2 > 0.0 {
        (term1 - term2) / (term1 + term2)
    } else {
        1.0
    };
    let term3 = a2b2 * c2 + s4;
    let term4 = term2 * s2;
    let rp = if term3 + term4 > 0.0 {
        rs * (term3 - term4) / (term3 + term4)
    } else {
        rs
    };
    (rs, rp)
}

/// Unpolarised reflectance of a conductor with complex relative index `eta + i k` for light
/// arriving from outside at cosine `cos_theta_i`.
pub fn fresnel_conductor(cos_theta_i: f32, eta: f32, k: f32) -> f32 {
    let (rs, rp) = fresnel_conductor_sp(cos_theta_i as f64, eta as f64, k as f64);
    let f = 0.5 * (rs + rp);
    if f.is_finite() {
        f.clamp(0.0, 1.0) as f32
    } else {
        0.0
    }
}

/// [`fresnel_conductor`] per RGB channel.
pub fn fresnel_conductor_rgb(cos_theta_i: f32, eta: Rgb, k: Rgb) -> Rgb {
    Rgb::new(
        fresnel_conductor(cos_theta_i, eta.x, k.x),
        fresnel_conductor(cos_theta_i, eta.y, k.y),
        fresnel_conductor(cos_theta_i, eta.z, k.z),
    )
}

/// Diffuse Fresnel reflectance F_dr(η): the fraction of uniformly diffuse (cosine-weighted)
/// light reflected by a dielectric boundary of relative index `eta`, by the polynomial fits
/// Mitsuba 3 uses (`fresnel_diffuse_reflectance` in `fresnel.h`): Egan & Hilgeman (1973),
/// F_dr ≈ −1.4399η² + 0.7099η + 0.6681 + 0.0636/η for η < 1, and d'Eon & Irving (2011), a quintic
/// in 1/η (coefficients 0.919317, −3.4793, 6.75335, −7.80989, 4.98554, −1.36881), for η ≥ 1.
pub fn fresnel_diffuse_reflectance(eta: f32) -> f32 {
    let eta = eta as f64;
    if !(eta > 0.0) || !eta.is_finite() {
        return 1.0;
    }
    let r = if eta < 1.0 {
        -1.4399 * eta * eta + 0.7099 * eta + 0.6681 + 0.0636 / eta
    } else {
        let x = 1.0 / eta;
        let c = [0.919317, -3.4793, 6.75335, -7.80989, 4.98554, -1.36881];
        c.iter().rev().fold(0.0, |acc, &k| acc * x + k)
    };
    r as f32
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dielectric_normal_incidence() {
        for eta in [1.33f32, 1.5, 2.4, 1.0 / 1.5] {
            let f = fresnel_dielectric(1.0, eta);
            let want = ((eta - 1.0) / (eta + 1.0)).powi(2);
            assert!((f.reflectance - want).abs() < 1e-6, "{eta}: {f:?}");
            assert!((f.cos_theta_t + 1.0).abs() < 1e-6);
            assert_eq!(f.eta_it, eta);
        }
    }

    #[test]
    fn dielectric_index_matched_and_grazing() {
        assert_eq!(fresnel_dielectric(0.3, 1.0).reflectance, 0.0);
        assert_eq!(fresnel_dielectric(0.0, 1.5).reflectance, 1.0);
        // F increases monotonically to 1 towards grazing (from outside).
        let mut prev = 0.0;
        for i in 0..=1000 {
            let c = 1.0 - i as f32 / 1000.0;
            let f = fresnel_dielectric(c, 1.5).reflectance;
            assert!(f >= prev - 1e-6, "not monotone at cos {c}");
            prev = f;
        }
        assert!(fresnel_dielectric(1e-4, 1.5).reflectance > 0.99);
    }

    #[test]
    fn dielectric_snell_and_tir() {
        let eta = 1.5f32;
        // From outside: sin θt = sin θi / η, transmitted cosine negative.
        let ci = 0.6f32;
        let f = fresnel_dielectric(ci, eta);
        let si = (1.0 - ci * ci).sqrt();
        let st = (1.0 - f.cos_theta_t * f.cos_theta_t).sqrt();
        assert!((si - eta * st).abs() < 1e-5);
        assert!(f.cos_theta_t < 0.0);
        // From inside beyond the critical angle sin θc = 1/η: total internal reflection.
        let crit_cos = (1.0 - 1.0 / (eta * eta)).sqrt();
        let inside = fresnel_dielectric(-(crit_cos - 0.01), eta);
        assert_eq!(inside.reflectance, 1.0);
        assert_eq!(inside.cos_theta_t, 0.0);
        let below = fresnel_dielectric(-(crit_cos + 0.01), eta);
        assert!(below.reflectance < 1.0 && below.cos_theta_t > 0.0);
        assert!((below.eta_it - 1.0 / eta).abs() < 1e-7);
    }

    #[test]
    fn dielectric_brewster_angle_zeroes_rp() {
        // At tan θB = η the p-polarised reflectance vanishes, so F = Rs/2.
        let eta = 1.5f64;
        let theta_b = eta.atan();
        let c = theta_b.cos();
        let (rs, rp) = fresnel_conductor_sp(c, eta, 0.0);
        assert!(rp.abs() < 1e-12, "Rp at Brewster = {rp}");
        let f = fresnel_dielectric(c as f32, eta as f32).reflectance as f64;
        assert!((f - rs / 2.0).abs() < 1e-6);
    }

    #[test]
    fn conductor_reduces_to_dielectric_at_zero_k() {
        for eta in [1.2f32, 1.5, 2.0, 3.0] {
            for i in 0..=50 {
                let c = i as f32 / 50.0;
                let fc = fresnel_conductor(c, eta, 0.0);
                let fd = fresnel_dielectric(c, eta).reflectance;
                assert!((fc - fd).abs() < 1e-5, "eta {eta} cos {c}: {fc} vs {fd}");
            }
        }
    }

    #[test]
    fn diffuse_fresnel_reflectance_matches_the_hemispherical_integral() {
        // F_dr(η) = 2 ∫₀¹ F(μ, η) μ dμ (light arriving from the side with index 1 onto η).
        for eta in [0.5f32, 1.0 / 1.5, 1.33, 1.5, 2.0] {
            let n = 20_000;
            let mut acc = 0.0f64;
            for i in 0..n {
                let mu = (i as f64 + 0.5) / n as f64;
                acc += fresnel_dielectric(mu as f32, eta).reflectance as f64 * mu;
            }
            let exact = 2.0 * acc / n as f64;
            let fit = fresnel_diffuse_reflectance(eta) as f64;
            assert!((fit - exact).abs() < 0.01, "η {eta}: fit {fit} vs {exact}");
        }
    }

    #[test]
    fn conductor_none_material_is_a_perfect_mirror() {
        for i in 0..=20 {
            let c = i as f32 / 20.0;
            assert!((fresnel_conductor(c, 0.0, 1.0) - 1.0).abs() < 1e-6);
        }
    }

    #[test]
    fn conductor_normal_incidence_and_grazing() {
        // Normal incidence: ((η−1)² + κ²)/((η+1)² + κ²).
        let (eta, k) = (0.2f32, 3.9f32);
        let want = ((eta - 1.0).powi(2) + k * k) / ((eta + 1.0).powi(2) + k * k);
        assert!((fresnel_conductor(1.0, eta, k) - want).abs() < 1e-6);
        assert!((fresnel_conductor(0.0, eta, k) - 1.0).abs() < 1e-6);
        assert!(fresnel_conductor(1e-3, eta, k) > 0.99);
        let rgb = fresnel_conductor_rgb(1.0, Rgb::splat(eta), Rgb::new(k, 0.0, 1.0));
        assert!((rgb.x - want).abs() < 1e-6);
        assert!((rgb.z - fresnel_conductor(1.0, eta, 1.0)).abs() < 1e-7);
    }
}
