//! Emitter sampling: χ² of every emitter's direct sampling against its `pdf_direct`, χ² of
//! emission directions (area cosine; spot within its cone, with its falloff), power tests (the
//! mean emission weight is `power()`, each closed form stated below), and Mitsuba's envmap
//! orientation and lookup, checked against values printed by Mitsuba 3.9.1's `envmap` plugin.

use render::accel::{Accel, brute::BruteForce};
use render::emitter::{
    ConstantEmitter, DirectionalEmitter, Emitter, EnvmapEmitter, PointEmitter, SpotEmitter,
};
use render::geometry::{ShapeGeometry, Sphere, primitives};
use render::math::{Mat4, Ray, Rgb, Vec2, Vec3};
use render::sampling::Pcg32;
use render::scene::ShapeDesc;
use std::f64::consts::PI;
use testkit::chi2::Chi2Test;

/// Number of χ² tests in this file (Šidák correction).
const TESTS: usize = 10;

fn chi2(name: &str) -> Chi2Test {
    let mut t = Chi2Test::new(name, TESTS);
    t.theta_bins = 40;
    t.phi_bins = 80;
    t.sample_count = 300_000;
    t.quadrature_tolerance = 1e-7;
    t
}

fn v3(w: [f64; 3]) -> Vec3 {
    Vec3::new(w[0] as f32, w[1] as f32, w[2] as f32)
}

fn a3(v: Vec3) -> [f64; 3] {
    [v.x as f64, v.y as f64, v.z as f64]
}

fn shape(geometry: ShapeGeometry) -> ShapeDesc {
    ShapeDesc {
        name: "light".into(),
        geometry,
        bsdf: 0,
        area_radiance: Some(Rgb::ONE.into()),
    }
}

fn area_shapes() -> Vec<(&'static str, ShapeGeometry)> {
    let mut rect = primitives::rectangle();
    rect.transform(Mat4::from_translation(Vec3::new(0.3, -0.2, 2.0)) * Mat4::from_rotation_x(2.8));
    let mut disk = primitives::disk();
    disk.transform(
        Mat4::from_translation(Vec3::new(-0.5, 0.1, -1.5)) * Mat4::from_scale(Vec3::splat(0.7)),
    );
    let mut cube = primitives::cube();
    cube.transform(
        Mat4::from_translation(Vec3::new(0.0, 2.0, 0.5))
            * Mat4::from_scale(Vec3::new(0.5, 1.0, 0.3)),
    );
    vec![
        ("area rectangle", ShapeGeometry::Mesh(rect)),
        ("area disk", ShapeGeometry::Mesh(disk)),
        ("area cube", ShapeGeometry::Mesh(cube)),
        (
            "area sphere outside",
            ShapeGeometry::Sphere(Sphere {
                center: Vec3::new(1.0, 1.0, -2.0),
                radius: 0.8,
                flip_normals: false,
            }),
        ),
        (
            "area sphere inside",
            ShapeGeometry::Sphere(Sphere {
                center: Vec3::new(0.2, 0.0, 0.1),
                radius: 3.0,
                flip_normals: true,
            }),
        ),
    ]
}

