//! One VPL's contribution to one receiver point (docs/algorithms.md §4.3–§4.4):
//! C = Φ · f_x(ω_c → ω_o) |cos θ_x| · f_y(ω_in → −ω_c) |cos θ_y| / d² · V, with the receiver's
//! cosine in its shading frame (as camera paths use it) and the light's outgoing cosine on the
//! geometric normal times the adjoint shading correction |ω_in·n_s| / |ω_in·n_g|.

use crate::vpl::Vpl;
use render::bsdf::{Bsdf, ShadingContext, TransportMode};
use render::geometry::SurfacePoint;
use render::math::{Rgb, Vec3};

/// Which BSDF the VPL emits with.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VplEmission {
    /// The full BSDF at the VPL (unbiased, spiky on glossy surfaces).
    Full,
    /// Only the diffuse part ρ_d/π: the classic instant radiosity (loses glossy transport).
    DiffuseOnly,
}

/// The unclamped terms of a VPL–receiver pair; `None` when the pair cannot exchange light.
#[derive(Clone, Copy, Debug)]
pub struct PairTerms {
    /// Φ · f_x · f_y (colour); the contribution is this times the geometry term `g`.
    pub power_bsdfs: Rgb,
    /// Geometry term G = |cos θ_x| |cos θ_y| / d² (1/m²).
    pub g: f32,
    /// Unit direction from the receiver to the VPL, and the distance.
    pub dir: Vec3,
    pub dist: f32,
}

/// Evaluates the pair terms for receiver `x` (BSDF `bsdf_x`, `wo_x` in its shading frame) and VPL
/// `v` (BSDF `bsdf_y`).
#[inline]
pub fn pair_terms(
    x: &SurfacePoint,
    bsdf_x: &Bsdf,
    wo_x: Vec3,
    v: &Vpl,
    bsdf_y: &Bsdf,
    emission: VplEmission,
) -> Option<PairTerms> {
    let d = v.position - x.p;
    let dist2 = d.length_squared();
    if !(dist2 > 0.0) {
        return None;
    }
    let dist = dist2.sqrt();
    let dir = d / dist;
    let wi_x = x.shading.to_local(dir);
    let cos_x = wi_x.z.abs();
    if cos_x == 0.0 {
        return None;
    }
    let f_x = bsdf_x.eval(
        &ShadingContext::from(x),
        wo_x,
        wi_x,
        TransportMode::Radiance,
    );
    if f_x == Rgb::ZERO {
        return None;
    }
    let frame_y = v.shading_frame();
    let out_y = frame_y.to_local(-dir);
    let in_y = frame_y.to_local(v.w_in);
    let ctx_y = v.shading_context(&frame_y);
    let f_y = match emission {
        // As the light tracer sampled it: fixed direction ω_in, adjoint (importance) mode.
        VplEmission::Full => bsdf_y.eval(&ctx_y, in_y, out_y, TransportMode::Importance),
        VplEmission::DiffuseOnly => {
            // The diffuse albedo is zero on a one-sided BSDF's black side.
            let same_side = out_y.z * in_y.z > 0.0;
            if same_side {
                bsdf_y.diffuse_reflectance(&ctx_y, in_y) * std::f32::consts::FRAC_1_PI
            } else {
                Rgb::ZERO
            }
        }
    };
    if f_y == Rgb::ZERO {
        return None;
    }
    let in_ng = v.w_in.dot(v.normal_geometric).abs();
    if in_ng == 0.0 {
        return None;
    }
    let cos_y = dir.dot(v.normal_geometric).abs() * in_y.z.abs() / in_ng;
    Some(PairTerms {
        power_bsdfs: v.power * f_x * f_y,
        g: cos_x * cos_y / dist2,
        dir,
        dist,
    })
}
