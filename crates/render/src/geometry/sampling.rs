//! Sampling points on shapes, by area and by solid angle from a reference point.

use super::{DirectionSample, Hit, PositionSample, ShapeGeometry, SurfacePoint};
use crate::math::{Vec2, Vec3};

impl ShapeGeometry {
    /// The surface point of a hit on this shape.
    pub fn surface_point(&self, hit: &Hit) -> SurfacePoint {
        let _ = hit;
        todo!()
    }
    /// Axis-aligned bounds (min, max).
    pub fn bounds(&self) -> (Vec3, Vec3) {
        todo!()
    }
    /// Total surface area.
    pub fn area(&self) -> f32 {
        todo!()
    }
}

/// Precomputed sampling data for one shape (e.g. the triangle-area distribution of a mesh).
#[derive(Clone, Debug)]
pub struct ShapeSampler {}

impl ShapeSampler {
    pub fn new(geometry: &ShapeGeometry) -> Self {
        let _ = geometry;
        todo!()
    }
    /// Total area of the shape.
    pub fn area(&self) -> f32 {
        todo!()
    }
    /// A point uniformly distributed over the surface (pdf = 1/area). `u_prim` chooses the
    /// primitive; `u` the point within it.
    pub fn sample_position(
        &self,
        geometry: &ShapeGeometry,
        u: Vec2,
        u_prim: f32,
    ) -> PositionSample {
        let _ = (geometry, u, u_prim);
        todo!()
    }
    /// A point on the surface sampled as seen from `ref_p`, with solid-angle density at `ref_p`.
    /// Spheres use cone sampling of the visible cap when `ref_p` is outside.
    pub fn sample_direction(
        &self,
        geometry: &ShapeGeometry,
        ref_p: Vec3,
        u: Vec2,
        u_prim: f32,
    ) -> Option<DirectionSample> {
        let _ = (geometry, ref_p, u, u_prim);
        todo!()
    }
    /// Solid-angle density at `ref_p` with which `sample_direction` produces the surface point
    /// `p` with normal `n` (the first surface point along the ray from `ref_p`).
    pub fn pdf_direction(&self, geometry: &ShapeGeometry, ref_p: Vec3, p: Vec3, n: Vec3) -> f32 {
        let _ = (geometry, ref_p, p, n);
        todo!()
    }
}
