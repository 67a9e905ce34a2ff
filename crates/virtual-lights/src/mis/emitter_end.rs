//! The densities at the emitter end of a full path that the `mis` weights need
//! ([`super::weights`]): how likely light tracing is to start at z_0 and leave towards z_1, and
//! how likely next-event estimation from z_1 is to pick z_0. Light paths start only at finite
//! emitters (area, point, spot): paths from environments and directional lights are left to the
//! camera-side strategies.

use render::emitter::Emitter;
use render::math::Vec3;
use render::sampling::Distribution1D;
use render::scene::Scene;
use std::f32::consts::FRAC_1_PI;

/// The emitters light paths start from, chosen by power (luminance) among the finite ones.
#[derive(Clone, Debug)]
pub struct LightPathEmitters {
    /// Over all of the scene's emitters; infinite emitters have weight 0.
    pub selection: Option<Distribution1D>,
}

impl LightPathEmitters {
    pub fn new(scene: &Scene) -> Self {
        let weights: Vec<f32> = scene
            .emitters
            .emitters
            .iter()
            .map(|e| {
                if e.is_infinite() {
                    0.0
                } else {
                    render::math::luminance(e.power())
                }
            })
            .collect();
        Self {
            selection: Distribution1D::new(&weights),
        }
    }

    /// Probability that a light path starts at emitter `e`.
    pub fn pmf(&self, e: usize) -> f32 {
        match &self.selection {
            Some(d) if e < d.len() => d.pmf(e),
            _ => 0.0,
        }
    }
}

/// Area density of the origin of an emitted ray (1 for a delta position; 0 for an emitter light
/// paths do not start from).
pub fn origin_pdf(emitter: &Emitter) -> f32 {
    match emitter {
        Emitter::Area(a) => a.sampler.pdf_area(),
        Emitter::Point(_) | Emitter::Spot(_) => 1.0,
        _ => 0.0,
    }
}

/// Solid-angle density of an emitted ray leaving `p0` (surface normal `n0`, zero for a point in
/// space) in unit direction `dir`.
pub fn emission_pdf_direction(emitter: &Emitter, n0: Vec3, dir: Vec3) -> f32 {
    match emitter {
        Emitter::Area(_) => n0.dot(dir).max(0.0) * FRAC_1_PI,
        Emitter::Point(_) => 0.25 * FRAC_1_PI,
        Emitter::Spot(s) if s.falloff(s.to_local * dir) > 0.0 => s.pdf_emission_direction(),
        _ => 0.0,
    }
}

/// Next-event density of z_0 = `p0` (normal `n0`) sampled from `ref_p`, without the emitter
/// choice: area measure for area lights, 1 for delta lights, solid angle (of the direction
/// `dir` from `ref_p`) for environments.
pub fn nee_pdf(
    scene: &Scene,
    emitter: &Emitter,
    ref_p: Vec3,
    dir: Vec3,
    p0: Vec3,
    n0: Vec3,
) -> f32 {
    match emitter {
        Emitter::Area(_) => {
            let solid_angle = emitter.pdf_direct(&scene.shapes, ref_p, dir, p0, n0);
            solid_angle_to_area(solid_angle, ref_p, p0, n0)
        }
        Emitter::Point(_) | Emitter::Spot(_) | Emitter::Directional(_) => 1.0,
        Emitter::Constant(_) | Emitter::Envmap(_) | Emitter::Sunsky(_) => {
            emitter.pdf_direct(&scene.shapes, ref_p, dir, Vec3::ZERO, Vec3::ZERO)
        }
    }
}

/// Converts a solid-angle density at `from` to the area density of the point `to` with normal
/// `to_n`: p_A = p_ω |cos θ_to| / d².
#[inline]
pub fn solid_angle_to_area(pdf: f32, from: Vec3, to: Vec3, to_n: Vec3) -> f32 {
    let d = to - from;
    let dist2 = d.length_squared();
    if !(dist2 > 0.0) {
        return 0.0;
    }
    pdf * d.dot(to_n).abs() / (dist2 * dist2.sqrt())
}
