//! Image-level VSL tests (docs/algorithms.md §5.11 T6 and T7) on the bundled scenes:
//! - T6: at a fixed VPL set, shrinking the radius turns the VSL image into the unclamped VPL
//!   image (the far-field limit, relative difference ≈ (r/d)²/4 per pair);
//! - T7: progressive radius shrinking moves the average of passes towards the path-traced
//!   reference on the glossy spot-reflector scene, where large fixed radii blur energy away.

mod common;

use common::load;
use render::film::Image;
use render::integrator::{self, PathTracer, RenderSettings};
use render::scene::Scene;
use std::sync::atomic::AtomicBool;
use virtual_lights::passes::{
    Gather, LightModel, SphereOptions, VplRenderConfig, max_bounce_for_depth, render_passes,
};
use virtual_lights::vsl::radius::RadiusRule;
use virtual_lights::{
    ClampMode, LightShape, LightTracer, PointLights, SphereLights, VplEmission, VplIntegrator,
    trace_vpls,
};

fn settings(size: u32, spp: u32) -> RenderSettings {
    RenderSettings {
        width: size,
        height: size,
        spp,
        seed: 5,
        spp_per_pass: spp,
    }
}

fn render(scene: &Scene, integrator: &dyn integrator::Integrator, s: &RenderSettings) -> Image {
    integrator::render(scene, integrator, s, &|_, _| {}, &AtomicBool::new(false)).image
}

/// T6 on cornell-box (24², one set of 200 light paths, seed 5): with every radius a fraction f
/// of the scene radius, the median per-pixel relative difference from the VPL image falls with
/// f, and is below 10⁻³ for f = 0.01 (r/d ≲ 0.05 for most pairs, so (r/d)²/4 ≲ 10⁻³).
#[test]
fn t6_small_spheres_give_the_vpl_image() {
    let scene = load("cornell-box", 24);
    let vpls = trace_vpls(
        &scene,
        &LightTracer {
            n_paths: 200,
            max_bounce: max_bounce_for_depth(-1),
        },
        5,
        1,
    );
    let base = VplIntegrator {
        vpls: &vpls,
        lights: LightShape::Points(PointLights {
            emission: VplEmission::Full,
            clamp: ClampMode::None,
            compensate: false,
        }),
        max_depth: -1,
        hide_emitters: false,
        light_scale: None,
        gather_fraction: 1.0,
    };
    let s = settings(24, 1);
    let vpl_image = render(&scene, &base, &s);
    let scene_radius = scene.bounding_sphere.1;
    let median_rel_diff = |fraction: f32| {
        let radius = vec![fraction * scene_radius; vpls.len()];
        let vsl = VplIntegrator {
            lights: LightShape::Spheres(SphereLights {
                radius: &radius,
                max_samples: 64,
            }),
            ..base
        };
        let img = render(&scene, &vsl, &s);
        let mut d: Vec<f32> = img
            .pixels
            .iter()
            .zip(&vpl_image.pixels)
            .map(|(a, b)| (a.x - b.x).abs() / (b.x.abs() + 1e-3))
            .collect();
        d.sort_by(f32::total_cmp);
        d[d.len() / 2]
    };
    let (big, small) = (median_rel_diff(0.05), median_rel_diff(0.01));
    assert!(
        small < 1e-3,
        "median relative difference {small} at f = 0.01"
    );
    assert!(small < big, "f = 0.01: {small}, f = 0.05: {big}");
}

/// Mean over the image of each pass (recovered from the running means).
fn pass_means(
    scene: &Scene,
    config: &VplRenderConfig,
    s: &RenderSettings,
    passes: u32,
) -> Vec<f64> {
    let mut means = Vec::new();
    let mut previous = 0.0f64;
    render_passes(scene, config, s, passes, &mut |t, running| {
        let m = running.image().mean();
        means.push(m * t as f64 - previous * (t - 1) as f64);
        previous = m;
    });
    means
}

/// T7 on spot-reflector (32², 100 light paths per pass, 12 passes, seed 5; reference: the path
/// tracer, 256 spp): with radii three times the 10-NN distance, the fixed-radius average loses
/// energy to blur; shrinking the radii per pass removes a clear part of that loss. Both runs
/// share their VPL sets, so their noise is common and the difference of their biases is
/// systematic; it must exceed 4 standard errors of the per-pass differences.
#[test]
fn t7_progressive_radii_move_towards_the_reference() {
    let scene = load("spot-reflector", 32);
    let tracer = PathTracer {
        max_depth: 65,
        rr_depth: 5,
        hide_emitters: false,
    };
    let reference = render(&scene, &tracer, &settings(32, 256)).mean();
    let config = |progressive: bool| VplRenderConfig {
        tracer: LightTracer {
            n_paths: 100,
            max_bounce: max_bounce_for_depth(65),
        },
        model: LightModel::Spheres(SphereOptions {
            radius: RadiusRule::Knn { k: 10, scale: 3.0 },
            max_samples: 16,
            progressive: progressive.then_some(2.0 / 3.0).is_some(),
        }),
        max_depth: 65,
        hide_emitters: false,
        gather: Gather::Brute,
        gather_fraction: 1.0,
    };
    let s = settings(32, 1);
    let fixed = pass_means(&scene, &config(false), &s, 12);
    let shrinking = pass_means(&scene, &config(true), &s, 12);
    let n = fixed.len() as f64;
    let bias = |m: &[f64]| m.iter().sum::<f64>() / n / reference - 1.0;
    let diffs: Vec<f64> = fixed
        .iter()
        .zip(&shrinking)
        .map(|(a, b)| (b - a) / reference)
        .collect();
    let mean_diff = diffs.iter().sum::<f64>() / n;
    let se = (diffs.iter().map(|d| (d - mean_diff).powi(2)).sum::<f64>() / (n - 1.0) / n).sqrt();
    let (b_fixed, b_prog) = (bias(&fixed), bias(&shrinking));
    println!(
        "bias fixed {b_fixed:+.4}, progressive {b_prog:+.4}, difference {mean_diff:+.4} ± {se:.4}"
    );
    assert!(
        b_fixed < 0.0,
        "large fixed radii should lose energy: {b_fixed}"
    );
    assert!(b_prog.abs() < b_fixed.abs(), "{b_prog} vs {b_fixed}");
    assert!(mean_diff > 4.0 * se, "{mean_diff} ± {se}");
}