/// Direct sampling of an area light on each shape kind from the origin. The density of a
/// direction is that of the first surface point along it, when that point faces the origin.
#[test]
fn area_direct_sampling_chi2() {
    for (name, geom) in area_shapes() {
        let shapes = vec![shape(geom.clone())];
        let emitter = Emitter::Area(render::emitter::AreaEmitter::new(0, &geom, Rgb::ONE));
        let accel = BruteForce::new(std::slice::from_ref(&geom));
        let mut rng = Pcg32::new(11, 7);
        // Coarse cells and a coarse quadrature tolerance (10⁻⁵ per cell, 2 samples): each
        // silhouette is a discontinuity that the adaptive quadrature refines to its depth limit,
        // so fewer cells crossing it keep the test fast.
        let mut test = chi2(name);
        test.theta_bins = 20;
        test.phi_bins = 40;
        test.sample_count = 200_000;
        test.quadrature_tolerance = 1e-5;
        test.assert(
            || rng.next_f32() as f64,
            |u_prim, u| {
                let ds = emitter.sample_direct(
                    &shapes,
                    Vec3::ZERO,
                    Vec2::new(u[0] as f32, u[1] as f32),
                    u_prim as f32,
                )?;
                let pdf = emitter.pdf_direct(&shapes, Vec3::ZERO, ds.dir, ds.p, ds.n);
                assert!(
                    (pdf - ds.pdf).abs() <= 1e-4 * ds.pdf,
                    "{name}: pdf_direct agrees"
                );
                assert!(((ds.weight * ds.pdf) - Rgb::ONE).abs().max_element() < 1e-3);
                Some(a3(ds.dir))
            },
            // The density plus 10⁻¹² everywhere: the shapes' silhouettes cut some histogram
            // cells in slivers that the cell quadrature's nodes can miss entirely, and the
            // harness rejects any sample in a cell whose integral is exactly zero. The floor
            // adds 10⁻¹¹ to ∫ pdf; such cells then join the pool of low-expectation cells.
            |w| {
                let d = v3(w).normalize();
                let Some(hit) = accel.closest_hit(&Ray::new(Vec3::ZERO, d), f32::INFINITY) else {
                    return 1e-12;
                };
                let sp = geom.surface_point(&hit);
                if !(sp.ng.dot(-d) > 0.0) {
                    return 1e-12;
                }
                1e-12 + emitter.pdf_direct(&shapes, Vec3::ZERO, d, sp.p, sp.ng) as f64
            },
        );
    }
}

/// An 8 × 5 lat-long image with a gradient and one bright pixel.
fn synthetic_envmap(to_world: Mat4) -> EnvmapEmitter {
    let (w, h) = (8, 5);
    let mut px = Vec::new();
    for j in 0..h {
        for i in 0..w {
            let mut c = Rgb::new(0.2 + 0.1 * i as f32, 0.5, 0.1 + 0.2 * j as f32);
            if (i, j) == (5, 1) {
                c = Rgb::new(60.0, 50.0, 40.0);
            }
            if (i, j) == (2, 3) {
                c = Rgb::ZERO;
            }
            px.push(c);
        }
    }
    EnvmapEmitter::new(w, h, px, 1.5, to_world).unwrap()
}

/// Envmap importance sampling against its density. The histogram's (θ from +z, φ from +x)
/// is mapped onto Mitsuba's lat-long angles (θ from +y, φ = atan2(x, −z)), so the envmap's
/// cells are unions of histogram cells and the quadrature of the density is exact.
#[test]
fn envmap_direct_sampling_chi2() {
    let env = synthetic_envmap(Mat4::IDENTITY);
    let emitter = Emitter::Envmap(env.clone());
    // Histogram direction of a local envmap direction v, and back.
    let to_hist = |v: Vec3| Vec3::new(-v.z, v.x, v.y);
    let from_hist = |w: Vec3| Vec3::new(w.y, w.z, -w.x);
    let mut rng = Pcg32::new(5, 9);
    chi2("envmap").assert(
        || rng.next_f32() as f64,
        |_, u| {
            let ds =
                emitter.sample_direct(&[], Vec3::ZERO, Vec2::new(u[0] as f32, u[1] as f32), 0.0)?;
            let pdf = env.pdf_direct(ds.dir);
            assert!((pdf - ds.pdf).abs() <= 2e-3 * ds.pdf, "{pdf} vs {}", ds.pdf);
            // Radiance along the sampled direction (away from the poles, where the lat-long
            // lookup depends on φ and a float round trip of the direction moves φ).
            let l = env.eval(ds.dir);
            if ds.dir.y.abs() < 0.999 {
                assert!(
                    (ds.weight * ds.pdf - l).abs().max_element() <= 2e-3 * (1.0 + l.max_element())
                );
            }
            Some(a3(to_hist(ds.dir)))
        },
        |w| env.pdf_direct(from_hist(v3(w).normalize())) as f64,
    );
}

