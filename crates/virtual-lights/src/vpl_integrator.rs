//! The `vpl` integrator: instant radiosity with a fixed VPL set (one pass); with
//! [`LightShape::Spheres`], the same camera paths gather the VPLs as virtual spherical lights
//! (the `vsl` integrator, [`crate::vsl`]).
//!
//! Camera paths follow delta surfaces to the first non-delta hit x. There, direct light is
//! computed as in the path tracer (next-event estimation and BSDF sampling with MIS, never
//! clamped — docs/algorithms.md §4.2), and indirect light is the sum over all VPLs,
//! with one shadow ray each (§4.3), optionally clamped (§4.5) and with diffuse-only emission
//! (§4.4). Path lengths respect `max_depth` as the path tracer counts them: a VPL at bounce k
//! seen from x completes a path of (segments to x) + 1 + k segments. With `gather_fraction`
//! below 1, only an evenly spread subset of each pixel's camera samples gathers, weighted by the
//! inverse fraction (stratified splitting of the pixel estimate: direct light keeps every sample).
//!
//! Bias compensation (Kollig & Keller 2004, "Illumination in the Presence of Weak
//! Singularities"; docs/algorithms.md §4.6): a geometry clamp G' = min(G, b) removes the fraction
//! max(0, 1 − b/G) of each pair's transport. It is recovered by sampling the receiver's BSDF,
//! tracing a gather ray no longer than 1/√b (no pair farther away is clamped, since G ≤ 1/d²),
//! and, at the surface y it reaches, adding (1 − b/G) times the radiance *reflected* at y towards
//! x — direct light, the clamped VPL sum and, recursively, y's own compensation. Emission at y is
//! left out: it is direct light at x, computed separately and never clamped, so counting it here
//! would count it twice.

pub use crate::gather::VplEmission;
use crate::gather::pair_terms;
use crate::vpl::VplSet;
use crate::vsl::ends::{LightEnd, ReceiverEnd};
use crate::vsl::{self, ConeEnd, ConeGeometry, Strategies};
use render::bsdf::{ShadingContext, TransportMode};
use render::integrator::direct::{emitted, escaped, next_event};
use render::integrator::path::UNBOUNDED_DEPTH_CAP;
use render::integrator::{Integrator, PixelSample, RayCounters};
use render::math::{Ray, Rgb, luminance, spawn_ray, spawn_segment};
use render::sampling::Pcg32;
use render::scene::Scene;

/// How VPL contributions are bounded (all but `None` are biased: they remove energy).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ClampMode {
    None,
    /// Kollig–Keller: G' = min(G, b), b in 1/m².
    Geometry(f32),
    /// C' = C · min(1, b / lum(C)), b in radiance units.
    Contribution(f32),
}

impl ClampMode {
    /// Applies the clamp to an unshadowed contribution; returns the clamped value.
    #[inline]
    pub fn apply(&self, power_bsdfs: Rgb, g: f32) -> Rgb {
        match *self {
            ClampMode::None => power_bsdfs * g,
            ClampMode::Geometry(b) => power_bsdfs * g.min(b),
            ClampMode::Contribution(b) => {
                let c = power_bsdfs * g;
                let l = luminance(c);
                if l > b { c * (b / l) } else { c }
            }
        }
    }
}

/// Longest chain of delta bounces followed from the camera before giving up.
const MAX_DELTA_CHAIN: i32 = 64;

/// The VPLs as virtual spherical lights ([`crate::vsl`]): one radius per VPL and the cap on
/// samples per strategy. Emission is then always the full BSDF and nothing is clamped.
#[derive(Clone, Copy, Debug)]
pub struct SphereLights<'a> {
    pub radius: &'a [f32],
    pub max_samples: u32,
}

/// Virtual point lights with the classic instant-radiosity baselines.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointLights {
    pub emission: VplEmission,
    pub clamp: ClampMode,
    /// Kollig–Keller compensation of a geometry clamp (the config refuses it with other clamps).
    pub compensate: bool,
}

/// How each virtual light is gathered: as a point or as a sphere.
#[derive(Clone, Copy, Debug)]
pub enum LightShape<'a> {
    Points(PointLights),
    Spheres(SphereLights<'a>),
}

