//! `manylight render SCENE`: load, configure the integrator, render its passes with a progress
//! bar ([`render::integrator::driver`]), write the image with its provenance.

mod flags;
pub(crate) mod report;

use crate::integrators;
use crate::output::{check_free_space, check_writable, largest_image_bytes, variance_path};
use anyhow::{Context, Result, bail};
use clap::Args;
use clap::builder::{PossibleValue, PossibleValuesParser};
use flags::IntegratorFlags;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use manylight::session::{self, RenderRequest};
use render::image_io::{self, ImageFormat};
use render::scene::Scene;
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

/// `--integrator`'s values, each with what it is, from [`integrators::INTEGRATORS`].
fn integrator_values() -> PossibleValuesParser {
    PossibleValuesParser::new(
        integrators::INTEGRATORS
            .iter()
            .map(|i| PossibleValue::new(i.name).help(i.about)),
    )
}

#[derive(Args)]
pub struct RenderArgs {
    /// Scene file (Mitsuba XML).
    scene: PathBuf,
    /// Output image; the extension picks the format (.exr linear float, .png sRGB 8-bit).
    /// Default: the scene's file name with .exr, in the current directory.
    #[arg(short = 'o', long = "output")]
    output: Option<PathBuf>,
    /// Integrator. Default: the scene file's, if manylight has it (else `path`, with a warning).
    #[arg(long, value_parser = integrator_values())]
    integrator: Option<String>,
    /// Samples per pixel of the image (default: the scene's sampler sample_count for `path`,
    /// one per pass for `vpl` and `vsl`).
    #[arg(long)]
    spp: Option<u32>,
    /// Render the samples in this many passes (`vpl`, `vsl`: each pass a fresh set of virtual
    /// lights; `path`: batches of the same samples, default ⌈spp/16⌉).
    #[arg(long)]
    passes: Option<String>,
    /// Stop after this many seconds of rendering (or when --spp/--passes are done, if given)
    /// and write the image; without --spp and --passes, passes repeat until then.
    #[arg(long, visible_alias = "time-limit", value_name = "SECONDS")]
    time: Option<f64>,
    /// Also write the image every K passes (atomically), so a killed render leaves the last.
    #[arg(long, value_name = "K")]
    checkpoint: Option<u32>,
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
    /// Render on a Ray cluster (at ADDRESS; without one, a local cluster of all cores): runs
    /// `python3 -m manylight.distributed` with the same arguments, so it needs the Python
    /// package (`pip install ./python ray`). Writes the image only (no --checkpoint, --stats,
    /// --variance).
    #[arg(long, value_name = "ADDRESS", num_args = 0..=1, default_missing_value = "")]
    ray: Option<String>,
    #[command(flatten)]
    integrator_flags: IntegratorFlags,
}

