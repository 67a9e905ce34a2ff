//! χ² goodness of fit of every non-delta BSDF sampler against its `pdf_solid_angle`
//! (docs/algorithms.md §8.1).
//!
//! Every test draws 10⁶ samples with a fixed-seed `Pcg32`, histograms them on a 100 θ × 200 φ grid
//! over the whole sphere, integrates the pdf per cell by adaptive Gauss–Legendre quadrature
//! (testkit), pools cells with < 5 expected, and rejects at significance 0.01 Šidák-corrected over
//! the [`SUITE_TESTS`] tests of this file. Incident directions θo ∈ {0°, 30°, 60°, 85°} at azimuth
//! φo = 0.3 rad (off the axes, so anisotropy is exercised).
//!
//! On the smallest roughness α = 0.01: the reflected lobe is about 2α ≈ 0.02 rad wide, narrower than
//! a grid cell (π/100 ≈ 0.031 rad), so it falls into a few cells; the test is still exact (any
//! partition is a valid χ² test and the adaptive quadrature resolves the lobe within each cell,
//! refining each cell up to 7 times), it just has less power against errors inside the lobe, which
//! the α ≥ 0.05 cases cover.
//!
//! The principled cases (Mitsuba 3's `principled` and `principledthin`) mix their lobes, so the
//! test checks the lobe choice as well as each lobe's sampler; the transmissive ones are also
//! queried from below the surface (θo ∈ {95°, 120°, 150°, 180°}).

use render::bsdf::{
    Bsdf, BsdfModel, Diffuse, MicrofacetDistribution, Principled, PrincipledThin, RoughConductor,
    ShadingContext, TransportMode,
};
use render::math::{Rgb, Vec2, Vec3};

/// Texture coordinates of every query (the models under test are untextured).
const C: ShadingContext = ShadingContext::new(Vec2::ZERO);
use render::sampling::Pcg32;
use testkit::chi2::Chi2Test;

/// Number of χ² tests in this file (for the Šidák correction).
const SUITE_TESTS: usize = 4 + 2 * 6 * 4 + 2 * 4 + PRINCIPLED_GROUPS * 4;

/// Principled groups (4 incident directions each) below.
const PRINCIPLED_GROUPS: usize = 8 + 3;

fn wo_at(theta_deg: f64) -> Vec3 {
    let t = theta_deg.to_radians();
    let phi = 0.3f64;
    Vec3::new(
        (t.sin() * phi.cos()) as f32,
        (t.sin() * phi.sin()) as f32,
        t.cos() as f32,
    )
}

fn run_chi2(name: &str, bsdf: Bsdf, theta_deg: f64, seed: u64) {
    let wo = wo_at(theta_deg);
    let mut rng = Pcg32::new(seed, 0x5eed);
    let test = Chi2Test::new(format!("{name}_theta{theta_deg}"), SUITE_TESTS);
    let mode = TransportMode::Radiance;
    let r = test.assert(
        || rng.next_f32() as f64,
        |u_lobe, u| {
            let s = bsdf.sample(
                &C,
                wo,
                u_lobe as f32,
                Vec2::new(u[0] as f32, u[1] as f32),
                mode,
            )?;
            Some([s.wi.x as f64, s.wi.y as f64, s.wi.z as f64])
        },
        |w| bsdf.pdf_solid_angle(&C, wo, Vec3::new(w[0] as f32, w[1] as f32, w[2] as f32)) as f64,
    );
    eprintln!(
        "{name} θo={theta_deg}: χ² = {:.1}, dof {}, p = {:.3} (reject below {:.1e}), ∫pdf = {:.5}",
        r.chi2, r.dof, r.p_value, r.threshold, r.pdf_integral
    );
}

fn rough(distribution: MicrofacetDistribution, au: f32, av: f32, visible: bool) -> Bsdf {
    Bsdf::new(BsdfModel::RoughConductor(RoughConductor {
        distribution,
        alpha_u: au.into(),
        alpha_v: av.into(),
        eta: Rgb::new(0.2, 0.9, 1.4),
        k: Rgb::new(3.9, 2.4, 1.6),
        specular_reflectance: Rgb::ONE.into(),
        sample_visible: visible,
    }))
}

macro_rules! chi2_tests {
    ($($name:ident: $bsdf:expr;)*) => {
        $(
            mod $name {
                use super::*;
                #[test] fn theta_00() { run_chi2(stringify!($name), $bsdf, 0.0, 1); }
                #[test] fn theta_30() { run_chi2(stringify!($name), $bsdf, 30.0, 2); }
                #[test] fn theta_60() { run_chi2(stringify!($name), $bsdf, 60.0, 3); }
                #[test] fn theta_85() { run_chi2(stringify!($name), $bsdf, 85.0, 4); }
            }
        )*
    };
}

