//! Shared helpers of the end-to-end tests: locating scenes, rendering them in-process, and the
//! block z-test against a reference mean and variance image.
#![allow(dead_code)]

use render::film::Image;
use render::integrator::{self, PathTracer, RenderSettings};
use render::scene::Scene;
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

/// The repository root.
pub fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .unwrap()
}

/// `../shared` beside the repository (see `testkit::shared_dir`); tests that read it are
/// ignored, with the reason, when it is absent.
pub fn shared_dir() -> PathBuf {
    testkit::shared_dir!().to_path_buf()
}

/// Loads a scene with `-D` style defines.
pub fn load(path: &Path, defines: &[(&str, &str)]) -> render::scene::SceneDescription {
    let options = scene::LoadOptions {
        defines: defines
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect(),
    };
    scene::load_file(path, &options).unwrap_or_else(|e| panic!("{e}"))
}

/// Renders a loaded scene with the path tracer (max_depth and rr_depth from the scene).
pub fn render_path(desc: render::scene::SceneDescription, spp: u32, seed: u64) -> Image {
    let tracer = PathTracer {
        max_depth: desc.integrator.max_depth,
        rr_depth: desc.integrator.rr_depth,
        hide_emitters: desc.integrator.hide_emitters,
    };
    let (width, height) = (desc.film.width, desc.film.height);
    let scene = Scene::build(desc);
    let settings = RenderSettings {
        width,
        height,
        spp,
        seed,
        spp_per_pass: spp,
    };
    integrator::render(
        &scene,
        &tracer,
        &settings,
        &|_, _| {},
        &AtomicBool::new(false),
    )
    .image
}

#[allow(unused_imports)] // not every test binary uses both
pub use metrics::block_test::{BlockReport, block_test};

/// A pass-driver callback that appends each pass's own image to `out`: the difference of the
/// running sums before and after it (each pass is one unit of the sums).
pub fn pass_images(
    (w, h): (u32, u32),
    out: &mut Vec<Image>,
) -> impl FnMut(u32, &render::integrator::driver::PixelSums) + '_ {
    let mut before = render::integrator::driver::PixelSums::new(w, h);
    move |_, sums| {
        let mut image = Image::new(w, h);
        for (p, (now, was)) in sums.sum().iter().zip(before.sum()).enumerate() {
            image.pixels[p] = render::math::Rgb::new(
                (now[0] - was[0]) as f32,
                (now[1] - was[1]) as f32,
                (now[2] - was[2]) as f32,
            );
        }
        out.push(image);
        before = sums.clone();
    }
}
