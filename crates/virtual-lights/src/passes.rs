//! Independent passes: each pass traces a fresh VPL set and renders the image with it; the output
//! is the mean of the passes, and the variance of that mean comes from the spread between passes.
//! With `progressive`, the clamp bound grows per pass as b_t = b_0 · t^β (t = 1, 2, …), so the
//! average converges to the unclamped answer for 0 < β < 1 (docs/algorithms.md §4.7). For virtual
//! spherical lights, `progressive` instead shrinks the radii per pass (`radius`, §5.9). With
//! [`Gather::Mrcs`], each pass gathers a reduced set of scaled representatives instead of every
//! light (matrix row-column sampling, [`crate::mrcs`]).

use crate::light_tracer::{LightTracer, trace_vpls};
use crate::mrcs::{MrcsConfig, MrcsStats, reduce_lights};
use crate::radius::{RadiusRule, progressive_radius_scale, radii};
use crate::vpl_integrator::{ClampMode, SphereLights, VplEmission, VplIntegrator};
use render::film::Image;
use render::integrator::{self, RayCounters, RenderOutput, RenderSettings};
use render::sampling::rng::mix64;
use render::scene::Scene;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

/// Settings of a multi-pass VPL render.
#[derive(Clone, Debug)]
pub struct VplRenderConfig {
    pub tracer: LightTracer,
    pub passes: u32,
    pub emission: VplEmission,
    pub clamp: ClampMode,
    /// Exponent β of progressive clamp relaxation; `None` keeps the bound fixed.
    pub progressive: Option<f32>,
    pub max_depth: i32,
    pub hide_emitters: bool,
    /// Kollig–Keller compensation of a geometry clamp.
    pub compensate: bool,
    /// Render the VPLs as virtual spherical lights (the `vsl` integrator).
    pub spheres: Option<VslConfig>,
    /// How the lights are summed at each pixel.
    pub gather: Gather,
    /// Fraction of each pixel's camera samples that gather the virtual lights
    /// ([`VplIntegrator::gather_fraction`]; 1: every sample).
    pub gather_fraction: f32,
}

/// How the many-light sum is evaluated.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Gather {
    /// Every light at every pixel.
    #[default]
    Brute,
    /// Matrix row-column sampling: scaled cluster representatives at every pixel.
    Mrcs(MrcsConfig),
}

/// The passes' image and counters, and what MRCS did (all zero for [`Gather::Brute`]).
#[derive(Clone, Debug)]
pub struct PassesOutput {
    pub output: RenderOutput,
    pub mrcs: MrcsStats,
}

/// Settings of the `vsl` integrator: how radii are chosen and the cap on samples per strategy.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VslConfig {
    pub radius: RadiusRule,
    pub max_samples: u32,
}

/// Largest VPL bounce that can contribute under `max_depth` (a VPL at bounce k completes paths of
/// at least k + 2 segments).
pub fn max_bounce_for_depth(max_depth: i32) -> u32 {
    if max_depth < 0 {
        256
    } else {
        (max_depth - 2).max(0) as u32
    }
}

/// The clamp bound used in pass `t` (1-based).
pub fn clamp_for_pass(clamp: ClampMode, progressive: Option<f32>, t: u32) -> ClampMode {
    let scale = progressive.map_or(1.0, |beta| (t as f32).powf(beta));
    match clamp {
        ClampMode::None => ClampMode::None,
        ClampMode::Geometry(b) => ClampMode::Geometry(b * scale),
        ClampMode::Contribution(b) => ClampMode::Contribution(b * scale),
    }
}

/// Renders `config.passes` passes (fewer if `cancel` is set or `keep_going` returns false
/// between passes); `on_pass(t, mean_so_far)` is called after each pass. `settings.spp` is the
/// number of camera samples per pixel *per pass*.
pub fn render_vpl_passes(
    scene: &Scene,
    config: &VplRenderConfig,
    settings: &RenderSettings,
    progress: &(dyn Fn(u64, u64) + Sync),
    cancel: &AtomicBool,
    keep_going: &mut dyn FnMut(u32) -> bool,
    on_pass: &mut dyn FnMut(u32, &Image),
) -> PassesOutput {
    let n_pixels = (settings.width * settings.height) as usize;
    let mut sum = vec![[0.0f64; 3]; n_pixels];
    let mut sum_sq = vec![[0.0f64; 3]; n_pixels];
    let mut counters = RayCounters::default();
    let per_pass = n_pixels as u64 * settings.spp as u64;
    let total = per_pass * config.passes as u64;
    let mut done = 0u32;
    let mut mrcs = MrcsStats::default();
    let mut image = integrator::mean_image(settings.width, settings.height, &sum, &sum_sq, 0);
    for t in 1..=config.passes {
        if cancel.load(Ordering::Relaxed) || !keep_going(t) {
            break;
        }
        let vpls = trace_vpls(scene, &config.tracer, settings.seed, t as u64);
        // VSL radii for this set, shrunk per pass when progressive (docs/algorithms.md §5.9).
        let radius: Vec<f32> = match &config.spheres {
            None => Vec::new(),
            Some(vsl) => {
                let shrink = if config.progressive.is_some() {
                    progressive_radius_scale(t)
                } else {
                    1.0
                };
                radii(&vpls.position, vsl.radius, scene.bounding_sphere.1)
                    .into_iter()
                    .map(|r| r * shrink)
                    .collect()
            }
        };
        let pass_seed = mix64(settings.seed ^ mix64(t as u64));
        let integrator = VplIntegrator {
            vpls: &vpls,
            spheres: config.spheres.map(|vsl| SphereLights {
                radius: &radius,
                max_samples: vsl.max_samples,
            }),
            emission: config.emission,
            clamp: clamp_for_pass(config.clamp, config.progressive, t),
            max_depth: config.max_depth,
            hide_emitters: config.hide_emitters,
            compensate: config.compensate,
            light_scale: None,
            gather_fraction: config.gather_fraction,
        };
        let pass_settings = RenderSettings {
            seed: pass_seed,
            spp_per_pass: settings.spp,
            ..settings.clone()
        };
        let offset = per_pass * (t as u64 - 1);
        let progress = |d, _| progress(offset + d, total);
        let out = match config.gather {
            Gather::Brute => {
                integrator::render(scene, &integrator, &pass_settings, &progress, cancel)
            }
            Gather::Mrcs(mrcs_config) => {
                let reduced = reduce_lights(
                    scene,
                    &integrator,
                    &radius,
                    &mrcs_config,
                    (settings.width, settings.height),
                    pass_seed,
                );
                let columns = reduced.integrator(&integrator);
                let t0 = Instant::now();
                let out = integrator::render(scene, &columns, &pass_settings, &progress, cancel);
                let mut stats = reduced.stats;
                stats.columns_s = t0.elapsed().as_secs_f64();
                counters.add(&stats.row_counters);
                mrcs.add(&stats);
                out
            }
        };
        if out.spp_done < settings.spp {
            break; // interrupted inside the pass: keep only complete passes
        }
        counters.add(&out.counters);
        for (p, px) in out.image.pixels.iter().enumerate() {
            for c in 0..3 {
                let v = px[c] as f64;
                sum[p][c] += v;
                sum_sq[p][c] += v * v;
            }
        }
        done = t;
        image = integrator::mean_image(settings.width, settings.height, &sum, &sum_sq, done);
        on_pass(t, &image);
    }
    PassesOutput {
        output: RenderOutput {
            image,
            counters,
            spp_done: done * settings.spp,
        },
        mrcs,
    }
}
