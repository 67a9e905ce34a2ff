//! The `sunsky` emitter: radiance against values printed by Mitsuba 3.9.1's plugin
//! (`scripts/sunsky_mitsuba_values.py`, scalar_rgb, `emitter.eval` along each direction), the
//! sun position from date and place against Mitsuba's, χ² of direct sampling against
//! `pdf_direct`, and the mean direct-sample and emission weights against an independent
//! quadrature of the radiance (∫ L dω and the power through the bounding disc).

use render::emitter::sunsky::{DateTimePlace, sun_direction_from_time};
use render::emitter::{Emitter, SunskyEmitter, SunskyParams};
use render::math::{Mat4, Rgb, Vec2, Vec3};
use render::sampling::Pcg32;
use std::f64::consts::PI;
use testkit::chi2::Chi2Test;

/// Number of χ² tests in this file (Šidák correction).
const TESTS: usize = 2;

fn v3(w: [f64; 3]) -> Vec3 {
    Vec3::new(w[0] as f32, w[1] as f32, w[2] as f32)
}

fn a3(v: Vec3) -> [f64; 3] {
    [v.x as f64, v.y as f64, v.z as f64]
}

fn sun(elevation: f64, azimuth: f64) -> Vec3 {
    let (e, a) = (elevation.to_radians(), azimuth.to_radians());
    v3([e.cos() * a.cos(), e.cos() * a.sin(), e.sin()])
}

fn emitter(p: SunskyParams) -> SunskyEmitter {
    SunskyEmitter::new(&p).unwrap()
}

/// Relative agreement per channel within `tol`: the datasets are the same f32 values and only
/// the arithmetic differs (f64 interpolation here, f32 in Mitsuba), which measured up to
/// 2·10⁻⁶ for the sky and the uniform disc and 7·10⁻⁵ off the limb-darkened disc's centre
/// (where the f32 cos ψ of a direction 0.8 radii out is sensitive to rounding).
fn check(e: &SunskyEmitter, cases: &[([f64; 3], [f64; 3])], what: &str, tol: f64) {
    for (d, want) in cases {
        let got = e.eval(v3(*d).normalize());
        for c in 0..3 {
            let (g, w) = (got[c] as f64, want[c]);
            assert!(
                (g - w).abs() <= tol * w.abs() + 1e-12,
                "{what}: direction {d:?} channel {c}: ours {g}, Mitsuba {w}"
            );
        }
    }
}

