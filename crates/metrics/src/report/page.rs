//! The HTML page of a report: the style sheet, the title and notes, the controls, the figures
//! of the images, error maps and crops, the metrics table, and the data and script the page
//! draws them from.

use std::fmt::Write as _;

use super::{Crop, ReportInput, error_plot};
use crate::Metrics;
use crate::encode::base64;
use crate::pixel::PixelMetric;

pub(super) fn escape(s: &str) -> String {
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

pub(super) fn layout(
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
