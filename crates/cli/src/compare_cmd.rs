//! `manylight compare IMAGE REFERENCE`: every metric of a test image against a reference, as a
//! table, one number (`--metric`) or JSON (`--json`), and optionally a false-colour error map.

use anyhow::{Context, Result, bail};
use clap::Args;
use metrics::hdrflip::ToneMapper;
use metrics::pixel::PixelMetric;
use metrics::{CompareOptions, FlipMode, METRIC_NAMES, Metrics};
use render::film::Image;
use std::path::{Path, PathBuf};

/// Arguments of `manylight compare`.
#[derive(Args)]
pub struct CompareArgs {
    /// The image to measure (.exr linear float, .png/.jpg sRGB).
    image: PathBuf,
    /// The reference image, same size.
    reference: PathBuf,
    /// Print only this metric's value: mse, rmse, relmse, smape, psnr, relerr-p999, flip, bias-block, bias-mean.
    #[arg(long)]
    metric: Option<String>,
    /// Print all metrics as JSON.
    #[arg(long, conflicts_with = "metric")]
    json: bool,
    /// Write a false-colour error map with a colour bar and its scale (PNG).
    #[arg(long, value_name = "OUT.png")]
    error_map: Option<PathBuf>,
    /// What the error map shows: flip, relmse, se (squared error), abs, smape.
    #[arg(
        long,
        default_value = "flip",
        requires = "error_map",
        value_name = "NAME"
    )]
    error_metric: String,
    #[command(flatten)]
    flip: FlipArgs,
    /// Per-pixel variance of the test image's mean (from `render --variance`): with
    /// --reference-variance, runs the 8×8 block z-test (significance 0.01, Šidák-corrected) and
    /// exits with status 2 when a block disagrees beyond the noise.
    #[arg(long, value_name = "IMAGE.var.exr", requires = "reference_variance")]
    variance: Option<PathBuf>,
    /// Per-pixel variance of the reference's mean (Mitsuba references ship `ref-WxH.var.exr`).
    #[arg(long, value_name = "REF.var.exr", requires = "variance")]
    reference_variance: Option<PathBuf>,
}

/// True for 8-bit, display-referred formats (LDR-FLIP applies).
fn is_ldr_file(path: &Path) -> bool {
    matches!(
        path.extension()
            .and_then(|e| e.to_str())
            .map(|e| e.to_ascii_lowercase())
            .as_deref(),
        Some("png" | "jpg" | "jpeg")
    )
}

/// Reads an image for comparison, with the role in the error message.
pub(crate) fn read(path: &Path, role: &str) -> Result<Image> {
    render::image_io::read_image(path).with_context(|| format!("cannot read {role} image"))
}

/// Compare options from the shared flags; `ldr_inputs` says whether every input is 8-bit.
/// How FLIP is computed (`compare` and `report`).
#[derive(Args)]
pub struct FlipArgs {
    /// FLIP variant: auto (LDR-FLIP when all inputs are 8-bit images, HDR-FLIP otherwise), ldr, hdr.
    #[arg(long, default_value = "auto")]
    flip: String,
    /// Pixels per degree of visual angle for FLIP [default: 67.02, FLIP's standard monitor].
    #[arg(long)]
    ppd: Option<f32>,
    /// HDR-FLIP tone mapper: aces, hable, reinhard.
    #[arg(long, default_value = "aces")]
    tone_mapper: String,
}

impl FlipArgs {
    /// The comparison options, given whether every input is an 8-bit image.
    pub fn options(&self, ldr_inputs: bool) -> Result<CompareOptions> {
        options(&self.flip, self.ppd, &self.tone_mapper, ldr_inputs)
    }
}

pub(crate) fn options(
    flip: &str,
    ppd: Option<f32>,
    tone_mapper: &str,
    ldr_inputs: bool,
) -> Result<CompareOptions> {
    let flip_mode = match flip.to_ascii_lowercase().as_str() {
        "auto" if ldr_inputs => FlipMode::Ldr,
        "auto" | "hdr" => FlipMode::Hdr,
        "ldr" => FlipMode::Ldr,
        other => bail!("unknown --flip '{other}' (use auto, ldr or hdr)"),
    };
    let tone_mapper = ToneMapper::parse(tone_mapper).with_context(|| {
        format!("unknown --tone-mapper '{tone_mapper}' (use aces, hable or reinhard)")
    })?;
    let mut o = CompareOptions {
        flip_mode,
        tone_mapper,
        ..Default::default()
    };
    if let Some(p) = ppd {
        if !(p.is_finite() && p > 0.0) {
            bail!("--ppd must be a positive number, got {p}");
        }
        o.pixels_per_degree = p;
    }
    Ok(o)
}

