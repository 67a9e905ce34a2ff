//! χ² goodness of fit of the direction warps against their densities, with the testkit harness
//! (10⁶ samples per test by default, fixed seeds, significance 0.01 Šidák-corrected over the
//! tests of this file).

use render::math::{Vec2, Vec3};
use render::sampling::Pcg32;
use render::sampling::warp::*;
use testkit::chi2::Chi2Test;

const SUITE_TESTS: usize = 5;

fn run(name: &str, seed: u64, warp: impl Fn(Vec2) -> Option<Vec3>, pdf: impl Fn(Vec3) -> f64) {
    let mut rng = Pcg32::new(seed, 0x3a7f);
    Chi2Test::new(name, SUITE_TESTS).assert(
        || rng.next_f32() as f64,
        |_, u| {
            let w = warp(Vec2::new(u[0] as f32, u[1] as f32))?;
            Some([w.x as f64, w.y as f64, w.z as f64])
        },
        |w| pdf(Vec3::new(w[0] as f32, w[1] as f32, w[2] as f32)),
    );
}

#[test]
fn cosine_hemisphere_matches_its_pdf() {
    run(
        "cosine_hemisphere",
        1,
        |u| Some(square_to_cosine_hemisphere(u)),
        |w| cosine_hemisphere_pdf_solid_angle(w) as f64,
    );
}

#[test]
fn uniform_sphere_matches_its_pdf() {
    run(
        "uniform_sphere",
        2,
        |u| Some(square_to_uniform_sphere(u)),
        |_| UNIFORM_SPHERE_PDF_SOLID_ANGLE as f64,
    );
}

#[test]
fn uniform_cones_match_their_pdf() {
    for (i, cos_max) in [0.2f32, 0.9, 0.995].into_iter().enumerate() {
        run(
            &format!("uniform_cone_{cos_max}"),
            3 + i as u64,
            |u| Some(square_to_uniform_cone(u, cos_max)),
            |w| {
                if w.z >= cos_max {
                    uniform_cone_pdf_solid_angle(cos_max) as f64
                } else {
                    0.0
                }
            },
        );
    }
}
