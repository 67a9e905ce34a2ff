//! Mitsuba 3's `bumpmap` and `normalmap`: BSDF adapters that evaluate a nested BSDF in a
//! perturbed shading frame (`src/bsdfs/bumpmap.cpp`, `normalmap.cpp`, `normalmap_helpers.h` of
//! mitsuba 3.9.1, read for their equations).
//!
//! **Where the frame is perturbed.** The perturbed frame depends only on the surface point
//! (uv, dp/du, dp/dv, the normals), so it is computed once where a hit becomes a
//! [`SurfacePoint`] ([`crate::scene::Scene::surface_point`] calls [`Perturbation::apply`]): every
//! integrator — path, direct light, light tracing, VPL/VSL gathers, `mis` — then measures cosines,
//! spawns rays and stores virtual lights in the perturbed frame without knowing about it, and the
//! nested BSDF is queried unchanged. What Mitsuba also does *per query* needs the unperturbed
//! shading normal, which the point keeps in [`SurfacePoint::ns_base`] and the query receives
//! expressed in the perturbed frame ([`ShadingContext::base_n`]); [`Perturbed`] uses it for
//! the three per-query rules below.
//!
//! **Bump map** (Mitsuba's `BumpMap::frame`). With h the height texture's scalar value
//! ([`Texture::eval_f`], luminance of a colour) and its uv gradient ([`Texture::eval_f_grad`])
//! scaled by `scale`, and n the shading normal, the tangents are replaced by their projections
//! onto the tangent plane raised along n by the height's slope:
//! dp/du' = dp/du − n(n·dp/du) + n·s·∂h/∂u, dp/dv' likewise; the new normal is
//! normalize(dp/du' × dp/dv'), negated when it faces away from the geometric normal, and the
//! frame's first axis follows dp/du (Gram–Schmidt). Mitsuba 3.9.1 orthogonalises the world-space
//! dp/du against the normal expressed in the *local* frame, which rotates its tangent about the
//! normal; only an anisotropic nested BSDF could tell, and this follows dp/du as the frame of any
//! other surface point does.
//!
//! **Normal map** (`NormalMap::frame`): n = normalize(2·rgb − 1) in the tangent frame
//! (s = dp/du direction, t, shading normal), first axis the projection of s. The texture is read
//! as it was loaded: a bitmap without `raw="true"` is sRGB-decoded first (Mitsuba's default for
//! the `bitmap` plugin, which `normalmap` does not override), so normal maps are written raw.
//!
//! **Per query** (`wo` is the direction the path arrives from, Mitsuba's `si.wi`; `wi` the one
//! evaluated or sampled, Mitsuba's `wo`; b the unperturbed normal):
//! 1. `flip_invalid_normals` (default true): when wo lies on different sides of the unperturbed
//!    and the perturbed tangent planes, the perturbed normal is mirrored about b (its tangential
//!    part negated, Schüßler et al. 2017's flip as Mitsuba applies it). Here the whole frame is
//!    rotated by π about b, v ↦ 2(b·v)b − v, which gives the same normal.
//! 2. The evaluated direction must lie on the same side of both tangent planes, else the value
//!    and density are zero.
//! 3. `use_shadowing_function` (default true): the value (and a sample's weight) is multiplied by
//!    the shadowing term of Estévez et al., "A Microfacet-Based Shadowing Function to Solve the
//!    Bump Terminator Problem" (Ray Tracing Gems, ch. 12, 2019):
//!    G = 2 / (1 + √(1 + α²·tan²θ_wi)), α² = min(⅛·tan²θ_n, 1), with θ_n the tilt of the
//!    perturbed normal and θ_wi the angle of wi, both from b.
//!
//! Mitsuba's BSDF values include the cosine in their own frame; this crate's `eval` excludes it
//! and the integrators multiply by |wi·n| of the point's frame (the unflipped perturbed one). So
//! when rule 1 rotates the frame, the value returned is the nested value times
//! |cos θ| in the rotated frame over |cos θ| in the point's frame; samples carry the nested weight
//! unchanged (times G), which is the same product.
//!
//! Under a one-BSDF `twosided` (outside the adapter) a query from below the unperturbed surface
//! is mirrored in its plane first, as Mitsuba's `twosided` mirrors both directions in the
//! unperturbed frame before calling the adapter ([`Perturbed::two_sided`]); the cosine ratio
//! then covers the mirror too.
//!
//! The rules make the adapter non-reciprocal, as in Mitsuba: the flip follows `wo`, the shadowing
//! follows `wi`, in either transport mode.

