//! Vectors, colours, rays and orthonormal frames.
//!
//! Conventions: directions are unit `Vec3`s pointing *away* from the surface; a `Frame` maps
//! world-space vectors to a local shading space where the normal is +z (`to_local`) and back
//! (`to_world`). Colours are linear RGB (`Rgb`), the RGB mode of Mitsuba 3.

pub use glam::{Mat3, Mat4, Vec2, Vec3, Vec4};

/// Linear RGB radiometric quantity (radiance, power, reflectance… the name of the variable says
/// which).
pub type Rgb = Vec3;

/// Luminance of linear sRGB/Rec.709 primaries, used for every scalar threshold on a colour.
#[inline]
pub fn luminance(c: Rgb) -> f32 {
    0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z
}

/// True when every component is finite.
#[inline]
pub fn is_finite_rgb(c: Rgb) -> bool {
    c.is_finite()
}

/// A ray: origin and unit direction (world space unless named otherwise).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    pub origin: Vec3,
    pub dir: Vec3,
}

impl Ray {
    pub fn new(origin: Vec3, dir: Vec3) -> Self {
        Self { origin, dir }
    }
    /// The point at parameter `t`.
    #[inline]
    pub fn at(&self, t: f32) -> Vec3 {
        self.origin + self.dir * t
    }
}

/// An orthonormal basis `(s, t, n)`; local coordinates have the normal `n` as +z.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    pub s: Vec3,
    pub t: Vec3,
    pub n: Vec3,
}

impl Frame {
    /// A frame around unit normal `n` with an arbitrary but continuous tangent (Duff et al. 2017,
    /// "Building an Orthonormal Basis, Revisited").
    pub fn from_normal(n: Vec3) -> Self {
        let sign = 1.0f32.copysign(n.z);
        let a = -1.0 / (sign + n.z);
        let b = n.x * n.y * a;
        let s = Vec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x);
        let t = Vec3::new(b, sign + n.y * n.y * a, -n.y);
        Self { s, t, n }
    }

    /// A frame around unit normal `n` whose first axis follows `tangent` (Gram–Schmidt); falls back
    /// to [`Frame::from_normal`] when the tangent is degenerate or parallel to `n`.
    pub fn from_normal_tangent(n: Vec3, tangent: Vec3) -> Self {
        let s = tangent - n * n.dot(tangent);
        let len2 = s.length_squared();
        if !(len2 > 1e-12) || !len2.is_finite() {
            return Self::from_normal(n);
        }
        let s = s / len2.sqrt();
        Self {
            s,
            t: n.cross(s),
            n,
        }
    }

    #[inline]
    pub fn to_local(&self, v_world: Vec3) -> Vec3 {
        Vec3::new(
            v_world.dot(self.s),
            v_world.dot(self.t),
            v_world.dot(self.n),
        )
    }

    #[inline]
    pub fn to_world(&self, v_local: Vec3) -> Vec3 {
        self.s * v_local.x + self.t * v_local.y + self.n * v_local.z
    }
}

/// Reflection of `w` about the unit vector `n` (both pointing away from the surface).
#[inline]
pub fn reflect(w: Vec3, n: Vec3) -> Vec3 {
    2.0 * w.dot(n) * n - w
}

