//! Direct illumination shared by the integrators: next-event estimation towards a sampled
//! emitter of any kind, the MIS weight of an area light reached by BSDF sampling, and the
//! environment seen by a ray that escapes. Area lights and environments are combined with BSDF
//! sampling by the power heuristic (Veach & Guibas 1995); delta lights (point, spot,
//! directional) only by next-event estimation, which is the only strategy that can reach them.

use super::RayCounters;
use crate::bsdf::{Bsdf, ShadingContext, TransportMode};
use crate::emitter::{DirectTarget, Emitter};
use crate::geometry::SurfacePoint;
use crate::math::{Ray, Rgb, Vec3, offset_ray_origin, spawn_ray, spawn_segment};
use crate::sampling::Pcg32;
use crate::scene::Scene;

/// Power heuristic with exponent 2 for a sample drawn with density `pdf_a` against `pdf_b`.
#[inline]
pub fn mis_power(pdf_a: f32, pdf_b: f32) -> f32 {
    let a = pdf_a * pdf_a;
    let b = pdf_b * pdf_b;
    if a.is_infinite() {
        1.0
    } else if a + b > 0.0 && (a + b).is_finite() {
        a / (a + b)
    } else {
        0.0
    }
}

/// Next-event estimate of reflected direct light at `sp` towards `wo` (local shading frame):
/// one emitter picked by [`crate::emitter::selection_weights`], one sample on it ([`Emitter::sample_direct`]), one shadow ray;
/// weighted against BSDF sampling unless the light is a delta light. Uses four uniform
/// numbers. Returns zero for delta BSDFs.
pub fn next_event(
    scene: &Scene,
    sp: &SurfacePoint,
    bsdf: &Bsdf,
    wo: Vec3,
    rng: &mut Pcg32,
    counters: &mut RayCounters,
) -> Rgb {
    let emitters = &scene.emitters;
    let Some(sel) = &emitters.selection else {
        return Rgb::ZERO;
    };
    let (u_emitter, u, u_prim) = light_sample_numbers(rng);
    let (e, pmf, _) = sel.sample(u_emitter);
    if bsdf.is_delta() {
        return Rgb::ZERO;
    }
    let Some(emitter) = emitters.emitters.get(e) else {
        return Rgb::ZERO;
    };
    let Some(ds) = emitter.sample_direct(&scene.shapes, sp.p, u, u_prim) else {
        return Rgb::ZERO;
    };
    let wi = sp.shading.to_local(ds.dir);
    let ctx = ShadingContext::from(sp);
    let f = bsdf.eval(&ctx, wo, wi, TransportMode::Radiance);
    if f == Rgb::ZERO {
        return Rgb::ZERO;
    }
    let (shadow, dist) = shadow_ray(sp, &ds);
    counters.shadow += 1;
    if scene.accel.occluded(&shadow, dist) {
        return Rgb::ZERO;
    }
    let w = if ds.is_delta {
        1.0
    } else {
        mis_power(pmf * ds.pdf, bsdf.pdf_solid_angle(&ctx, wo, wi))
    };
    f * wi.z.abs() * ds.weight * (w / pmf)
}

/// The four numbers [`next_event`] draws, in its order: the emitter's, the point's on it, and
/// the primitive's.
#[inline]
fn light_sample_numbers(rng: &mut Pcg32) -> (f32, crate::math::Vec2, f32) {
    let u_emitter = rng.next_f32();
    let u = rng.next_2d();
    (u_emitter, u, rng.next_f32())
}

/// Starts loading what [`next_event`] will read for its light sample when it is called with a
/// generator in the state of `rng`: the light sample does not depend on the surface point, so a
/// caller can issue this before the ray query that finds the point and overlap the sample's
/// cache misses (an environment map's tables, [`Emitter::prefetch_direct`]) with the
/// traversal. A hint only: `rng` is not advanced and no result changes.
#[inline]
pub fn prefetch_next_event(scene: &Scene, rng: &Pcg32) {
    let emitters = &scene.emitters;
    // Only environments have tables worth it; without one the hint would be all cost.
    if emitters.environments.is_empty() {
        return;
    }
    let Some(sel) = &emitters.selection else {
        return;
    };
    let (u_emitter, u, _) = light_sample_numbers(&mut rng.clone());
    if let Some(emitter) = emitters.emitters.get(sel.sample(u_emitter).0) {
        emitter.prefetch_direct(u);
    }
}

/// The shadow ray of a direct-light sample and the distance to test.
pub fn shadow_ray(sp: &SurfacePoint, ds: &crate::emitter::DirectSample) -> (Ray, f32) {
    match ds.target {
        DirectTarget::Surface => spawn_segment(sp.p, sp.ng, ds.p, ds.n),
        DirectTarget::Point => {
            let o = offset_ray_origin(sp.p, sp.ng, ds.dir);
            let d = ds.p - o;
            let len = d.length();
            (Ray::new(o, d / len), len * (1.0 - 1e-4))
        }
        DirectTarget::Infinite => (spawn_ray(sp.p, sp.ng, ds.dir), f32::INFINITY),
    }
}

/// Radiance emitted by the emitter of shape `shape` at `sp` towards `wo_world`, weighted for a
/// hit reached by BSDF sampling from `prev_p` with density `prev_bsdf_pdf` (pass `None` when the
/// hit was reached by a camera ray or a delta lobe, which light sampling cannot produce).
pub fn emitted(
    scene: &Scene,
    shape: u32,
    sp: &SurfacePoint,
    wo_world: Vec3,
    prev: Option<(Vec3, f32)>,
) -> Rgb {
    let Some(e) = scene.shape_emitter[shape as usize] else {
        return Rgb::ZERO;
    };
    let emitters = &scene.emitters;
    let Some(Emitter::Area(emitter)) = emitters.emitters.get(e as usize) else {
        return Rgb::ZERO;
    };
    if !(sp.ng.dot(wo_world) > 0.0) {
        return Rgb::ZERO;
    }
    let weight = match prev {
        None => 1.0,
        Some((prev_p, prev_bsdf_pdf)) => {
            let geometry = &scene.shapes[shape as usize].geometry;
            let pdf_light = emitters.pmf(e as usize)
                * emitter.sampler.pdf_direction(geometry, prev_p, sp.p, sp.ng);
            mis_power(prev_bsdf_pdf, pdf_light)
        }
    };
    emitter.radiance_at(sp.uv) * weight
}

/// Radiance of the environment emitters along a ray that left the scene in direction `dir`,
/// each weighted against its own light-sampling density when the ray was sampled from a BSDF
/// with density `prev_bsdf_pdf` (`None` after the camera or a delta lobe: weight 1).
pub fn escaped(scene: &Scene, dir: Vec3, prev_bsdf_pdf: Option<f32>) -> Rgb {
    let emitters = &scene.emitters;
    let mut sum = Rgb::ZERO;
    for &i in &emitters.environments {
        let Some(e) = emitters.emitters.get(i as usize) else {
            continue;
        };
        let l = e.eval_infinite(dir);
        if l == Rgb::ZERO {
            continue;
        }
        let w = match prev_bsdf_pdf {
            None => 1.0,
            Some(pdf) => {
                let pdf_light = emitters.pmf(i as usize)
                    * e.pdf_direct(&scene.shapes, Vec3::ZERO, dir, Vec3::ZERO, Vec3::ZERO);
                mis_power(pdf, pdf_light)
            }
        };
        sum += l * w;
    }
    sum
}
