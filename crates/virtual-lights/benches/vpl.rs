//! Many-light throughput: `cargo bench -p virtual-lights --bench vpl [-- SCENE...]`.
//!
//! For cornell-box (diffuse) and spot-reflector (glossy: a spot light on rough copper), at about
//! 10³, 10⁴ and 10⁵ VPLs, it prints
//! - VPL generation: light paths and VPLs stored per second (`trace_vpls`, all threads);
//! - gather: VPL·pixel evaluations per second and shadow rays per second for one pass of the
//!   `vpl` integrator (full BSDF emission, no clamp, 1 spp) at a resolution chosen so that each
//!   row does a similar amount of work (128², 64², 32² pixels);
//! - at 10³ and 10⁴, the same set as virtual spherical lights (10-NN radii) on a quarter of the
//!   side: VSL·pixel evaluations and shadow rays per second, and cone samples per evaluation.
//!
//! The light-path count for a target VPL count comes from a calibration run (VPLs per path
//! depend on the scene's albedo). Each figure is the median of 3 runs. Thread count: rayon's
//! default (`RAYON_NUM_THREADS` to change it).

mod common;

use common::{median, vpls_per_path};
use render::integrator::{self, RenderSettings};
use render::math::Vec2;
use render::sampling::Pcg32;
use render::scene::Scene;
use std::path::Path;
use std::sync::atomic::AtomicBool;
use std::time::Instant;
use virtual_lights::passes::max_bounce_for_depth;
use virtual_lights::vsl::ends::{LightEnd, ReceiverEnd};
use virtual_lights::vsl::radius::{RadiusRule, radii};
use virtual_lights::vsl::{ConeGeometry, Strategies, estimate};
use virtual_lights::{
    ClampMode, LightShape, LightTracer, PointLights, SphereLights, VplEmission, VplIntegrator,
    VplSet, trace_vpls,
};

const RUNS: usize = 3;

/// Median seconds of one 1-spp pass of `integrator` on `side`² pixels, and its shadow rays.
fn time_one_pass(scene: &Scene, integrator: &VplIntegrator, side: u32) -> (f64, u64) {
    let settings = RenderSettings {
        width: side,
        height: side,
        spp: 1,
        seed: 3,
        spp_per_pass: 1,
    };
    let mut times = Vec::new();
    let mut shadow = 0u64;
    for _ in 0..RUNS {
        let t0 = Instant::now();
        let out = integrator::render(
            scene,
            integrator,
            &settings,
            &|_, _| {},
            &AtomicBool::new(false),
        );
        times.push(t0.elapsed().as_secs_f64());
        shadow = out.counters.shadow;
    }
    (median(times), shadow)
}

