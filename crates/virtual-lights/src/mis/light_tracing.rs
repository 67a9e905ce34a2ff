//! Light tracing, the `mis` strategy s = n + 1: every connectable vertex of the pass's light
//! cache is connected to the pinhole and splats onto the pixels whose filter covers its film
//! position (Veach 1997, §10.2, the t = 1 strategy; pbrt-v3's `ConnectBDPT` with t = 1).
//!
//! A light vertex z_n with throughput β (power arriving from one light path) contributes to
//! pixel j
//!
//!   β · f(ω_in → ω_cam) · |ω_in·n_s| / |ω_in·n_g| · P_j(z_n) · w_j / N_L,
//!
//! with f the BSDF in importance mode (the adjoint shading-normal factor as `gather::pair_terms`
//! applies it to a VPL), N_L the pass's light paths, and P_j(z_n) = f_j(x) · pixels/sr ·
//! |ω_cam·n_g| / d² the density with which pixel j's camera samples reach z_n: f_j the filter's
//! film density at the point's film position x ([`ReconstructionFilter::film_density`]). A
//! camera sample of pixel j estimates the same filtered value with weight 1, so the two agree in
//! expectation. A filter with negative lobes (mitchell, lanczos) draws camera samples from a
//! density f_j ≠ its signed normalised weight g_j ([`ReconstructionFilter::film_weight`]), and
//! weights them g_j / f_j: a splat then carries g_j in place of f_j, while P_j (the camera
//! strategy's density in the MIS weights) keeps f_j. The weight w_j is the power heuristic against the camera strategies, whose
//! densities all carry P_j: [`weights::light_tracing_terms`] gives it for every pixel at once.
//!
//! Splats are computed in parallel, one list per chunk of the cache, and added to the film in
//! cache order, so the image does not depend on the thread count.

use super::emitter_end::solid_angle_to_area;
use super::light_paths::{LightCache, LightVertex};
use super::observed::{Observed, PathPoint};
use super::weights::{self, Strategies, VertexPdfs};
use rayon::prelude::*;
use render::bsdf::{ShadingContext, TransportMode};
use render::camera::{CameraRays, FilmProjection};
use render::film::ReconstructionFilter;
use render::integrator::{PixelSample, RayCounters};
use render::math::{Rgb, Vec2, Vec3, spawn_segment};
use render::scene::Scene;

/// The film light paths are connected to, and how many light paths a pixel's camera sample has
/// beside it.
pub struct CameraFilm<'a> {
    pub rays: &'a CameraRays,
    pub filter: ReconstructionFilter,
    pub width: u32,
    pub height: u32,
    /// n_{n+1}: light paths of the pass per camera sample of a pixel.
    pub paths_per_sample: f32,
    /// [`ReconstructionFilter::axis_scale`] of every column and row.
    column_scale: Vec<f64>,
    row_scale: Vec<f64>,
    /// [`ReconstructionFilter::axis_weight_scale`] of every column and row.
    column_weight_scale: Vec<f64>,
    row_weight_scale: Vec<f64>,
}

impl<'a> CameraFilm<'a> {
    pub fn new(
        rays: &'a CameraRays,
        filter: ReconstructionFilter,
        (width, height): (u32, u32),
        paths_per_sample: f32,
    ) -> Self {
        Self {
            rays,
            filter,
            width,
            height,
            paths_per_sample,
            column_scale: (0..width).map(|x| filter.axis_scale(x, width)).collect(),
            row_scale: (0..height).map(|y| filter.axis_scale(y, height)).collect(),
            column_weight_scale: (0..width)
                .map(|x| filter.axis_weight_scale(x, width))
                .collect(),
            row_weight_scale: (0..height)
                .map(|y| filter.axis_weight_scale(y, height))
                .collect(),
        }
    }

    /// The camera's area density of a point (`p`, geometric normal `ng`) per unit of the
    /// filter's film density — pixels per steradian × |cos θ_z| / d² — and where it projects (0
    /// and `None` off the film).
    pub fn pixels_per_area(&self, p: Vec3, ng: Vec3) -> (f32, Option<FilmProjection>) {
        match self.rays.project(p) {
            Some(proj) => {
                let cos = proj.to_camera.dot(ng).abs();
                (
                    proj.pixels_per_sr * cos / (proj.dist * proj.dist),
                    Some(proj),
                )
            }
            None => (0.0, None),
        }
    }