use super::{Bsdf, BsdfSample, ShadingContext, TransportMode};
use crate::geometry::SurfacePoint;
use crate::math::{Frame, Rgb, Vec2, Vec3};
use crate::texture::Texture;

/// How the shading frame is perturbed.
#[derive(Clone, Debug)]
pub enum Perturbation {
    /// Mitsuba's `bumpmap`: a height field and the factor on its gradient.
    Bump {
        /// The height (Mitsuba's nested texture, named `arbitrary` in the documentation).
        height: Texture,
        /// Multiplier of the height gradient (`scale`, default 1).
        scale: f32,
    },
    /// Mitsuba's `normalmap`: tangent-space normals encoded as (n + 1)/2.
    NormalMap {
        /// The RGB normal texture (`normalmap`).
        normals: Texture,
    },
}

/// A BSDF evaluated in a perturbed shading frame (`bumpmap`, `normalmap`).
#[derive(Clone, Debug)]
pub struct Perturbed {
    /// The perturbation.
    pub perturbation: Perturbation,
    /// Mirror the perturbed normal towards the arriving direction (`flip_invalid_normals`).
    pub flip_invalid_normals: bool,
    /// Apply the bump-terminator shadowing term (`use_shadowing_function`).
    pub use_shadowing_function: bool,
    /// Mitsuba's one-BSDF `twosided` around the adapter: a query arriving from below the
    /// unperturbed surface is first mirrored in its plane to the upper side (as Mitsuba's
    /// `twosided` mirrors `si.wi` and `wo` in the unperturbed frame before calling the adapter).
    pub two_sided: bool,
    /// The BSDF that sees the perturbed frame.
    pub nested: Box<Bsdf>,
}

impl Perturbation {
    /// The perturbed shading frame at a point whose unperturbed frame is `shading`, geometric
    /// normal `ng`, texture coordinates `uv` and surface derivatives `dpdu`, `dpdv` (world).
    /// `None` when the perturbation degenerates there (a zero normal, parallel tangents): the
    /// point then keeps its frame.
    pub fn frame(
        &self,
        shading: &Frame,
        ng: Vec3,
        uv: Vec2,
        dpdu: Vec3,
        dpdv: Vec3,
    ) -> Option<Frame> {
        match self {
            Perturbation::Bump { height, scale } => {
                let g = height.eval_f_grad(uv) * *scale;
                let n = shading.n;
                let du = dpdu + n * (g.x - n.dot(dpdu));
                let dv = dpdv + n * (g.y - n.dot(dpdv));
                let mut np = du.cross(dv).normalize_or_zero();
                if np == Vec3::ZERO || !np.is_finite() {
                    return None;
                }
                if np.dot(ng) < 0.0 {
                    np = -np;
                }
                Some(Frame::from_normal_tangent(np, dpdu))
            }
            Perturbation::NormalMap { normals } => {
                let c = normals.eval(uv);
                let local = (c * 2.0 - Vec3::ONE).normalize_or_zero();
                if local == Vec3::ZERO || !local.is_finite() {
                    return None;
                }
                let s_local = (Vec3::X - local * local.x).normalize_or_zero();
                if s_local == Vec3::ZERO {
                    return Some(Frame::from_normal(shading.to_world(local)));
                }
                let n = shading.to_world(local);
                let s = shading.to_world(s_local);
                Some(Frame {
                    s,
                    t: n.cross(s),
                    n,
                })
            }
        }
    }

    /// Replaces the shading frame of `sp` by the perturbed one (keeping the unperturbed normal
    /// in `sp.ns_base`); `sp` is left as it is where [`Self::frame`] degenerates.
    pub fn apply(&self, sp: &mut SurfacePoint, dpdu: Vec3, dpdv: Vec3) {
        if let Some(f) = self.frame(&sp.shading, sp.ng, sp.uv, dpdu, dpdv) {
            sp.ns_base = sp.shading.n;
            sp.shading = f;
        }
    }
}

