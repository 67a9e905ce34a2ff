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

/// Offsets a surface point along its geometric normal, towards the side of `dir`, far enough that
/// a ray leaving it cannot hit the surface it starts on.
///
/// The distance is `2⁻¹⁵·(1 + max|pᵢ|)`, the same for every coordinate. Per-coordinate rules
/// (Wächter and Binder, "A Fast and Robust Method for Avoiding Self-Intersection", Ray Tracing
/// Gems ch. 6, which this replaced) bound how well each coordinate of `p` is represented, but
/// the watertight triangle test (Woop, Benthin, Wald 2013) mixes coordinates: it shears the
/// vertices, relative to the origin, by the ray's slopes, so its rounding reaches a few
/// ε·max|v − o| in every projected coordinate (ε = 2⁻²⁴). On a 400 × 400 ground plane through
/// the origin, a point at (13.6, 0, 335.8) got 1.5·10⁻⁵ in y from the per-coordinate rule:
/// 1.4% of the rays spawned there found the ground again at t ≈ 2·10⁻⁵. Mitsuba 3 likewise
/// offsets by (1 + max|pᵢ|) times a constant. The constant is a compromise, measured (the
/// accel tests' `rays_spawned_from_large_planes_never_hit_them_again`): 2⁻¹⁶ lets 3 of 20 000
/// rays from within 4 units of that ground's centre hit it again, and a larger offset biases MIS
/// where a ray leaves nearly tangent to a curved surface (it starts off the surface, so it
/// meets the surface elsewhere than the direction's light-sampling density assumes): 2⁻¹³ made
/// the unit furnace sphere 2·10⁻⁴ too dark (the analytic test). No rule of `p` alone is safe for
/// every scene: near the centre of that ground the margin is below 2× (2⁻¹⁶ fails there), and a
/// plane larger still around a point near the origin would need the hit triangle's extent.
#[inline]
pub fn offset_ray_origin(p: Vec3, ng: Vec3, dir: Vec3) -> Vec3 {
    let n = if ng.dot(dir) < 0.0 { -ng } else { ng };
    p + n * (OFFSET_RELATIVE * (1.0 + p.abs().max_element()))
}

/// The offset of [`offset_ray_origin`] per unit of (1 + the largest coordinate's magnitude).
const OFFSET_RELATIVE: f32 = 1.0 / 32768.0;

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
