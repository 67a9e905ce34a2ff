//! `manylight render SCENE`: load, build, render with a progress bar, write the image.

use anyhow::{Context, Result, bail};
use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use render::image_io::{self, ImageFormat};
use render::integrator::{self, Integrator, PathTracer, RenderSettings};
use render::scene::Scene;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;
use virtual_lights::light_tracer::LightTracer;
use virtual_lights::mrcs::{MrcsConfig, MrcsStats};
use virtual_lights::passes::{
    Gather, VplRenderConfig, VslConfig, max_bounce_for_depth, render_vpl_passes,
};
use virtual_lights::radius::RadiusRule;
use virtual_lights::{ClampMode, VplEmission};

#[derive(Args)]
pub struct RenderArgs {
    /// Scene file (Mitsuba XML).
    scene: PathBuf,
    /// Output image; the extension picks the format (.exr linear float, .png sRGB 8-bit).
    /// Default: the scene's file name with .exr, in the current directory.
    #[arg(short = 'o', long = "output")]
    output: Option<PathBuf>,
    /// Integrator: `path`. Default: the scene file's, if supported.
    #[arg(long)]
    integrator: Option<String>,
    /// Samples per pixel (default: the scene's sampler sample_count).
    #[arg(long)]
    spp: Option<u32>,
    /// Film width in pixels (the field of view is kept).
    #[arg(long)]
    width: Option<u32>,
    /// Film height in pixels (the field of view is kept).
    #[arg(long)]
    height: Option<u32>,
    /// Define or override a scene parameter (`<default name=...>`), e.g. -D resx=256.
    #[arg(short = 'D', value_parser = crate::parse_define)]
    define: Vec<(String, String)>,
    /// Seed of the random sequences; the image is a function of scene, settings and seed.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Worker threads (default: all cores). The image does not depend on it.
    #[arg(long)]
    threads: Option<usize>,
    /// Longest path in segments (−1 unbounded; 1 = emitters only). Default: the scene's.
    #[arg(long, allow_hyphen_values = true)]
    max_depth: Option<i32>,
    /// Write timings and counters as JSON to this file.
    #[arg(long)]
    stats: Option<PathBuf>,
    /// Also write the per-pixel variance of the mean as OUT.var.exr (as Mitsuba references
    /// carry), for block tests against a reference.
    #[arg(long)]
    variance: bool,
    /// Do not draw the progress bar.
    #[arg(long)]
    quiet: bool,
    #[command(flatten)]
    vpl: VplArgs,
}

/// Options of the `vpl` integrator (also readable from `<integrator type="vpl">` properties of
/// the same names with underscores: `vpls`, `emission`, `clamp`, `clamp_value`, `passes`, …).
#[derive(Args, Clone, Default)]
pub struct VplArgs {
    /// vpl: light paths traced per pass (default 1024).
    #[arg(long)]
    vpls: Option<u32>,
    /// vpl: VPL emission, `full` BSDF or `diffuse` part only (default full).
    #[arg(long)]
    emission: Option<String>,
    /// vpl: clamping, `none`, `geometry` or `contribution` (default none).
    #[arg(long)]
    clamp: Option<String>,
    /// vpl: clamp bound B (default derived from the scene size, see README).
    #[arg(long)]
    clamp_value: Option<f32>,
    /// vpl: independent passes, each with a fresh VPL set, averaged (default 1).
    #[arg(long)]
    passes: Option<u32>,
    /// vpl: relax the clamp per pass, B_t = B_0 · t^β.
    #[arg(long)]
    progressive: bool,
    /// vpl: β of --progressive (default 2/3).
    #[arg(long)]
    clamp_growth: Option<f32>,
    /// vpl: stop after the last pass that fits in this many seconds, and write the image.
    #[arg(long)]
    time_limit: Option<f64>,
    /// Also write the image every K passes (path: a pass is up to 16 samples per pixel).
    #[arg(long)]
    checkpoint: Option<u32>,
    /// vpl: recover the energy the geometry clamp removes (Kollig–Keller bias compensation).
    #[arg(long)]
    compensate: bool,
    /// vsl: radius rule, `knn` (scale × distance to the k-th nearest VPL) or `global`
    /// (fraction × scene radius) (default knn).
    #[arg(long)]
    radius: Option<String>,
    /// vsl: k of --radius knn (default 10).
    #[arg(long)]
    knn: Option<u32>,
    /// vsl: scale s of --radius knn (default 1).
    #[arg(long)]
    radius_scale: Option<f32>,
    /// vsl: fraction p of the scene's bounding radius for --radius global (default 0.05).
    #[arg(long)]
    radius_fraction: Option<f32>,
    /// vsl: most cone-integral samples per strategy and light (default 64).
    #[arg(long)]
    vsl_samples: Option<u32>,
    /// vpl, vsl: how lights are summed at each pixel, `brute` (every light) or `mrcs` (matrix
    /// row-column sampling: one scaled representative per cluster of lights) (default brute).
    #[arg(long)]
    gather: Option<String>,
    /// mrcs: sampled rows (pixels) per pass, rounded to a grid over the image (default 256).
    #[arg(long)]
    rows: Option<u32>,
    /// mrcs: clusters, i.e. representative lights gathered at every pixel (default 1024).
    #[arg(long)]
    columns: Option<u32>,
    /// vpl, vsl: fraction of each pixel's camera samples that gather the virtual lights, evenly
    /// spread and weighted by its inverse (unbiased); direct light is computed at every sample,
    /// so more --spp at a lower fraction buys anti-aliasing and direct light cheaply (default 1).
    #[arg(long)]
    gather_fraction: Option<f32>,
}

