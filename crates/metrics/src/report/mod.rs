//! A self-contained HTML comparison report: one file with no external resources that opens
//! offline in any browser.
//!
//! It holds the reference and each test image as half-float data (so the page can re-expose them:
//! an exposure slider scales by 2^e before sRGB encoding), all shown side by side with one shared
//! zoom and pan (wheel, drag, double-click to fit); a flip view that toggles between any two
//! images or error maps (button, space bar, or automatically at 2 Hz); FLIP and relMSE error maps
//! (magma, with colour bars); crops of the regions with the largest FLIP error
//! ([`worst_regions`]); the table of metrics with render times; and, when given, an
//! error-versus-time plot (SVG, log–log) — the form equal-time experiments report in.
//!
//! The script is hand-written (`report.js`, no libraries). When it has drawn everything it sets
//! the element `#status` to `report-ok`; a script error sets it to `report-error: …`, which the
//! browser test reads from the DOM.
//!
//! The parts: `regions` finds the crops, `page` lays out the HTML (styles, figures, the
//! metrics table and the script), `plot` draws the error-versus-time SVG; this module holds
//! what a report is made from and computes it.

mod page;
mod plot;
mod regions;

use crate::encode::{base64, f32_to_f16, write_atomic};
use crate::errormap::{colour_bar, false_colour, scale_max};
use crate::pixel::PixelMetric;
use crate::{CompareOptions, Metrics, MetricsError, compare, pixel_map, validate_pair};
use render::film::Image;
use serde::Serialize;

pub use plot::error_plot;
pub use regions::worst_regions;

/// One image shown in the report.
#[derive(Clone, Debug)]
pub struct ReportImage<'a> {
    /// Label (file name, method name, …).
    pub label: String,
    /// The linear RGB image.
    pub image: &'a Image,
    /// Render time in seconds, if known.
    pub render_time_s: Option<f64>,
}

/// An error-versus-time series of one method (for equal-time experiments).
#[derive(Clone, Debug, Default)]
pub struct ErrorSeries {
    /// Method label.
    pub label: String,
    /// (time in seconds, error) checkpoints, in any order; non-positive values are not plotted.
    pub points: Vec<(f64, f64)>,
}

/// Everything a report shows.
#[derive(Clone, Debug)]
pub struct ReportInput<'a> {
    /// Page title.
    pub title: String,
    /// The reference image.
    pub reference: ReportImage<'a>,
    /// The images compared with it (at least one).
    pub tests: Vec<ReportImage<'a>>,
    /// Name of the error measure of `series` (axis label), e.g. "relMSE".
    pub series_metric: String,
    /// Error-versus-time series; no plot when empty.
    pub series: Vec<ErrorSeries>,
    /// Free-form lines shown under the title (scene, settings, machine…).
    pub notes: Vec<String>,
}

/// How the report is computed.
#[derive(Clone, Debug)]
pub struct ReportOptions {
    /// Metric options (FLIP mode, ppd, tone mapper, bias block).
    pub compare: CompareOptions,
    /// Error maps shown for each test image (default FLIP and relMSE).
    pub error_maps: Vec<PixelMetric>,
    /// Number of worst-region crops (default 3).
    pub crops: usize,
}

impl Default for ReportOptions {
    fn default() -> Self {
        Self {
            compare: CompareOptions::default(),
            error_maps: vec![PixelMetric::Flip, PixelMetric::RelMse],
            crops: 3,
        }
    }
}

/// A square region of the image.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Crop {
    /// Left column.
    pub x: u32,
    /// Top row.
    pub y: u32,
    /// Edge length in pixels.
    pub size: u32,
    /// Mean error inside.
    pub score: f64,
}

/// A built report.
#[derive(Clone, Debug)]
pub struct Report {
    /// The HTML page.
    pub html: String,
    /// Metrics of each test image, in input order.
    pub metrics: Vec<Metrics>,
    /// The worst regions shown as crops.
    pub crops: Vec<Crop>,
}

