//! The two ends of a VSL–receiver pair as renderer surfaces ([`crate::vsl::ConeEnd`]): the
//! receiver's BSDF towards the eye, and the VSL's BSDF for the light that arrived from ω_in,
//! with the same conventions as the VPL pair terms of [`crate::gather`] — the receiver's cosine in
//! its shading frame, the light's on its geometric normal times the adjoint shading correction
//! |ω_in·n_s| / |ω_in·n_g| (Veach 1997, §5.3), the light's BSDF in importance mode.

use crate::vpl::Vpl;
use crate::vsl::{ConeEnd, CosineLobe};
use render::bsdf::{Bsdf, ShadingContext, TransportMode};
use render::geometry::SurfacePoint;
use render::math::{Frame, Rgb, Vec2, Vec3};
use std::f32::consts::FRAC_1_PI;

/// `ng` turned to the side of the surface that `w` points to.
fn facing(ng: Vec3, w: Vec3) -> Vec3 {
    if w.dot(ng) < 0.0 { -ng } else { ng }
}

/// The receiver x: f_x(ω → ω_o) |cos θ_x|.
pub struct ReceiverEnd<'a> {
    bsdf: &'a Bsdf,
    ctx: ShadingContext,
    shading: Frame,
    /// Direction to the eye in the shading frame.
    wo_local: Vec3,
    /// Geometric normal turned to the side the eye is on.
    ng_facing: Vec3,
    /// Its value as a cosine lobe, when the BSDF is Lambertian (the same for every light).
    lobe: Option<CosineLobe>,
}

impl<'a> ReceiverEnd<'a> {
    pub fn new(x: &SurfacePoint, bsdf: &'a Bsdf, wo_local: Vec3) -> Self {
        let ctx = ShadingContext::from(x);
        // ρ/π |w·n_s| on the eye's side of the shading plane.
        let lobe = bsdf.lambertian_reflectance(&ctx, wo_local).map(|rho| {
            let n = x.shading.n * wo_local.z.signum();
            CosineLobe {
                k: rho * FRAC_1_PI,
                m: n,
                v: n,
            }
        });
        Self {
            bsdf,
            ctx,
            shading: x.shading,
            wo_local,
            ng_facing: facing(x.ng, x.shading.to_world(wo_local)),
            lobe,
        }
    }
}

impl ConeEnd for ReceiverEnd<'_> {
    #[inline]
    fn value(&self, w: Vec3) -> Rgb {
        let wi = self.shading.to_local(w);
        self.bsdf
            .eval(&self.ctx, self.wo_local, wi, TransportMode::Radiance)
            * wi.z.abs()
    }

    #[inline]
    fn pdf(&self, w: Vec3) -> f32 {
        self.bsdf
            .pdf_solid_angle(&self.ctx, self.wo_local, self.shading.to_local(w))
    }

    fn sample(&self, u_lobe: f32, u: Vec2) -> Option<Vec3> {
        let bs = self
            .bsdf
            .sample(&self.ctx, self.wo_local, u_lobe, u, TransportMode::Radiance)?;
        (!bs.is_delta && bs.pdf > 0.0).then(|| self.shading.to_world(bs.wi))
    }

    fn worth_sampling(&self) -> bool {
        !self.bsdf.is_lambertian()
    }

    fn behind(&self, axis: Vec3) -> bool {
        !self.bsdf.transmits() && self.ng_facing.dot(axis) <= 0.0
    }

    fn cosine_lobe(&self) -> Option<CosineLobe> {
        self.lobe
    }
}

/// The VSL at y: f_y(ω_in → u) |cos θ_y| for a direction u leaving y.
pub struct LightEnd<'a> {
    bsdf: &'a Bsdf,
    ctx: ShadingContext,
    shading: Frame,
    ng: Vec3,
    /// ω_in in the shading frame.
    w_in_local: Vec3,
    /// |ω_in·n_s| / |ω_in·n_g|.
    adjoint: f32,
    /// Geometric normal turned to the side the light arrived from.
    ng_facing: Vec3,
}