/// The rotation by π about the unit vector `b` (an involution).
#[inline]
fn rotate_pi(b: Vec3, v: Vec3) -> Vec3 {
    b * (2.0 * b.dot(v)) - v
}

/// The mirror image of `v` in the plane normal to the unit vector `b` (an involution).
#[inline]
fn mirror(b: Vec3, v: Vec3) -> Vec3 {
    v - b * (2.0 * b.dot(v))
}

/// tan²θ of unit `v` from unit `b`.
#[inline]
fn tan2(b: Vec3, v: Vec3) -> f32 {
    let c2 = b.dot(v).powi(2);
    (1.0 - c2).max(0.0) / c2
}

/// The isometries one query applies (module docs): the `twosided` mirror, then the flip.
#[derive(Clone, Copy)]
struct Moves {
    b: Vec3,
    mirror: bool,
    flip: bool,
}

impl Moves {
    /// From the point's frame to the unperturbed upper side (undoes `twosided`'s mirror).
    #[inline]
    fn to_upper(self, v: Vec3) -> Vec3 {
        if self.mirror { mirror(self.b, v) } else { v }
    }

    /// From the upper side to the frame the nested BSDF is queried in.
    #[inline]
    fn to_nested(self, v: Vec3) -> Vec3 {
        if self.flip { rotate_pi(self.b, v) } else { v }
    }

    #[inline]
    fn moved(self) -> bool {
        self.mirror || self.flip
    }
}

impl Perturbed {
    /// The context the nested BSDF is queried with (no further perturbation).
    #[inline]
    fn nested_ctx(ctx: &ShadingContext) -> ShadingContext {
        ShadingContext::new(ctx.uv)
    }

    /// The moves for arriving direction `wo`: `twosided` mirrors a query from below the
    /// unperturbed surface to its upper side, then rule 1 may rotate the frame.
    #[inline]
    fn moves(&self, b: Vec3, wo: Vec3) -> Moves {
        let mirror = self.two_sided && b.dot(wo) < 0.0;
        let wo_up = if mirror { self::mirror(b, wo) } else { wo };
        let flip = self.flip_invalid_normals && b.dot(wo_up) * wo_up.z <= 0.0;
        Moves { b, mirror, flip }
    }

    /// Rule 3's shadowing term for the evaluated direction `wi` (upper side).
    #[inline]
    fn shadowing(&self, b: Vec3, wi: Vec3) -> f32 {
        if !self.use_shadowing_function {
            return 1.0;
        }
        let alpha2 = (0.125 * tan2(b, Vec3::Z)).min(1.0);
        if !(alpha2 > 0.0) {
            return 1.0;
        }
        let g = 2.0 / (1.0 + (1.0 + alpha2 * tan2(b, wi)).sqrt());
        if g.is_finite() { g } else { 0.0 }
    }

    /// f(wo, wi) without the cosine of the point's frame (see the module docs).
    pub fn eval(&self, ctx: &ShadingContext, wo: Vec3, wi: Vec3, mode: TransportMode) -> Rgb {
        let b = ctx.base_n;
        let mv = self.moves(b, wo);
        let wi_up = mv.to_upper(wi);
        let wi_n = mv.to_nested(wi_up);
        if !(b.dot(wi_up) * wi_n.z > 0.0) {
            return Rgb::ZERO;
        }
        let wo_n = mv.to_nested(mv.to_upper(wo));
        let f = self.nested.eval(&Self::nested_ctx(ctx), wo_n, wi_n, mode);
        let ratio = if mv.moved() {
            (wi_n.z / wi.z).abs()
        } else {
            1.0
        };
        let v = f * (ratio * self.shadowing(b, wi_up));
        if v.is_finite() { v } else { Rgb::ZERO }
    }

    /// The nested BSDF's sampling density of `wi` (in the frame the moves choose), zero where
    /// rule 2 fails.
    pub fn pdf_solid_angle(&self, ctx: &ShadingContext, wo: Vec3, wi: Vec3) -> f32 {
        let b = ctx.base_n;
        let mv = self.moves(b, wo);
        let wi_up = mv.to_upper(wi);
        let wi_n = mv.to_nested(wi_up);
        if !(b.dot(wi_up) * wi_n.z > 0.0) {
            return 0.0;
        }
        let wo_n = mv.to_nested(mv.to_upper(wo));
        self.nested
            .pdf_solid_angle(&Self::nested_ctx(ctx), wo_n, wi_n)
    }

