//! What `render` prints when it is done, and the `--stats` JSON.

use anyhow::{Context, Result};
use manylight::integrators::{Extras, PassSize};
use render::integrator::driver::DriverOutput;
use std::path::Path;
use virtual_lights::mis::MisStats;
use virtual_lights::mis::merging::Merge;

/// One finished render.
pub struct Summary<'a> {
    pub output: &'a Path,
    pub scene: &'a Path,
    pub kind: &'a str,
    pub seed: u64,
    pub out: &'a DriverOutput,
    pub size: PassSize,
    pub time: Option<f64>,
    pub load_s: f64,
    pub build_s: f64,
    pub extras: Extras,
    pub stats: Option<&'a Path>,
}

/// Prints the one-line summary (and MRCS's) and writes `--stats`.
pub fn summary(s: &Summary) -> Result<()> {
    let out = s.out;
    let (width, height) = (out.image.width, out.image.height);
    let render_s = out.seconds;
    let samples = width as u64 * height as u64 * out.spp_done as u64;
    let rays = out.counters.rays();
    let budget = match s.time {
        Some(t) => format!(" (budget {t} s)"),
        None => String::new(),
    };
    eprintln!(
        "{}: {}×{} at {} spp, {} pass(es), in {:.2} s{budget} ({:.3} M samples/s, {:.2} M rays/s){}",
        s.output.display(),
        width,
        height,
        out.spp_done,
        out.passes_done,
        render_s,
        samples as f64 / render_s / 1e6,
        rays as f64 / render_s / 1e6,
        if out.interrupted {
            " — interrupted, partial"
        } else {
            ""
        }
    );
    if let Some(budget) = s.time
        && let Some(w) =
            crate::output::overrun_warning(&s.output.display().to_string(), render_s, budget)
    {
        eprintln!("{w}");
    }
    if out.counters.dropped_nonfinite > 0 {
        eprintln!(
            "warning: dropped {} non-finite samples",
            out.counters.dropped_nonfinite
        );
    }
    if let Some(m) = &s.extras.mis {
        eprintln!("{}", mis_line(m));
    }
    if let Some(m) = &s.extras.mrcs {
        eprintln!(
            "mrcs: {} rows and {} columns per pass, {} per slice, {} pass(es), {} second-round rows; {} of {} lights unseen by the first rows, {} by all (clustered by position, not left out); rows {:.2} s, clustering {:.2} s, columns {:.2} s; reduced matrix {:.1} MB",
            m.rows,
            m.columns,
            m.slice_columns,
            m.passes,
            m.unseen_rows,
            m.first_round_unseen,
            m.lights,
            m.unseen_lights,
            m.rows_s,
            m.cluster_s,
            m.columns_s,
            m.matrix_bytes as f64 / 1e6
        );
    }
    let Some(path) = s.stats else {
        return Ok(());
    };
    let mut stats = serde_json::json!({
        "scene": s.scene.display().to_string(),
        "output": s.output.display().to_string(),
        "integrator": s.kind,
        "load_s": s.load_s,
        "build_s": s.build_s,
        "render_s": render_s,
        "time_budget_s": s.time,
        "width": width,
        "height": height,
        "spp": out.spp_done,
        "spp_requested": s.size.passes.map(|p| s.size.spp_limit.unwrap_or(p * s.size.pass_spp)),
        "passes": out.passes_done,
        "passes_requested": s.size.passes,
        "pass_spp": s.size.pass_spp,
        "interrupted": out.interrupted,
        "seed": s.seed,
        "threads": rayon::current_num_threads(),
        "rays": rays,
        "closest_rays": out.counters.closest,
        "shadow_rays": out.counters.shadow,
        "samples_per_s": samples as f64 / render_s,
        "dropped_nonfinite": out.counters.dropped_nonfinite,
    });
    if let Some(m) = &s.extras.mis {
        stats["mis"] = mis_json(m);
    }
    if let Some(m) = &s.extras.mrcs {
        stats["mrcs"] = serde_json::json!({
            "passes": m.passes,
            "rows": m.rows,
            "columns": m.columns,
            "slice_columns": m.slice_columns,
            "lights": m.lights,
            "unseen_rows": m.unseen_rows,
            "first_round_unseen": m.first_round_unseen,
            "unseen_lights": m.unseen_lights,
            "rows_s": m.rows_s,
            "cluster_s": m.cluster_s,
            "columns_s": m.columns_s,
            "matrix_bytes": m.matrix_bytes,
            "row_rays": m.row_counters.rays(),
        });
    }
    std::fs::write(path, serde_json::to_string_pretty(&stats)? + "\n")
        .with_context(|| format!("{}: writing stats", path.display()))
}

