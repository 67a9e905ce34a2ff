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

/// The block test of bundled scene `name` rendered after `edit` changed its description (the
/// negative controls' sabotage).
fn compare_edited(
    name: &str,
    (w, h): (u32, u32),
    spp: u32,
    block: u32,
    edit: impl FnOnce(&mut render::scene::SceneDescription),
) -> BlockReport {
    let dir = repo_root().join("scenes").join(name);
    let (ws, hs) = (w.to_string(), h.to_string());
    let mut desc = load(&dir.join("scene.xml"), &[("resx", &ws), ("resy", &hs)]);
    edit(&mut desc);
    let ours = render_path(desc, spp, 7);
    let reference = read_exr(&dir.join(format!("reference/ref-{w}x{h}.exr"))).unwrap();
    let ref_var = read_exr(&dir.join(format!("reference/ref-{w}x{h}.var.exr"))).unwrap();
    let r = block_test(&ours, &reference, &ref_var, block).unwrap();
    println!("{name} (edited, {block}² blocks): {r:?}");
    r
}

fn check(scene: &Path, reference_dir: &Path, w: u32, h: u32, spp: u32) -> BlockReport {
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
    r
}

/// `check` for a scene bundled in scenes/ with its reference in `reference/`.
fn check_bundled(name: &str, w: u32, h: u32, spp: u32) -> BlockReport {
    let dir = repo_root().join("scenes").join(name);
    check(&dir.join("scene.xml"), &dir.join("reference"), w, h, spp)
}

/// `check` for a scene of ../shared with its reference there (tests calling it are ignored
/// when ../shared is absent).
fn check_shared(name: &str, w: u32, h: u32, spp: u32) -> BlockReport {
    let shared = shared_dir();
    check(
        &shared.join(format!("scenes/{name}/scene.xml")),
        &shared.join(format!("references/{name}")),
        w,
        h,
        spp,
    )
}

/// The image means agree within 4 standard errors of their difference (both images' noise): a
/// tighter check than `check`'s 1 % for scenes whose mean is known to within 0.1 %. Four, not
/// two or three, because the standard error sums per-pixel variances and ignores the positive
/// correlation the reconstruction filter puts between neighbouring pixels, so it understates
/// the noise of the mean.
fn assert_mean_within_4_sigma(name: &str, r: &BlockReport) {
    assert!(
        r.mean_rel_diff.abs() < 4.0 * r.mean_rel_std_error,
        "{name}: image means differ by {:.3}% = {:.1} standard errors ({:.3}%)",
        100.0 * r.mean_rel_diff,
        r.mean_rel_diff / r.mean_rel_std_error,
        100.0 * r.mean_rel_std_error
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
    // The 0.5 original: environment map through windows, textures, mask, roughplastic. Its mean
    // was +0.53 % (8.8σ) off while roughplastic's transmittance table was 1 − R.
    let r = check_shared("living-room", 160, 90, 256);
    assert_mean_within_4_sigma("living-room", &r);
}

/// `roughplastic` (GGX α 0.2; Beckmann nonlinear with a checkerboard; GGX α 0.45 with other
/// indices and a specular_reflectance) and a smooth `plastic` control on spheres under a white
/// `constant` sky: the diffuse lobe's weighting by Mitsuba 3's tabulated rough transmittance.
#[test]
fn roughplastic_matches_mitsuba() {
    let r = check_bundled("roughplastic", 96, 64, 1024);
    assert_mean_within_4_sigma("roughplastic", &r);
}

/// Cylinders (tessellated, with the analytic normals) placed by p0/p1/radius and by to_world,
/// two-sided inside, textured by their uvs, and one as an area light.
#[test]
fn cylinder_matches_mitsuba() {
    check_bundled("cylinder", 96, 96, 512);
}

/// One shapegroup instanced three times (rotations, uniform scales) and a second stretched
/// unevenly (cube and cylinder transformed whole, as Mitsuba's instances are).
#[test]
fn instancing_matches_mitsuba() {
    check_bundled("instancing", 96, 72, 512);
}

/// `null` surfaces: crossed unchanged by every path, blocking shadow rays, each crossing a
/// bounce.
#[test]
fn null_bsdf_matches_mitsuba() {
    check_bundled("null", 96, 72, 1024);
}

/// Mitsuba 3's `principled` (six configurations on spheres, one with textured metallic and base
/// colour) and `principledthin` (two sheets lit from behind) on a diffuse floor.
#[test]
fn principled_matches_mitsuba() {
    check_bundled("principled", 128, 96, 256);
}

/// Depth of field: a `thinlens` camera (aperture radius 0.25, focus distance 6) over spheres at
/// three depths on a checkerboard, with a `mitchell` filter (negative lobes, signed sample
/// weights).
#[test]
fn thinlens_matches_mitsuba() {
    check_bundled("thinlens", 128, 96, 256);
}

/// The same scene through the pinhole (the lens ignored) must fail: the blur is what is tested.
#[test]
fn thinlens_without_its_aperture_is_rejected() {
    let r = compare_edited("thinlens", (128, 96), 64, 8, |desc| {
        let pinhole = desc.camera.perspective().unwrap().clone();
        desc.camera = pinhole.into();
    });
    assert!(
        r.max_abs_z > r.z_critical,
        "the pinhole passed for the thin lens: {r:?}"
    );
}

/// An `orthographic` camera whose to_world scale sets the view, with a `lanczos` filter.
#[test]
fn orthographic_matches_mitsuba() {
    check_bundled("orthographic", 128, 96, 256);
}

/// Filters move light between neighbouring pixels but keep an 8×8 block's mean, so the filter
/// is tested over 2×2 blocks: the Lanczos filter agrees with Mitsuba's there, and the default
/// Gaussian in its place must fail (its blur of the checkerboard's edges).
#[test]
fn orthographic_filter_agrees_over_small_blocks_and_a_gaussian_is_rejected() {
    let ours = compare_edited("orthographic", (128, 96), 256, 2, |_| {});
    assert!(
        ours.max_abs_z < ours.z_critical,
        "the Lanczos filter differs over 2×2 blocks: {ours:?}"
    );
    let r = compare_edited("orthographic", (128, 96), 256, 2, |desc| {
        desc.film.filter = render::film::ReconstructionFilter::default();
    });
    assert!(
        r.max_abs_z > r.z_critical,
        "a Gaussian filter passed for the Lanczos one: {r:?}"
    );
}

/// Mitsuba 3's `sunsky` (Hošek–Wilkie sky, sun disc at 35°, turbidity 4, coloured albedo) over
/// diffuse, rough-plastic and rough-gold objects, with the sky in view.
#[test]
fn sunsky_matches_mitsuba() {
    check_bundled("sunsky", 96, 72, 512);
}

/// The same scene read wrongly: turbidity left at Mitsuba's default 3 instead of the scene's
/// 4, and the sun dropped (sky only); the block test must reject both.
#[test]
fn sunsky_wrong_turbidity_or_no_sun_is_rejected() {
    let dir = repo_root().join("scenes/sunsky");
    for defines in [[("turbidity", "3")], [("sun_scale", "0")]] {
        let (r, ..) = render_and_compare(
            &dir.join("scene.xml"),
            &dir.join("reference"),
            96,
            72,
            128,
            &defines,
        );
        assert!(r.max_abs_z > r.z_critical, "{defines:?} passed: {r:?}");
    }
}