    /// Samples the nested BSDF in the frame the moves choose; `None` where rule 2 fails.
    pub fn sample(
        &self,
        ctx: &ShadingContext,
        wo: Vec3,
        u_lobe: f32,
        u: Vec2,
        mode: TransportMode,
    ) -> Option<BsdfSample> {
        let b = ctx.base_n;
        let mv = self.moves(b, wo);
        let wo_n = mv.to_nested(mv.to_upper(wo));
        let mut bs = self
            .nested
            .sample(&Self::nested_ctx(ctx), wo_n, u_lobe, u, mode)?;
        // Both moves are involutions: applying them in reverse order goes back.
        let wi_up = mv.to_nested(bs.wi);
        if !(b.dot(wi_up) * bs.wi.z > 0.0) {
            return None;
        }
        bs.wi = mv.to_upper(wi_up);
        bs.weight *= self.shadowing(b, wi_up);
        (bs.weight.is_finite() && bs.weight != Rgb::ZERO).then_some(bs)
    }

    /// The nested BSDF's diffuse reflectance, seen from the side of `w` (mirrored to the upper
    /// side under `twosided`).
    pub fn diffuse_reflectance(&self, ctx: &ShadingContext, w: Vec3) -> Rgb {
        let mv = self.moves(ctx.base_n, w);
        self.nested
            .diffuse_reflectance(&Self::nested_ctx(ctx), mv.to_nested(mv.to_upper(w)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bsdf::{BsdfModel, Diffuse};
    use crate::texture::{BitmapImage, BitmapTexture, FilterType, UvTransform, WrapMode};
    use std::sync::Arc;

    fn bitmap(w: u32, h: u32, data: Vec<f32>, to_uv: UvTransform) -> Texture {
        let ch = (data.len() / (w * h) as usize) as u8;
        Texture::Bitmap(BitmapTexture {
            image: Arc::new(BitmapImage::from_linear(w, h, ch, data).unwrap()),
            filter: FilterType::Bilinear,
            wrap: WrapMode::Repeat,
            to_uv,
        })
    }

    /// A unit square's frame: +z normal, dp/du = (2, 0, 0), dp/dv = (0, 3, 0).
    fn flat() -> (Frame, Vec3, Vec3, Vec3) {
        (
            Frame::from_normal_tangent(Vec3::Z, Vec3::X),
            Vec3::Z,
            Vec3::new(2.0, 0.0, 0.0),
            Vec3::new(0.0, 3.0, 0.0),
        )
    }

    #[test]
    fn a_constant_height_leaves_the_frame_unchanged() {
        let (f, ng, du, dv) = flat();
        for height in [
            Texture::from(0.7),
            bitmap(2, 2, vec![0.3; 4], UvTransform::IDENTITY),
        ] {
            let p = Perturbation::Bump { height, scale: 5.0 };
            let g = p.frame(&f, ng, Vec2::new(0.3, 0.6), du, dv).unwrap();
            assert!((g.n - f.n).length() < 1e-6 && (g.s - f.s).length() < 1e-6);
        }
        // A normal map of (0.5, 0.5, 1) encodes +z: no change either.
        let p = Perturbation::NormalMap {
            normals: Texture::from(Rgb::new(0.5, 0.5, 1.0)),
        };
        let g = p.frame(&f, ng, Vec2::ZERO, du, dv).unwrap();
        assert!((g.n - f.n).length() < 1e-6 && (g.s - f.s).length() < 1e-6);
    }

    #[test]
    fn a_linear_height_ramp_tilts_the_normal_by_the_closed_form() {
        // h(u, v) = a·u + c·v exactly on a 2×2 bilinear image under `repeat`? Not across the
        // wrap; inside the central cell (uv in [¼, ¾]²) the bilinear interpolant of texels
        // h00 = 0, h10 = a/2, h01 = c/2, h11 = (a + c)/2 is the plane with ∂h/∂u = a, ∂h/∂v = c.
        let (a, c, scale) = (0.8f32, -0.3f32, 1.5f32);
        let tex = bitmap(
            2,
            2,
            vec![0.0, a / 2.0, c / 2.0, (a + c) / 2.0],
            UvTransform::IDENTITY,
        );
        let (f, ng, du, dv) = flat();
        let p = Perturbation::Bump { height: tex, scale };
        let g = p.frame(&f, ng, Vec2::new(0.4, 0.6), du, dv).unwrap();
        // (2, 0, s·a) × (0, 3, s·c) = (−3·s·a, −2·s·c, 6).
        let want = Vec3::new(-3.0 * scale * a, -2.0 * scale * c, 6.0).normalize();
        assert!((g.n - want).length() < 1e-5, "{:?} vs {want:?}", g.n);
        // The first axis is dp/du projected onto the new tangent plane.
        let s_want = (du - want * want.dot(du)).normalize();
        assert!((g.s - s_want).length() < 1e-5 && (g.t - want.cross(s_want)).length() < 1e-5);
        // A negative scale tilts the other way; the normal still faces the geometric normal.
        let Perturbation::Bump { height, .. } = p else {
            unreachable!()
        };
        let p = Perturbation::Bump {
            height,
            scale: -scale,
        };
        let g = p.frame(&f, -ng, Vec2::new(0.4, 0.6), du, dv).unwrap();
        let want = -Vec3::new(3.0 * scale * a, 2.0 * scale * c, 6.0).normalize();
        assert!((g.n - want).length() < 1e-5, "{:?} vs {want:?}", g.n);
    }

    #[test]
    fn a_normal_map_decodes_2rgb_minus_1_in_the_tangent_frame() {
        // Tangent frame rotated: s = +y, t = −x, n = +z.
        let f = Frame::from_normal_tangent(Vec3::Z, Vec3::Y);
        let rgb = Rgb::new(0.8, 0.5, 0.9);
        let p = Perturbation::NormalMap {
            normals: Texture::from(rgb),
        };
        let g = p.frame(&f, Vec3::Z, Vec2::ZERO, Vec3::Y, -Vec3::X).unwrap();
        let local = Vec3::new(0.6, 0.0, 0.8).normalize();
        let want = f.to_world(local);
        assert!((g.n - want).length() < 1e-6, "{:?}", g.n);
        assert!(g.s.dot(g.n).abs() < 1e-6 && g.s.dot(f.s) > 0.0);
        // A zero normal (rgb = ½) degenerates: the point keeps its frame.
        let p = Perturbation::NormalMap {
            normals: Texture::from(0.5),
        };
        assert!(
            p.frame(&f, Vec3::Z, Vec2::ZERO, Vec3::Y, -Vec3::X)
                .is_none()
        );
    }

    fn perturbed(flip: bool, shadow: bool) -> Perturbed {
        Perturbed {
            perturbation: Perturbation::Bump {
                height: Texture::from(0.0),
                scale: 1.0,
            },
            flip_invalid_normals: flip,
            use_shadowing_function: shadow,
            two_sided: false,
            nested: Box::new(Bsdf::new(BsdfModel::Diffuse(Diffuse {
                reflectance: Texture::from(0.5),
            }))),
        }
    }

    #[test]
    fn per_query_rules_follow_the_unperturbed_normal() {
        use std::f32::consts::FRAC_1_PI;
        // The perturbed frame is tilted 30° from the base normal b (in the perturbed frame).
        let t = 30f32.to_radians();
        let b = Vec3::new(t.sin(), 0.0, t.cos());
        let ctx = ShadingContext {
            uv: Vec2::ZERO,
            base_n: b,
        };
        let m = TransportMode::Radiance;
        let wo = Vec3::new(0.0, 0.0, 1.0);
        // Unperturbed-side, no shadowing: plain Lambert in the perturbed frame.
        let p = perturbed(false, false);
        let wi = Vec3::new(0.6, 0.0, 0.8);
        assert!((p.eval(&ctx, wo, wi, m).x - 0.5 * FRAC_1_PI).abs() < 1e-6);
        // Rule 2: wi above the perturbed plane but below the base plane → zero.
        let wi_below = Vec3::new(-0.9, 0.0, 0.1).normalize();
        assert!(b.dot(wi_below) < 0.0 && wi_below.z > 0.0);
        assert_eq!(p.eval(&ctx, wo, wi_below, m), Rgb::ZERO);
        assert_eq!(p.pdf_solid_angle(&ctx, wo, wi_below), 0.0);
        // Rule 3: G = 2/(1 + √(1 + α² tan²θ_wi)), α² = tan²(30°)/8.
        let p = perturbed(false, true);
        let alpha2 = t.tan().powi(2) / 8.0;
        let tan2_wi = (1.0 - b.dot(wi).powi(2)) / b.dot(wi).powi(2);
        let g = 2.0 / (1.0 + (1.0 + alpha2 * tan2_wi).sqrt());
        let v = p.eval(&ctx, wo, wi, m).x;
        assert!((v - 0.5 * FRAC_1_PI * g).abs() < 1e-6, "{v} vs {}", g);
        // Rule 1: wo above the base plane but below the perturbed one → evaluated in the frame
        // rotated by π about b, where wo is above; the value carries the cosine ratio.
        let p = perturbed(true, false);
        let wo_grazing = Vec3::new(0.99, 0.0, -0.05).normalize();
        assert!(b.dot(wo_grazing) > 0.0 && wo_grazing.z < 0.0);
        let wi2 = Vec3::new(0.2, 0.3, 0.9).normalize();
        let wi2_rot = rotate_pi(b, wi2);
        let want = 0.5 * FRAC_1_PI * (wi2_rot.z / wi2.z).abs();
        let v = p.eval(&ctx, wo_grazing, wi2, m).x;
        assert!((v - want).abs() < 1e-6, "{v} vs {want}");
        // Without the flip the nested one-sided BSDF is black from below.
        assert_eq!(
            perturbed(false, false).eval(&ctx, wo_grazing, wi2, m),
            Rgb::ZERO
        );
    }

    #[test]
    fn twosided_mirrors_a_query_from_below_the_unperturbed_plane() {
        use std::f32::consts::FRAC_1_PI;
        let t = 20f32.to_radians();
        let b = Vec3::new(t.sin(), 0.0, t.cos());
        let ctx = ShadingContext {
            uv: Vec2::ZERO,
            base_n: b,
        };
        let m = TransportMode::Radiance;
        let mut p = perturbed(false, false);
        let (wo, wi) = (
            Vec3::new(0.1, 0.2, -0.9).normalize(),
            Vec3::new(-0.3, 0.1, -0.8).normalize(),
        );
        assert!(b.dot(wo) < 0.0 && b.dot(wi) < 0.0);
        assert_eq!(p.eval(&ctx, wo, wi, m), Rgb::ZERO, "one-sided: black below");
        p.two_sided = true;
        // Mirrored in the unperturbed plane, Lambert in the perturbed frame with its cosine,
        // over the cosine of the point's frame.
        let wi_m = mirror(b, wi);
        let want = 0.5 * FRAC_1_PI * (wi_m.z / wi.z).abs();
        let v = p.eval(&ctx, wo, wi, m).x;
        assert!((v - want).abs() < 1e-6, "{v} vs {want}");
    }

    #[test]
    fn sample_weight_is_eval_times_cosine_over_pdf() {
        let t = 25f32.to_radians();
        let b = Vec3::new(0.0, t.sin(), t.cos());
        let ctx = ShadingContext {
            uv: Vec2::ZERO,
            base_n: b,
        };
        let m = TransportMode::Radiance;
        let p = perturbed(true, true);
        let mut n = 0;
        for wo in [
            Vec3::new(0.3, -0.2, 0.9).normalize(),
            Vec3::new(0.0, 0.995, -0.05).normalize(), // flipped
        ] {
            for i in 0..64 {
                let u = Vec2::new((i % 8) as f32 / 8.0 + 0.06, (i / 8) as f32 / 8.0 + 0.06);
                let Some(bs) = p.sample(&ctx, wo, 0.5, u, m) else {
                    continue;
                };
                n += 1;
                let f = p.eval(&ctx, wo, bs.wi, m);
                let pdf = p.pdf_solid_angle(&ctx, wo, bs.wi);
                assert!((bs.pdf - pdf).abs() < 1e-4 * pdf);
                let w = f * (bs.wi.z.abs() / pdf);
                assert!((bs.weight - w).length() < 1e-4, "{:?} vs {w:?}", bs.weight);
            }
        }
        assert!(n > 64, "{n} samples survived");
    }
}
