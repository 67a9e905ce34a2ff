//! The `vpl` and `vsl` integrators as passes of the render driver
//! (`render::integrator::driver`): each pass traces a fresh VPL set and renders the image with
//! it; the output is the mean of the passes, and the variance of that mean comes from the spread
//! between passes. With progressive clamping, the clamp bound grows per pass as b_t = b_0 · t^β
//! (t = 1, 2, …), so the average converges to the unclamped answer for 0 < β < 1
//! (docs/algorithms.md §4.7). For virtual spherical lights, `progressive` instead shrinks the
//! radii per pass ([`crate::vsl::radius`], docs/algorithms.md §5.9). With [`Gather::Mrcs`], each pass gathers a
//! reduced set of scaled representatives instead of every light (matrix row-column sampling,
//! [`crate::mrcs`]).
//!
//! [`VplRenderConfig::from_params`] reads the integrators' parameters (scene-file properties and
//! command-line overrides alike) and refuses combinations that do not go together.

use crate::light_tracer::{LightTracer, trace_vpls};
use crate::mrcs::{MrcsConfig, MrcsStats, reduce_lights};
use crate::vpl_integrator::{
    ClampMode, LightShape, PointLights, SphereLights, VplEmission, VplIntegrator,
};
use crate::vsl::radius::{RadiusRule, progressive_radius_scale, radii};
use render::integrator::Integrator;
use render::integrator::driver::{PassResult, PassSource, PixelSums, SamplePasses, Stop};
use render::integrator::params::{ParamError, Params};
use render::sampling::rng::mix64;
use render::scene::Scene;
use std::time::Instant;

/// The clamp of a `vpl` render, with its bound if one was given (else derived from the scene:
/// [`default_geometry_clamp`], [`default_contribution_clamp`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Clamp {
    None,
    Geometry(Option<f32>),
    Contribution(Option<f32>),
}

/// Options of point lights (the `vpl` integrator).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointOptions {
    pub emission: VplEmission,
    pub clamp: Clamp,
    /// Kollig–Keller compensation of a geometry clamp.
    pub compensate: bool,
    /// Exponent β of progressive clamp relaxation; `None` keeps the bound fixed.
    pub clamp_growth: Option<f32>,
}

/// Options of virtual spherical lights (the `vsl` integrator).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SphereOptions {
    pub radius: RadiusRule,
    /// Most cone-integral samples per strategy and light.
    pub max_samples: u32,
    /// Shrink the radii per pass (docs/algorithms.md §5.9).
    pub progressive: bool,
}

/// Points or spheres, each with its own options.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LightModel {
    Points(PointOptions),
    Spheres(SphereOptions),
}

