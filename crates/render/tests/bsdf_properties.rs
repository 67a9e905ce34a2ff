//! Deterministic property tests of the BSDFs (docs/algorithms.md §8.1): sample/eval/pdf consistency,
//! white-furnace energy, reciprocity, the smooth conductor and dielectric lobes, two-sidedness
//! and degenerate inputs. Monte Carlo checks use fixed-seed `Pcg32` streams and state their sample
//! counts; tolerances are 5 standard errors unless a bound is exact.

use render::bsdf::fresnel::{fresnel_conductor, fresnel_dielectric};
use render::bsdf::{
    Bsdf, BsdfModel, Conductor, Dielectric, Diffuse, MicrofacetDistribution, RoughConductor,
    ShadingContext, TransportMode,
};
use render::math::{Rgb, Vec2, Vec3};

/// Texture coordinates of every query (the models under test are untextured).
const C: ShadingContext = ShadingContext::new(Vec2::ZERO);
use render::sampling::Pcg32;
use testkit::quadrature::integrate_sphere_adaptive;
use testkit::stats::mean_and_stderr;

const MODE: TransportMode = TransportMode::Radiance;

fn wo_at(theta_deg: f32, phi: f32) -> Vec3 {
    let t = theta_deg.to_radians();
    Vec3::new(t.sin() * phi.cos(), t.sin() * phi.sin(), t.cos())
}

fn rough(
    d: MicrofacetDistribution,
    au: f32,
    av: f32,
    visible: bool,
    white: bool,
) -> RoughConductor {
    let (eta, k) = if white {
        (Rgb::ZERO, Rgb::ONE)
    } else {
        (Rgb::new(0.143, 0.374, 1.442), Rgb::new(3.983, 2.385, 1.603))
    };
    RoughConductor {
        distribution: d,
        alpha_u: au.into(),
        alpha_v: av.into(),
        eta,
        k,
        specular_reflectance: Rgb::ONE.into(),
        sample_visible: visible,
    }
}

/// All non-delta models under test.
fn glossy_models(white: bool) -> Vec<(String, Bsdf)> {
    let mut v = vec![(
        "diffuse".to_string(),
        Bsdf::new(BsdfModel::Diffuse(Diffuse {
            reflectance: Rgb::new(0.2, 0.5, 0.8).into(),
        })),
    )];
    for d in [
        MicrofacetDistribution::Beckmann,
        MicrofacetDistribution::Ggx,
    ] {
        for (au, av) in [
            (0.01, 0.01),
            (0.05, 0.05),
            (0.2, 0.2),
            (0.5, 0.5),
            (1.0, 1.0),
            (0.1, 0.4),
        ] {
            for visible in [true, false] {
                v.push((
                    format!("{d:?} α=({au},{av}) visible={visible}"),
                    Bsdf::new(BsdfModel::RoughConductor(rough(d, au, av, visible, white))),
                ));
            }
        }
    }
    v
}

fn rel_err(a: f32, b: f32) -> f32 {
    (a - b).abs() / a.abs().max(b.abs()).max(1e-30)
}

#[test]
fn sample_weight_and_pdf_agree_with_eval_and_pdf() {
    // 2000 samples per (model, θo), θo ∈ {0, 30, 60, 85}°.
    for (name, bsdf) in glossy_models(false) {
        for (k, theta) in [0.0, 30.0, 60.0, 85.0].into_iter().enumerate() {
            let wo = wo_at(theta, 1.1);
            let mut rng = Pcg32::new(11, k as u64);
            for _ in 0..2000 {
                let Some(s) = bsdf.sample(&C, wo, rng.next_f32(), rng.next_2d(), MODE) else {
                    continue;
                };
                assert!(!s.is_delta && s.pdf > 0.0 && s.wi.z > 0.0, "{name}");
                assert!(
                    (s.wi.length() - 1.0).abs() < 1e-5,
                    "{name}: |wi| = {}",
                    s.wi.length()
                );
                let pdf = bsdf.pdf_solid_angle(&C, wo, s.wi);
                assert!(
                    rel_err(pdf, s.pdf) < 1e-4,
                    "{name} θo={theta}: pdf {pdf} vs sample {}",
                    s.pdf
                );
                let f = bsdf.eval(&C, wo, s.wi, MODE);
                let expect = f * s.wi.z.abs() / s.pdf;
                for c in 0..3 {
                    assert!(
                        rel_err(expect[c], s.weight[c]) < 1e-4
                            || (expect[c] - s.weight[c]).abs() < 1e-7,
                        "{name} θo={theta}: weight {:?} vs eval·cos/pdf {expect:?}",
                        s.weight
                    );
                }
            }
        }
    }
}

