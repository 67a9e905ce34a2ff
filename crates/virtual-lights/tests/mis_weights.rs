//! The `mis` integrator's weights (docs/algorithms.md §7): every estimate it makes is observed
//! with the densities its strategy assembled incrementally (stored on the vertices as the
//! subpaths were traced, four of them recomputed at the connection), and those are recomputed
//! here from the full path's vertices alone, from scratch. When they agree for every strategy,
//! the strategies that can produce one path all weigh it with the same densities, so their
//! weights sum to one; the sum over every strategy of each observed path, merges included (the
//! render merges beside its connections), is checked too. Light tracing's
//! splats are observed too, and the camera's density of z_n, which every weight involving light
//! tracing needs, is recomputed from the film's filter and the camera's projection. Scenes:
//! every bundled one, so that area, sphere, spot, directional and environment emitters, smooth
//! and rough conductors and dielectrics, and anisotropic lobes all occur.

mod common;

use render::bsdf::ShadingContext;
use render::integrator::{self, RenderSettings};
use render::scene::Scene;
use std::sync::Mutex;
use std::sync::atomic::AtomicBool;
use virtual_lights::mis::camera::MisCamera;
use virtual_lights::mis::emitter_end::{
    LightPathEmitters, emission_pdf_direction, nee_pdf, origin_pdf, solid_angle_to_area,
};
use virtual_lights::mis::light_paths::trace_light_cache;
use virtual_lights::mis::light_tracing::{CameraFilm, LightTracing, splat_light_cache};
use virtual_lights::mis::merging::MergeKernel;
use virtual_lights::mis::observed::{Observed, PathPoint};
use virtual_lights::mis::weights::{Strategies, VertexPdfs, merge_weight, weight};

/// Unit direction from vertex `a` towards `b` (or towards the direction of `b` at infinity).
fn towards(a: &PathPoint, b: &PathPoint) -> render::math::Vec3 {
    if b.at_infinity {
        b.p
    } else {
        (b.p - a.p).normalize()
    }
}

/// Density at `at` of scattering towards `to` given the path arrived from `from` (world space,
/// importance or radiance sampling alike).
fn pdf_at(scene: &Scene, at: &PathPoint, from: render::math::Vec3, to: render::math::Vec3) -> f32 {
    let bsdf = scene.bsdf_of(at.shape);
    bsdf.pdf_solid_angle(
        &ShadingContext::new(at.uv),
        at.shading.to_local(from),
        at.shading.to_local(to),
    )
}

/// n_{n+1} / P(z_n) of the observed estimate: P from the filter's film density of its pixel and
/// the camera's pixels per unit area at z_n, d² and the cosine from the vertex positions.
fn light_tracing_term(scene: &Scene, film: &CameraFilm, o: &Observed) -> f32 {
    let Some(((px, py), film_px)) = o.pixel else {
        return 0.0;
    };
    let z = o.vertices.last().expect("a vertex");
    let Some(proj) = film.rays.project(z.p) else {
        return 0.0;
    };
    let origin = film.rays.origin();
    let d2 = (origin - z.p).length_squared();
    let cos = (origin - z.p).normalize().dot(z.ng).abs();
    let density = scene
        .film
        .filter
        .film_density(px, py, film.width, film.height, film_px);
    film.paths_per_sample / (density * proj.pixels_per_sr * cos / d2)
}