/// Instant radiosity over one VPL set (point lights, or spheres).
pub struct VplIntegrator<'a> {
    pub vpls: &'a VplSet,
    pub lights: LightShape<'a>,
    /// Mitsuba's meaning (segments from the camera; −1 unbounded).
    pub max_depth: i32,
    pub hide_emitters: bool,
    /// Factor on each light's contribution, applied after clamping: the scale of a cluster's
    /// representative in matrix row-column sampling ([`crate::mrcs`]); `None` is 1 for all.
    pub light_scale: Option<&'a [f32]>,
    /// Fraction in (0, 1] of each pixel's camera samples that evaluate the virtual-light terms
    /// (the gather and the compensation): G = round(fraction · spp) of them (at least one),
    /// evenly spread over the pixel's sample indices and weighted spp / G, so the pixel's
    /// estimate stays unbiased while direct light and anti-aliasing are averaged over all spp
    /// samples. 1: every sample gathers.
    pub gather_fraction: f32,
}

/// The first non-delta vertex of a camera path: where the many-light sum is gathered.
struct GatherVertex<'s> {
    sp: render::geometry::SurfacePoint,
    bsdf: &'s render::bsdf::Bsdf,
    /// Outgoing direction in the shading frame.
    wo: render::math::Vec3,
    /// Product of the delta BSDF weights before it.
    throughput: Rgb,
    /// Segments from the camera to it.
    segments: i32,
}

/// Deepest recursion of compensation gather rays (each level is a hop shorter than 1/√b whose
/// weight (1 − b/G) and albedo shrink the contribution geometrically).
const MAX_COMPENSATION_LEVEL: u32 = 16;

/// How the virtual-light terms at one gather vertex are drawn and weighted.
#[derive(Clone, Copy, Debug)]
struct GatherTerms {
    /// Seed of the lights' own generators ([`VplIntegrator::pair_seed`]).
    pair_seed: u64,
    /// Weight of the virtual-light terms (0: direct light only).
    weight: f32,
    /// Depth of compensation recursion.
    level: u32,
}

