//! The one pass driver every integrator renders through: passes, progress, cancellation, a time
//! budget, and the image after every pass (for checkpoints and error-against-time curves).
//!
//! A render is a sequence of passes. What a pass is belongs to its [`PassSource`]: for the path
//! tracer, a batch of the samples of one sample sequence ([`SamplePasses`]), so the image does not
//! depend on how the samples are split into passes; for the many-light integrators, a fresh set
//! of virtual lights gathered at every pixel (`virtual_lights::passes`). The driver only decides
//! whether to start the next pass and keeps the per-pixel sums ([`PixelSums`]) that the passes
//! add to.
//!
//! Stopping: `cancel` (Ctrl-C) and the time budget end the pass under way at the next tile; that
//! pass is dropped and the image holds the completed ones. With a budget, a pass is started only
//! if, at the mean pass time so far, it ends within the budget; the first pass always runs whole,
//! so a budget shorter than one pass is overrun (and the output says how long it took).

use super::{Integrator, PixelSample, RayCounters, RenderSettings, camera_sample};
use crate::film::Image;
use crate::math::Rgb;
use crate::scene::Scene;
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::Instant;

/// Per-pixel sums of the units an image averages (camera samples, or whole passes), and of
/// their squares: the mean is the image, the spread the variance of that mean.
#[derive(Clone, Debug)]
pub struct PixelSums {
    pub width: u32,
    pub height: u32,
    sum: Vec<[f64; 3]>,
    sum_sq: Vec<[f64; 3]>,
    /// Units per pixel added so far.
    pub count: u64,
}

impl PixelSums {
    pub fn new(width: u32, height: u32) -> Self {
        let n = (width * height) as usize;
        Self {
            width,
            height,
            sum: vec![[0.0; 3]; n],
            sum_sq: vec![[0.0; 3]; n],
            count: 0,
        }
    }

    /// Adds the sums `s` and `s2` of some units of pixel `p` (the caller counts the units).
    pub fn add(&mut self, p: usize, s: [f64; 3], s2: [f64; 3]) {
        for c in 0..3 {
            self.sum[p][c] += s[c];
            self.sum_sq[p][c] += s2[c];
        }
    }

    /// Adds every pixel of `image` as one unit.
    pub fn add_image(&mut self, image: &Image) {
        for (p, px) in image.pixels.iter().enumerate() {
            let v = [px[0] as f64, px[1] as f64, px[2] as f64];
            self.add(p, v, [v[0] * v[0], v[1] * v[1], v[2] * v[2]]);
        }
        self.count += 1;
    }

    /// Σ L of each pixel (row-major RGB).
    pub fn sum(&self) -> &[[f64; 3]] {
        &self.sum
    }

    /// Σ L² of each pixel (row-major RGB).
    pub fn sum_sq(&self) -> &[[f64; 3]] {
        &self.sum_sq
    }

    /// Per-pixel mean and variance of the mean (all zero before the first unit).
    pub fn image(&self) -> Image {
        let mut image = Image::new(self.width, self.height);
        image.variance = vec![Rgb::ZERO; self.sum.len()];
        if self.count == 0 {
            return image;
        }
        let n = self.count as f64;
        for (p, (s, s2)) in self.sum.iter().zip(&self.sum_sq).enumerate() {
            let mean = [s[0] / n, s[1] / n, s[2] / n];
            image.pixels[p] = Rgb::new(mean[0] as f32, mean[1] as f32, mean[2] as f32);
            if n > 1.0 {
                let var =
                    |k: usize| (((s2[k] / n) - mean[k] * mean[k]).max(0.0) / (n - 1.0)) as f32;
                image.variance[p] = Rgb::new(var(0), var(1), var(2));
            }
        }
        image
    }
}

/// When to stop: `cancel` is set (Ctrl-C), or the deadline has passed.
#[derive(Clone, Copy)]
pub struct Stop<'a> {
    pub cancel: &'a AtomicBool,
    pub deadline: Option<Instant>,
}

impl Stop<'_> {
    pub fn is_set(&self) -> bool {
        self.cancel.load(Ordering::Relaxed) || self.deadline.is_some_and(|d| Instant::now() >= d)
    }
}

/// The passes of one render.
pub trait PassSource {
    /// Camera samples per pixel a (full) pass adds: the unit of progress.
    fn pass_spp(&self) -> u32;

