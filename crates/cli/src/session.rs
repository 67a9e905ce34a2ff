//! One render as `manylight render` does it, shared by the CLI and the Python package: the film
//! size, the integrator and its parameters (checked before anything expensive), then the passes.
//! The same request, scene and seed give the same image whoever calls.
//!
//! [`render_passes`] renders a chosen subset of the passes and returns their raw per-pixel sums,
//! so that sums of disjoint subsets (distributed workers) add up to the whole render's sums.

use crate::integrators::{self, Common, Configured, Extras, PassSize, Source};
use anyhow::{Result, bail};
use render::integrator::RayCounters;
use render::integrator::driver::{
    DriverOutput, PassPlan, PassResult, PassSource, PixelSums, Stop, run_passes,
};
use render::integrator::params::Param;
use render::scene::{Scene, SceneDescription};
use std::path::Path;
use std::sync::atomic::AtomicBool;

/// Largest film accepted (pixels), far above any real use; guards against absurd input.
pub const MAX_PIXELS: u64 = 1 << 28;

/// The integrator options every caller accepts: property names (the CLI's flags with dashes),
/// and whether the option is a switch (`--progressive`) rather than a value.
pub const INTEGRATOR_OPTIONS: &[(&str, bool)] = &[
    ("vpls", false),
    ("gather_fraction", false),
    ("gather", false),
    ("rows", false),
    ("columns", false),
    ("unseen_rows", false),
    ("slice_columns", false),
    ("slice_tolerance", false),
    ("slice_probes", false),
    ("slice_held_out", true),
    ("progressive", true),
    ("emission", false),
    ("clamp", false),
    ("clamp_value", false),
    ("clamp_growth", false),
    ("compensate", true),
    ("radius", false),
    ("knn", false),
    ("radius_scale", false),
    ("radius_fraction", false),
    ("vsl_samples", false),
    ("connections", false),
    ("light_paths", false),
    ("merge", false),
    ("merge_radius", false),
];

/// What to render, as `manylight render`'s options say it.
#[derive(Clone, Debug, Default)]
pub struct RenderRequest {
    /// `--integrator`; `None`: the scene file's if known, else `path` with a warning.
    pub integrator: Option<String>,
    /// `--spp`: samples per pixel of the image.
    pub spp: Option<u32>,
    /// `--passes`, as text (read and checked like every parameter).
    pub passes: Option<String>,
    /// `--time`: seconds of rendering.
    pub time: Option<f64>,
    pub seed: u64,
    pub width: Option<u32>,
    pub height: Option<u32>,
    pub max_depth: Option<i32>,
    /// Integrator property overrides, each with its origin (`--vpls`): see [`flag`].
    pub overrides: Vec<Param>,
}

/// Property `name` set by its flag (origin `--name-with-dashes`).
pub fn flag(name: &str, value: &str) -> Param {
    Param {
        name: name.to_string(),
        value: value.to_string(),
        origin: format!("--{}", name.replace('_', "-")),
    }
}

/// Rejects a time budget that is not a positive number of seconds.
pub fn check_time(time: Option<f64>) -> Result<()> {
    if let Some(t) = time
        && !(t > 0.0 && t.is_finite())
    {
        bail!("--time must be a positive number of seconds, got {t}");
    }
    Ok(())
}

/// Applies `--width`/`--height` to the film and bounds its size; returns (width, height).
pub fn apply_film(desc: &mut SceneDescription, request: &RenderRequest) -> Result<(u32, u32)> {
    if let Some(w) = request.width {
        desc.film.width = w;
    }
    if let Some(h) = request.height {
        desc.film.height = h;
    }
    let (width, height) = (desc.film.width, desc.film.height);
    if width == 0 || height == 0 || width as u64 * height as u64 > MAX_PIXELS {
        bail!("film size {width}×{height} is out of range (1 to {MAX_PIXELS} pixels)");
    }
    Ok((width, height))
}

/// A render's integrator, parameters and passes, all checked.
#[derive(Clone, Debug)]
pub struct Plan {
    pub kind: String,
    pub configured: Configured,
    pub size: PassSize,
    pub width: u32,
    pub height: u32,
    pub seed: u64,
    pub time: Option<f64>,
}

/// Chooses the integrator and reads its parameters (the film already sized by [`apply_film`]).
/// `warn` gets each warning (one line, located).
pub fn plan(
    desc: &SceneDescription,
    scene_path: &Path,
    request: &RenderRequest,
    warn: &mut dyn FnMut(String),
) -> Result<Plan> {
    let kind = match &request.integrator {
        Some(k) => k.clone(),
        None if integrators::is_known(&desc.integrator.kind) => desc.integrator.kind.clone(),
        None => {
            warn(format!(
                "warning: {}: integrator '{}' is not supported; rendering with 'path' (supported: {})",
                located(&desc.integrator.location, scene_path),
                desc.integrator.kind,
                integrators::names()
            ));
            "path".into()
        }
    };
    let mut overrides = request.overrides.clone();
    if let Some(p) = &request.passes {
        overrides.push(flag("passes", p));
    }
    let params = integrators::params_for(&kind, &desc.integrator, overrides);
    let passes = params.get::<u32>("passes", "an integer ≥ 1")?;
    let mut common = Common::of(&desc.integrator);
    if let Some(d) = request.max_depth {
        common.max_depth = d;
    }
    let configured = integrators::configure(&kind, &params, common)?;
    let size = integrators::pass_size(
        &configured,
        request.spp,
        passes,
        desc.spp,
        request.time.is_some(),
    )
    .map_err(anyhow::Error::msg)?;
    Ok(Plan {
        kind,
        configured,
        size,
        width: desc.film.width,
        height: desc.film.height,
        seed: request.seed,
        time: request.time,
    })
}

