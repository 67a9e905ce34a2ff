//! Direct illumination shared by the integrators: next-event estimation towards a sampled
//! emitter, and the MIS weight of an emitter reached by BSDF sampling. Both use the power
//! heuristic (Veach & Guibas 1995) between the emitter-sampling and BSDF-sampling densities.

use super::RayCounters;
use crate::bsdf::{Bsdf, ShadingContext, TransportMode};
use crate::geometry::SurfacePoint;
use crate::math::{Rgb, Vec3, spawn_segment};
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
/// one emitter picked by power, one point on it sampled by solid angle, one shadow ray; weighted
/// against BSDF sampling. Uses four uniform numbers. Returns zero for delta BSDFs.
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
    let (e, pmf, _) = sel.sample(rng.next_f32());
    let u = rng.next_2d();
    let u_prim = rng.next_f32();
    if bsdf.is_delta() {
        return Rgb::ZERO;
    }
    let emitter = &emitters.area[e];
    let geometry = &scene.shapes[emitter.shape as usize].geometry;
    let Some(ds) = emitter.sampler.sample_direction(geometry, sp.p, u, u_prim) else {
        return Rgb::ZERO;
    };
    if !(ds.n.dot(-ds.dir) > 0.0 && ds.pdf_solid_angle > 0.0) {
        return Rgb::ZERO;
    }
    let wi = sp.shading.to_local(ds.dir);
    let ctx = ShadingContext::from(sp);
    let f = bsdf.eval(&ctx, wo, wi, TransportMode::Radiance);
    if f == Rgb::ZERO {
        return Rgb::ZERO;
    }
    let (shadow, dist) = spawn_segment(sp.p, sp.ng, ds.p, ds.n);
    counters.shadow += 1;
    if scene.accel.occluded(&shadow, dist) {
        return Rgb::ZERO;
    }
    let pdf_light = pmf * ds.pdf_solid_angle;
    let w = mis_power(pdf_light, bsdf.pdf_solid_angle(&ctx, wo, wi));
    f * wi.z.abs() * emitter.radiance * (w / pdf_light)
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
    let emitter = &emitters.area[e as usize];
    if !(sp.ng.dot(wo_world) > 0.0) {
        return Rgb::ZERO;
    }
    let weight = match prev {
        None => 1.0,
        Some((prev_p, prev_bsdf_pdf)) => {
            let sel = emitters
                .selection
                .as_ref()
                .map_or(0.0, |d| d.pmf(e as usize));
            let geometry = &scene.shapes[shape as usize].geometry;
            let pdf_light = sel * emitter.sampler.pdf_direction(geometry, prev_p, sp.p, sp.ng);
            mis_power(prev_bsdf_pdf, pdf_light)
        }
    };
    emitter.radiance * weight
}
