//! The camera side of the `mis` integrator: a camera path traced as the path tracer traces it,
//! with three kinds of strategies at its vertices — emitters hit by BSDF sampling (s = 0),
//! next-event estimation (s = 1), and connections to vertices of the pass's light cache
//! (s ≥ 2), with merges at the same pairs where the pass merges ([`super::merging`]) — each
//! weighted by the power heuristic over all of them ([`super::weights`]), light tracing
//! ([`super::light_tracing`]) included.
//!
//! Every vertex keeps its area densities from both sides, so each strategy assembles the
//! densities of the full path it produced: the stored ones, plus the four that depend on the new
//! connection (Veach 1997, §10.2; pbrt-v3's `MISWeight` keeps the same bookkeeping). With
//! `connections` = K, each non-delta camera vertex connects to K light vertices drawn uniformly
//! from the cache's N connectable ones, and the estimate is scaled by N / (K · paths): an
//! unbiased estimate of connecting to every vertex of every light path, divided by the path count.

use super::emitter_end::{
    LightPathEmitters, emission_pdf_direction, origin_pdf, solid_angle_to_area,
};
use super::light_paths::{LightCache, LightVertex};
use super::light_tracing::CameraFilm;
use super::merging::MergeKernel;
use super::observed::{Observed, PathPoint};
use super::scratch::Scratch;
use super::weights::{Strategies, VertexPdfs, merge_weight, weight};
use crate::gather::{VplEmission, pair_terms};
use crate::vpl::Vpl;
use render::bsdf::{Bsdf, ShadingContext, TransportMode};
use render::emitter::{DirectTarget, Emitter};
use render::geometry::SurfacePoint;
use render::integrator::direct::shadow_ray;
use render::integrator::path::UNBOUNDED_DEPTH_CAP;
use render::integrator::{Integrator, PixelSample, RayCounters};
use render::math::{Ray, Rgb, Vec2, Vec3, spawn_ray, spawn_segment};
use render::sampling::Pcg32;
use render::scene::Scene;
use std::cell::Cell;

thread_local! {
    static PDFS: Cell<Vec<VertexPdfs>> = const { Cell::new(Vec::new()) };
    static CAMERA_PATH: Cell<Vec<CameraVertex>> = const { Cell::new(Vec::new()) };
}

/// Longest camera path of an unbounded `max_depth` (Russian roulette ends paths long before).
pub const MIS_DEPTH_CAP: i32 = 64;

/// A camera path vertex.
#[derive(Clone, Copy, Debug)]
struct CameraVertex {
    sp: SurfacePoint,
    shape: u32,
    /// Towards the previous vertex (or the camera), world space.
    wo: Vec3,
    /// Throughput of the path up to this vertex (before its scattering).
    beta: Rgb,
    /// Area density from the camera side (1 for the first hit: the camera's own cancels).
    from_camera: f32,
    /// Area density from the light side (set when the path goes on two vertices further).
    from_light: f32,
    delta: bool,
}

impl CameraVertex {
    fn pdfs(&self) -> VertexPdfs {
        VertexPdfs {
            from_light: self.from_light,
            from_camera: self.from_camera,
            delta: self.delta,
        }
    }
    fn point(&self) -> PathPoint {
        PathPoint {
            p: self.sp.p,
            ng: self.sp.ng,
            shading: self.sp.shading,
            uv: self.sp.uv,
            shape: self.shape,
            at_infinity: false,
        }
    }
}

/// What every strategy of one camera sample shares: the light-tracing term of the weights
/// (n_{n+1} / P(z_n), z_n the camera path's first hit), and for the observer the camera ray's
/// origin and the pixel sample.
#[derive(Clone, Copy)]
struct Eye {
    light_tracing: f32,
    camera: Vec3,
    pixel: Option<((u32, u32), Vec2)>,
}

/// The last vertex of a camera path, where a strategy connects: the path so far (that vertex
/// last), its BSDF, and the sample's [`Eye`].
#[derive(Clone, Copy)]
struct PathEnd<'c> {
    cam: &'c [CameraVertex],
    bsdf: &'c Bsdf,
    eye: Eye,
}

