//! Integrators and the render driver that runs them over the film.
//!
//! An integrator estimates the radiance arriving along one camera ray. The driver owns
//! everything else: pixel and filter sampling, parallelism, progress, cancellation and the
//! per-pixel mean and variance. Each sample uses its own generator seeded from
//! (seed, pixel, sample index), and per-pixel sums run in sample order, so an image depends only
//! on (scene, settings, seed) — not on the thread count or on how the work is split into passes.

pub mod direct;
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
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

/// Counters a render reports (summed over threads; integers, so deterministic).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RayCounters {
    /// Closest-hit queries.
    pub closest: u64,
    /// Occlusion (shadow) queries.
    pub shadow: u64,
    /// Samples whose radiance was NaN or infinite and was dropped.
    pub dropped_nonfinite: u64,
}

impl RayCounters {
    pub fn add(&mut self, o: &RayCounters) {
        self.closest += o.closest;
        self.shadow += o.shadow;
        self.dropped_nonfinite += o.dropped_nonfinite;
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

    /// The estimate for camera sample `sample` of the `spp` that its pixel gets in this render.
    /// Integrators that spend their work unevenly over a pixel's samples (the many-light gather
    /// at a stratified subset of them) override it; by default every sample is alike.
    #[allow(clippy::too_many_arguments)]
    fn sample_radiance(
        &self,
        scene: &Scene,
        ray: &Ray,
        t_max: f32,
        _sample: u32,
        _spp: u32,
        rng: &mut Pcg32,
        counters: &mut RayCounters,
    ) -> Rgb {
        self.radiance(scene, ray, t_max, rng, counters)
    }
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

const TILE: u32 = 16;

/// The film sample (unit square, before the filter) and the generator of sample `sample` of
/// pixel `pixel` (row-major index): the film positions of one pixel follow one scrambled
/// (0,2)-sequence, and each sample has its own generator.
pub fn pixel_sample(seed: u64, pixel: usize, sample: u32) -> (glam::Vec2, Pcg32) {
    let hash = mix64(seed ^ mix64(pixel as u64 ^ 0x5eed_f11e));
    let scramble = [hash as u32, (hash >> 32) as u32];
    let rng = Pcg32::for_item(seed, pixel as u64, sample as u64);
    (sobol_2d(sample, scramble), rng)
}

/// Per-pixel sums of one tile for one pass: (pixel index, Σ L, Σ L²).
type TileSums = Vec<(usize, [f64; 3], [f64; 3])>;

/// Sums of the radiance and of its square over samples `samples` (of the `spp` the render
/// gives each pixel) of pixel (x, y) of a w × h film; a non-finite sample is dropped and counted.
#[allow(clippy::too_many_arguments)]
fn pixel_sums(
    scene: &Scene,
    integrator: &dyn Integrator,
    camera: &CameraRays,
    (x, y, w, h): (u32, u32, u32, u32),
    seed: u64,
    samples: std::ops::Range<u32>,
    spp: u32,
    counters: &mut RayCounters,
) -> ([f64; 3], [f64; 3]) {
    let pixel = (y * w + x) as usize;
    let mut s = [0.0f64; 3];
    let mut s2 = [0.0f64; 3];
    for sample in samples {
        let (u_film, mut rng) = pixel_sample(seed, pixel, sample);
        let film = scene.film.filter.sample_film_position(x, y, w, h, u_film);
        let (ray, t_max) = camera.ray(film);
        let l = integrator.sample_radiance(scene, &ray, t_max, sample, spp, &mut rng, counters);
        if !l.is_finite() {
            counters.dropped_nonfinite += 1;
            continue;
        }
        for c in 0..3 {
            let v = l[c] as f64;
            s[c] += v;
            s2[c] += v * v;
        }
    }
    (s, s2)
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
    let results: Vec<(Rgb, RayCounters)> = pixels
        .par_iter()
        .map(|&(x, y)| {
            let mut local = RayCounters::default();
            let (s, _) = pixel_sums(
                scene,
                integrator,
                &camera,
                (x, y, dims.0, dims.1),
                settings.seed,
                0..settings.spp,
                settings.spp,
                &mut local,
            );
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

/// Renders `scene` with `integrator`. `progress(done, total)` is called with sample counts as
/// tiles finish; setting `cancel` stops after the pass under way, and the output holds the
/// completed passes.
pub fn render(
    scene: &Scene,
    integrator: &dyn Integrator,
    settings: &RenderSettings,
    progress: &(dyn Fn(u64, u64) + Sync),
    cancel: &AtomicBool,
) -> RenderOutput {
    render_with_passes(
        scene,
        integrator,
        settings,
        progress,
        cancel,
        &mut |_, _| {},
    )
}

/// The image of the samples completed so far: built only when asked for (a checkpoint).
pub type PartialImage<'a> = &'a dyn Fn() -> Image;

/// [`render`], calling `on_pass(spp_done, image)` after every pass of
/// `settings.spp_per_pass` samples per pixel, with the image of the samples done so far built
/// on demand (for checkpoints).
pub fn render_with_passes(
    scene: &Scene,
    integrator: &dyn Integrator,
    settings: &RenderSettings,
    progress: &(dyn Fn(u64, u64) + Sync),
    cancel: &AtomicBool,
    on_pass: &mut dyn FnMut(u32, PartialImage),
) -> RenderOutput {
    let (w, h) = (settings.width, settings.height);
    let camera = scene.camera.prepare(w, h);
    let n_pixels = (w * h) as usize;
    let mut sum = vec![[0.0f64; 3]; n_pixels];
    let mut sum_sq = vec![[0.0f64; 3]; n_pixels];
    let tiles_x = w.div_ceil(TILE);
    let tiles_y = h.div_ceil(TILE);
    let tiles: Vec<(u32, u32)> = (0..tiles_y)
        .flat_map(|ty| (0..tiles_x).map(move |tx| (tx, ty)))
        .collect();
    let total = n_pixels as u64 * settings.spp as u64;
    let done = AtomicU64::new(0);
    let mut counters = RayCounters::default();
    let per_pass = settings.spp_per_pass.max(1);
    let mut spp_done = 0u32;

    while spp_done < settings.spp {
        if cancel.load(Ordering::Relaxed) {
            break;
        }
        let s0 = spp_done;
        let s1 = (spp_done + per_pass).min(settings.spp);
        // Each tile returns its pixels' sums for samples [s0, s1).
        let results: Vec<(TileSums, RayCounters)> = tiles
            .par_iter()
            .map(|&(tx, ty)| {
                let mut local = RayCounters::default();
                let mut out = Vec::with_capacity((TILE * TILE) as usize);
                for y in ty * TILE..((ty + 1) * TILE).min(h) {
                    for x in tx * TILE..((tx + 1) * TILE).min(w) {
                        let pixel = (y * w + x) as usize;
                        let (s, s2) = pixel_sums(
                            scene,
                            integrator,
                            &camera,
                            (x, y, w, h),
                            settings.seed,
                            s0..s1,
                            settings.spp,
                            &mut local,
                        );
                        out.push((pixel, s, s2));
                    }
                }
                let n = done.fetch_add(out.len() as u64 * (s1 - s0) as u64, Ordering::Relaxed);
                progress(n + out.len() as u64 * (s1 - s0) as u64, total);
                (out, local)
            })
            .collect();
        // Merge in tile order (fixed), so floating-point sums do not depend on scheduling.
        for (pixels, c) in results {
            counters.add(&c);
            for (p, s, s2) in pixels {
                for k in 0..3 {
                    sum[p][k] += s[k];
                    sum_sq[p][k] += s2[k];
                }
            }
        }
        spp_done = s1;
        on_pass(spp_done, &|| mean_image(w, h, &sum, &sum_sq, spp_done));
    }

    RenderOutput {
        image: mean_image(w, h, &sum, &sum_sq, spp_done),
        counters,
        spp_done,
    }
}

/// Per-pixel mean and variance of the mean from per-pixel sums of `n` samples and of their
/// squares (all zero when `n` = 0).
pub fn mean_image(w: u32, h: u32, sum: &[[f64; 3]], sum_sq: &[[f64; 3]], n: u32) -> Image {
    let n_pixels = (w * h) as usize;
    let mut image = Image::new(w, h);
    image.variance = vec![Rgb::ZERO; n_pixels];
    if n > 0 {
        let n = n as f64;
        for p in 0..n_pixels {
            let mean = [sum[p][0] / n, sum[p][1] / n, sum[p][2] / n];
            image.pixels[p] = Rgb::new(mean[0] as f32, mean[1] as f32, mean[2] as f32);
            if n > 1.0 {
                let var = |k: usize| {
                    (((sum_sq[p][k] / n) - mean[k] * mean[k]).max(0.0) / (n - 1.0)) as f32
                };
                image.variance[p] = Rgb::new(var(0), var(1), var(2));
            }
        }
    }
    image
}
