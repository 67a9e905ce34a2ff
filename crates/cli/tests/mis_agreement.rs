//! Agreement of `mis` with connections and light tracing (no merging, so unbiased) with Mitsuba
//! 3: the block z-test of `agreement.rs` (docs/algorithms.md §8.4) on cornell-box, veach-bidir
//! and staircase2 at their references' size, one light cache per pass of one sample per pixel,
//! K = 1 connection per camera vertex and a quarter light path per camera sample (the pilot's
//! cheapest mix with connections); and light tracing beside path tracing alone (K = 0, one light
//! path per camera sample) on cornell-box and veach-bidir, whose glass egg casts caustics that
//! light tracing carries. On spot-reflector `mis` is compared with `path` instead: there it is about 20
//! times more precise than path tracing at the same samples, and the Mitsuba reference (8192
//! spp, path traced) is itself too noisy to hold it — two of its 8×8 blocks are 5% above both
//! `path` at 4096 spp and `mis` at 1024 spp, which agree with each other, at 4σ of the
//! reference's own estimated variance. The pixels of a pass share its light cache, and one light
//! vertex splats onto several neighbouring pixels (the filter's footprint), so a block's variance
//! is not the sum of its pixels': it comes from the spread of the block's mean over the passes
//! (`block_test_passes`, Student's t), as for the many-light integrators.

mod common;

use common::*;
use metrics::block_test::block_test_passes;
use render::film::Image;
use render::image_io::read_exr;
use render::scene::Scene;
use std::path::Path;
use virtual_lights::mis::merging::{DEFAULT_RADIUS_FRACTION, Merge};
use virtual_lights::mis::{MisConfig, Mix, render_mis};

const MIX: Mix = Mix {
    connections: 1,
    light_paths: 0.25,
    merge: Merge::Off,
};

/// Light tracing beside path tracing, without connections.
const LIGHT_TRACING: Mix = Mix {
    connections: 0,
    light_paths: 1.0,
    merge: Merge::Off,
};

/// Renders `passes` passes of `mis` and returns each pass's own image (every pass is one unit of
/// the sums).
fn mis_passes(
    scene: &Scene,
    config: &MisConfig,
    (w, h): (u32, u32),
    passes: u32,
) -> (Vec<Image>, virtual_lights::mis::MisStats) {
    let mut images = Vec::new();
    let (_, stats) = render_mis(
        scene,
        config,
        (w, h),
        7,
        passes,
        &mut pass_images((w, h), &mut images),
    );
    (images, stats)
}

/// `mis` with the scene's depth settings and the fixed `mix`.
fn config_with(desc: &render::scene::SceneDescription, mix: Mix) -> MisConfig {
    MisConfig {
        max_depth: desc.integrator.max_depth,
        rr_depth: desc.integrator.rr_depth,
        hide_emitters: desc.integrator.hide_emitters,
        mix: Some(mix),
        merge_radius: DEFAULT_RADIUS_FRACTION,
    }
}

/// The block test and the 1% bound on the image means, for the render of `what`.
fn assert_agrees(what: &str, r: &BlockReport) {
    assert!(
        r.max_abs_z < r.z_critical,
        "{what}: block {:?} differs: |z| = {:.2} > {:.2}",
        r.worst,
        r.max_abs_z,
        r.z_critical
    );
    assert!(
        r.mean_rel_diff.abs() < 0.01,
        "{what}: image means differ by {:.3}% (standard error {:.3}%)",
        100.0 * r.mean_rel_diff,
        100.0 * r.mean_rel_std_error
    );
}

