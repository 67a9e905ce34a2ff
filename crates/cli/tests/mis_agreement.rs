//! Agreement of `mis` with connections (no merging, so unbiased) with Mitsuba 3: the block z-test
//! of `agreement.rs` (docs/algorithms.md §8.4) on cornell-box, spot-reflector, veach-bidir and
//! staircase2 at their references' size, one light cache per pass of one sample per pixel, K = 1
//! connection per camera vertex and a quarter light path per camera sample (the pilot's cheapest
//! mix with connections). The pixels of a pass share its light cache, but each camera vertex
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

#[test]
fn spot_reflector_mis_matches_mitsuba() {
    check_bundled("spot-reflector", 128);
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
