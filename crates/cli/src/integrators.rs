//! The integrators manylight runs, in one table: to add one, add its row to [`INTEGRATORS`], its
//! variant to [`Configured`] (reading its parameters with `render::integrator::params`), and its
//! pass source to [`Source`].
//!
//! An integrator's parameters are the scene file's `<integrator>` properties (when the file names
//! the same integrator) overridden by command-line flags (`--vpls 64` is the property `vpls`);
//! each integrator reads what it accepts, and anything left over is an error at its origin.
//! Mitsuba 3's Monte Carlo properties (`max_depth`, `rr_depth`, `hide_emitters`) are read by the
//! scene loader for every integrator.

use render::integrator::driver::{PassSource, SamplePasses};
use render::integrator::params::{Param, ParamError, Params};
use render::integrator::{Integrator, PathTracer};
use render::scene::{IntegratorDesc, Scene};
use virtual_lights::mis::{MisConfig, MisPasses, MisStats, PilotCost};
use virtual_lights::mrcs::MrcsStats;
use virtual_lights::passes::{VplPasses, VplRenderConfig};

/// One integrator: its name and what it is, for `--help` and error messages.
pub struct IntegratorInfo {
    pub name: &'static str,
    pub about: &'static str,
}

/// Every integrator, in the order `--help` lists them.
pub const INTEGRATORS: &[IntegratorInfo] = &[
    IntegratorInfo {
        name: "path",
        about: "unidirectional path tracing with next-event estimation and MIS (Mitsuba 3's `path`)",
    },
    IntegratorInfo {
        name: "vpl",
        about: "instant radiosity: virtual point lights from light tracing, with clamping, diffuse-only emission, compensation",
    },
    IntegratorInfo {
        name: "vsl",
        about: "virtual spherical lights (Hašan et al. 2009): the VPLs spread over spheres, never clamped",
    },
    IntegratorInfo {
        name: "mis",
        about: "path tracing with light-vertex-cache connections as extra strategies, weighted by MIS; the mix chosen by a pilot",
    },
];

/// The names of [`INTEGRATORS`], comma-separated.
pub fn names() -> String {
    INTEGRATORS
        .iter()
        .map(|i| i.name)
        .collect::<Vec<_>>()
        .join(", ")
}

pub fn is_known(name: &str) -> bool {
    INTEGRATORS.iter().any(|i| i.name == name)
}

/// An integrator with its parameters read and checked.
#[derive(Clone, Debug)]
pub enum Configured {
    Path(PathTracer),
    /// `vpl` and `vsl` (the config's light model says which).
    VirtualLights(VplRenderConfig),
    Mis(MisConfig),
}

/// The Monte Carlo settings every integrator shares (the scene's, or the command line's).
#[derive(Clone, Copy, Debug)]
pub struct Common {
    pub max_depth: i32,
    pub rr_depth: i32,
    pub hide_emitters: bool,
}

impl Common {
    pub fn of(desc: &IntegratorDesc) -> Self {
        Self {
            max_depth: desc.max_depth,
            rr_depth: desc.rr_depth,
            hide_emitters: desc.hide_emitters,
        }
    }
}

/// The parameters `kind` gets: the file's properties if the file names `kind`, then `overrides`.
pub fn params_for(kind: &str, desc: &IntegratorDesc, overrides: Vec<Param>) -> Params {
    let mut entries = if desc.kind == kind {
        desc.properties.clone()
    } else {
        Vec::new()
    };
    entries.extend(overrides);
    Params::new(kind, entries)
}

/// Reads integrator `kind`'s parameters; every parameter must be one it accepts.
pub fn configure(kind: &str, p: &Params, common: Common) -> Result<Configured, ParamError> {
    let configured = match kind {
        "path" => Configured::Path(PathTracer {
            max_depth: common.max_depth,
            rr_depth: common.rr_depth,
            hide_emitters: common.hide_emitters,
        }),
        "vpl" | "vsl" => Configured::VirtualLights(VplRenderConfig::from_params(
            p,
            kind == "vsl",
            common.max_depth,
            common.hide_emitters,
        )?),
        "mis" => Configured::Mis(MisConfig::from_params(
            p,
            common.max_depth,
            common.rr_depth,
            common.hide_emitters,
        )?),
        other => {
            return Err(ParamError(format!(
                "unknown integrator '{other}' (supported: {})",
                names()
            )));
        }
    };
    p.finish()?;
    Ok(configured)
}

/// How a render's samples are cut into passes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PassSize {
    /// Camera samples per pixel of one pass.
    pub pass_spp: u32,
    /// The image's samples per pixel (the last path pass may be shorter); `None`: no limit.
    pub spp_limit: Option<u32>,
    /// Passes to render; `None`: until the time budget is spent.
    pub passes: Option<u32>,
}