/// White furnace: with F = 1 the albedo ∫ f cos dωi is ≤ 1, estimated both by quadrature of
/// `eval` (exact up to 10⁻⁶) and by the mean sample weight (4·10⁴ samples, ±5 standard errors);
/// the two estimates must also agree with each other, which ties `eval` to `sample`.
fn white_furnace(family: &str) {
    for (name, bsdf) in glossy_models(true)
        .into_iter()
        .filter(|(n, _)| n.starts_with(family))
    {
        for (k, theta) in [0.0f32, 30.0, 60.0, 85.0].into_iter().enumerate() {
            let wo = wo_at(theta, 0.4);
            let quad = integrate_sphere_adaptive(
                |w| {
                    let wi = Vec3::new(w[0] as f32, w[1] as f32, w[2] as f32);
                    (bsdf.eval(&C, wo, wi, MODE).y * wi.z.abs()) as f64
                },
                30,
                60,
                1e-9,
            );
            let mut rng = Pcg32::new(23, k as u64);
            let n = 40_000;
            let (mean, se) = mean_and_stderr((0..n).map(|_| {
                bsdf.sample(&C, wo, rng.next_f32(), rng.next_2d(), MODE)
                    .map_or(0.0, |s| s.weight.y as f64)
            }));
            assert!(
                quad <= 1.0 + 1e-4,
                "{name} θo={theta}: quadrature albedo {quad}"
            );
            assert!(
                mean <= 1.0 + 5.0 * se + 1e-6,
                "{name} θo={theta}: MC albedo {mean} ± {se}"
            );
            assert!(
                (mean - quad).abs() <= 5.0 * se + 2e-3,
                "{name} θo={theta}: MC {mean} ± {se} vs quadrature {quad}"
            );
            if name == "diffuse" {
                let rho = 0.5f64; // green channel
                assert!(
                    (quad - rho).abs() < 1e-6 && (mean - rho).abs() < 1e-6,
                    "{quad} {mean}"
                );
            }
        }
    }
}

#[test]
fn white_furnace_diffuse() {
    white_furnace("diffuse");
}

#[test]
fn white_furnace_beckmann() {
    white_furnace("Beckmann");
}

#[test]
fn white_furnace_ggx() {
    white_furnace("Ggx");
}

#[test]
fn glossy_models_are_reciprocal() {
    let mut rng = Pcg32::new(5, 5);
    let mut upper = || {
        let z = rng.next_f32().max(1e-3);
        let r = (1.0 - z * z).sqrt();
        let phi = 2.0 * std::f32::consts::PI * rng.next_f32();
        Vec3::new(r * phi.cos(), r * phi.sin(), z)
    };
    let pairs: Vec<(Vec3, Vec3)> = (0..2000).map(|_| (upper(), upper())).collect();
    for (name, bsdf) in glossy_models(false) {
        for &(a, b) in &pairs {
            let (fab, fba) = (bsdf.eval(&C, a, b, MODE), bsdf.eval(&C, b, a, MODE));
            for c in 0..3 {
                assert!(
                    rel_err(fab[c], fba[c]) < 1e-5 || (fab[c] - fba[c]).abs() < 1e-30,
                    "{name}: f({a}, {b}) = {fab} but f(b, a) = {fba}"
                );
            }
        }
    }
}

