//! Emitters. For now: `area` lights attached to shapes, emitting uniform radiance from the front
//! side (the side the geometric normal points to), as Mitsuba's `area` emitter.

use crate::geometry::ShapeGeometry;
use crate::geometry::sampling::ShapeSampler;
use crate::math::{Rgb, luminance};
use crate::sampling::Distribution1D;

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
}