#[test]
fn sky_and_sun_radiance_match_mitsuba() {
    let default = emitter(SunskyParams {
        sun_direction: sun(35.0, 40.0),
        ..Default::default()
    });
    check(
        &default,
        &[
            (
                [0.0, 0.0, 1.0],
                [1.8780226e-02, 3.4681208e-02, 6.9905467e-02],
            ),
            (
                [1.0, 0.0, 0.2],
                [1.2439634e-01, 1.7600006e-01, 2.3582841e-01],
            ),
            (
                [-0.3, 0.8, 0.5],
                [4.3101672e-02, 7.3296688e-02, 1.2548259e-01],
            ),
            (
                [0.2, -0.5, 0.05],
                [1.0430304e-01, 1.5570387e-01, 2.0299402e-01],
            ),
            (
                [0.627506872, 0.526540785, 0.573576436],
                [2.0755463e+04, 1.6636996e+04, 1.1582681e+04],
            ),
            ([0.3, 0.1, -0.2], [0.0, 0.0, 0.0]),
        ],
        "default",
        2e-5,
    );
    // Turbidity between two tabulated levels, coloured albedo, both scales, a 2° sun: the disc
    // edge lies between the last two directions (0.9° and 1.1° off the sun's centre).
    let turbid = emitter(SunskyParams {
        sun_direction: sun(12.0, -70.0),
        turbidity: 6.5,
        albedo: Rgb::new(0.1, 0.5, 0.9),
        sky_scale: 2.0,
        sun_scale: 0.5,
        sun_aperture: 2.0,
        ..Default::default()
    });
    check(
        &turbid,
        &[
            (
                [0.0, 0.0, 1.0],
                [2.9258154e-02, 4.8559517e-02, 7.9642951e-02],
            ),
            (
                [0.5, 0.5, 0.3],
                [7.9834029e-02, 1.2030359e-01, 1.5874755e-01],
            ),
            (
                [0.0, -1.0, 0.3],
                [8.1148463e-01, 6.7246807e-01, 4.3675119e-01],
            ),
            (
                [0.334546183, -0.919158082, 0.207911691],
                [3.7082236e+02, 2.3028606e+02, 9.8288322e+01],
            ),
            (
                [0.349264961, -0.913672469, 0.207886041],
                [3.7080466e+02, 2.3027026e+02, 9.8286530e+01],
            ),
            (
                [0.352524225, -0.912422781, 0.207873375],
                [2.4144602e+00, 1.8124828e+00, 9.1282606e-01],
            ),
        ],
        "turbid",
        2e-5,
    );
    // The limb-darkened sun: the centre, 0.8 of the radius off it, and the sky.
    let complex = emitter(SunskyParams {
        sun_direction: sun(50.0, 120.0),
        complex_sun: true,
        turbidity: 2.0,
        ..Default::default()
    });
    check(
        &complex,
        &[
            (
                [-0.321393805, 0.556670399, 0.766044443],
                [2.6543434e+04, 2.2857312e+04, 1.8129428e+04],
            ),
            (
                [-0.324630994, 0.554796214, 0.766039084],
                [2.1384449e+04, 1.7585936e+04, 1.2966546e+04],
            ),
            (
                [0.1, 0.2, 0.9],
                [2.4615038e-02, 4.4004101e-02, 9.3287751e-02],
            ),
        ],
        "complex",
        2e-4,
    );
}

/// `to_world` rotates the local frame (+z up) into the world: the same emitter rotated to
/// +y up sees the same radiance along the rotated directions.
#[test]
fn to_world_rotates_the_sky() {
    let rot = Mat4::from_rotation_x(-std::f32::consts::FRAC_PI_2); // local +z → world +y
    let local_sun = sun(35.0, 40.0);
    let local = emitter(SunskyParams {
        sun_direction: local_sun,
        ..Default::default()
    });
    let world = emitter(SunskyParams {
        sun_direction: rot.transform_vector3(local_sun),
        to_world: rot,
        ..Default::default()
    });
    for d in [
        [0.0, 0.0, 1.0],
        [1.0, 0.0, 0.2],
        [-0.3, 0.8, 0.5],
        [0.2, -0.5, -0.05],
    ] {
        let d = v3(d).normalize();
        let a = local.eval(d);
        let b = world.eval(rot.transform_vector3(d));
        assert!(
            (a - b).abs().max_element() <= 1e-5 * (1.0 + a.max_element()),
            "{a} vs {b}"
        );
    }
}

/// Sun positions Mitsuba derives (its `sun_direction` after loading): its defaults (Tokyo,
/// 10 July 2010, 15:00) and Paris on 21 March 2024 at 09:12:30 (UTC+1).
#[test]
fn sun_position_from_date_and_place_matches_mitsuba() {
    let cases = [
        (
            DateTimePlace::default(),
            [0.05138544738292694, 0.6917479634284973, 0.7203084826469421],
        ),
        (
            DateTimePlace {
                latitude: 48.8566,
                longitude: 2.3522,
                timezone: 1.0,
                year: 2024,
                month: 3,
                day: 21,
                hour: 9.5,
                minute: 12.0,
                second: 30.0,
            },
            [0.4909576177597046, -0.7523704767227173, 0.43920305371284485],
        ),
    ];
    for (t, want) in cases {
        let got = sun_direction_from_time(&t);
        let err = (got - v3(want)).length();
        eprintln!("sun position error {err:.2e}");
        assert!(err < 1e-4, "{t:?}: ours {got}, Mitsuba {want:?} ({err})");
    }
}