/// Settings of a multi-pass VPL or VSL render.
#[derive(Clone, Debug)]
pub struct VplRenderConfig {
    pub tracer: LightTracer,
    pub model: LightModel,
    pub max_depth: i32,
    pub hide_emitters: bool,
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

/// Largest VPL bounce that can contribute under `max_depth` (a VPL at bounce k completes paths of
/// at least k + 2 segments).
pub fn max_bounce_for_depth(max_depth: i32) -> u32 {
    if max_depth < 0 {
        256
    } else {
        (max_depth - 2).max(0) as u32
    }
}

/// Default geometry-clamp bound: pairs closer than a tenth of the scene's bounding radius R are
/// clamped, b = 1 / (0.1 R)² (pbrt-v2's fixed 10 assumes R ≈ 3).
pub fn default_geometry_clamp(scene: &Scene) -> f32 {
    let r = scene.bounding_sphere.1;
    1.0 / (0.1 * r).powi(2)
}

/// Default contribution-clamp bound: ten times the mean radiance a VPL would add if the scene's
/// power were spread evenly over its surfaces, L̄ = Φ / (π A), shared among `n_paths` paths.
pub fn default_contribution_clamp(scene: &Scene, n_paths: u32) -> f32 {
    let area: f32 = scene.shapes.iter().map(|s| s.geometry.area()).sum();
    let power = render::math::luminance(scene.emitters.total_power());
    10.0 * power / (std::f32::consts::PI * area.max(1e-12)) / n_paths.max(1) as f32
}

impl VplRenderConfig {
    /// Reads the parameters of `vpl` (`spheres` false) or `vsl` (true); `max_depth` and
    /// `hide_emitters` are the scene's (or the command line's). Unknown parameters are left for
    /// [`Params::finish`].
    pub fn from_params(
        p: &Params,
        spheres: bool,
        max_depth: i32,
        hide_emitters: bool,
    ) -> Result<Self, ParamError> {
        let n_paths = p.integer("vpls", 1024, 1)?;
        let model = if spheres {
            LightModel::Spheres(sphere_options(p)?)
        } else {
            LightModel::Points(point_options(p)?)
        };
        let gather = match p.choice("gather", &["brute", "mrcs"], "brute")? {
            "mrcs" => {
                let d = MrcsConfig::default();
                let columns = p.integer("columns", d.columns, 1)?;
                let gather = Gather::Mrcs(MrcsConfig {
                    rows: p.integer("rows", d.rows, 1)?,
                    columns,
                    unseen_rows: p.integer("unseen_rows", d.unseen_rows, 0)?,
                    slice_columns: p.integer("slice_columns", d.slice_columns, 0)?,
                    slice_tolerance: p
                        .number_in("slice_tolerance", (0.0, f32::INFINITY), false)?
                        .unwrap_or(d.slice_tolerance),
                    slice_probes: p.integer("slice_probes", d.slice_probes, 0)?,
                    slice_held_out: p.boolean("slice_held_out", d.slice_held_out)?,
                    ..d
                });
                if let LightModel::Points(PointOptions {
                    compensate: true, ..
                }) = model
                {
                    return Err(p.error_at(
                        "compensate",
                        "compensation does not combine with gather = mrcs (its gather rays sum every light again); use gather = brute",
                    ));
                }
                gather
            }
            _ => {
                for name in [
                    "rows",
                    "columns",
                    "unseen_rows",
                    "slice_columns",
                    "slice_tolerance",
                    "slice_probes",
                    "slice_held_out",
                ] {
                    if p.contains(name) {
                        return Err(p.error_at(
                            name,
                            "rows, columns, unseen_rows and slice_* are options of gather = mrcs",
                        ));
                    }
                }
                Gather::Brute
            }
        };
        let gather_fraction = p
            .number_in("gather_fraction", (0.0, 1.0), true)?
            .unwrap_or(1.0);
        Ok(VplRenderConfig {
            tracer: LightTracer {
                n_paths,
                max_bounce: max_bounce_for_depth(max_depth),
            },
            model,
            max_depth,
            hide_emitters,
            gather,
            gather_fraction,
        })
    }
}

/// `vpl`'s own options: emission, clamp and its bound, progressive growth, compensation.
fn point_options(p: &Params) -> Result<PointOptions, ParamError> {
    let emission = match p.choice("emission", &["full", "diffuse"], "full")? {
        "diffuse" => VplEmission::DiffuseOnly,
        _ => VplEmission::Full,
    };
    let value = p.positive("clamp_value")?;
    let clamp = match p.choice("clamp", &["none", "geometry", "contribution"], "none")? {
        "geometry" => Clamp::Geometry(value),
        "contribution" => Clamp::Contribution(value),
        _ => {
            if value.is_some() {
                return Err(p.error_at(
                    "clamp_value",
                    "a clamp bound needs clamp = geometry or contribution",
                ));
            }
            Clamp::None
        }
    };
    let progressive = p.boolean("progressive", false)?;
    let beta = p.positive("clamp_growth")?;
    if beta.is_some() && !progressive {
        return Err(p.error_at(
            "clamp_growth",
            "clamp_growth is the exponent of progressive clamping; add progressive",
        ));
    }
    let compensate = p.boolean("compensate", false)?;
    if compensate && !matches!(clamp, Clamp::Geometry(_)) {
        return Err(p.error_at(
            "compensate",
            "compensation recovers what a geometry clamp removes; use it with clamp = geometry",
        ));
    }
    Ok(PointOptions {
        emission,
        clamp,
        compensate,
        clamp_growth: progressive.then_some(beta.unwrap_or(2.0 / 3.0)),
    })
}

/// `vsl`'s own options: radius rule, sample cap, progressive radii.
fn sphere_options(p: &Params) -> Result<SphereOptions, ParamError> {
    // The point-light baselines do not apply: say why rather than "not a parameter".
    for name in [
        "emission",
        "clamp",
        "clamp_value",
        "clamp_growth",
        "compensate",
    ] {
        if p.is_given(name) {
            return Err(p.error_at(
                name,
                "virtual spherical lights always emit with the full BSDF and are never clamped or compensated (that is integrator vpl)",
            ));
        }
    }
    let radius = match p.choice("radius", &["knn", "global"], "knn")? {
        "global" => {
            for name in ["knn", "radius_scale"] {
                if p.contains(name) {
                    return Err(
                        p.error_at(name, "knn and radius_scale are options of radius = knn")
                    );
                }
            }
            RadiusRule::Global {
                fraction: p.positive("radius_fraction")?.unwrap_or(0.05),
            }
        }
        _ => {
            if p.contains("radius_fraction") {
                return Err(p.error_at(
                    "radius_fraction",
                    "radius_fraction is an option of radius = global",
                ));
            }
            RadiusRule::Knn {
                k: p.integer("knn", 10, 1)?,
                scale: p.positive("radius_scale")?.unwrap_or(1.0),
            }
        }
    };
    Ok(SphereOptions {
        radius,
        max_samples: p.integer("vsl_samples", 64, 1)?,
        progressive: p.boolean("progressive", false)?,
    })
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

/// The passes of a `vpl` or `vsl` render: pass t traces VPL set t and gathers it at `spp`
/// camera samples per pixel; each pass's image is one unit of the mean.
pub struct VplPasses<'a> {
    scene: &'a Scene,
    config: VplRenderConfig,
    /// The clamp with its bound resolved against the scene.
    clamp: ClampMode,
    seed: u64,
    spp: u32,
    /// What MRCS did over the passes so far (all zero for [`Gather::Brute`]).
    pub mrcs: MrcsStats,
}

impl<'a> VplPasses<'a> {
    pub fn new(scene: &'a Scene, config: &VplRenderConfig, seed: u64, spp: u32) -> Self {
        let clamp =
            match config.model {
                LightModel::Points(o) => match o.clamp {
                    Clamp::None => ClampMode::None,
                    Clamp::Geometry(b) => {
                        ClampMode::Geometry(b.unwrap_or_else(|| default_geometry_clamp(scene)))
                    }
                    Clamp::Contribution(b) => ClampMode::Contribution(b.unwrap_or_else(|| {
                        default_contribution_clamp(scene, config.tracer.n_paths)
                    })),
                },
                LightModel::Spheres(_) => ClampMode::None,
            };
        Self {
            scene,
            config: config.clone(),
            clamp,
            seed,
            spp: spp.max(1),
            mrcs: MrcsStats::default(),
        }
    }
}

impl PassSource for VplPasses<'_> {
    fn pass_spp(&self) -> u32 {
        self.spp
    }

