//! Light paths start from every emitter kind: the power that first-bounce VPLs receive on a
//! large diffuse plane matches the irradiance each light delivers to it, in closed form.

use render::bsdf::{Bsdf, BsdfModel, Diffuse};
use render::emitter::{ConstantEmitter, DirectionalEmitter, Emitter, PointEmitter, SpotEmitter};
use render::geometry::{ShapeGeometry, primitives};
use render::math::{Mat4, Rgb, Vec3};
use render::scene::{Scene, SceneDescription, ShapeDesc};
use virtual_lights::light_tracer::{LightTracer, trace_vpls};

/// A 2h × 2h diffuse plane at z = 0 facing +z.
fn plane(h: f32, emitters: Vec<Emitter>) -> Scene {
    let mut mesh = primitives::rectangle();
    mesh.transform(Mat4::from_scale(Vec3::new(h, h, 1.0)));
    Scene::build(SceneDescription {
        shapes: vec![ShapeDesc {
            name: "plane".into(),
            geometry: ShapeGeometry::Mesh(mesh),
            bsdf: 0,
            area_radiance: None,
        }],
        bsdfs: vec![Bsdf::new(BsdfModel::Diffuse(Diffuse {
            reflectance: Rgb::splat(0.5).into(),
        }))],
        emitters,
        ..Default::default()
    })
}

/// Σ of first-bounce VPL power (red) and its standard error over `n` paths.
fn first_bounce_power(scene: &Scene, n: u32) -> (f64, f64) {
    let set = trace_vpls(
        scene,
        &LightTracer {
            n_paths: n,
            max_bounce: 1,
        },
        3,
        0,
    );
    // Each path contributes at most one first-bounce VPL: per-path values are iid.
    let mut per_path = vec![0.0f64; n as usize];
    for i in 0..set.power.len() {
        if set.bounce[i] == 1 {
            per_path[set.path[i] as usize] += set.power[i].x as f64 * n as f64;
        }
    }
    let m = per_path.iter().sum::<f64>() / n as f64;
    let v = per_path.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (n as f64 * n as f64);
    (m, v.sqrt())
}

fn check(name: &str, scene: &Scene, expected: f64) {
    let (m, se) = first_bounce_power(scene, 100_000);
    assert!(
        (m - expected).abs() <= 5.0 * se + 1e-3 * expected,
        "{name}: Σ VPL power {m} ± {se}, expected {expected}"
    );
}

#[test]
fn vpls_from_every_emitter_kind() {
    let h = 3.0f32;
    let area = (2.0 * h as f64).powi(2);
    // Directional, 30° from the normal: E cos θ · A.
    let t = std::f32::consts::FRAC_PI_6;
    let d = Emitter::Directional(DirectionalEmitter::new(
        Vec3::new(t.sin(), 0.0, -t.cos()),
        Rgb::splat(2.0),
    ));
    check(
        "directional",
        &plane(h, vec![d]),
        2.0 * (t as f64).cos() * area,
    );
    // Constant: each side of the plane receives π L per unit area (VPLs land on both).
    let c = Emitter::Constant(ConstantEmitter::new(Rgb::splat(0.7)));
    check(
        "constant",
        &plane(h, vec![c]),
        2.0 * std::f64::consts::PI * 0.7 * area,
    );
    // Point at height z0 above the centre: I · (solid angle of the plane) = I · 4·asin(h²/(h²+z0²)).
    let z0 = 1.5f64;
    let hh = h as f64;
    let omega = 4.0 * (hh * hh / (hh * hh + z0 * z0)).asin();
    let p = Emitter::Point(PointEmitter {
        position: Vec3::new(0.0, 0.0, z0 as f32),
        intensity: Rgb::splat(3.0),
    });
    check("point", &plane(h, vec![p]), 3.0 * omega);
    // Spot looking straight down from z0 whose cone lies inside the plane: all its power.
    let flip = Mat4::from_translation(Vec3::new(0.0, 0.0, z0 as f32))
        * Mat4::from_rotation_x(std::f32::consts::PI);
    let s = SpotEmitter::new(flip, Rgb::splat(3.0), 40.0, 25.0);
    let power = s.power().x as f64;
    check("spot", &plane(h, vec![Emitter::Spot(s)]), power);
}