/// Constant environment: uniform directions, density 1/4π.
#[test]
fn constant_direct_sampling_chi2() {
    let emitter = Emitter::Constant(ConstantEmitter::new(Rgb::splat(2.0)));
    let mut rng = Pcg32::new(2, 3);
    chi2("constant").assert(
        || rng.next_f32() as f64,
        |_, u| {
            let ds =
                emitter.sample_direct(&[], Vec3::ONE, Vec2::new(u[0] as f32, u[1] as f32), 0.0)?;
            assert_eq!(
                ds.pdf,
                emitter.pdf_direct(&[], Vec3::ONE, ds.dir, Vec3::ZERO, Vec3::ZERO)
            );
            Some(a3(ds.dir))
        },
        |_| 1.0 / (4.0 * PI),
    );
}

fn spot() -> SpotEmitter {
    // Aimed along (1, 1, 0)/√2 from (0.5, 0, 0): cutoff 30°, beam 18°.
    let m = Mat4::from_translation(Vec3::new(0.5, 0.0, 0.0))
        * Mat4::from_rotation_x(-std::f32::consts::FRAC_PI_2)
        * Mat4::from_rotation_y(0.0);
    let m = Mat4::from_rotation_z(-std::f32::consts::FRAC_PI_4) * m;
    SpotEmitter::new(m, Rgb::new(3.0, 2.0, 1.0), 30.0, 18.0)
}

/// Mitsuba's falloff: 1 inside the beam, (γ − θ)/(γ − β) in the transition, 0 outside.
fn falloff_reference(theta: f64, beam: f64, cutoff: f64) -> f64 {
    if theta <= beam {
        1.0
    } else if theta < cutoff {
        (cutoff - theta) / (cutoff - beam)
    } else {
        0.0
    }
}

/// Spot emission directions, thinned with probability falloff (weight / max weight): their
/// sub-density is falloff(θ) / (2π(1 − cos γ)), which checks both the uniform cone and the
/// falloff carried by the weights.
#[test]
fn spot_emission_directions_chi2() {
    let s = spot();
    let axis = (s.to_world * Vec3::Z).normalize();
    let max_weight = (s.intensity / s.pdf_emission_direction()).x;
    let (beam, cutoff) = (s.beam_width as f64, s.cutoff as f64);
    let e = Emitter::Spot(s.clone());
    let mut rng = Pcg32::new(8, 1);
    let mut thin = Pcg32::new(8, 2);
    chi2("spot emission").assert(
        || rng.next_f32() as f64,
        |_, u| {
            let es =
                e.sample_emission(&[], Vec2::ZERO, 0.0, Vec2::new(u[0] as f32, u[1] as f32))?;
            assert_eq!(es.origin, Vec3::new(0.5, 0.0, 0.0).truncate_rotate());
            if thin.next_f32() < es.weight.x / max_weight {
                Some(a3(es.dir))
            } else {
                None
            }
        },
        |w| {
            let theta = (v3(w).normalize().dot(axis) as f64).clamp(-1.0, 1.0).acos();
            falloff_reference(theta, beam, cutoff) / (2.0 * PI * (1.0 - cutoff.cos()))
        },
    );
}

trait TruncateRotate {
    fn truncate_rotate(self) -> Vec3;
}
impl TruncateRotate for Vec3 {
    /// Where the spot's translation ends up (the rotation about z is applied after it).
    fn truncate_rotate(self) -> Vec3 {
        Mat4::from_rotation_z(-std::f32::consts::FRAC_PI_4).transform_point3(self)
    }
}