    fn render_pass(
        &mut self,
        t: u32,
        sums: &mut PixelSums,
        progress: &(dyn Fn(u64) + Sync),
        stop: Stop,
    ) -> Option<PassResult> {
        let (scene, config) = (self.scene, &self.config);
        let (width, height) = (sums.width, sums.height);
        let vpls = trace_vpls(scene, &config.tracer, self.seed, t as u64);
        // VSL radii for this set, shrunk per pass when progressive.
        let radius: Vec<f32> = match config.model {
            LightModel::Points(_) => Vec::new(),
            LightModel::Spheres(o) => {
                let shrink = if o.progressive {
                    progressive_radius_scale(t)
                } else {
                    1.0
                };
                radii(&vpls.position, o.radius, scene.bounding_sphere.1)
                    .into_iter()
                    .map(|r| r * shrink)
                    .collect()
            }
        };
        let lights = match config.model {
            LightModel::Points(o) => LightShape::Points(PointLights {
                emission: o.emission,
                clamp: clamp_for_pass(self.clamp, o.clamp_growth, t),
                compensate: o.compensate,
            }),
            LightModel::Spheres(o) => LightShape::Spheres(SphereLights {
                radius: &radius,
                max_samples: o.max_samples,
            }),
        };
        let integrator = VplIntegrator {
            vpls: &vpls,
            lights,
            max_depth: config.max_depth,
            hide_emitters: config.hide_emitters,
            light_scale: None,
            gather_fraction: config.gather_fraction,
        };
        let pass_seed = mix64(self.seed ^ mix64(t as u64));
        let mut pass = PixelSums::new(width, height);
        let mut counters = render::integrator::RayCounters::default();
        // With MRCS the pass gathers only the scaled representatives of this set.
        let reduced = match config.gather {
            Gather::Brute => None,
            Gather::Mrcs(mrcs_config) => Some(reduce_lights(
                scene,
                &integrator,
                &radius,
                &mrcs_config,
                (width, height),
                pass_seed,
            )),
        };
        let columns = reduced.as_ref().map(|r| r.integrator(&integrator));
        let gathered: &dyn Integrator = match &columns {
            Some(c) => c,
            None => &integrator,
        };
        let t0 = Instant::now();
        let result = SamplePasses {
            scene,
            integrator: gathered,
            seed: pass_seed,
            pass_spp: self.spp,
            spp: self.spp,
            spp_limit: None,
        }
        .render_pass(1, &mut pass, progress, stop)?;
        if let Some(reduced) = reduced {
            let mut stats = reduced.stats;
            stats.columns_s = t0.elapsed().as_secs_f64();
            counters.add(&stats.row_counters);
            self.mrcs.add(&stats);
        }
        counters.add(&result.counters);
        sums.add_image(&pass.image());
        Some(PassResult {
            counters,
            spp: self.spp,
        })
    }
}

/// The passes' image and counters, and what MRCS did (all zero for [`Gather::Brute`]).
#[derive(Clone, Debug)]
pub struct PassesOutput {
    pub output: render::integrator::RenderOutput,
    pub mrcs: MrcsStats,
}

/// Renders `passes` passes of `settings.spp` camera samples per pixel each through the driver,
/// calling `on_pass(t, sums)` after each: a whole render, for tests and benchmarks.
pub fn render_passes(
    scene: &Scene,
    config: &VplRenderConfig,
    settings: &render::integrator::RenderSettings,
    passes: u32,
    on_pass: &mut dyn FnMut(u32, &PixelSums),
) -> PassesOutput {
    let mut source = VplPasses::new(scene, config, settings.seed, settings.spp);
    let out = render::integrator::driver::run_passes(
        &mut source,
        (settings.width, settings.height),
        render::integrator::driver::PassPlan {
            passes: Some(passes),
            time: None,
        },
        &std::sync::atomic::AtomicBool::new(false),
        &|_| {},
        on_pass,
    );
    PassesOutput {
        output: render::integrator::RenderOutput {
            image: out.image,
            counters: out.counters,
            spp_done: out.spp_done,
        },
        mrcs: source.mrcs,
    }
}
