//! Unclamped full-BSDF virtual point lights converge to the path tracer (docs/algorithms.md §8.5):
//! the mean of many independent VPL passes must agree, block by block, with a path-traced
//! render of the same scene at the same size (itself checked against Mitsuba 3 in
//! `agreement.rs`). One VPL set lights every pixel of a pass, so the errors of a pass are
//! correlated across the image; the test therefore takes each block's variance from the spread
//! of that block over the passes (`block_test_passes`: Student's t with P − 1 degrees of freedom,
//! significance 0.01 Šidák-corrected over blocks and channels). A negative control shows that
//! the same test rejects the diffuse-only, geometry-clamped baseline on the glossy scene.

mod common;

use common::*;
use metrics::block_test::block_test_passes;
use render::film::Image;
use render::integrator::driver::{PassPlan, run_passes};
use render::scene::Scene;
use std::path::Path;
use std::sync::atomic::AtomicBool;
use virtual_lights::passes::{
    Clamp, Gather, LightModel, PointOptions, VplPasses, VplRenderConfig, max_bounce_for_depth,
};
use virtual_lights::{LightTracer, VplEmission};

/// Size of the images compared (the blocks are 8×8).
const SIZE: u32 = 48;
/// Light paths per pass and passes per VPL render.
const LIGHT_PATHS: u32 = 100;
const PASSES: u32 = 40;
/// Samples per pixel of the path-traced reference.
const PATH_SPP: u32 = 1024;

fn scene_path(name: &str) -> std::path::PathBuf {
    repo_root().join("scenes").join(name).join("scene.xml")
}

fn load_at_size(path: &Path) -> render::scene::SceneDescription {
    let s = SIZE.to_string();
    let mut desc = load(path, &[("resx", &s), ("resy", &s)]);
    desc.film.width = SIZE;
    desc.film.height = SIZE;
    desc
}

/// The individual passes of a VPL render (seed 7), recovered from the running means.
fn vpl_passes(
    path: &Path,
    light_paths: u32,
    passes: u32,
    emission: VplEmission,
    clamp: Clamp,
) -> Vec<Image> {
    let desc = load_at_size(path);
    let max_depth = desc.integrator.max_depth;
    let config = VplRenderConfig {
        tracer: LightTracer {
            n_paths: light_paths,
            max_bounce: max_bounce_for_depth(max_depth),
        },
        model: LightModel::Points(PointOptions {
            emission,
            clamp,
            compensate: false,
            clamp_growth: None,
        }),
        max_depth,
        hide_emitters: desc.integrator.hide_emitters,
        gather: Gather::Brute,
        gather_fraction: 1.0,
    };
    let scene = Scene::build(desc);
    let mut previous: Option<Image> = None;
    let mut out = Vec::new();
    run_passes(
        &mut VplPasses::new(&scene, &config, 7, 1),
        (SIZE, SIZE),
        PassPlan {
            passes: Some(passes),
            time: None,
        },
        &AtomicBool::new(false),
        &|_| {},
        &mut |t, sums| {
            let mean = sums.image();
            // pass_t = t·mean_t − (t − 1)·mean_{t−1}
            let mut pass = mean.clone();
            if let Some(prev) = &previous {
                for (m, q) in pass.pixels.iter_mut().zip(&prev.pixels) {
                    *m = *m * t as f32 - *q * (t - 1) as f32;
                }
            }
            previous = Some(mean);
            out.push(pass);
        },
    );
    assert_eq!(out.len(), passes as usize);
    out
}

fn compare(name: &str, label: &str, passes: &[Image], path_spp: u32) -> BlockReport {
    let reference = render_path(load_at_size(&scene_path(name)), path_spp, 11);
    let ref_var = Image {
        pixels: reference.variance.clone(),
        ..reference.clone()
    };
    let r = block_test_passes(passes, &reference, &ref_var, 8).unwrap();
    println!("{label}: {r:?}");
    r
}

fn assert_agrees(name: &str, r: &BlockReport) {
    assert!(
        r.passed(),
        "{name}: block {:?} differs: |t| = {:.2} > {:.2}",
        r.worst,
        r.max_abs_z,
        r.z_critical
    );
}

#[test]
fn unclamped_vpls_match_the_path_tracer_on_cornell_box() {
    let passes = vpl_passes(
        &scene_path("cornell-box"),
        LIGHT_PATHS,
        PASSES,
        VplEmission::Full,
        Clamp::None,
    );
    let r = compare("cornell-box", "cornell-box", &passes, PATH_SPP);
    assert_agrees("cornell-box", &r);
}

/// The glossy case: a spot light aimed at a rough copper reflector, so most indirect light
/// leaves VPLs on the metal with its full (glossy) BSDF.
#[test]
fn unclamped_vpls_match_the_path_tracer_on_spot_reflector() {
    let full = vpl_passes(
        &scene_path("spot-reflector"),
        LIGHT_PATHS,
        PASSES,
        VplEmission::Full,
        Clamp::None,
    );
    let r = compare("spot-reflector", "spot-reflector", &full, PATH_SPP);
    assert_agrees("spot-reflector", &r);
    // Negative control: diffuse-only emission with a geometry clamp loses the light the
    // reflector sends on, and the test sees it.
    let baseline = vpl_passes(
        &scene_path("spot-reflector"),
        LIGHT_PATHS,
        PASSES,
        VplEmission::DiffuseOnly,
        Clamp::Geometry(Some(1.0)),
    );
    let r = compare(
        "spot-reflector",
        "spot-reflector, diffuse-only and clamped",
        &baseline,
        PATH_SPP,
    );
    assert!(!r.passed() && r.mean_rel_diff < -0.05, "{r:?}");
}