/// [`check_time`], [`apply_film`] and [`plan`] in one: what a caller without output files does.
pub fn prepare(
    desc: &mut SceneDescription,
    scene_path: &Path,
    request: &RenderRequest,
    warn: &mut dyn FnMut(String),
) -> Result<Plan> {
    check_time(request.time)?;
    apply_film(desc, request)?;
    plan(desc, scene_path, request, warn)
}

/// Renders the passes of `plan` through the driver. `progress(fraction)` as tiles finish,
/// `on_pass(t, sums)` after each pass. Returns the driver's output and what the integrator
/// reports beyond it (MRCS's and `mis`'s statistics).
pub fn render(
    plan: &Plan,
    scene: &Scene,
    cancel: &AtomicBool,
    progress: &(dyn Fn(f64) + Sync),
    on_pass: &mut dyn FnMut(u32, &PixelSums),
) -> (DriverOutput, Extras) {
    let mut source = Source::new(&plan.configured, scene, plan.seed, plan.size, plan.time);
    let out = run_passes(
        source.as_dyn(),
        (plan.width, plan.height),
        PassPlan {
            passes: plan.size.passes,
            time: plan.time,
        },
        cancel,
        progress,
        on_pass,
    );
    (out, source.extras())
}

/// The raw sums of some passes of a render.
#[derive(Clone, Debug)]
pub struct PartialSums {
    pub sums: PixelSums,
    /// The passes rendered, in the order given (a prefix of it, under a time budget or cancel).
    pub passes: Vec<u32>,
    pub spp_done: u32,
    pub counters: RayCounters,
    pub seconds: f64,
}

/// Renders passes `passes` (1-based indices of the whole render's passes, any subset, each once)
/// of `plan`, in that order, under the plan's time budget (a pass starts only if it fits, as in
/// the driver), and returns their sums: the sums of disjoint subsets add up to those of the
/// render of all of them.
pub fn render_passes(
    plan: &Plan,
    scene: &Scene,
    passes: &[u32],
    cancel: &AtomicBool,
    progress: &(dyn Fn(f64) + Sync),
) -> Result<PartialSums> {
    let mut seen = std::collections::HashSet::new();
    for &t in passes {
        if t == 0 || plan.size.passes.is_some_and(|p| t > p) || !seen.insert(t) {
            let range = plan
                .size
                .passes
                .map_or("1 or more".to_string(), |p| format!("1 to {p}"));
            bail!("pass {t} is not one of the render's passes ({range}, each once)");
        }
    }
    let mut source = Source::new(&plan.configured, scene, plan.seed, plan.size, plan.time);
    let mut chosen = Chosen {
        inner: source.as_dyn(),
        passes,
    };
    let out = run_passes(
        &mut chosen,
        (plan.width, plan.height),
        PassPlan {
            passes: Some(passes.len() as u32),
            time: plan.time,
        },
        cancel,
        progress,
        &mut |_, _| {},
    );
    Ok(PartialSums {
        sums: out.sums,
        passes: passes[..out.passes_done as usize].to_vec(),
        spp_done: out.spp_done,
        counters: out.counters,
        seconds: out.seconds,
    })
}

/// The passes of a source at the indices `passes` (pass t of this source is `passes[t − 1]`).
struct Chosen<'a, 'b> {
    inner: &'a mut dyn PassSource,
    passes: &'b [u32],
}

impl PassSource for Chosen<'_, '_> {
    fn pass_spp(&self) -> u32 {
        self.inner.pass_spp()
    }

    fn render_pass(
        &mut self,
        t: u32,
        sums: &mut PixelSums,
        progress: &(dyn Fn(u64) + Sync),
        stop: Stop,
    ) -> Option<PassResult> {
        self.inner
            .render_pass(self.passes[t as usize - 1], sums, progress, stop)
    }
}

/// Samples per pixel in sums of `count` units: samples for `path`, passes of `pass_spp` for the
/// virtual-light integrators and `mis`.
pub fn sums_spp(configured: &Configured, count: u64, pass_spp: u32) -> u32 {
    match configured {
        Configured::Path(_) => count as u32,
        Configured::VirtualLights(_) | Configured::Mis(_) => count as u32 * pass_spp,
    }
}

/// `location` (file:line:col), or the scene file when the element has none.
pub fn located(location: &str, scene: &Path) -> String {
    if location.is_empty() {
        scene.display().to_string()
    } else {
        location.to_string()
    }
}
