//! Brute force against matrix row-column sampling for virtual spherical lights, on every scene:
//! `cargo bench -p virtual-lights --bench mrcs [-- SCENE...]`.
//!
//! For every `scene.xml` under scenes/ and ../shared/scenes (or those whose name contains one of
//! the arguments), at `MRCS_SIDE`² (default 64) and 1 spp, seed 11, at each light count of
//! `MRCS_TARGETS` (default 10⁴; one light-path set each, seed 7, 10-NN radii, the CLI's default
//! 64 cone samples per strategy), it prints
//! - brute force: the time to gather every light at the pixels of every `MRCS_STRIDE`-th row and
//!   column of the film (default 1: the whole film), exactly as the full render computes them
//!   (`integrator::render_pixels`), and that time scaled to the whole film — timed again right
//!   before each MRCS run after the first, median over those timings;
//! - MRCS (rows, second-round rows, clustering, columns) on the whole film, median of `MRCS_RUNS`
//!   runs (default 1), run k with generator stream k (`MrcsConfig::stream`: other row pixels,
//!   clusters and representatives; the relMSE is the median over runs too), with the CLI
//!   defaults unless
//!   `MRCS_ROWS`, `MRCS_UNSEEN_ROWS`, `MRCS_PROXY_ROWS`, `MRCS_DEFENSIVE`, `MRCS_COLUMNS`,
//!   `MRCS_SLICE_COLUMNS` (default twice the columns: slices on), `MRCS_SLICE_TOLERANCE`,
//!   `MRCS_SLICE_PROBES`, `MRCS_SLICE_NEIGHBOURS`, `MRCS_SLICE_HELD_OUT` (1: on) say otherwise;
//!   "per sl" is the mean number of clusters per slice (median over runs);
//! - the speed-up, median over runs of brute force (scaled) / MRCS, each run against the
//!   brute-force timing just before it (the machine's speed drifts over minutes);
//! - relMSE of the MRCS image against brute force on the brute-force pixels, and the relative
//!   difference of their means;
//! - the lights the first rows did not see, and those no row saw (clustered by position).
//!
//! `RAYON_NUM_THREADS` sets the threads; `MRCS_DIAG=1` prints, per run, the eight pixels with the
//! largest share of the relMSE, both images' values there, and the four representatives that
//! add most at each (scaled contribution, scale, radius, distance, bounce).

mod common;

use common::{median, vpls_per_path};
use render::film::Image;
use render::integrator::{self, RenderSettings, render_pixels};
use render::math::{Rgb, luminance};
use render::scene::Scene;
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;
use std::time::Instant;
use virtual_lights::mrcs::{MrcsConfig, reduce_lights};
use virtual_lights::passes::max_bounce_for_depth;
use virtual_lights::vsl::radius::{RadiusRule, radii};
use virtual_lights::{LightShape, LightTracer, SphereLights, VplIntegrator, trace_vpls};

const VSL_SAMPLES: u32 = 64;