/// Samples per pixel of one `path` pass when `--passes` does not say (progress, Ctrl-C and
/// checkpoints act between passes).
const PATH_PASS_SPP: u32 = 16;

/// The passes for `--spp N` (the image's samples per pixel), `--passes P` and whether a time
/// budget is set. A pass has N/P samples; without a budget the render stops after P passes (N
/// samples), with one it stops when the time is spent or after the N or P asked for.
///
/// - `path`: N defaults to the scene's sample count (no limit with a budget), P to ⌈N/16⌉; a
///   pass is a batch of the pixel's sample sequence, so P changes the image only by rounding.
/// - `vpl`, `vsl`, `mis`: each pass is a fresh light set; N and P default to each other (1
///   sample per pass), and N must be a multiple of P.
pub fn pass_size(
    configured: &Configured,
    spp: Option<u32>,
    passes: Option<u32>,
    scene_spp: u32,
    timed: bool,
) -> Result<PassSize, String> {
    if spp == Some(0) {
        return Err("--spp must be at least 1".into());
    }
    if passes == Some(0) {
        return Err("--passes must be at least 1".into());
    }
    match configured {
        Configured::Path(_) => {
            let limit = spp.or((!timed).then_some(scene_spp.max(1)));
            let pass_spp = match (limit, passes) {
                (Some(n), Some(p)) => n.div_ceil(p),
                (Some(n), None) => n.min(PATH_PASS_SPP),
                (None, _) => PATH_PASS_SPP,
            };
            Ok(PassSize {
                pass_spp,
                spp_limit: limit,
                passes: limit.map(|n| n.div_ceil(pass_spp)).or(passes),
            })
        }
        Configured::VirtualLights(_) | Configured::Mis(_) => {
            let (pass_spp, count) = match (spp, passes) {
                (Some(n), Some(p)) if n % p != 0 => {
                    return Err(format!(
                        "--spp {n} is not a multiple of --passes {p} (each pass of a virtual-light render has the same number of samples)"
                    ));
                }
                (Some(n), Some(p)) => (n / p, Some(p)),
                (Some(n), None) => (n, Some(1)),
                (None, Some(p)) => (1, Some(p)),
                (None, None) => (1, (!timed).then_some(1)),
            };
            Ok(PassSize {
                pass_spp,
                spp_limit: None,
                passes: count,
            })
        }
    }
}

/// The passes of one render of a configured integrator.
pub enum Source<'a> {
    Samples(SamplePasses<'a>),
    VirtualLights(VplPasses<'a>),
    Mis(MisPasses<'a>),
}

impl<'a> Source<'a> {
    /// The passes of `configured`; `time` is the render's time budget, if it has one (the `mis`
    /// pilot then measures cost in seconds rather than in rays, and takes a share of it).
    pub fn new(
        configured: &'a Configured,
        scene: &'a Scene,
        seed: u64,
        size: PassSize,
        time: Option<f64>,
    ) -> Self {
        match configured {
            Configured::Path(tracer) => Source::Samples(SamplePasses {
                scene,
                integrator: tracer as &dyn Integrator,
                seed,
                pass_spp: size.pass_spp,
                spp: size.spp_limit.unwrap_or(u32::MAX),
                spp_limit: size.spp_limit,
            }),
            Configured::VirtualLights(config) => {
                Source::VirtualLights(VplPasses::new(scene, config, seed, size.pass_spp))
            }
            Configured::Mis(config) => {
                let cost = match time {
                    Some(budget) => PilotCost::Seconds { budget },
                    None => PilotCost::Rays,
                };
                Source::Mis(MisPasses::new(scene, config, seed, size.pass_spp, cost))
            }
        }
    }

    pub fn as_dyn(&mut self) -> &mut dyn PassSource {
        match self {
            Source::Samples(s) => s,
            Source::VirtualLights(v) => v,
            Source::Mis(m) => m,
        }
    }

    /// What matrix row-column sampling did, if it was used.
    pub fn mrcs(&self) -> Option<MrcsStats> {
        match self {
            Source::VirtualLights(v) if v.mrcs.passes > 0 => Some(v.mrcs),
            _ => None,
        }
    }

    /// What the `mis` integrator chose and did.
    pub fn mis(&self) -> Option<MisStats> {
        match self {
            Source::Mis(m) => Some(m.stats.clone()),
            _ => None,
        }
    }

    /// Both of the above.
    pub fn extras(&self) -> Extras {
        Extras {
            mrcs: self.mrcs(),
            mis: self.mis(),
        }
    }
}

/// What an integrator reports beyond the image and the ray counts.
#[derive(Clone, Debug, Default)]
pub struct Extras {
    pub mrcs: Option<MrcsStats>,
    pub mis: Option<MisStats>,
}
