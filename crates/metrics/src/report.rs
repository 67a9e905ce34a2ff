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

use crate::encode::{base64, f32_to_f16, write_atomic};
use crate::errormap::{colour_bar, false_colour, scale_max};
use crate::pixel::PixelMetric;
use crate::{CompareOptions, Metrics, MetricsError, compare, pixel_map, validate_pair};
use render::film::Image;
use serde::Serialize;
use std::fmt::Write as _;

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

/// Up to `count` non-overlapping `size × size` windows with the largest mean of `error`
/// (row-major `width × height`), best first; candidates on a grid of stride ⌈size/4⌉.
pub fn worst_regions(error: &[f32], width: u32, height: u32, size: u32, count: usize) -> Vec<Crop> {
    let (w, h) = (width as usize, height as usize);
    let s = (size as usize).min(w).min(h).max(1);
    if error.len() != w * h || w == 0 || h == 0 {
        return Vec::new();
    }
    // Summed-area table with a zero border.
    let mut sat = vec![0.0f64; (w + 1) * (h + 1)];
    for y in 0..h {
        let mut row = 0.0;
        for x in 0..w {
            row += error[y * w + x] as f64;
            sat[(y + 1) * (w + 1) + x + 1] = sat[y * (w + 1) + x + 1] + row;
        }
    }
    let sum = |x: usize, y: usize| {
        sat[(y + s) * (w + 1) + x + s] - sat[y * (w + 1) + x + s] - sat[(y + s) * (w + 1) + x]
            + sat[y * (w + 1) + x]
    };
    let stride = s.div_ceil(4).max(1);
    let positions = |n: usize| {
        let mut v: Vec<usize> = (0..=n - s).step_by(stride).collect();
        if *v.last().unwrap_or(&0) != n - s {
            v.push(n - s);
        }
        v
    };
    let mut candidates: Vec<Crop> = Vec::new();
    for &y in &positions(h) {
        for &x in &positions(w) {
            candidates.push(Crop {
                x: x as u32,
                y: y as u32,
                size: s as u32,
                score: sum(x, y) / (s * s) as f64,
            });
        }
    }
    candidates.sort_by(|a, b| b.score.total_cmp(&a.score));
    let mut out: Vec<Crop> = Vec::new();
    for c in candidates {
        if out.len() >= count {
            break;
        }
        let overlaps = out.iter().any(|o| {
            c.x < o.x + o.size && o.x < c.x + c.size && c.y < o.y + o.size && o.y < c.y + c.size
        });
        if !overlaps {
            out.push(c);
        }
    }
    out
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Four significant digits, scientific outside [0.01, 10⁴).
fn sig(v: f64) -> String {
    if !v.is_finite() {
        return if v > 0.0 { "∞".into() } else { "—".into() };
    }
    let a = v.abs();
    if a == 0.0 || (0.01..1e4).contains(&a) {
        format!("{v:.4}")
    } else {
        format!("{v:.3e}")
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

    let html = layout(input, &metrics, &maps, &crops, &json, w, h);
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

const STYLE: &str = "body{font:14px/1.4 system-ui,sans-serif;margin:16px;background:#f4f4f4;color:#111}
h1{font-size:20px;margin:0 0 4px}h2{font-size:16px;margin:18px 0 6px}
.row{display:flex;flex-wrap:wrap;gap:10px;align-items:flex-start}
figure{margin:0;background:#fff;padding:4px;border:1px solid #ccc}
figcaption{font-size:12px;text-align:center;max-width:420px;overflow-wrap:anywhere}
canvas{display:block;image-rendering:pixelated;cursor:grab;background:#222}
.controls{position:sticky;top:0;background:#f4f4f4;padding:6px 0;z-index:1;display:flex;gap:14px;align-items:center;flex-wrap:wrap}
table{border-collapse:collapse;background:#fff}td,th{border:1px solid #ccc;padding:3px 8px;text-align:right}
td:first-child,th:first-child{text-align:left}.best{font-weight:bold;color:#05a}
#status{font-size:12px;color:#888}#status.bad{color:#c00;font-weight:bold}#probe{font:12px monospace;min-height:1.4em}
.crop canvas{cursor:default}";

fn layout(
    input: &ReportInput,
    metrics: &[Metrics],
    maps: &[(String, Vec<u8>, Vec<u8>)],
    crops: &[Crop],
    json: &str,
    w: u32,
    h: u32,
) -> String {
    // Canvas size: fit the image into 400×400 CSS pixels, magnifying small images to ≥ 256 wide.
    let cw = (w.clamp(256, 400)) as f64;
    let (cw, ch) = {
        let s = (cw / w as f64).min(400.0 / h as f64);
        (
            (w as f64 * s).round().max(1.0) as u32,
            (h as f64 * s).round().max(1.0) as u32,
        )
    };
    let mut s = String::new();
    let title = escape(&input.title);
    let _ = write!(
        s,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{title}</title>\
         <style>{STYLE}</style></head><body>\n<h1>{title}</h1>\n"
    );
    for n in &input.notes {
        let _ = writeln!(s, "<div>{}</div>", escape(n));
    }
    let all: Vec<&str> = std::iter::once(input.reference.label.as_str())
        .chain(input.tests.iter().map(|t| t.label.as_str()))
        .collect();
    let _ = write!(
        s,
        "<div class=\"controls\"><label>exposure <input id=\"exposure\" type=\"range\" min=\"-10\" \
         max=\"10\" step=\"0.1\" value=\"0\"> <span id=\"exposure-value\">0.0</span> stops</label>\
         <button id=\"exposure-reset\">exposure 0</button><button id=\"fit\">fit view</button>\
         <label><input id=\"show-crops\" type=\"checkbox\" checked> outline worst regions</label>\
         <span>wheel: zoom · drag: pan · double-click: fit · space: flip</span>\
         <span id=\"status\">loading</span></div>\n<div id=\"probe\"></div>\n<h2>Images</h2><div class=\"row\">"
    );
    for (i, label) in all.iter().enumerate() {
        let tag = if i == 0 && !label.to_ascii_lowercase().contains("reference") {
            " (reference)"
        } else {
            ""
        };
        let _ = write!(
            s,
            "<figure><canvas data-src=\"{i}\" width=\"{cw}\" height=\"{ch}\"></canvas>\
             <figcaption>{}{tag}</figcaption></figure>",
            escape(label)
        );
    }
    s.push_str("</div>\n<h2>Flip between two</h2><div class=\"row\"><figure>");
    let _ = write!(
        s,
        "<canvas id=\"flip-view\" width=\"{}\" height=\"{}\"></canvas><figcaption id=\"flip-label\"></figcaption></figure><div>",
        cw * 3 / 2,
        ch * 3 / 2
    );
    let options = |selected: usize| {
        let mut o = String::new();
        let labels = all
            .iter()
            .map(|l| l.to_string())
            .chain(maps.iter().map(|m| m.0.clone()));
        for (i, l) in labels.enumerate() {
            let sel = if i == selected { " selected" } else { "" };
            let _ = write!(o, "<option value=\"{i}\"{sel}>{}</option>", escape(&l));
        }
        o
    };
    let _ = writeln!(
        s,
        "<p>A <select id=\"flip-a\">{}</select></p><p>B <select id=\"flip-b\">{}</select></p>\
         <p><button id=\"flip-toggle\">flip A/B (space)</button> <label><input id=\"flip-auto\" \
         type=\"checkbox\"> flip every 0.5 s</label></p></div></div>",
        options(1),
        options(0)
    );
    s.push_str("<h2>Error maps</h2><div class=\"row\">");
    for (k, (label, _, bar)) in maps.iter().enumerate() {
        let _ = write!(
            s,
            "<figure><div class=\"row\"><canvas data-src=\"{}\" width=\"{cw}\" height=\"{ch}\"></canvas>\
             <img alt=\"colour bar\" src=\"data:image/png;base64,{}\"></div><figcaption>{}</figcaption></figure>",
            all.len() + k,
            base64(bar),
            escape(label)
        );
    }
    s.push_str("</div>\n");
    if !crops.is_empty() {
        s.push_str("<h2>Largest errors (FLIP, worst over the test images)</h2>");
        let flip_maps: Vec<usize> = maps
            .iter()
            .enumerate()
            .filter(|(_, m)| m.0.starts_with(PixelMetric::Flip.name()))
            .map(|(k, _)| all.len() + k)
            .collect();
        for (k, c) in crops.iter().enumerate() {
            let _ = write!(
                s,
                "<div class=\"row crop\"><div style=\"min-width:110px\"><b>region {}</b><br>x {}, y {}, {}×{}<br>mean FLIP {:.3}<br>\
                 <button data-zoom-crop=\"{k}\">zoom views here</button></div>",
                k + 1,
                c.x,
                c.y,
                c.size,
                c.size,
                c.score
            );
            for (i, label) in all
                .iter()
                .enumerate()
                .map(|(i, l)| (i, l.to_string()))
                .chain(
                    flip_maps
                        .iter()
                        .map(|&i| (i, maps[i - all.len()].0.clone())),
                )
            {
                let _ = write!(
                    s,
                    "<figure><canvas data-crop=\"{k}\" data-of=\"{i}\" width=\"128\" height=\"128\"></canvas>\
                     <figcaption>{}</figcaption></figure>",
                    escape(&label)
                );
            }
            s.push_str("</div>\n");
        }
    }
    s.push_str(&metrics_table(input, metrics));
    if input.series.iter().any(|t| !t.points.is_empty()) {
        let _ = write!(
            s,
            "<h2>Error versus time</h2>{}",
            error_plot(&input.series, &input.series_metric)
        );
    }
    let _ = write!(
        s,
        "\n<script type=\"application/json\" id=\"report-data\">{json}</script>\n<script>\n{}</script>\n</body></html>\n",
        include_str!("report.js")
    );
    s
}

/// A table column: heading, value, whether higher is better.
type Column = (&'static str, fn(&Metrics) -> f64, bool);

fn metrics_table(input: &ReportInput, metrics: &[Metrics]) -> String {
    let mut s = String::from("<h2>Metrics</h2><table><tr><th>image</th><th>time (s)</th>");
    let mode = metrics.first().map(|m| m.flip_mode);
    let flip_name = match mode {
        Some(crate::FlipMode::Ldr) => "LDR-FLIP",
        _ => "HDR-FLIP",
    };
    let cols: [Column; 8] = [
        ("MSE", |m| m.means.mse, false),
        ("RMSE", |m| m.means.rmse, false),
        ("relMSE", |m| m.means.relmse, false),
        ("SMAPE", |m| m.means.smape, false),
        ("PSNR (dB)", |m| m.means.psnr, true),
        (flip_name, |m| m.flip, false),
        ("bias, worst 8×8 block", |m| m.bias.block_max, false),
        ("bias, image mean", |m| m.bias.mean, false),
    ];
    for (name, _, _) in &cols {
        let _ = write!(s, "<th>{name}</th>");
    }
    s.push_str("</tr>");
    let _ = write!(
        s,
        "<tr><td>{}{}</td><td>{}</td><td colspan=\"8\"></td></tr>",
        escape(&input.reference.label),
        if input
            .reference
            .label
            .to_ascii_lowercase()
            .contains("reference")
        {
            ""
        } else {
            " (reference)"
        },
        input.reference.render_time_s.map(sig).unwrap_or_default()
    );
    for (t, m) in input.tests.iter().zip(metrics) {
        let _ = write!(
            s,
            "<tr><td>{}</td><td>{}</td>",
            escape(&t.label),
            t.render_time_s.map(sig).unwrap_or_default()
        );
        for (_, f, higher_better) in &cols {
            let v = f(m);
            // Best per column: smallest magnitude (largest PSNR), marked when several images.
            let best = metrics.len() > 1
                && metrics.iter().all(|o| {
                    let ov = f(o);
                    if *higher_better {
                        ov <= v
                    } else {
                        ov.abs() >= v.abs()
                    }
                });
            let class = if best { " class=\"best\"" } else { "" };
            let _ = write!(s, "<td{class}>{}</td>", sig(v));
        }
        s.push_str("</tr>");
    }
    s.push_str("</table>\n");
    s
}

/// An SVG log–log plot of error versus time, one polyline per series.
pub fn error_plot(series: &[ErrorSeries], metric: &str) -> String {
    const PALETTE: [&str; 8] = [
        "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf", "#8c564b", "#e377c2",
    ];
    let pts: Vec<(f64, f64)> = series
        .iter()
        .flat_map(|s| s.points.iter().copied())
        .filter(|(t, e)| *t > 0.0 && *e > 0.0 && t.is_finite() && e.is_finite())
        .collect();
    if pts.is_empty() {
        return String::new();
    }
    let range = |f: fn(&(f64, f64)) -> f64| {
        let lo = pts
            .iter()
            .map(f)
            .fold(f64::INFINITY, f64::min)
            .log10()
            .floor();
        let hi = pts
            .iter()
            .map(f)
            .fold(f64::NEG_INFINITY, f64::max)
            .log10()
            .ceil();
        (lo, if hi > lo { hi } else { lo + 1.0 })
    };
    let ((x0, x1), (y0, y1)) = (range(|p| p.0), range(|p| p.1));
    // The right margin holds the legend: wide enough for the longest label (about 7 px per
    // character at font size 12).
    let longest = series
        .iter()
        .map(|s| s.label.chars().count())
        .max()
        .unwrap_or(0);
    let legend = 36.0 + 7.0 * longest as f64 + 10.0;
    let (pw, ph, ml, mb, mt, mr) = (520.0, 320.0, 70.0, 40.0, 10.0, legend.max(130.0));
    let px = |t: f64| ml + (t.log10() - x0) / (x1 - x0) * pw;
    let py = |e: f64| mt + (1.0 - (e.log10() - y0) / (y1 - y0)) * ph;
    let mut s = String::new();
    let _ = write!(
        s,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" font-size=\"12\" \
         style=\"background:#fff\"><rect x=\"{ml}\" y=\"{mt}\" width=\"{pw}\" height=\"{ph}\" fill=\"none\" stroke=\"#888\"/>",
        ml + pw + mr,
        mt + ph + mb
    );
    for d in (x0 as i32)..=(x1 as i32) {
        let x = px(10f64.powi(d));
        let _ = write!(
            s,
            "<line x1=\"{x}\" y1=\"{mt}\" x2=\"{x}\" y2=\"{}\" stroke=\"#ddd\"/><text x=\"{x}\" y=\"{}\" text-anchor=\"middle\">1e{d}</text>",
            mt + ph,
            mt + ph + 16.0
        );
    }
    for d in (y0 as i32)..=(y1 as i32) {
        let y = py(10f64.powi(d));
        let _ = write!(
            s,
            "<line x1=\"{ml}\" y1=\"{y}\" x2=\"{}\" y2=\"{y}\" stroke=\"#ddd\"/><text x=\"{}\" y=\"{}\" text-anchor=\"end\">1e{d}</text>",
            ml + pw,
            ml - 6.0,
            y + 4.0
        );
    }
    let _ = write!(
        s,
        "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">time (s)</text>\
         <text transform=\"translate(14,{}) rotate(-90)\" text-anchor=\"middle\">{}</text>",
        ml + pw / 2.0,
        mt + ph + 34.0,
        mt + ph / 2.0,
        escape(metric)
    );
    for (k, se) in series.iter().enumerate() {
        let colour = PALETTE[k % PALETTE.len()];
        let mut p: Vec<(f64, f64)> = se
            .points
            .iter()
            .copied()
            .filter(|(t, e)| *t > 0.0 && *e > 0.0 && t.is_finite() && e.is_finite())
            .collect();
        p.sort_by(|a, b| a.0.total_cmp(&b.0));
        let coords: Vec<String> = p
            .iter()
            .map(|&(t, e)| format!("{:.1},{:.1}", px(t), py(e)))
            .collect();
        let _ = write!(
            s,
            "<polyline fill=\"none\" stroke=\"{colour}\" stroke-width=\"2\" points=\"{}\"/>",
            coords.join(" ")
        );
        for c in &coords {
            let (cx, cy) = c.split_once(',').unwrap_or(("0", "0"));
            let _ = write!(
                s,
                "<circle cx=\"{cx}\" cy=\"{cy}\" r=\"3\" fill=\"{colour}\"/>"
            );
        }
        let ly = mt + 14.0 + 18.0 * k as f64;
        let _ = write!(
            s,
            "<line x1=\"{}\" y1=\"{ly}\" x2=\"{}\" y2=\"{ly}\" stroke=\"{colour}\" stroke-width=\"2\"/>\
             <text x=\"{}\" y=\"{}\">{}</text>",
            ml + pw + 10.0,
            ml + pw + 30.0,
            ml + pw + 36.0,
            ly + 4.0,
            escape(&se.label)
        );
    }
    s.push_str("</svg>");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn worst_regions_finds_the_hot_spots_without_overlap() {
        let (w, h) = (64u32, 48u32);
        let mut e = vec![0.0f32; (w * h) as usize];
        for (x, y, v) in [(10, 10, 1.0), (50, 30, 0.5)] {
            for dy in 0..4 {
                for dx in 0..4 {
                    e[((y + dy) * w + x + dx) as usize] = v;
                }
            }
        }
        let c = worst_regions(&e, w, h, 8, 3);
        assert_eq!(c.len(), 3);
        assert!(
            c[0].x <= 10 && c[0].x + 8 >= 14 && c[0].y <= 10 && c[0].y + 8 >= 14,
            "{c:?}"
        );
        assert!(
            c[1].x <= 50 && c[1].x + 8 >= 54 && c[1].y <= 30 && c[1].y + 8 >= 34,
            "{c:?}"
        );
        assert!((c[0].score - 16.0 / 64.0).abs() < 1e-9);
        for (i, a) in c.iter().enumerate() {
            for b in &c[i + 1..] {
                let overlap = a.x < b.x + b.size
                    && b.x < a.x + a.size
                    && a.y < b.y + b.size
                    && b.y < a.y + a.size;
                assert!(!overlap, "{a:?} {b:?}");
            }
        }
    }

    #[test]
    fn plot_has_one_line_per_series() {
        let series = vec![
            ErrorSeries {
                label: "path".into(),
                points: vec![(1.0, 0.1), (2.0, 0.05), (4.0, 0.025)],
            },
            ErrorSeries {
                label: "vpl <b>".into(),
                points: vec![(1.0, 0.02), (4.0, 0.015)],
            },
        ];
        let svg = error_plot(&series, "relMSE");
        assert_eq!(svg.matches("<polyline").count(), 2);
        assert!(svg.contains("vpl &lt;b&gt;") && svg.contains("relMSE"));
        assert!(error_plot(&[], "x").is_empty());
    }
}
