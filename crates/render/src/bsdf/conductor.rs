//! Smooth conductor (Mitsuba `conductor`): a delta reflection weighted by the conductor Fresnel
//! term.

use super::BsdfSample;
use crate::math::{Rgb, Vec3};

/// Perfectly smooth metal with complex index of refraction η + iκ (per RGB channel).
#[derive(Clone, Debug)]
pub struct Conductor {
    pub eta: Rgb,
    pub k: Rgb,
    pub specular_reflectance: Rgb,
}

impl Conductor {
    pub fn sample(&self, wo: Vec3) -> Option<BsdfSample> {
        let _ = wo;
        todo!()
    }
}
