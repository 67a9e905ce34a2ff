//! Closed-form checks of VPL generation and gathering inside a closed, uniformly emitting
//! diffuse sphere (docs/algorithms.md §8.3): radius R, albedo a, emitted radiance L_e, normals
//! inwards. Total power Φ = π · 4πR² · L_e; every light path stays inside, so the expected VPL
//! power at bounce k is Φ a^{k−1}; the radiance everywhere is L_e/(1 − a). On a sphere
//! cos θ_x = cos θ_y = d/2R, so G = 1/(4R²) for every pair: no singularity, and a geometry clamp
//! b < 1/(4R²) scales all indirect light by 4R²b.

use render::bsdf::{Bsdf, BsdfModel, Diffuse};
use render::camera::PerspectiveCamera;
use render::film::{FilmDesc, ReconstructionFilter};
use render::geometry::{ShapeGeometry, Sphere};
use render::integrator::RenderSettings;
use render::math::{Rgb, Vec3};
use render::scene::{Scene, SceneDescription, ShapeDesc};
use virtual_lights::VplEmission;
use virtual_lights::light_tracer::{LightTracer, trace_vpls};
use virtual_lights::mis::merging::{DEFAULT_RADIUS_FRACTION, Merge};
use virtual_lights::mis::{MisConfig, Mix, render_mis};
use virtual_lights::passes::{
    Clamp, Gather, LightModel, PointOptions, VplRenderConfig, render_passes,
};

const R: f32 = 1.0;

fn furnace(albedo: f32, le: f32) -> Scene {
    Scene::build(SceneDescription {
        shapes: vec![ShapeDesc {
            name: "sphere".into(),
            geometry: ShapeGeometry::Sphere(Sphere {
                center: Vec3::ZERO,
                radius: R,
                flip_normals: true,
            }),
            bsdf: 0,
            area_radiance: Some(Rgb::splat(le).into()),
        }],
        bsdfs: vec![Bsdf::new(BsdfModel::Diffuse(Diffuse {
            reflectance: Rgb::splat(albedo).into(),
        }))],
        camera: PerspectiveCamera {
            fov_deg: 60.0,
            ..Default::default()
        }
        .into(),
        film: FilmDesc {
            width: 8,
            height: 8,
            filter: ReconstructionFilter::Box { radius: 0.5 },
        },
        spp: 1,
        ..Default::default()
    })
}

/// E[Σ_{bounce k} Φ] = Φ a^{k−1}; tolerance 5 standard errors of the per-path sums.
#[test]
fn vpl_power_per_bounce_matches_closed_form() {
    let (albedo, le) = (0.6f32, 2.0f32);
    let scene = furnace(albedo, le);
    let n_paths = 20_000;
    let vpls = trace_vpls(
        &scene,
        &LightTracer {
            n_paths,
            max_bounce: 6,
        },
        5,
        1,
    );
    let phi = std::f64::consts::PI * 4.0 * std::f64::consts::PI * (R * R) as f64 * le as f64;
    // Per-path sums per bounce, for the standard error.
    let mut per_path = vec![[0.0f64; 6]; n_paths as usize];
    for i in 0..vpls.len() {
        per_path[vpls.path[i] as usize][vpls.bounce[i] as usize - 1] += vpls.power[i].x as f64;
    }
    for k in 0..6 {
        let xs: Vec<f64> = per_path.iter().map(|p| p[k]).collect();
        let mean: f64 = xs.iter().sum::<f64>();
        let n = xs.len() as f64;
        let var = xs.iter().map(|x| (x - mean / n).powi(2)).sum::<f64>() / (n - 1.0);
        let se = (var * n).sqrt();
        let expected = phi * (albedo as f64).powi(k as i32);
        assert!(
            (mean - expected).abs() < 5.0 * se + 1e-5 * expected,
            "bounce {}: total {mean:.4} expected {expected:.4} (5σ = {:.4})",
            k + 1,
            5.0 * se
        );
    }
}

fn render_mean(scene: &Scene, clamp: Clamp, passes: u32, progressive: Option<f32>) -> (f64, f64) {
    render_mean_with(scene, clamp, passes, progressive, false, 1.0).0
}