fn compare(
    scene: &Path,
    reference_dir: &Path,
    (w, h): (u32, u32),
    spp: u32,
    mix: Mix,
) -> BlockReport {
    let (ws, hs) = (w.to_string(), h.to_string());
    let mut desc = load(
        scene,
        &[("resx", &ws), ("resy", &hs), ("integrator", "path")],
    );
    desc.film.width = w;
    desc.film.height = h;
    let config = config_with(&desc, mix);
    let scene_built = Scene::build(desc);
    let (passes, stats) = mis_passes(&scene_built, &config, (w, h), spp);
    assert!(
        stats.splats > 0 && (mix.connections == 0 || stats.connections > 0),
        "{}: no splat or connection",
        scene.display()
    );
    let reference = read_exr(&reference_dir.join(format!("ref-{w}x{h}.exr"))).unwrap();
    let ref_var = read_exr(&reference_dir.join(format!("ref-{w}x{h}.var.exr"))).unwrap();
    let r = block_test_passes(&passes, &reference, &ref_var, 8).unwrap();
    println!("{}: {r:?}", scene.display());
    r
}

fn check(scene: &Path, reference_dir: &Path, spp: u32, mix: Mix) {
    let r = compare(scene, reference_dir, (128, 128), spp, mix);
    assert_agrees(&scene.display().to_string(), &r);
}

fn check_bundled(name: &str, spp: u32, mix: Mix) {
    let dir = repo_root().join("scenes").join(name);
    check(&dir.join("scene.xml"), &dir.join("reference"), spp, mix);
}

fn check_shared(name: &str, spp: u32, mix: Mix) {
    let shared = shared_dir();
    check(
        &shared.join(format!("scenes/{name}/scene.xml")),
        &shared.join(format!("references/{name}")),
        spp,
        mix,
    );
}

#[test]
fn cornell_box_mis_matches_mitsuba() {
    check_bundled("cornell-box", 128, MIX);
}

#[test]
fn cornell_box_light_tracing_matches_mitsuba() {
    check_bundled("cornell-box", 64, LIGHT_TRACING);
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
    let config = config_with(&desc, MIX);
    let scene = Scene::build(desc);
    let (passes, _) = mis_passes(&scene, &config, (SIZE, SIZE), 256);
    let r = block_test_passes(&passes, &path, &path_var, 8).unwrap();
    println!("spot-reflector, mis against path: {r:?}");
    assert_agrees("spot-reflector, mis against path", &r);
}

#[test]
#[cfg_attr(no_shared, ignore = "needs ../shared/scenes beside the repository")]
fn veach_bidir_mis_matches_mitsuba() {
    check_shared("veach-bidir", 64, MIX);
}

#[test]
#[cfg_attr(no_shared, ignore = "needs ../shared/scenes beside the repository")]
fn veach_bidir_light_tracing_matches_mitsuba() {
    check_shared("veach-bidir", 64, LIGHT_TRACING);
}

#[test]
#[cfg_attr(no_shared, ignore = "needs ../shared/scenes beside the repository")]
fn staircase2_mis_matches_mitsuba() {
    check_shared("staircase2", 64, MIX);
}

/// `mis` with an orthographic camera (directions a delta): light paths are not connected to it
/// (no splats, the strategy leaves the weights), connections still are, and the image agrees
/// with Mitsuba's.
#[test]
fn orthographic_mis_without_light_tracing_matches_mitsuba() {
    let dir = repo_root().join("scenes/orthographic");
    let (w, h) = (128u32, 96u32);
    let (ws, hs) = (w.to_string(), h.to_string());
    let desc = load(&dir.join("scene.xml"), &[("resx", &ws), ("resy", &hs)]);
    let config = config_with(&desc, MIX);
    let scene = Scene::build(desc);
    let (passes, stats) = mis_passes(&scene, &config, (w, h), 64);
    assert_eq!(
        stats.splats, 0,
        "light tracing reached the orthographic camera"
    );
    assert!(stats.connections > 0, "no connection");
    let reference = read_exr(&dir.join("reference/ref-128x96.exr")).unwrap();
    let ref_var = read_exr(&dir.join("reference/ref-128x96.var.exr")).unwrap();
    let r = block_test_passes(&passes, &reference, &ref_var, 8).unwrap();
    println!("orthographic, mis: {r:?}");
    assert_agrees("orthographic, mis", &r);
}

