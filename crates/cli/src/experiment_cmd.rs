//! `manylight experiment SCENE --reference REF --methods path,vpl:emission=diffuse,vsl --time T`:
//! the equal-time comparison of the VSL paper's figures. Each method renders the scene for the
//! same wall-clock budget T (rendering only; loading and BVH building are shared and not
//! counted) through the one pass driver (`render::integrator::driver`), in passes — batches of
//! camera samples for `path`, fresh light sets for `vpl` and `vsl` — and after every pass the
//! running image is measured against the reference (relMSE). A pass starts only if it is expected
//! to end within T and is dropped if T runs out during it, except the first, which always runs:
//! each method's seconds are printed and reported beside its error. The report (`metrics::report`) shows the final
//! images beside the reference with error maps, the metrics table with times, and relMSE
//! against time as an SVG plot.
//!
//! Methods are separated by commas; a method's options follow a colon as `name=value` items,
//! also comma-separated (`vpl:emission=diffuse,clamp=geometry`), named as the `render` flags
//! with `_` or `-` (`vpls`, `clamp_value`, `radius_fraction`, …), a bare name meaning `true`
//! (`vpl:progressive`), plus `spp` (camera samples per pixel of each pass, default 1) and
//! `max_depth`. Each integrator checks its own options (`crate::integrators`), and every method
//! is checked before the first renders. Every method starts from the same seed.

use crate::compare_cmd::{options, read};
use crate::integrators::{self, Common, Configured, PassSize, Source};
use anyhow::{Context, Result, bail};
use clap::Args;
use metrics::pixel::pixel_means;
use metrics::report::{ErrorSeries, ReportImage, ReportInput, ReportOptions};
use render::film::Image;
use render::integrator::driver::{PassPlan, run_passes};
use render::integrator::params::Param;
use render::scene::Scene;
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;

#[derive(Args)]
pub struct ExperimentArgs {
    /// Scene file (Mitsuba XML).
    scene: PathBuf,
    /// Reference image (.exr); the film is set to its size.
    #[arg(long, value_name = "REF")]
    reference: PathBuf,
    /// Methods with options: `path,vpl:emission=diffuse,clamp=geometry,vsl:radius=global`.
    #[arg(long, default_value = "path,vpl")]
    methods: String,
    /// Seconds of rendering per method.
    #[arg(long, value_name = "SECONDS")]
    time: f64,
    /// Output HTML report (default: SCENE-experiment.html in the current folder).
    #[arg(short = 'o', long = "output", value_name = "report.html")]
    output: Option<PathBuf>,
    /// Also write each method's final image here (EXR, named after the method).
    #[arg(long, value_name = "DIR")]
    images: Option<PathBuf>,
    /// Override a scene `<default>` (`-D name=value`, repeatable).
    #[arg(short = 'D', long = "define", value_name = "name=value", value_parser = crate::parse_define)]
    define: Vec<(String, String)>,
    /// Seed of every method's random sequences.
    #[arg(long, default_value_t = 0)]
    seed: u64,
}

/// One method: integrator, options, and the label it is reported under.
#[derive(Debug, PartialEq)]
pub struct Method {
    pub label: String,
    pub kind: String,
    pub options: Vec<(String, String)>,
}

/// Splits `path,vpl:emission=diffuse,clamp=geometry,vsl` into methods: an item with `=` and no
/// `:` (or a bare option name after a method with options) continues the previous method.
pub fn parse_methods(spec: &str) -> Result<Vec<Method>> {
    let mut methods: Vec<Method> = Vec::new();
    for item in spec.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let (kind, first) = match item.split_once(':') {
            Some((k, o)) => (Some(k), Some(o)),
            None if item.contains('=') => (None, Some(item)),
            None if integrators::is_known(item) || methods.is_empty() => (Some(item), None),
            None => (None, Some(item)),
        };
        if let Some(kind) = kind {
            if !integrators::is_known(kind) {
                bail!(
                    "--methods: unknown method '{kind}' (expected one of {})",
                    integrators::names()
                );
            }
            methods.push(Method {
                label: kind.to_string(),
                kind: kind.to_string(),
                options: Vec::new(),
            });
        }
        if let Some(opt) = first.filter(|o| !o.is_empty()) {
            let Some(m) = methods.last_mut() else {
                bail!("--methods: option '{opt}' comes before any method");
            };
            let (name, value) = opt.split_once('=').unwrap_or((opt, "true"));
            let name = name.trim().replace('-', "_");
            m.label = if m.options.is_empty() {
                format!("{}:{opt}", m.label)
            } else {
                format!("{},{opt}", m.label)
            };
            m.options.push((name, value.trim().to_string()));
        }
    }
    if methods.is_empty() {
        bail!("--methods: no method given");
    }
    Ok(methods)
}

