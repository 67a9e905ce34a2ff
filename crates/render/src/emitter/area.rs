//! Mitsuba's `area` emitter: a diffuse light on a shape, emitting uniform radiance from the
//! front side (the side the geometric normal points to).
//!
//! Direct sampling uses the shape's solid-angle sampler ([`ShapeSampler`]: area sampling
//! converted by `d²/|cos θ|`, cone sampling for spheres seen from outside). Emission sampling
//! picks a point uniformly by area and a cosine-weighted direction (Malley's method), so the
//! weight `L·cos θ / (p_A · cos θ/π) = π·A·L` is the emitter's power for every sample.
//!
//! `radiance` may be a texture (Mitsuba 3's area emitter takes one), looked up by the surface uv
//! of the emitting point in [`AreaEmitter::radiance_at`]; positions are still sampled uniformly
//! by area, so the weights above carry L_e(uv) and stay unbiased. The power Φ = π ∫ L_e dA of a
//! textured emitter is estimated once from a fixed set of stratified positions; it only steers
//! which emitter is chosen, never a sample's weight.

use super::{DirectSample, DirectTarget, EmissionSample};
use crate::geometry::ShapeGeometry;
use crate::geometry::sampling::ShapeSampler;
use crate::math::{Frame, Rgb, Vec2, Vec3};
use crate::sampling::warp::square_to_cosine_hemisphere;
use crate::texture::Texture;
use std::f32::consts::PI;

/// A diffuse area light on one shape.
#[derive(Clone, Debug)]
pub struct AreaEmitter {
    /// Index of the shape in the scene.
    pub shape: u32,
    /// Emitted radiance (front side only), looked up by surface uv.
    pub radiance: Texture,
    /// Precomputed sampling data of the shape.
    pub sampler: ShapeSampler,
    /// Total emitted power (exact for constant radiance, estimated for a texture).
    power: Rgb,
}

/// Positions used to estimate the power of a textured emitter (a 64 × 64 stratified grid).
const POWER_ESTIMATE_GRID: u32 = 64;

impl AreaEmitter {
    /// The area light of radiance `radiance` on shape number `shape` with geometry `geometry`.
    pub fn new(shape: u32, geometry: &ShapeGeometry, radiance: impl Into<Texture>) -> Self {
        let radiance = radiance.into();
        let sampler = ShapeSampler::new(geometry);
        let mean_radiance = match radiance.as_constant() {
            Some(c) => c,
            None => {
                // Mean of L_e over uniformly distributed points of the surface: cell centres of
                // a grid in the sampler's square, the primitive chosen by a golden-ratio sequence.
                let n = POWER_ESTIMATE_GRID;
                let mut sum = Rgb::ZERO;
                for k in 0..n * n {
                    let u = Vec2::new(
                        ((k % n) as f32 + 0.5) / n as f32,
                        ((k / n) as f32 + 0.5) / n as f32,
                    );
                    let u_prim = (k as f64 * 0.618_033_988_749_894_9).fract() as f32;
                    let ps = sampler.sample_position(geometry, u, u_prim);
                    let l = radiance.eval(ps.uv);
                    if l.is_finite() {
                        sum += l;
                    }
                }
                sum / (n * n) as f32
            }
        };
        Self {
            shape,
            power: PI * sampler.area() * mean_radiance,
            radiance,
            sampler,
        }
    }

    /// Radiance emitted at texture coordinates `uv`.
    #[inline]
    pub fn radiance_at(&self, uv: Vec2) -> Rgb {
        self.radiance.eval(uv)
    }

    /// Direct-light sample from `ref_p` (see [`super::Emitter::sample_direct`]); `None` when the
    /// sampled point faces away from `ref_p`.
    #[inline]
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

    /// Total emitted power Φ = π ∫ L_e dA (one-sided Lambertian emitter).
    pub fn power(&self) -> Rgb {
        self.power
    }
}