#[test]
fn diffuse_is_one_sided_unless_wrapped_two_sided() {
    let model = BsdfModel::Diffuse(Diffuse {
        reflectance: Rgb::splat(0.6).into(),
    });
    let one = Bsdf::new(model.clone());
    let two = Bsdf {
        model,
        two_sided: true,
    };
    let (wo, wi) = (wo_at(40.0, 0.2), wo_at(70.0, 2.5));
    let flip = |v: Vec3| Vec3::new(v.x, v.y, -v.z);
    let up = one.eval(&C, wo, wi, MODE);
    assert!(
        (up - Rgb::splat(0.6 / std::f32::consts::PI))
            .abs()
            .max_element()
            < 1e-7
    );
    assert_eq!(
        one.eval(&C, flip(wo), flip(wi), MODE),
        Rgb::ZERO,
        "black from below"
    );
    assert_eq!(one.pdf_solid_angle(&C, flip(wo), flip(wi)), 0.0);
    assert!(
        one.sample(&C, flip(wo), 0.5, Vec2::new(0.3, 0.7), MODE)
            .is_none()
    );
    assert_eq!(two.eval(&C, flip(wo), flip(wi), MODE), up);
    assert_eq!(
        two.pdf_solid_angle(&C, flip(wo), flip(wi)),
        one.pdf_solid_angle(&C, wo, wi)
    );
    let s = two
        .sample(&C, flip(wo), 0.5, Vec2::new(0.3, 0.7), MODE)
        .unwrap();
    let s_up = one.sample(&C, wo, 0.5, Vec2::new(0.3, 0.7), MODE).unwrap();
    assert_eq!(s.wi, flip(s_up.wi), "sampled below, on the viewer's side");
    assert_eq!(s.weight, s_up.weight);
    // Transmission-like pairs (wo above, wi below) stay black either way.
    assert_eq!(two.eval(&C, wo, flip(wi), MODE), Rgb::ZERO);
}

#[test]
fn rough_conductor_two_sided_matches_from_below() {
    let model =
        BsdfModel::RoughConductor(rough(MicrofacetDistribution::Ggx, 0.1, 0.4, true, false));
    let one = Bsdf::new(model.clone());
    let two = Bsdf {
        model,
        two_sided: true,
    };
    let flip = |v: Vec3| Vec3::new(v.x, v.y, -v.z);
    let (wo, wi) = (wo_at(30.0, 0.2), wo_at(35.0, 3.0));
    assert!(one.eval(&C, wo, wi, MODE).max_element() > 0.0);
    assert_eq!(one.eval(&C, flip(wo), flip(wi), MODE), Rgb::ZERO);
    assert_eq!(
        two.eval(&C, flip(wo), flip(wi), MODE),
        one.eval(&C, wo, wi, MODE)
    );
    assert_eq!(
        two.pdf_solid_angle(&C, flip(wo), flip(wi)),
        one.pdf_solid_angle(&C, wo, wi)
    );
}

#[test]
fn smooth_conductor_mirror_and_fresnel() {
    let gold = Conductor {
        eta: Rgb::new(0.143, 0.374, 1.442),
        k: Rgb::new(3.983, 2.385, 1.603),
        specular_reflectance: Rgb::new(1.0, 0.5, 1.0).into(),
    };
    let b = Bsdf::new(BsdfModel::Conductor(gold.clone()));
    let wo = wo_at(50.0, 0.9);
    let s = b.sample(&C, wo, 0.3, Vec2::new(0.1, 0.2), MODE).unwrap();
    assert!(s.is_delta && s.pdf == 1.0 && s.eta == 1.0);
    assert!((s.wi - Vec3::new(-wo.x, -wo.y, wo.z)).length() < 1e-7);
    for c in 0..3 {
        let f = fresnel_conductor(wo.z, gold.eta[c], gold.k[c]) * [1.0, 0.5, 1.0][c];
        assert!((s.weight[c] - f).abs() < 1e-6);
    }
    assert_eq!(b.eval(&C, wo, s.wi, MODE), Rgb::ZERO);
    assert_eq!(b.pdf_solid_angle(&C, wo, s.wi), 0.0);
    assert!(
        b.sample(&C, Vec3::new(wo.x, wo.y, -wo.z), 0.3, Vec2::ZERO, MODE)
            .is_none()
    );
    // Mitsuba's `none` material: eta 0, k 1 is a perfect mirror.
    let mirror = Conductor {
        eta: Rgb::ZERO,
        k: Rgb::ONE,
        specular_reflectance: Rgb::ONE.into(),
    };
    for theta in [0.0, 45.0, 89.9] {
        let s = mirror.sample(Vec2::ZERO, wo_at(theta, 0.0)).unwrap();
        assert!((s.weight - Rgb::ONE).abs().max_element() < 1e-6);
    }
}

