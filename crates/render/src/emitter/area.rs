//! Mitsuba's `area` emitter: a diffuse light on a shape, emitting uniform radiance from the
//! front side (the side the geometric normal points to).
//!
//! Direct sampling uses the shape's solid-angle sampler ([`ShapeSampler`]: area sampling
//! converted by `d²/|cos θ|`, cone sampling for spheres seen from outside). Emission sampling
//! picks a point uniformly by area and a cosine-weighted direction (Malley's method), so the
//! weight `L·cos θ / (p_A · cos θ/π) = π·A·L` is the emitter's power for every sample.
//!
//! Textured radiance is not supported yet: `radiance` is one RGB value. When a texture module
//! exists, [`AreaEmitter::radiance_at`] is the single place that must look it up by `uv`.

use super::{DirectSample, DirectTarget, EmissionSample};
use crate::geometry::ShapeGeometry;
use crate::geometry::sampling::ShapeSampler;
use crate::math::{Frame, Rgb, Vec2, Vec3};
use crate::sampling::warp::square_to_cosine_hemisphere;
use std::f32::consts::PI;

/// A diffuse area light on one shape.
#[derive(Clone, Debug)]
pub struct AreaEmitter {
    /// Index of the shape in the scene.
    pub shape: u32,
    /// Emitted radiance (front side only).
    pub radiance: Rgb,
    /// Precomputed sampling data of the shape.
    pub sampler: ShapeSampler,
}

impl AreaEmitter {
    /// The area light of radiance `radiance` on shape number `shape` with geometry `geometry`.
    pub fn new(shape: u32, geometry: &ShapeGeometry, radiance: Rgb) -> Self {
        Self {
            shape,
            radiance,
            sampler: ShapeSampler::new(geometry),
        }
    }

    /// Radiance emitted at texture coordinates `uv` (the hook for textured radiance; uniform
    /// for now).
    #[inline]
    pub fn radiance_at(&self, _uv: Vec2) -> Rgb {
        self.radiance
    }

    /// Direct-light sample from `ref_p` (see [`super::Emitter::sample_direct`]); `None` when the
    /// sampled point faces away from `ref_p`.
    pub fn sample_direct(
        &self,
        geometry: &ShapeGeometry,
        ref_p: Vec3,
        u: Vec2,
        u_prim: f32,
    ) -> Option<DirectSample> {
        let ds = self.sampler.sample_direction(geometry, ref_p, u, u_prim)?;
        if !(ds.n.dot(-ds.dir) > 0.0 && ds.pdf_solid_angle > 0.0) {
            return None;
        }
        Some(DirectSample {
            dir: ds.dir,
            dist: ds.dist,
            p: ds.p,
            n: ds.n,
            weight: self.radiance_at(ds.uv) / ds.pdf_solid_angle,
            pdf: ds.pdf_solid_angle,
            is_delta: false,
            target: DirectTarget::Surface,
        })
    }

    /// Samples an emitted ray: a point uniform over the area and a cosine-weighted direction
    /// about its normal; the weight is `π·A·L_e`.
    pub fn sample_emission(
        &self,
        geometry: &ShapeGeometry,
        u_pos: Vec2,
        u_prim: f32,
        u_dir: Vec2,
    ) -> Option<EmissionSample> {
        let ps = self.sampler.sample_position(geometry, u_pos, u_prim);
        if !(ps.pdf_area > 0.0) || !ps.n.is_finite() {
            return None;
        }
        let local = square_to_cosine_hemisphere(u_dir);
        if !(local.z > 0.0) {
            return None;
        }
        let dir = Frame::from_normal(ps.n).to_world(local);
        Some(EmissionSample {
            origin: ps.p,
            surface_normal: Some(ps.n),
            dir,
            weight: self.radiance_at(ps.uv) * (PI / ps.pdf_area),
            pdf_pos: ps.pdf_area,
            pdf_dir: local.z / PI,
        })
    }

    /// Total emitted power Φ = π · A · L (one-sided Lambertian emitter).
    pub fn power(&self) -> Rgb {
        PI * self.sampler.area() * self.radiance
    }
}
