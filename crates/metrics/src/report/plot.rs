//! The error-versus-time plot of equal-time experiments: an SVG, log–log, one polyline and
//! legend entry per series.

use std::fmt::Write as _;

use super::ErrorSeries;
use super::page::escape;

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