/// Area emission: cosine-weighted about the normal of the sampled point (a rectangle facing
/// (0, −sin 2.8, cos 2.8)).
#[test]
fn area_emission_directions_chi2() {
    let (_, geom) = area_shapes().remove(0);
    let shapes = vec![shape(geom.clone())];
    let e = Emitter::Area(render::emitter::AreaEmitter::new(0, &geom, Rgb::ONE));
    let n = (Mat4::from_rotation_x(2.8).transform_vector3(Vec3::Z)).normalize();
    let mut rng = Pcg32::new(4, 4);
    let mut pos = Pcg32::new(4, 5);
    chi2("area emission").assert(
        || rng.next_f32() as f64,
        |_, u| {
            let es = e.sample_emission(
                &shapes,
                pos.next_2d(),
                pos.next_f32(),
                Vec2::new(u[0] as f32, u[1] as f32),
            )?;
            assert!((es.pdf_dir - es.dir.dot(n).max(0.0) / std::f32::consts::PI).abs() < 1e-4);
            Some(a3(es.dir))
        },
        |w| (v3(w).normalize().dot(n).max(0.0) as f64) / PI,
    );
}

/// Mean and standard error of the emission weights' red channel over `n` samples.
fn mean_weight(e: &Emitter, shapes: &[ShapeDesc], n: usize, seed: u64) -> (f64, f64) {
    let mut rng = Pcg32::new(seed, 1);
    let (mut s, mut s2) = (0.0f64, 0.0f64);
    for _ in 0..n {
        let (up, upr, ud) = (rng.next_2d(), rng.next_f32(), rng.next_2d());
        if let Some(es) = e.sample_emission(shapes, up, upr, ud) {
            assert!(es.weight.is_finite() && es.pdf_pos > 0.0 && es.pdf_dir > 0.0);
            assert!((es.dir.length() - 1.0).abs() < 1e-4);
            let w = es.weight.x as f64;
            s += w;
            s2 += w * w;
        }
    }
    let m = s / n as f64;
    (m, ((s2 / n as f64 - m * m).max(0.0) / n as f64).sqrt())
}

fn assert_power(name: &str, e: &Emitter, shapes: &[ShapeDesc], closed_form: f64) {
    let (m, se) = mean_weight(e, shapes, 200_000, 3);
    let p = e.power().x as f64;
    assert!(
        (p - closed_form).abs() <= 1e-4 * closed_form.abs().max(1e-6),
        "{name}: power() = {p}, closed form {closed_form}"
    );
    assert!(
        (m - p).abs() <= 5.0 * se + 1e-4 * p,
        "{name}: mean emission weight {m} ± {se}, power {p}"
    );
}