/// Image mean, its standard error and the shadow rays traced. The standard error is that of
/// the per-pass image means (each pass's pixels share one VPL set, so their errors are
/// correlated and the per-pixel spread would understate it).
fn render_mean_with(
    scene: &Scene,
    clamp: Clamp,
    passes: u32,
    progressive: Option<f32>,
    compensate: bool,
    gather_fraction: f32,
) -> ((f64, f64), u64) {
    let config = VplRenderConfig {
        tracer: LightTracer {
            n_paths: 256,
            max_bounce: 256,
        },
        model: LightModel::Points(PointOptions {
            emission: VplEmission::Full,
            clamp,
            compensate,
            clamp_growth: progressive,
        }),
        max_depth: -1,
        hide_emitters: false,
        gather: Gather::Brute,
        gather_fraction,
    };
    // Gathering at a fraction of the samples needs several samples per pixel.
    let spp = if gather_fraction < 1.0 { 10 } else { 1 };
    let settings = RenderSettings {
        width: 8,
        height: 8,
        spp,
        seed: 17,
        spp_per_pass: spp,
    };
    // The running mean after pass t is m_t, so pass t's own image mean is t·m_t − (t−1)·m_{t−1}.
    let mut pass_means = Vec::new();
    let mut previous = 0.0f64;
    let out = render_passes(scene, &config, &settings, passes, &mut |t, sums| {
        let m = sums.image().mean();
        pass_means.push(t as f64 * m - (t as f64 - 1.0) * previous);
        previous = m;
    });
    let n = pass_means.len() as f64;
    let mean = pass_means.iter().sum::<f64>() / n;
    let var = pass_means.iter().map(|p| (p - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (
        (out.output.image.mean(), (var / n).sqrt()),
        out.output.counters.shadow,
    )
}

/// Unclamped VPLs plus direct light converge to L_e/(1 − a) (5 standard errors between passes).
#[test]
fn unclamped_vpls_converge_to_furnace_radiance() {
    let scene = furnace(0.5, 1.0);
    let (mean, se) = render_mean(&scene, Clamp::None, 24, None);
    assert!(
        (mean - 2.0).abs() < 5.0 * se + 1e-4,
        "mean {mean} expected 2 (se {se})"
    );
}

/// A geometry clamp below G = 1/(4R²) scales the indirect part (L − L_e − a·L_e direct) by 4R²b.
#[test]
fn geometry_clamp_scales_indirect_light_as_predicted_and_is_monotone() {
    let scene = furnace(0.5, 1.0);
    let g = 1.0 / (4.0 * R * R) as f64;
    let mut last = 0.0;
    for b in [0.05f32, 0.1, 0.2, 1.0, f32::INFINITY] {
        let (mean, se) = render_mean(&scene, Clamp::Geometry(Some(b)), 24, None);
        // Direct part: L_e + a L_e; indirect (VPLs): a² L_e/(1 − a) scaled by min(1, b/G).
        let scale = (b as f64 / g).min(1.0);
        let expected = 1.0 + 0.5 + 0.25 / 0.5 * scale;
        assert!(
            (mean - expected).abs() < 5.0 * se + 1e-4,
            "b {b}: mean {mean} expected {expected} (se {se})"
        );
        // Same seed, same VPLs: only the clamp differs, so the energy is exactly monotone.
        assert!(
            mean >= last * (1.0 - 1e-6),
            "energy must not decrease with b: {mean} < {last}"
        );
        last = mean;
    }
}

/// VPL generation and gathering give bit-identical images on 1 and 2 threads.
#[test]
fn vpl_render_is_identical_for_one_and_two_threads() {
    let scene = furnace(0.5, 1.0);
    let config = VplRenderConfig {
        tracer: LightTracer {
            n_paths: 300,
            max_bounce: 8,
        },
        model: LightModel::Points(PointOptions {
            emission: VplEmission::Full,
            clamp: Clamp::Geometry(Some(0.1)),
            compensate: true,
            clamp_growth: Some(2.0 / 3.0),
        }),
        max_depth: -1,
        hide_emitters: false,
        gather: Gather::Brute,
        gather_fraction: 0.5,
    };
    let settings = RenderSettings {
        width: 8,
        height: 8,
        spp: 4,
        seed: 99,
        spp_per_pass: 4,
    };
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            render_passes(&scene, &config, &settings, 2, &mut |_, _| {})
                .output
                .image
                .pixels
        })
    };
    let one = run(1);
    let two = run(2);
    assert!(
        one.iter()
            .zip(&two)
            .all(|(a, b)| a.to_array().map(f32::to_bits) == b.to_array().map(f32::to_bits))
    );
}

/// With the geometry clamp at b = 0.1 < G = 1/(4R²) every pair loses 60%; Kollig–Keller
/// compensation recovers it, and the image converges to L_e/(1 − a) again.
#[test]
fn compensated_geometry_clamp_converges_to_furnace_radiance() {
    let scene = furnace(0.5, 1.0);
    let ((mean, se), _) = render_mean_with(&scene, Clamp::Geometry(Some(0.1)), 24, None, true, 1.0);
    assert!(
        (mean - 2.0).abs() < 5.0 * se + 1e-4,
        "mean {mean} expected 2 (se {se})"
    );
    let (clamped, _) = render_mean(&scene, Clamp::Geometry(Some(0.1)), 24, None);
    assert!(
        clamped < 1.9,
        "the clamp alone must lose energy here: {clamped}"
    );
}