/// The same VPL set as virtual spherical lights (10-NN radii, at most 64 samples per strategy)
/// on `side`² pixels: VSL·pixel evaluations per second, shadow rays per second, and the mean
/// number of cone-integral samples per evaluation (over the camera's first hits, before
/// visibility; 0 for far-field and culled pairs).
fn vsl_row(scene: &Scene, vpls: &VplSet, max_depth: i32, side: u32) {
    let radius = radii(
        &vpls.position,
        RadiusRule::default(),
        scene.bounding_sphere.1,
    );
    let integrator = VplIntegrator {
        vpls,
        lights: LightShape::Spheres(SphereLights {
            radius: &radius,
            max_samples: 64,
        }),
        max_depth,
        hide_emitters: false,
        light_scale: None,
        gather_fraction: 1.0,
    };
    let (t, shadow) = time_one_pass(scene, &integrator, side);
    // Samples per evaluation at the first hits of a 16 × 16 grid of camera rays.
    let (mut samples, mut evals) = (0u64, 0u64);
    let mut rng = Pcg32::new(1, 1);
    let camera = scene.camera.prepare(16, 16);
    for j in 0..16 {
        for i in 0..16 {
            let (ray, t_max) = camera.ray(Vec2::new(i as f32 + 0.5, j as f32 + 0.5), Vec2::ZERO);
            let Some(hit) = scene.accel.closest_hit(&ray, t_max) else {
                continue;
            };
            let sp = scene.surface_point(&hit);
            let bsdf = scene.bsdf_of(hit.shape);
            let receiver = ReceiverEnd::new(&sp, bsdf, sp.shading.to_local(-ray.dir));
            for (k, &r) in radius.iter().enumerate() {
                let v = vpls.get(k);
                let Some(light) = LightEnd::new(&v, scene.bsdf_of(v.shape)) else {
                    continue;
                };
                let to = v.position - sp.p;
                let dist = to.length();
                let g = ConeGeometry {
                    axis: to / dist,
                    dist,
                    radius: r,
                };
                samples += estimate(&receiver, &light, v.power, g, 64, Strategies::ALL, &mut rng)
                    .samples as u64;
                evals += 1;
            }
        }
    }
    println!(
        "{:<15} {:>8} {:>8} {:>12} {:>12} {:>7} {:>14.3e} {:>14.3e}   VSL, {:.1} samples per evaluation",
        "  as VSLs",
        "",
        vpls.len(),
        "",
        "",
        side * side,
        vpls.len() as f64 * (side * side) as f64 / t,
        shadow as f64 / t,
        samples as f64 / evals.max(1) as f64,
    );
}

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let wanted: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with('-'))
        .collect();
    println!(
        "threads {}; medians of {RUNS} runs",
        rayon::current_num_threads()
    );
    println!(
        "{:<15} {:>8} {:>8} {:>12} {:>12} {:>7} {:>14} {:>14}",
        "scene", "paths", "VPLs", "paths/s", "VPLs/s", "pixels", "VPL·px/s", "shadow rays/s"
    );
    for name in ["cornell-box", "spot-reflector"] {
        if !wanted.is_empty() && !wanted.iter().any(|w| name.contains(w.as_str())) {
            continue;
        }
        let path = root.join("scenes").join(name).join("scene.xml");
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
        let max_depth = desc.integrator.max_depth;
        let scene = Scene::build(desc);
        let max_bounce = max_bounce_for_depth(max_depth);
        let per_path = vpls_per_path(&scene, max_bounce);
        for (target, side) in [(1_000u32, 128u32), (10_000, 64), (100_000, 32)] {
            let tracer = LightTracer {
                n_paths: ((target as f64 / per_path).round() as u32).max(1),
                max_bounce,
            };
            let mut gen_times = Vec::new();
            let mut vpls = None;
            for run in 0..RUNS {
                let t0 = Instant::now();
                let set = trace_vpls(&scene, &tracer, 7, run as u64 + 1);
                gen_times.push(t0.elapsed().as_secs_f64());
                vpls = Some(set);
            }
            let vpls = vpls.unwrap();
            let gen_t = median(gen_times);
            let integrator = VplIntegrator {
                vpls: &vpls,
                lights: LightShape::Points(PointLights {
                    emission: VplEmission::Full,
                    clamp: ClampMode::None,
                    compensate: false,
                }),
                max_depth,
                hide_emitters: false,
                light_scale: None,
                gather_fraction: 1.0,
            };
            let (t, shadow) = time_one_pass(&scene, &integrator, side);
            let pixels = (side * side) as f64;
            println!(
                "{:<15} {:>8} {:>8} {:>12.3e} {:>12.3e} {:>7} {:>14.3e} {:>14.3e}",
                name,
                tracer.n_paths,
                vpls.len(),
                tracer.n_paths as f64 / gen_t,
                vpls.len() as f64 / gen_t,
                side * side,
                vpls.len() as f64 * pixels / t,
                shadow as f64 / t,
            );
            if target <= 10_000 {
                vsl_row(&scene, &vpls, max_depth, side / 4);
            }
        }
    }
}
