//! Property tests of the BSDFs added with textures: sample/eval/pdf consistency, white-furnace
//! energy, reciprocity, the mask and blend mixtures, thin dielectric energy, textured parameters
//! and degenerate inputs; `roughplastic` and `plastic` against Mitsuba 3's own values. Fixed-seed
//! `Pcg32` streams; Monte Carlo bounds are 5 standard errors.

use render::bsdf::fresnel::{fresnel_dielectric, fresnel_diffuse_reflectance};
use render::bsdf::{
    Blend, Bsdf, BsdfModel, Diffuse, Mask, MicrofacetDistribution, Plastic, RoughConductor,
    RoughDielectric, RoughPlastic, ShadingContext, ThinDielectric, TransportMode, TwoSided, Ward,
};
use render::math::{Rgb, Vec2, Vec3};
use render::sampling::Pcg32;
use render::texture::{Checkerboard, Texture, UvTransform};
use testkit::quadrature::integrate_sphere_adaptive;
use testkit::stats::mean_and_stderr;

const C: ShadingContext = ShadingContext::new(Vec2::ZERO);
const MODE: TransportMode = TransportMode::Radiance;

fn wo_at(theta_deg: f32, phi: f32) -> Vec3 {
    let t = theta_deg.to_radians();
    Vec3::new(t.sin() * phi.cos(), t.sin() * phi.sin(), t.cos())
}

fn rel_err(a: f32, b: f32) -> f32 {
    (a - b).abs() / a.abs().max(b.abs()).max(1e-30)
}

use MicrofacetDistribution::{Beckmann, Ggx};

fn metal(alpha: f32, white: bool) -> Bsdf {
    let (eta, k) = if white {
        (Rgb::ZERO, Rgb::ONE)
    } else {
        (Rgb::new(0.2, 0.9, 1.4), Rgb::new(3.9, 2.4, 1.6))
    };
    Bsdf::new(BsdfModel::RoughConductor(RoughConductor {
        distribution: Ggx,
        alpha_u: alpha.into(),
        alpha_v: alpha.into(),
        eta,
        k,
        specular_reflectance: Rgb::ONE.into(),
        sample_visible: true,
    }))
}

/// Non-delta (or partly delta) models; `white` uses unit reflectances for the furnace.
fn models(white: bool) -> Vec<(String, Bsdf)> {
    let rho = if white {
        Rgb::ONE
    } else {
        Rgb::new(0.2, 0.5, 0.8)
    };
    let mut v: Vec<(String, Bsdf)> = Vec::new();
    for nl in [false, true] {
        v.push((
            format!("plastic nonlinear={nl}"),
            Bsdf::new(BsdfModel::Plastic(Plastic::new(
                1.5,
                rho.into(),
                Rgb::ONE.into(),
                nl,
            ))),
        ));
    }
    for d in [Beckmann, Ggx] {
        for a in [0.05, 0.3] {
            v.push((
                format!("roughplastic {d:?} α={a}"),
                Bsdf::new(BsdfModel::RoughPlastic(RoughPlastic::new(
                    d,
                    a,
                    true,
                    1.5,
                    rho.into(),
                    Rgb::ONE.into(),
                    !white,
                ))),
            ));
        }
    }
    let (wd, ws) = if white { (0.0, 1.0) } else { (0.3, 0.4) };
    v.push((
        "ward".into(),
        Bsdf::new(BsdfModel::Ward(Ward {
            alpha_u: 0.1,
            alpha_v: 0.25,
            diffuse_reflectance: Rgb::splat(wd).into(),
            specular_reflectance: Rgb::splat(ws).into(),
        })),
    ));
    v.push((
        "blend".into(),
        Bsdf::new(BsdfModel::Blend(Blend {
            weight: 0.35.into(),
            a: Box::new(Bsdf::new(BsdfModel::Diffuse(Diffuse {
                reflectance: rho.into(),
            }))),
            b: Box::new(metal(0.2, white)),
        })),
    ));
    v.push((
        "mask".into(),
        Bsdf::new(BsdfModel::Mask(Mask {
            opacity: 0.7.into(),
            nested: Box::new(metal(0.3, white)),
        })),
    ));
    v
}

