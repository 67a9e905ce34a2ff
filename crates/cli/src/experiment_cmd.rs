//! `manylight experiment SCENE --reference REF --methods path,vpl:emission=diffuse,vsl --time T`:
//! the equal-time comparison of the VSL paper's figures. Each method renders the scene for the
//! same wall-clock budget T (rendering only; loading and BVH building are shared and not
//! counted), in increments — batches of camera samples for `path` (1, 1, 2, 4, … spp), passes
//! with fresh light sets for `vpl` and `vsl` — and after every increment the running image is
//! measured against the reference (relMSE). The report (`metrics::report`) shows the final
//! images beside the reference with error maps, the metrics table with times, and relMSE
//! against time as an SVG plot.
//!
//! Methods are separated by commas; a method's options follow a colon as `name=value` items,
//! also comma-separated (`vpl:emission=diffuse,clamp=geometry`), named as the `render` flags
//! with `_` or `-` (`vpls`, `clamp_value`, `radius_fraction`, …), a bare name meaning `true`
//! (`vpl:progressive`), plus `spp` (camera samples per pixel per pass, default 1) and
//! `max_depth`. Every method starts from the same seed.

use crate::compare_cmd::{options, read};
use crate::render_cmd::{VplArgs, vpl_config};
use anyhow::{Context, Result, bail};
use clap::Args;
use metrics::pixel::pixel_means;
use metrics::report::{ErrorSeries, ReportImage, ReportInput, ReportOptions};
use render::film::Image;
use render::integrator::{self, PathTracer, RenderSettings};
use render::math::Rgb;
use render::sampling::rng::mix64;
use render::scene::Scene;
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;
use std::time::Instant;
use virtual_lights::passes::render_vpl_passes;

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

