//! The `mis` integrator: virtual lights as extra strategies beside path tracing, combined by
//! multiple importance sampling (docs/algorithms.md §7).
//!
//! Each pass traces a light-vertex cache ([`light_paths`]: every light-path vertex is a VPL that
//! keeps its densities), connects every cached vertex to the camera ([`light_tracing`]), and
//! renders one batch of camera samples ([`camera`]): at every non-delta camera vertex,
//! next-event estimation and K connections to cached vertices, and at every emitter hit, the
//! BSDF-sampled strategy — every full path weighted by the power heuristic over all strategies
//! that could have produced it ([`weights`]). This is bidirectional path tracing with a
//! light-vertex cache (Veach 1997, ch. 10; Davidovič et al. 2014). Near a VPL, where the
//! geometry term of a connection is large, BSDF sampling has the higher density and takes over:
//! no clamp is needed, and the estimate is unbiased. Light tracing carries the caustics seen
//! directly by the camera (light → specular → diffuse → camera), which no camera-side strategy
//! samples well. With merging on ([`merging`]), each connection pair is also gathered as a
//! virtual spherical light, weighted as vertex merging (Georgiev et al. 2012) with the VSL's
//! kernel; its radius shrinks over passes, so such a render is consistent rather than unbiased.
//!
//! A pass of a mix with light paths is one unit of the pixel means (its camera samples'
//! mean plus its splats); without, its camera samples are `path`'s samples.
//!
//! **Choosing the mix** (docs/algorithms.md §7.3). Unless `connections` is given, a pilot
//! renders a film of about 64² pixels with each of [`PILOT_MIXES`] and keeps the most efficient,
//! 1 / (relative variance × cost), the relative variance weighted as the relMSE metric weighs
//! pixels (variance / (mean² + 0.01)). Cost is seconds under a time budget and rays otherwise,
//! so that without one the choice, and the image, depend only on scene, settings and seed.

pub mod camera;
pub mod emitter_end;
pub mod light_paths;
pub mod light_tracing;
pub mod merging;
pub mod observed;
mod scratch;
pub mod weights;

use camera::MisCamera;
use emitter_end::LightPathEmitters;
use light_paths::{LightCache, trace_light_cache};
use light_tracing::{CameraFilm, LightTracing, splat_light_cache};
use merging::{Merge, MergeKernel};
use render::integrator::driver::{PassResult, PassSource, PixelSums, SamplePasses, Stop};
use render::integrator::params::{ParamError, Params};
use render::integrator::{Integrator, PathTracer};
use render::scene::Scene;
use std::sync::atomic::AtomicBool;
use std::time::Instant;

/// Settings of the `mis` integrator.
#[derive(Clone, Debug, PartialEq)]
pub struct MisConfig {
    pub max_depth: i32,
    pub rr_depth: i32,
    pub hide_emitters: bool,
    /// The mix; `None`: chosen by the pilot.
    pub mix: Option<Mix>,
    /// Radius of the merges' VSLs in the first pass, as a fraction of the scene's bounding
    /// radius (they shrink over passes, [`merging`]).
    pub merge_radius: f32,
}

/// How much of each strategy a pass has.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mix {
    /// Light-cache connections per non-delta camera vertex.
    pub connections: u32,
    /// Light paths per camera sample of a pass; every vertex of each is also connected to the
    /// camera (light tracing). 0 with 0 connections: path tracing only.
    pub light_paths: f32,
    /// Whether the connection pairs are also merged ([`merging`]).
    pub merge: Merge,
}

impl Mix {
    /// Path tracing alone.
    pub const PATH: Self = Self {
        connections: 0,
        light_paths: 0.0,
        merge: Merge::Off,
    };
}

/// The mixes the pilot compares, the most expensive first (its cost sets every mix's share of
/// the pilot).
pub const PILOT_MIXES: [Mix; 6] = [
    Mix {
        connections: 4,
        light_paths: 1.0,
        merge: Merge::On,
    },
    Mix {
        connections: 4,
        light_paths: 1.0,
        merge: Merge::Off,
    },
    Mix {
        connections: 4,
        light_paths: 0.25,
        merge: Merge::Off,
    },
    Mix {
        connections: 1,
        light_paths: 0.25,
        merge: Merge::Off,
    },
    Mix {
        connections: 0,
        light_paths: 0.25,
        merge: Merge::Off,
    },
    Mix::PATH,
];

