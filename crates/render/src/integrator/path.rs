//! The reference path tracer (`path`): unidirectional path tracing with next-event estimation at
//! every non-delta vertex, BSDF sampling, both combined by multiple importance sampling with the
//! power heuristic (Veach & Guibas 1995), and Russian roulette — the estimator of Mitsuba 3's
//! `path` integrator, so the two agree in expectation on the same scene.
//!
//! `max_depth` has Mitsuba's meaning: the largest number of path segments from the camera;
//! −1 is unbounded, 1 shows only directly visible emitters, 2 adds direct illumination.
//! Shading normals are used as Mitsuba uses them: BSDFs are evaluated in the shading frame and no
//! further correction is applied on camera paths.

use super::{Integrator, RayCounters};
use crate::bsdf::TransportMode;
use crate::math::{Ray, Rgb, spawn_ray, spawn_segment};
use crate::sampling::Pcg32;
use crate::scene::Scene;

/// Settings of the path tracer.
#[derive(Clone, Debug)]
pub struct PathTracer {
    /// Longest path in segments; −1 for unbounded.
    pub max_depth: i32,
    /// Number of segments after which Russian roulette starts.
    pub rr_depth: i32,
    /// Do not show emitters seen directly from the camera.
    pub hide_emitters: bool,
}

impl Default for PathTracer {
    fn default() -> Self {
        Self {
            max_depth: -1,
            rr_depth: 5,
            hide_emitters: false,
        }
    }
}

/// Power heuristic with exponent 2.
#[inline]
fn mis_power(pdf_a: f32, pdf_b: f32) -> f32 {
    let a = pdf_a * pdf_a;
    let b = pdf_b * pdf_b;
    if a + b > 0.0 && (a + b).is_finite() {
        a / (a + b)
    } else if a.is_infinite() {
        1.0
    } else {
        0.0
    }
}

/// Hard cap on path length when `max_depth` is unbounded: Russian roulette ends paths long before
/// this in any physically plausible scene; the cap only guards against albedo ≥ 1 loops.
const UNBOUNDED_DEPTH_CAP: i32 = 1 << 12;

impl Integrator for PathTracer {
    fn radiance(
        &self,
        scene: &Scene,
        camera_ray: &Ray,
        t_max: f32,
        rng: &mut Pcg32,
        counters: &mut RayCounters,
    ) -> Rgb {
        let max_depth = if self.max_depth < 0 {
            UNBOUNDED_DEPTH_CAP
        } else {
            self.max_depth
        };
        if max_depth == 0 {
            return Rgb::ZERO;
        }
        let emitters = &scene.emitters;
        let mut radiance = Rgb::ZERO;
        let mut throughput = Rgb::ONE;
        let mut ray = *camera_ray;
        let mut ray_t_max = t_max;
        // Previous scattering vertex (for MIS of emitters hit by BSDF sampling).
        let mut prev_p = ray.origin;
        let mut prev_bsdf_pdf = 0.0f32;
        let mut prev_delta = true;
        let mut eta_scale = 1.0f32;
        let mut depth = 0i32;
        loop {
            counters.closest += 1;
            let Some(hit) = scene.accel.closest_hit(&ray, ray_t_max) else {
                break;
            };
            let sp = scene.surface_point(&hit);
            let wo_world = -ray.dir;

            // Emission at the hit point (front side only).
            if let Some(e) = scene.shape_emitter[hit.shape as usize] {
                let emitter = &emitters.area[e as usize];
                if sp.ng.dot(wo_world) > 0.0 && !(depth == 0 && self.hide_emitters) {
                    let weight = if depth == 0 || prev_delta {
                        1.0
                    } else {
                        let sel = emitters
                            .selection
                            .as_ref()
                            .map_or(0.0, |d| d.pmf(e as usize));
                        let geometry = &scene.shapes[hit.shape as usize].geometry;
                        let pdf_light =
                            sel * emitter.sampler.pdf_direction(geometry, prev_p, sp.p, sp.ng);
                        mis_power(prev_bsdf_pdf, pdf_light)
                    };
                    radiance += throughput * emitter.radiance * weight;
                }
            }

            if depth + 1 >= max_depth {
                break;
            }
            let bsdf = scene.bsdf_of(hit.shape);
            let wo = sp.shading.to_local(wo_world);

            // Next-event estimation.
            if !bsdf.is_delta() {
                if let Some(sel) = &emitters.selection {
                    let (e, pmf, _) = sel.sample(rng.next_f32());
                    let emitter = &emitters.area[e];
                    let geometry = &scene.shapes[emitter.shape as usize].geometry;
                    let u = rng.next_2d();
                    let u_prim = rng.next_f32();
                    if let Some(ds) = emitter.sampler.sample_direction(geometry, sp.p, u, u_prim)
                        && ds.n.dot(-ds.dir) > 0.0
                        && ds.pdf_solid_angle > 0.0
                    {
                        let wi = sp.shading.to_local(ds.dir);
                        let f = bsdf.eval(wo, wi, TransportMode::Radiance);
                        if f != Rgb::ZERO {
                            let (shadow, dist) = spawn_segment(sp.p, sp.ng, ds.p, ds.n);
                            counters.shadow += 1;
                            if !scene.accel.occluded(&shadow, dist) {
                                let pdf_light = pmf * ds.pdf_solid_angle;
                                let pdf_bsdf = bsdf.pdf_solid_angle(wo, wi);
                                let w = mis_power(pdf_light, pdf_bsdf);
                                radiance += throughput
                                    * f
                                    * wi.z.abs()
                                    * emitter.radiance
                                    * (w / pdf_light);
                            }
                        }
                    }
                }
            }

            // BSDF sampling.
            let u_lobe = rng.next_f32();
            let u = rng.next_2d();
            let Some(bs) = bsdf.sample(wo, u_lobe, u, TransportMode::Radiance) else {
                break;
            };
            if bs.weight == Rgb::ZERO {
                break;
            }
            throughput *= bs.weight;
            eta_scale *= bs.eta * bs.eta;
            let wi_world = sp.shading.to_world(bs.wi);
            prev_p = sp.p;
            prev_bsdf_pdf = bs.pdf;
            prev_delta = bs.is_delta;
            ray = spawn_ray(sp.p, sp.ng, wi_world);
            ray_t_max = f32::INFINITY;
            depth += 1;

            // Russian roulette on the throughput, as Mitsuba (survival ≤ 0.95).
            if depth >= self.rr_depth {
                let q = (throughput.max_element() * eta_scale).min(0.95);
                if !(rng.next_f32() < q) {
                    break;
                }
                throughput /= q;
            }
        }
        radiance
    }
}