impl VplIntegrator<'_> {
    /// `max_depth` with −1 (unbounded) replaced by the path tracer's hard cap.
    fn depth_cap(&self) -> i32 {
        if self.max_depth < 0 {
            UNBOUNDED_DEPTH_CAP
        } else {
            self.max_depth
        }
    }

    /// Radiance reflected at the non-delta vertex `x` towards `x.wo`, without its emission:
    /// direct light, and `terms.weight` times the VPL sum and the compensation.
    fn reflected(
        &self,
        scene: &Scene,
        x: &GatherVertex,
        terms: GatherTerms,
        rng: &mut Pcg32,
        counters: &mut RayCounters,
    ) -> Rgb {
        if x.segments >= self.depth_cap() {
            return Rgb::ZERO;
        }
        let (sp, bsdf, wo) = (&x.sp, x.bsdf, x.wo);
        let ctx = ShadingContext::from(sp);
        // Direct light: next-event estimation plus BSDF sampling towards emitters (MIS).
        let mut radiance = next_event(scene, sp, bsdf, wo, rng, counters);
        if let Some(bs) = bsdf.sample_rng(&ctx, wo, rng, TransportMode::Radiance)
            && bs.weight != Rgb::ZERO
        {
            let r = spawn_ray(sp.p, sp.ng, sp.shading.to_world(bs.wi));
            counters.closest += 1;
            let prev = if bs.is_delta {
                None
            } else {
                Some((sp.p, bs.pdf))
            };
            if let Some(h2) = scene.accel.closest_hit(&r, f32::INFINITY) {
                let sp2 = scene.surface_point(&h2);
                radiance += bs.weight * emitted(scene, h2.shape, &sp2, -r.dir, prev);
            } else {
                radiance += bs.weight * escaped(scene, r.dir, prev.map(|p| p.1));
            }
        }
        if terms.weight == 0.0 {
            return radiance;
        }
        radiance + terms.weight * self.indirect(scene, x, terms, rng, counters)
    }

    /// The virtual-light part of [`Self::reflected`]: the VPL (or VSL) sum and, with a geometry
    /// clamp and `compensate`, the energy the clamp removed.
    fn indirect(
        &self,
        scene: &Scene,
        x: &GatherVertex,
        terms: GatherTerms,
        rng: &mut Pcg32,
        counters: &mut RayCounters,
    ) -> Rgb {
        let radiance = self.gather(scene, x, terms.pair_seed, counters);
        match self.lights {
            LightShape::Points(PointLights {
                clamp: ClampMode::Geometry(b),
                compensate: true,
                ..
            }) if x.segments + 2 <= self.depth_cap() && terms.level < MAX_COMPENSATION_LEVEL => {
                radiance + self.compensation(scene, x, b, terms, rng, counters)
            }
            _ => radiance,
        }
    }

    /// The energy a geometry clamp of bound `b` removed at `x`: one BSDF-sampled gather ray no
    /// longer than 1/√b, and (1 − b/G) times the radiance reflected at the surface it reaches.
    fn compensation(
        &self,
        scene: &Scene,
        x: &GatherVertex,
        b: f32,
        terms: GatherTerms,
        rng: &mut Pcg32,
        counters: &mut RayCounters,
    ) -> Rgb {
        let sp = &x.sp;
        let Some(bs) = x
            .bsdf
            .sample_rng(
                &ShadingContext::from(sp),
                x.wo,
                rng,
                TransportMode::Radiance,
            )
            .filter(|bs| !bs.is_delta && bs.weight != Rgb::ZERO)
        else {
            return Rgb::ZERO;
        };
        let dir = sp.shading.to_world(bs.wi);
        let r = spawn_ray(sp.p, sp.ng, dir);
        counters.closest += 1;
        let Some(hit) = scene.accel.closest_hit(&r, 1.0 / b.sqrt()) else {
            return Rgb::ZERO;
        };
        let y = scene.surface_point(&hit);
        let g = bs.wi.z.abs() * y.ng.dot(dir).abs() / (hit.t * hit.t);
        let removed = 1.0 - b / g;
        let bsdf_y = scene.bsdf_of(hit.shape);
        if !(removed > 0.0) || bsdf_y.is_delta() {
            return Rgb::ZERO;
        }
        let y_vertex = GatherVertex {
            wo: y.shading.to_local(-dir),
            sp: y,
            bsdf: bsdf_y,
            throughput: Rgb::ONE,
            segments: x.segments + 1,
        };
        let y_terms = GatherTerms {
            pair_seed: self.pair_seed(rng),
            weight: 1.0,
            level: terms.level + 1,
        };
        bs.weight * removed * self.reflected(scene, &y_vertex, y_terms, rng, counters)
    }

    /// Seed of the random numbers of the light contributions at one gather vertex, drawn from
    /// the path's generator (also for point lights, which use none, so that point and sphere
    /// renders draw the same numbers for everything else). Each sphere then draws from its own
    /// generator (seed, light key), so that its contribution does not depend on which other
    /// lights are gathered with it: the columns of matrix row-column sampling are those of the
    /// brute-force sum.
    fn pair_seed(&self, rng: &mut Pcg32) -> u64 {
        ((rng.next_u32() as u64) << 32) | rng.next_u32() as u64
    }

    /// Sum of VPL (or VSL) contributions at the non-delta vertex `x`, each with one shadow ray
    /// to the light's position.
    fn gather(
        &self,
        scene: &Scene,
        x: &GatherVertex,
        pair_seed: u64,
        counters: &mut RayCounters,
    ) -> Rgb {
        let receiver = self.receiver(x);
        let mut sum = Rgb::ZERO;
        for i in 0..self.vpls.len() {
            sum += self.light_contribution(scene, x, receiver.as_ref(), i, pair_seed, counters);
        }
        sum
    }

    /// The receiver end of the cone integrals at `x` (spheres only; set up once per vertex).
    fn receiver<'s>(&self, x: &GatherVertex<'s>) -> Option<ReceiverEnd<'s>> {
        match self.lights {
            LightShape::Spheres(_) => Some(ReceiverEnd::new(&x.sp, x.bsdf, x.wo)),
            LightShape::Points(_) => None,
        }
    }

    /// Contribution of light `i` at the non-delta vertex `x`, visibility and `light_scale`
    /// included (before `x.throughput`): one entry of the many-light matrix.
    #[inline]
    fn light_contribution(
        &self,
        scene: &Scene,
        x: &GatherVertex,
        receiver: Option<&ReceiverEnd>,
        i: usize,
        pair_seed: u64,
        counters: &mut RayCounters,
    ) -> Rgb {
        let bounce = self.vpls.bounce[i] as i32;
        if x.segments + 1 + bounce > self.depth_cap() {
            return Rgb::ZERO;
        }
        let v = self.vpls.get(i);
        let c = self.unshadowed_contribution(x, scene, receiver, i, &v, pair_seed);
        if c == Rgb::ZERO {
            return Rgb::ZERO;
        }
        let (shadow, dist) = spawn_segment(x.sp.p, x.sp.ng, v.position, v.normal_geometric);
        counters.shadow += 1;
        if scene.accel.occluded(&shadow, dist) {
            return Rgb::ZERO;
        }
        match self.light_scale {
            Some(scale) => c * scale[i],
            None => c,
        }
    }

    /// [`Self::light_contribution`] of light `i` (`v`, within the depth cap) before visibility
    /// and `light_scale`: both ends' BSDFs, the geometry (the cone integral for spheres) and
    /// the clamp.
    #[inline]
    fn unshadowed_contribution(
        &self,
        x: &GatherVertex,
        scene: &Scene,
        receiver: Option<&ReceiverEnd>,
        i: usize,
        v: &crate::vpl::Vpl,
        pair_seed: u64,
    ) -> Rgb {
        let sp = &x.sp;
        let bsdf_y = scene.bsdf_of(v.shape);
        match (self.lights, receiver) {
            (LightShape::Spheres(spheres), Some(receiver)) => {
                let radius = spheres.radius.get(i).copied().unwrap_or(0.0);
                // A VPL is the `bounce`-th vertex of light path `path`: a key unique in its set.
                let key = ((v.path as u64) << 16) | v.bounce as u64;
                let mut rng = Pcg32::new(pair_seed, key);
                sphere_contribution(
                    sp,
                    receiver,
                    v,
                    bsdf_y,
                    radius,
                    spheres.max_samples,
                    &mut rng,
                )
            }
            (LightShape::Points(points), _) => {
                pair_terms(sp, x.bsdf, x.wo, v, bsdf_y, points.emission)
                    .map_or(Rgb::ZERO, |t| points.clamp.apply(t.power_bsdfs, t.g))
            }
            (LightShape::Spheres(_), None) => Rgb::ZERO,
        }
    }

    /// Follows the camera ray through delta surfaces: the emission seen on the way, and the
    /// first non-delta vertex if the path gets there within `max_depth`.
    fn first_gather_vertex<'s>(
        &self,
        scene: &'s Scene,
        camera_ray: &Ray,
        t_max: f32,
        rng: &mut Pcg32,
        counters: &mut RayCounters,
    ) -> (Rgb, Option<GatherVertex<'s>>) {
        let max_depth = self.depth_cap();
        let mut radiance = Rgb::ZERO;
        let mut throughput = Rgb::ONE;
        let mut ray = *camera_ray;
        let mut ray_t_max = t_max;
        let mut depth = 0i32;
        loop {
            counters.closest += 1;
            let Some(hit) = scene.accel.closest_hit(&ray, ray_t_max) else {
                if !(depth == 0 && self.hide_emitters) {
                    radiance += throughput * escaped(scene, ray.dir, None);
                }
                return (radiance, None);
            };
            let sp = scene.surface_point(&hit);
            let wo_world = -ray.dir;
            if !(depth == 0 && self.hide_emitters) {
                radiance += throughput * emitted(scene, hit.shape, &sp, wo_world, None);
            }
            if depth + 1 >= max_depth {
                return (radiance, None);
            }
            let bsdf = scene.bsdf_of(hit.shape);
            let wo = sp.shading.to_local(wo_world);
            if !bsdf.is_delta() {
                let vertex = GatherVertex {
                    sp,
                    bsdf,
                    wo,
                    throughput,
                    segments: depth + 1,
                };
                return (radiance, Some(vertex));
            }
            if depth >= MAX_DELTA_CHAIN {
                return (radiance, None);
            }
            let Some(bs) =
                bsdf.sample_rng(&ShadingContext::from(&sp), wo, rng, TransportMode::Radiance)
            else {
                return (radiance, None);
            };
            throughput *= bs.weight;
            ray = spawn_ray(sp.p, sp.ng, sp.shading.to_world(bs.wi));
            ray_t_max = f32::INFINITY;
            depth += 1;
        }
    }

    /// The first gather vertex along `camera_ray` when virtual lights may still add a segment
    /// there, with its receiver end and the pair seed of the cone integrals: what every
    /// per-light gather at one camera sample starts from.
    fn gathering_vertex<'s>(
        &self,
        scene: &'s Scene,
        camera_ray: &Ray,
        t_max: f32,
        rng: &mut Pcg32,
        counters: &mut RayCounters,
    ) -> Option<(GatherVertex<'s>, Option<ReceiverEnd<'s>>, u64)> {
        let (_, Some(x)) = self.first_gather_vertex(scene, camera_ray, t_max, rng, counters) else {
            return None;
        };
        if x.segments >= self.depth_cap() {
            return None;
        }
        let pair_seed = self.pair_seed(rng);
        let receiver = self.receiver(&x);
        Some((x, receiver, pair_seed))
    }

    /// One row of the many-light matrix at one camera sample: adds the contribution of each
    /// light `i` to the radiance along `camera_ray` to `row[i]` (`row.len()` = number of
    /// lights). Emission and direct light, which are not virtual-light terms, are left out.
    pub fn add_light_contributions(
        &self,
        scene: &Scene,
        camera_ray: &Ray,
        t_max: f32,
        rng: &mut Pcg32,
        counters: &mut RayCounters,
        row: &mut [Rgb],
    ) {
        let Some((x, receiver, pair_seed)) =
            self.gathering_vertex(scene, camera_ray, t_max, rng, counters)
        else {
            return;
        };
        for (i, entry) in row.iter_mut().enumerate().take(self.vpls.len()) {
            let c = self.light_contribution(scene, &x, receiver.as_ref(), i, pair_seed, counters);
            *entry += x.throughput * c;
        }
    }

    /// [`Self::add_light_contributions`] without `light_scale`, as luminance, twice: adds to
    /// `unshadowed[i]` how much light `i` would add along `camera_ray` if nothing stood between
    /// (the receiver's and the light's actual BSDFs and the cone integral, no shadow ray) and to
    /// `shadowed[i]` what it adds (the matrix entry's luminance). Probes of MRCS slices
    /// ([`crate::mrcs::slice`]).
    pub fn add_probe_luminance(
        &self,
        scene: &Scene,
        camera_ray: &Ray,
        t_max: f32,
        rng: &mut Pcg32,
        counters: &mut RayCounters,
        (unshadowed, shadowed): (&mut [f32], &mut [f32]),
    ) {
        let Some((x, receiver, pair_seed)) =
            self.gathering_vertex(scene, camera_ray, t_max, rng, counters)
        else {
            return;
        };
        let n = self.vpls.len().min(unshadowed.len()).min(shadowed.len());
        for i in 0..n {
            if x.segments + 1 + self.vpls.bounce[i] as i32 > self.depth_cap() {
                continue;
            }
            let v = self.vpls.get(i);
            let c = self.unshadowed_contribution(&x, scene, receiver.as_ref(), i, &v, pair_seed);
            let l = luminance(x.throughput * c);
            if !(l.is_finite() && l > 0.0) {
                continue;
            }
            unshadowed[i] += l;
            let (shadow, dist) = spawn_segment(x.sp.p, x.sp.ng, v.position, v.normal_geometric);
            counters.shadow += 1;
            if !scene.accel.occluded(&shadow, dist) {
                shadowed[i] += l;
            }
        }
    }
}