/// Option names a method accepts (besides the integrator's own `max_depth`).
const METHOD_OPTIONS: &[&str] = &[
    "spp",
    "max_depth",
    "vpls",
    "emission",
    "clamp",
    "clamp_value",
    "progressive",
    "clamp_growth",
    "compensate",
    "radius",
    "knn",
    "radius_scale",
    "radius_fraction",
    "vsl_samples",
    "gather",
    "rows",
    "columns",
    "gather_fraction",
];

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
            None if matches!(item, "path" | "vpl" | "vsl") || methods.is_empty() => {
                (Some(item), None)
            }
            None => (None, Some(item)),
        };
        if let Some(kind) = kind {
            if !matches!(kind, "path" | "vpl" | "vsl") {
                bail!("--methods: unknown method '{kind}' (expected path, vpl or vsl)");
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
            if !METHOD_OPTIONS.contains(&name.as_str()) {
                bail!(
                    "--methods: unknown option '{name}' for {} (accepted: {})",
                    m.kind,
                    METHOD_OPTIONS.join(", ")
                );
            }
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
    increments: u32,
}

fn relmse(image: &Image, reference: &Image) -> f64 {
    pixel_means(image, reference).relmse
}

fn option<T: std::str::FromStr>(m: &Method, name: &str) -> Result<Option<T>> {
    match m.options.iter().find(|(k, _)| k == name) {
        None => Ok(None),
        Some((_, v)) => v
            .parse()
            .map(Some)
            .map_err(|_| anyhow::anyhow!("{}: option '{name}': cannot parse '{v}'", m.label)),
    }
}

/// `path`: batches of 1, 1, 2, 4, … spp (independent seeds), averaged, until the next batch
/// would end past the budget.
fn run_path(
    scene: &Scene,
    tracer: &PathTracer,
    reference: &Image,
    seed: u64,
    budget: f64,
) -> Outcome {
    let (w, h) = (reference.width, reference.height);
    let mut sum = vec![[0.0f64; 3]; (w * h) as usize];
    let mut spp_total = 0u32;
    let mut series = Vec::new();
    let mut image = Image::new(w, h);
    let start = Instant::now();
    let mut batch = 1u32;
    let mut increments = 0u32;
    loop {
        let settings = RenderSettings {
            width: w,
            height: h,
            spp: batch,
            seed: mix64(seed ^ mix64(increments as u64 + 1)),
            spp_per_pass: batch,
        };
        let out = integrator::render(
            scene,
            tracer,
            &settings,
            &|_, _| {},
            &AtomicBool::new(false),
        );
        for (s, p) in sum.iter_mut().zip(&out.image.pixels) {
            for c in 0..3 {
                s[c] += p[c] as f64 * batch as f64;
            }
        }
        spp_total += batch;
        increments += 1;
        for (px, s) in image.pixels.iter_mut().zip(&sum) {
            let n = spp_total as f64;
            *px = Rgb::new((s[0] / n) as f32, (s[1] / n) as f32, (s[2] / n) as f32);
        }
        let elapsed = start.elapsed().as_secs_f64();
        series.push((elapsed, relmse(&image, reference)));
        let per_spp = elapsed / spp_total as f64;
        let next = if increments == 1 { 1 } else { batch * 2 };
        if elapsed + per_spp * next as f64 > budget {
            break;
        }
        batch = next;
    }
    Outcome {
        image,
        seconds: start.elapsed().as_secs_f64(),
        series,
        increments,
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
    let integrator_desc = desc.integrator.clone();
    let scene = Scene::build(desc);
    if let Some(dir) = &args.images {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("{}: cannot create the image folder", dir.display()))?;
    }

    let mut outcomes = Vec::new();
    for m in &methods {
        let max_depth = option(m, "max_depth")?.unwrap_or(integrator_desc.max_depth);
        eprintln!("{}: rendering for {} s", m.label, args.time);
        let outcome = match m.kind.as_str() {
            "path" => {
                let tracer = PathTracer {
                    max_depth,
                    rr_depth: integrator_desc.rr_depth,
                    hide_emitters: integrator_desc.hide_emitters,
                };
                run_path(&scene, &tracer, &reference, args.seed, args.time)
            }
            kind => {
                let mut config = vpl_config(
                    &VplArgs::default(),
                    &m.options,
                    &scene,
                    max_depth,
                    integrator_desc.hide_emitters,
                    kind == "vsl",
                )
                .with_context(|| m.label.clone())?;
                config.passes = u32::MAX;
                let spp = option::<u32>(m, "spp")?.unwrap_or(1).max(1);
                let settings = RenderSettings {
                    width: reference.width,
                    height: reference.height,
                    spp,
                    seed: args.seed,
                    spp_per_pass: spp,
                };
                let start = Instant::now();
                let mut series = Vec::new();
                let budget = args.time;
                let mut keep_going = |t: u32| {
                    let elapsed = start.elapsed().as_secs_f64();
                    let mean = if t > 1 { elapsed / (t - 1) as f64 } else { 0.0 };
                    t == 1 || elapsed + mean <= budget
                };
                let mut on_pass = |_t: u32, image: &Image| {
                    series.push((start.elapsed().as_secs_f64(), relmse(image, &reference)));
                };
                let out = render_vpl_passes(
                    &scene,
                    &config,
                    &settings,
                    &|_, _| {},
                    &AtomicBool::new(false),
                    &mut keep_going,
                    &mut on_pass,
                );
                let increments = out.output.spp_done / spp;
                Outcome {
                    image: out.output.image,
                    seconds: start.elapsed().as_secs_f64(),
                    series,
                    increments,
                }
            }
        };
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
            "{}: equal time, {} s per method",
            scene_name(&args.scene),
            args.time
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
                "{}×{} pixels, seed {}, {} s of rendering per method (loading and BVH building excluded)",
                reference.width, reference.height, args.seed, args.time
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
        "method", "seconds", "increments", "relMSE"
    );
    for ((m, o), metrics) in methods.iter().zip(&outcomes).zip(&report.metrics) {
        println!(
            "{:<40} {:>8.2} {:>10} {:>12.5}",
            m.label, o.seconds, o.increments, metrics.means.relmse
        );
    }
    println!("report written to {}", output.display());
    Ok(())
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
        assert!(parse_methods("vpl:colour=red").is_err());
        assert!(parse_methods("emission=full").is_err());
        assert!(parse_methods("").is_err());
    }
}