/// Power tests. Closed forms (R the bounding-sphere radius passed to `set_scene_sphere`,
/// enlarged by 10⁻³ as the emitters do):
/// point 4πI; spot 2πI[1 − (sin γ − sin β)/(γ − β)]; directional E·πR²; constant 4π·πR²·L;
/// area π·A·L; envmap πR²·∫L dω with ∫L dω by a 1000 × 500 midpoint rule over the bilinear image.
#[test]
fn mean_emission_weight_is_the_power() {
    let (c, r) = (Vec3::new(1.0, -2.0, 0.5), 3.0f32);
    let rr = (r * (1.0 + 1e-3)) as f64;
    let i = 2.5f32;
    assert_power(
        "point",
        &Emitter::Point(PointEmitter {
            position: c,
            intensity: Rgb::splat(i),
        }),
        &[],
        4.0 * PI * i as f64,
    );
    let s = spot();
    let (b, g) = (s.beam_width as f64, s.cutoff as f64);
    assert_power(
        "spot",
        &Emitter::Spot(s),
        &[],
        2.0 * PI * 3.0 * (1.0 - (g.sin() - b.sin()) / (g - b)),
    );
    let mut d = Emitter::Directional(DirectionalEmitter::new(
        Vec3::new(0.3, -1.0, 0.2),
        Rgb::splat(i),
    ));
    d.set_scene_sphere(c, r);
    assert_power("directional", &d, &[], i as f64 * PI * rr * rr);
    let mut k = Emitter::Constant(ConstantEmitter::new(Rgb::splat(i)));
    k.set_scene_sphere(c, r);
    assert_power("constant", &k, &[], 4.0 * PI * PI * rr * rr * i as f64);
    for (name, geom) in area_shapes() {
        let shapes = vec![shape(geom.clone())];
        let a = Emitter::Area(render::emitter::AreaEmitter::new(0, &geom, Rgb::splat(i)));
        assert_power(name, &a, &shapes, PI * geom.area() as f64 * i as f64);
    }
    let rot = Mat4::from_rotation_x(0.7) * Mat4::from_rotation_y(-1.9);
    let env = synthetic_envmap(rot);
    // ∫ L dω by a 1000 × 500 midpoint rule.
    let (nt, np) = (500, 1000);
    let mut integral = 0.0f64;
    for a in 0..nt {
        let theta = (a as f64 + 0.5) / nt as f64 * PI;
        for bb in 0..np {
            let phi = (bb as f64 + 0.5) / np as f64 * 2.0 * PI;
            let w = Vec3::new(
                (theta.sin() * phi.cos()) as f32,
                (theta.sin() * phi.sin()) as f32,
                theta.cos() as f32,
            );
            integral += env.eval(w).x as f64 * theta.sin();
        }
    }
    integral *= (PI / nt as f64) * (2.0 * PI / np as f64);
    assert!(
        (integral - env.radiance_integral().x as f64).abs() < 2e-3 * integral,
        "∫L dω: quadrature {integral}, analytic {}",
        env.radiance_integral().x
    );
    let mut e = Emitter::Envmap(env);
    e.set_scene_sphere(c, r);
    let closed = PI * rr * rr * integral;
    let (m, se) = mean_weight(&e, &[], 200_000, 4);
    assert!(
        (m - closed).abs() <= 5.0 * se + 2e-3 * closed,
        "envmap: {m} ± {se} vs {closed}"
    );
    assert!((e.power().x as f64 - closed).abs() <= 2e-3 * closed);
}

/// Emission rays of infinite lights start outside the bounding sphere, travelling inwards, on
/// the disc perpendicular to their direction.
#[test]
fn infinite_emission_starts_on_the_bounding_disc() {
    let (c, r) = (Vec3::new(1.0, -2.0, 0.5), 3.0f32);
    let mut lights = vec![
        Emitter::Directional(DirectionalEmitter::new(Vec3::new(0.3, -1.0, 0.2), Rgb::ONE)),
        Emitter::Constant(ConstantEmitter::new(Rgb::ONE)),
        Emitter::Envmap(synthetic_envmap(Mat4::from_rotation_z(0.4))),
    ];
    let mut rng = Pcg32::new(1, 1);
    for e in &mut lights {
        e.set_scene_sphere(c, r);
        for _ in 0..2000 {
            let es = e
                .sample_emission(&[], rng.next_2d(), rng.next_f32(), rng.next_2d())
                .unwrap();
            let rel = es.origin - c;
            let along = rel.dot(es.dir);
            assert!(
                (along + r * 1.001).abs() < 1e-3 * r,
                "{}: disc at distance R",
                e.plugin()
            );
            assert!(
                (rel - es.dir * along).length() <= r * 1.001 + 1e-4,
                "{}",
                e.plugin()
            );
            assert!((es.pdf_pos - 1.0 / (std::f32::consts::PI * (r * 1.001).powi(2))).abs() < 1e-6);
        }
    }
}