/// The mix `mis` used and why, and each strategy's share, in one line.
pub(crate) fn mis_line(m: &MisStats) -> String {
    let mix = match m.mix {
        Some(mix) if mix.light_paths <= 0.0 => "path tracing only (no light paths)".to_string(),
        Some(mix) if mix.connections == 0 => format!(
            "light tracing beside path tracing (no connections), {} light path(s) per camera sample",
            mix.light_paths
        ),
        Some(mix) if mix.merge == Merge::Only => format!(
            "merging only (vsl's estimator), {} merge(s) per camera vertex, {} light path(s) per camera sample",
            mix.connections, mix.light_paths
        ),
        Some(mix) => format!(
            "{} connection(s){} per camera vertex, {} light path(s) per camera sample",
            mix.connections,
            if mix.merge == Merge::On {
                " and merges"
            } else {
                ""
            },
            mix.light_paths
        ),
        None => "none (no pass completed)".to_string(),
    };
    let pilot = if m.pilot.is_empty() {
        String::new()
    } else {
        let best = m
            .pilot
            .iter()
            .map(|p| p.efficiency())
            .fold(0.0f64, f64::max);
        let each: Vec<String> = m
            .pilot
            .iter()
            .map(|p| {
                format!(
                    "K={} r={}{} {:.2}",
                    p.mix.connections,
                    p.mix.light_paths,
                    if p.mix.merge == Merge::On {
                        " merge"
                    } else {
                        ""
                    },
                    p.efficiency() / best.max(1e-300)
                )
            })
            .collect();
        format!(
            "; pilot {:.2} s, relative efficiency {}",
            m.pilot_seconds,
            each.join(", ")
        )
    };
    let share = |x: u64| {
        let all =
            m.light_rays + m.camera_rays + m.next_event_rays + m.connections + m.light_tracing_rays;
        100.0 * x as f64 / all.max(1) as f64
    };
    format!(
        "mis: {mix}{pilot}; {} light paths ({:.2} s), camera paths {:.2} s, light tracing {:.2} s; rays: light paths {:.0}%, camera paths {:.0}%, next-event {:.0}%, connections {:.0}%, light tracing {:.0}%{}",
        m.light_paths,
        m.light_seconds,
        m.camera_seconds,
        m.light_tracing_seconds,
        share(m.light_rays),
        share(m.camera_rays),
        share(m.next_event_rays),
        share(m.connections),
        share(m.light_tracing_rays),
        if m.cone_samples > 0 {
            format!(
                "; {:.1} merge cone samples per connection",
                m.cone_samples as f64 / m.connections.max(1) as f64
            )
        } else {
            String::new()
        }
    )
}

/// `--stats`' `mis` object.
fn mis_json(m: &MisStats) -> serde_json::Value {
    let pilot: Vec<serde_json::Value> = m
        .pilot
        .iter()
        .map(|p| {
            serde_json::json!({
                "connections": p.mix.connections,
                "light_paths": p.mix.light_paths,
                "merge": merge_name(p.mix.merge),
                "relative_variance": p.relative_variance,
                "cost_per_sample": p.cost_per_sample,
                "passes": p.passes,
                "efficiency": p.efficiency(),
                "seconds": p.seconds,
            })
        })
        .collect();
    serde_json::json!({
        "connections": m.mix.map(|x| x.connections),
        "light_paths_per_sample": m.mix.map(|x| x.light_paths),
        "merge": m.mix.map(|x| merge_name(x.merge)),
        "pilot": pilot,
        "pilot_s": m.pilot_seconds,
        "light_paths": m.light_paths,
        "light_rays": m.light_rays,
        "light_s": m.light_seconds,
        "camera_s": m.camera_seconds,
        "camera_rays": m.camera_rays,
        "next_event_rays": m.next_event_rays,
        "connection_rays": m.connections,
        "light_tracing_s": m.light_tracing_seconds,
        "light_tracing_rays": m.light_tracing_rays,
        "splats": m.splats,
        "merge_cone_samples": m.cone_samples,
    })
}

/// `mis`'s `merge` parameter value.
fn merge_name(m: Merge) -> &'static str {
    match m {
        Merge::Off => "off",
        Merge::On => "on",
        Merge::Only => "only",
    }
}