/// The cone integral of VSL `v` (radius `radius`) at `sp`, before visibility.
fn sphere_contribution(
    sp: &render::geometry::SurfacePoint,
    receiver: &ReceiverEnd,
    v: &crate::vpl::Vpl,
    bsdf_y: &render::bsdf::Bsdf,
    radius: f32,
    max_samples: u32,
    rng: &mut Pcg32,
) -> Rgb {
    let to_light = v.position - sp.p;
    let dist = to_light.length();
    if !(dist > 0.0) {
        return Rgb::ZERO;
    }
    let geometry = ConeGeometry {
        axis: to_light / dist,
        dist,
        radius,
    };
    // The pairs `vsl::estimate` culls at their centres, told before the light end's shading
    // frame and context are built (8.6% of a staircase2 `vsl` render went to building them).
    let axis = geometry.axis;
    if vsl::culled_at_centres(
        &geometry,
        receiver.behind(axis),
        LightEnd::behind_of(v, bsdf_y, -axis),
    ) {
        return Rgb::ZERO;
    }
    // Two Lambertian ends whose lobes cover the cone: `vsl::estimate`'s closed form, taken
    // before the light end is built (building it was a sixth of a cornell-box `vsl` render).
    if let Some(x) = receiver.cosine_lobe()
        && let Some(y) = LightEnd::cosine_lobe_of(v, bsdf_y)
        && let Some(radiance) = vsl::cosine_lobes_estimate(&x, &y, v.power, &geometry)
    {
        return radiance;
    }
    let Some(light) = LightEnd::new(v, bsdf_y) else {
        return Rgb::ZERO;
    };
    vsl::estimate(
        receiver,
        &light,
        v.power,
        geometry,
        max_samples,
        Strategies::ALL,
        rng,
    )
    .radiance
}