/// The densities of the observed full path, from its vertices only (delta flags taken from the
/// observation: which lobe a path took is not a function of its vertices).
fn reference(
    scene: &Scene,
    lp: &LightPathEmitters,
    film: &CameraFilm,
    o: &Observed,
) -> (Vec<VertexPdfs>, Strategies) {
    let z = &o.vertices;
    let n = z.len() - 1;
    let emitter = &scene.emitters.emitters[o.emitter];
    let camera = PathPoint {
        p: o.camera,
        ..z[n]
    };
    let after = |i: usize| if i < n { z[i + 1] } else { camera };
    let mut pdfs: Vec<VertexPdfs> = o
        .pdfs
        .iter()
        .map(|p| VertexPdfs {
            delta: p.delta,
            ..VertexPdfs::default()
        })
        .collect();
    // From the camera side: z_i sampled at z_{i+1}, which was reached from z_{i+2} (or the camera).
    for i in 0..n {
        let at = &z[i + 1];
        pdfs[i].from_camera = if pdfs[i + 1].delta {
            1.0
        } else {
            let p = pdf_at(scene, at, towards(at, &after(i + 1)), towards(at, &z[i]));
            if z[i].at_infinity {
                p
            } else {
                solid_angle_to_area(p, at.p, z[i].p, z[i].ng)
            }
        };
    }
    // From the light side: z_1 emitted from z_0, z_i scattered at z_{i−1} from z_{i−2}.
    pdfs[0].from_light = lp.pmf(o.emitter) * origin_pdf(emitter);
    if !z[0].at_infinity {
        for i in 1..=n {
            pdfs[i].from_light = if i == 1 {
                let d = towards(&z[0], &z[1]);
                solid_angle_to_area(
                    emission_pdf_direction(emitter, z[0].ng, d),
                    z[0].p,
                    z[1].p,
                    z[1].ng,
                )
            } else if pdfs[i - 1].delta {
                1.0
            } else {
                let at = &z[i - 1];
                let p = pdf_at(scene, at, towards(at, &z[i - 2]), towards(at, &z[i]));
                solid_angle_to_area(p, at.p, z[i].p, z[i].ng)
            };
        }
    }
    let to_light = towards(&z[1], &z[0]);
    let nee = nee_pdf(scene, emitter, z[1].p, to_light, z[0].p, z[0].ng);
    let strategies = Strategies {
        nee_origin: scene.emitters.pmf(o.emitter) * nee,
        emitter_hittable: !emitter.is_delta(),
        connections: if pdfs[0].from_light > 0.0 {
            o.strategies.connections
        } else {
            0.0
        },
        light_tracing: if pdfs[0].from_light > 0.0 {
            light_tracing_term(scene, film, o)
        } else {
            0.0
        },
        // The merges' disc is a setting of the pass, not of the path.
        merging: o.strategies.merging,
    };
    (pdfs, strategies)
}

/// Relative difference of a density as observed and as recomputed.
fn deviation(observed: f32, recomputed: f32) -> f32 {
    (observed - recomputed).abs() / (observed.abs().max(recomputed.abs()) + 1e-12)
}

/// Densities agree to this relative difference in all but a few estimates: hit points carry
/// f32 rounding and rays start from offset origins, so directions recomputed from vertex
/// positions differ from the sampled ones by up to ~10⁻⁴ rad, and a GGX lobe of roughness α
/// changes by up to 2/α per radian (0.7% for textured-light's α = 0.03).
const PRECISION: f32 = 1e-2;

/// Share of estimates allowed beyond [`PRECISION`] (the grazing and near-contact few).
const IMPRECISE_SHARE: f64 = 0.01;

/// No estimate may differ by more than this: a bookkeeping error (a density from the wrong
/// vertex, direction or measure) is off by cosines, squared distances or whole lobes, factors
/// far from 1, and in a large share of the estimates. The few near-contact corners (vertices
/// 10⁻² apart at grazing angles) reach 0.1 from the ray-origin offsets alone.
const GROSS: f32 = 0.25;

/// Whether the full path is away from the configurations where densities are ill-conditioned
/// in f32 and contributions vanish: every segment longer than 10⁻³ of the scene's radius and
/// more than 0.5° off the tangent planes at its ends (a segment along a surface, say between
/// two points of one floor, has a zero geometry term, but its densities flip with the last bit
/// of a direction).
fn well_conditioned(scene: &Scene, o: &Observed) -> bool {
    let z = &o.vertices;
    let radius = scene.bounding_sphere.1;
    let min_cos = 0.5f32.to_radians().sin();
    let camera = PathPoint {
        p: o.camera,
        ng: render::math::Vec3::ZERO,
        ..z[z.len() - 1]
    };
    let mut points: Vec<&PathPoint> = z.iter().collect();
    points.push(&camera);
    points.windows(2).all(|w| {
        let (a, b) = (w[0], w[1]);
        if a.at_infinity {
            return b.ng.dot(a.p).abs() > min_cos;
        }
        let d = b.p - a.p;
        let len = d.length();
        let dir = d / len;
        let ends_ok =
            |ng: render::math::Vec3| ng == render::math::Vec3::ZERO || ng.dot(dir).abs() > min_cos;
        len > 1e-3 * radius && ends_ok(a.ng) && ends_ok(b.ng)
    })
}

/// Renders `size`² pixels at `spp` with K = 2 connections and light tracing, and checks every
/// estimate and splat.
fn check_scene(name: &str, size: u32, spp: u32) {
    check_built(name, common::load(name, size), size, spp);
}