impl<'a> LightEnd<'a> {
    /// `None` when ω_in grazes the geometric surface (no light can leave).
    pub fn new(v: &Vpl, bsdf: &'a Bsdf) -> Option<Self> {
        let shading = v.shading_frame();
        let w_in_local = shading.to_local(v.w_in);
        let in_ng = v.w_in.dot(v.normal_geometric);
        if in_ng == 0.0 || !in_ng.is_finite() {
            return None;
        }
        Some(Self {
            bsdf,
            ctx: v.shading_context(&shading),
            shading,
            ng: v.normal_geometric,
            w_in_local,
            adjoint: w_in_local.z.abs() / in_ng.abs(),
            ng_facing: facing(v.normal_geometric, v.w_in),
        })
    }

    /// [`ConeEnd::cosine_lobe`] of the end `LightEnd::new(v, bsdf)` would build, without
    /// building its shading frame and context.
    pub fn cosine_lobe_of(v: &Vpl, bsdf: &Bsdf) -> Option<CosineLobe> {
        let in_ng = v.w_in.dot(v.normal_geometric);
        if in_ng == 0.0 || !in_ng.is_finite() {
            return None;
        }
        // ω_in's height in the shading frame (whose normal is `normal_shading` as stored).
        let in_ns = v.w_in.dot(v.normal_shading);
        let ng_facing = facing(v.normal_geometric, v.w_in);
        let adjoint = in_ns.abs() / in_ng.abs();
        light_lobe(bsdf, v.uv, in_ns, adjoint, (ng_facing, v.normal_shading))
    }

    /// [`ConeEnd::behind`] of the end `LightEnd::new(v, bsdf)` would build, without building
    /// its shading frame and context: whether `u` leaves `v` on the other side of its surface
    /// than the light arrived from.
    pub fn behind_of(v: &Vpl, bsdf: &Bsdf, u: Vec3) -> bool {
        !bsdf.transmits() && facing(v.normal_geometric, v.w_in).dot(u) <= 0.0
    }
}

impl ConeEnd for LightEnd<'_> {
    #[inline]
    fn value(&self, u: Vec3) -> Rgb {
        let out = self.shading.to_local(u);
        self.bsdf
            .eval(&self.ctx, self.w_in_local, out, TransportMode::Importance)
            * (u.dot(self.ng).abs() * self.adjoint)
    }

    #[inline]
    fn pdf(&self, u: Vec3) -> f32 {
        self.bsdf
            .pdf_solid_angle(&self.ctx, self.w_in_local, self.shading.to_local(u))
    }

    fn sample(&self, u_lobe: f32, u: Vec2) -> Option<Vec3> {
        let bs = self.bsdf.sample(
            &self.ctx,
            self.w_in_local,
            u_lobe,
            u,
            TransportMode::Importance,
        )?;
        (!bs.is_delta && bs.pdf > 0.0).then(|| self.shading.to_world(bs.wi))
    }

    fn worth_sampling(&self) -> bool {
        !self.bsdf.is_lambertian()
    }

    fn behind(&self, axis: Vec3) -> bool {
        !self.bsdf.transmits() && self.ng_facing.dot(axis) <= 0.0
    }

    fn cosine_lobe(&self) -> Option<CosineLobe> {
        light_lobe(
            self.bsdf,
            self.ctx.uv,
            self.w_in_local.z,
            self.adjoint,
            (self.ng_facing, self.shading.n),
        )
    }
}

/// The light end's value as a cosine lobe, when its BSDF is Lambertian: ρ/π · adjoint ·
/// |u·n_g|, linear on the side `ng_facing` of the geometric surface the light arrived from,
/// non-zero on ω_in's side of the shading plane (`ns`, ω_in at height `in_ns` above it). A
/// Lambertian BSDF reads only the uv and the side of ω_in, so that is all it is given.
fn light_lobe(
    bsdf: &Bsdf,
    uv: Vec2,
    in_ns: f32,
    adjoint: f32,
    (ng_facing, ns): (Vec3, Vec3),
) -> Option<CosineLobe> {
    let rho = bsdf.lambertian_reflectance(&ShadingContext::new(uv), Vec3::new(0.0, 0.0, in_ns))?;
    Some(CosineLobe {
        k: rho * (FRAC_1_PI * adjoint),
        m: ng_facing,
        v: ns * in_ns.signum(),
    })
}