impl VplIntegrator<'_> {
    /// Weight of the virtual-light terms at camera sample `sample` of a pixel's `spp`: spp / G
    /// at the G = round(gather_fraction · spp) samples whose index starts one of G equal
    /// strata of 0..spp (⌊i·G/spp⌋ changes at i), else 0.
    fn gather_weight(&self, sample: u32, spp: u32) -> f32 {
        if self.gather_fraction >= 1.0 || spp <= 1 {
            return 1.0;
        }
        let g = ((self.gather_fraction * spp as f32).round() as u64).clamp(1, spp as u64);
        let (i, n) = (sample as u64, spp as u64);
        let starts_stratum = i == 0 || (i * g) / n != ((i - 1) * g) / n;
        if starts_stratum {
            n as f32 / g as f32
        } else {
            0.0
        }
    }

    /// One camera sample's estimate, with the virtual-light terms weighted by `gather_weight`.
    fn estimate(
        &self,
        scene: &Scene,
        camera_ray: &Ray,
        t_max: f32,
        gather_weight: f32,
        rng: &mut Pcg32,
        counters: &mut RayCounters,
    ) -> Rgb {
        let (mut radiance, vertex) =
            self.first_gather_vertex(scene, camera_ray, t_max, rng, counters);
        if let Some(x) = vertex {
            // Drawn first, as `add_light_contributions` does, so rows see the same numbers.
            let terms = GatherTerms {
                pair_seed: self.pair_seed(rng),
                weight: gather_weight,
                level: 0,
            };
            radiance += x.throughput * self.reflected(scene, &x, terms, rng, counters);
        }
        radiance
    }
}