    /// Renders pass `t` (1-based) and adds it to `sums`. `progress(n)` reports the pixel
    /// samples done so far in this pass. Returns what the pass did, or `None` if `stop` was set
    /// before the pass completed, leaving `sums` as they were.
    fn render_pass(
        &mut self,
        t: u32,
        sums: &mut PixelSums,
        progress: &(dyn Fn(u64) + Sync),
        stop: Stop,
    ) -> Option<PassResult>;
}

/// What one completed pass did.
#[derive(Clone, Copy, Debug, Default)]
pub struct PassResult {
    pub counters: RayCounters,
    /// Camera samples per pixel it added.
    pub spp: u32,
}

/// How many passes, and for how long.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PassPlan {
    /// Passes to render; `None`: until the time budget is spent.
    pub passes: Option<u32>,
    /// Seconds of rendering; `None`: no limit.
    pub time: Option<f64>,
}

/// What the driver rendered.
#[derive(Clone, Debug)]
pub struct DriverOutput {
    /// Mean per pixel, and variance of the mean.
    pub image: Image,
    /// The sums the image is the mean of (for adding renders of disjoint passes).
    pub sums: PixelSums,
    pub counters: RayCounters,
    pub passes_done: u32,
    /// Samples per pixel in the image.
    pub spp_done: u32,
    pub seconds: f64,
    /// Ended by `cancel` before the plan was done.
    pub interrupted: bool,
}

/// Renders passes of `source` as `plan` says. `progress(fraction)` is called as tiles finish
/// (the larger of the samples' and the time budget's fraction done); `on_pass(t, sums)` after
/// each completed pass.
pub fn run_passes(
    source: &mut dyn PassSource,
    (width, height): (u32, u32),
    plan: PassPlan,
    cancel: &AtomicBool,
    progress: &(dyn Fn(f64) + Sync),
    on_pass: &mut dyn FnMut(u32, &PixelSums),
) -> DriverOutput {
    assert!(
        plan.passes.is_some() || plan.time.is_some(),
        "a render needs a pass count or a time budget"
    );
    let start = Instant::now();
    let mut sums = PixelSums::new(width, height);
    let mut counters = RayCounters::default();
    let pass_samples = width as u64 * height as u64 * source.pass_spp() as u64;
    let mut done = 0u32;
    let mut spp_done = 0u32;
    loop {
        if plan.passes.is_some_and(|p| done >= p) || cancel.load(Ordering::Relaxed) {
            break;
        }
        let elapsed = start.elapsed().as_secs_f64();
        if let Some(budget) = plan.time
            && done > 0
            && elapsed + elapsed / done as f64 > budget
        {
            break;
        }
        let deadline = match plan.time {
            Some(budget) if done > 0 => Some(start + std::time::Duration::from_secs_f64(budget)),
            _ => None,
        };
        let offset = done as u64 * pass_samples;
        let fraction = |n: u64| {
            let by_samples = plan.passes.map_or(0.0, |p| {
                (offset + n) as f64 / (pass_samples * p as u64).max(1) as f64
            });
            let by_time = plan.time.map_or(0.0, |b| start.elapsed().as_secs_f64() / b);
            by_samples.max(by_time).min(1.0)
        };
        let stop = Stop { cancel, deadline };
        let Some(pass) = source.render_pass(done + 1, &mut sums, &|n| progress(fraction(n)), stop)
        else {
            break;
        };
        counters.add(&pass.counters);
        spp_done += pass.spp;
        done += 1;
        on_pass(done, &sums);
    }
    DriverOutput {
        image: sums.image(),
        sums,
        counters,
        passes_done: done,
        spp_done,
        seconds: start.elapsed().as_secs_f64(),
        interrupted: cancel.load(Ordering::Relaxed) && plan.passes.is_none_or(|p| done < p),
    }
}

/// Passes that are batches of `pass_spp` samples of one sample sequence per pixel (samples
/// (t − 1)·pass_spp … t·pass_spp − 1 in pass t), each sample a unit of the pixel's mean: the
/// image depends on the total sample count, and on the batch size only through the rounding
/// of the per-pass sums. `spp` is the count
/// [`Integrator::sample_radiance`] is told a pixel gets (the integrator may spread work over it).
pub struct SamplePasses<'a> {
    pub scene: &'a Scene,
    pub integrator: &'a dyn Integrator,
    pub seed: u64,
    pub pass_spp: u32,
    pub spp: u32,
    /// No sample index at or past this one is rendered (the last pass is then shorter).
    pub spp_limit: Option<u32>,
}

const TILE: u32 = 16;

/// Per-pixel sums of one tile: (pixel index, Σ L, Σ L²).
type TileSums = Vec<(usize, [f64; 3], [f64; 3])>;