fn env_or<T: std::str::FromStr>(name: &str, default: T) -> T {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// relMSE of `test` against `reference` over paired pixel lists (metrics' definition).
fn rel_mse(test: &[Rgb], reference: &[Rgb]) -> f64 {
    let as_image = |p: &[Rgb]| {
        let mut img = Image::new(p.len() as u32, 1);
        img.pixels = p.to_vec();
        img
    };
    metrics::pixel::pixel_means(&as_image(test), &as_image(reference)).relmse
}

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let wanted: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with('-'))
        .collect();
    let runs: usize = env_or("MRCS_RUNS", 1).max(1);
    let side: u32 = env_or("MRCS_SIDE", 64);
    let stride: u32 = env_or("MRCS_STRIDE", 1).max(1);
    let targets: Vec<u32> = std::env::var("MRCS_TARGETS")
        .ok()
        .map(|s| s.split(',').filter_map(|t| t.trim().parse().ok()).collect())
        .unwrap_or_else(|| vec![10_000]);
    let defaults = MrcsConfig::default();
    let columns = env_or("MRCS_COLUMNS", defaults.columns);
    let config = MrcsConfig {
        rows: env_or("MRCS_ROWS", defaults.rows),
        columns,
        unseen_rows: env_or("MRCS_UNSEEN_ROWS", defaults.unseen_rows),
        proxy_rows: env_or("MRCS_PROXY_ROWS", defaults.proxy_rows),
        defensive: env_or("MRCS_DEFENSIVE", defaults.defensive),
        slice_columns: env_or("MRCS_SLICE_COLUMNS", 2 * columns),
        slice_tolerance: env_or("MRCS_SLICE_TOLERANCE", defaults.slice_tolerance),
        slice_probes: env_or("MRCS_SLICE_PROBES", defaults.slice_probes),
        slice_neighbours: env_or("MRCS_SLICE_NEIGHBOURS", defaults.slice_neighbours),
        slice_held_out: env_or("MRCS_SLICE_HELD_OUT", u8::from(defaults.slice_held_out)) != 0,
        stream: 0,
    };
    println!(
        "threads {}; {side}² at 1 spp; MRCS {} + {} rows, {} columns, at most {} per slice (tolerance {}, {} probes, {} neighbours{}), median of {runs}; brute force at every {stride}th pixel in x and y, scaled",
        rayon::current_num_threads(),
        config.rows,
        config.unseen_rows,
        config.columns,
        config.slice_columns,
        config.slice_tolerance,
        config.slice_probes,
        config.slice_neighbours,
        if config.slice_held_out {
            ", held out"
        } else {
            ""
        }
    );
    println!(
        "{:<22} {:>7} {:>9} {:>9} {:>7} {:>7} {:>7} {:>7} {:>8} {:>9} {:>9} {:>9} {:>7} {:>7}",
        "scene",
        "VSLs",
        "per sl",
        "brute s",
        "full s",
        "rows s",
        "clust s",
        "cols s",
        "MRCS s",
        "speed-up",
        "vs brute",
        "mean",
        "unseen1",
        "unseen"
    );
    let mut scenes: Vec<(String, PathBuf)> = Vec::new();
    for (dir, label) in [("scenes", ""), ("../shared/scenes", "shared/")] {
        let Ok(entries) = std::fs::read_dir(root.join(dir)) else {
            eprintln!("{}: not found", root.join(dir).display());
            continue;
        };
        let mut found: Vec<(String, PathBuf)> = entries
            .filter_map(|e| e.ok())
            .map(|e| e.path())
            .filter(|p| p.join("scene.xml").is_file())
            .map(|p| {
                let name = p.file_name().unwrap_or_default().to_string_lossy();
                (format!("{label}{name}"), p.join("scene.xml"))
            })
            .collect();
        found.sort();
        scenes.extend(found);
    }
    for (name, path) in scenes {
        if !wanted.is_empty() && !wanted.iter().any(|w| name.contains(w.as_str())) {
            continue;
        }
        let options = scene::LoadOptions {
            defines: vec![("integrator".into(), "path".into())],
        };
        let desc = match scene::load_file(&path, &options) {
            Ok(d) => d,
            Err(e) => {
                eprintln!("{name}: {e}");
                continue;
            }
        };
        let max_depth = desc.integrator.max_depth;
        let scene = Scene::build(desc);
        let max_bounce = max_bounce_for_depth(max_depth);
        let per_path = vpls_per_path(&scene, max_bounce);
        let settings = RenderSettings {
            width: side,
            height: side,
            spp: 1,
            seed: 11,
            spp_per_pass: 1,
        };
        let subset: Vec<(u32, u32)> = (0..side)
            .step_by(stride as usize)
            .flat_map(|y| (0..side).step_by(stride as usize).map(move |x| (x, y)))
            .collect();
        for &target in &targets {
            let tracer = LightTracer {
                n_paths: ((target as f64 / per_path).round() as u32).max(1),
                max_bounce,
            };
            let vpls = trace_vpls(&scene, &tracer, 7, 1);
            let radius = radii(
                &vpls.position,
                RadiusRule::default(),
                scene.bounding_sphere.1,
            );
            let brute = VplIntegrator {
                vpls: &vpls,
                lights: LightShape::Spheres(SphereLights {
                    radius: &radius,
                    max_samples: VSL_SAMPLES,
                }),
                max_depth,
                hide_emitters: false,
                light_scale: None,
                gather_fraction: 1.0,
            };
            let t0 = Instant::now();
            let (brute_subset, _) = render_pixels(&scene, &brute, &settings, &subset);
            let brute_subset_s = t0.elapsed().as_secs_f64();
            let to_film = (side * side) as f64 / subset.len() as f64;
            // Brute force is timed again right before every MRCS run after the first, and each
            // run's speed-up is against its own brute-force time: the machine's speed drifts by
            // ±25% over minutes, and adjacent timings share it.
            let mut brute_s = vec![brute_subset_s];
            let mut speed_ups = Vec::new();

            let (mut rows_s, mut cluster_s, mut columns_s, mut total_s) =
                (Vec::new(), Vec::new(), Vec::new(), Vec::new());
            let (mut errors, mut mean_diffs, mut all_errors) = (Vec::new(), Vec::new(), Vec::new());
            let (mut unseen, mut first_unseen) = (0, 0);
            let mut per_slice = Vec::new();
            let mean = |p: &[Rgb]| p.iter().map(|c| luminance(*c) as f64).sum::<f64>();
            for run in 0..runs {
                if run > 0 {
                    let t0 = Instant::now();
                    render_pixels(&scene, &brute, &settings, &subset);
                    brute_s.push(t0.elapsed().as_secs_f64());
                }
                let t0 = Instant::now();
                let reduced = reduce_lights(
                    &scene,
                    &brute,
                    &radius,
                    &MrcsConfig {
                        stream: run as u64,
                        ..config
                    },
                    (side, side),
                    settings.seed,
                );
                let columns = reduced.integrator(&brute);
                let t1 = Instant::now();
                let out = integrator::render(
                    &scene,
                    &columns,
                    &settings,
                    &|_, _| {},
                    &AtomicBool::new(false),
                );
                columns_s.push(t1.elapsed().as_secs_f64());
                total_s.push(t0.elapsed().as_secs_f64());
                speed_ups.push(brute_s[run] * to_film / t0.elapsed().as_secs_f64());
                rows_s.push(reduced.stats.rows_s);
                cluster_s.push(reduced.stats.cluster_s);
                unseen = reduced.stats.unseen_lights;
                first_unseen = reduced.stats.first_round_unseen;
                per_slice.push(reduced.stats.slice_columns as f64);
                let mrcs_subset: Vec<Rgb> = subset
                    .iter()
                    .map(|&(x, y)| out.image.pixels[(y * side + x) as usize])
                    .collect();
                let e = rel_mse(&mrcs_subset, &brute_subset);
                if std::env::var("MRCS_DIAG").is_ok() {
                    let mut terms: Vec<(f64, usize)> = mrcs_subset
                        .iter()
                        .zip(&brute_subset)
                        .enumerate()
                        .map(|(i, (x, r))| (rel_mse(&[*x], &[*r]), i))
                        .collect();
                    terms.sort_by(|a, b| b.0.total_cmp(&a.0));
                    for &(t, i) in terms.iter().take(8) {
                        eprintln!(
                            "  px {:?}: share {:.3} mrcs {:?} brute {:?}",
                            subset[i],
                            t / terms.len() as f64 / e,
                            mrcs_subset[i],
                            brute_subset[i]
                        );
                        diag_pixel(&scene, &columns, subset[i], side, settings.seed);
                    }
                }
                errors.push(e);
                all_errors.push(format!("{e:.4}"));
                mean_diffs.push(mean(&mrcs_subset) / mean(&brute_subset) - 1.0);
            }
            let mrcs_s = median(total_s);
            let brute_subset_s = median(brute_s);
            println!(
                "{:<22} {:>7} {:>7.0} {:>9.2} {:>9.1} {:>7.2} {:>7.2} {:>7.2} {:>8.2} {:>8.1}× {:>9.5} {:>+8.2}% {:>7} {:>7}",
                name,
                vpls.len(),
                median(per_slice),
                brute_subset_s,
                brute_subset_s * to_film,
                median(rows_s),
                median(cluster_s),
                median(columns_s),
                mrcs_s,
                median(speed_ups),
                median(errors),
                100.0 * median(mean_diffs),
                first_unseen,
                unseen,
            );
            if runs > 1 {
                println!("  relMSE of each run: {}", all_errors.join(" "));
            }
        }
    }
}

