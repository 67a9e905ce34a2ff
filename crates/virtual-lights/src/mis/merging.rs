//! Merging as a strategy of `mis` (docs/algorithms.md §7.2): at a connection pair (camera vertex
//! x = z_s, light vertex y = z_{s−1}) the light vertex is also gathered as a virtual spherical
//! light of radius r (Hašan et al. 2009; the cone integral of [`crate::vsl::estimate`]). This is
//! vertex merging (Georgiev et al. 2012, §4) with the VSL's kernel: the camera ray from x counts
//! as reaching y when it meets the disc of radius r about y, so the estimate is biased by the blur
//! of about r and the radii shrink over passes with the progressive-photon-mapping schedule
//! (Knaus & Zwicker 2011; [`crate::vsl::radius::progressive_radius_scale`]), which makes the
//! mean of the passes consistent. One radius for every light vertex of a pass: the weights need
//! the merge's density of paths that other strategies produced, which a radius from the pass's
//! own lights (k nearest neighbours) would not give.

use crate::vpl::Vpl;
use crate::vsl::ends::{LightEnd, ReceiverEnd};
use crate::vsl::radius::{MAX_RADIUS_FRACTION, MIN_RADIUS_FRACTION, progressive_radius_scale};
use crate::vsl::{self, ConeGeometry, VslEstimate};
use render::bsdf::Bsdf;
use render::geometry::SurfacePoint;
use render::math::Vec3;
use render::sampling::Pcg32;
use std::f32::consts::PI;

/// How a mix merges.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Merge {
    /// No merging.
    Off,
    /// Merges beside every other strategy, weighted against them.
    On,
    /// The `vsl` estimator inside `mis`: the camera path stops at its first non-delta vertex,
    /// whose direct light is the path tracer's and whose indirect light comes from merges alone
    /// (weight 1); no connections, no light tracing.
    Only,
}

/// Default merge radius, as a fraction of the scene's bounding radius (`vsl`'s `radius = global`
/// default).
pub const DEFAULT_RADIUS_FRACTION: f32 = 0.05;

/// The merge kernel of one pass.
#[derive(Clone, Copy, Debug)]
pub struct MergeKernel {
    /// r: the VSLs' radius in this pass.
    pub radius: f32,
    /// Most cone samples per strategy (`vsl`'s default).
    pub max_samples: u32,
    /// [`Merge::Only`].
    pub only: bool,
}

/// Most cone samples per strategy of a merge (as `vsl`'s default `vsl_samples`).
pub const MERGE_CONE_SAMPLES: u32 = 64;

impl MergeKernel {
    /// The kernel of pass `t` (1-based): `fraction` of the scene radius, clamped as `vsl`
    /// clamps its radii, then shrunk by the schedule.
    pub fn for_pass(fraction: f32, scene_radius: f32, t: u32, only: bool) -> Self {
        let r = (fraction * scene_radius).clamp(
            MIN_RADIUS_FRACTION * scene_radius,
            MAX_RADIUS_FRACTION * scene_radius,
        );
        Self {
            radius: r * progressive_radius_scale(t),
            max_samples: MERGE_CONE_SAMPLES,
            only,
        }
    }

    /// π r²: the disc's area, the factor of a merge's density over its connection's.
    pub fn area(&self) -> f32 {
        PI * self.radius * self.radius
    }

    /// The cone integral of light vertex `v` as a VSL at receiver `x` (BSDF `bsdf_x`, `wo` in
    /// its shading frame), before visibility.
    pub fn estimate(
        &self,
        x: &SurfacePoint,
        bsdf_x: &Bsdf,
        wo: Vec3,
        v: &Vpl,
        bsdf_v: &Bsdf,
        rng: &mut Pcg32,
    ) -> VslEstimate {
        let none = VslEstimate {
            radiance: render::math::Rgb::ZERO,
            samples: 0,
        };
        let to_light = v.position - x.p;
        let dist = to_light.length();
        let Some(light) = LightEnd::new(v, bsdf_v) else {
            return none;
        };
        if !(dist > 0.0) {
            return none;
        }
        let receiver = ReceiverEnd::new(x, bsdf_x, wo);
        let geometry = ConeGeometry {
            axis: to_light / dist,
            dist,
            radius: self.radius,
        };
        vsl::estimate(
            &receiver,
            &light,
            v.power,
            geometry,
            self.max_samples,
            vsl::Strategies::ALL,
            rng,
        )
    }
}