#[test]
fn sample_weight_and_pdf_agree_with_eval_and_pdf() {
    for (name, bsdf) in models(false) {
        for (k, theta) in [0.0, 30.0, 60.0, 85.0].into_iter().enumerate() {
            let wo = wo_at(theta, 1.1);
            let mut rng = Pcg32::new(3, k as u64);
            for _ in 0..1000 {
                let Some(s) = bsdf.sample(&C, wo, rng.next_f32(), rng.next_2d(), MODE) else {
                    continue;
                };
                assert!((s.wi.length() - 1.0).abs() < 1e-5, "{name}");
                if s.is_delta {
                    continue;
                }
                let pdf = bsdf.pdf_solid_angle(&C, wo, s.wi);
                assert!(
                    rel_err(pdf, s.pdf) < 1e-4,
                    "{name} θ={theta}: {pdf} vs {}",
                    s.pdf
                );
                let expect = bsdf.eval(&C, wo, s.wi, MODE) * s.wi.z.abs() / s.pdf;
                for c in 0..3 {
                    assert!(
                        rel_err(expect[c], s.weight[c]) < 1e-4
                            || (expect[c] - s.weight[c]).abs() < 1e-7,
                        "{name} θ={theta}: {:?} vs {expect:?}",
                        s.weight
                    );
                }
            }
        }
    }
}

/// Albedo of the whole BSDF (delta lobes included) by the mean sample weight, and of the smooth
/// part by quadrature of `eval`.
fn albedo(bsdf: &Bsdf, wo: Vec3, mode: TransportMode, seed: u64) -> (f64, f64, f64) {
    let quad = integrate_sphere_adaptive(
        |w| {
            let wi = Vec3::new(w[0] as f32, w[1] as f32, w[2] as f32);
            (bsdf.eval(&C, wo, wi, mode).y * wi.z.abs()) as f64
        },
        30,
        60,
        1e-8,
    );
    let mut rng = Pcg32::new(seed, 9);
    let (mean, se) = mean_and_stderr((0..40_000).map(|_| {
        bsdf.sample(&C, wo, rng.next_f32(), rng.next_2d(), mode)
            .map_or(0.0, |s| s.weight.y as f64)
    }));
    (quad, mean, se)
}

#[test]
fn white_furnace_energy_is_at_most_one() {
    for (name, bsdf) in models(true) {
        // Ward's classic normalisation gains energy at grazing angles (the model, not a bug).
        let thetas: &[f32] = if name == "ward" {
            &[0.0, 30.0]
        } else {
            &[0.0, 30.0, 60.0, 85.0]
        };
        for (k, &theta) in thetas.iter().enumerate() {
            let wo = wo_at(theta, 0.4);
            let (quad, mean, se) = albedo(&bsdf, wo, MODE, k as u64);
            assert!(quad <= 1.0 + 2e-3, "{name} θ={theta}: quadrature {quad}");
            assert!(
                mean <= 1.0 + 5.0 * se + 1e-4,
                "{name} θ={theta}: MC {mean} ± {se}"
            );
            if name.starts_with("plastic") {
                // Coating + base conserve energy exactly up to the F_dr fit (< 1 %).
                assert!(
                    (mean - 1.0).abs() < 0.01 + 5.0 * se,
                    "{name} θ={theta}: {mean}"
                );
            }
        }
    }
}

#[test]
fn rough_dielectric_conserves_energy_in_importance_mode() {
    for d in [Beckmann, Ggx] {
        for a in [0.05, 0.3, 0.8] {
            let b = Bsdf::new(BsdfModel::RoughDielectric(RoughDielectric::new(
                d,
                (a).into(),
                (a).into(),
                true,
                1.5,
                Rgb::ONE.into(),
                Rgb::ONE.into(),
            )));
            for (k, theta) in [0.0f32, 40.0, 80.0, 140.0, 175.0].into_iter().enumerate() {
                let wo = wo_at(theta, 0.7);
                let (quad, mean, se) = albedo(&b, wo, TransportMode::Importance, k as u64);
                assert!(quad <= 1.0 + 2e-3, "{d:?} α={a} θ={theta}: quad {quad}");
                assert!(
                    mean <= 1.0 + 5.0 * se + 1e-4,
                    "{d:?} α={a} θ={theta}: {mean}"
                );
                assert!(
                    (mean - quad).abs() < 5.0 * se + 3e-3,
                    "{d:?} α={a} θ={theta}: {mean} vs {quad}"
                );
                if a <= 0.05 {
                    // Nearly smooth: almost no energy lost to shadowing.
                    assert!(mean > 0.97, "{d:?} α={a} θ={theta}: {mean}");
                }
            }
        }
    }
}