/// What the pilot counts as the cost of a mix.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PilotCost {
    /// Rays traced: the choice, and so the image, is a function of scene, settings and seed.
    Rays,
    /// Seconds: what a render under a time budget of `budget` seconds spends (its pass count
    /// depends on the clock anyway); the pilot then takes at most [`PILOT_SHARE`] of the budget.
    Seconds { budget: f64 },
}

impl MisConfig {
    /// Reads `mis`'s parameters: `connections` (K), `light_paths` (per camera sample; default
    /// 1 with connections, 0 without), `merge` (`off`, `on`, `only`; default off) and
    /// `merge_radius`; without `connections`, the pilot chooses the mix.
    pub fn from_params(
        p: &Params,
        max_depth: i32,
        rr_depth: i32,
        hide_emitters: bool,
    ) -> Result<Self, ParamError> {
        let connections = p.get::<u32>("connections", "an integer ≥ 0")?;
        let light_paths = p.number_in("light_paths", (0.0, 64.0), true)?;
        let merge = match p.choice("merge", &["off", "on", "only"], "off")? {
            "on" => Merge::On,
            "only" => Merge::Only,
            _ => Merge::Off,
        };
        let merge_radius = p
            .number_in("merge_radius", (0.0, 0.25), true)?
            .unwrap_or(merging::DEFAULT_RADIUS_FRACTION);
        let mix = match (connections, light_paths) {
            (None, None) if !p.is_given("merge") => None,
            (None, Some(_)) => {
                return Err(p.error_at(
                    "light_paths",
                    "light_paths needs connections too (0 for light tracing beside path tracing; or neither, for the pilot's choice)",
                ));
            }
            (None, None) => {
                return Err(p.error_at(
                    "merge",
                    "merge needs connections ≥ 1 too (or neither, for the pilot's choice, which may merge)",
                ));
            }
            (Some(k), ratio) => Some(Mix {
                connections: k,
                light_paths: ratio.unwrap_or(if k == 0 { 0.0 } else { 1.0 }),
                merge,
            }),
        };
        if let Some(m) = mix
            && m.merge != Merge::Off
            && (m.connections == 0 || m.light_paths <= 0.0)
        {
            return Err(p.error_at(
                "merge",
                "merging happens at the connection pairs: it needs connections ≥ 1 and light_paths > 0",
            ));
        }
        Ok(Self {
            max_depth,
            rr_depth,
            hide_emitters,
            mix,
            merge_radius,
        })
    }

    /// Most light-path vertices (emitter vertex included) any full path can use: light tracing
    /// connects n + 1 vertices to the camera in n + 1 segments.
    fn max_light_vertices(&self) -> usize {
        let depth = if self.max_depth < 0 {
            camera::MIS_DEPTH_CAP
        } else {
            self.max_depth
        };
        depth.max(0) as usize
    }
}

/// What the pilot measured of one mix.
#[derive(Clone, Copy, Debug)]
pub struct PilotResult {
    pub mix: Mix,
    /// Mean relative variance of one sample per pixel.
    pub relative_variance: f64,
    /// Cost per pixel sample, in the pilot's unit ([`PilotCost`]).
    pub cost_per_sample: f64,
    /// Pilot passes rendered, and their seconds.
    pub passes: u32,
    pub seconds: f64,
}

impl PilotResult {
    /// 1 / (relative variance × cost).
    pub fn efficiency(&self) -> f64 {
        1.0 / (self.relative_variance * self.cost_per_sample).max(1e-300)
    }
}

