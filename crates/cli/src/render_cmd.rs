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
    /// Do not draw the progress bar.
    #[arg(long)]
    quiet: bool,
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

    let kind = match &args.integrator {
        Some(k) => k.clone(),
        None => {
            let k = desc.integrator.kind.clone();
            if is_supported(&k) {
                k
            } else {
                eprintln!(
                    "warning: {}: integrator '{k}' is not supported; rendering with 'path' (supported: path)",
                    args.scene.display()
                );
                "path".into()
            }
        }
    };
    if !is_supported(&kind) {
        bail!("unknown integrator '{kind}' (supported: path)");
    }
    let max_depth = args.max_depth.unwrap_or(desc.integrator.max_depth);
    let tracer = PathTracer {
        max_depth,
        rr_depth: desc.integrator.rr_depth,
        hide_emitters: desc.integrator.hide_emitters,
    };

    let t1 = Instant::now();
    let scene = Scene::build(desc);
    let build_s = t1.elapsed().as_secs_f64();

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

    let bar = if args.quiet {
        ProgressBar::hidden()
    } else {
        let b = ProgressBar::with_draw_target(
            Some(width as u64 * height as u64 * spp as u64),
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
    let integrator: &dyn Integrator = &tracer;
    let t2 = Instant::now();
    let out = integrator::render(
        &scene,
        integrator,
        &settings,
        &|done, _| bar.set_position(done),
        &cancel,
    );
    let render_s = t2.elapsed().as_secs_f64();
    bar.finish_and_clear();

    if out.spp_done == 0 {
        bail!("interrupted before any sample was completed; nothing written");
    }
    image_io::write_image(&output, &out.image)?;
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
    if let Some(path) = &args.stats {
        let stats = serde_json::json!({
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
        std::fs::write(path, serde_json::to_string_pretty(&stats)? + "\n")
            .with_context(|| format!("{}: writing stats", path.display()))?;
    }
    Ok(())
}

fn is_supported(kind: &str) -> bool {
    kind == "path"
}

/// Fails early, before any rendering, when the output cannot be written.
fn check_writable(output: &Path) -> Result<()> {
    let dir = match output.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    if !dir.is_dir() {
        bail!("{}: output directory does not exist", dir.display());
    }
    let probe = dir.join(format!(".manylight-write-test-{}", std::process::id()));
    std::fs::write(&probe, b"")
        .with_context(|| format!("{}: output directory is not writable", dir.display()))?;
    let _ = std::fs::remove_file(&probe);
    Ok(())
}