/// What one method produced: its final image, seconds rendered and the error series.
struct Outcome {
    image: Image,
    seconds: f64,
    series: Vec<(f64, f64)>,
    passes: u32,
}

fn relmse(image: &Image, reference: &Image) -> f64 {
    pixel_means(image, reference).relmse
}

/// A method's integrator with its options checked, and the samples of each of its passes.
struct Plan {
    configured: Configured,
    pass_spp: u32,
}

/// Reads a method's options: `spp` and `max_depth` here, the rest by its integrator, each
/// located as `--methods LABEL`.
fn plan(m: &Method, common: Common) -> Result<Plan> {
    let origin = format!("--methods {}", m.label);
    let mut entries = Vec::new();
    let mut common = common;
    let mut pass_spp = 1;
    for (name, value) in &m.options {
        let number = |what: &str| -> Result<i64> {
            value.parse::<i64>().with_context(|| {
                format!("{origin}: option '{name}': cannot read '{value}' as {what}")
            })
        };
        match name.as_str() {
            "spp" => match number("an integer ≥ 1")? {
                n @ 1..=65536 => pass_spp = n as u32,
                n => bail!("{origin}: option 'spp': {n} is out of range (1 to 65536)"),
            },
            "max_depth" => match number("an integer ≥ −1")? {
                n @ -1..=65536 => common.max_depth = n as i32,
                n => bail!("{origin}: option 'max_depth': {n} is out of range (−1 to 65536)"),
            },
            _ => entries.push(Param {
                name: name.clone(),
                value: value.clone(),
                origin: origin.clone(),
            }),
        }
    }
    let params = render::integrator::params::Params::new(&m.kind, entries);
    let configured = integrators::configure(&m.kind, &params, common)?;
    Ok(Plan {
        configured,
        pass_spp,
    })
}

/// Renders one method for `budget` seconds, measuring the running image after every pass.
fn run_method(scene: &Scene, plan: &Plan, reference: &Image, seed: u64, budget: f64) -> Outcome {
    let size = PassSize {
        pass_spp: plan.pass_spp,
        spp_limit: None,
        passes: None,
    };
    let mut source = Source::new(&plan.configured, scene, seed, size, Some(budget));
    let start = std::time::Instant::now();
    let mut series = Vec::new();
    let out = run_passes(
        source.as_dyn(),
        (reference.width, reference.height),
        PassPlan {
            passes: None,
            time: Some(budget),
        },
        &AtomicBool::new(false),
        &|_| {},
        &mut |_, sums| {
            series.push((
                start.elapsed().as_secs_f64(),
                relmse(&sums.image(), reference),
            ));
        },
    );
    if let Some(m) = source.mis() {
        eprintln!("{}", crate::render_cmd::report::mis_line(&m));
    }
    Outcome {
        image: out.image,
        seconds: out.seconds,
        series,
        passes: out.passes_done,
    }
}

/// A scene's name for titles: its folder's name when the file is the usual `scene.xml`.
fn scene_name(path: &std::path::Path) -> String {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    match path.parent().and_then(|p| p.file_name()) {
        Some(dir) if stem == "scene" => dir.to_string_lossy().into_owned(),
        _ => stem,
    }
}