/// What a `mis` render did, for the report and `--stats`.
#[derive(Clone, Debug, Default)]
pub struct MisStats {
    /// The mix used.
    pub mix: Option<Mix>,
    /// The pilot's measurements (empty when the mix was given).
    pub pilot: Vec<PilotResult>,
    pub pilot_seconds: f64,
    /// Light paths traced and their closest-hit rays, over all passes.
    pub light_paths: u64,
    pub light_rays: u64,
    pub light_seconds: f64,
    pub camera_seconds: f64,
    /// Light tracing: its seconds, light vertices that reached the camera, and shadow rays.
    pub light_tracing_seconds: f64,
    pub splats: u64,
    pub light_tracing_rays: u64,
    /// Rays of the camera paths: closest hits, next-event shadow rays, and connections (one
    /// shadow ray each), over all passes.
    pub camera_rays: u64,
    pub next_event_rays: u64,
    pub connections: u64,
    /// Directions of the merges' cone integrals (their visibility is the connections').
    pub cone_samples: u64,
}

/// The passes of a `mis` render.
pub struct MisPasses<'a> {
    scene: &'a Scene,
    config: MisConfig,
    seed: u64,
    pass_spp: u32,
    emitters: LightPathEmitters,
    /// m̄, the connectable light vertices per light path, measured once on a cache of its own:
    /// the weights must not depend on a pass's own light paths (that would bias them), nor on
    /// which passes came before (passes rendered apart must add up to the whole render).
    connectable_per_path: f32,
    cost: PilotCost,
    pub stats: MisStats,
}

/// Light paths of the cache that measures m̄ (its own seed; a few milliseconds).
const PROBE_PATHS: u32 = 4096;

/// m̄: connectable vertices per light path, on a cache of [`PROBE_PATHS`] paths of its own.
fn connectable_per_path(
    scene: &Scene,
    emitters: &LightPathEmitters,
    config: &MisConfig,
    seed: u64,
) -> f32 {
    if emitters.selection.is_none() {
        return 0.0;
    }
    let probe = trace_light_cache(
        scene,
        emitters,
        PROBE_PATHS,
        config.max_light_vertices(),
        seed ^ PROBE_SALT,
        0,
    );
    probe.connectable.len() as f32 / PROBE_PATHS as f32
}

/// Salt of the probe's seed.
const PROBE_SALT: u64 = 0x7072_6f62_6521;

/// Salt of the pilot's seed, so that its samples are not the render's.
const PILOT_SALT: u64 = 0x7069_6c6f_7421;

/// Pixels of the pilot's film, about (the film is the render's, scaled down by an integer).
const PILOT_PIXELS: f64 = 4096.0;

/// How much more efficient than path tracing alone a mix must measure to be chosen: the pilot's
/// estimates are noisy (a few samples per pixel, heavy-tailed), and mistaking a mix for better
/// costs more where path tracing is good than the margin costs where it is not.
const PATH_MARGIN: f64 = 1.4;

/// How much more efficient than the best mix without merging a mix with merging must measure
/// to be chosen: the pilot sees variance and cost, not the bias of the merges' blur.
const MERGE_MARGIN: f64 = 1.25;

/// Passes of the pilot's first mix, and most passes of the others (each one sample per pixel of
/// the pilot film): the others render as many as the first mix's cost buys, at least
/// [`PILOT_MIN_PASSES`].
const PILOT_PASSES: (u32, u32) = (8, 256);

/// Fewest passes of any mix (a variance needs two).
const PILOT_MIN_PASSES: u32 = 2;

/// Under a time budget, the share of it the pilot may take: the first mix stops short of its
/// passes (not below [`PILOT_MIN_PASSES`]) once it has spent its part of this share.
pub const PILOT_SHARE: f64 = 0.025;

impl<'a> MisPasses<'a> {
    pub fn new(
        scene: &'a Scene,
        config: &MisConfig,
        seed: u64,
        pass_spp: u32,
        cost: PilotCost,
    ) -> Self {
        let emitters = LightPathEmitters::new(scene);
        let mut stats = MisStats::default();
        // Without finite emitters there is nothing to connect to.
        let mix = if emitters.selection.is_none() {
            Some(Mix::PATH)
        } else {
            config.mix
        };
        stats.mix = mix;
        Self {
            scene,
            config: config.clone(),
            seed,
            pass_spp: pass_spp.max(1),
            connectable_per_path: connectable_per_path(scene, &emitters, config, seed),
            emitters,
            cost,
            stats,
        }
    }

