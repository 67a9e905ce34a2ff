//! Light tracing to virtual point lights (docs/algorithms.md §3; Keller 1997, pbrt-v2's `igi`).
//!
//! Each path starts at an emitter chosen as light samples choose them
//! (`render::emitter::selection_weights`: finite ones by power), with an emitted ray from the emitter's own
//! emission sampling (`Emitter::sample_emission`: for area lights a point uniform over the area
//! and a cosine-weighted direction; point and spot lights at their position; directional and
//! environment lights from the scene's bounding disc); its weight is
//! L_e·|cos| / (p_pos · p_dir · p_L · N) for N paths. At every vertex whose
//! BSDF is not purely delta a VPL is stored with the power arriving there; the path continues by
//! sampling the BSDF in importance mode, with the adjoint shading-normal correction
//! |ω_in·n_s||ω_out·n_g| / (|ω_in·n_g||ω_out·n_s|) (Veach 1997, §5.3), and Russian roulette with
//! survival q = min(1, lum(m)) of the step's multiplier m.

use crate::vpl::{Vpl, VplSet};
use rayon::prelude::*;
use render::bsdf::{ShadingContext, TransportMode};
use render::math::{Ray, Rgb, luminance, spawn_ray};
use render::sampling::Pcg32;
use render::scene::Scene;

/// Settings of VPL generation.
#[derive(Clone, Copy, Debug)]
pub struct LightTracer {
    /// Number of light paths (the VPL count is larger: one per non-delta vertex).
    pub n_paths: u32,
    /// Largest bounce index stored (1 = first surface hit). Paths stop after it.
    pub max_bounce: u32,
}

/// Salt that separates light-path random streams from camera-sample streams of the same seed.
const LIGHT_STREAM_SALT: u64 = 0x6c69_6768_7470_6174;

/// Paths per parallel work item; the set's order does not depend on the thread count.
const CHUNK: u32 = 256;

/// Traces `tracer.n_paths` light paths with random streams derived from (`seed`, `set_index`) and
/// returns their VPLs in path order.
pub fn trace_vpls(scene: &Scene, tracer: &LightTracer, seed: u64, set_index: u64) -> VplSet {
    let n = tracer.n_paths;
    let chunks: Vec<u32> = (0..n.div_ceil(CHUNK)).collect();
    let parts: Vec<VplSet> = chunks
        .par_iter()
        .map(|&c| {
            let mut set = VplSet::default();
            for path in c * CHUNK..((c + 1) * CHUNK).min(n) {
                let mut rng = Pcg32::for_item(seed ^ LIGHT_STREAM_SALT, set_index, path as u64);
                trace_one(scene, tracer, path, &mut rng, &mut set);
            }
            set
        })
        .collect();
    let mut out = VplSet::default();
    for p in parts {
        out.extend(p);
    }
    out.n_paths = n;
    out
}

fn trace_one(scene: &Scene, tracer: &LightTracer, path: u32, rng: &mut Pcg32, out: &mut VplSet) {
    let emitters = &scene.emitters;
    let Some(sel) = &emitters.selection else {
        return;
    };
    let (e, pmf, _) = sel.sample(rng.next_f32());
    let Some(emitter) = emitters.emitters.get(e) else {
        return;
    };
    let u_pos = rng.next_2d();
    let u_prim = rng.next_f32();
    let u_dir = rng.next_2d();
    let Some(es) = emitter.sample_emission(&scene.shapes, u_pos, u_prim, u_dir) else {
        return;
    };
    let mut power: Rgb = es.weight / (pmf * tracer.n_paths as f32);
    let mut ray = match es.surface_normal {
        Some(n) => spawn_ray(es.origin, n, es.dir),
        None => Ray::new(es.origin, es.dir),
    };
    let mut bounce = 1u32;
    loop {
        let Some(hit) = scene.accel.closest_hit(&ray, f32::INFINITY) else {
            return;
        };
        let sp = scene.surface_point(&hit);
        let bsdf = scene.bsdf_of(hit.shape);
        let w_in = -ray.dir;
        if !bsdf.is_delta() {
            out.push(Vpl {
                position: sp.p,
                normal_geometric: sp.ng,
                normal_shading: sp.shading.n,
                tangent_shading: sp.shading.s,
                normal_base: sp.ns_base,
                uv: sp.uv,
                w_in,
                power,
                shape: hit.shape,
                bounce: bounce.min(u16::MAX as u32) as u16,
                path,
            });
        }
        if bounce >= tracer.max_bounce {
            return;
        }
        // Light-side direction is known; sample where the light goes next.
        let w_in_local = sp.shading.to_local(w_in);
        let Some(bs) = bsdf.sample_rng(
            &ShadingContext::from(&sp),
            w_in_local,
            rng,
            TransportMode::Importance,
        ) else {
            return;
        };
        let w_out = sp.shading.to_world(bs.wi);
        let in_ng = w_in.dot(sp.ng);
        let out_ns = bs.wi.z;
        if in_ng == 0.0 || out_ns == 0.0 {
            return;
        }
        let correction = (w_in_local.z * w_out.dot(sp.ng)).abs() / (in_ng * out_ns).abs();
        let m = bs.weight * correction;
        let q = luminance(m).min(1.0);
        if !(q > 0.0) || rng.next_f32() >= q {
            return;
        }
        power *= m / q;
        if !power.is_finite() {
            return;
        }
        ray = spawn_ray(sp.p, sp.ng, w_out);
        bounce += 1;
    }
}