pub fn run(args: RenderArgs) -> Result<()> {
    if let Some(address) = &args.ray {
        return run_on_ray(address);
    }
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
    session::check_time(args.time)?;
    if args.checkpoint == Some(0) {
        bail!("--checkpoint must be at least 1 (every K passes)");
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
    // `--passes` is read with the integrator's parameters.
    let request = RenderRequest {
        integrator: args.integrator.clone(),
        spp: args.spp,
        passes: args.passes.clone(),
        time: args.time,
        seed: args.seed,
        width: args.width,
        height: args.height,
        max_depth: args.max_depth,
        overrides: args.integrator_flags.overrides(),
    };
    let (width, height) = session::apply_film(&mut desc, &request)?;
    let files = if args.variance { 2 } else { 1 };
    check_free_space(&output, files * largest_image_bytes(&output, width, height))?;

    // The integrator and its parameters, all checked before the scene is built.
    let plan = session::plan(&desc, &args.scene, &request, &mut |w| eprintln!("{w}"))?;
    let (kind, configured, size) = (&plan.kind, &plan.configured, plan.size);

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
            eprintln!("\ninterrupted: writing the image of the completed passes");
        });
    }
    let bar = progress_bar(args.quiet);
    let passes_requested = size.passes;
    // The image with its provenance: completed passes, samples per pixel, whether cut short.
    let write_with_metadata = |image: &render::film::Image, passes_done: u32, spp_done: u32| {
        let requested = passes_requested.map_or("unbounded".to_string(), |p| p.to_string());
        let metadata = [
            ("manylight.integrator", kind.clone()),
            ("manylight.seed", args.seed.to_string()),
            ("manylight.passes", passes_done.to_string()),
            ("manylight.passesRequested", requested),
            ("manylight.spp", spp_done.to_string()),
            (
                "manylight.interrupted",
                cancel.load(Ordering::SeqCst).to_string(),
            ),
        ];
        image_io::write_image_with_metadata(&output, image, &metadata)
    };

    let checkpoint = args.checkpoint.unwrap_or(0);
    let (out, extras) = session::render(
        &plan,
        &scene,
        &cancel,
        &|f| bar.set_position((f * 1000.0) as u64),
        &mut |t, sums| {
            let spp = session::sums_spp(configured, sums.count, size.pass_spp);
            if checkpoint > 0
                && t.is_multiple_of(checkpoint)
                && size.passes.is_none_or(|p| t < p)
                && let Err(e) = write_with_metadata(&sums.image(), t, spp)
            {
                eprintln!("warning: checkpoint after pass {t}: {e}");
            }
        },
    );
    bar.finish_and_clear();

    if out.passes_done == 0 {
        bail!("interrupted before any pass was completed; nothing written");
    }
    write_with_metadata(&out.image, out.passes_done, out.spp_done)?;
    if args.variance {
        let mut var = render::film::Image::new(width, height);
        var.pixels = out.image.variance.clone();
        image_io::write_image(&variance_path(&output), &var)?;
    }
    report::summary(&report::Summary {
        output: &output,
        scene: &args.scene,
        kind,
        seed: args.seed,
        out: &out,
        size,
        time: args.time,
        load_s,
        build_s,
        extras,
        stats: args.stats.as_deref(),
    })
}

/// `manylight render … --ray [ADDRESS]`: the same arguments, less `--ray`, to
/// `python3 -m manylight.distributed` (with `--address ADDRESS` when one is given).
fn run_on_ray(address: &str) -> Result<()> {
    let mut forwarded = Vec::new();
    let mut args = std::env::args_os().skip_while(|a| a != "render").skip(1);
    while let Some(a) = args.next() {
        let text = a.to_string_lossy();
        if text == "--ray" {
            if !address.is_empty() {
                args.next(); // the address, given as its own argument
            }
        } else if !text.starts_with("--ray=") {
            forwarded.push(a);
        }
    }
    for unsupported in ["--checkpoint", "--stats", "--variance", "--threads"] {
        if forwarded
            .iter()
            .any(|a| a.to_string_lossy().split('=').next() == Some(unsupported))
        {
            bail!("{unsupported} is not available with --ray");
        }
    }
    let python = std::env::var_os("MANYLIGHT_PYTHON").unwrap_or_else(|| "python3".into());
    let mut cmd = std::process::Command::new(&python);
    cmd.args(["-m", "manylight.distributed"]).args(&forwarded);
    if !address.is_empty() {
        cmd.args(["--address", address]);
    }
    let status = cmd.status().with_context(|| {
        format!(
            "--ray runs `{} -m manylight.distributed` (install the Python package: pip install ./python ray)",
            python.to_string_lossy()
        )
    })?;
    if !status.success() {
        // It has said why; its status is ours.
        std::process::exit(status.code().unwrap_or(1));
    }
    Ok(())
}

/// A bar of 1000 steps (the driver reports the fraction done), or none with `--quiet`.
fn progress_bar(quiet: bool) -> ProgressBar {
    if quiet {
        return ProgressBar::hidden();
    }
    let b = ProgressBar::with_draw_target(Some(1000), ProgressDrawTarget::stderr());
    b.set_style(
        ProgressStyle::with_template(
            "{spinner} [{elapsed_precise}] [{wide_bar}] {percent:>3}% ETA {eta}",
        )
        .expect("static template")
        .progress_chars("=> "),
    );
    b
}
