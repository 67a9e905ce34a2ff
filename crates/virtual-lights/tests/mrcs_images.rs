//! Matrix row-column sampling on rendered images (docs/algorithms.md §6.9 tests): as many columns as
//! lights reproduces brute force exactly; a single light, or many coincident copies of one, is
//! exact with one column; the error against brute force falls as the columns grow.

mod common;

use common::load;
use render::film::Image;
use render::integrator::{self, RenderSettings};
use render::scene::Scene;
use std::sync::atomic::AtomicBool;
use virtual_lights::mrcs::{MrcsConfig, reduce_lights};
use virtual_lights::passes::{
    Clamp, Gather, LightModel, PassesOutput, PointOptions, SphereOptions, VplRenderConfig,
    max_bounce_for_depth, render_passes,
};
use virtual_lights::vsl::radius::RadiusRule;
use virtual_lights::{
    ClampMode, LightShape, LightTracer, PointLights, SphereLights, VplEmission, VplIntegrator,
    VplSet, trace_vpls,
};

fn settings(size: u32) -> RenderSettings {
    RenderSettings {
        width: size,
        height: size,
        spp: 1,
        seed: 21,
        spp_per_pass: 1,
    }
}

/// One pass of `n_paths` light paths, as points or (with `vsl`) spheres, gathered by `gather`.
fn one_pass(scene: &Scene, n_paths: u32, vsl: bool, gather: Gather, size: u32) -> PassesOutput {
    let config = VplRenderConfig {
        tracer: LightTracer {
            n_paths,
            max_bounce: max_bounce_for_depth(-1),
        },
        model: if vsl {
            LightModel::Spheres(SphereOptions {
                radius: RadiusRule::default(),
                max_samples: 16,
                progressive: false,
            })
        } else {
            LightModel::Points(PointOptions {
                emission: VplEmission::Full,
                clamp: Clamp::None,
                compensate: false,
                clamp_growth: None,
            })
        },
        max_depth: -1,
        hide_emitters: false,
        gather,
        gather_fraction: 1.0,
    };
    render_passes(scene, &config, &settings(size), 1, &mut |_, _| {})
}

fn rel_mse(a: &Image, b: &Image) -> f64 {
    let mut s = 0.0;
    for (x, y) in a.pixels.iter().zip(&b.pixels) {
        for c in 0..3 {
            let d = (x[c] - y[c]) as f64;
            s += d * d / ((y[c] as f64).powi(2) + 1e-2);
        }
    }
    s / (3 * a.pixels.len()) as f64
}

/// Test (i): with every pixel a row (16², 1 spp: each pixel's only camera sample) and as many
/// columns as lights, every seen light is its own cluster with scale 1, and the image is brute
/// force's bit for bit — for point lights and for spheres (each light's cone samples come from
/// its own generator, so a subset draws the same numbers). Lights no row sees then light no pixel
/// and are rightly left out. Cornell box, 60 light paths, seed 21.
#[test]
fn as_many_columns_as_lights_is_brute_force() {
    let scene = load("cornell-box", 16);
    for vsl in [false, true] {
        let brute = one_pass(&scene, 60, vsl, Gather::Brute, 16);
        let mrcs = one_pass(
            &scene,
            60,
            vsl,
            Gather::Mrcs(MrcsConfig {
                rows: 256,
                columns: 10_000,
                ..MrcsConfig::default()
            }),
            16,
        );
        let stats = mrcs.mrcs;
        assert_eq!((stats.rows, stats.passes), (256, 1));
        // Every light is a column of its own, seen or not (unseen ones light no pixel).
        assert_eq!(stats.columns as u64, stats.lights);
        assert!(stats.lights > 50, "{} lights", stats.lights);
        assert_eq!(
            mrcs.output.image.pixels, brute.output.image.pixels,
            "vsl = {vsl}"
        );
    }
}