fn chi2(name: &str) -> Chi2Test {
    let mut t = Chi2Test::new(name, TESTS);
    t.theta_bins = 40;
    t.phi_bins = 80;
    t.sample_count = 400_000;
    t.quadrature_tolerance = 1e-7;
    t
}

/// Direct sampling against its density, sky and sun together (a 12° sun so that the disc spans
/// several histogram cells and the density's quadrature resolves its edge), low sun and high.
#[test]
fn direct_sampling_chi2() {
    for (name, elevation, seed) in [("sunsky-low", 8.0, 11), ("sunsky-high", 60.0, 12)] {
        let e = emitter(SunskyParams {
            sun_direction: sun(elevation, 30.0),
            sun_aperture: 12.0,
            turbidity: 4.0,
            ..Default::default()
        });
        let em = Emitter::Sunsky(Box::new(e.clone()));
        let mut rng = Pcg32::new(seed, 3);
        let report = chi2(name).assert(
            || rng.next_f32() as f64,
            |_, u| {
                let ds =
                    em.sample_direct(&[], Vec3::ZERO, Vec2::new(u[0] as f32, u[1] as f32), 0.0)?;
                let pdf = e.pdf_direct(ds.dir);
                assert!((pdf - ds.pdf).abs() <= 1e-4 * ds.pdf, "{pdf} vs {}", ds.pdf);
                let l = e.eval(ds.dir);
                assert!((ds.weight * ds.pdf - l).abs().max_element() <= 1e-3 * l.max_element());
                Some(a3(ds.dir))
            },
            |w| e.pdf_direct(v3(w).normalize()) as f64,
        );
        eprintln!("{name}: {report:?}");
    }
}

/// The default 0.5358° sun: E[L/pdf] over direct samples equals ∫ L dω = (the sky by
/// adaptive quadrature of `eval` of the same emitter with `sun_scale` 0) + L_sun·Ω (the disc,
/// closed form: its radiance is uniform, Ω = 2π(1 − cos α) with Mitsuba's f32 cos α) — 200 000
/// samples, seed 7, within 4 standard errors.
#[test]
fn mean_direct_weight_is_the_radiance_integral() {
    let (e, expected) = radiance_integral_y();
    let em = Emitter::Sunsky(Box::new(e.clone()));
    let mut rng = Pcg32::new(7, 1);
    let n = 200_000;
    let (mut sum, mut sum2) = (0.0f64, 0.0f64);
    for _ in 0..n {
        let Some(ds) = em.sample_direct(&[], Vec3::ZERO, rng.next_2d(), 0.0) else {
            continue;
        };
        let w = ds.weight.y as f64;
        sum += w;
        sum2 += w * w;
    }
    let mean = sum / n as f64;
    let se = ((sum2 / n as f64 - mean * mean) / n as f64).sqrt();
    eprintln!("direct: mean {mean} ± {se}, expected {expected}");
    assert!(
        (mean - expected).abs() <= 4.0 * se,
        "mean {mean} ± {se}, expected {expected}"
    );
}

/// The default-aperture emitter of the two tests around and the luminance channel (y) of its
/// ∫ L dω: the sky by adaptive quadrature of `eval` of the same emitter with `sun_scale` 0,
/// plus L_sun·Ω for the disc (uniform radiance, Ω = 2π(1 − cos α) with Mitsuba's f32 cos α).
fn radiance_integral_y() -> (SunskyEmitter, f64) {
    let s = sun(35.0, 40.0);
    let params = SunskyParams {
        sun_direction: s,
        ..Default::default()
    };
    let e = emitter(params);
    let sky_only = emitter(SunskyParams {
        sun_scale: 0.0,
        ..params
    });
    let half = (0.5358f64 / 2.0).to_radians();
    let omega = 2.0 * PI * (1.0 - (half.cos() as f32) as f64);
    let sun_l = (e.eval(s).y - sky_only.eval(s).y) as f64;
    let sky = testkit::quadrature::integrate_sphere_adaptive(
        |w| sky_only.eval(v3(w)).y as f64,
        32,
        64,
        1e-8,
    );
    (e, sky + sun_l * omega)
}