fn glass(eta: f32) -> Dielectric {
    Dielectric {
        eta,
        specular_reflectance: Rgb::ONE.into(),
        specular_transmittance: Rgb::ONE.into(),
    }
}

/// Lobe frequencies equal F and 1 − F (2·10⁵ draws, 5σ binomial).
#[test]
fn dielectric_lobe_probabilities_are_fresnel() {
    let d = glass(1.5);
    for (k, wo) in [
        wo_at(0.0, 0.0),
        wo_at(60.0, 0.5),
        wo_at(85.0, 1.0),
        -wo_at(30.0, 2.0),
    ]
    .into_iter()
    .enumerate()
    {
        let f = fresnel_dielectric(wo.z, 1.5).reflectance as f64;
        let n = 200_000;
        let mut rng = Pcg32::new(31, k as u64);
        let mut reflected = 0usize;
        for _ in 0..n {
            let s = d.sample(Vec2::ZERO, wo, rng.next_f32(), MODE).unwrap();
            assert!(s.is_delta);
            if s.wi.z * wo.z > 0.0 {
                reflected += 1;
                assert!((s.pdf as f64 - f).abs() < 1e-6);
            } else {
                assert!((s.pdf as f64 - (1.0 - f)).abs() < 1e-6);
            }
        }
        let frac = reflected as f64 / n as f64;
        let sigma = (f * (1.0 - f) / n as f64).sqrt();
        assert!(
            (frac - f).abs() <= 5.0 * sigma + 1e-9,
            "wo {wo}: {frac} vs F = {f}"
        );
    }
}

#[test]
fn dielectric_refraction_obeys_snell_and_scales_radiance() {
    let eta = 1.5f32;
    let d = glass(eta);
    for wo in [
        wo_at(0.0, 0.0),
        wo_at(40.0, 0.7),
        wo_at(80.0, 2.0),
        -wo_at(20.0, 1.0),
        -wo_at(41.0, 4.0),
    ] {
        let f = fresnel_dielectric(wo.z, eta).reflectance;
        // u_lobe just below 1 always refracts when F < 1.
        let s = d
            .sample(Vec2::ZERO, wo, 0.999_999, TransportMode::Radiance)
            .unwrap();
        let imp = d
            .sample(Vec2::ZERO, wo, 0.999_999, TransportMode::Importance)
            .unwrap();
        assert!(s.wi.z * wo.z < 0.0, "refracted to the other side");
        assert!((s.wi.length() - 1.0).abs() < 1e-5);
        let (eta_i, eta_t) = if wo.z > 0.0 { (1.0, eta) } else { (eta, 1.0) };
        let sin_i = (wo.x * wo.x + wo.y * wo.y).sqrt();
        let sin_t = (s.wi.x * s.wi.x + s.wi.y * s.wi.y).sqrt();
        assert!((eta_i * sin_i - eta_t * sin_t).abs() < 1e-5, "Snell");
        if sin_i > 1e-6 {
            // Opposite azimuth: the refracted direction continues the incident ray.
            assert!((wo.x * s.wi.x + wo.y * s.wi.y) < 0.0);
        }
        assert!((s.eta - eta_t / eta_i).abs() < 1e-6);
        let scale = (eta_i / eta_t).powi(2);
        assert!(
            (s.weight - Rgb::splat(scale)).abs().max_element() < 1e-6,
            "radiance 1/η²"
        );
        assert!(
            (imp.weight - Rgb::ONE).abs().max_element() < 1e-7,
            "no scaling of importance"
        );
        // Importance mode: expected weight over both lobes, F·1 + (1 − F)·1, is 1.
        let r = d
            .sample(Vec2::ZERO, wo, 0.0, TransportMode::Importance)
            .unwrap();
        assert!((r.pdf * r.weight.x + imp.pdf * imp.weight.x - 1.0).abs() < 1e-6);
        assert!((r.pdf - f).abs() < 1e-7 && r.eta == 1.0);
    }
}

