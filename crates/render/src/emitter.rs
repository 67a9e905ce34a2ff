//! Emitters. For now: `area` lights attached to shapes, emitting uniform radiance from the front
//! side (the side the geometric normal points to), as Mitsuba's `area` emitter.

use crate::geometry::PositionSample;
use crate::geometry::ShapeGeometry;
use crate::geometry::sampling::ShapeSampler;
use crate::math::{Frame, Rgb, Vec2, Vec3, luminance};
use crate::sampling::Distribution1D;
use crate::sampling::warp::square_to_cosine_hemisphere;

/// A diffuse area light on one shape.
#[derive(Clone, Debug)]
pub struct AreaEmitter {
    /// Index of the shape in the scene.
    pub shape: u32,
    pub radiance: Rgb,
    pub sampler: ShapeSampler,
}

impl AreaEmitter {
    pub fn new(shape: u32, geometry: &ShapeGeometry, radiance: Rgb) -> Self {
        Self {
            shape,
            radiance,
            sampler: ShapeSampler::new(geometry),
        }
    }

    /// Samples an emitted ray for light tracing: a point uniform over the area and a
    /// cosine-weighted direction about its normal. Returns the point, the world direction and
    /// the ray's weight L_e·|cos θ| / (p_A · p_ω) = π·A·L_e (the emitter's power, since both
    /// densities are proportional to what they sample).
    pub fn sample_emission(
        &self,
        geometry: &ShapeGeometry,
        u_pos: Vec2,
        u_prim: f32,
        u_dir: Vec2,
    ) -> Option<(PositionSample, Vec3, Rgb)> {
        let ps = self.sampler.sample_position(geometry, u_pos, u_prim);
        if !(ps.pdf_area > 0.0) || !ps.n.is_finite() {
            return None;
        }
        let local = square_to_cosine_hemisphere(u_dir);
        if !(local.z > 0.0) {
            return None;
        }
        let dir = Frame::from_normal(ps.n).to_world(local);
        let weight = self.radiance * (std::f32::consts::PI / ps.pdf_area);
        Some((ps, dir, weight))
    }

    /// Total emitted power Φ = π · A · L (one-sided Lambertian emitter).
    pub fn power(&self) -> Rgb {
        std::f32::consts::PI * self.sampler.area() * self.radiance
    }
}

/// All emitters of a scene, with the distribution used to pick one (proportional to power).
#[derive(Clone, Debug, Default)]
pub struct EmitterSet {
    pub area: Vec<AreaEmitter>,
    /// Selection distribution over `area`; `None` when the scene emits nothing.
    pub selection: Option<Distribution1D>,
}

impl EmitterSet {
    pub fn new(area: Vec<AreaEmitter>) -> Self {
        let weights: Vec<f32> = area.iter().map(|e| luminance(e.power())).collect();
        let selection = Distribution1D::new(&weights);
        Self { area, selection }
    }

    pub fn is_empty(&self) -> bool {
        self.selection.is_none()
    }

    /// Total emitted power of all emitters.
    pub fn total_power(&self) -> Rgb {
        self.area.iter().map(|e| e.power()).sum()
    }
}
