//! Ray queries over the whole scene: closest hit and occlusion of a segment.
//!
//! `Accel` is the only interface integrators use; implementations are built once per scene from
//! its shapes' geometry. [`build`] returns the default, [`bvh::Bvh`] (a binned-SAH BVH in pure
//! Rust, 8-wide with AVX2 where the CPU has it and 4-wide otherwise, see [`build`](mod@build),
//! [`bvh4`] and [`bvh8`]); [`brute::BruteForce`] tests every primitive
//! and is the reference in tests; [`obvhs_cwbvh::ObvhsCwBvh`] wraps the `obvhs` crate's CWBVH
//! for comparison in the benchmark; [`raydump::Recording`] records a render's queries for the
//! Embree comparison (`scripts/embree_rays.py`). All of them use the same watertight triangle test
//! ([`crate::geometry::triangle::intersect_triangle`]) and sphere test, so they agree on hits.

pub mod brute;
pub mod build;
pub mod bvh;
pub mod bvh4;
pub mod bvh8;
pub mod obvhs_cwbvh;
pub mod raydump;

use crate::geometry::{Hit, ShapeGeometry};
use crate::math::Ray;

/// Closest-hit and occlusion queries over a fixed set of shapes.
pub trait Accel: Send + Sync {
    /// The nearest intersection with parameter in (0, `t_max`), if any.
    fn closest_hit(&self, ray: &Ray, t_max: f32) -> Option<Hit>;
    /// Whether anything intersects the ray with parameter in (0, `t_max`).
    fn occluded(&self, ray: &Ray, t_max: f32) -> bool;
}

/// Builds the default acceleration structure for `shapes` (indices in `Hit::shape` refer to
/// this slice).
pub fn build(shapes: &[ShapeGeometry]) -> Box<dyn Accel> {
    Box::new(bvh::Bvh::new(shapes))
}

#[cfg(test)]
mod tests;