#[test]
fn reflection_is_reciprocal() {
    let mut rng = Pcg32::new(5, 5);
    let mut upper = || {
        let z = rng.next_f32().max(1e-3);
        let r = (1.0 - z * z).sqrt();
        let phi = 2.0 * std::f32::consts::PI * rng.next_f32();
        Vec3::new(r * phi.cos(), r * phi.sin(), z)
    };
    let pairs: Vec<(Vec3, Vec3)> = (0..1000).map(|_| (upper(), upper())).collect();
    let mut all = models(false);
    all.push((
        "roughdielectric".into(),
        Bsdf::new(BsdfModel::RoughDielectric(RoughDielectric::new(
            Ggx,
            (0.3).into(),
            (0.3).into(),
            true,
            1.5,
            Rgb::ONE.into(),
            Rgb::ONE.into(),
        ))),
    ));
    for (name, bsdf) in all {
        for &(a, b) in &pairs {
            let (fab, fba) = (bsdf.eval(&C, a, b, MODE), bsdf.eval(&C, b, a, MODE));
            for c in 0..3 {
                // The roughplastic table is interpolated in each cosine separately: symmetric.
                assert!(
                    rel_err(fab[c], fba[c]) < 1e-4 || (fab[c] - fba[c]).abs() < 1e-12,
                    "{name}: f({a}, {b}) = {fab} but f(b, a) = {fba}"
                );
            }
        }
    }
}

#[test]
fn rough_dielectric_transmission_obeys_generalised_reciprocity() {
    // f(wo, wi)/η_i² = f(wi, wo)/η_o² in importance mode (Veach 1997 eq. 5.14 with the
    // indices of the media of the two directions).
    let b = Bsdf::new(BsdfModel::RoughDielectric(RoughDielectric::new(
        Ggx,
        (0.3).into(),
        (0.3).into(),
        true,
        1.5,
        Rgb::ONE.into(),
        Rgb::ONE.into(),
    )));
    let imp = TransportMode::Importance;
    let mut valid = 0;
    for (t1, t2) in [
        (20.0f32, 160.0f32),
        (50.0, 150.0),
        (35.0, 165.0),
        (70.0, 170.0),
    ] {
        let (a, c) = (wo_at(t1, 0.3), wo_at(t2, 2.9));
        let fac = b.eval(&C, a, c, imp).x;
        let fca = b.eval(&C, c, a, imp).x;
        if fac == 0.0 {
            assert_eq!(fca, 0.0, "zero one way, not the other");
            continue;
        }
        valid += 1;
        // Walter 2007 eq. 21 without radiance scaling: f(a → c) = η² f(c → a) for a outside
        // and c inside; the radiance-mode 1/η'² of the camera side turns that around.
        assert!(rel_err(fac, 2.25 * fca) < 1e-3, "{fac} {fca}");
        let (rac, rca) = (b.eval(&C, a, c, MODE).x, b.eval(&C, c, a, MODE).x);
        assert!(rel_err(rca, 2.25 * rac) < 1e-3, "{rac} {rca}");
        assert!(rel_err(rac, fac / 2.25) < 1e-5);
    }
    assert!(valid >= 3, "{valid}");
}