    /// f_j(x): the filter's film density of pixel (`px`, `py`) at film position `film_px`.
    fn density(&self, (px, py): (u32, u32), film_px: Vec2) -> f64 {
        let fx = self
            .filter
            .sampling_weight_1d(film_px.x - (px as f32 + 0.5)) as f64;
        let fy = self
            .filter
            .sampling_weight_1d(film_px.y - (py as f32 + 0.5)) as f64;
        fx * self.column_scale[px as usize] * fy * self.row_scale[py as usize]
    }

    /// g_j(x): the filter's signed normalised weight of pixel (`px`, `py`) at `film_px`
    /// (f_j itself for a non-negative filter).
    fn weight(&self, (px, py): (u32, u32), film_px: Vec2) -> f64 {
        if !self.filter.is_signed() {
            return self.density((px, py), film_px);
        }
        let gx = self.filter.eval_1d(film_px.x - (px as f32 + 0.5)) as f64;
        let gy = self.filter.eval_1d(film_px.y - (py as f32 + 0.5)) as f64;
        gx * self.column_weight_scale[px as usize] * gy * self.row_weight_scale[py as usize]
    }

    /// n_{n+1} / P_j(z_n) for camera sample `sample` whose first hit z_n is (`p`, `ng`): the
    /// light-tracing term of the camera strategies' weights.
    pub fn weight_term(&self, sample: &PixelSample, p: Vec3, ng: Vec3) -> f32 {
        let camera =
            self.density(sample.pixel, sample.film_px) as f32 * self.pixels_per_area(p, ng).0;
        if camera > 0.0 {
            self.paths_per_sample / camera
        } else {
            0.0
        }
    }
}

/// One light vertex connected to the camera, before the filter and the per-pixel weight.
#[derive(Clone, Copy, Debug)]
struct Splat {
    film_px: Vec2,
    /// β · f · |ω_in·n_s| / |ω_in·n_g| · pixels per area / N_L: times g_j w_j, pixel j's share.
    value: Rgb,
    /// The weight's terms: w_j = a / (a + b · P_j²), P_j = f_j · pixels per area.
    a: f64,
    b: f64,
    pixels_per_area: f64,
}

/// Cache vertices per parallel work item.
const CHUNK: usize = 1024;

/// What light tracing added to one pass: the splatted film (row-major, per pixel, already
/// divided by the pass's light paths) and the shadow rays it traced.
pub struct LightImage {
    pub pixels: Vec<[f64; 3]>,
    pub counters: RayCounters,
    pub splats: u64,
}

/// What the splats are computed with: the pass's light cache and film, the n_s of the
/// connection strategies (for the weights), the longest path (segments, the camera's included;
/// negative: unbounded), and the tests' observer.
pub struct LightTracing<'a> {
    pub cache: &'a LightCache,
    pub film: &'a CameraFilm<'a>,
    pub connection_count: f32,
    /// π r² of the pass's merges (0: no merging), for the camera strategies' weights.
    pub merging: f32,
    pub max_depth: i32,
    pub observer: Option<&'a (dyn Fn(Observed) + Sync)>,
}

/// Connects every connectable vertex of the cache to the camera and splats it.
pub fn splat_light_cache(scene: &Scene, lt: &LightTracing) -> LightImage {
    let (cache, film) = (lt.cache, lt.film);
    let chunks: Vec<&[u32]> = cache.connectable.chunks(CHUNK).collect();
    let parts: Vec<(Vec<Splat>, RayCounters)> = chunks
        .par_iter()
        .map(|chunk| {
            let mut out = Vec::new();
            let mut counters = RayCounters::default();
            for &v in *chunk {
                if let Some(s) = connect(scene, lt, v, &mut counters) {
                    out.push(s);
                }
            }
            (out, counters)
        })
        .collect();
    let mut image = LightImage {
        pixels: vec![[0.0; 3]; (film.width * film.height) as usize],
        counters: RayCounters::default(),
        splats: 0,
    };
    let r = film.filter.radius();
    for (splats, counters) in parts {
        image.counters.add(&counters);
        image.splats += splats.len() as u64;
        for s in splats {
            // Pixels whose centre c has |x − c| ≤ r on both axes.
            let range = |x: f32, extent: u32| {
                let lo = (x - r - 0.5).ceil().max(0.0) as u32;
                let hi = ((x + r - 0.5).floor() as i64).min(extent as i64 - 1);
                lo..(hi + 1).max(lo as i64) as u32
            };
            for py in range(s.film_px.y, film.height) {
                for px in range(s.film_px.x, film.width) {
                    let f = film.density((px, py), s.film_px);
                    if !(f > 0.0) {
                        continue;
                    }
                    let p = f * s.pixels_per_area;
                    let w = s.a / (s.a + s.b * p * p);
                    let g = film.weight((px, py), s.film_px);
                    let k = (py * film.width + px) as usize;
                    for c in 0..3 {
                        image.pixels[k][c] += s.value[c] as f64 * g * w;
                    }
                }
            }
        }
    }
    image
}

