//! Integrators and the render driver that runs them over the film.
//!
//! An integrator estimates the radiance arriving along one camera ray. The driver owns
//! everything else: pixel and filter sampling, parallelism, progress, cancellation and the
//! per-pixel mean and variance. Each sample uses its own generator seeded from
//! (seed, pixel, sample index), and per-pixel sums run in sample order, so an image depends only
//! on (scene, settings, seed) — not on the thread count (and on how the samples are split into
//! passes only through floating-point rounding).

pub mod direct;
pub mod driver;
pub mod params;
pub mod path;

pub use path::PathTracer;

use crate::camera::CameraRays;
use crate::film::Image;
use crate::math::{Ray, Rgb};
use crate::sampling::Pcg32;
use crate::sampling::rng::mix64;
use crate::sampling::sobol::sobol_2d;
use crate::scene::Scene;
use rayon::prelude::*;
use std::sync::atomic::AtomicBool;

/// Counters a render reports (summed over threads; integers, so deterministic).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RayCounters {
    /// Closest-hit queries.
    pub closest: u64,
    /// Occlusion (shadow) queries.
    pub shadow: u64,
    /// Samples whose radiance was NaN or infinite and was dropped.
    pub dropped_nonfinite: u64,
    /// Connections of camera vertices to cached light vertices (`mis`); their shadow rays are
    /// counted in `shadow` too.
    pub connections: u64,
    /// Directions drawn in the cone integrals of `mis`'s merges (no rays: their visibility is
    /// the connection's shadow ray).
    pub cone_samples: u64,
}

impl RayCounters {
    pub fn add(&mut self, o: &RayCounters) {
        self.closest += o.closest;
        self.shadow += o.shadow;
        self.dropped_nonfinite += o.dropped_nonfinite;
        self.connections += o.connections;
        self.cone_samples += o.cone_samples;
    }
    pub fn rays(&self) -> u64 {
        self.closest + self.shadow
    }
}

/// Radiance along camera rays.
pub trait Integrator: Sync {
    /// Estimates the radiance arriving at the camera along `ray` (valid for t in (0, t_max)).
    fn radiance(
        &self,
        scene: &Scene,
        ray: &Ray,
        t_max: f32,
        rng: &mut Pcg32,
        counters: &mut RayCounters,
    ) -> Rgb;

    /// The estimate for camera sample `sample.index` of the `sample.spp` that its pixel gets in
    /// this render. Integrators that spend their work unevenly over a pixel's samples (the
    /// many-light gather at a stratified subset of them) override it; by default every sample is
    /// alike.
    fn sample_radiance(
        &self,
        scene: &Scene,
        ray: &Ray,
        t_max: f32,
        _sample: PixelSample,
        rng: &mut Pcg32,
        counters: &mut RayCounters,
    ) -> Rgb {
        self.radiance(scene, ray, t_max, rng, counters)
    }
}

/// Which of a pixel's camera samples an estimate is for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PixelSample {
    /// Index of the sample in the pixel's sequence.
    pub index: u32,
    /// Samples the pixel gets in this render (or pass).
    pub spp: u32,
    /// The pixel (x, y), and the film position the filter drew for this sample (pixels).
    pub pixel: (u32, u32),
    pub film_px: glam::Vec2,
}

/// Film-level settings of one render.
#[derive(Clone, Debug)]
pub struct RenderSettings {
    pub width: u32,
    pub height: u32,
    pub spp: u32,
    pub seed: u64,
    /// Samples per pixel per pass: the granularity of progress reports and cancellation.
    pub spp_per_pass: u32,
}

/// The result of a render.
#[derive(Clone, Debug)]
pub struct RenderOutput {
    /// Mean per pixel, and variance of the mean.
    pub image: Image,
    pub counters: RayCounters,
    /// Samples per pixel actually rendered (fewer than requested when cancelled).
    pub spp_done: u32,
}