impl Report {
    /// Writes the page to `path` (atomically).
    pub fn write(&self, path: &std::path::Path) -> Result<(), MetricsError> {
        write_atomic(path, self.html.as_bytes())
    }
}
fn f16_base64(image: &Image) -> String {
    let mut bytes = Vec::with_capacity(image.pixels.len() * 6);
    for p in &image.pixels {
        for v in p.to_array() {
            bytes.extend_from_slice(&f32_to_f16(v).to_le_bytes());
        }
    }
    base64(&bytes)
}

#[derive(Serialize)]
struct DataImage {
    label: String,
    f16: String,
}

#[derive(Serialize)]
struct DataMap {
    label: String,
    png: String,
}

#[derive(Serialize)]
struct Data {
    width: u32,
    height: u32,
    images: Vec<DataImage>,
    maps: Vec<DataMap>,
    crops: Vec<Crop>,
}

/// Computes the metrics, error maps and crops, and lays out the page.
pub fn build(input: &ReportInput, options: &ReportOptions) -> Result<Report, MetricsError> {
    let reference = input.reference.image;
    if input.tests.is_empty() {
        return Err(MetricsError::Malformed {
            which: "report (no test images)".into(),
            width: reference.width,
            height: reference.height,
            len: 0,
        });
    }
    let (w, h) = (reference.width, reference.height);
    let mut metrics = Vec::new();
    let mut maps: Vec<(String, Vec<u8>, Vec<u8>)> = Vec::new(); // label, map png, bar png
    let mut worst = vec![0.0f32; (w * h) as usize];
    for t in &input.tests {
        validate_pair(t.image, reference)
            .map_err(|e| relabel(e, &t.label, &input.reference.label))?;
        let c = compare(t.image, reference, &options.compare)?;
        for (o, v) in worst.iter_mut().zip(&c.flip_map) {
            *o = o.max(*v);
        }
        for &m in &options.error_maps {
            let values = if m == PixelMetric::Flip {
                c.flip_map.clone()
            } else {
                pixel_map(t.image, reference, m, &options.compare)?
            };
            let max = scale_max(&values, m);
            let map = false_colour(&values, w, h, max).to_png()?;
            let bar = colour_bar(160, max, m.name(), 2).to_png()?;
            maps.push((format!("{} {}", m.name(), t.label), map, bar));
        }
        metrics.push(c.metrics);
    }
    let crop_size = ((w.min(h) as f32 / 5.0).round() as u32)
        .clamp(8, 96)
        .min(w.min(h));
    let crops = worst_regions(&worst, w, h, crop_size, options.crops);

    let mut images = vec![DataImage {
        label: input.reference.label.clone(),
        f16: f16_base64(reference),
    }];
    for t in &input.tests {
        images.push(DataImage {
            label: t.label.clone(),
            f16: f16_base64(t.image),
        });
    }
    let data = Data {
        width: w,
        height: h,
        images,
        maps: maps
            .iter()
            .map(|(label, png, _)| DataMap {
                label: label.clone(),
                png: base64(png),
            })
            .collect(),
        crops: crops.clone(),
    };
    let json = serde_json::to_string(&data)
        .map_err(|e| MetricsError::Io {
            path: "<report data>".into(),
            message: e.to_string(),
        })?
        .replace("</", "<\\/");

    let html = page::layout(input, &metrics, &maps, &crops, &json, w, h);
    Ok(Report {
        html,
        metrics,
        crops,
    })
}
fn relabel(e: MetricsError, test: &str, reference: &str) -> MetricsError {
    match e {
        MetricsError::NonFinite { which, count, x, y } => MetricsError::NonFinite {
            which: if which == "test" {
                test.into()
            } else {
                reference.into()
            },
            count,
            x,
            y,
        },
        MetricsError::Malformed {
            which,
            width,
            height,
            len,
        } => MetricsError::Malformed {
            which: if which == "test" {
                test.into()
            } else {
                reference.into()
            },
            width,
            height,
            len,
        },
        other => other,
    }
}
