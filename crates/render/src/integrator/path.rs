//! The reference path tracer (`path`): unidirectional path tracing with next-event estimation at
//! every non-delta vertex, BSDF sampling, both combined by multiple importance sampling with the
//! power heuristic (Veach & Guibas 1995), and Russian roulette — the estimator of Mitsuba 3's
//! `path` integrator, so the two agree in expectation on the same scene.
//!
//! `max_depth` has Mitsuba's meaning: the largest number of path segments from the camera;
//! −1 is unbounded, 1 shows only directly visible emitters, 2 adds direct illumination.
//! Shading normals are used as Mitsuba uses them: BSDFs are evaluated in the shading frame and no
//! further correction is applied on camera paths.

use super::direct::{emitted, escaped, next_event, prefetch_next_event};
use super::{Integrator, RayCounters};
use crate::bsdf::{ShadingContext, TransportMode};
use crate::math::{Ray, Rgb, spawn_ray};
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

/// Hard cap on path length when `max_depth` is unbounded: Russian roulette ends paths long before
/// this in any physically plausible scene; the cap only guards against albedo ≥ 1 loops.
pub const UNBOUNDED_DEPTH_CAP: i32 = 1 << 12;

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
        let mut radiance = Rgb::ZERO;
        let mut throughput = Rgb::ONE;
        let mut ray = *camera_ray;
        let mut ray_t_max = t_max;
        // Previous scattering vertex and BSDF density, for MIS of emitters hit by BSDF sampling;
        // `None` after the camera or a delta lobe.
        let mut prev: Option<(crate::math::Vec3, f32)> = None;
        let mut eta_scale = 1.0f32;
        let mut depth = 0i32;
        loop {
            if depth + 1 < max_depth {
                // The next event at the vertex this ray finds draws its light sample from `rng`
                // as it is now.
                prefetch_next_event(scene, rng);
            }
            counters.closest += 1;
            let Some(hit) = scene.accel.closest_hit(&ray, ray_t_max) else {
                // Escaped: environment emitters, MIS-weighted against their sampling density.
                if !(depth == 0 && self.hide_emitters) {
                    radiance += throughput * escaped(scene, ray.dir, prev.map(|(_, pdf)| pdf));
                }
                break;
            };
            let sp = scene.surface_point(&hit);
            let wo_world = -ray.dir;
            if !(depth == 0 && self.hide_emitters) {
                radiance += throughput * emitted(scene, hit.shape, &sp, wo_world, prev);
            }
            if depth + 1 >= max_depth {
                break;
            }
            let bsdf = scene.bsdf_of(hit.shape);
            let wo = sp.shading.to_local(wo_world);
            radiance += throughput * next_event(scene, &sp, bsdf, wo, rng, counters);

            let Some(bs) =
                bsdf.sample_rng(&ShadingContext::from(&sp), wo, rng, TransportMode::Radiance)
            else {
                break;
            };
            if bs.weight == Rgb::ZERO {
                break;
            }
            throughput *= bs.weight;
            eta_scale *= bs.eta * bs.eta;
            prev = if bs.is_delta {
                None
            } else {
                Some((sp.p, bs.pdf))
            };
            ray = spawn_ray(sp.p, sp.ng, sp.shading.to_world(bs.wi));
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
