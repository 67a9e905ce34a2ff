//! Brute force against matrix row-column sampling for virtual spherical lights:
//! `cargo bench -p virtual-lights --bench mrcs [-- SCENE...]`.
//!
//! For the glossy spot-reflector (scenes/) and staircase2 (../shared/scenes) at 512² and 1 spp,
//! at about 10³, 10⁴ and 10⁵ VSLs (one light-path set each, 10-NN radii, the CLI's default 64
//! cone samples per strategy), it prints
//! - brute force: the time to gather every light at a subset of pixels (the 4 × 4 film pixels
//!   under every 8th reference pixel in x and y: 4096 of 262 144), exactly as the full render
//!   computes those pixels (`integrator::render_pixels`), and that time scaled to the whole film
//!   — a full brute-force render at 10⁵ lights would take hours here;
//! - MRCS with the CLI defaults (256 rows, 1024 columns): rows, clustering and column times of a
//!   full-film render, median of `MRCS_RUNS` runs (default 3; the image is the same each run);
//! - relMSE of the MRCS image against brute force on the subset pixels; against the path-traced
//!   reference (128²) for both on the 256 reference pixels the subset covers (film pixels
//!   averaged 4 × 4), and for MRCS on the whole film averaged to 128²;
//! - the speed-up: brute force (scaled) / MRCS (median).
//!
//! Environment: `MRCS_RUNS`, `MRCS_SIDE` (film side, default 512), `MRCS_TARGETS` (comma-separated
//! light counts), `MRCS_ROWS` and `MRCS_COLUMNS` (instead of the CLI defaults),
//! `RAYON_NUM_THREADS`.

mod common;

use common::{median, vpls_per_path};
use render::film::Image;
use render::image_io::read_exr;
use render::integrator::{self, RenderSettings, render_pixels};
use render::math::Rgb;
use render::scene::Scene;
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;
use std::time::Instant;
use virtual_lights::mrcs::{MrcsConfig, reduce_lights};
use virtual_lights::passes::max_bounce_for_depth;
use virtual_lights::vsl::radius::{RadiusRule, radii};
use virtual_lights::{LightShape, LightTracer, SphereLights, VplIntegrator, trace_vpls};