/// Test (iv): a single light is exact with one column; so are 40 coincident copies of it at
/// 1/40 of its power (parallel columns form one cluster, and its representative's scale is 40),
/// to f32 rounding. Cornell box, 16², the first VPL of 20 light paths (seed 3).
#[test]
fn one_light_and_coincident_copies_are_exact_with_one_column() {
    let scene = load("cornell-box", 16);
    let traced = trace_vpls(
        &scene,
        &LightTracer {
            n_paths: 20,
            max_bounce: 4,
        },
        3,
        1,
    );
    let single = traced.subset(&[0]);
    let mut copies = VplSet {
        n_paths: single.n_paths,
        ..VplSet::default()
    };
    for _ in 0..40 {
        let mut v = single.get(0);
        v.power /= 40.0;
        copies.push(v);
    }
    let s = settings(16);
    let config = MrcsConfig {
        rows: 64,
        columns: 1,
        ..MrcsConfig::default()
    };
    for (set, label) in [(&single, "one light"), (&copies, "40 copies")] {
        for vsl in [false, true] {
            let radius = vec![0.05 * scene.bounding_sphere.1; set.len()];
            let full = VplIntegrator {
                vpls: set,
                lights: if vsl {
                    LightShape::Spheres(SphereLights {
                        radius: &radius,
                        max_samples: 16,
                    })
                } else {
                    LightShape::Points(PointLights {
                        emission: VplEmission::Full,
                        clamp: ClampMode::None,
                        compensate: false,
                    })
                },
                max_depth: -1,
                hide_emitters: true,
                light_scale: None,
                gather_fraction: 1.0,
            };
            let reduced = reduce_lights(&scene, &full, &radius, &config, (16, 16), s.seed);
            assert_eq!(reduced.global.vpls.len(), 1, "{label}");
            assert_eq!(reduced.stats.unseen_lights, 0, "{label}");
            let columns = reduced.integrator(&full);
            let cancel = AtomicBool::new(false);
            let a = integrator::render(&scene, &full, &s, &|_, _| {}, &cancel).image;
            let b = integrator::render(&scene, &columns, &s, &|_, _| {}, &cancel).image;
            let mean: f64 = a.pixels.iter().map(|p| p.x as f64).sum::<f64>();
            assert!(mean > 0.0, "{label}: the light lights nothing");
            for (p, (x, y)) in a.pixels.iter().zip(&b.pixels).enumerate() {
                for c in 0..3 {
                    assert!(
                        (x[c] - y[c]).abs() <= 1e-5 * x[c].abs().max(1e-6),
                        "{label}, vsl = {vsl}, pixel {p}: {} vs {}",
                        x[c],
                        y[c]
                    );
                }
            }
        }
    }
}

/// Held-out rows (`slice_held_out`) check a slice's stop; with no nearest rows beyond the image
/// blocks (`slice_neighbours` 0) and no probes a slice has nothing to check against and refines
/// as with tolerance 0, the same image bit for bit, while the in-sample stop at the same
/// tolerance ends earlier (so the comparison tells them apart); with 8 nearest rows, those held
/// out stop the slices before the cap. Spot-reflector as spheres, 40², 400 light paths, 16
/// global clusters, a cap of 256 per slice.
#[test]
fn a_slice_with_nothing_held_out_refines_to_the_cap() {
    let scene = load("spot-reflector", 40);
    let base = MrcsConfig {
        rows: 100,
        columns: 16,
        slice_columns: 256,
        slice_neighbours: 0,
        slice_probes: 0,
        ..MrcsConfig::default()
    };
    let run = |config| one_pass(&scene, 400, true, Gather::Mrcs(config), 40);
    let held_out = run(MrcsConfig {
        slice_held_out: true,
        ..base
    });
    let capped = run(MrcsConfig {
        slice_tolerance: 0.0,
        ..base
    });
    let in_sample = run(base);
    assert_eq!(held_out.output.image.pixels, capped.output.image.pixels);
    assert_eq!(held_out.mrcs.slice_columns, capped.mrcs.slice_columns);
    assert!(
        in_sample.mrcs.slice_columns < capped.mrcs.slice_columns,
        "the in-sample stop ended at {} per slice, the cap's {}",
        in_sample.mrcs.slice_columns,
        capped.mrcs.slice_columns
    );
    // With 8 nearest rows some are not image neighbours: held out, they are what can stop a
    // slice before the cap.
    let checked = run(MrcsConfig {
        slice_held_out: true,
        slice_neighbours: 8,
        ..base
    });
    assert!(
        checked.mrcs.slice_columns < capped.mrcs.slice_columns,
        "held-out rows stopped nothing: {} per slice",
        checked.mrcs.slice_columns
    );
}

/// Test (iii): on the glossy spot-reflector as spheres (40², 400 light paths, seed 21), relMSE
/// against brute force falls as the columns grow 16 → 64 → 256: the global clusters without
/// slices, and the clusters per slice from 16 global ones.
#[test]
fn error_against_brute_force_falls_as_columns_grow() {
    let scene = load("spot-reflector", 40);
    let brute = one_pass(&scene, 400, true, Gather::Brute, 40).output.image;
    for sliced in [false, true] {
        let errors: Vec<f64> = [16u32, 64, 256]
            .iter()
            .map(|&count| {
                let config = if sliced {
                    MrcsConfig {
                        rows: 100,
                        columns: 16,
                        slice_columns: count,
                        ..MrcsConfig::default()
                    }
                } else {
                    MrcsConfig {
                        rows: 100,
                        columns: count,
                        slice_columns: 0,
                        ..MrcsConfig::default()
                    }
                };
                let out = one_pass(&scene, 400, true, Gather::Mrcs(config), 40);
                assert!(out.mrcs.lights > 600, "{} lights", out.mrcs.lights);
                rel_mse(&out.output.image, &brute)
            })
            .collect();
        eprintln!("slices {sliced}: relMSE against brute force at 16, 64, 256 columns: {errors:?}");
        assert!(
            errors[0] > errors[1] && errors[1] > errors[2],
            "slices {sliced}: errors {errors:?}"
        );
    }
}