/// Gathering at 3 of each pixel's 10 camera samples, weighted 10/3, keeps the furnace at
/// L_e/(1 − a) = 2 — unclamped, and with the clamp compensated, whose gather rays are skipped
/// with the gather — within 5 standard errors of the 8 passes' spread (an unweighted skip would
/// give 1.5 + 0.3 · 0.5 = 1.65, some 170 standard errors away), while tracing 30% of the VPL
/// shadow rays (up to the spread of the VPL count between samples: 2% allowed).
#[test]
fn gathering_at_a_fraction_of_the_samples_is_unbiased_and_skips_the_rest() {
    let scene = furnace(0.5, 1.0);
    let f = 0.3;
    for (clamp, compensate) in [(Clamp::None, false), (Clamp::Geometry(Some(0.1)), true)] {
        let ((mean, se), _) = render_mean_with(&scene, clamp, 8, None, compensate, f);
        assert!(
            (mean - 2.0).abs() < 5.0 * se + 1e-4,
            "{clamp:?}: mean {mean} expected 2 (se {se})"
        );
    }
    // Shadow rays: one next-event ray per sample (8 passes × 64 pixels × 10 samples), plus one
    // per VPL at the gathering samples; at fraction 1 (1 sample per pixel) every sample gathers.
    let ((_, _), all) = render_mean_with(&scene, Clamp::None, 8, None, false, 1.0);
    let ((_, _), some) = render_mean_with(&scene, Clamp::None, 8, None, false, f);
    let vpl_rays_per_sample =
        |rays: u64, spp: f64| (rays as f64 - 8.0 * 64.0 * spp) / (8.0 * 64.0 * spp);
    let ratio = vpl_rays_per_sample(some, 10.0) / vpl_rays_per_sample(all, 1.0);
    assert!(
        (ratio - f as f64).abs() < 0.02,
        "VPL shadow rays per sample: {ratio} of all, expected {f}"
    );
}

/// `mis` with connections (K = 2, one light path per camera sample) converges to L_e/(1 − a):
/// 24 passes of 8² pixels, 5 standard errors of the per-pass image means (a pass's pixels share
/// one light cache).
#[test]
fn mis_converges_to_furnace_radiance() {
    let scene = furnace(0.5, 1.0);
    let config = MisConfig {
        max_depth: -1,
        rr_depth: 5,
        hide_emitters: false,
        mix: Some(Mix {
            connections: 2,
            light_paths: 1.0,
            merge: Merge::Off,
        }),
        merge_radius: DEFAULT_RADIUS_FRACTION,
    };
    let mut pass_means = Vec::new();
    let mut previous = 0.0f64;
    let (out, stats) = render_mis(&scene, &config, (8, 8), 23, 24, &mut |t, sums| {
        let m = sums.image().mean();
        pass_means.push(t as f64 * m - (t as f64 - 1.0) * previous);
        previous = m;
    });
    let n = pass_means.len() as f64;
    let mean = pass_means.iter().sum::<f64>() / n;
    let var = pass_means.iter().map(|p| (p - mean).powi(2)).sum::<f64>() / (n - 1.0);
    let se = (var / n).sqrt();
    assert!(stats.connections > 0, "no connection was made");
    assert!(
        (out.image.mean() - 2.0).abs() < 5.0 * se + 1e-4,
        "mean {} expected 2 (se {se})",
        out.image.mean()
    );
}

/// The pilot, the light caches and the camera passes of `mis` give bit-identical images on 1
/// and 2 threads.
#[test]
fn mis_render_is_identical_for_one_and_two_threads() {
    let scene = furnace(0.5, 1.0);
    let config = MisConfig {
        max_depth: 6,
        rr_depth: 3,
        hide_emitters: false,
        mix: None,
        merge_radius: DEFAULT_RADIUS_FRACTION,
    };
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let (out, stats) = render_mis(&scene, &config, (16, 16), 4, 3, &mut |_, _| {});
            (out.image.pixels, stats.mix)
        })
    };
    let (one, mix_one) = run(1);
    let (two, mix_two) = run(2);
    assert_eq!(mix_one, mix_two, "the pilot chose differently");
    assert!(
        one.iter()
            .zip(&two)
            .all(|(a, b)| a.to_array() == b.to_array()),
        "images differ between 1 and 2 threads"
    );
}