#[test]
fn mask_mixes_pass_through_and_nested() {
    let nested = metal(0.3, false);
    let m = Bsdf::new(BsdfModel::Mask(Mask {
        opacity: 0.25.into(),
        nested: Box::new(nested.clone()),
    }));
    let (wo, wi) = (wo_at(30.0, 0.1), wo_at(40.0, 3.0));
    assert!(
        rel_err(
            m.eval(&C, wo, wi, MODE).x,
            0.25 * nested.eval(&C, wo, wi, MODE).x
        ) < 1e-6
    );
    assert!(
        rel_err(
            m.pdf_solid_angle(&C, wo, wi),
            0.25 * nested.pdf_solid_angle(&C, wo, wi)
        ) < 1e-6
    );
    assert!(!m.is_delta());
    let n = 100_000;
    let mut rng = Pcg32::new(8, 8);
    let mut through = 0;
    for _ in 0..n {
        if let Some(s) = m.sample(&C, wo, rng.next_f32(), rng.next_2d(), MODE)
            && s.is_delta
        {
            assert_eq!(s.wi, -wo);
            assert_eq!(s.weight, Rgb::ONE);
            assert!((s.pdf - 0.75).abs() < 1e-6);
            through += 1;
        }
    }
    let frac = through as f64 / n as f64;
    assert!(
        (frac - 0.75).abs() < 5.0 * (0.75f64 * 0.25 / n as f64).sqrt(),
        "{frac}"
    );
    // Fully opaque: never passes through; fully clear: always.
    let clear = Bsdf::new(BsdfModel::Mask(Mask {
        opacity: 0.0.into(),
        nested: Box::new(nested),
    }));
    let s = clear.sample(&C, wo, 0.0, Vec2::splat(0.5), MODE).unwrap();
    assert!(s.is_delta && s.pdf == 1.0 && s.wi == -wo);
    assert_eq!(clear.eval(&C, wo, wi, MODE), Rgb::ZERO);
}

#[test]
fn plastic_coating_lobe_and_lobe_probabilities() {
    let p = Plastic::new(1.5, Rgb::splat(0.5).into(), Rgb::ONE.into(), false);
    let b = Bsdf::new(BsdfModel::Plastic(p.clone()));
    let wo = wo_at(50.0, 0.2);
    let f = fresnel_dielectric(wo.z, 1.5).reflectance;
    let s = b.sample(&C, wo, 0.0, Vec2::splat(0.5), MODE).unwrap();
    assert!(s.is_delta && (s.wi - Vec3::new(-wo.x, -wo.y, wo.z)).length() < 1e-6);
    // weight·pdf = F (the coating's reflectance).
    assert!((s.weight.x * s.pdf - f).abs() < 1e-6);
    // The base's weight is consistent with the rest of the pdf: ∫ pdf = 1 − P(coating).
    let quad = integrate_sphere_adaptive(
        |w| b.pdf_solid_angle(&C, wo, Vec3::new(w[0] as f32, w[1] as f32, w[2] as f32)) as f64,
        20,
        40,
        1e-9,
    );
    assert!(
        (quad - (1.0 - s.pdf as f64)).abs() < 1e-4,
        "{quad} {}",
        s.pdf
    );
    assert!((p.internal_reflectance() - fresnel_diffuse_reflectance(1.0 / 1.5)).abs() < 1e-7);
    assert!((fresnel_diffuse_reflectance(1.0 / 1.5) - 0.5963).abs() < 0.01);
    // One-sided.
    let below = Vec3::new(wo.x, wo.y, -wo.z);
    assert!(b.sample(&C, below, 0.5, Vec2::splat(0.5), MODE).is_none());
    assert_eq!(b.eval(&C, below, -wo, MODE), Rgb::ZERO);
}

#[test]
fn rough_plastic_tables() {
    let rp = RoughPlastic::new(
        Ggx,
        0.1,
        true,
        1.5,
        Rgb::splat(0.5).into(),
        Rgb::ONE.into(),
        true,
    );
    // At normal incidence the coating reflects about F(1) = 4 % and transmits the rest.
    let f0 = fresnel_dielectric(1.0, 1.5).reflectance;
    assert!(
        (rp.transmittance(1.0) - (1.0 - f0)).abs() < 2e-3,
        "{}",
        rp.transmittance(1.0)
    );
    // Transmittance falls towards grazing; the internal reflectance is close to F_dr(1/η).
    assert!(rp.transmittance(0.05) < rp.transmittance(0.5));
    let fdr = fresnel_diffuse_reflectance(1.0 / 1.5);
    assert!(
        (rp.internal_reflectance() - fdr).abs() < 0.05,
        "{} vs {fdr}",
        rp.internal_reflectance()
    );
}