impl PassSource for SamplePasses<'_> {
    fn pass_spp(&self) -> u32 {
        self.pass_spp
    }

    fn render_pass(
        &mut self,
        t: u32,
        sums: &mut PixelSums,
        progress: &(dyn Fn(u64) + Sync),
        stop: Stop,
    ) -> Option<PassResult> {
        let (w, h) = (sums.width, sums.height);
        let s0 = (t - 1) * self.pass_spp;
        let s1 = self
            .spp_limit
            .map_or(s0 + self.pass_spp, |l| (s0 + self.pass_spp).min(l));
        let samples = s0..s1;
        let camera = self.scene.camera.prepare(w, h);
        let tiles: Vec<(u32, u32)> = (0..h.div_ceil(TILE))
            .flat_map(|ty| (0..w.div_ceil(TILE)).map(move |tx| (tx, ty)))
            .collect();
        let done = AtomicU64::new(0);
        let results: Vec<Option<(TileSums, RayCounters)>> = tiles
            .par_iter()
            .map(|&(tx, ty)| {
                if stop.is_set() {
                    return None;
                }
                let mut local = RayCounters::default();
                let mut out = Vec::with_capacity((TILE * TILE) as usize);
                for y in ty * TILE..((ty + 1) * TILE).min(h) {
                    for x in tx * TILE..((tx + 1) * TILE).min(w) {
                        let (s, s2) =
                            self.pixel_sums(&camera, (x, y, w, h), samples.clone(), &mut local);
                        out.push(((y * w + x) as usize, s, s2));
                    }
                }
                let n = out.len() as u64 * (s1 - s0) as u64;
                progress(done.fetch_add(n, Ordering::Relaxed) + n);
                Some((out, local))
            })
            .collect();
        if results.iter().any(Option::is_none) {
            return None; // a tile was skipped: drop the whole pass
        }
        // Merge in tile order (fixed), so floating-point sums do not depend on scheduling.
        let mut counters = RayCounters::default();
        for (pixels, c) in results.into_iter().flatten() {
            counters.add(&c);
            for (p, s, s2) in pixels {
                sums.add(p, s, s2);
            }
        }
        sums.count += (s1 - s0) as u64;
        Some(PassResult {
            counters,
            spp: s1 - s0,
        })
    }
}

impl SamplePasses<'_> {
    /// Sums of the radiance and of its square over samples `samples` of pixel (x, y) of a
    /// w × h film; a non-finite sample is dropped (counted as zero, as Mitsuba does) and counted.
    pub(crate) fn pixel_sums(
        &self,
        camera: &crate::camera::CameraRays,
        (x, y, w, h): (u32, u32, u32, u32),
        samples: std::ops::Range<u32>,
        counters: &mut RayCounters,
    ) -> ([f64; 3], [f64; 3]) {
        let mut s = [0.0f64; 3];
        let mut s2 = [0.0f64; 3];
        for sample in samples {
            let mut cs = camera_sample(self.scene, camera, (x, y, w, h), self.seed, sample);
            let index = PixelSample {
                index: sample,
                spp: self.spp,
                pixel: (x, y),
                film_px: cs.film_px,
            };
            let l = self.integrator.sample_radiance(
                self.scene,
                &cs.ray,
                cs.t_max,
                index,
                &mut cs.rng,
                counters,
            ) * cs.weight;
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
}

/// Renders `settings.spp` samples per pixel of `integrator` in passes of
/// `settings.spp_per_pass`: the plain render that tests, benchmarks and the many-light passes
/// use. `progress(done, total)` counts pixel samples.
pub fn render_samples(
    scene: &Scene,
    integrator: &dyn Integrator,
    settings: &RenderSettings,
    progress: &(dyn Fn(u64, u64) + Sync),
    cancel: &AtomicBool,
) -> DriverOutput {
    let pass_spp = settings.spp_per_pass.clamp(1, settings.spp.max(1));
    let mut source = SamplePasses {
        scene,
        integrator,
        seed: settings.seed,
        pass_spp,
        spp: settings.spp,
        spp_limit: Some(settings.spp),
    };
    let total = settings.width as u64 * settings.height as u64 * settings.spp as u64;
    run_passes(
        &mut source,
        (settings.width, settings.height),
        PassPlan {
            passes: Some(settings.spp.div_ceil(pass_spp)),
            time: None,
        },
        cancel,
        &|f| progress((f * total as f64).round() as u64, total),
        &mut |_, _| {},
    )
}
