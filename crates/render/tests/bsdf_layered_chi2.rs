//! χ² goodness of fit of the samplers of the BSDFs added with textures (plastic, roughplastic,
//! roughdielectric on the full sphere, ward, blendbsdf, mask, two-sided pairs) against their
//! `pdf_solid_angle` (testkit harness: 10⁶ samples, 100 θ × 200 φ cells over the whole sphere,
//! significance 0.01 Šidák-corrected over [`SUITE_TESTS`]). Delta samples (the plastic coating,
//! the mask pass-through) are reported as absorbed: the harness then checks that the returned
//! fraction equals ∫ pdf, i.e. that the smooth part's density accounts for the lobe selection.

use render::bsdf::{
    Blend, Bsdf, BsdfModel, Diffuse, Mask, MicrofacetDistribution, Plastic, RoughConductor,
    RoughDielectric, RoughPlastic, ShadingContext, TransportMode, TwoSided, Ward,
};
use render::math::{Rgb, Vec2, Vec3};
use render::sampling::Pcg32;
use testkit::chi2::Chi2Test;

const SUITE_TESTS: usize = 2 + 8 + 16 + 4 + 2 + 2 + 2;
const C: ShadingContext = ShadingContext::new(Vec2::ZERO);

fn wo_at(theta_deg: f64) -> Vec3 {
    let t = theta_deg.to_radians();
    let phi = 0.3f64;
    Vec3::new(
        (t.sin() * phi.cos()) as f32,
        (t.sin() * phi.sin()) as f32,
        t.cos() as f32,
    )
}

fn run(name: &str, bsdf: &Bsdf, wo: Vec3, mode: TransportMode, seed: u64) {
    let mut rng = Pcg32::new(seed, 0xbead);
    let test = Chi2Test::new(format!("{name}_{:.3}", wo.z), SUITE_TESTS);
    test.assert(
        || rng.next_f32() as f64,
        |u_lobe, u| {
            let s = bsdf.sample(
                &C,
                wo,
                u_lobe as f32,
                Vec2::new(u[0] as f32, u[1] as f32),
                mode,
            )?;
            if s.is_delta {
                return None;
            }
            Some([s.wi.x as f64, s.wi.y as f64, s.wi.z as f64])
        },
        |w| bsdf.pdf_solid_angle(&C, wo, Vec3::new(w[0] as f32, w[1] as f32, w[2] as f32)) as f64,
    );
}

use MicrofacetDistribution::{Beckmann, Ggx};

fn plastic() -> Bsdf {
    Bsdf::new(BsdfModel::Plastic(Plastic::new(
        1.5,
        Rgb::new(0.2, 0.5, 0.8).into(),
        Rgb::ONE.into(),
        true,
    )))
}

fn rough_plastic(d: MicrofacetDistribution, alpha: f32) -> Bsdf {
    Bsdf::new(BsdfModel::RoughPlastic(RoughPlastic::new(
        d,
        alpha,
        true,
        1.5,
        Rgb::new(0.3, 0.5, 0.2).into(),
        Rgb::ONE.into(),
        true,
    )))
}

fn rough_glass(d: MicrofacetDistribution, au: f32, av: f32) -> Bsdf {
    Bsdf::new(BsdfModel::RoughDielectric(RoughDielectric::new(
        d,
        (au).into(),
        (av).into(),
        true,
        1.5,
        Rgb::ONE.into(),
        Rgb::ONE.into(),
    )))
}

fn ward(au: f32, av: f32) -> Bsdf {
    Bsdf::new(BsdfModel::Ward(Ward {
        alpha_u: au,
        alpha_v: av,
        diffuse_reflectance: Rgb::splat(0.3).into(),
        specular_reflectance: Rgb::splat(0.4).into(),
    }))
}

fn metal(alpha: f32) -> Bsdf {
    Bsdf::new(BsdfModel::RoughConductor(RoughConductor {
        distribution: Ggx,
        alpha_u: alpha.into(),
        alpha_v: alpha.into(),
        eta: Rgb::new(0.2, 0.9, 1.4),
        k: Rgb::new(3.9, 2.4, 1.6),
        specular_reflectance: Rgb::ONE.into(),
        sample_visible: true,
    }))
}

fn diffuse() -> Bsdf {
    Bsdf::new(BsdfModel::Diffuse(Diffuse {
        reflectance: Rgb::splat(0.7).into(),
    }))
}

#[test]
fn plastic_diffuse_part() {
    for (k, t) in [30.0, 70.0].into_iter().enumerate() {
        run(
            "plastic",
            &plastic(),
            wo_at(t),
            TransportMode::Radiance,
            k as u64,
        );
    }
}

#[test]
fn rough_plastic_both_distributions() {
    let mut seed = 10;
    for d in [Beckmann, Ggx] {
        for a in [0.1, 0.4] {
            let b = rough_plastic(d, a);
            for t in [30.0, 70.0] {
                seed += 1;
                run(
                    &format!("roughplastic_{d:?}_{a}"),
                    &b,
                    wo_at(t),
                    TransportMode::Radiance,
                    seed,
                );
            }
        }
    }
}

#[test]
fn rough_dielectric_full_sphere() {
    let mut seed = 20;
    for (d, au, av) in [
        (Ggx, 0.2, 0.2),
        (Beckmann, 0.2, 0.2),
        (Ggx, 0.1, 0.4),
        (Ggx, 0.6, 0.6),
    ] {
        let b = rough_glass(d, au, av);
        for t in [30.0, 70.0, 150.0, 130.0] {
            seed += 1;
            let mode = if seed % 2 == 0 {
                TransportMode::Radiance
            } else {
                TransportMode::Importance
            };
            run(
                &format!("roughdielectric_{d:?}_{au}_{av}"),
                &b,
                wo_at(t),
                mode,
                seed,
            );
        }
    }
}

#[test]
fn ward_isotropic_and_anisotropic() {
    let mut seed = 40;
    for (au, av) in [(0.15, 0.15), (0.1, 0.35)] {
        let b = ward(au, av);
        for t in [30.0, 70.0] {
            seed += 1;
            run(
                &format!("ward_{au}_{av}"),
                &b,
                wo_at(t),
                TransportMode::Radiance,
                seed,
            );
        }
    }
}

#[test]
fn blend_of_diffuse_and_rough_metal() {
    let b = Bsdf::new(BsdfModel::Blend(Blend {
        weight: 0.3.into(),
        a: Box::new(diffuse()),
        b: Box::new(metal(0.2)),
    }));
    run("blend", &b, wo_at(30.0), TransportMode::Radiance, 50);
    run("blend", &b, wo_at(70.0), TransportMode::Radiance, 51);
}

#[test]
fn mask_smooth_part() {
    let b = Bsdf::new(BsdfModel::Mask(Mask {
        opacity: 0.6.into(),
        nested: Box::new(metal(0.3)),
    }));
    run("mask", &b, wo_at(30.0), TransportMode::Radiance, 60);
    run("mask", &b, wo_at(70.0), TransportMode::Radiance, 61);
}

#[test]
fn two_sided_pair_front_and_back() {
    let b = Bsdf::new(BsdfModel::TwoSided(TwoSided {
        front: Box::new(metal(0.2)),
        back: Box::new(ward(0.2, 0.2)),
    }));
    run(
        "twosided_pair",
        &b,
        wo_at(40.0),
        TransportMode::Radiance,
        70,
    );
    run(
        "twosided_pair",
        &b,
        wo_at(140.0),
        TransportMode::Radiance,
        71,
    );
}