#[test]
fn thin_dielectric_reflects_and_transmits_everything() {
    let t = ThinDielectric {
        eta: 1.5,
        specular_reflectance: Rgb::ONE.into(),
        specular_transmittance: Rgb::ONE.into(),
    };
    let b = Bsdf::new(BsdfModel::ThinDielectric(t.clone()));
    assert!(b.is_delta());
    for theta in [0.0f32, 45.0, 80.0, 120.0] {
        let wo = wo_at(theta, 0.5);
        let r = t.reflectance(wo.z);
        let r0 = fresnel_dielectric(wo.z.abs(), 1.5).reflectance;
        assert!(r >= r0 && r <= 1.0);
        let refl = b.sample(&C, wo, 0.0, Vec2::ZERO, MODE).unwrap();
        let tran = b.sample(&C, wo, 0.999_999, Vec2::ZERO, MODE).unwrap();
        assert!((refl.pdf + tran.pdf - 1.0).abs() < 1e-6);
        assert_eq!(tran.wi, -wo);
        assert!(refl.wi.z * wo.z > 0.0 && tran.eta == 1.0);
    }
    // Normal incidence, η = 1.5: R = 2R₀/(1 + R₀) with R₀ = 0.04.
    assert!((t.reflectance(1.0) - 0.08 / 1.04).abs() < 1e-5);
}

#[test]
fn textured_reflectance_follows_uv_and_feeds_diffuse_reflectance() {
    let tex = Texture::Checkerboard(Checkerboard {
        color0: Rgb::new(1.0, 0.0, 0.0),
        color1: Rgb::new(0.0, 0.0, 1.0),
        to_uv: UvTransform::scale_translate(Vec2::splat(2.0), Vec2::ZERO),
    });
    let b = Bsdf {
        model: BsdfModel::Diffuse(Diffuse { reflectance: tex }),
        two_sided: true,
    };
    let (wo, wi) = (wo_at(10.0, 0.0), wo_at(20.0, 1.0));
    let at = |u: f32, v: f32| ShadingContext::new(Vec2::new(u, v));
    let pi = std::f32::consts::PI;
    assert!((b.eval(&at(0.1, 0.1), wo, wi, MODE) * pi - Rgb::new(1.0, 0.0, 0.0)).length() < 1e-6);
    assert!((b.eval(&at(0.3, 0.1), wo, wi, MODE) * pi - Rgb::new(0.0, 0.0, 1.0)).length() < 1e-6);
    assert_eq!(
        b.diffuse_reflectance(&at(0.3, 0.1), -wi),
        Rgb::new(0.0, 0.0, 1.0)
    );
    let s = b
        .sample(&at(0.3, 0.3), wo, 0.5, Vec2::splat(0.3), MODE)
        .unwrap();
    assert_eq!(s.weight, Rgb::new(1.0, 0.0, 0.0));
    // One-sided models have no diffuse albedo from below.
    let one = Bsdf::new(b.model.clone());
    assert_eq!(one.diffuse_reflectance(&at(0.1, 0.1), -wi), Rgb::ZERO);
}

#[test]
fn two_sided_pair_uses_the_back_bsdf_below() {
    let front = metal(0.2, false);
    let back = Bsdf::new(BsdfModel::Diffuse(Diffuse {
        reflectance: Rgb::splat(0.4).into(),
    }));
    let b = Bsdf::new(BsdfModel::TwoSided(TwoSided {
        front: Box::new(front.clone()),
        back: Box::new(back.clone()),
    }));
    let (wo, wi) = (wo_at(30.0, 0.2), wo_at(35.0, 3.0));
    let flip = |v: Vec3| Vec3::new(v.x, v.y, -v.z);
    assert_eq!(b.eval(&C, wo, wi, MODE), front.eval(&C, wo, wi, MODE));
    assert_eq!(
        b.eval(&C, flip(wo), flip(wi), MODE),
        back.eval(&C, wo, wi, MODE)
    );
    let s = b.sample(&C, flip(wo), 0.5, Vec2::splat(0.3), MODE).unwrap();
    assert!(s.wi.z < 0.0);
    assert_eq!(b.diffuse_reflectance(&C, flip(wi)), Rgb::splat(0.4));
    assert_eq!(b.diffuse_reflectance(&C, wi), Rgb::ZERO);
}