/// The camera-side estimator of one pass.
pub struct MisCamera<'a> {
    pub cache: &'a LightCache,
    pub emitters: &'a LightPathEmitters,
    /// K: light vertices connected to each non-delta camera vertex (0: path tracing only).
    pub connections: u32,
    /// n_s of the weights: K · paths / (expected connectable vertices).
    pub connection_count: f32,
    /// Light tracing in this pass: the film the light paths splat onto, and n_{n+1}. `None`:
    /// no light tracing.
    pub light_tracing: Option<&'a CameraFilm<'a>>,
    /// Merging at the connection pairs ([`super::merging`]); `None`: no merging.
    pub merging: Option<MergeKernel>,
    pub max_depth: i32,
    pub rr_depth: i32,
    pub hide_emitters: bool,
    /// Receives every weighted estimate (tests only).
    pub observer: Option<&'a (dyn Fn(Observed) + Sync)>,
}

/// Density at a BSDF of scattering from `from` towards `to` (world directions), as its
/// importance or radiance sampler would produce `to` given `from`.
#[inline]
fn bsdf_pdf(
    bsdf: &Bsdf,
    sp_shading: &render::math::Frame,
    ctx: &ShadingContext,
    from: Vec3,
    to: Vec3,
) -> f32 {
    bsdf.pdf_solid_angle(ctx, sp_shading.to_local(from), sp_shading.to_local(to))
}

