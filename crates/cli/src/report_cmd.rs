//! `manylight report --reference REF TEST[:label]... -o report.html`: one self-contained HTML page
//! comparing test images with a reference (see `metrics::report`).

use crate::compare_cmd::{FlipArgs, read};
use anyhow::{Context, Result, bail};
use clap::Args;
use metrics::report::{ReportImage, ReportInput, ReportOptions};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// Arguments of `manylight report`.
#[derive(Args)]
pub struct ReportArgs {
    /// The reference image (.exr linear float, .png sRGB).
    #[arg(long, value_name = "REF")]
    reference: PathBuf,
    /// Test images, each optionally with a label: `render.exr:path tracer` (default label: the
    /// file name without extension).
    #[arg(required = true, value_name = "TEST[:label]")]
    tests: Vec<String>,
    /// Output HTML file.
    #[arg(short = 'o', long = "output", value_name = "report.html")]
    output: PathBuf,
    /// Render times: `label=seconds,...` (labels of test images, or of the reference).
    #[arg(long, value_name = "label=seconds,...")]
    times: Vec<String>,
    /// Page title.
    #[arg(long, default_value = "manylight comparison")]
    title: String,
    /// Number of worst-region crops shown.
    #[arg(long, default_value_t = 3)]
    crops: usize,
    #[command(flatten)]
    flip: FlipArgs,
}

/// Splits `path[:label]`: an existing file name is taken whole; otherwise the text after the
/// last `:` is the label.
fn split_test(arg: &str) -> (PathBuf, String) {
    let stem = |p: &Path| {
        p.file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| arg.into())
    };
    if Path::new(arg).exists() {
        return (PathBuf::from(arg), stem(Path::new(arg)));
    }
    match arg.rsplit_once(':') {
        Some((p, label)) if !p.is_empty() && !label.is_empty() => {
            (PathBuf::from(p), label.to_string())
        }
        _ => (PathBuf::from(arg), stem(Path::new(arg))),
    }
}

fn parse_times(specs: &[String]) -> Result<HashMap<String, f64>> {
    let mut out = HashMap::new();
    for spec in specs {
        for item in spec.split(',').filter(|s| !s.trim().is_empty()) {
            let (label, secs) = item
                .rsplit_once('=')
                .with_context(|| format!("--times: expected label=seconds, got '{item}'"))?;
            let s: f64 = secs
                .trim()
                .parse()
                .ok()
                .filter(|s: &f64| s.is_finite() && *s >= 0.0)
                .with_context(|| {
                    format!("--times: '{secs}' is not a non-negative number of seconds")
                })?;
            out.insert(label.trim().to_string(), s);
        }
    }
    Ok(out)
}

/// Runs `manylight report`: reads the images, builds the page and writes it.
pub fn run(args: ReportArgs) -> Result<()> {
    if !args
        .output
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("html") || e.eq_ignore_ascii_case("htm"))
    {
        bail!(
            "{}: the report is HTML; use a .html name",
            args.output.display()
        );
    }
    let mut times = parse_times(&args.times)?;
    let reference = read(&args.reference, "reference")?;
    let ref_label = args
        .reference
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "reference".into());
    let specs: Vec<(PathBuf, String)> = args.tests.iter().map(|a| split_test(a)).collect();
    let mut images = Vec::new();
    for (path, label) in &specs {
        images.push(read(path, &format!("test ('{label}')"))?);
    }
    let all_ldr = std::iter::once(&args.reference)
        .chain(specs.iter().map(|(p, _)| p))
        .all(|p| {
            matches!(
                p.extension()
                    .and_then(|e| e.to_str())
                    .map(|e| e.to_ascii_lowercase())
                    .as_deref(),
                Some("png" | "jpg" | "jpeg")
            )
        });
    let compare = args.flip.options(all_ldr)?;
    let tests: Vec<ReportImage> = specs
        .iter()
        .zip(&images)
        .map(|((_, label), image)| ReportImage {
            label: label.clone(),
            image,
            render_time_s: times.remove(label),
        })
        .collect();
    let reference_time = times
        .remove(&ref_label)
        .or_else(|| times.remove("reference"));
    if let Some(unknown) = times.keys().next() {
        bail!("--times: no image is labelled '{unknown}'");
    }
    let input = ReportInput {
        title: args.title.clone(),
        reference: ReportImage {
            label: ref_label,
            image: &reference,
            render_time_s: reference_time,
        },
        tests,
        series_metric: String::new(),
        series: Vec::new(),
        notes: vec![format!("reference: {}", args.reference.display())],
    };
    let report = metrics::report::build(
        &input,
        &ReportOptions {
            compare,
            crops: args.crops,
            ..Default::default()
        },
    )?;
    report.write(&args.output)?;
    println!("report written to {}", args.output.display());
    for (t, m) in input.tests.iter().zip(&report.metrics) {
        println!(
            "{:<20} relMSE {:.4e}  FLIP {:.4}",
            t.label, m.means.relmse, m.flip
        );
    }
    Ok(())
}
