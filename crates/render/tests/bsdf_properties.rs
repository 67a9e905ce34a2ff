//! Deterministic property tests of the BSDFs (docs/algorithms.md §8.1): sample/eval/pdf consistency,
//! white-furnace energy, reciprocity, the smooth conductor and dielectric lobes, two-sidedness
//! and degenerate inputs; for `principled` and `principledthin` also Mitsuba 3's own values. Monte Carlo checks use fixed-seed `Pcg32` streams and state their sample
//! counts; tolerances are 5 standard errors unless a bound is exact.

use render::bsdf::fresnel::{fresnel_conductor, fresnel_dielectric};
use render::bsdf::{
    Bsdf, BsdfModel, Conductor, Dielectric, Diffuse, MicrofacetDistribution, Principled,
    PrincipledThin, RoughConductor, ShadingContext, TransportMode,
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
    models.extend(principled_configs());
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

// ---------------------------------------------------------------------------------------------
// principled and principledthin

/// The configurations of scripts/principled_values.py, by index.
fn principled_configs() -> Vec<(String, Bsdf)> {
    use render::bsdf::principled::eta_from_specular;
    let p = |f: &dyn Fn(&mut Principled)| {
        let mut m = Principled::default();
        f(&mut m);
        Bsdf::new(BsdfModel::Principled(Box::new(m)))
    };
    let t = |f: &dyn Fn(&mut PrincipledThin)| {
        let mut m = PrincipledThin::default();
        f(&mut m);
        Bsdf::new(BsdfModel::PrincipledThin(Box::new(m)))
    };
    vec![
        (
            "principled default".into(),
            p(&|m| m.base_color = Rgb::new(0.8, 0.4, 0.2).into()),
        ),
        (
            "principled metallic anisotropic".into(),
            p(&|m| {
                m.base_color = Rgb::new(0.9, 0.6, 0.3).into();
                m.metallic = 1.0.into();
                m.roughness = 0.3.into();
                m.anisotropic = 0.6.into();
            }),
        ),
        (
            "principled spec_trans".into(),
            p(&|m| {
                m.base_color = Rgb::new(0.7, 0.9, 0.8).into();
                m.spec_trans = 0.8.into();
                m.roughness = 0.35.into();
                m.eta = 1.45;
            }),
        ),
        (
            "principled clearcoat sheen flatness".into(),
            p(&|m| {
                m.base_color = Rgb::new(0.2, 0.3, 0.8).into();
                m.clearcoat = 1.0.into();
                m.clearcoat_gloss = 0.7.into();
                m.sheen = 0.8.into();
                m.sheen_tint = 0.5.into();
                m.flatness = 0.6.into();
                m.roughness = 0.6.into();
            }),
        ),
        (
            "principled everything".into(),
            p(&|m| {
                m.base_color = Rgb::ONE.into();
                m.metallic = 0.7.into();
                m.eta = eta_from_specular(0.6);
                m.roughness = 0.2.into();
                m.spec_tint = 0.4.into();
                m.anisotropic = 0.5.into();
                m.sheen = 0.3.into();
                m.sheen_tint = 0.2.into();
                m.clearcoat = 0.6.into();
                m.clearcoat_gloss = 0.3.into();
                m.spec_trans = 0.4.into();
            }),
        ),
        (
            "principledthin diff_trans".into(),
            t(&|m| {
                m.base_color = Rgb::new(0.3, 0.6, 0.9).into();
                m.spec_trans = 0.4.into();
                m.diff_trans = 1.2.into();
                m.roughness = 0.45.into();
                m.sheen = 0.5.into();
            }),
        ),
        (
            "principledthin everything".into(),
            t(&|m| {
                m.base_color = Rgb::new(0.9, 0.5, 0.4).into();
                m.spec_trans = 0.7.into();
                m.eta = 1.33.into();
                m.roughness = 0.3.into();
                m.anisotropic = 0.5.into();
                m.spec_tint = 0.6.into();
                m.flatness = 0.5.into();
                m.diff_trans = 0.4.into();
                m.sheen = 0.2.into();
                m.sheen_tint = 0.8.into();
            }),
        ),
    ]
}

/// Values and densities against Mitsuba 3.9.1's own (`scalar_rgb`), tabulated by
/// scripts/principled_values.py at 300 direction pairs per configuration (half on opposite
/// sides). Relative tolerance 2·10⁻³ (single against double precision near the specular
/// peaks), absolute 10⁻⁶. From inside an opaque `principled` (spec_trans = 0) Mitsuba still
/// reports a reflection density although its value is 0 there and its sampler returns nothing;
/// manylight reports 0 (those rows' densities are skipped).
#[test]
fn principled_matches_mitsuba_values() {
    let configs = principled_configs();
    let data = include_str!("data/principled_mitsuba.csv");
    let (mut rows, mut nonzero) = (0, 0);
    for line in data.lines().skip(1) {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        let (name, bsdf) = &configs[v[0] as usize];
        let wo = Vec3::new(v[1] as f32, v[2] as f32, v[3] as f32);
        let wi = Vec3::new(v[4] as f32, v[5] as f32, v[6] as f32);
        let want = [v[7], v[8], v[9]];
        let f = bsdf.eval(&C, wo, wi, MODE) * wi.z.abs();
        for c in 0..3 {
            let (a, b) = (f[c] as f64, want[c]);
            assert!(
                (a - b).abs() <= 2e-3 * b.abs() + 1e-6,
                "{name}: wo {wo} wi {wi}: f·cos {f} vs Mitsuba {want:?}"
            );
        }
        let opaque_inside = wo.z < 0.0 && name.starts_with("principled ") && {
            let BsdfModel::Principled(p) = &bsdf.model else {
                unreachable!()
            };
            p.spec_trans.as_constant() == Some(Rgb::ZERO)
        };
        if !opaque_inside {
            let pdf = bsdf.pdf_solid_angle(&C, wo, wi) as f64;
            assert!(
                (pdf - v[10]).abs() <= 2e-3 * v[10].abs() + 1e-6,
                "{name}: wo {wo} wi {wi}: pdf {pdf} vs Mitsuba {}",
                v[10]
            );
        }
        rows += 1;
        nonzero += (want[1] > 0.0) as usize;
    }
    assert_eq!(rows, 7 * 300);
    assert!(nonzero > 700, "only {nonzero} rows with a nonzero value");
}

/// Directions on the whole sphere (both sides), fixed seed.
fn sphere_dirs(n: usize, seed: u64) -> Vec<Vec3> {
    let mut rng = Pcg32::new(seed, 1);
    (0..n)
        .map(|_| {
            let z = 2.0 * rng.next_f32() - 1.0;
            let r = (1.0 - z * z).max(0.0).sqrt();
            let phi = 2.0 * std::f32::consts::PI * rng.next_f32();
            Vec3::new(r * phi.cos(), r * phi.sin(), z)
        })
        .collect()
}

#[test]
fn principled_sample_weight_and_pdf_agree_with_eval_and_pdf() {
    // 2000 samples for each of 12 incident directions (both sides) per configuration and mode.
    for (name, bsdf) in principled_configs() {
        for (k, wo) in sphere_dirs(12, 3).into_iter().enumerate() {
            for mode in [TransportMode::Radiance, TransportMode::Importance] {
                let mut rng = Pcg32::new(13, k as u64);
                for _ in 0..2000 {
                    let Some(s) = bsdf.sample(&C, wo, rng.next_f32(), rng.next_2d(), mode) else {
                        continue;
                    };
                    assert!(!s.is_delta && s.pdf > 0.0, "{name}");
                    assert!((s.wi.length() - 1.0).abs() < 1e-5, "{name}: |wi|");
                    let pdf = bsdf.pdf_solid_angle(&C, wo, s.wi);
                    assert!(rel_err(pdf, s.pdf) < 1e-4, "{name}: pdf {pdf} vs {}", s.pdf);
                    let expect = bsdf.eval(&C, wo, s.wi, mode) * s.wi.z.abs() / s.pdf;
                    for c in 0..3 {
                        assert!(
                            rel_err(expect[c], s.weight[c]) < 1e-4,
                            "{name}: weight {} vs {expect}",
                            s.weight
                        );
                    }
                    if s.wi.z * wo.z < 0.0 && name.starts_with("principled ") {
                        let eta = if wo.z > 0.0 { 1.0 } else { -1.0 };
                        assert!(s.eta != 1.0 && (s.eta > 1.0) == (eta > 0.0), "{name}: η");
                    } else {
                        assert_eq!(s.eta, 1.0);
                    }
                }
            }
        }
    }
}

/// ∫ f |cos θi| dωi by quadrature of `eval` and by the mean sample weight (4·10⁴ samples, ±5
/// standard errors + 2·10⁻³ for the quadrature of the narrow lobes) agree for every
/// configuration, from both sides and in both transport modes: `sample` draws what `eval`
/// describes.
#[test]
fn principled_albedo_by_quadrature_matches_sampling() {
    for (name, bsdf) in principled_configs() {
        for (k, wo) in [wo_at(20.0, 0.4), wo_at(75.0, 2.0), -wo_at(40.0, 1.0)]
            .into_iter()
            .enumerate()
        {
            for mode in [TransportMode::Radiance, TransportMode::Importance] {
                let (quad, mean, se) = albedo(&bsdf, wo, mode, k as u64);
                assert!(
                    (mean - quad).abs() <= 5.0 * se + 2e-3,
                    "{name} wo {wo} {mode:?}: MC {mean} ± {se} vs quadrature {quad}"
                );
            }
        }
    }
}

fn albedo(bsdf: &Bsdf, wo: Vec3, mode: TransportMode, seed: u64) -> (f64, f64, f64) {
    let quad = integrate_sphere_adaptive(
        |w| {
            let wi = Vec3::new(w[0] as f32, w[1] as f32, w[2] as f32);
            (bsdf.eval(&C, wo, wi, mode).y * wi.z.abs()) as f64
        },
        30,
        60,
        1e-9,
    );
    let mut rng = Pcg32::new(29, seed);
    let (mean, se) = mean_and_stderr((0..40_000).map(|_| {
        bsdf.sample(&C, wo, rng.next_f32(), rng.next_2d(), mode)
            .map_or(0.0, |s| s.weight.y as f64)
    }));
    (quad, mean, se)
}

/// White furnace where the model conserves energy: a white metal (Schlick F = 1) and white
/// glass (spec_trans = 1, importance transport, where refraction is not scaled by 1/η²) have
/// albedo ≤ 1; a thin sheet with diff_trans = 2 and no specular lobe is a Lambertian transmitter
/// of albedo exactly base_color (quadrature to 10⁻⁵, sampling exact: the weight is constant).
#[test]
fn principled_white_furnace() {
    let metal = Principled {
        base_color: Rgb::ONE.into(),
        metallic: 1.0.into(),
        roughness: 0.4.into(),
        anisotropic: 0.5.into(),
        ..Principled::default()
    };
    let glass = Principled {
        base_color: Rgb::ONE.into(),
        spec_trans: 1.0.into(),
        roughness: 0.3.into(),
        ..Principled::default()
    };
    for (name, m) in [("metal", metal), ("glass", glass)] {
        let bsdf = Bsdf::new(BsdfModel::Principled(Box::new(m)));
        for (k, wo) in [
            wo_at(0.0, 0.0),
            wo_at(60.0, 0.3),
            wo_at(85.0, 1.0),
            -wo_at(50.0, 0.2),
        ]
        .into_iter()
        .enumerate()
        {
            if name == "metal" && wo.z < 0.0 {
                continue;
            }
            let (quad, mean, se) = albedo(&bsdf, wo, TransportMode::Importance, k as u64);
            assert!(quad <= 1.0 + 1e-4 && quad > 0.5, "{name} {wo}: {quad}");
            assert!(mean <= 1.0 + 5.0 * se + 1e-6, "{name} {wo}: {mean} ± {se}");
        }
    }
    let sheet = Bsdf::new(BsdfModel::PrincipledThin(Box::new(PrincipledThin {
        base_color: Rgb::new(0.2, 0.7, 0.4).into(),
        diff_trans: 2.0.into(),
        ..PrincipledThin::default()
    })));
    for (k, wo) in [wo_at(10.0, 0.0), -wo_at(70.0, 1.0)]
        .into_iter()
        .enumerate()
    {
        let (quad, mean, se) = albedo(&sheet, wo, MODE, k as u64);
        assert!(
            (quad - 0.7).abs() < 1e-5 && (mean - 0.7).abs() < 1e-5 && se < 1e-6,
            "{quad} {mean} {se}"
        );
    }
}

/// Reflection is reciprocal, f(a, b) = f(b, a), for every configuration and both sides;
/// `principled`'s refraction satisfies the adjoint
/// relation f_importance(a, b) = f_radiance(b, a) (Veach 1997 §5.2). Refraction pairs whose
/// directions graze the facet (|w·h| < 0.05) are left out: there the Fresnel term of one side
/// goes through Snell's cos²θt = 1 − (1 − cos²θ)η², which turns the rounding of the single-
/// precision directions (relative 6·10⁻⁸) into 10⁻⁴ relative differences (Mitsuba's own
/// f32 evaluation differs by 4·10⁻⁴ at such a pair). The thin sheet's glossy transmission is
/// not reciprocal in Mitsuba (its facet test uses wi unmirrored, so f(a, b) may keep the lobe
/// where f(b, a) drops it), so thin transmission pairs are not compared.
#[test]
fn principled_reciprocity() {
    let dirs = sphere_dirs(600, 8);
    let mut refractions = 0;
    for (name, bsdf) in principled_configs() {
        let thin = name.starts_with("principledthin");
        for pair in dirs.chunks(2) {
            let (a, b) = (pair[0], pair[1]);
            if a.z * b.z < 0.0 && !thin {
                let BsdfModel::Principled(p) = &bsdf.model else {
                    unreachable!()
                };
                let eta = if a.z > 0.0 { p.eta } else { 1.0 / p.eta };
                let h = (a + b * eta).normalize();
                if a.dot(h).abs() < 0.05 || b.dot(h).abs() < 0.05 {
                    continue;
                }
                refractions += 1;
            }
            let fab = bsdf.eval(&C, a, b, TransportMode::Radiance);
            if thin && a.z * b.z < 0.0 {
                continue;
            }
            let (fba, what) = if a.z * b.z > 0.0 {
                (bsdf.eval(&C, b, a, TransportMode::Radiance), "f(b, a)")
            } else {
                (bsdf.eval(&C, b, a, TransportMode::Importance), "f*(b, a)")
            };
            for c in 0..3 {
                assert!(
                    rel_err(fab[c], fba[c]) < 1e-4 || (fab[c] - fba[c]).abs() < 1e-6,
                    "{name}: f({a}, {b}) = {fab} but {what} = {fba}"
                );
            }
        }
    }
    assert!(refractions > 400, "{refractions} refraction pairs");
}