/// [`check_scene`] for a scene already built (`name` labels it). A camera other than the pinhole
/// gets no splat, and the camera samples' weights must leave light tracing out.
fn check_built(name: &str, scene: Scene, size: u32, spp: u32) {
    let lp = LightPathEmitters::new(&scene);
    let max_depth = scene.integrator.max_depth;
    let max_vertices = if max_depth < 0 {
        64
    } else {
        max_depth.max(0) as usize
    };
    let n_paths = size * size * spp;
    let cache = trace_light_cache(&scene, &lp, n_paths, max_vertices, 3, 1);
    let seen: Mutex<Vec<Observed>> = Mutex::new(Vec::new());
    let observer = |o: Observed| seen.lock().unwrap().push(o);
    let rays = scene.camera.prepare(size, size);
    let film = CameraFilm::new(
        &rays,
        scene.film.filter,
        (size, size),
        n_paths as f32 / spp as f32,
    );
    let connection_count = 0.7;
    // Merges beside the connections, so that their term is in every weight observed.
    let merging = MergeKernel::for_pass(0.05, scene.bounding_sphere.1, 1, false);
    let estimator = MisCamera {
        cache: &cache,
        emitters: &lp,
        connections: 2,
        connection_count,
        light_tracing: Some(&film),
        merging: Some(merging),
        max_depth,
        rr_depth: scene.integrator.rr_depth,
        hide_emitters: false,
        observer: Some(&observer),
    };
    let settings = RenderSettings {
        width: size,
        height: size,
        spp,
        seed: 5,
        spp_per_pass: spp,
    };
    integrator::render(
        &scene,
        &estimator,
        &settings,
        &|_, _| {},
        &AtomicBool::new(false),
    );
    let light_tracing = LightTracing {
        cache: &cache,
        film: &film,
        connection_count,
        merging: merging.area(),
        max_depth,
        observer: Some(&observer),
    };
    splat_light_cache(&scene, &light_tracing);
    let seen = seen.into_inner().unwrap();
    // Strategies s = 0, 1, connections, light tracing.
    let mut by_strategy = [0usize; 4];
    let mut imprecise = 0usize;
    let mut worst = (0.0f32, String::new());
    let mut skipped = 0usize;
    let mut unnormalised = 0usize;
    for o in &seen {
        let kind = if o.s == o.vertices.len() {
            3
        } else {
            o.s.min(2)
        };
        by_strategy[kind] += 1;
        if !well_conditioned(&scene, o) {
            skipped += 1;
            continue;
        }
        let (pdfs, strategies) = reference(&scene, &lp, &film, o);
        let n = pdfs.len() - 1;
        let mut pairs = vec![
            (o.strategies.nee_origin, strategies.nee_origin),
            (o.strategies.light_tracing, strategies.light_tracing),
            (o.weight, weight(&pdfs, &strategies, o.s)),
        ];
        for (i, (seen, recomputed)) in o.pdfs.iter().zip(&pdfs).take(n).enumerate() {
            if i > 0 || strategies.emitter_hittable {
                pairs.push((seen.from_camera, recomputed.from_camera));
            }
            if strategies.connections > 0.0 || strategies.light_tracing > 0.0 {
                pairs.push((seen.from_light, recomputed.from_light));
            }
        }
        if strategies.light_tracing > 0.0 {
            pairs.push((o.pdfs[n].from_light, pdfs[n].from_light));
        }
        // The path's weights over every strategy, merges included, sum to one.
        let total = (0..=n + 1)
            .map(|k| weight(&pdfs, &strategies, k))
            .sum::<f32>()
            + (2..=n)
                .map(|k| merge_weight(&pdfs, &strategies, k))
                .sum::<f32>();
        if (total - 1.0).abs() > 1e-4 {
            unnormalised += 1;
        }
        let d = pairs
            .iter()
            .map(|&(a, b)| deviation(a, b))
            .fold(0.0f32, f32::max);
        let flags_agree = strategies.emitter_hittable == o.strategies.emitter_hittable
            && strategies.connections == o.strategies.connections;
        let d = if flags_agree { d } else { f32::INFINITY };
        if d > PRECISION {
            imprecise += 1;
        }
        if d > worst.0 {
            worst = (
                d,
                format!(
                    "s = {}, n = {n}: observed {:?} {:?} w {}, recomputed {:?} {:?}",
                    o.s, o.pdfs, o.strategies, o.weight, pdfs, strategies
                ),
            );
        }
    }
    println!(
        "{name}: {} estimates by strategy s = 0, 1, connections, light tracing: {by_strategy:?}; {skipped} ill-conditioned left out; {imprecise} beyond {PRECISION}, largest relative difference {:.2e}",
        seen.len(),
        worst.0
    );
    assert!(
        worst.0 <= GROSS,
        "{name}: an estimate assembled other densities than its path's ({:.3}): {}",
        worst.0,
        worst.1
    );
    assert!(
        imprecise as f64 <= IMPRECISE_SHARE * seen.len() as f64,
        "{name}: {imprecise} of {} estimates differ by more than {PRECISION}; worst: {}",
        seen.len(),
        worst.1
    );
    assert_eq!(
        unnormalised, 0,
        "{name}: weights over all strategies of a path do not sum to one"
    );
    assert!(
        skipped * 10 < seen.len(),
        "{name}: {skipped} of {} estimates left out as ill-conditioned",
        seen.len()
    );
    // Every strategy the scene allows was exercised.
    assert!(by_strategy[1] > 0, "{name}: no next-event estimate");
    if lp.selection.is_some() {
        assert!(by_strategy[2] > 0, "{name}: no connection");
        if rays.is_pinhole() {
            assert!(by_strategy[3] > 0, "{name}: no light-tracing splat");
        } else {
            assert_eq!(
                by_strategy[3], 0,
                "{name}: a splat onto a camera without one"
            );
        }
    }
}

