//! The light-vertex cache of one `mis` pass: light paths traced from the finite emitters, every
//! vertex kept with the densities its full paths' weights need ([`super::weights`]), and the
//! connectable vertices (non-delta BSDF, off the emitter) listed for uniform selection
//! (Davidovič et al. 2014, §4.2; SeeSharp's `VertexCacheBidir`).
//!
//! Light transport follows `crate::light_tracer`: importance-mode BSDF sampling with the adjoint
//! shading-normal correction and Russian roulette on the step's multiplier. The throughput of a
//! vertex is the power arriving there from one light path (not divided by the path count).

use super::emitter_end::{
    LightPathEmitters, emission_pdf_direction, nee_pdf, origin_pdf, solid_angle_to_area,
};
use rayon::prelude::*;
use render::bsdf::{ShadingContext, TransportMode};
use render::math::{Frame, Ray, Rgb, Vec2, Vec3, luminance, spawn_ray};
use render::sampling::Pcg32;
use render::scene::Scene;

/// One vertex of a light path. Vertex 0 lies on the emitter.
#[derive(Clone, Copy, Debug)]
pub struct LightVertex {
    pub p: Vec3,
    /// Geometric normal (the emitter's surface normal at vertex 0; zero for a point light).
    pub ng: Vec3,
    /// Shading frame (unused at vertex 0).
    pub shading: Frame,
    /// The shading normal before a frame perturbation ([`render::geometry::SurfacePoint::ns_base`]).
    pub ns_base: Vec3,
    pub uv: Vec2,
    /// Shape hit (vertex 0: the emitter's index in the scene's emitter list).
    pub shape: u32,
    /// Unit direction towards the previous vertex (zero at vertex 0).
    pub w_in: Vec3,
    /// Power arriving at the vertex along the path (vertex 0: the emitted power sample).
    pub beta: Rgb,
    /// Area density of this vertex from the light side (vertex 0: emitter choice × origin).
    pub from_light: f32,
    /// Area density of this vertex from the next vertex's side (filled when the path goes on two
    /// vertices further; 0 until then).
    pub from_camera: f32,
    /// Scattering here continued through a delta lobe.
    pub delta: bool,
    /// Vertex 0 only: next-event density of this point from vertex 1 (choice included).
    pub nee_origin: f32,
}

/// The light paths of one pass.
#[derive(Clone, Debug, Default)]
pub struct LightCache {
    /// All vertices, path after path.
    pub vertices: Vec<LightVertex>,
    /// Index (into `vertices`) of the first vertex of the path each vertex belongs to.
    pub path_start: Vec<u32>,
    /// The connectable vertices (index ≥ 1, BSDF with a non-delta part).
    pub connectable: Vec<u32>,
    /// Light paths traced.
    pub n_paths: u32,
    /// Closest-hit queries spent.
    pub rays: u64,
}

impl LightVertex {
    /// The vertex's densities for the weights.
    pub fn pdfs(&self) -> super::weights::VertexPdfs {
        super::weights::VertexPdfs {
            from_light: self.from_light,
            from_camera: self.from_camera,
            delta: self.delta,
        }
    }

    /// The vertex as a path point (tests; vertex 0 is the emitter end).
    pub fn point(&self) -> super::observed::PathPoint {
        super::observed::PathPoint {
            p: self.p,
            ng: self.ng,
            shading: self.shading,
            uv: self.uv,
            shape: self.shape,
            at_infinity: false,
        }
    }
}

impl LightCache {
    /// The path of vertex `v`: its vertices 0 … v, in order from the emitter.
    pub fn subpath(&self, v: u32) -> &[LightVertex] {
        let start = self.path_start[v as usize] as usize;
        &self.vertices[start..=v as usize]
    }
}

/// Salt that separates the light paths' random streams from the camera samples'.
const LIGHT_STREAM_SALT: u64 = 0x6d69_735f_6c69_6768;

/// Paths per parallel work item (the cache's order does not depend on the thread count).
const CHUNK: u32 = 256;

/// Traces `n_paths` light paths of at most `max_vertices` vertices (emitter vertex included) for
/// pass `pass`, with random streams from (`seed`, `pass`, path index).
pub fn trace_light_cache(
    scene: &Scene,
    emitters: &LightPathEmitters,
    n_paths: u32,
    max_vertices: usize,
    seed: u64,
    pass: u64,
) -> LightCache {
    let chunks: Vec<u32> = (0..n_paths.div_ceil(CHUNK)).collect();
    let parts: Vec<(Vec<LightVertex>, u64)> = chunks
        .par_iter()
        .map(|&c| {
            let mut vertices = Vec::new();
            let mut rays = 0u64;
            for path in c * CHUNK..((c + 1) * CHUNK).min(n_paths) {
                let mut rng = Pcg32::for_item(seed ^ LIGHT_STREAM_SALT, pass, path as u64);
                rays += trace_one(scene, emitters, max_vertices, &mut rng, &mut vertices);
            }
            (vertices, rays)
        })
        .collect();
    let mut cache = LightCache {
        n_paths,
        ..LightCache::default()
    };
    for (vertices, rays) in parts {
        cache.rays += rays;
        let offset = cache.vertices.len() as u32;
        let mut start = offset;
        for (i, v) in vertices.into_iter().enumerate() {
            let index = offset + i as u32;
            if v.w_in == Vec3::ZERO {
                start = index; // an emitter vertex starts a path
            } else if !scene.bsdf_of(v.shape).is_delta() {
                cache.connectable.push(index);
            }
            cache.path_start.push(start);
            cache.vertices.push(v);
        }
    }
    cache
}