    /// Expected light-cache samples per camera vertex for the weights: K · paths / E[pool].
    fn connection_count(&self, mix: Mix) -> f32 {
        if self.connectable_per_path > 0.0 {
            mix.connections as f32 / self.connectable_per_path
        } else {
            0.0
        }
    }

    fn light_cache(&self, mix: Mix, samples: u64, seed: u64, pass: u64) -> LightCache {
        let n_paths = if mix.light_paths <= 0.0 {
            0
        } else {
            ((samples as f64 * mix.light_paths as f64).round() as u64).clamp(1, u32::MAX as u64)
                as u32
        };
        trace_light_cache(
            self.scene,
            &self.emitters,
            n_paths,
            self.config.max_light_vertices(),
            seed,
            pass,
        )
    }

    /// Renders pass `pass` of `mix` into `sums` (a film of sums.width × sums.height).
    fn render_mix_pass(
        &mut self,
        mix: Mix,
        seed: u64,
        pass: u32,
        sums: &mut PixelSums,
        progress: &(dyn Fn(u64) + Sync),
        stop: Stop,
    ) -> Option<(PassResult, LightCache)> {
        let (width, height) = (sums.width, sums.height);
        let samples = width as u64 * height as u64 * self.pass_spp as u64;
        let t0 = Instant::now();
        let cache = self.light_cache(mix, samples, seed, pass as u64);
        self.stats.light_seconds += t0.elapsed().as_secs_f64();
        let connection_count = self.connection_count(mix);
        let rays = self.scene.camera.prepare(width, height);
        // Merging alone is `vsl`'s estimator: it has no light tracing. Nor has a camera other
        // than the pinhole (a thin lens or an orthographic camera): light paths cannot be
        // connected to it, and its camera paths' weights then leave the strategy out.
        let film =
            (cache.n_paths > 0 && mix.merge != Merge::Only && rays.is_pinhole()).then(|| {
                let per_sample = cache.n_paths as f32 / self.pass_spp as f32;
                CameraFilm::new(&rays, self.scene.film.filter, (width, height), per_sample)
            });
        let merging = (mix.merge != Merge::Off).then(|| {
            MergeKernel::for_pass(
                self.config.merge_radius,
                self.scene.bounding_sphere.1,
                pass,
                mix.merge == Merge::Only,
            )
        });
        let t1 = Instant::now();
        let estimator = MisCamera {
            cache: &cache,
            emitters: &self.emitters,
            connections: mix.connections,
            connection_count,
            light_tracing: film.as_ref(),
            merging,
            max_depth: self.config.max_depth,
            rr_depth: self.config.rr_depth,
            hide_emitters: self.config.hide_emitters,
            observer: None,
        };
        // Without light paths the weights are the path tracer's power heuristic and every sample
        // is `path`'s (tests/mis_weights.rs checks it), so `path` renders it, without the
        // bookkeeping.
        let path = PathTracer {
            max_depth: self.config.max_depth,
            rr_depth: self.config.rr_depth,
            hide_emitters: self.config.hide_emitters,
        };
        let integrator: &dyn Integrator = if cache.n_paths == 0 {
            &path
        } else {
            &estimator
        };
        let mut source = SamplePasses {
            scene: self.scene,
            integrator,
            seed,
            pass_spp: self.pass_spp,
            spp: u32::MAX,
            spp_limit: None,
        };
        let mut camera_sums = PixelSums::new(width, height);
        let result = source.render_pass(pass, &mut camera_sums, progress, stop);
        self.stats.camera_seconds += t1.elapsed().as_secs_f64();
        let mut result = result?;
        let c = result.counters;
        self.stats.camera_rays += c.closest;
        self.stats.next_event_rays += c.shadow - c.connections;
        self.stats.connections += c.connections;
        self.stats.cone_samples += c.cone_samples;
        result.counters.closest += cache.rays;
        let mut light_image = None;
        if let Some(film) = &film {
            let t2 = Instant::now();
            let lt = LightTracing {
                cache: &cache,
                film,
                connection_count,
                merging: merging.map_or(0.0, |m| m.area()),
                max_depth: self.config.max_depth,
                observer: None,
            };
            let image = splat_light_cache(self.scene, &lt);
            self.stats.light_tracing_seconds += t2.elapsed().as_secs_f64();
            self.stats.splats += image.splats;
            self.stats.light_tracing_rays += image.counters.shadow;
            result.counters.add(&image.counters);
            light_image = Some(image.pixels);
        }
        // The pass is one unit of the pixel means: its camera samples' mean plus its splats.
        let k = camera_sums.count.max(1) as f64;
        for (p, s) in camera_sums.sum().iter().enumerate() {
            let mut v = [s[0] / k, s[1] / k, s[2] / k];
            if let Some(splats) = &light_image {
                for c in 0..3 {
                    v[c] += splats[p][c];
                }
            }
            sums.add(p, v, [v[0] * v[0], v[1] * v[1], v[2] * v[2]]);
        }
        sums.count += 1;
        Some((result, cache))
    }