#[test]
fn cornell_box_strategies_weigh_their_paths_alike() {
    check_scene("cornell-box", 16, 4);
}

/// Filters with negative lobes: camera samples drawn from |w|, MIS weights with that density.
#[test]
fn cornell_box_with_signed_filters_strategies_weigh_their_paths_alike() {
    for filter in [
        render::film::ReconstructionFilter::Mitchell {
            b: 1.0 / 3.0,
            c: 1.0 / 3.0,
        },
        render::film::ReconstructionFilter::Lanczos { lobes: 3 },
    ] {
        let mut scene = common::load("cornell-box", 16);
        scene.film.filter = filter;
        check_built(&format!("cornell-box, {filter:?}"), scene, 16, 4);
    }
}

/// The orthographic and thin-lens cameras take no splat, and no weight counts light tracing.
#[test]
fn orthographic_and_thin_lens_weights_leave_light_tracing_out() {
    check_scene("orthographic", 16, 4);
    let mut scene = common::load("cornell-box", 16);
    let perspective = scene.camera.perspective().unwrap().clone();
    scene.camera = render::camera::Camera::ThinLens(render::camera::ThinLensCamera {
        perspective,
        aperture_radius: 0.15,
        focus_distance: 7.8,
    });
    check_built("cornell-box through a thin lens", scene, 16, 4);
}

#[test]
fn spot_reflector_strategies_weigh_their_paths_alike() {
    check_scene("spot-reflector", 16, 4);
}

#[test]
fn veach_mis_strategies_weigh_their_paths_alike() {
    check_scene("veach-mis", 16, 4);
}

#[test]
fn brushed_metal_strategies_weigh_their_paths_alike() {
    check_scene("brushed-metal", 16, 4);
}

#[test]
fn textured_light_strategies_weigh_their_paths_alike() {
    check_scene("textured-light", 16, 4);
}

/// With no connections the weights are the path tracer's, and so is every sample: the camera
/// estimator with K = 0 draws the same random numbers as `path` and renders its image up to the
/// rounding of the weights (f64 here, f32 in `path`), which is why `mis` renders a mix without
/// connections with `path` itself. A different sample (another random number consumed, another
/// weight) would differ by far more than 10⁻⁴.
#[test]
fn without_connections_mis_is_the_path_tracer() {
    let scene = common::load("veach-mis", 24);
    let lp = LightPathEmitters::new(&scene);
    let cache = trace_light_cache(&scene, &lp, 0, 8, 3, 1);
    let estimator = MisCamera {
        cache: &cache,
        emitters: &lp,
        connections: 0,
        connection_count: 0.0,
        light_tracing: None,
        merging: None,
        max_depth: scene.integrator.max_depth,
        rr_depth: scene.integrator.rr_depth,
        hide_emitters: false,
        observer: None,
    };
    let tracer = render::integrator::PathTracer {
        max_depth: scene.integrator.max_depth,
        rr_depth: scene.integrator.rr_depth,
        hide_emitters: false,
    };
    let settings = RenderSettings {
        width: 24,
        height: 24,
        spp: 4,
        seed: 9,
        spp_per_pass: 1,
    };
    let cancel = AtomicBool::new(false);
    let mis = integrator::render(&scene, &estimator, &settings, &|_, _| {}, &cancel);
    let path = integrator::render(&scene, &tracer, &settings, &|_, _| {}, &cancel);
    let worst = mis
        .image
        .pixels
        .iter()
        .zip(&path.image.pixels)
        .flat_map(|(a, b)| (0..3).map(move |c| (a[c] - b[c]).abs() / (b[c].abs() + 1e-3)))
        .fold(0.0f32, f32::max);
    assert!(worst < 1e-4, "mis with K = 0 differs from path by {worst}");
}