/// Mitsuba 3.9.1's `envmap` evaluated on a 4 × 3 image with pixel (x, y) = (x + 1, 10(y + 1),
/// 0.5), at the directions of lat-long coordinates (u, v); values printed by the plugin.
#[test]
fn envmap_lookup_matches_mitsuba() {
    let mut px = Vec::new();
    for y in 0..3 {
        for x in 0..4 {
            px.push(Rgb::new(x as f32 + 1.0, 10.0 * (y as f32 + 1.0), 0.5));
        }
    }
    let env = EnvmapEmitter::new(4, 3, px, 1.0, Mat4::IDENTITY).unwrap();
    let cases = [
        ((0.0, 0.5), (2.5, 20.0)),
        ((0.125, 0.5), (1.0, 20.0)),
        ((0.25, 0.5), (1.5, 20.0)),
        ((0.375, 0.5), (2.0, 20.0)),
        ((0.5, 0.25), (2.5, 15.0)),
        ((0.9, 0.75), (3.7, 25.0)),
        ((0.99, 0.5), (2.62, 20.0)),
    ];
    for ((u, v), (r, g)) in cases {
        let (dir, _) = EnvmapEmitter::uv_to_direction(Vec2::new(u, v));
        let l = env.eval(dir);
        assert!(
            (l.x - r).abs() < 1e-3 && (l.y - g).abs() < 1e-3 && (l.z - 0.5).abs() < 1e-4,
            "uv ({u}, {v}): {l:?}, Mitsuba ({r}, {g}, 0.5)"
        );
        let uv = EnvmapEmitter::direction_to_uv(dir);
        assert!((uv.x - u).abs() < 1e-4 || (uv.x - u).abs() > 1.0 - 1e-4);
        assert!((uv.y - v).abs() < 1e-4);
    }
    // +y is the top row (θ = 0), and the image centre looks along +z... through −z at u = 0.
    assert!((EnvmapEmitter::uv_to_direction(Vec2::new(0.3, 0.0)).0 - Vec3::Y).length() < 1e-5);
    assert!((EnvmapEmitter::uv_to_direction(Vec2::new(0.0, 0.5)).0 - Vec3::NEG_Z).length() < 1e-5);
    assert!((EnvmapEmitter::uv_to_direction(Vec2::new(0.25, 0.5)).0 - Vec3::X).length() < 1e-5);
}

/// Spot falloff at chosen angles and no light outside the cone; point and spot direct samples.
#[test]
fn spot_and_point_direct_samples() {
    let s = SpotEmitter::new(Mat4::IDENTITY, Rgb::ONE, 20.0, 10.0);
    for deg in [0.0f32, 5.0, 10.0, 12.5, 15.0, 19.0, 20.0, 25.0, 120.0] {
        let t = deg.to_radians();
        let local = Vec3::new(t.sin(), 0.0, t.cos());
        let expect = falloff_reference(t as f64, 10f64.to_radians(), 20f64.to_radians()) as f32;
        assert!(
            (s.falloff(local) - expect).abs() < 1e-4,
            "{deg}°: {}",
            s.falloff(local)
        );
    }
    // Default beam width is 3/4 of the cutoff: handled by the loader; β = γ is a hard cone.
    let hard = SpotEmitter::new(Mat4::IDENTITY, Rgb::ONE, 20.0, 20.0);
    assert_eq!(hard.falloff(Vec3::new(0.3, 0.0, 0.95)), 1.0);
    assert!(
        (hard.power().x - 2.0 * std::f32::consts::PI * (1.0 - 20f32.to_radians().cos())).abs()
            < 1e-5
    );
    // Receiver 2 m below the spot on its axis (the spot looks down +z from the origin).
    let ds = s.sample_direct(Vec3::new(0.0, 0.0, 2.0)).unwrap();
    assert!(ds.is_delta && (ds.weight.x - 0.25).abs() < 1e-6 && (ds.dir + Vec3::Z).length() < 1e-6);
    assert!(
        s.sample_direct(Vec3::new(0.0, 0.0, -2.0)).is_none(),
        "behind the spot"
    );
    let p = PointEmitter {
        position: Vec3::new(0.0, 3.0, 0.0),
        intensity: Rgb::splat(9.0),
    };
    let ds = p.sample_direct(Vec3::ZERO).unwrap();
    assert!((ds.weight.x - 1.0).abs() < 1e-6 && (ds.dist - 3.0).abs() < 1e-6 && ds.is_delta);
}