/// Offsets a surface point along its geometric normal far enough that a ray leaving it towards
/// the side of `dir` cannot hit the surface it starts on: the integer-ULP scheme of Wächter and
/// Binder ("A Fast and Robust Method for Avoiding Self-Intersection", Ray Tracing Gems, ch. 6),
/// which bounds how well each coordinate of `p` is represented, plus `2⁻²⁰·max|pᵢ|` along the
/// normal for what it misses: the watertight triangle test (Woop, Benthin, Wald 2013) shears
/// the vertices, relative to the origin, by the ray's slopes, so its rounding reaches a few
/// ε·max|v − o| in every projected coordinate (ε = 2⁻²⁴), also in one that is near 0 where
/// the per-coordinate rule moves only 1.5·10⁻⁵. On scenes/sunsky's 400 × 400 ground through
/// the origin (a point at (13.6, 0, 335.8): 1.5·10⁻⁵ in y against rounding of ~10⁻⁴) 1.4% of
/// the spawned rays found the ground again at t ≈ 2·10⁻⁵, and the BVH hid some of them
/// depending on its tree.
///
/// The added term is kept small because offsets bias MIS: a ray starts off its vertex, so the
/// direction from vertex to vertex, from which other strategies recompute its density, is not
/// the sampled one (at grazing angles by h/(t cos θ)). An isotropic 2⁻¹⁵·(1 + max|pᵢ|) instead
/// (Mitsuba 3's form) put 89 of cornell-box's 6 852 MIS estimates beyond 1% of their recomputed
/// densities (the MIS test allows 1%; this form: 25, the per-coordinate rule alone 17), and 2⁻¹³ made the unit furnace sphere
/// 2·10⁻⁴ too dark. Left uncovered: points near the origin of a plane hundreds of units across
/// (within a few units of sunsky's ground centre, a few in 10⁴ rays hit it again), which would
/// need the hit triangle's extent carried with the surface point.
#[inline]
pub fn offset_ray_origin(p: Vec3, ng: Vec3, dir: Vec3) -> Vec3 {
    let n = if ng.dot(dir) < 0.0 { -ng } else { ng };
    let cross_coordinate = n * (OFFSET_OF_LARGEST * p.abs().max_element());
    #[cfg(target_arch = "x86_64")]
    {
        offset_along_sse2(p, n) + cross_coordinate
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        offset_along_scalar(p, n) + cross_coordinate
    }
}

/// The offset along the normal per unit of the largest coordinate's magnitude.
const OFFSET_OF_LARGEST: f32 = 1.0 / 1_048_576.0;
const OFFSET_ORIGIN: f32 = 1.0 / 32.0;
const OFFSET_FLOAT_SCALE: f32 = 1.0 / 65536.0;
const OFFSET_INT_SCALE: f32 = 256.0;

/// [`offset_ray_origin`] along the already side-chosen normal `n`, one coordinate at a time.
#[cfg_attr(target_arch = "x86_64", allow(dead_code))]
fn offset_along_scalar(p: Vec3, n: Vec3) -> Vec3 {
    let comp = |p: f32, n: f32| -> f32 {
        let of = (OFFSET_INT_SCALE * n) as i32;
        let bits = p.to_bits() as i32;
        let moved = f32::from_bits(bits.wrapping_add(if p < 0.0 { -of } else { of }) as u32);
        if p.abs() < OFFSET_ORIGIN {
            p + OFFSET_FLOAT_SCALE * n
        } else {
            moved
        }
    };
    Vec3::new(comp(p.x, n.x), comp(p.y, n.y), comp(p.z, n.z))
}

/// The same operations on the three coordinates at once (SSE2, part of every x86-64): ~20
/// instructions instead of ~90, and this runs twice per shadow ray. Bit-identical to the scalar
/// form for unit (or zero) normals, where `256 n` is in range of the truncating conversion; a
/// NaN normal component gives offset 0 there as `as i32` does.
#[cfg(target_arch = "x86_64")]
#[inline]
fn offset_along_sse2(p: Vec3, n: Vec3) -> Vec3 {
    use std::arch::x86_64::*;
    // SAFETY: SSE2 is part of the x86-64 baseline; only register arithmetic, no memory access.
    unsafe {
        let pv: __m128 = glam::Vec3A::from(p).into();
        let nv: __m128 = glam::Vec3A::from(n).into();
        let scaled = _mm_mul_ps(_mm_set1_ps(OFFSET_INT_SCALE), nv);
        let scaled = _mm_and_ps(scaled, _mm_cmpeq_ps(scaled, scaled));
        let scaled = _mm_min_ps(
            _mm_max_ps(scaled, _mm_set1_ps(-16_777_216.0)),
            _mm_set1_ps(16_777_216.0),
        );
        let of = _mm_cvttps_epi32(scaled);
        // Negate the offset where p < 0: (of ^ m) − m with m all ones there.
        let neg = _mm_castps_si128(_mm_cmplt_ps(pv, _mm_setzero_ps()));
        let of = _mm_sub_epi32(_mm_xor_si128(of, neg), neg);
        let moved = _mm_castsi128_ps(_mm_add_epi32(_mm_castps_si128(pv), of));
        let abs = _mm_andnot_ps(_mm_set1_ps(-0.0), pv);
        let near_origin = _mm_cmplt_ps(abs, _mm_set1_ps(OFFSET_ORIGIN));
        let nudged = _mm_add_ps(pv, _mm_mul_ps(_mm_set1_ps(OFFSET_FLOAT_SCALE), nv));
        let out = _mm_or_ps(
            _mm_and_ps(near_origin, nudged),
            _mm_andnot_ps(near_origin, moved),
        );
        Vec3::from(glam::Vec3A::from(out))
    }
}