#[test]
fn degenerate_inputs_do_not_panic_or_produce_nan() {
    let weird = [
        Vec3::ZERO,
        Vec3::new(f32::NAN, 0.0, 1.0),
        Vec3::new(1.0, 0.0, 0.0),
        Vec3::new(0.0, 0.0, -1.0),
        Vec3::new(0.0, 1e-8, 1.0),
    ];
    let mut all = models(false);
    all.push((
        "roughdielectric".into(),
        Bsdf::new(BsdfModel::RoughDielectric(RoughDielectric::new(
            Beckmann,
            (0.0).into(),
            (f32::NAN).into(),
            true,
            1.5,
            Rgb::ONE.into(),
            Rgb::ONE.into(),
        ))),
    ));
    for (name, b) in all {
        for &wo in &weird {
            for &wi in &weird {
                let f = b.eval(&C, wo, wi, MODE);
                let p = b.pdf_solid_angle(&C, wo, wi);
                assert!(
                    f.is_finite() && p.is_finite() && p >= 0.0,
                    "{name} {wo} {wi}"
                );
            }
            for u in [Vec2::ZERO, Vec2::splat(0.999_999_9), Vec2::new(0.5, 1.0)] {
                if let Some(s) = b.sample(&C, wo, 0.5, u, MODE) {
                    assert!(s.weight.is_finite() && s.pdf.is_finite(), "{name} {wo}");
                }
            }
        }
    }
}

/// The configurations of `scripts/roughplastic_values.py`, in its order (η = int_ior/ext_ior
/// with Mitsuba's polypropylene 1.49 and air 1.000277 as the defaults).
fn plastic_configs() -> Vec<(&'static str, Bsdf)> {
    const AIR: f32 = 1.000277;
    let rough = |d, alpha, visible, eta: f32, diffuse: Rgb, specular: f32, nonlinear| {
        Bsdf::new(BsdfModel::RoughPlastic(RoughPlastic::new(
            d,
            alpha,
            visible,
            eta,
            diffuse.into(),
            Rgb::splat(specular).into(),
            nonlinear,
        )))
    };
    let smooth = |eta: f32, diffuse: Rgb, nonlinear| {
        Bsdf::new(BsdfModel::Plastic(Plastic::new(
            eta,
            diffuse.into(),
            Rgb::ONE.into(),
            nonlinear,
        )))
    };
    let pp = 1.49 / AIR;
    vec![
        (
            "ggx 0.2",
            rough(Ggx, 0.2, true, pp, Rgb::new(0.1, 0.25, 0.6), 1.0, false),
        ),
        (
            "defaults",
            rough(Beckmann, 0.1, true, pp, Rgb::splat(0.5), 1.0, false),
        ),
        (
            "ggx 0.5 nonlinear",
            rough(Ggx, 0.5, true, pp, Rgb::new(0.8, 0.3, 0.1), 1.0, true),
        ),
        (
            "beckmann 0.3 1.7/1.33 specular 0.7",
            rough(
                Beckmann,
                0.3,
                true,
                1.7 / 1.33,
                Rgb::new(0.2, 0.6, 0.4),
                0.7,
                false,
            ),
        ),
        (
            "ggx 0.3 not visible",
            rough(Ggx, 0.3, false, pp, Rgb::new(0.6, 0.6, 0.2), 1.0, false),
        ),
        (
            "ggx 0.25 eta < 1",
            rough(
                Ggx,
                0.25,
                true,
                1.0 / 1.4,
                Rgb::new(0.3, 0.5, 0.7),
                1.0,
                false,
            ),
        ),
        (
            "beckmann 0.8 nonlinear 2.0",
            rough(Beckmann, 0.8, true, 2.0 / AIR, Rgb::splat(0.9), 1.0, true),
        ),
        ("plastic", smooth(pp, Rgb::new(0.1, 0.25, 0.6), false)),
        (
            "plastic 1.6 nonlinear",
            smooth(1.6 / AIR, Rgb::new(0.7, 0.4, 0.2), true),
        ),
    ]
}

