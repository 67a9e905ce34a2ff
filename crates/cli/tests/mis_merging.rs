//! Merging in `mis` (docs/algorithms.md §7.1–7.2). With merging only (`merge = only`) the
//! estimator is `vsl`'s — direct light by the path tracer's two strategies at the first non-delta
//! camera vertex, all indirect light from the light vertices gathered there as spheres — with the
//! lights of a pass drawn K at a time instead of all summed, so its expectation is `vsl`'s with
//! the same light paths, radius rule (`radius = global`, the same fraction) and shrinking
//! schedule (`progressive`), bias included. The two renders share no sampling code above the cone
//! integral: `vsl` sums every light with its own generators, `mis` draws K of them per camera
//! vertex and traces its own light paths. Both are sets of independent passes whose pixels are
//! correlated within a pass, so they are compared by the two-sample block test over passes
//! (`block_test_pass_sets`: Welch's z per 8×8 block and channel, Student's t with P − 1 degrees of
//! freedom, significance 0.01 Šidák-corrected).
//!
//! Merging beside every other strategy (`merge = on`) is biased by the spheres' blur where the
//! merges carry weight; the radii shrink per pass so the mean converges. At the reference's
//! size and 128 passes it must still pass the block test against the Mitsuba 3 reference of
//! cornell-box, as the unbiased mixes do in `mis_agreement.rs`.

mod common;

use common::*;
use metrics::block_test::{BlockReport, block_test_pass_sets, block_test_passes};
use render::film::Image;
use render::image_io::read_exr;
use render::integrator::driver::{PassPlan, run_passes};
use render::scene::Scene;
use std::path::Path;
use std::sync::atomic::AtomicBool;
use virtual_lights::LightTracer;
use virtual_lights::mis::merging::{DEFAULT_RADIUS_FRACTION, Merge};
use virtual_lights::mis::{MisConfig, Mix, render_mis};
use virtual_lights::passes::{
    Gather, LightModel, SphereOptions, VplPasses, VplRenderConfig, max_bounce_for_depth,
};
use virtual_lights::vsl::radius::RadiusRule;

/// Size of the images compared with `vsl` (blocks of 8×8), and their depth limit.
const SIZE: u32 = 48;
const MAX_DEPTH: &str = "5";
/// Light paths per pass (both renders) and passes per render.
const LIGHT_PATHS: u32 = 100;
const PASSES: u32 = 40;
/// Merges per camera vertex of `mis` with merging only.
const MERGES: u32 = 8;

fn scene_file(name: &str) -> std::path::PathBuf {
    repo_root().join("scenes").join(name).join("scene.xml")
}

fn load_small(path: &Path) -> render::scene::SceneDescription {
    let s = SIZE.to_string();
    let mut desc = load(
        path,
        &[("resx", &s), ("resy", &s), ("max_depth", MAX_DEPTH)],
    );
    desc.film.width = SIZE;
    desc.film.height = SIZE;
    desc
}

/// The passes of `vsl` with one global, shrinking radius.
fn vsl_passes(path: &Path) -> Vec<Image> {
    let desc = load_small(path);
    let max_depth = desc.integrator.max_depth;
    let config = VplRenderConfig {
        tracer: LightTracer {
            n_paths: LIGHT_PATHS,
            max_bounce: max_bounce_for_depth(max_depth),
        },
        model: LightModel::Spheres(SphereOptions {
            radius: RadiusRule::Global {
                fraction: DEFAULT_RADIUS_FRACTION,
            },
            max_samples: 64,
            progressive: true,
        }),
        max_depth,
        hide_emitters: desc.integrator.hide_emitters,
        gather: Gather::Brute,
        gather_fraction: 1.0,
    };
    let scene = Scene::build(desc);
    let mut out = Vec::new();
    run_passes(
        &mut VplPasses::new(&scene, &config, 3, 1),
        (SIZE, SIZE),
        PassPlan {
            passes: Some(PASSES),
            time: None,
        },
        &AtomicBool::new(false),
        &|_| {},
        &mut pass_images((SIZE, SIZE), &mut out),
    );
    out
}

/// The passes of `mis` with `mix`, one sample per pixel each.
fn mis_passes(desc: render::scene::SceneDescription, mix: Mix, passes: u32) -> Vec<Image> {
    let (w, h) = (desc.film.width, desc.film.height);
    let config = MisConfig {
        max_depth: desc.integrator.max_depth,
        rr_depth: desc.integrator.rr_depth,
        hide_emitters: desc.integrator.hide_emitters,
        mix: Some(mix),
        merge_radius: DEFAULT_RADIUS_FRACTION,
    };
    let scene = Scene::build(desc);
    let mut out = Vec::new();
    let (_, stats) = render_mis(
        &scene,
        &config,
        (w, h),
        7,
        passes,
        &mut pass_images((w, h), &mut out),
    );
    assert!(stats.cone_samples > 0, "no merge was evaluated");
    out
}

fn assert_agrees(label: &str, r: &BlockReport) {
    println!("{label}: {r:?}");
    assert!(
        r.passed(),
        "{label}: block {:?} differs: |t| = {:.2} > {:.2}",
        r.worst,
        r.max_abs_z,
        r.z_critical
    );
}

fn merging_only_reproduces_vsl(name: &str) {
    let file = scene_file(name);
    let vsl = vsl_passes(&file);
    let mix = Mix {
        connections: MERGES,
        light_paths: LIGHT_PATHS as f32 / (SIZE * SIZE) as f32,
        merge: Merge::Only,
    };
    let mis = mis_passes(load_small(&file), mix, PASSES);
    let r = block_test_pass_sets(&mis, &vsl, 8).unwrap();
    assert_agrees(&format!("{name}: mis merging only against vsl"), &r);
}

#[test]
fn merging_only_reproduces_vsl_on_cornell_box() {
    merging_only_reproduces_vsl("cornell-box");
}

/// Light reaches the room through a rough metal reflector: the spheres sit on a glossy surface,
/// where the cone integral's BSDF strategies draw samples.
#[test]
fn merging_only_reproduces_vsl_on_spot_reflector() {
    merging_only_reproduces_vsl("spot-reflector");
}

#[test]
fn merging_beside_the_other_strategies_matches_mitsuba_on_cornell_box() {
    let dir = repo_root().join("scenes/cornell-box");
    let mut desc = load(
        &dir.join("scene.xml"),
        &[("resx", "128"), ("resy", "128"), ("integrator", "path")],
    );
    desc.film.width = 128;
    desc.film.height = 128;
    let mix = Mix {
        connections: 1,
        light_paths: 0.25,
        merge: Merge::On,
    };
    let passes = mis_passes(desc, mix, 128);
    let reference = read_exr(&dir.join("reference/ref-128x128.exr")).unwrap();
    let ref_var = read_exr(&dir.join("reference/ref-128x128.var.exr")).unwrap();
    let r = block_test_passes(&passes, &reference, &ref_var, 8).unwrap();
    assert_agrees("cornell-box, mis with merging", &r);
    assert!(
        r.mean_rel_diff.abs() < 0.01,
        "image means differ by {:.3}% (standard error {:.3}%)",
        100.0 * r.mean_rel_diff,
        100.0 * r.mean_rel_std_error
    );
}