impl Integrator for VplIntegrator<'_> {
    /// A sample on its own gathers (as every sample does with `gather_fraction` 1).
    fn radiance(
        &self,
        scene: &Scene,
        camera_ray: &Ray,
        t_max: f32,
        rng: &mut Pcg32,
        counters: &mut RayCounters,
    ) -> Rgb {
        self.estimate(scene, camera_ray, t_max, 1.0, rng, counters)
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
        let w = self.gather_weight(sample.index, sample.spp);
        self.estimate(scene, camera_ray, t_max, w, rng, counters)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Exactly G = round(f · spp) samples of a pixel gather, each weighted spp / G: the weights
    /// sum to spp (the pixel's mean stays unbiased), and the gathering samples are spread out.
    #[test]
    fn gather_weights_pick_g_samples_weighted_spp_over_g() {
        let vpls = VplSet::default();
        let integrator = |gather_fraction| VplIntegrator {
            vpls: &vpls,
            lights: LightShape::Points(PointLights {
                emission: VplEmission::Full,
                clamp: ClampMode::None,
                compensate: false,
            }),
            max_depth: -1,
            hide_emitters: false,
            light_scale: None,
            gather_fraction,
        };
        for (f, spp, g) in [
            (0.25, 128, 32),
            (0.3, 10, 3),
            (0.5, 7, 4),
            (0.01, 16, 1),
            (1.0, 9, 9),
        ] {
            let it = integrator(f);
            let w: Vec<f32> = (0..spp).map(|i| it.gather_weight(i, spp)).collect();
            let picked: Vec<u32> = (0..spp).filter(|&i| w[i as usize] > 0.0).collect();
            assert_eq!(picked.len(), g, "f {f}, spp {spp}: {picked:?}");
            let total: f32 = w.iter().sum();
            assert!(
                (total - spp as f32).abs() < 1e-4 * spp as f32,
                "f {f}, spp {spp}: weights sum to {total}"
            );
            assert_eq!(picked[0], 0, "sample 0 (the MRCS rows' sample) gathers");
            // Spread: consecutive picks are ⌊spp/G⌋ or ⌈spp/G⌉ apart.
            for p in picked.windows(2) {
                let gap = p[1] - p[0];
                assert!(
                    gap == spp / g as u32 || gap == spp.div_ceil(g as u32),
                    "gap {gap} in {picked:?}"
                );
            }
        }
    }
}