pub fn run(args: ExperimentArgs) -> Result<()> {
    if !(args.time > 0.0 && args.time.is_finite()) {
        bail!("--time must be a positive number of seconds");
    }
    let methods = parse_methods(&args.methods)?;
    let output = args
        .output
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("{}-experiment.html", scene_name(&args.scene))));
    if !output
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("html"))
    {
        bail!("{}: the report is HTML; use a .html name", output.display());
    }
    crate::output::check_writable(&output)?;
    let reference = read(&args.reference, "reference")?;
    let options_scene = scene::LoadOptions {
        defines: args.define.clone(),
    };
    let mut desc = scene::load_file(&args.scene, &options_scene)?;
    for w in &desc.warnings {
        eprintln!("{w}");
    }
    desc.film.width = reference.width;
    desc.film.height = reference.height;
    // Every method's options are checked before the first one renders.
    let common = Common::of(&desc.integrator);
    let plans = methods
        .iter()
        .map(|m| plan(m, common))
        .collect::<Result<Vec<_>>>()?;
    let scene = Scene::build(desc);
    if let Some(dir) = &args.images {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("{}: cannot create the image folder", dir.display()))?;
    }

    let mut outcomes = Vec::new();
    for (m, plan) in methods.iter().zip(&plans) {
        eprintln!("{}: rendering for {} s", m.label, args.time);
        let outcome = run_method(&scene, plan, &reference, args.seed, args.time);
        if let Some(w) = crate::output::overrun_warning(&m.label, outcome.seconds, args.time) {
            eprintln!("{w}");
        }
        if let Some(dir) = &args.images {
            let name: String = m
                .label
                .chars()
                .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
                .collect();
            render::image_io::write_image(&dir.join(format!("{name}.exr")), &outcome.image)?;
        }
        outcomes.push(outcome);
    }

    let compare = options("auto", None, "aces", false)?;
    let input = ReportInput {
        title: format!(
            "{}: equal time, {} s budget per method ({})",
            scene_name(&args.scene),
            args.time,
            rendered_range(&outcomes)
        ),
        reference: ReportImage {
            label: "reference".into(),
            image: &reference,
            render_time_s: None,
        },
        tests: methods
            .iter()
            .zip(&outcomes)
            .map(|(m, o)| ReportImage {
                label: m.label.clone(),
                image: &o.image,
                render_time_s: Some(o.seconds),
            })
            .collect(),
        series_metric: "relMSE".into(),
        series: methods
            .iter()
            .zip(&outcomes)
            .map(|(m, o)| ErrorSeries {
                label: m.label.clone(),
                points: o.series.clone(),
            })
            .collect(),
        notes: vec![
            format!("scene: {}", args.scene.display()),
            format!("reference: {}", args.reference.display()),
            format!(
                "{}×{} pixels, seed {}, a budget of {} s of rendering per method, {} (loading and BVH building excluded; a method's first pass always runs whole)",
                reference.width,
                reference.height,
                args.seed,
                args.time,
                rendered_range(&outcomes)
            ),
        ],
    };
    let report = metrics::report::build(
        &input,
        &ReportOptions {
            compare,
            ..Default::default()
        },
    )?;
    report.write(&output)?;
    println!(
        "{:<40} {:>8} {:>10} {:>12}",
        "method", "seconds", "passes", "relMSE"
    );
    for ((m, o), metrics) in methods.iter().zip(&outcomes).zip(&report.metrics) {
        println!(
            "{:<40} {:>8.2} {:>10} {:>12.5}",
            m.label, o.seconds, o.passes, metrics.means.relmse
        );
    }
    println!("report written to {}", output.display());
    Ok(())
}

/// "rendered 29.8–30.0 s": the shortest and longest time a method actually rendered.
fn rendered_range(outcomes: &[Outcome]) -> String {
    let lo = outcomes
        .iter()
        .map(|o| o.seconds)
        .fold(f64::INFINITY, f64::min);
    let hi = outcomes.iter().map(|o| o.seconds).fold(0.0, f64::max);
    format!("rendered {lo:.1}–{hi:.1} s")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn methods_with_comma_separated_options() {
        let m =
            parse_methods("path,vpl:emission=diffuse,clamp=geometry,vsl,vpl:progressive").unwrap();
        assert_eq!(m.len(), 4);
        assert_eq!((m[0].kind.as_str(), m[0].options.len()), ("path", 0));
        assert_eq!(m[1].label, "vpl:emission=diffuse,clamp=geometry");
        assert_eq!(
            m[1].options,
            vec![
                ("emission".to_string(), "diffuse".to_string()),
                ("clamp".to_string(), "geometry".to_string())
            ]
        );
        assert_eq!(m[2].kind, "vsl");
        assert_eq!(
            m[3].options,
            vec![("progressive".to_string(), "true".to_string())]
        );
        assert!(parse_methods("pt").is_err());
        assert!(parse_methods("emission=full").is_err());
        assert!(parse_methods("").is_err());
    }

    /// Options are checked by the method's integrator, with the method as their origin.
    #[test]
    fn method_options_are_checked_by_their_integrator() {
        let common = Common {
            max_depth: -1,
            rr_depth: 5,
            hide_emitters: false,
        };
        let check = |spec: &str| plan(&parse_methods(spec).unwrap()[0], common).map(|_| ());
        assert!(check("vsl:vsl_samples=4,spp=16,gather_fraction=0.25").is_ok());
        let e = check("vpl:colour=red").unwrap_err().to_string();
        assert!(
            e.starts_with("--methods vpl:colour=red: integrator 'vpl', property 'colour'")
                && e.contains("vpls"),
            "{e}"
        );
        let e = check("path:vpls=10").unwrap_err().to_string();
        assert!(e.contains("'vpls': not a parameter"), "{e}");
        let e = check("vsl:radius=global,knn=3").unwrap_err().to_string();
        assert!(e.contains("radius = knn"), "{e}");
        assert!(check("vpl:spp=0").is_err());
        assert!(check("vpl:clamp=geometry,clamp_value=-1").is_err());
    }
}