#[test]
fn dielectric_total_internal_reflection() {
    let eta = 1.5f32;
    let d = glass(eta);
    let critical = (1.0 / eta).asin().to_degrees();
    for theta in [critical + 0.5, 60.0, 89.0] {
        let wo = -wo_at(theta, 0.3); // inside
        for u in [0.0, 0.5, 0.999_999] {
            let s = d
                .sample(Vec2::ZERO, wo, u, TransportMode::Radiance)
                .unwrap();
            assert_eq!(s.pdf, 1.0);
            assert!((s.wi - Vec3::new(-wo.x, -wo.y, wo.z)).length() < 1e-6);
            assert_eq!(s.weight, Rgb::ONE);
        }
    }
    // Just inside the critical angle both lobes exist.
    let wo = -wo_at(critical - 0.5, 0.3);
    assert!(d.sample(Vec2::ZERO, wo, 0.999_999, MODE).unwrap().wi.z > 0.0);
}

#[test]
fn degenerate_directions_give_no_nan() {
    let mut models = glossy_models(false);
    models.push((
        "conductor".into(),
        Bsdf::new(BsdfModel::Conductor(Conductor {
            eta: Rgb::splat(0.2),
            k: Rgb::splat(3.0),
            specular_reflectance: Rgb::ONE.into(),
        })),
    ));
    models.push((
        "dielectric".into(),
        Bsdf::new(BsdfModel::Dielectric(glass(1.5))),
    ));
    let dirs = [
        Vec3::Z,
        Vec3::X,
        -Vec3::Z,
        Vec3::ZERO,
        Vec3::new(1.0, 0.0, 1e-7).normalize(),
        Vec3::new(0.0, 1.0, -1e-7).normalize(),
        Vec3::new(f32::NAN, 0.0, 1.0),
        Vec3::new(0.6, 0.0, 0.8),
        Vec3::new(-0.6, 0.0, 0.8),
    ];
    let us = [
        Vec2::ZERO,
        Vec2::new(0.999_999_9, 0.999_999_9),
        Vec2::new(0.5, 0.0),
        Vec2::new(1e-7, 0.25),
    ];
    for (name, b) in &models {
        for two_sided in [false, true] {
            let b = Bsdf {
                model: b.model.clone(),
                two_sided,
            };
            for &wo in &dirs {
                for &wi in &dirs {
                    let f = b.eval(&C, wo, wi, MODE);
                    let p = b.pdf_solid_angle(&C, wo, wi);
                    let finite_input = wo.is_finite() && wi.is_finite();
                    if finite_input {
                        assert!(
                            f.is_finite() && p.is_finite() && p >= 0.0,
                            "{name}: {wo} {wi} -> {f} {p}"
                        );
                    }
                }
                for &u in &us {
                    for u_lobe in [0.0, 0.5, 0.999_999_9] {
                        if let Some(s) = b.sample(&C, wo, u_lobe, u, MODE) {
                            assert!(
                                s.wi.is_finite()
                                    && s.weight.is_finite()
                                    && s.pdf.is_finite()
                                    && s.pdf > 0.0,
                                "{name}: sample({wo}, {u}) = {s:?}"
                            );
                        }
                    }
                }
            }
        }
    }
}
