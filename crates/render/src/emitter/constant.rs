//! Mitsuba's `constant` emitter: uniform radiance `L` arriving from every direction.
//!
//! Direct sampling draws a uniform direction on the sphere (pdf 1/4π, as `constant.cpp`), weight
//! `4π·L`. Emission picks the direction towards the light uniformly and the origin uniformly on
//! the disc of radius R perpendicular to it outside the scene, so every sample carries
//! `L / ((1/4π)(1/πR²)) = 4π·πR²·L`, the power that crosses the bounding disc:
//! Φ = ∫_{S²} ∫_disc L dA dω = 4π²R²·L.

use super::{DirectSample, EmissionSample, SceneSphere};
use crate::math::{Rgb, Vec2};
use crate::sampling::warp::{UNIFORM_SPHERE_PDF_SOLID_ANGLE, square_to_uniform_sphere};
use std::f32::consts::PI;

/// A uniform environment.
#[derive(Clone, Debug)]
pub struct ConstantEmitter {
    /// Radiance from every direction.
    pub radiance: Rgb,
    /// The scene's bounding sphere (set when the scene is compiled).
    pub sphere: SceneSphere,
}

impl ConstantEmitter {
    /// A uniform environment of radiance `radiance`.
    pub fn new(radiance: Rgb) -> Self {
        Self {
            radiance,
            sphere: SceneSphere::default(),
        }
    }

    /// Density of direct samples per solid angle: 1/4π.
    pub fn pdf_direct() -> f32 {
        UNIFORM_SPHERE_PDF_SOLID_ANGLE
    }

    /// Direct-light sample: a uniform direction, weight `4π·L`.
    pub fn sample_direct(&self, u: Vec2) -> Option<DirectSample> {
        let dir = square_to_uniform_sphere(u);
        Some(DirectSample::infinite(
            dir,
            self.radiance,
            UNIFORM_SPHERE_PDF_SOLID_ANGLE,
        ))
    }

    /// An emitted ray entering the scene; weight `4π·πR²·L`.
    pub fn sample_emission(&self, u_pos: Vec2, u_dir: Vec2) -> Option<EmissionSample> {
        let towards_light = square_to_uniform_sphere(u_dir);
        Some(self.sphere.emission(
            towards_light,
            self.radiance,
            UNIFORM_SPHERE_PDF_SOLID_ANGLE,
            u_pos,
        ))
    }

    /// Power through the bounding disc: Φ = 4π·πR²·L.
    pub fn power(&self) -> Rgb {
        self.radiance * (4.0 * PI * self.sphere.disc_area())
    }
}
