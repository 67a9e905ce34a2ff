//! Mitsuba's `spot` emitter: a point light at the origin of its `to_world` frame shining along
//! local +z, with intensity `I` inside `beam_width` and a falloff that is linear in the angle
//! θ from the axis between `beam_width` (β) and `cutoff_angle` (γ):
//!
//! ```text
//! falloff(θ) = 1                 for cos θ ≥ cos β
//!            = (γ − θ)/(γ − β)   for cos γ < cos θ < cos β
//!            = 0                 otherwise,
//! ```
//!
//! exactly as `spot.cpp`'s `falloff_curve` (defaults γ = 20°, β = 3γ/4). Emission directions are
//! uniform in the cone of half-angle γ (as Mitsuba's `sample_ray`), with weight
//! `I·falloff/pdf_cone`. The total power is
//!
//! ```text
//! Φ = 2π I [∫_{cos β}^1 dμ + ∫_β^γ (γ − θ)/(γ − β) sin θ dθ]
//!   = 2π I [1 − (sin γ − sin β)/(γ − β)]          (β < γ),
//! ```
//!
//! using ∫_β^γ (γ − θ) sin θ dθ = (γ − β) cos β − (sin γ − sin β) (by parts); for β = γ it is
//! 2π I (1 − cos γ).

use super::{DirectSample, DirectTarget, EmissionSample};
use crate::math::{Mat3, Rgb, Vec2, Vec3};
use crate::sampling::warp::{square_to_uniform_cone, uniform_cone_pdf_solid_angle};

/// A spot light.
#[derive(Clone, Debug)]
pub struct SpotEmitter {
    /// World-space position (the translation of `to_world`).
    pub position: Vec3,
    /// Linear part of `to_world` (local → world directions).
    pub to_world: Mat3,
    /// Its inverse (world → local directions).
    pub to_local: Mat3,
    /// Radiant intensity on the axis (W/sr).
    pub intensity: Rgb,
    /// Cut-off angle γ in radians.
    pub cutoff: f32,
    /// Beam width β in radians (β ≤ γ).
    pub beam_width: f32,
    cos_cutoff: f32,
    cos_beam: f32,
}

impl SpotEmitter {
    /// A spot light with frame `to_world` (position = its translation), intensity, and angles in
    /// degrees. `beam_width_deg` is clamped to `[0, cutoff_deg]`; `cutoff_deg` to `[0, 180]`.
    pub fn new(
        to_world: crate::math::Mat4,
        intensity: Rgb,
        cutoff_deg: f32,
        beam_deg: f32,
    ) -> Self {
        let cutoff = cutoff_deg.clamp(0.0, 180.0).to_radians();
        let beam_width = beam_deg
            .clamp(0.0, cutoff_deg.clamp(0.0, 180.0))
            .to_radians();
        let lin = Mat3::from_mat4(to_world);
        let inv = lin.inverse();
        let to_local = if inv.is_finite() { inv } else { Mat3::IDENTITY };
        Self {
            position: to_world.w_axis.truncate(),
            to_world: lin,
            to_local,
            intensity,
            cutoff,
            beam_width,
            cos_cutoff: cutoff.cos(),
            cos_beam: beam_width.cos(),
        }
    }

    /// Mitsuba's falloff factor in [0, 1] for a local direction (need not be unit).
    pub fn falloff(&self, local: Vec3) -> f32 {
        let len = local.length();
        if !(len > 0.0) {
            return 0.0;
        }
        let cos_theta = local.z / len;
        if !(cos_theta > self.cos_cutoff) {
            return 0.0;
        }
        if cos_theta >= self.cos_beam {
            return 1.0;
        }
        let t = (self.cutoff - cos_theta.clamp(-1.0, 1.0).acos()) / (self.cutoff - self.beam_width);
        t.clamp(0.0, 1.0)
    }

    /// Direct-light sample from `ref_p`: weight `I·falloff/d²`, delta; `None` outside the cone.
    pub fn sample_direct(&self, ref_p: Vec3) -> Option<DirectSample> {
        let d = self.position - ref_p;
        let dist2 = d.length_squared();
        if !(dist2 > 0.0) || !dist2.is_finite() {
            return None;
        }
        let dist = dist2.sqrt();
        let dir = d / dist;
        let falloff = self.falloff(self.to_local * -dir);
        if !(falloff > 0.0) {
            return None;
        }
        Some(DirectSample {
            dir,
            dist,
            p: self.position,
            n: Vec3::ZERO,
            weight: self.intensity * (falloff / dist2),
            pdf: 1.0,
            is_delta: true,
            target: DirectTarget::Point,
        })
    }

    /// Solid-angle density of emission directions: uniform in the cut-off cone.
    pub fn pdf_emission_direction(&self) -> f32 {
        uniform_cone_pdf_solid_angle(self.cos_cutoff)
    }

    /// An emitted ray, uniform in the cut-off cone; weight `I·falloff/pdf`.
    pub fn sample_emission(&self, u_dir: Vec2) -> Option<EmissionSample> {
        let local = square_to_uniform_cone(u_dir, self.cos_cutoff);
        let pdf_dir = self.pdf_emission_direction();
        let falloff = self.falloff(local);
        let dir = (self.to_world * local).normalize();
        if !(falloff > 0.0) || !(pdf_dir.is_finite()) || !dir.is_finite() {
            return None;
        }
        Some(EmissionSample {
            origin: self.position,
            surface_normal: None,
            dir,
            weight: self.intensity * (falloff / pdf_dir),
            pdf_pos: 1.0,
            pdf_dir,
        })
    }

    /// Total power (closed form in the module documentation).
    pub fn power(&self) -> Rgb {
        let (b, g) = (self.beam_width as f64, self.cutoff as f64);
        let frac = if g - b > 1e-6 {
            1.0 - (g.sin() - b.sin()) / (g - b)
        } else {
            1.0 - g.cos()
        };
        self.intensity * (2.0 * std::f64::consts::PI * frac) as f32
    }
}