impl MisCamera<'_> {
    /// Whether any strategy takes light-side vertices past z_0: without one, no weight reads a
    /// density from the light side past z_0, and the camera path skips computing them (a BSDF
    /// density per vertex, the most expensive part of the bookkeeping).
    #[inline]
    fn connects(&self) -> bool {
        !self.merge_only() && (self.connection_count > 0.0 || self.light_tracing.is_some())
    }

    /// [`super::merging::Merge::Only`]: merges at the first non-delta camera vertex carry all
    /// indirect light, with weight 1.
    #[inline]
    fn merge_only(&self) -> bool {
        self.merging.is_some_and(|m| m.only)
    }

    /// The weights' counts of connections and merges.
    #[inline]
    fn connection_strategies(&self) -> (f32, f32) {
        if self.merge_only() {
            (0.0, 0.0)
        } else {
            (
                self.connection_count,
                self.merging.map_or(0.0, |m| m.area()),
            )
        }
    }

    /// Hands an estimate to the observer, if there is one (`make` runs only then).
    fn observe(&self, make: impl FnOnce() -> Observed) {
        if let Some(obs) = self.observer {
            obs(make());
        }
    }

    /// The camera vertices z_1 … z_n of a path whose light end is below `cam[last]`, in light
    /// order, as path points (tests only).
    fn points(cam: &[CameraVertex], last: usize) -> Vec<PathPoint> {
        (0..=last).rev().map(|k| cam[k].point()).collect()
    }

    /// Weight of an emitter reached by BSDF sampling at `cam[j]` (j ≥ 1), on area emitter `e`.
    fn emitter_hit_weight(&self, scene: &Scene, cam: &[CameraVertex], e: usize, eye: Eye) -> f32 {
        let j = cam.len() - 1;
        let z0 = &cam[j];
        let emitter = &scene.emitters.emitters[e];
        let lp = self.emitters.pmf(e);
        let mut pdfs = Scratch::take(&PDFS);
        pdfs.extend((0..=j).rev().map(|k| cam[k].pdfs()));
        pdfs[0] = VertexPdfs {
            from_light: lp * origin_pdf(emitter),
            from_camera: z0.from_camera,
            delta: false,
        };
        let z1 = &cam[j - 1];
        let dir = (z1.sp.p - z0.sp.p).normalize_or_zero();
        if self.connects() {
            pdfs[1].from_light = solid_angle_to_area(
                emission_pdf_direction(emitter, z0.sp.ng, dir),
                z0.sp.p,
                z1.sp.p,
                z1.sp.ng,
            );
        }
        let nee = super::emitter_end::nee_pdf(scene, emitter, z1.sp.p, -dir, z0.sp.p, z0.sp.ng);
        let (connections, merging) = self.connection_strategies();
        let strategies = Strategies {
            nee_origin: scene.emitters.pmf(e) * nee,
            emitter_hittable: true,
            connections: if lp > 0.0 { connections } else { 0.0 },
            light_tracing: if lp > 0.0 { eye.light_tracing } else { 0.0 },
            merging,
        };
        let w = weight(&pdfs, &strategies, 0);
        self.observe(|| Observed {
            s: 0,
            pdfs: pdfs.to_vec(),
            strategies,
            vertices: Self::points(cam, j),
            emitter: e,
            camera: eye.camera,
            pixel: eye.pixel,
            weight: w,
        });
        w
    }

    /// Radiance of the environments seen along `dir` after `cam[last]`, each weighted.
    fn escaped(
        &self,
        scene: &Scene,
        cam: &[CameraVertex],
        dir: Vec3,
        prev_pdf: f32,
        eye: Eye,
    ) -> Rgb {
        let emitters = &scene.emitters;
        let mut sum = Rgb::ZERO;
        for &i in &emitters.environments {
            let e = &emitters.emitters[i as usize];
            let l = e.eval_infinite(dir);
            if l == Rgb::ZERO {
                continue;
            }
            if cam.is_empty() {
                sum += l;
                continue;
            }
            let mut pdfs = Scratch::take(&PDFS);
            pdfs.push(VertexPdfs {
                from_light: 0.0,
                from_camera: prev_pdf,
                delta: false,
            });
            pdfs.extend(cam.iter().rev().map(CameraVertex::pdfs));
            let strategies = Strategies {
                nee_origin: emitters.pmf(i as usize)
                    * e.pdf_direct(&scene.shapes, Vec3::ZERO, dir, Vec3::ZERO, Vec3::ZERO),
                emitter_hittable: true,
                connections: 0.0,
                light_tracing: 0.0,
                merging: 0.0,
            };
            let w = weight(&pdfs, &strategies, 0);
            self.observe(|| {
                let mut vertices = vec![PathPoint::emitter_end(dir, Vec3::ZERO, true)];
                vertices.extend(Self::points(cam, cam.len() - 1));
                Observed {
                    s: 0,
                    pdfs: pdfs.to_vec(),
                    strategies,
                    vertices,
                    emitter: i as usize,
                    camera: eye.camera,
                    pixel: eye.pixel,
                    weight: w,
                }
            });
            sum += l * w;
        }
        sum
    }

    /// Next-event estimate at `cam[j]` (the last vertex), weighted (s = 1).
    fn next_event(
        &self,
        scene: &Scene,
        end: &PathEnd,
        rng: &mut Pcg32,
        counters: &mut RayCounters,
    ) -> Rgb {
        let PathEnd { cam, bsdf, eye } = *end;
        let emitters = &scene.emitters;
        let Some(sel) = &emitters.selection else {
            return Rgb::ZERO;
        };
        let (e, pmf, _) = sel.sample(rng.next_f32());
        let u = rng.next_2d();
        let u_prim = rng.next_f32();
        let j = cam.len() - 1;
        let x = &cam[j];
        let sp = &x.sp;
        let emitter = &emitters.emitters[e];
        let Some(ds) = emitter.sample_direct(&scene.shapes, sp.p, u, u_prim) else {
            return Rgb::ZERO;
        };
        let ctx = ShadingContext::from(sp);
        let wo = sp.shading.to_local(x.wo);
        let wi = sp.shading.to_local(ds.dir);
        let f = bsdf.eval(&ctx, wo, wi, TransportMode::Radiance);
        if f == Rgb::ZERO {
            return Rgb::ZERO;
        }
        let (shadow, dist) = shadow_ray(sp, &ds);
        counters.shadow += 1;
        if scene.accel.occluded(&shadow, dist) {
            return Rgb::ZERO;
        }
        // The densities of the full path z_0 (light point) … z_n = cam[0].
        let lp = self.emitters.pmf(e);
        let pdf_bsdf = bsdf.pdf_solid_angle(&ctx, wo, wi);
        let infinite = ds.target == DirectTarget::Infinite;
        let mut pdfs = Scratch::take(&PDFS);
        pdfs.push(VertexPdfs {
            from_light: lp * origin_pdf(emitter),
            from_camera: if infinite {
                pdf_bsdf
            } else {
                solid_angle_to_area(pdf_bsdf, sp.p, ds.p, ds.n)
            },
            delta: false,
        });
        pdfs.extend(cam.iter().rev().map(CameraVertex::pdfs));
        pdfs[1].delta = false;
        pdfs[1].from_light = if lp > 0.0 && self.connects() {
            solid_angle_to_area(
                emission_pdf_direction(emitter, ds.n, -ds.dir),
                ds.p,
                sp.p,
                sp.ng,
            )
        } else {
            0.0
        };
        if j >= 1 && self.connects() {
            let next = &cam[j - 1];
            pdfs[2].from_light = solid_angle_to_area(
                bsdf_pdf(bsdf, &sp.shading, &ctx, ds.dir, x.wo),
                sp.p,
                next.sp.p,
                next.sp.ng,
            );
        }
        let nee_origin = pmf
            * match ds.target {
                _ if ds.is_delta => 1.0,
                DirectTarget::Infinite => ds.pdf,
                _ => solid_angle_to_area(ds.pdf, sp.p, ds.p, ds.n),
            };
        let (connections, merging) = self.connection_strategies();
        let strategies = Strategies {
            nee_origin,
            emitter_hittable: !emitter.is_delta(),
            connections: if lp > 0.0 { connections } else { 0.0 },
            light_tracing: if lp > 0.0 { eye.light_tracing } else { 0.0 },
            merging,
        };
        let w = weight(&pdfs, &strategies, 1);
        self.observe(|| {
            let end = if infinite { ds.dir } else { ds.p };
            let mut vertices = vec![PathPoint::emitter_end(end, ds.n, infinite)];
            vertices.extend(Self::points(cam, j));
            Observed {
                s: 1,
                pdfs: pdfs.to_vec(),
                strategies,
                vertices,
                emitter: e,
                camera: eye.camera,
                pixel: eye.pixel,
                weight: w,
            }
        });
        x.beta * f * wi.z.abs() * ds.weight * (w / pmf)
    }

    /// Connects `cam[j]` (the last vertex) to the light vertex `v` of the cache (s ≥ 2) and merges
    /// it there if the pass merges, each weighted; `max_s` is the longest light subpath the depth
    /// limit allows here.
    fn connect(
        &self,
        scene: &Scene,
        end: &PathEnd,
        v_index: u32,
        max_s: usize,
        rng: &mut Pcg32,
        counters: &mut RayCounters,
    ) -> Rgb {
        let PathEnd { cam, bsdf, eye } = *end;
        let light = self.cache.subpath(v_index);
        let s = light.len();
        if s > max_s {
            return Rgb::ZERO;
        }
        let v: &LightVertex = &light[s - 1];
        let j = cam.len() - 1;
        let x = &cam[j];
        let sp = &x.sp;
        let wo = sp.shading.to_local(x.wo);
        let bsdf_v = scene.bsdf_of(v.shape);
        let vpl = Vpl {
            position: v.p,
            normal_geometric: v.ng,
            normal_shading: v.shading.n,
            tangent_shading: v.shading.s,
            normal_base: v.ns_base,
            uv: v.uv,
            w_in: v.w_in,
            power: v.beta,
            shape: v.shape,
            bounce: (s - 1) as u16,
            path: 0,
        };
        let merged = match &self.merging {
            Some(kernel) => {
                let e = kernel.estimate(sp, bsdf, wo, &vpl, bsdf_v, rng);
                counters.cone_samples += e.samples as u64;
                e.radiance
            }
            None => Rgb::ZERO,
        };
        let terms = if self.merge_only() {
            None
        } else {
            pair_terms(sp, bsdf, wo, &vpl, bsdf_v, VplEmission::Full)
        };
        if terms.is_none() && merged == Rgb::ZERO {
            return Rgb::ZERO;
        }
        let (shadow, dist) = spawn_segment(sp.p, sp.ng, v.p, v.ng);
        counters.shadow += 1;
        counters.connections += 1;
        if scene.accel.occluded(&shadow, dist) {
            return Rgb::ZERO;
        }
        if self.merge_only() {
            return x.beta * merged;
        }
        let to_v = (v.p - sp.p).normalize_or_zero();
        let ctx = ShadingContext::from(sp);
        let ctx_v = ShadingContext::perturbed(v.uv, &v.shading, v.ns_base);
        let mut pdfs = Scratch::take(&PDFS);
        pdfs.extend(light.iter().map(LightVertex::pdfs));
        pdfs.extend(cam.iter().rev().map(CameraVertex::pdfs));
        pdfs[s - 1].delta = false;
        pdfs[s].delta = false;
        pdfs[s - 1].from_camera = solid_angle_to_area(
            bsdf_pdf(bsdf, &sp.shading, &ctx, x.wo, to_v),
            sp.p,
            v.p,
            v.ng,
        );
        let before_v = &light[s - 2];
        pdfs[s - 2].from_camera = solid_angle_to_area(
            bsdf_pdf(bsdf_v, &v.shading, &ctx_v, -to_v, v.w_in),
            v.p,
            before_v.p,
            before_v.ng,
        );
        pdfs[s].from_light = solid_angle_to_area(
            bsdf_pdf(bsdf_v, &v.shading, &ctx_v, v.w_in, -to_v),
            v.p,
            sp.p,
            sp.ng,
        );
        if j >= 1 {
            let next = &cam[j - 1];
            pdfs[s + 1].from_light = solid_angle_to_area(
                bsdf_pdf(bsdf, &sp.shading, &ctx, to_v, x.wo),
                sp.p,
                next.sp.p,
                next.sp.ng,
            );
        }
        let emitter = light[0].shape as usize;
        let (connections, merging) = self.connection_strategies();
        let strategies = Strategies {
            nee_origin: light[0].nee_origin,
            emitter_hittable: !scene.emitters.emitters[emitter].is_delta(),
            connections,
            light_tracing: eye.light_tracing,
            merging,
        };
        let mut radiance = Rgb::ZERO;
        if let Some(terms) = terms {
            let w = weight(&pdfs, &strategies, s);
            self.observe(|| {
                let mut vertices = vec![PathPoint::emitter_end(light[0].p, light[0].ng, false)];
                vertices.extend(light[1..].iter().map(LightVertex::point));
                vertices.extend(Self::points(cam, j));
                Observed {
                    s,
                    pdfs: pdfs.to_vec(),
                    strategies,
                    vertices,
                    emitter,
                    camera: eye.camera,
                    pixel: eye.pixel,
                    weight: w,
                }
            });
            radiance += terms.power_bsdfs * (terms.g * w);
        }
        if merged != Rgb::ZERO {
            // The merge's path is the connection's (the disc's blur aside): its densities are
            // the same, π r² C_{s−1} apart.
            radiance += merged * merge_weight(&pdfs, &strategies, s);
        }
        x.beta * radiance
    }
}