/// Runs `manylight compare`: reads both images, prints the metrics, writes the error map.
pub fn run(args: CompareArgs) -> Result<()> {
    if let Some(name) = &args.metric
        && !METRIC_NAMES.contains(&name.to_ascii_lowercase().replace('_', "-").as_str())
    {
        bail!(
            "unknown metric '{name}' (one of: {})",
            METRIC_NAMES.join(", ")
        );
    }
    let map_metric = match &args.error_map {
        Some(out) => {
            if !is_ldr_file(out)
                || !out
                    .extension()
                    .is_some_and(|e| e.eq_ignore_ascii_case("png"))
            {
                bail!(
                    "{}: the error map is written as PNG; use a .png name",
                    out.display()
                );
            }
            Some(PixelMetric::parse(&args.error_metric).with_context(|| {
                format!(
                    "unknown --error-metric '{}' (use flip, relmse, se, abs or smape)",
                    args.error_metric
                )
            })?)
        }
        None => None,
    };
    let test = read(&args.image, "test")?;
    let reference = read(&args.reference, "reference")?;
    let opts = args
        .flip
        .options(is_ldr_file(&args.image) && is_ldr_file(&args.reference))?;
    let c = metrics::compare(&test, &reference, &opts).map_err(|e| {
        anyhow::anyhow!(
            "{} vs {}: {e}",
            args.image.display(),
            args.reference.display()
        )
    })?;
    if let (Some(out), Some(m)) = (&args.error_map, map_metric) {
        let values = if m == PixelMetric::Flip {
            c.flip_map.clone()
        } else {
            metrics::pixel_map(&test, &reference, m, &opts)?
        };
        let max = metrics::errormap::write_error_map(out, &values, test.width, test.height, m)?;
        if args.metric.is_none() && !args.json {
            println!(
                "error map ({}, scale 0 to {}) written to {}",
                m.name(),
                max,
                out.display()
            );
        }
    }
    let block = match (&args.variance, &args.reference_variance) {
        (Some(v), Some(rv)) => {
            let mut with_var = test.clone();
            with_var.variance = read(v, "test variance")?.pixels;
            let ref_var = read(rv, "reference variance")?;
            Some(
                metrics::block_test::block_test(&with_var, &reference, &ref_var, 8)
                    .map_err(|e| anyhow::anyhow!("block test: {e}"))?,
            )
        }
        _ => None,
    };
    let m = &c.metrics;
    if let Some(name) = &args.metric {
        println!("{}", m.get(name).unwrap_or(f64::NAN));
    } else if args.json {
        let mut v = serde_json::to_value(m)?;
        if let Some(o) = v.as_object_mut() {
            o.insert("test".into(), args.image.display().to_string().into());
            o.insert(
                "reference".into(),
                args.reference.display().to_string().into(),
            );
            if let Some(b) = &block {
                o.insert("block_test".into(), serde_json::to_value(b)?);
            }
        }
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        print!("{}", table(m));
        if let Some(b) = &block {
            println!(
                "block test {}: max |z| {:.2} at block {:?} (critical {:.2}, {} blocks × 3 channels); image means differ by {:.3}% ± {:.3}%",
                if b.passed() { "passed" } else { "FAILED" },
                b.max_abs_z,
                (b.worst.0, b.worst.1),
                b.z_critical,
                b.blocks,
                100.0 * b.mean_rel_diff,
                100.0 * b.mean_rel_std_error
            );
        }
    }
    if block.as_ref().is_some_and(|b| !b.passed()) {
        std::process::exit(2);
    }
    Ok(())
}

/// The human-readable table of all metrics.
pub(crate) fn table(m: &Metrics) -> String {
    let flip_detail = match (&m.flip_mode, &m.flip_exposures) {
        (FlipMode::Hdr, Some(e)) => format!(
            "HDR-FLIP, exposures {:.2} to {:.2} in {} steps, {:?}, {:.1} ppd",
            e.start, e.stop, e.count, e.tone_mapper, m.flip_ppd
        ),
        _ => format!("LDR-FLIP, {:.1} ppd", m.flip_ppd),
    };
    let rows = [
        ("MSE", m.means.mse, String::new()),
        ("RMSE", m.means.rmse, String::new()),
        ("relMSE", m.means.relmse, "(x−r)²/(r²+0.01)".into()),
        ("SMAPE", m.means.smape, "2|x−r|/(|x|+|r|+0.01)".into()),
        ("PSNR (dB)", m.means.psnr, "sRGB, clamped to [0,1]".into()),
        (
            "rel. error p99.9",
            m.means.rel_error_p999,
            "99.9th percentile of |x−r|/(|r|+0.01) per pixel".into(),
        ),
        ("FLIP", m.flip, flip_detail),
        (
            "bias, 8×8 block",
            m.bias.block_max,
            format!(
                "largest relative block-mean difference, block at ({}, {})",
                m.bias.block_at.0, m.bias.block_at.1
            ),
        ),
        (
            "bias, mean",
            m.bias.mean,
            "relative difference of the image means".into(),
        ),
    ];
    let mut s = format!("{}×{} pixels\n", m.width, m.height);
    for (name, v, note) in rows {
        s.push_str(&format!("{name:<16} {:>13}  {note}\n", num(v)));
    }
    s
}

/// Six significant digits; scientific notation outside [0.001, 10⁵).
pub(crate) fn num(v: f64) -> String {
    if v == 0.0 || !v.is_finite() || (1e-3..1e5).contains(&v.abs()) {
        let digits = if v == 0.0 || !v.is_finite() {
            0
        } else {
            (5 - v.abs().log10().floor() as i32).max(0) as usize
        };
        format!("{v:.digits$}")
    } else {
        format!("{v:.5e}")
    }
}