/// `roughplastic` and `plastic` against Mitsuba 3.9.1's own eval (f·cos θi) and pdf at 200
/// direction pairs per configuration (`data/roughplastic_mitsuba.csv`, made by
/// `scripts/roughplastic_values.py`; its docstring has the command). The value's tolerance,
/// 3·10⁻³ relative, covers single-precision arithmetic (Mitsuba sums its 32² or 128² quadrature
/// nodes in f32) and, for Beckmann, the two implementations' different node placements (Mitsuba
/// samples visible normals by numerical inversion, manylight samples D cos θm; both converge to
/// the same integral). The density depends on P(coating), which is proportional to 1 − T(cos θo):
/// near normal incidence T ≈ 0.96, so a table difference of 3·10⁻⁴ in T is ~1 % of the density;
/// its tolerance is 10⁻². Beckmann's densities are not compared: manylight samples D cos θm, not
/// Mitsuba's visible normals (a documented deviation, microfacet.rs), so only the value agrees.
/// The old 1 − R(μ) transmittance was off by up to 31 % (GGX α 0.2) and 112 % (GGX α 0.5)
/// in the value at grazing angles, and by a factor 22 for η < 1.
#[test]
fn rough_plastic_matches_mitsuba_values() {
    let configs = plastic_configs();
    let data = include_str!("data/roughplastic_mitsuba.csv");
    let (mut rows, mut nonzero) = (0, 0);
    // Per configuration, the worst relative difference of the value and of the density.
    let mut worst = vec![[(0.0f64, String::new()), (0.0f64, String::new())]; configs.len()];
    for line in data.lines().skip(1) {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        let k = v[0] as usize;
        let (name, bsdf) = &configs[k];
        let wo = Vec3::new(v[1] as f32, v[2] as f32, v[3] as f32);
        let wi = Vec3::new(v[4] as f32, v[5] as f32, v[6] as f32);
        let want = [v[7], v[8], v[9]];
        let f = bsdf.eval(&C, wo, wi, MODE) * wi.z.abs();
        let pdf = bsdf.pdf_solid_angle(&C, wo, wi) as f64;
        let beckmann = name.starts_with("beckmann") || *name == "defaults";
        for (a, b, what) in [
            (f.x as f64, want[0], "f_r"),
            (f.y as f64, want[1], "f_g"),
            (f.z as f64, want[2], "f_b"),
            (pdf, v[10], "pdf"),
        ] {
            if what == "pdf" && beckmann {
                continue;
            }
            // Relative, with a floor far below the values that matter (f·cos ≳ 10⁻³).
            let rel = (a - b).abs() / (b.abs() + 1e-4);
            let rel = if what == "pdf" { rel * 0.3 } else { rel };
            let slot = &mut worst[k][(what == "pdf") as usize];
            if rel > slot.0 {
                *slot = (
                    rel,
                    format!("{name} {what}: wo {wo} wi {wi}: {a} vs Mitsuba {b}"),
                );
            }
        }
        rows += 1;
        nonzero += (want[1] > 0.0) as usize;
    }
    // Densities are scaled by 0.3 above, so one bound of 3·10⁻³ checks 10⁻² for them.
    for w in worst.iter().flatten().filter(|w| w.0 > 0.0) {
        println!("{:.3e}  {}", w.0, w.1);
    }
    assert_eq!(rows, 9 * 200);
    assert!(nonzero > 1200, "only {nonzero} rows with a nonzero value");
    let max = worst
        .iter()
        .flatten()
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .unwrap();
    assert!(
        max.0 <= 3e-3,
        "worst relative difference {:.3e}: {}",
        max.0,
        max.1
    );
}
