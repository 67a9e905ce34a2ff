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

use render::bsdf::{
    Bsdf, BsdfModel, Diffuse, MicrofacetDistribution, RoughConductor, ShadingContext, TransportMode,
};
use render::math::{Rgb, Vec2, Vec3};

/// Texture coordinates of every query (the models under test are untextured).
const C: ShadingContext = ShadingContext::new(Vec2::ZERO);
use render::sampling::Pcg32;
use testkit::chi2::Chi2Test;

/// Number of χ² tests in this file (for the Šidák correction).
const SUITE_TESTS: usize = 4 + 2 * 6 * 4 + 2 * 4;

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
            Some([s.wi.x as f64, s.wi.y as f64, s.wi.z as f64])
        },
        |w| bsdf.pdf_solid_angle(&C, wo, Vec3::new(w[0] as f32, w[1] as f32, w[2] as f32)) as f64,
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

use MicrofacetDistribution::{Beckmann, Ggx};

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