/// The splat of cache vertex `v`, or `None` when it cannot reach the camera.
fn connect(
    scene: &Scene,
    lt: &LightTracing,
    v_index: u32,
    counters: &mut RayCounters,
) -> Option<Splat> {
    let (cache, film) = (lt.cache, lt.film);
    let light = cache.subpath(v_index);
    let n = light.len() - 1;
    // z_0 … z_n and the camera: n + 1 segments.
    if lt.max_depth >= 0 && n as i32 + 1 > lt.max_depth {
        return None;
    }
    let v = &light[n];
    let (pixels_per_area, proj) = film.pixels_per_area(v.p, v.ng);
    let proj = proj?;
    if !(pixels_per_area > 0.0) {
        return None;
    }
    let bsdf = scene.bsdf_of(v.shape);
    let ctx = ShadingContext::perturbed(v.uv, &v.shading, v.ns_base);
    let w_in = v.shading.to_local(v.w_in);
    let w_cam = v.shading.to_local(proj.to_camera);
    let f = bsdf.eval(&ctx, w_in, w_cam, TransportMode::Importance);
    let in_ng = v.w_in.dot(v.ng).abs();
    if f == Rgb::ZERO || in_ng == 0.0 {
        return None;
    }
    let near = v.p + proj.to_camera * proj.dist_near;
    let (shadow, dist) = spawn_segment(v.p, v.ng, near, Vec3::ZERO);
    counters.shadow += 1;
    if scene.accel.occluded(&shadow, dist) {
        return None;
    }
    let mut pdfs: Vec<VertexPdfs> = light.iter().map(LightVertex::pdfs).collect();
    // z_n does not scatter: the camera path would arrive from the camera and sample z_{n−1}.
    pdfs[n].delta = false;
    let before = &light[n - 1];
    pdfs[n - 1].from_camera = solid_angle_to_area(
        bsdf.pdf_solid_angle(&ctx, w_cam, w_in),
        v.p,
        before.p,
        before.ng,
    );
    let emitter = light[0].shape as usize;
    let strategies = Strategies {
        nee_origin: light[0].nee_origin,
        emitter_hittable: !scene.emitters.emitters[emitter].is_delta(),
        connections: lt.connection_count,
        light_tracing: film.paths_per_sample,
        merging: lt.merging,
    };
    let (a, b) = weights::light_tracing_terms(&pdfs, &strategies)?;
    if let Some(observer) = lt.observer {
        // As the pixel under the film position weighs it.
        let pixel = (
            (proj.film_px.x as u32).min(film.width - 1),
            (proj.film_px.y as u32).min(film.height - 1),
        );
        let p = film.density(pixel, proj.film_px) * pixels_per_area as f64;
        let mut vertices = vec![PathPoint::emitter_end(light[0].p, light[0].ng, false)];
        vertices.extend(light[1..].iter().map(|l| l.point()));
        observer(Observed {
            s: n + 1,
            pdfs,
            strategies: Strategies {
                light_tracing: (film.paths_per_sample as f64 / p) as f32,
                ..strategies
            },
            vertices,
            emitter,
            camera: film.rays.origin(),
            pixel: Some((pixel, proj.film_px)),
            weight: (a / (a + b * p * p)) as f32,
        });
    }
    let value = v.beta * f * (w_in.z.abs() / in_ng * pixels_per_area / cache.n_paths as f32);
    value.is_finite().then_some(Splat {
        film_px: proj.film_px,
        value,
        a,
        b,
        pixels_per_area: pixels_per_area as f64,
    })
}
