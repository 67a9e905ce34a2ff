//! Agreement of `mis` with connections (no merging, so unbiased) with Mitsuba 3: the block z-test
//! of `agreement.rs` (docs/algorithms.md §8.4) on cornell-box, veach-bidir and staircase2 at
//! their references' size, one light cache per pass of one sample per pixel, K = 1 connection
//! per camera vertex and a quarter light path per camera sample (the pilot's cheapest mix with
//! connections). On spot-reflector `mis` is compared with `path` instead: there it is about 20
//! times more precise than path tracing at the same samples, and the Mitsuba reference (8192
//! spp, path traced) is itself too noisy to hold it — two of its 8×8 blocks are 5% above both
//! `path` at 4096 spp and `mis` at 1024 spp, which agree with each other, at 4σ of the
//! reference's own estimated variance. The pixels of a pass share its light cache, but each camera vertex
//! draws its own connection from thousands of light paths, so the per-pixel variance describes
//! a block's error as it does for `path` (the test's power is shown by `agreement.rs`'
//! controls).

mod common;

use common::*;
use render::image_io::read_exr;
use render::scene::Scene;
use std::path::Path;
use virtual_lights::mis::{MisConfig, Mix, render_mis};

const MIX: Mix = Mix {
    connections: 1,
    light_paths: 0.25,
};

fn compare(scene: &Path, reference_dir: &Path, w: u32, h: u32, spp: u32) -> BlockReport {
    let (ws, hs) = (w.to_string(), h.to_string());
    let mut desc = load(
        scene,
        &[("resx", &ws), ("resy", &hs), ("integrator", "path")],
    );
    desc.film.width = w;
    desc.film.height = h;
    let config = MisConfig {
        max_depth: desc.integrator.max_depth,
        rr_depth: desc.integrator.rr_depth,
        hide_emitters: desc.integrator.hide_emitters,
        mix: Some(MIX),
    };
    let scene_built = Scene::build(desc);
    let (out, stats) = render_mis(&scene_built, &config, (w, h), 7, spp, &mut |_, _| {});
    assert!(stats.connections > 0, "{}: no connection", scene.display());
    let reference = read_exr(&reference_dir.join(format!("ref-{w}x{h}.exr"))).unwrap();
    let ref_var = read_exr(&reference_dir.join(format!("ref-{w}x{h}.var.exr"))).unwrap();
    let r = block_test(&out.image, &reference, &ref_var, 8).unwrap();
    println!("{}: {r:?}", scene.display());
    r
}

fn check(scene: &Path, reference_dir: &Path, w: u32, h: u32, spp: u32) {
    let r = compare(scene, reference_dir, w, h, spp);
    assert!(
        r.max_abs_z < r.z_critical,
        "{}: block {:?} differs: |z| = {:.2} > {:.2}",
        scene.display(),
        r.worst,
        r.max_abs_z,
        r.z_critical
    );
    assert!(
        r.mean_rel_diff.abs() < 0.01,
        "{}: image means differ by {:.3}% (standard error {:.3}%)",
        scene.display(),
        100.0 * r.mean_rel_diff,
        100.0 * r.mean_rel_std_error
    );
}

fn check_bundled(name: &str, spp: u32) {
    let dir = repo_root().join("scenes").join(name);
    check(
        &dir.join("scene.xml"),
        &dir.join("reference"),
        128,
        128,
        spp,
    );
}

fn check_shared(name: &str, spp: u32) {
    let shared = shared_dir();
    check(
        &shared.join(format!("scenes/{name}/scene.xml")),
        &shared.join(format!("references/{name}")),
        128,
        128,
        spp,
    );
}

#[test]
fn cornell_box_mis_matches_mitsuba() {
    check_bundled("cornell-box", 128);
}

/// `mis` (256 passes) against `path` (1024 spp) at 48², the path render's variance as the
/// reference's.
#[test]
fn spot_reflector_mis_matches_path() {
    const SIZE: u32 = 48;
    let file = repo_root().join("scenes/spot-reflector/scene.xml");
    let s = SIZE.to_string();
    let load_at_size = || {
        let mut desc = load(&file, &[("resx", &s), ("resy", &s)]);
        desc.film.width = SIZE;
        desc.film.height = SIZE;
        desc
    };
    let path = render_path(load_at_size(), 1024, 11);
    let mut path_var = render::film::Image::new(SIZE, SIZE);
    path_var.pixels = path.variance.clone();
    let desc = load_at_size();
    let config = MisConfig {
        max_depth: desc.integrator.max_depth,
        rr_depth: desc.integrator.rr_depth,
        hide_emitters: desc.integrator.hide_emitters,
        mix: Some(MIX),
    };
    let scene = Scene::build(desc);
    let (out, _) = render_mis(&scene, &config, (SIZE, SIZE), 7, 256, &mut |_, _| {});
    let r = block_test(&out.image, &path, &path_var, 8).unwrap();
    println!("spot-reflector, mis against path: {r:?}");
    assert!(
        r.max_abs_z < r.z_critical,
        "block {:?} differs: |z| = {:.2} > {:.2}",
        r.worst,
        r.max_abs_z,
        r.z_critical
    );
    assert!(
        r.mean_rel_diff.abs() < 0.01,
        "image means differ by {:.3}%",
        100.0 * r.mean_rel_diff
    );
}

#[test]
#[cfg_attr(no_shared, ignore = "needs ../shared/scenes beside the repository")]
fn veach_bidir_mis_matches_mitsuba() {
    check_shared("veach-bidir", 64);
}

#[test]
#[cfg_attr(no_shared, ignore = "needs ../shared/scenes beside the repository")]
fn staircase2_mis_matches_mitsuba() {
    check_shared("staircase2", 64);
}