macro_rules! chi2_tests_below {
    ($($name:ident: $bsdf:expr;)*) => {
        $(
            mod $name {
                use super::*;
                #[test] fn theta_095() { run_chi2(stringify!($name), $bsdf, 95.0, 5); }
                #[test] fn theta_120() { run_chi2(stringify!($name), $bsdf, 120.0, 6); }
                #[test] fn theta_150() { run_chi2(stringify!($name), $bsdf, 150.0, 7); }
                #[test] fn theta_180() { run_chi2(stringify!($name), $bsdf, 180.0, 8); }
            }
        )*
    };
}

use MicrofacetDistribution::{Beckmann, Ggx};

fn principled(f: impl FnOnce(&mut Principled)) -> Bsdf {
    let mut p = Principled {
        base_color: Rgb::new(0.8, 0.4, 0.2).into(),
        ..Principled::default()
    };
    f(&mut p);
    Bsdf::new(BsdfModel::Principled(Box::new(p)))
}

fn thin(f: impl FnOnce(&mut PrincipledThin)) -> Bsdf {
    let mut p = PrincipledThin {
        base_color: Rgb::new(0.3, 0.6, 0.9).into(),
        ..PrincipledThin::default()
    };
    f(&mut p);
    Bsdf::new(BsdfModel::PrincipledThin(Box::new(p)))
}

/// Mitsuba's documentation example (every lobe on), with η from specular 0.6.
fn principled_everything() -> Bsdf {
    principled(|p| {
        p.base_color = Rgb::ONE.into();
        p.metallic = 0.7.into();
        p.eta = render::bsdf::principled::eta_from_specular(0.6);
        p.roughness = 0.2.into();
        p.spec_tint = 0.4.into();
        p.anisotropic = 0.5.into();
        p.sheen = 0.3.into();
        p.sheen_tint = 0.2.into();
        p.clearcoat = 0.6.into();
        p.clearcoat_gloss = 0.3.into();
        p.spec_trans = 0.4.into();
    })
}

fn principled_glass() -> Bsdf {
    principled(|p| {
        p.spec_trans = 0.9.into();
        p.roughness = 0.35.into();
        p.eta = 1.5;
    })
}

fn thin_translucent() -> Bsdf {
    thin(|p| {
        p.spec_trans = 0.4.into();
        p.diff_trans = 1.2.into();
        p.roughness = 0.45.into();
        p.sheen = 0.5.into();
    })
}

chi2_tests! {
    principled_default: principled(|_| {});
    principled_metallic: principled(|p| { p.metallic = 1.0.into(); p.roughness = 0.3.into(); });
    principled_spec_trans: principled_glass();
    principled_clearcoat: principled(|p| {
        p.clearcoat = 1.0.into();
        p.clearcoat_gloss = 0.5.into();
        p.roughness = 0.6.into();
    });
    principled_aniso: principled(|p| {
        p.anisotropic = 0.8.into();
        p.roughness = 0.4.into();
        p.metallic = 0.5.into();
    });
    principled_all: principled_everything();
    thin_diff_trans: thin_translucent();
    thin_glossy: thin(|p| {
        p.spec_trans = 0.8.into();
        p.eta = 1.33.into();
        p.roughness = 0.3.into();
        p.anisotropic = 0.5.into();
        p.diff_trans = 0.4.into();
    });
}

chi2_tests_below! {
    principled_spec_trans_inside: principled_glass();
    principled_all_inside: principled_everything();
    thin_diff_trans_below: thin_translucent();
}

chi2_tests! {
    diffuse: Bsdf::new(BsdfModel::Diffuse(Diffuse { reflectance: Rgb::splat(0.5).into() }));
    beckmann_a001: rough(Beckmann, 0.01, 0.01, true);
    beckmann_a005: rough(Beckmann, 0.05, 0.05, true);
    beckmann_a020: rough(Beckmann, 0.2, 0.2, true);
    beckmann_a050: rough(Beckmann, 0.5, 0.5, true);
    beckmann_a100: rough(Beckmann, 1.0, 1.0, true);
    beckmann_aniso: rough(Beckmann, 0.1, 0.4, true);
    ggx_a001: rough(Ggx, 0.01, 0.01, true);
    ggx_a005: rough(Ggx, 0.05, 0.05, true);
    ggx_a020: rough(Ggx, 0.2, 0.2, true);
    ggx_a050: rough(Ggx, 0.5, 0.5, true);
    ggx_a100: rough(Ggx, 1.0, 1.0, true);
    ggx_aniso: rough(Ggx, 0.1, 0.4, true);
    ggx_all_normals_a020: rough(Ggx, 0.2, 0.2, false);
    ggx_all_normals_aniso: rough(Ggx, 0.1, 0.4, false);
}