/// Largest film accepted (pixels), far above any real use; guards against absurd input.
const MAX_PIXELS: u64 = 1 << 28;

pub fn run(args: RenderArgs) -> Result<()> {
    let output = args.output.clone().unwrap_or_else(|| {
        let stem = args
            .scene
            .file_stem()
            .map(|s| s.to_os_string())
            .unwrap_or_else(|| "render".into());
        PathBuf::from(stem).with_extension("exr")
    });
    if ImageFormat::from_path(&output).is_none() {
        bail!(
            "{}: unsupported output format (use .exr or .png)",
            output.display()
        );
    }
    check_writable(&output)?;
    if let Some(n) = args.threads {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n.max(1))
            .build_global()
            .context("configuring worker threads")?;
    }

    let t0 = Instant::now();
    let options = scene::LoadOptions {
        defines: args.define.clone(),
    };
    let mut desc = scene::load_file(&args.scene, &options)?;
    let load_s = t0.elapsed().as_secs_f64();
    for w in &desc.warnings {
        eprintln!("{w}");
    }
    if let Some(w) = args.width {
        desc.film.width = w;
    }
    if let Some(h) = args.height {
        desc.film.height = h;
    }
    let (width, height) = (desc.film.width, desc.film.height);
    if width == 0 || height == 0 || width as u64 * height as u64 > MAX_PIXELS {
        bail!("film size {width}×{height} is out of range (1 to {MAX_PIXELS} pixels)");
    }
    let spp = args.spp.unwrap_or(desc.spp).max(1);
    let files = if args.variance { 2 } else { 1 };
    check_free_space(&output, files * largest_image_bytes(&output, width, height))?;

    let kind = match &args.integrator {
        Some(k) => k.clone(),
        None => {
            let k = desc.integrator.kind.clone();
            if is_supported(&k) {
                k
            } else {
                eprintln!(
                    "warning: {}: integrator '{k}' is not supported; rendering with 'path' (supported: path, vpl)",
                    args.scene.display()
                );
                "path".into()
            }
        }
    };
    if !is_supported(&kind) {
        bail!("unknown integrator '{kind}' (supported: path, vpl, vsl)");
    }
    let max_depth = args.max_depth.unwrap_or(desc.integrator.max_depth);
    let tracer = PathTracer {
        max_depth,
        rr_depth: desc.integrator.rr_depth,
        hide_emitters: desc.integrator.hide_emitters,
    };
    let file_props = if desc.integrator.kind == kind {
        desc.integrator.properties.clone()
    } else {
        Vec::new()
    };
    let hide_emitters = desc.integrator.hide_emitters;

    let t1 = Instant::now();
    let scene = Scene::build(desc);
    let build_s = t1.elapsed().as_secs_f64();
    let vpl_config = if kind == "vpl" || kind == "vsl" {
        Some(vpl_config(
            &args.vpl,
            &file_props,
            &scene,
            max_depth,
            hide_emitters,
            kind == "vsl",
        )?)
    } else {
        None
    };
    // For `vpl`, --spp counts camera samples per pixel per pass (default 1).
    let spp = if vpl_config.is_some() {
        args.spp.unwrap_or(1).max(1)
    } else {
        spp
    };

    let cancel = Arc::new(AtomicBool::new(false));
    {
        let cancel = cancel.clone();
        // A second signal stops at once, without writing.
        let _ = ctrlc::set_handler(move || {
            if cancel.swap(true, Ordering::SeqCst) {
                eprintln!("\nsecond interrupt: exiting without writing");
                std::process::exit(130);
            }
            eprintln!("\ninterrupted: finishing the pass under way, then writing the image");
        });
    }

    let passes = vpl_config.as_ref().map_or(1, |c| c.passes);
    let bar = if args.quiet {
        ProgressBar::hidden()
    } else {
        let b = ProgressBar::with_draw_target(
            Some(width as u64 * height as u64 * spp as u64 * passes as u64),
            ProgressDrawTarget::stderr(),
        );
        b.set_style(
            ProgressStyle::with_template(
                "{spinner} [{elapsed_precise}] [{wide_bar}] {percent:>3}% ETA {eta}",
            )
            .expect("static template")
            .progress_chars("=> "),
        );
        b
    };
    let settings = RenderSettings {
        width,
        height,
        spp,
        seed: args.seed,
        spp_per_pass: spp.min(16),
    };
    let t2 = Instant::now();
    let mut mrcs_stats: Option<MrcsStats> = None;
    let checkpoint = args.vpl.checkpoint.unwrap_or(0);
    let passes_requested = match &vpl_config {
        None => spp.div_ceil(settings.spp_per_pass),
        Some(c) => c.passes,
    };
    // The image with its provenance: completed passes, samples per pixel, whether cut short.
    let write_with_metadata = |image: &render::film::Image, passes_done: u32, spp_done: u32| {
        let metadata = [
            ("manylight.integrator", kind.clone()),
            ("manylight.seed", args.seed.to_string()),
            ("manylight.passes", passes_done.to_string()),
            ("manylight.passesRequested", passes_requested.to_string()),
            ("manylight.spp", spp_done.to_string()),
            (
                "manylight.interrupted",
                cancel.load(Ordering::SeqCst).to_string(),
            ),
        ];
        image_io::write_image_with_metadata(&output, image, &metadata)
    };
    let out = match &vpl_config {
        None => {
            let integrator: &dyn Integrator = &tracer;
            let per_pass = settings.spp_per_pass;
            let mut on_pass = |spp_done: u32, image: integrator::PartialImage| {
                let t = spp_done.div_ceil(per_pass);
                if checkpoint > 0
                    && t.is_multiple_of(checkpoint)
                    && spp_done < spp
                    && let Err(e) = write_with_metadata(&image(), t, spp_done)
                {
                    eprintln!("warning: checkpoint after pass {t}: {e}");
                }
            };
            integrator::render_with_passes(
                &scene,
                integrator,
                &settings,
                &|done, _| bar.set_position(done),
                &cancel,
                &mut on_pass,
            )
        }
        Some(config) => {
            let time_limit = args.vpl.time_limit;
            let mut keep_going = |t: u32| {
                // Start pass t only if, at the mean pass time so far, it ends within the limit.
                let Some(limit) = time_limit else { return true };
                let elapsed = t2.elapsed().as_secs_f64();
                let mean = if t > 1 { elapsed / (t - 1) as f64 } else { 0.0 };
                t == 1 || elapsed + mean <= limit
            };
            let mut on_pass = |t: u32, image: &render::film::Image| {
                if checkpoint > 0
                    && t.is_multiple_of(checkpoint)
                    && t < config.passes
                    && let Err(e) = write_with_metadata(image, t, t * spp)
                {
                    eprintln!("warning: checkpoint after pass {t}: {e}");
                }
            };
            let passes = render_vpl_passes(
                &scene,
                config,
                &settings,
                &|done, _| bar.set_position(done),
                &cancel,
                &mut keep_going,
                &mut on_pass,
            );
            if let Gather::Mrcs(_) = config.gather {
                mrcs_stats = Some(passes.mrcs);
            }
            passes.output
        }
    };
    let render_s = t2.elapsed().as_secs_f64();
    bar.finish_and_clear();

    if out.spp_done == 0 {
        bail!("interrupted before any sample was completed; nothing written");
    }
    let passes_done = match &vpl_config {
        None => out.spp_done.div_ceil(settings.spp_per_pass),
        Some(_) => out.spp_done / spp,
    };
    write_with_metadata(&out.image, passes_done, out.spp_done)?;
    if args.variance {
        let path = variance_path(&output);
        let mut var = render::film::Image::new(width, height);
        var.pixels = out.image.variance.clone();
        image_io::write_image(&path, &var)?;
    }
    let samples = width as u64 * height as u64 * out.spp_done as u64;
    let rays = out.counters.rays();
    eprintln!(
        "{}: {}×{} at {} spp in {:.2} s ({:.3} M samples/s, {:.2} M rays/s){}",
        output.display(),
        width,
        height,
        out.spp_done,
        render_s,
        samples as f64 / render_s / 1e6,
        rays as f64 / render_s / 1e6,
        if out.spp_done < spp {
            " — interrupted, partial"
        } else {
            ""
        }
    );
    if out.counters.dropped_nonfinite > 0 {
        eprintln!(
            "warning: dropped {} non-finite samples",
            out.counters.dropped_nonfinite
        );
    }
    if let Some(m) = &mrcs_stats {
        eprintln!(
            "mrcs: {} rows and {} columns per pass, {} pass(es); {} of {} lights seen by no row (left out); rows {:.2} s, clustering {:.2} s, columns {:.2} s; reduced matrix {:.1} MB",
            m.rows,
            m.columns,
            m.passes,
            m.unseen_lights,
            m.lights,
            m.rows_s,
            m.cluster_s,
            m.columns_s,
            m.matrix_bytes as f64 / 1e6
        );
    }
    if let Some(path) = &args.stats {
        let mut stats = serde_json::json!({
            "scene": args.scene.display().to_string(),
            "output": output.display().to_string(),
            "integrator": kind,
            "load_s": load_s,
            "build_s": build_s,
            "render_s": render_s,
            "width": width,
            "height": height,
            "spp": out.spp_done,
            "spp_requested": spp,
            "seed": args.seed,
            "threads": rayon::current_num_threads(),
            "rays": rays,
            "closest_rays": out.counters.closest,
            "shadow_rays": out.counters.shadow,
            "samples_per_s": samples as f64 / render_s,
            "dropped_nonfinite": out.counters.dropped_nonfinite,
        });
        if let Some(m) = &mrcs_stats {
            stats["mrcs"] = serde_json::json!({
                "passes": m.passes,
                "rows": m.rows,
                "columns": m.columns,
                "lights": m.lights,
                "unseen_lights": m.unseen_lights,
                "rows_s": m.rows_s,
                "cluster_s": m.cluster_s,
                "columns_s": m.columns_s,
                "matrix_bytes": m.matrix_bytes,
                "row_rays": m.row_counters.rays(),
            });
        }
        std::fs::write(path, serde_json::to_string_pretty(&stats)? + "\n")
            .with_context(|| format!("{}: writing stats", path.display()))?;
    }
    Ok(())
}

