//! Analytic spheres: intersection, surface points, bounds and area.
//!
//! The intersection uses the reformulation of Haines, Günther and Akenine-Möller, "Precision
//! Improvements for Ray/Sphere Intersection" (Ray Tracing Gems, ch. 7, 2019): the discriminant
//! is computed from the distance of the centre to the ray line, `r² − |f − (f·d̂)d̂|²`, instead
//! of `b² − 4ac` (which cancels catastrophically for distant spheres), and the roots use the
//! numerically stable `q = −(b + sign(b)√Δ)/2`, `t0 = c/q`, `t1 = q/a` form (Press et al.,
//! Numerical Recipes §5.6), so a ray starting on the surface gets a tiny `t0` and an accurate
//! `t1` rather than a cancelled difference.
//!
//! Hits on spheres carry the spherical coordinates of the hit point in [`Hit::bary`]:
//! `(φ/2π, θ/π)`, which is also Mitsuba's uv. [`Sphere::surface_point`] rebuilds the point from
//! them, which puts it exactly on the sphere (as Mitsuba reprojects sphere hits).

use super::{Hit, Sphere, SurfacePoint};
use crate::math::{Frame, Vec2, Vec3};
use std::f32::consts::PI;

impl Sphere {
    /// Ray parameters of the two intersections of the line `o + t·d` with the sphere, sorted,
    /// or `None` when the line misses. `d` need not be unit.
    #[inline]
    pub fn intersect_line(&self, o: Vec3, d: Vec3) -> Option<(f32, f32)> {
        let f = o - self.center;
        let a = d.length_squared();
        let b = -f.dot(d); // −b/2 of the usual quadratic
        let r2 = self.radius * self.radius;
        // Distance² of the centre to the line, computed without cancellation.
        let l = f + d * (b / a);
        let disc = a * (r2 - l.length_squared());
        if !(disc >= 0.0) {
            return None;
        }
        let c = f.length_squared() - r2;
        let q = b + disc.sqrt().copysign(b);
        if q == 0.0 {
            return None;
        }
        let t0 = c / q;
        let t1 = q / a;
        Some(if t0 <= t1 { (t0, t1) } else { (t1, t0) })
    }

    /// The first intersection with `0 < t < t_max` of the ray `o + t·d`.
    #[inline]
    pub fn intersect(&self, o: Vec3, d: Vec3, t_max: f32) -> Option<f32> {
        let (t0, t1) = self.intersect_line(o, d)?;
        if t0 > 0.0 && t0 < t_max {
            Some(t0)
        } else if t1 > 0.0 && t1 < t_max {
            Some(t1)
        } else {
            None
        }
    }

    /// Mitsuba's uv `(φ/2π, θ/π)` of the direction `w` from the centre (need not be unit).
    #[inline]
    pub fn uv_of_direction(w: Vec3) -> Vec2 {
        let mut phi = w.y.atan2(w.x);
        if phi < 0.0 {
            phi += 2.0 * PI;
        }
        // atan2 keeps θ accurate near the poles, where acos(z) would not.
        let theta = (w.x.hypot(w.y)).atan2(w.z);
        Vec2::new(phi / (2.0 * PI), theta / PI)
    }

    /// The `Hit::bary` payload of a hit at ray parameter `t` along `o + t·d`.
    #[inline]
    pub fn hit_uv(&self, o: Vec3, d: Vec3, t: f32) -> Vec2 {
        Self::uv_of_direction(o + d * t - self.center)
    }

    /// The surface point at Mitsuba uv `(φ/2π, θ/π)`: outward normal (inward when flipped),
    /// shading normal = geometric normal, tangent dp/dφ.
    pub fn surface_point_at(&self, uv: Vec2) -> SurfacePoint {
        let phi = uv.x * (2.0 * PI);
        let theta = uv.y * PI;
        let (sp, cp) = phi.sin_cos();
        let (st, ct) = theta.sin_cos();
        let w = Vec3::new(st * cp, st * sp, ct);
        let p = self.center + w * self.radius;
        let n = if self.flip_normals { -w } else { w };
        let (dpdu, _) = self.uv_derivatives(uv);
        SurfacePoint {
            p,
            ng: n,
            shading: Frame::from_normal_tangent(n, dpdu),
            ns_base: n,
            uv,
        }
    }

    /// dp/du and dp/dv at Mitsuba uv `(φ/2π, θ/π)`: 2πr·(−sin θ sin φ, sin θ cos φ, 0) and
    /// πr·(cos θ cos φ, cos θ sin φ, −sin θ) (Mitsuba's sphere; it too takes (1, 0, 0) for dp/dv
    /// on the axis, where φ is undefined).
    pub fn uv_derivatives(&self, uv: Vec2) -> (Vec3, Vec3) {
        let (sp, cp) = (uv.x * (2.0 * PI)).sin_cos();
        let (st, ct) = (uv.y * PI).sin_cos();
        let dpdu = Vec3::new(-st * sp, st * cp, 0.0) * (2.0 * PI * self.radius);
        let dpdv = if st == 0.0 {
            Vec3::X
        } else {
            Vec3::new(ct * cp, ct * sp, -st) * (PI * self.radius)
        };
        (dpdu, dpdv)
    }