/// The film sample (unit square, before the filter) and the generator of sample `sample` of
/// pixel `pixel` (row-major index): the film positions of one pixel follow one scrambled
/// (0,2)-sequence, and each sample has its own generator.
pub fn pixel_sample(seed: u64, pixel: usize, sample: u32) -> (glam::Vec2, Pcg32) {
    let hash = mix64(seed ^ mix64(pixel as u64 ^ 0x5eed_f11e));
    let scramble = [hash as u32, (hash >> 32) as u32];
    let rng = Pcg32::for_item(seed, pixel as u64, sample as u64);
    (sobol_2d(sample, scramble), rng)
}

/// One camera sample: its ray (valid for t in (0, t_max)), its generator, its film position,
/// and the filter's weight of it (1 for a non-negative filter; the signed factor of
/// [`crate::film::ReconstructionFilter::sample_film`] otherwise), which multiplies the radiance.
pub struct CameraSample {
    pub ray: Ray,
    pub t_max: f32,
    pub rng: Pcg32,
    pub film_px: glam::Vec2,
    pub weight: f32,
}

/// Camera sample `sample` of pixel (x, y) of a w × h film. Every estimator that needs "the ray
/// of this pixel's sample k" (the render, matrix row-column sampling's rows) takes it from here,
/// so they agree sample for sample. A thin lens takes its aperture point from the sample's
/// generator (the first two numbers), other cameras take none.
pub fn camera_sample(
    scene: &Scene,
    camera: &CameraRays,
    (x, y, w, h): (u32, u32, u32, u32),
    seed: u64,
    sample: u32,
) -> CameraSample {
    let (u_film, mut rng) = pixel_sample(seed, (y * w + x) as usize, sample);
    let (film_px, weight) = scene.film.filter.sample_film(x, y, w, h, u_film);
    let u_lens = if camera.needs_lens_sample() {
        glam::Vec2::new(rng.next_f32(), rng.next_f32())
    } else {
        glam::Vec2::ZERO
    };
    let (ray, t_max) = camera.ray(film_px, u_lens);
    CameraSample {
        ray,
        t_max,
        rng,
        film_px,
        weight,
    }
}

/// The mean radiance of the listed pixels exactly as [`render`] computes them for the same
/// settings (same samples, same generators), without rendering the rest of the film: for
/// measuring an expensive reference on a subset of pixels.
pub fn render_pixels(
    scene: &Scene,
    integrator: &dyn Integrator,
    settings: &RenderSettings,
    pixels: &[(u32, u32)],
) -> (Vec<Rgb>, RayCounters) {
    let camera = scene.camera.prepare(settings.width, settings.height);
    let dims = (settings.width, settings.height);
    let source = driver::SamplePasses {
        scene,
        integrator,
        seed: settings.seed,
        pass_spp: settings.spp,
        spp: settings.spp,
        spp_limit: None,
    };
    let results: Vec<(Rgb, RayCounters)> = pixels
        .par_iter()
        .map(|&(x, y)| {
            let mut local = RayCounters::default();
            let (s, _) =
                source.pixel_sums(&camera, (x, y, dims.0, dims.1), 0..settings.spp, &mut local);
            let n = settings.spp.max(1) as f64;
            let mean = Rgb::new((s[0] / n) as f32, (s[1] / n) as f32, (s[2] / n) as f32);
            (mean, local)
        })
        .collect();
    let mut counters = RayCounters::default();
    let mut out = Vec::with_capacity(results.len());
    for (m, c) in results {
        counters.add(&c);
        out.push(m);
    }
    (out, counters)
}

/// Renders `scene` with `integrator` ([`driver::render_samples`]). `progress(done, total)` is
/// called with sample counts as tiles finish; setting `cancel` stops the pass under way, and the
/// output holds the completed passes.
pub fn render(
    scene: &Scene,
    integrator: &dyn Integrator,
    settings: &RenderSettings,
    progress: &(dyn Fn(u64, u64) + Sync),
    cancel: &AtomicBool,
) -> RenderOutput {
    let out = driver::render_samples(scene, integrator, settings, progress, cancel);
    RenderOutput {
        image: out.image,
        counters: out.counters,
        spp_done: out.spp_done,
    }
}