/// `mis` (connections and light paths; the thin lens takes no splats) against `path` on
/// cornell-box seen through a thin lens (aperture radius 0.15, focused on the back wall) at
/// 32², over 8×8 blocks, the path render's variance standing for the reference's.
#[test]
fn thinlens_mis_matches_path() {
    const SIZE: u32 = 32;
    let file = repo_root().join("scenes/cornell-box/scene.xml");
    let s = SIZE.to_string();
    let load_at_size = || {
        let mut desc = load(&file, &[("resx", &s), ("resy", &s)]);
        desc.film.width = SIZE;
        desc.film.height = SIZE;
        let perspective = desc.camera.perspective().unwrap().clone();
        desc.camera = render::camera::Camera::ThinLens(render::camera::ThinLensCamera {
            perspective,
            aperture_radius: 0.15,
            focus_distance: 7.8,
        });
        desc
    };
    let path = render_path(load_at_size(), 1024, 11);
    let mut path_var = render::film::Image::new(SIZE, SIZE);
    path_var.pixels = path.variance.clone();
    let desc = load_at_size();
    let config = config_with(&desc, MIX);
    let scene = Scene::build(desc);
    let (passes, stats) = mis_passes(&scene, &config, (SIZE, SIZE), 256);
    assert_eq!(stats.splats, 0, "light tracing reached the thin lens");
    assert!(stats.connections > 0, "no connection");
    let r = block_test_passes(&passes, &path, &path_var, 8).unwrap();
    println!("cornell-box through a thin lens, mis against path: {r:?}");
    assert!(
        r.max_abs_z < r.z_critical,
        "block {:?} differs: |z| = {:.2} > {:.2}",
        r.worst,
        r.max_abs_z,
        r.z_critical
    );
    assert!(
        r.mean_rel_diff.abs() < 4.0 * r.mean_rel_std_error,
        "image means differ by {:.3}% (standard error {:.3}%)",
        100.0 * r.mean_rel_diff,
        100.0 * r.mean_rel_std_error
    );
}

/// Light tracing through filters with negative lobes: on cornell-box at 32² with a `mitchell`
/// and a `lanczos` filter, `mis` with light tracing beside path tracing (its splats carry the
/// signed filter weight, its MIS weights the sampling density) against `path` (signed sample
/// weights) at 1024 spp, over 2×2 blocks so that the filter's effect on neighbouring pixels is
/// seen; the path render's variance stands for the reference's.
#[test]
fn signed_filters_light_tracing_matches_path() {
    const SIZE: u32 = 32;
    let file = repo_root().join("scenes/cornell-box/scene.xml");
    let s = SIZE.to_string();
    for filter in [
        render::film::ReconstructionFilter::Mitchell {
            b: 1.0 / 3.0,
            c: 1.0 / 3.0,
        },
        render::film::ReconstructionFilter::Lanczos { lobes: 3 },
    ] {
        let load_at_size = || {
            let mut desc = load(&file, &[("resx", &s), ("resy", &s)]);
            desc.film.width = SIZE;
            desc.film.height = SIZE;
            desc.film.filter = filter;
            desc
        };
        let path = render_path(load_at_size(), 1024, 11);
        let mut path_var = render::film::Image::new(SIZE, SIZE);
        path_var.pixels = path.variance.clone();
        let desc = load_at_size();
        let config = config_with(&desc, LIGHT_TRACING);
        let scene = Scene::build(desc);
        let (passes, stats) = mis_passes(&scene, &config, (SIZE, SIZE), 256);
        assert!(stats.splats > 0);
        let r = block_test_passes(&passes, &path, &path_var, 2).unwrap();
        println!("cornell-box {filter:?}, light tracing against path: {r:?}");
        assert!(
            r.max_abs_z < r.z_critical,
            "{filter:?}: block {:?} differs: |z| = {:.2} > {:.2}",
            r.worst,
            r.max_abs_z,
            r.z_critical
        );
        // The image mean has a 1–2% standard error at this size: 4 of them.
        assert!(
            r.mean_rel_diff.abs() < 4.0 * r.mean_rel_std_error,
            "{filter:?}: image means differ by {:.3}% (standard error {:.3}%)",
            100.0 * r.mean_rel_diff,
            100.0 * r.mean_rel_std_error
        );
    }
}
