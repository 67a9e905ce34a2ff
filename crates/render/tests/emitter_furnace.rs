//! Closed-form radiance of a diffuse plane (albedo ρ) through the path tracer:
//! under a `constant` environment L it is ρL (the upper hemisphere is all environment);
//! lit by a `directional` light of irradiance E at angle θ it is ρE cos θ/π; lit by a `point`
//! light of intensity I at distance d and angle θ it is ρI cos θ/(πd²). A `spot` light on its
//! axis gives the point-light value.

use render::bsdf::{Bsdf, BsdfModel, Diffuse};
use render::emitter::{ConstantEmitter, DirectionalEmitter, Emitter, PointEmitter, SpotEmitter};
use render::geometry::{ShapeGeometry, primitives};
use render::integrator::{Integrator, PathTracer, RayCounters};
use render::math::{Mat4, Ray, Rgb, Vec3};
use render::sampling::Pcg32;
use render::scene::{Scene, SceneDescription, ShapeDesc};

const RHO: f32 = 0.6;

/// A 20 × 20 diffuse plane at z = 0 facing +z, with the given emitters.
fn plane_scene(emitters: Vec<Emitter>) -> Scene {
    let mut mesh = primitives::rectangle();
    mesh.transform(Mat4::from_scale(Vec3::new(10.0, 10.0, 1.0)));
    Scene::build(SceneDescription {
        shapes: vec![ShapeDesc {
            name: "plane".into(),
            geometry: ShapeGeometry::Mesh(mesh),
            bsdf: 0,
            area_radiance: None,
        }],
        bsdfs: vec![Bsdf::new(BsdfModel::Diffuse(Diffuse {
            reflectance: Rgb::splat(RHO).into(),
        }))],
        emitters,
        ..Default::default()
    })
}

/// Mean and standard error of the radiance seen along a ray from (0.3, 0.2, 1) down onto the
/// plane at (0.3, 0.2, 0), over `n` samples.
fn radiance(scene: &Scene, n: usize) -> (f64, f64) {
    let tracer = PathTracer::default();
    let ray = Ray::new(Vec3::new(0.3, 0.2, 1.0), Vec3::NEG_Z);
    let mut counters = RayCounters::default();
    let (mut s, mut s2) = (0.0f64, 0.0f64);
    for i in 0..n {
        let mut rng = Pcg32::for_item(1, 0, i as u64);
        let l = tracer
            .radiance(scene, &ray, f32::INFINITY, &mut rng, &mut counters)
            .x as f64;
        s += l;
        s2 += l * l;
    }
    let m = s / n as f64;
    (m, ((s2 / n as f64 - m * m).max(0.0) / n as f64).sqrt())
}

fn check(name: &str, scene: &Scene, expected: f64, n: usize) {
    let (m, se) = radiance(scene, n);
    assert!(
        (m - expected).abs() <= 5.0 * se + 1e-3 * expected,
        "{name}: {m} ± {se}, expected {expected}"
    );
}

#[test]
fn diffuse_plane_under_a_constant_environment_is_rho_l() {
    let l = 1.7;
    let scene = plane_scene(vec![Emitter::Constant(ConstantEmitter::new(Rgb::splat(l)))]);
    check("constant", &scene, (RHO * l) as f64, 20_000);
}

#[test]
fn diffuse_plane_under_a_directional_light() {
    let e = 2.0f32;
    let theta = 0.6f32;
    let dir = Vec3::new(theta.sin(), 0.0, -theta.cos());
    let scene = plane_scene(vec![Emitter::Directional(DirectionalEmitter::new(
        dir,
        Rgb::splat(e),
    ))]);
    // Delta light, one bounce: the estimate is exact up to floating point.
    let expected = (RHO * e * theta.cos() / std::f32::consts::PI) as f64;
    check("directional", &scene, expected, 2_000);
}

#[test]
fn diffuse_plane_under_point_and_spot_lights() {
    let i = 5.0f32;
    let light = Vec3::new(0.3 - 0.8, 0.2, 1.5);
    let x = Vec3::new(0.3, 0.2, 0.0);
    let d = (light - x).length();
    let cos = (light - x).normalize().z;
    let expected = (RHO * i * cos / (std::f32::consts::PI * d * d)) as f64;
    let scene = plane_scene(vec![Emitter::Point(PointEmitter {
        position: light,
        intensity: Rgb::splat(i),
    })]);
    check("point", &scene, expected, 2_000);
    // A spot at the same place aimed at x (the point is on its axis: falloff 1).
    let fz = (x - light).normalize();
    let fx = Vec3::Y.cross(fz).normalize();
    let fy = fz.cross(fx);
    let to_world = Mat4::from_cols(
        fx.extend(0.0),
        fy.extend(0.0),
        fz.extend(0.0),
        light.extend(1.0),
    );
    let spot = SpotEmitter::new(to_world, Rgb::splat(i), 20.0, 15.0);
    assert!(
        (spot.to_world * Vec3::Z)
            .normalize()
            .dot((x - light).normalize())
            > 0.9999
    );
    let scene = plane_scene(vec![Emitter::Spot(spot)]);
    check("spot", &scene, expected, 2_000);
}