/// Traces one light path, appending its vertices; returns the closest-hit queries made.
fn trace_one(
    scene: &Scene,
    emitters: &LightPathEmitters,
    max_vertices: usize,
    rng: &mut Pcg32,
    out: &mut Vec<LightVertex>,
) -> u64 {
    let Some(sel) = &emitters.selection else {
        return 0;
    };
    let (e, pmf, _) = sel.sample(rng.next_f32());
    let Some(emitter) = scene.emitters.emitters.get(e) else {
        return 0;
    };
    let u_pos = rng.next_2d();
    let u_prim = rng.next_f32();
    let u_dir = rng.next_2d();
    let Some(es) = emitter.sample_emission(&scene.shapes, u_pos, u_prim, u_dir) else {
        return 0;
    };
    let n0 = es.surface_normal.unwrap_or(Vec3::ZERO);
    let first = out.len();
    out.push(LightVertex {
        p: es.origin,
        ng: n0,
        shading: Frame::from_normal(if n0 == Vec3::ZERO { Vec3::Z } else { n0 }),
        ns_base: if n0 == Vec3::ZERO { Vec3::Z } else { n0 },
        uv: Vec2::ZERO,
        shape: e as u32,
        w_in: Vec3::ZERO,
        beta: es.weight / pmf,
        from_light: pmf * origin_pdf(emitter),
        from_camera: 0.0,
        delta: false,
        nee_origin: 0.0,
    });
    let mut ray = match es.surface_normal {
        Some(n) => spawn_ray(es.origin, n, es.dir),
        None => Ray::new(es.origin, es.dir),
    };
    // Area density of the next vertex from the light side, still in solid angle at its origin.
    let mut pdf_dir_next = emission_pdf_direction(emitter, n0, es.dir);
    let mut delta_next = false;
    let mut beta = es.weight / pmf;
    let mut rays = 0u64;
    while out.len() - first < max_vertices {
        rays += 1;
        let Some(hit) = scene.accel.closest_hit(&ray, f32::INFINITY) else {
            break;
        };
        let sp = scene.surface_point(&hit);
        let prev = *out.last().expect("the emitter vertex");
        let w_in = -ray.dir;
        let from_light = if delta_next {
            1.0
        } else {
            solid_angle_to_area(pdf_dir_next, prev.p, sp.p, sp.ng)
        };
        if out.len() - first == 1 {
            // The emitter vertex as next-event estimation from this vertex would pick it.
            let nee = nee_pdf(scene, emitter, sp.p, -w_in, prev.p, prev.ng);
            out[first].nee_origin = scene.emitters.pmf(e) * nee;
        }
        out.push(LightVertex {
            p: sp.p,
            ng: sp.ng,
            shading: sp.shading,
            ns_base: sp.ns_base,
            uv: sp.uv,
            shape: hit.shape,
            w_in,
            beta,
            from_light,
            from_camera: 0.0,
            delta: false,
            nee_origin: 0.0,
        });
        if out.len() - first >= max_vertices {
            break;
        }
        let bsdf = scene.bsdf_of(hit.shape);
        let ctx = ShadingContext::from(&sp);
        let w_in_local = sp.shading.to_local(w_in);
        let Some(bs) = bsdf.sample_rng(&ctx, w_in_local, rng, TransportMode::Importance) else {
            break;
        };
        let w_out = sp.shading.to_world(bs.wi);
        // The previous vertex as a camera path coming from the next vertex would sample it.
        let here = out.len() - 1;
        out[here - 1].from_camera = if bs.is_delta {
            1.0
        } else {
            let pdf_rev = bsdf.pdf_solid_angle(&ctx, bs.wi, w_in_local);
            solid_angle_to_area(pdf_rev, sp.p, prev.p, prev.ng)
        };
        out[here].delta = bs.is_delta;
        let in_ng = w_in.dot(sp.ng);
        let out_ns = bs.wi.z;
        if in_ng == 0.0 || out_ns == 0.0 {
            break;
        }
        let correction = (w_in_local.z * w_out.dot(sp.ng)).abs() / (in_ng * out_ns).abs();
        let m = bs.weight * correction;
        let q = luminance(m).min(1.0);
        if !(q > 0.0) || rng.next_f32() >= q {
            break;
        }
        beta *= m / q;
        if !beta.is_finite() {
            break;
        }
        pdf_dir_next = bs.pdf;
        delta_next = bs.is_delta;
        ray = spawn_ray(sp.p, sp.ng, w_out);
    }
    rays
}