/// A ray leaving surface point `p` (geometric normal `ng`) in direction `dir`.
#[inline]
pub fn spawn_ray(p: Vec3, ng: Vec3, dir: Vec3) -> Ray {
    Ray::new(offset_ray_origin(p, ng, dir), dir)
}

/// The shadow segment between two surface points, each offset off its own surface; returns the
/// ray and the distance to test for occlusion.
#[inline]
pub fn spawn_segment(p_from: Vec3, ng_from: Vec3, p_to: Vec3, ng_to: Vec3) -> (Ray, f32) {
    let d = p_to - p_from;
    let o = offset_ray_origin(p_from, ng_from, d);
    let target = offset_ray_origin(p_to, ng_to, -d);
    let seg = target - o;
    let len = seg.length();
    // Stop a little short so the target surface itself never counts as an occluder.
    (Ray::new(o, seg / len), len * (1.0 - 1e-4))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_is_orthonormal_and_round_trips() {
        for n in [
            Vec3::Z,
            -Vec3::Z,
            Vec3::new(0.3, -0.4, 0.866).normalize(),
            Vec3::new(-1.0, 1e-7, -1e-7).normalize(),
        ] {
            let f = Frame::from_normal(n);
            assert!((f.s.length() - 1.0).abs() < 1e-5);
            assert!((f.t.length() - 1.0).abs() < 1e-5);
            assert!(f.s.dot(f.t).abs() < 1e-5 && f.s.dot(n).abs() < 1e-5);
            assert!((f.s.cross(f.t) - n).length() < 1e-5, "right-handed");
            let v = Vec3::new(0.2, -0.7, 0.4);
            assert!((f.to_world(f.to_local(v)) - v).length() < 1e-5);
        }
    }

    #[test]
    #[cfg(target_arch = "x86_64")]
    fn simd_offset_is_bitwise_the_scalar_offset() {
        // Coordinates on both sides of the near-origin threshold, signed zeros, large and tiny
        // magnitudes, with unit normals of every direction and the zero normal.
        let mut rng = crate::sampling::Pcg32::new(7, 3);
        for k in 0..20_000 {
            let coord = |rng: &mut crate::sampling::Pcg32| {
                let mag = 10f32.powf(rng.next_f32() * 12.0 - 6.0);
                let v = if rng.next_f32() < 0.5 { -mag } else { mag };
                match k % 5 {
                    0 => v * 1e-3,
                    1 => OFFSET_ORIGIN.next_down().copysign(v),
                    2 if rng.next_f32() < 0.3 => -0.0,
                    _ => v,
                }
            };
            let p = Vec3::new(coord(&mut rng), coord(&mut rng), coord(&mut rng));
            let n = if k % 97 == 0 {
                Vec3::ZERO
            } else {
                Vec3::new(
                    rng.next_f32() - 0.5,
                    rng.next_f32() - 0.5,
                    rng.next_f32() - 0.5,
                )
                .normalize()
            };
            let (a, b) = (offset_along_sse2(p, n), offset_along_scalar(p, n));
            assert_eq!(
                [a.x.to_bits(), a.y.to_bits(), a.z.to_bits()],
                [b.x.to_bits(), b.y.to_bits(), b.z.to_bits()],
                "p = {p:?}, n = {n:?}"
            );
        }
    }

    #[test]
    fn offset_moves_to_the_requested_side() {
        for p in [
            Vec3::ZERO,
            Vec3::new(1e4, -3e3, 0.5),
            Vec3::new(-0.01, 2.0, 1e-8),
        ] {
            let n = Vec3::new(0.0, 1.0, 0.0);
            let up = offset_ray_origin(p, n, n);
            let down = offset_ray_origin(p, n, -n);
            assert!(up.y > p.y && down.y < p.y, "{p:?}: {up:?} {down:?}");
        }
    }
}