/// `out.exr` → `out.var.exr`.
fn variance_path(output: &Path) -> PathBuf {
    let stem = output
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    output.with_file_name(format!("{stem}.var.exr"))
}

fn is_supported(kind: &str) -> bool {
    matches!(kind, "path" | "vpl" | "vsl")
}

/// Reads a `vpl` option from the command line, else from the scene file's integrator properties.
fn option<T: std::str::FromStr>(
    cli: Option<T>,
    props: &[(String, String)],
    name: &str,
) -> Result<Option<T>> {
    if cli.is_some() {
        return Ok(cli);
    }
    match props.iter().find(|(k, _)| k == name) {
        None => Ok(None),
        Some((_, v)) => match v.parse::<T>() {
            Ok(x) => Ok(Some(x)),
            Err(_) => bail!("integrator property '{name}': cannot parse '{v}'"),
        },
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

pub(crate) fn vpl_config(
    a: &VplArgs,
    props: &[(String, String)],
    scene: &Scene,
    max_depth: i32,
    hide_emitters: bool,
    spheres: bool,
) -> Result<VplRenderConfig> {
    let n_paths = option(a.vpls, props, "vpls")?.unwrap_or(1024);
    let passes = option(a.passes, props, "passes")?.unwrap_or(1).max(1);
    let emission = match option(a.emission.clone(), props, "emission")?
        .as_deref()
        .unwrap_or("full")
    {
        "full" => VplEmission::Full,
        "diffuse" => VplEmission::DiffuseOnly,
        other => bail!("--emission: unknown value '{other}' (expected full or diffuse)"),
    };
    let value = option(a.clamp_value, props, "clamp_value")?;
    let clamp = match option(a.clamp.clone(), props, "clamp")?
        .as_deref()
        .unwrap_or("none")
    {
        "none" => ClampMode::None,
        "geometry" => ClampMode::Geometry(value.unwrap_or_else(|| default_geometry_clamp(scene))),
        "contribution" => ClampMode::Contribution(
            value.unwrap_or_else(|| default_contribution_clamp(scene, n_paths)),
        ),
        other => {
            bail!("--clamp: unknown value '{other}' (expected none, geometry or contribution)")
        }
    };
    if let Some(b) = value
        && !(b > 0.0)
    {
        bail!("--clamp-value must be positive, got {b}");
    }
    let progressive_flag =
        a.progressive || option(None::<bool>, props, "progressive")?.unwrap_or(false);
    let beta = option(a.clamp_growth, props, "clamp_growth")?.unwrap_or(2.0 / 3.0);
    let compensate = a.compensate || option(None::<bool>, props, "compensate")?.unwrap_or(false);
    if compensate && !matches!(clamp, ClampMode::Geometry(_)) {
        bail!("--compensate recovers what a geometry clamp removes; use it with --clamp geometry");
    }
    let spheres = if spheres {
        if emission != VplEmission::Full || clamp != ClampMode::None || compensate {
            bail!(
                "vsl: virtual spherical lights always emit with the full BSDF and are never clamped; drop --emission, --clamp and --compensate"
            );
        }
        Some(vsl_config(a, props)?)
    } else {
        None
    };
    let gather = match option(a.gather.clone(), props, "gather")?
        .as_deref()
        .unwrap_or("brute")
    {
        "brute" => Gather::Brute,
        "mrcs" => {
            let d = MrcsConfig::default();
            let rows = option(a.rows, props, "rows")?.unwrap_or(d.rows);
            let columns = option(a.columns, props, "columns")?.unwrap_or(d.columns);
            if rows == 0 || columns == 0 {
                bail!("--rows and --columns must be at least 1, got {rows} and {columns}");
            }
            if compensate {
                bail!(
                    "--gather mrcs does not combine with --compensate (its gather rays sum every light again); use --gather brute"
                );
            }
            Gather::Mrcs(MrcsConfig { rows, columns })
        }
        other => bail!("--gather: unknown value '{other}' (expected brute or mrcs)"),
    };
    if gather == Gather::Brute && (a.rows.is_some() || a.columns.is_some()) {
        bail!("--rows and --columns are options of --gather mrcs");
    }
    let gather_fraction = option(a.gather_fraction, props, "gather_fraction")?.unwrap_or(1.0);
    if !(gather_fraction > 0.0 && gather_fraction <= 1.0) {
        bail!("--gather-fraction must be in (0, 1], got {gather_fraction}");
    }
    Ok(VplRenderConfig {
        gather,
        tracer: LightTracer {
            n_paths,
            max_bounce: max_bounce_for_depth(max_depth),
        },
        passes,
        emission,
        clamp,
        progressive: progressive_flag.then_some(beta),
        max_depth,
        hide_emitters,
        compensate,
        spheres,
        gather_fraction,
    })
}

/// The `vsl` options: radius rule and sample cap.
fn vsl_config(a: &VplArgs, props: &[(String, String)]) -> Result<VslConfig> {
    let positive = |name: &str, v: f32| -> Result<f32> {
        if v > 0.0 && v.is_finite() {
            Ok(v)
        } else {
            bail!("--{name} must be a positive number, got {v}")
        }
    };
    let radius = match option(a.radius.clone(), props, "radius")?
        .as_deref()
        .unwrap_or("knn")
    {
        "knn" => RadiusRule::Knn {
            k: option(a.knn, props, "knn")?.unwrap_or(10).max(1),
            scale: positive(
                "radius-scale",
                option(a.radius_scale, props, "radius_scale")?.unwrap_or(1.0),
            )?,
        },
        "global" => RadiusRule::Global {
            fraction: positive(
                "radius-fraction",
                option(a.radius_fraction, props, "radius_fraction")?.unwrap_or(0.05),
            )?,
        },
        other => bail!("--radius: unknown value '{other}' (expected knn or global)"),
    };
    let max_samples = option(a.vsl_samples, props, "vsl_samples")?.unwrap_or(64);
    if max_samples == 0 {
        bail!("--vsl-samples must be at least 1");
    }
    Ok(VslConfig {
        radius,
        max_samples,
    })
}

/// An upper bound on the bytes of an image file of w × h pixels: uncompressed 32-bit float RGB
/// for EXR (its compression only ever helps, and incompressible blocks are stored raw), 8-bit
/// RGB for PNG, plus a margin for headers, line offsets and the temporary copy's name.
fn largest_image_bytes(output: &Path, w: u32, h: u32) -> u64 {
    let per_pixel = match ImageFormat::from_path(output) {
        Some(ImageFormat::Png) => 3,
        _ => 12,
    };
    let pixels = w as u64 * h as u64;
    pixels * per_pixel + 16 * h as u64 + (1 << 16)
}

/// Refuses to start a render whose image cannot fit in the free space of the output's file
/// system (a full disk is known before hours of rendering, not after).
fn check_free_space(output: &Path, needed: u64) -> Result<()> {
    let dir = output_dir(output);
    let Some(free) = free_bytes(&dir) else {
        return Ok(()); // Unknown (not a Unix file system): the write will say.
    };
    if free < needed {
        bail!(
            "{}: not enough free space for the image: it may need up to {:.1} MB, {:.1} MB are free",
            dir.display(),
            needed as f64 / 1e6,
            free as f64 / 1e6
        );
    }
    Ok(())
}

/// Bytes available to this user on the file system holding `dir`.
#[cfg(unix)]
fn free_bytes(dir: &Path) -> Option<u64> {
    use std::os::unix::ffi::OsStrExt;
    let c = std::ffi::CString::new(dir.as_os_str().as_bytes()).ok()?;
    // SAFETY: statvfs is plain old data, for which all-zero bytes are a valid value.
    let mut st: libc::statvfs = unsafe { std::mem::zeroed() };
    // SAFETY: `c` is a NUL-terminated path and `st` a properly sized out-parameter.
    if unsafe { libc::statvfs(c.as_ptr(), &mut st) } != 0 {
        return None;
    }
    Some(st.f_bavail as u64 * st.f_frsize as u64)
}

#[cfg(not(unix))]
fn free_bytes(_dir: &Path) -> Option<u64> {
    None
}

/// The directory an output file goes to.
fn output_dir(output: &Path) -> PathBuf {
    match output.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// Fails early, before any rendering, when the output cannot be written.
fn check_writable(output: &Path) -> Result<()> {
    let dir = output_dir(output);
    if !dir.is_dir() {
        bail!("{}: output directory does not exist", dir.display());
    }
    let probe = dir.join(format!(".manylight-write-test-{}", std::process::id()));
    std::fs::write(&probe, b"")
        .with_context(|| format!("{}: output directory is not writable", dir.display()))?;
    let _ = std::fs::remove_file(&probe);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The free-space check reads the real file system: an image larger than any disk is
    /// refused with a one-line message naming the directory, a small one passes.
    #[cfg(unix)]
    #[test]
    fn free_space_is_checked_before_rendering() {
        let out = std::env::temp_dir().join("manylight-free-space.exr");
        let free = free_bytes(&std::env::temp_dir()).expect("statvfs of the temp dir");
        assert!(free > 0);
        check_free_space(&out, 1024).expect("1 KB fits");
        let e = check_free_space(&out, free.saturating_mul(2).max(1 << 50)).unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.contains("not enough free space") && !msg.contains('\n'),
            "{msg}"
        );
        assert!(
            msg.starts_with(&std::env::temp_dir().display().to_string()),
            "{msg}"
        );
    }

    /// The bound holds for the worst case: incompressible (random) pixels, EXR and PNG.
    #[test]
    fn image_size_bound_holds_for_noise() {
        let (w, h) = (64, 32);
        let mut image = render::film::Image::new(w, h);
        let mut rng = render::sampling::Pcg32::new(1, 2);
        for p in &mut image.pixels {
            *p = render::math::Rgb::new(rng.next_f32(), rng.next_f32() * 1e3, rng.next_f32());
        }
        for name in ["noise.exr", "noise.png"] {
            let path =
                std::env::temp_dir().join(format!("manylight-{}-{name}", std::process::id()));
            image_io::write_image(&path, &image).unwrap();
            let size = std::fs::metadata(&path).unwrap().len();
            std::fs::remove_file(&path).ok();
            let bound = largest_image_bytes(&path, w, h);
            assert!(size <= bound, "{name}: {size} bytes over the bound {bound}");
            assert!(
                size * 2 > bound - (1 << 16),
                "{name}: bound {bound} is loose for {size}"
            );
        }
    }
}
