//! Mitsuba's `directional` emitter: light of irradiance `E` (W/m² on a surface perpendicular to
//! it) travelling in one direction `d` (Mitsuba: `direction`, or local +z of `to_world`).
//!
//! Direct sampling is deterministic (delta in direction): `wi = −d`, weight `E`. Emitted rays
//! start on the disc of the scene's bounding-sphere radius R perpendicular to `d` at `c − R·d`
//! (uniform, pdf 1/(πR²)), so every sample carries `E·πR²`, the power entering the scene.

use super::{DirectSample, DirectTarget, EmissionSample, SceneSphere};
use crate::math::{Rgb, Vec2, Vec3};

/// A distant light from one direction.
#[derive(Clone, Debug)]
pub struct DirectionalEmitter {
    /// Unit direction in which the light travels.
    pub direction: Vec3,
    /// Irradiance on a surface facing the light.
    pub irradiance: Rgb,
    /// The scene's bounding sphere (set when the scene is compiled).
    pub sphere: SceneSphere,
}

impl DirectionalEmitter {
    /// A directional light travelling along `direction` (normalised; +z if degenerate).
    pub fn new(direction: Vec3, irradiance: Rgb) -> Self {
        let d = direction.normalize_or_zero();
        let direction = if d.is_finite() && d != Vec3::ZERO {
            d
        } else {
            Vec3::Z
        };
        Self {
            direction,
            irradiance,
            sphere: SceneSphere::default(),
        }
    }

    /// Direct-light sample: towards the light, unbounded, weight `E`, delta.
    pub fn sample_direct(&self) -> Option<DirectSample> {
        Some(DirectSample {
            dir: -self.direction,
            dist: f32::INFINITY,
            p: Vec3::ZERO,
            n: Vec3::ZERO,
            weight: self.irradiance,
            pdf: 1.0,
            is_delta: true,
            target: DirectTarget::Infinite,
        })
    }

    /// An emitted ray from the bounding disc; weight `E·πR²`.
    pub fn sample_emission(&self, u_pos: Vec2) -> Option<EmissionSample> {
        let area = self.sphere.disc_area();
        Some(EmissionSample {
            origin: self.sphere.disc_origin(self.direction, u_pos),
            surface_normal: None,
            dir: self.direction,
            weight: self.irradiance * area,
            pdf_pos: 1.0 / area,
            pdf_dir: 1.0,
        })
    }

    /// Power through the bounding disc: Φ = E·πR².
    pub fn power(&self) -> Rgb {
        self.irradiance * self.sphere.disc_area()
    }
}
