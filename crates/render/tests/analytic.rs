//! Analytic scenes through the path tracer: the camera inside a closed, uniformly emitting
//! diffuse sphere, where radiance is known in closed form, and the independence of the image
//! from the thread count.

use render::bsdf::{Bsdf, BsdfModel, Diffuse};
use render::camera::PerspectiveCamera;
use render::film::{FilmDesc, ReconstructionFilter};
use render::geometry::{ShapeGeometry, Sphere};
use render::integrator::{self, PathTracer, RenderSettings};
use render::math::{Mat4, Rgb, Vec3};
use render::scene::{Scene, SceneDescription, ShapeDesc};
use std::sync::atomic::AtomicBool;

/// A sphere of radius 1 around the camera, normals inwards, emitting `le` and reflecting with
/// albedo `albedo`; the camera looks along +z from the centre.
fn furnace(albedo: f32, le: f32, size: u32) -> SceneDescription {
    SceneDescription {
        shapes: vec![ShapeDesc {
            name: "sphere".into(),
            geometry: ShapeGeometry::Sphere(Sphere {
                center: Vec3::ZERO,
                radius: 1.0,
                flip_normals: true,
            }),
            bsdf: 0,
            area_radiance: Some(Rgb::splat(le).into()),
        }],
        bsdfs: vec![Bsdf::new(BsdfModel::Diffuse(Diffuse {
            reflectance: Rgb::splat(albedo).into(),
        }))],
        camera: PerspectiveCamera {
            world_from_camera: Mat4::IDENTITY,
            fov_deg: 60.0,
            ..Default::default()
        }
        .into(),
        film: FilmDesc {
            width: size,
            height: size,
            filter: ReconstructionFilter::Box { radius: 0.5 },
        },
        spp: 16,
        ..Default::default()
    }
}

fn render_image(
    desc: SceneDescription,
    tracer: &PathTracer,
    spp: u32,
    seed: u64,
) -> render::film::Image {
    let (width, height) = (desc.film.width, desc.film.height);
    let scene = Scene::build(desc);
    let settings = RenderSettings {
        width,
        height,
        spp,
        seed,
        spp_per_pass: 4,
    };
    integrator::render(
        &scene,
        tracer,
        &settings,
        &|_, _| {},
        &AtomicBool::new(false),
    )
    .image
}

/// Inside a closed sphere of uniform emission L_e and albedo a, the radiance everywhere is
/// L_e Σ_{j<k} a^j for paths of at most k segments, L_e/(1 − a) unbounded.
#[test]
fn camera_inside_emitting_diffuse_sphere() {
    let (albedo, le) = (0.5f32, 1.0f32);
    for (max_depth, expected) in [(1, 1.0f64), (2, 1.5), (3, 1.75), (-1, 2.0)] {
        let tracer = PathTracer {
            max_depth,
            ..Default::default()
        };
        let img = render_image(furnace(albedo, le, 16), &tracer, 64, 3);
        let mean = img.mean();
        // Standard error of the image mean from the per-pixel variances of the mean.
        let var: f64 = img
            .variance
            .iter()
            .map(|v| (v.x + v.y + v.z) as f64 / 3.0)
            .sum::<f64>()
            / (img.pixels.len() as f64).powi(2);
        // Here NEE and BSDF sampling are both exact (on a sphere f·cos·L/pdf is constant), so the
        // variance nearly vanishes; the floor of 1e-4 relative allows for float rounding and for
        // the odd grazing shadow ray between two nearby points of the sphere.
        let tol = 5.0 * var.sqrt() + 1e-4 * expected;
        assert!(
            (mean - expected).abs() < tol,
            "max_depth {max_depth}: mean {mean} expected {expected} (5σ = {tol})"
        );
    }
}

#[test]
fn image_is_identical_for_one_and_two_threads() {
    let tracer = PathTracer::default();
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let two = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let a = one.install(|| render_image(furnace(0.7, 1.0, 24), &tracer, 8, 11));
    let b = two.install(|| render_image(furnace(0.7, 1.0, 24), &tracer, 8, 11));
    assert!(
        a.pixels
            .iter()
            .zip(&b.pixels)
            .all(|(x, y)| x.to_array().map(f32::to_bits) == y.to_array().map(f32::to_bits))
    );
    // And a different seed gives a different image (the test can fail).
    let c = one.install(|| render_image(furnace(0.7, 1.0, 24), &tracer, 8, 12));
    assert_ne!(a.pixels, c.pixels);
}

/// Returns 1 for most samples, NaN for about 10% and +∞ for another 5% (by the sample's own
/// generator), counting the poisoned ones it returns.
struct Poisoned {
    poisoned: std::sync::atomic::AtomicU64,
}

impl integrator::Integrator for Poisoned {
    fn radiance(
        &self,
        _scene: &Scene,
        _ray: &render::math::Ray,
        _t_max: f32,
        rng: &mut render::sampling::Pcg32,
        _counters: &mut integrator::RayCounters,
    ) -> Rgb {
        let u = rng.next_f32();
        if u < 0.15 {
            self.poisoned
                .fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            return if u < 0.1 {
                Rgb::new(1.0, f32::NAN, 1.0)
            } else {
                Rgb::splat(f32::INFINITY)
            };
        }
        Rgb::ONE
    }
}

/// A non-finite sample is dropped (it counts as zero, as Mitsuba's invalid samples do) and
/// counted: the image stays finite, the counter equals the samples poisoned, and the image's
/// total is exactly the number of samples left.
#[test]
fn nonfinite_samples_are_dropped_and_counted() {
    let poisoned = Poisoned { poisoned: 0.into() };
    let settings = RenderSettings {
        width: 16,
        height: 12,
        spp: 8,
        seed: 3,
        spp_per_pass: 4,
    };
    let scene = Scene::build(furnace(0.5, 1.0, 16));
    let out = integrator::render(
        &scene,
        &poisoned,
        &settings,
        &|_, _| {},
        &AtomicBool::new(false),
    );
    let n = poisoned.poisoned.load(std::sync::atomic::Ordering::Relaxed);
    let total = 16 * 12 * 8;
    assert!(n > total / 20, "too few poisoned samples to test: {n}");
    assert_eq!(out.counters.dropped_nonfinite, n);
    assert!(out.image.pixels.iter().all(|p| p.is_finite()));
    assert!(out.image.variance.iter().all(|p| p.is_finite()));
    let kept: f64 = out.image.pixels.iter().map(|p| p.y as f64 * 8.0).sum();
    assert_eq!(kept, (total - n) as f64);
}