    /// Runs the pilot and returns the chosen mix: each mix renders passes of a small film until
    /// it has spent what the first (most expensive) mix spent on its fewest passes, so that
    /// cheap mixes are measured with more samples, not fewer.
    fn pilot(&mut self, width: u32, height: u32, stop: Stop) -> Option<Mix> {
        let t0 = Instant::now();
        let f = ((width as f64 * height as f64 / PILOT_PIXELS).sqrt().round() as u32).max(1);
        let (pw, ph) = ((width / f).max(1), (height / f).max(1));
        let pilot_spp = self.pass_spp;
        self.pass_spp = 1;
        let seed = self.seed ^ PILOT_SALT;
        let mut budget: Option<f64> = None;
        let mut results: Vec<(Mix, PixelSums, f64, f64)> = Vec::new();
        for mix in PILOT_MIXES {
            let started = Instant::now();
            let mut sums = PixelSums::new(pw, ph);
            let mut cost = 0.0f64;
            let mut pass = 0;
            loop {
                let pass_start = Instant::now();
                pass += 1;
                let (r, _) = self.render_mix_pass(mix, seed, pass, &mut sums, &|_| {}, stop)?;
                cost += match self.cost {
                    PilotCost::Rays => r.counters.rays() as f64,
                    PilotCost::Seconds { .. } => pass_start.elapsed().as_secs_f64(),
                };
                let enough = match (budget, self.cost) {
                    (Some(b), _) => pass >= PILOT_MIN_PASSES && cost >= b,
                    (None, PilotCost::Seconds { budget: seconds }) => {
                        let share = seconds * PILOT_SHARE / PILOT_MIXES.len() as f64;
                        pass >= PILOT_PASSES.0 || (pass >= PILOT_MIN_PASSES && cost >= share)
                    }
                    (None, PilotCost::Rays) => pass >= PILOT_PASSES.0,
                };
                if enough || pass >= PILOT_PASSES.1 {
                    break;
                }
            }
            budget.get_or_insert(cost);
            results.push((mix, sums, cost, started.elapsed().as_secs_f64()));
        }
        self.pass_spp = pilot_spp;
        // The reference of the relative variance: the mean of every mix's pilot.
        let n = (pw * ph) as usize;
        let mut reference = vec![[0.0f64; 3]; n];
        let total_units: u64 = results.iter().map(|(_, sums, _, _)| sums.count).sum();
        for (_, sums, _, _) in &results {
            for (r, s) in reference.iter_mut().zip(sums.sum()) {
                for c in 0..3 {
                    r[c] += s[c] / total_units as f64;
                }
            }
        }
        for (mix, sums, cost, seconds) in &results {
            let k = sums.count as f64;
            let mut total = 0.0f64;
            for ((s, s2), r) in sums.sum().iter().zip(sums.sum_sq()).zip(&reference) {
                for c in 0..3 {
                    let mean = s[c] / k;
                    let var = ((s2[c] / k - mean * mean) * k / (k - 1.0)).max(0.0);
                    total += var / (r[c] * r[c] + RELMSE_EPSILON);
                }
            }
            self.stats.pilot.push(PilotResult {
                mix: *mix,
                relative_variance: total / (3 * n) as f64,
                cost_per_sample: cost / (k * n as f64),
                passes: sums.count as u32,
                seconds: *seconds,
            });
        }
        // The pilot's time and rays are not the render's.
        let pilot = std::mem::take(&mut self.stats.pilot);
        self.stats = MisStats {
            pilot,
            pilot_seconds: t0.elapsed().as_secs_f64(),
            ..MisStats::default()
        };
        choose(&self.stats.pilot)
    }
}