/// No NaN or panic on degenerate inputs.
#[test]
fn degenerate_inputs_do_not_panic() {
    assert!(EnvmapEmitter::new(0, 0, vec![], 1.0, Mat4::IDENTITY).is_err());
    assert!(EnvmapEmitter::new(2, 2, vec![Rgb::ONE; 3], 1.0, Mat4::IDENTITY).is_err());
    let black = EnvmapEmitter::new(2, 2, vec![Rgb::ZERO; 4], 1.0, Mat4::IDENTITY).unwrap();
    assert!(black.sample_direct(Vec2::splat(0.5)).is_none());
    assert_eq!(black.pdf_direct(Vec3::Y), 0.0);
    let nan = EnvmapEmitter::new(2, 2, vec![Rgb::splat(f32::NAN); 4], 1.0, Mat4::IDENTITY).unwrap();
    assert_eq!(nan.eval(Vec3::X), Rgb::ZERO);
    let s = SpotEmitter::new(Mat4::ZERO, Rgb::ONE, 20.0, 30.0);
    let _ = s.sample_direct(Vec3::ONE);
    let _ = s.sample_emission(Vec2::splat(0.5));
    assert!(s.power().is_finite());
    let p = PointEmitter {
        position: Vec3::ZERO,
        intensity: Rgb::ONE,
    };
    assert!(p.sample_direct(Vec3::ZERO).is_none());
    let d = DirectionalEmitter::new(Vec3::ZERO, Rgb::ONE);
    assert_eq!(d.direction, Vec3::Z);
}

/// A textured area light: the emission weights carry L_e(uv), so their mean is the exact power
/// π·A·mean(L_e); the power the emitter reports (estimated from 64² stratified points, used
/// only to choose between emitters) is close to it. The rectangle spans uv ∈ [0, 1]² over area 4
/// and the checkerboard is 2 on half of it and 0 on the other half, so Φ = π·4·1.
#[test]
fn textured_area_emission_power() {
    use render::texture::{Checkerboard, Texture, UvTransform};
    let radiance = Texture::Checkerboard(Checkerboard {
        color0: Rgb::splat(2.0),
        color1: Rgb::ZERO,
        to_uv: UvTransform::scale_translate(Vec2::splat(3.0), Vec2::ZERO),
    });
    let geom = ShapeGeometry::Mesh(primitives::rectangle());
    let shapes = vec![shape(geom.clone())];
    let area = render::emitter::AreaEmitter::new(0, &geom, radiance);
    // Each unit square of to_uv(uv) is half colour0 (2), half colour1 (0): mean(L_e) = 1.
    let exact = PI * 4.0;
    // The 64² points are stratified in the sampler's square, not in uv (the rectangle's two
    // triangles warp them), so the estimate is off by a fraction of a percent here (0.8%
    // measured); 2% still catches a wrong area or a wrong radiance scale.
    let reported = area.power().x as f64;
    assert!(
        (reported / exact - 1.0).abs() < 0.02,
        "{reported} vs {exact}"
    );
    let e = Emitter::Area(area);
    let mut rng = Pcg32::new(9, 1);
    let n = 200_000;
    let (mut s, mut s2) = (0.0f64, 0.0f64);
    for _ in 0..n {
        let w = e
            .sample_emission(&shapes, rng.next_2d(), rng.next_f32(), rng.next_2d())
            .map_or(0.0, |es| es.weight.x as f64);
        s += w;
        s2 += w * w;
    }
    let mean = s / n as f64;
    let sigma = ((s2 / n as f64 - mean * mean) / n as f64).sqrt();
    assert!(
        (mean - exact).abs() < 4.0 * sigma,
        "mean weight {mean} vs {exact} (σ {sigma})"
    );
}
