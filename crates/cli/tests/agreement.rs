//! Agreement of the path tracer with Mitsuba 3: each scene is rendered at its reference's size
//! with a fixed seed, and compared over 8×8-pixel blocks with a z-test derived from the measured
//! variance of both images (significance 0.01, Šidák-corrected over all blocks and channels; see
//! `common::block_test`); the image means must also agree within 1%. Negative controls show the
//! test rejects a render that is wrong by one bounce or 3% in brightness.

mod common;

use common::*;
use render::film::Image;
use render::image_io::read_exr;
use std::path::Path;

fn render_and_compare(
    scene: &Path,
    reference_dir: &Path,
    w: u32,
    h: u32,
    spp: u32,
    defines: &[(&str, &str)],
) -> (BlockReport, Image, Image, Image) {
    let (ws, hs) = (w.to_string(), h.to_string());
    let mut all = vec![("resx", ws.as_str()), ("resy", hs.as_str())];
    all.extend_from_slice(defines);
    let mut desc = load(scene, &all);
    // As `--width/--height` do: the 0.5 originals have no `$resx`/`$resy` parameters.
    desc.film.width = w;
    desc.film.height = h;
    let ours = render_path(desc, spp, 7);
    let reference = read_exr(&reference_dir.join(format!("ref-{w}x{h}.exr"))).unwrap();
    let ref_var = read_exr(&reference_dir.join(format!("ref-{w}x{h}.var.exr"))).unwrap();
    let r = block_test(&ours, &reference, &ref_var, 8).unwrap();
    println!("{}: {r:?}", scene.display());
    (r, ours, reference, ref_var)
}

fn check(scene: &Path, reference_dir: &Path, w: u32, h: u32, spp: u32) {
    let (r, ..) = render_and_compare(scene, reference_dir, w, h, spp, &[]);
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

/// `check` for a scene bundled in scenes/ with its reference in `reference/`.
fn check_bundled(name: &str, w: u32, h: u32, spp: u32) {
    let dir = repo_root().join("scenes").join(name);
    check(&dir.join("scene.xml"), &dir.join("reference"), w, h, spp);
}

/// `check` for a scene of ../shared with its reference there (tests calling it are ignored
/// when ../shared is absent).
fn check_shared(name: &str, w: u32, h: u32, spp: u32) {
    let shared = shared_dir();
    check(
        &shared.join(format!("scenes/{name}/scene.xml")),
        &shared.join(format!("references/{name}")),
        w,
        h,
        spp,
    );
}

#[test]
fn cornell_box_matches_mitsuba() {
    check_bundled("cornell-box", 128, 128, 256);
}

#[test]
fn cornell_box_three_percent_darker_is_rejected() {
    let dir = repo_root().join("scenes/cornell-box");
    let (_, mut ours, reference, ref_var) = render_and_compare(
        &dir.join("scene.xml"),
        &dir.join("reference"),
        128,
        128,
        64,
        &[],
    );
    for p in ours.pixels.iter_mut() {
        *p *= 0.97;
    }
    let r = block_test(&ours, &reference, &ref_var, 8).unwrap();
    assert!(
        r.max_abs_z > r.z_critical,
        "a 3% darker image passed: {r:?}"
    );
}

#[test]
fn veach_mis_matches_mitsuba() {
    check_bundled("veach-mis", 128, 72, 256);
}

#[test]
fn veach_mis_missing_a_bounce_is_rejected() {
    let dir = repo_root().join("scenes/veach-mis");
    let (r, ..) = render_and_compare(
        &dir.join("scene.xml"),
        &dir.join("reference"),
        128,
        72,
        64,
        &[("max_depth", "2")],
    );
    assert!(
        r.max_abs_z > r.z_critical,
        "max_depth 2 instead of 3 passed: {r:?}"
    );
}

#[test]
#[cfg_attr(no_shared, ignore = "needs ../shared/scenes beside the repository")]
fn veach_bidir_matches_mitsuba() {
    check_shared("veach-bidir", 128, 128, 512);
}

#[test]
#[cfg_attr(no_shared, ignore = "needs ../shared/scenes beside the repository")]
fn staircase2_matches_mitsuba() {
    // The Mitsuba 0.5 original (the reference was rendered from its converted copy).
    check_shared("staircase2", 128, 128, 256);
}

/// 1024 spp: the plate's corners and the walls' edges lie against a uniform sky, where a pixel
/// whose filter footprint barely touches the geometry sees it in too few of 256 samples for the
/// per-pixel variance estimate to describe the error.
#[test]
fn brushed_metal_matches_mitsuba() {
    check_bundled("brushed-metal", 128, 128, 1024);
}

#[test]
fn spot_reflector_matches_mitsuba() {
    check_bundled("spot-reflector", 128, 128, 256);
}

/// Textured radiance on an area light (a linear EXR) and textured GGX roughness on a rough
/// conductor and a rough dielectric (checkerboards, whose scalar lookup follows Mitsuba's parity).
#[test]
fn textured_light_matches_mitsuba() {
    check_bundled("textured-light", 96, 96, 512);
}

/// `bumpmap` (bilinear height-map gradient on a rough conductor) and `normalmap` (tangent-space
/// tiles on a diffuse panel, inside `twosided`) under a grazing area light, where the
/// bump-terminator shadowing term and the side rules of Mitsuba's adapters show.
#[test]
fn bumpmap_matches_mitsuba() {
    check_bundled("bumpmap", 128, 64, 256);
}

/// The bump map switched off (`scale` 0: the flat rough conductor) must be rejected.
#[test]
fn bumpmap_flat_is_rejected() {
    let dir = repo_root().join("scenes/bumpmap");
    let (r, ..) = render_and_compare(
        &dir.join("scene.xml"),
        &dir.join("reference"),
        128,
        64,
        256,
        &[("bump_scale", "0")],
    );
    assert!(r.max_abs_z > r.z_critical, "a flat panel passed: {r:?}");
}

#[test]
#[cfg_attr(no_shared, ignore = "needs ../shared/scenes beside the repository")]
fn living_room_matches_mitsuba() {
    // The 0.5 original: environment map through windows, textures, mask, roughplastic.
    check_shared("living-room", 160, 90, 256);
}