impl Integrator for MisCamera<'_> {
    /// Without the pixel sample, light tracing's weight is unknown: only for estimators without it
    /// (the driver always calls [`Integrator::sample_radiance`]).
    fn radiance(
        &self,
        scene: &Scene,
        camera_ray: &Ray,
        t_max: f32,
        rng: &mut Pcg32,
        counters: &mut RayCounters,
    ) -> Rgb {
        debug_assert!(self.light_tracing.is_none());
        self.trace(scene, camera_ray, t_max, None, rng, counters)
    }

    fn sample_radiance(
        &self,
        scene: &Scene,
        camera_ray: &Ray,
        t_max: f32,
        sample: PixelSample,
        rng: &mut Pcg32,
        counters: &mut RayCounters,
    ) -> Rgb {
        self.trace(scene, camera_ray, t_max, Some(sample), rng, counters)
    }
}

impl MisCamera<'_> {
    /// The camera path of one sample and every strategy's weighted estimate along it.
    fn trace(
        &self,
        scene: &Scene,
        camera_ray: &Ray,
        t_max: f32,
        sample: Option<PixelSample>,
        rng: &mut Pcg32,
        counters: &mut RayCounters,
    ) -> Rgb {
        let max_depth = if self.max_depth < 0 {
            MIS_DEPTH_CAP.min(UNBOUNDED_DEPTH_CAP)
        } else {
            self.max_depth
        };
        if max_depth == 0 {
            return Rgb::ZERO;
        }
        let pool = self.cache.connectable.len();
        let connect = self.connections > 0 && pool > 0 && self.cache.n_paths > 0;
        let merge_only = self.merge_only();
        let mut gathered = false;
        let connection_scale =
            pool as f32 / (self.connections.max(1) as f32 * self.cache.n_paths.max(1) as f32);
        let mut eye = Eye {
            light_tracing: 0.0,
            camera: camera_ray.origin,
            pixel: sample.map(|s| (s.pixel, s.film_px)),
        };
        let mut cam = Scratch::take(&CAMERA_PATH);
        let mut radiance = Rgb::ZERO;
        let mut beta = Rgb::ONE;
        let mut ray = *camera_ray;
        let mut ray_t_max = t_max;
        // Solid-angle density of the last BSDF sample (1 after a delta lobe).
        let mut prev_pdf = 1.0f32;
        let mut prev_delta = false;
        let mut eta_scale = 1.0f32;
        loop {
            counters.closest += 1;
            let depth = cam.len() as i32;
            let Some(hit) = scene.accel.closest_hit(&ray, ray_t_max) else {
                if !(depth == 0 && self.hide_emitters) {
                    radiance += beta * self.escaped(scene, &cam, ray.dir, prev_pdf, eye);
                }
                break;
            };
            let sp = scene.surface_point(&hit);
            let from_camera = match cam.last() {
                None => 1.0,
                Some(_) if prev_delta => 1.0,
                Some(prev) => solid_angle_to_area(prev_pdf, prev.sp.p, sp.p, sp.ng),
            };
            cam.push(CameraVertex {
                sp,
                shape: hit.shape,
                wo: -ray.dir,
                beta,
                from_camera,
                from_light: 0.0,
                delta: false,
            });
            let j = cam.len() - 1;
            if j == 0
                && let (Some(film), Some(sample)) = (self.light_tracing, &sample)
            {
                eye.light_tracing = film.weight_term(sample, sp.p, sp.ng);
            }
            if let Some(e) = scene.shape_emitter[hit.shape as usize]
                && !(depth == 0 && self.hide_emitters)
                && let Some(Emitter::Area(area)) = scene.emitters.emitters.get(e as usize)
                && sp.ng.dot(-ray.dir) > 0.0
            {
                let l = area.radiance_at(sp.uv);
                if l != Rgb::ZERO {
                    let w = if j == 0 {
                        1.0
                    } else {
                        self.emitter_hit_weight(scene, &cam, e as usize, eye)
                    };
                    radiance += beta * l * w;
                }
            }
            // With merging only, the path ends at the emitter its first non-delta vertex's BSDF
            // sample may reach (that vertex's direct light, as `vsl` computes it).
            if depth + 1 >= max_depth || gathered {
                break;
            }
            let bsdf = scene.bsdf_of(hit.shape);
            if !bsdf.is_delta() {
                gathered = merge_only;
                let end = PathEnd {
                    cam: &cam,
                    bsdf,
                    eye,
                };
                radiance += self.next_event(scene, &end, rng, counters);
                if connect {
                    // Light subpaths of s vertices make paths of j + s + 1 segments.
                    let max_s = (max_depth - 1 - j as i32).max(0) as usize;
                    let mut sum = Rgb::ZERO;
                    for _ in 0..self.connections {
                        let k = ((rng.next_f32() * pool as f32) as usize).min(pool - 1);
                        let v = self.cache.connectable[k];
                        sum += self.connect(scene, &end, v, max_s, rng, counters);
                    }
                    radiance += sum * connection_scale;
                }
            }
            let ctx = ShadingContext::from(&sp);
            let wo = sp.shading.to_local(-ray.dir);
            let Some(bs) = bsdf.sample_rng(&ctx, wo, rng, TransportMode::Radiance) else {
                break;
            };
            if bs.weight == Rgb::ZERO {
                break;
            }
            if j >= 1 && self.connects() {
                let prev_p = cam[j - 1].sp;
                cam[j - 1].from_light = if bs.is_delta {
                    1.0
                } else {
                    solid_angle_to_area(
                        bsdf.pdf_solid_angle(&ctx, bs.wi, wo),
                        sp.p,
                        prev_p.p,
                        prev_p.ng,
                    )
                };
            }
            cam[j].delta = bs.is_delta;
            beta *= bs.weight;
            eta_scale *= bs.eta * bs.eta;
            prev_pdf = if bs.is_delta { 1.0 } else { bs.pdf };
            prev_delta = bs.is_delta;
            ray = spawn_ray(sp.p, sp.ng, sp.shading.to_world(bs.wi));
            ray_t_max = f32::INFINITY;
            if depth + 1 >= self.rr_depth {
                let q = (beta.max_element() * eta_scale).min(0.95);
                if !(rng.next_f32() < q) {
                    break;
                }
                beta /= q;
            }
        }
        radiance
    }
}