/// Light tracing: emitted rays start on the bounding disc (centre c − R·d, perpendicular to
/// d) and their mean weight is the power through it, πR²·∫ L dω (100 000 samples, seed 9,
/// within 4 standard errors); `power()` (the sky from the sampling grid's midpoint quadrature)
/// is within 0.5% of it.
#[test]
fn mean_emission_weight_is_the_power() {
    let (mut e, integral) = radiance_integral_y();
    let (c, r) = (Vec3::new(1.0, -2.0, 0.5), 3.0f32);
    let mut em = Emitter::Sunsky(Box::new(e.clone()));
    em.set_scene_sphere(c, r);
    e.sphere = render::emitter::SceneSphere::new(c, r);
    let radius = e.sphere.radius;
    let expected = integral * e.sphere.disc_area() as f64;
    let mut rng = Pcg32::new(9, 2);
    let n = 100_000;
    let (mut sum, mut sum2) = (0.0f64, 0.0f64);
    for _ in 0..n {
        let Some(es) = em.sample_emission(&[], rng.next_2d(), 0.0, rng.next_2d()) else {
            continue;
        };
        // The origin lies on the disc of radius R around c − R·d, in its plane.
        let rel = es.origin - (c - es.dir * radius);
        assert!(rel.dot(es.dir).abs() < 1e-3 * r && rel.length() <= radius * 1.0001);
        assert!((es.pdf_dir - e.pdf_direct(-es.dir)).abs() <= 1e-4 * es.pdf_dir);
        let w = es.weight.y as f64;
        sum += w;
        sum2 += w * w;
    }
    let mean = sum / n as f64;
    let se = ((sum2 / n as f64 - mean * mean) / n as f64).sqrt();
    let power = e.power().y as f64;
    eprintln!("emission: mean {mean} ± {se}, expected {expected}, power() {power}");
    assert!(
        (mean - expected).abs() <= 4.0 * se,
        "mean {mean} ± {se}, expected {expected}"
    );
    assert!(
        (power - expected).abs() <= 5e-3 * expected,
        "{power} vs {expected}"
    );
}

#[test]
fn bad_parameters_are_errors_and_a_set_sun_is_dark() {
    let bad = [
        SunskyParams {
            turbidity: 0.5,
            ..Default::default()
        },
        SunskyParams {
            turbidity: 10.5,
            ..Default::default()
        },
        SunskyParams {
            albedo: Rgb::new(0.2, 1.2, 0.2),
            ..Default::default()
        },
        SunskyParams {
            sun_scale: -1.0,
            ..Default::default()
        },
        SunskyParams {
            sky_scale: f32::NAN,
            ..Default::default()
        },
        SunskyParams {
            sun_aperture: 0.0,
            ..Default::default()
        },
        SunskyParams {
            sun_aperture: 180.0,
            ..Default::default()
        },
        SunskyParams {
            sun_direction: Vec3::ZERO,
            ..Default::default()
        },
    ];
    for p in bad {
        assert!(SunskyEmitter::new(&p).is_err(), "{p:?}");
    }
    let night = emitter(SunskyParams {
        sun_direction: sun(-5.0, 0.0),
        ..Default::default()
    });
    assert_eq!(night.eval(Vec3::Z), Rgb::ZERO);
    assert_eq!(night.power(), Rgb::ZERO);
    assert!(night.sample_direct(Vec2::new(0.3, 0.3)).is_none());
    // Both scales zero: nothing to sample, nothing emitted.
    let off = emitter(SunskyParams {
        sun_scale: 0.0,
        sky_scale: 0.0,
        ..Default::default()
    });
    assert!(off.sample_direct(Vec2::new(0.3, 0.7)).is_none());
    assert_eq!(off.eval(Vec3::Z), Rgb::ZERO);
}