/// Every STRIDE-th reference pixel in x and y is covered by the brute-force subset.
const STRIDE: u32 = 8;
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
    let runs: usize = env_or("MRCS_RUNS", 3).max(1);
    let side: u32 = env_or("MRCS_SIDE", 512);
    let targets: Vec<u32> = std::env::var("MRCS_TARGETS")
        .ok()
        .map(|s| s.split(',').filter_map(|t| t.trim().parse().ok()).collect())
        .unwrap_or_else(|| vec![1_000, 10_000, 100_000]);
    let defaults = MrcsConfig::default();
    let config = MrcsConfig {
        rows: env_or("MRCS_ROWS", defaults.rows),
        columns: env_or("MRCS_COLUMNS", defaults.columns),
        unseen_rows: env_or("MRCS_UNSEEN_ROWS", defaults.unseen_rows),
    };
    println!(
        "threads {}; {side}² at 1 spp; MRCS {} rows, {} columns, median of {runs}; brute force under every {STRIDE}th reference pixel, scaled",
        rayon::current_num_threads(),
        config.rows,
        config.columns
    );
    println!(
        "{:<15} {:>7} {:>11} {:>11} {:>8} {:>8} {:>8} {:>9} {:>9} {:>10} {:>10} {:>9} {:>9} {:>8}",
        "scene",
        "VSLs",
        "brute sub s",
        "brute full",
        "rows s",
        "clust s",
        "cols s",
        "MRCS s",
        "speed-up",
        "vs brute",
        "MRCS v ref",
        "brute v ref",
        "MRCS film",
        "unseen"
    );
    let scenes: [(&str, PathBuf, PathBuf); 2] = [
        (
            "spot-reflector",
            root.join("scenes/spot-reflector/scene.xml"),
            root.join("scenes/spot-reflector/reference/ref-128x128.exr"),
        ),
        (
            "staircase2",
            root.join("../shared/scenes/staircase2/scene.xml"),
            root.join("../shared/references/staircase2/ref-128x128.exr"),
        ),
    ];
    for (name, path, reference_path) in scenes {
        if !wanted.is_empty() && !wanted.iter().any(|w| name.contains(w.as_str())) {
            continue;
        }
        let options = scene::LoadOptions {
            defines: vec![("integrator".into(), "path".into())],
        };
        let desc = match scene::load_file(&path, &options) {
            Ok(d) => d,
            Err(e) => {
                eprintln!("{e}");
                continue;
            }
        };
        let reference = match read_exr(&reference_path) {
            Ok(r) => r,
            Err(e) => {
                eprintln!("{}: {e}", reference_path.display());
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
        // Film pixels per reference pixel, in x and y (512 / 128 = 4).
        let (fx, fy) = (side / reference.width, side / reference.height);
        let covered: Vec<(u32, u32)> = (0..reference.height / STRIDE)
            .flat_map(|j| {
                (0..reference.width / STRIDE)
                    .map(move |i| (i * STRIDE + STRIDE / 2, j * STRIDE + STRIDE / 2))
            })
            .collect();
        let subset: Vec<(u32, u32)> = covered
            .iter()
            .flat_map(|&(rx, ry)| {
                (0..fy).flat_map(move |dy| (0..fx).map(move |dx| (rx * fx + dx, ry * fy + dy)))
            })
            .collect();
        let reference_at: Vec<Rgb> = covered
            .iter()
            .map(|&(rx, ry)| reference.pixels[(ry * reference.width + rx) as usize])
            .collect();
        // Means of consecutive runs of fx·fy subset pixels: the covered reference pixels.
        let downsample_subset = |px: &[Rgb]| -> Vec<Rgb> {
            px.chunks_exact((fx * fy) as usize)
                .map(|c| c.iter().fold(Rgb::ZERO, |a, &b| a + b) / c.len() as f32)
                .collect()
        };
        let downsample_film = |img: &Image| -> Vec<Rgb> {
            let mut out = vec![Rgb::ZERO; (reference.width * reference.height) as usize];
            for y in 0..side {
                for x in 0..side {
                    let r = ((y / fy) * reference.width + x / fx) as usize;
                    out[r] += img.pixels[(y * side + x) as usize] / (fx * fy) as f32;
                }
            }
            out
        };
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
            let brute_full_s = brute_subset_s * (side * side) as f64 / subset.len() as f64;

            let (mut rows_s, mut cluster_s, mut columns_s, mut total_s) =
                (Vec::new(), Vec::new(), Vec::new(), Vec::new());
            let mut image = None;
            let mut unseen = 0;
            for _ in 0..runs {
                let t0 = Instant::now();
                let reduced = reduce_lights(
                    &scene,
                    &brute,
                    &radius,
                    &config,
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
                rows_s.push(reduced.stats.rows_s);
                cluster_s.push(reduced.stats.cluster_s);
                unseen = reduced.stats.unseen_lights;
                image = Some(out.image);
            }
            let image = image.expect("at least one run");
            let mrcs_subset: Vec<Rgb> = subset
                .iter()
                .map(|&(x, y)| image.pixels[(y * side + x) as usize])
                .collect();
            let mrcs_s = median(total_s);
            println!(
                "{:<15} {:>7} {:>11.2} {:>11.1} {:>8.2} {:>8.2} {:>8.2} {:>9.2} {:>8.1}× {:>10.5} {:>10.4} {:>9.4} {:>9.4} {:>8}",
                name,
                vpls.len(),
                brute_subset_s,
                brute_full_s,
                median(rows_s),
                median(cluster_s),
                median(columns_s),
                mrcs_s,
                brute_full_s / mrcs_s,
                rel_mse(&mrcs_subset, &brute_subset),
                rel_mse(&downsample_subset(&mrcs_subset), &reference_at),
                rel_mse(&downsample_subset(&brute_subset), &reference_at),
                rel_mse(&downsample_film(&image), &reference.pixels),
                unseen,
            );
        }
    }
}