    /// The surface point of a hit on this sphere (see the module docs for `hit.bary`).
    #[inline]
    pub fn surface_point(&self, hit: &Hit) -> SurfacePoint {
        self.surface_point_at(hit.bary)
    }

    /// Axis-aligned bounds (min, max).
    pub fn bounds(&self) -> (Vec3, Vec3) {
        let r = Vec3::splat(self.radius.abs());
        (self.center - r, self.center + r)
    }

    /// Surface area 4πr².
    pub fn area(&self) -> f32 {
        4.0 * PI * self.radius * self.radius
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit() -> Sphere {
        Sphere {
            center: Vec3::new(1.0, 2.0, 3.0),
            radius: 0.5,
            flip_normals: false,
        }
    }

    #[test]
    fn hits_from_outside_inside_and_on_the_surface() {
        let s = unit();
        let o = s.center - Vec3::new(0.0, 0.0, 10.0);
        let t = s.intersect(o, Vec3::Z, 100.0).unwrap();
        assert!((t - 9.5).abs() < 1e-5);
        assert!(s.intersect(o, -Vec3::Z, 100.0).is_none());
        assert!(s.intersect(o, Vec3::Z, 9.0).is_none());
        let t = s.intersect(s.center, Vec3::X, 100.0).unwrap();
        assert!((t - 0.5).abs() < 1e-6);
        // On the surface, going in: the far side at 2r; going out: nothing further away.
        let p = s.center + Vec3::new(0.0, 0.5, 0.0);
        let t = s.intersect(p, -Vec3::Y, 100.0).unwrap();
        assert!((t - 1.0).abs() < 1e-5, "{t}");
        let (t0, t1) = s.intersect_line(p, Vec3::Y).unwrap();
        assert!((t0 + 1.0).abs() < 1e-5 && t1.abs() < 1e-6, "{t0} {t1}");
        // A distant sphere: the naive discriminant cancels, this one does not.
        let far = Sphere {
            center: Vec3::new(0.0, 0.0, 1e5),
            radius: 1.0,
            flip_normals: false,
        };
        let t = far.intersect(Vec3::new(0.0, 0.999, 0.0), Vec3::Z, f32::INFINITY);
        assert!(t.is_some());
        assert!(
            far.intersect(Vec3::new(0.0, 1.001, 0.0), Vec3::Z, f32::INFINITY)
                .is_none()
        );
    }

    #[test]
    fn uv_derivatives_match_finite_differences_of_the_parameterisation() {
        let s = unit();
        let h = 1e-3f32;
        for uv in [
            Vec2::new(0.1, 0.3),
            Vec2::new(0.62, 0.71),
            Vec2::new(0.9, 0.5),
        ] {
            let (du, dv) = s.uv_derivatives(uv);
            let p = |u: f32, v: f32| s.surface_point_at(Vec2::new(u, v)).p;
            let fd_u = (p(uv.x + h, uv.y) - p(uv.x - h, uv.y)) / (2.0 * h);
            let fd_v = (p(uv.x, uv.y + h) - p(uv.x, uv.y - h)) / (2.0 * h);
            // |dp/du| ≤ 2πr ≈ 3.1: f32 positions near 3 differ by ~2e-7 over 2h = 2e-3.
            assert!(
                (du - fd_u).length() < 2e-3 * du.length().max(1.0),
                "{du} vs {fd_u}"
            );
            assert!(
                (dv - fd_v).length() < 2e-3 * dv.length().max(1.0),
                "{dv} vs {fd_v}"
            );
        }
    }

    #[test]
    fn surface_point_round_trips_uv_and_orients_normals() {
        let mut s = unit();
        let d = Vec3::new(-0.3, 0.4, -0.5).normalize();
        let o = s.center - d * 3.0;
        let t = s.intersect(o, d, 10.0).unwrap();
        let hit = Hit {
            t,
            shape: 0,
            prim: 0,
            bary: s.hit_uv(o, d, t),
        };
        let sp = s.surface_point(&hit);
        assert!((sp.p - o - d * t).length() < 1e-5);
        assert!((sp.ng - (sp.p - s.center) / s.radius).length() < 1e-5);
        assert!(sp.ng.dot(d) < 0.0);
        assert!(sp.shading.s.z.abs() < 1e-6, "dp/dφ is horizontal");
        s.flip_normals = true;
        let sp2 = s.surface_point(&hit);
        assert_eq!(sp2.ng, -sp.ng);
        assert!((s.area() - PI).abs() < 1e-6);
    }
}