/// The representatives that add most at `pixel` (its slice's set): their scale, the scaled
/// contribution's luminance, the light's radius, distance and bounce.
fn diag_pixel(
    scene: &Scene,
    columns: &virtual_lights::mrcs::MrcsIntegrator,
    pixel: (u32, u32),
    side: u32,
    seed: u64,
) {
    let gather = columns
        .slices
        .get(columns.grid.slice_of(pixel))
        .unwrap_or(&columns.global);
    let camera = scene.camera.prepare(side, side);
    let cs = integrator::camera_sample(scene, &camera, (pixel.0, pixel.1, side, side), seed, 0);
    let mut rng = cs.rng;
    let mut counters = integrator::RayCounters::default();
    let mut row = vec![Rgb::ZERO; gather.vpls.len()];
    gather.add_light_contributions(scene, &cs.ray, cs.t_max, &mut rng, &mut counters, &mut row);
    let total: f32 = row.iter().map(|c| luminance(*c)).sum();
    let mut by: Vec<(f32, usize)> = row.iter().map(|c| luminance(*c)).zip(0..).collect();
    by.sort_by(|a, b| b.0.total_cmp(&a.0));
    let hit = scene
        .accel
        .closest_hit(&cs.ray, cs.t_max)
        .map(|h| scene.surface_point(&h).p);
    for &(l, k) in by.iter().take(4) {
        let scale = gather.light_scale.map_or(1.0, |s| s[k]);
        let radius = match gather.lights {
            LightShape::Spheres(s) => s.radius.get(k).copied().unwrap_or(0.0),
            _ => 0.0,
        };
        let d = hit.map_or(f32::NAN, |p| (p - gather.vpls.position[k]).length());
        eprintln!(
            "      rep: {:.3} of {:.3} (scale {:.1}, unscaled {:.4}), r {:.4}, d {:.3}, bounce {}",
            l,
            total,
            scale,
            l / scale,
            radius,
            d,
            gather.vpls.bounce[k]
        );
    }
}