/// The pilot's choice: the most efficient mix, path tracing alone (the mix without light
/// paths) counted [`PATH_MARGIN`] times more efficient than it measured, and a mix with merging
/// [`MERGE_MARGIN`] times less.
fn choose(pilot: &[PilotResult]) -> Option<Mix> {
    let margin = |r: &PilotResult| {
        if r.mix.light_paths <= 0.0 {
            r.efficiency() * PATH_MARGIN
        } else if r.mix.merge != Merge::Off {
            r.efficiency() / MERGE_MARGIN
        } else {
            r.efficiency()
        }
    };
    pilot
        .iter()
        .max_by(|a, b| margin(a).total_cmp(&margin(b)))
        .map(|r| r.mix)
}

/// The ε of the relMSE metric (metrics' `RELMSE_EPSILON`), so the pilot weighs pixels as the
/// error of the image will.
const RELMSE_EPSILON: f64 = 0.01;

impl PassSource for MisPasses<'_> {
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
        let mix = match self.stats.mix {
            Some(m) => m,
            None => {
                let m = self.pilot(sums.width, sums.height, stop)?;
                self.stats.mix = Some(m);
                m
            }
        };
        let (result, cache) = self.render_mix_pass(mix, self.seed, t, sums, progress, stop)?;
        self.stats.light_paths += cache.n_paths as u64;
        self.stats.light_rays += cache.rays;
        Some(result)
    }
}

/// Renders `passes` passes of `mis`, one sample per pixel each, calling `on_pass(t, sums)` after
/// each (tests and benchmarks; the CLI goes through its pass table).
pub fn render_mis(
    scene: &Scene,
    config: &MisConfig,
    (width, height): (u32, u32),
    seed: u64,
    passes: u32,
    on_pass: &mut dyn FnMut(u32, &PixelSums),
) -> (render::integrator::driver::DriverOutput, MisStats) {
    let mut source = MisPasses::new(scene, config, seed, 1, PilotCost::Rays);
    let cancel = AtomicBool::new(false);
    let out = render::integrator::driver::run_passes(
        &mut source,
        (width, height),
        render::integrator::driver::PassPlan {
            passes: Some(passes),
            time: None,
        },
        &cancel,
        &|_| {},
        on_pass,
    );
    (out, source.stats)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn measured(mix: Mix, efficiency: f64) -> PilotResult {
        PilotResult {
            mix,
            relative_variance: 1.0 / efficiency,
            cost_per_sample: 1.0,
            passes: 8,
            seconds: 0.1,
        }
    }

    /// Path tracing keeps its margin over every mix with light paths, light tracing beside
    /// path tracing (no connections) included; a mix beyond the margin wins.
    #[test]
    fn path_tracing_alone_has_the_margin() {
        let [merged, big, _, small, light_tracing, path] = PILOT_MIXES;
        let pilot = [
            measured(merged, 1.1),
            measured(big, 0.5),
            measured(small, 1.0),
            measured(light_tracing, 1.3),
            measured(path, 1.0),
        ];
        assert_eq!(choose(&pilot), Some(path));
        let pilot = [measured(light_tracing, 1.5), measured(path, 1.0)];
        assert_eq!(choose(&pilot), Some(light_tracing));
    }

    /// Merging, whose bias the pilot does not see, must beat the unbiased mixes by its margin.
    #[test]
    fn merging_has_to_beat_the_unbiased_mixes_by_its_margin() {
        let [merged, big, ..] = PILOT_MIXES;
        assert_eq!(
            choose(&[measured(merged, 1.2), measured(big, 1.0)]),
            Some(big)
        );
        assert_eq!(
            choose(&[measured(merged, 1.3), measured(big, 1.0)]),
            Some(merged)
        );
    }
}
