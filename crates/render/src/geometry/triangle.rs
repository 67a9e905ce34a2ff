//! Triangle meshes: surface points from hits, bounds and area, and the watertight ray/triangle
//! test.
//!
//! The intersection follows Woop, Benthin and Wald, "Watertight Ray/Triangle Intersection", JCGT
//! 2(1), 2013: the ray is made the +z axis of a sheared space (the dominant direction axis
//! becomes z, chosen so the winding is preserved), the vertices are projected into that space
//! once per vertex, and the three 2D edge functions decide inclusion. Because every vertex is
//! projected by the same operations and an edge function shared by two triangles is computed
//! from the same two projected vertices (`a·b − c·d` versus `c·d − a·b`, exactly negated in IEEE
//! arithmetic), a ray through a shared edge or vertex hits at least one of the triangles. Edge
//! functions that evaluate to exactly zero are recomputed in double precision (section 3 of the
//! paper).

use super::{Hit, SurfacePoint, TriangleMesh};
use crate::math::{Frame, Vec2, Vec3, Vec4};
use glam::Vec3A;

/// Per-ray data of the watertight test: the origin, the axis permutation that makes the ray's
/// dominant axis z, and the shear that maps the ray to +z.
#[derive(Clone, Copy, Debug)]
pub struct WatertightRay {
    /// Ray origin.
    pub origin: Vec3A,
    /// `[kx, ky, kz]`: kz the dominant direction axis, kx and ky swapped when `dir[kz] < 0` so
    /// the winding is kept.
    axes: [usize; 3],
    /// `(Sx, Sy, Sz)`: the sheared vertex `a` is `(a[kx] − Sx·a[kz], a[ky] − Sy·a[kz], Sz·a[kz])`.
    shear: [f32; 3],
}

impl WatertightRay {
    /// Precomputes the shear for a ray (`dir` need not be unit; `t` is then in units of `dir`).
    #[inline]
    pub fn new(origin: Vec3, dir: Vec3) -> Self {
        let ad = dir.abs();
        let kz = if ad.x > ad.y {
            if ad.x > ad.z { 0 } else { 2 }
        } else if ad.y > ad.z {
            1
        } else {
            2
        };
        let mut kx = (kz + 1) % 3;
        let mut ky = (kx + 1) % 3;
        if dir[kz] < 0.0 {
            std::mem::swap(&mut kx, &mut ky);
        }
        let sz = 1.0 / dir[kz];
        Self {
            origin: Vec3A::from(origin),
            axes: [kx, ky, kz],
            shear: [dir[kx] * sz, dir[ky] * sz, sz],
        }
    }

    /// Projects a vertex (relative to the origin) into the sheared ray space: three
    /// multiplications and two subtractions, the paper's form (a full 3×3 product with the
    /// shear's zeros and ones gives the same values, but costs three times the arithmetic).
    #[inline(always)]
    fn project(&self, p: Vec3A) -> Vec3A {
        let a = p - self.origin;
        let [kx, ky, kz] = self.axes;
        let [sx, sy, sz] = self.shear;
        let az = a[kz];
        Vec3A::new(a[kx] - sx * az, a[ky] - sy * az, sz * az)
    }
}

/// Watertight ray/triangle test. Returns `(t, (b1, b2))` for a hit with `0 < t < t_max`; never
/// hits degenerate (zero-area) or non-finite triangles. Both faces are hit.
#[inline(always)]
pub fn intersect_triangle(
    ray: &WatertightRay,
    p0: Vec3A,
    p1: Vec3A,
    p2: Vec3A,
    t_max: f32,
) -> Option<(f32, Vec2)> {
    let a = ray.project(p0);
    let b = ray.project(p1);
    let c = ray.project(p2);
    let mut u = c.x * b.y - c.y * b.x;
    let mut v = a.x * c.y - a.y * c.x;
    let mut w = b.x * a.y - b.y * a.x;
    if u == 0.0 || v == 0.0 || w == 0.0 {
        let (ax, ay, bx, by, cx, cy) = (
            a.x as f64, a.y as f64, b.x as f64, b.y as f64, c.x as f64, c.y as f64,
        );
        u = (cx * by - cy * bx) as f32;
        v = (ax * cy - ay * cx) as f32;
        w = (bx * ay - by * ax) as f32;
    }
    if (u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0) {
        return None;
    }
    let det = u + v + w;
    if det == 0.0 {
        return None;
    }
    let t_scaled = u * a.z + v * b.z + w * c.z;
    let rcp = 1.0 / det;
    let t = t_scaled * rcp;
    // Written so that NaN fails.
    if t > 0.0 && t < t_max {
        Some((t, Vec2::new(v * rcp, w * rcp)))
    } else {
        None
    }
}

/// Four triangles' vertices in structure-of-arrays form, `v[vertex][axis]` holding the four
/// triangles' coordinates in its lanes: the leaf layout of [`crate::accel::bvh::Bvh`], tested
/// against one ray at once by [`intersect_triangle4`]. Unused lanes hold NaN vertices, which
/// never hit.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(16))]
pub struct Triangle4 {
    pub v: [[Vec4; 3]; 3],
}

impl Triangle4 {
    /// Packs up to four triangles; missing lanes get NaN vertices.
    pub fn pack(tris: &[[Vec3A; 3]]) -> Self {
        debug_assert!(tris.len() <= 4);
        let mut v = [[Vec4::splat(f32::NAN); 3]; 3];
        for (lane, t) in tris.iter().enumerate() {
            for (k, p) in t.iter().enumerate() {
                for axis in 0..3 {
                    v[k][axis][lane] = p[axis];
                }
            }
        }
        Self { v }
    }
}

/// [`WatertightRay`] with its origin and shear broadcast to four lanes.
#[derive(Clone, Copy, Debug)]
pub struct WatertightRay4 {
    /// The origin's coordinates in the ray's axis order `[kx, ky, kz]`, each in all lanes.
    origin: [Vec4; 3],
    axes: [usize; 3],
    /// `Sx`, `Sy`, `Sz` in all lanes.
    shear: [Vec4; 3],
}

impl WatertightRay4 {
    #[inline]
    pub fn new(ray: &WatertightRay) -> Self {
        let [kx, ky, kz] = ray.axes;
        let o = ray.origin;
        Self {
            origin: [Vec4::splat(o[kx]), Vec4::splat(o[ky]), Vec4::splat(o[kz])],
            axes: ray.axes,
            shear: ray.shear.map(Vec4::splat),
        }
    }

    /// [`WatertightRay::project`] lane by lane, with the same operations in the same order.
    #[inline(always)]
    fn project(&self, p: &[Vec4; 3]) -> [Vec4; 3] {
        let [kx, ky, kz] = self.axes;
        let az = p[kz] - self.origin[2];
        let [sx, sy, sz] = self.shear;
        [
            (p[kx] - self.origin[0]) - sx * az,
            (p[ky] - self.origin[1]) - sy * az,
            sz * az,
        ]
    }
}

/// [`intersect_triangle`] for four triangles at once: returns the mask of lanes hit with
/// `0 < t < t_max` (bit i for lane i), and per lane `t`, `b1` and `b2` (meaningful where the
/// mask is set). Every lane computes exactly what the scalar test computes for its triangle,
/// operation for operation (4-lane SIMD multiplies, adds and an IEEE division, no fused
/// multiply-add, the double-precision retry for lanes with an edge function of exactly zero),
/// so hits, distances and barycentrics are bit-identical to the scalar test's.
#[inline(always)]
pub fn intersect_triangle4(
    ray: &WatertightRay4,
    tri: &Triangle4,
    t_max: f32,
) -> (u32, Vec4, Vec4, Vec4) {
    let a = ray.project(&tri.v[0]);
    let b = ray.project(&tri.v[1]);
    let c = ray.project(&tri.v[2]);
    let mut u = c[0] * b[1] - c[1] * b[0];
    let mut v = a[0] * c[1] - a[1] * c[0];
    let mut w = b[0] * a[1] - b[1] * a[0];
    let zero = u.cmpeq(Vec4::ZERO) | v.cmpeq(Vec4::ZERO) | w.cmpeq(Vec4::ZERO);
    if zero.any() {
        let (mut ua, mut va, mut wa) = (u.to_array(), v.to_array(), w.to_array());
        let lane = |x: Vec4, i: usize| x[i] as f64;
        let mut m = zero.bitmask();
        while m != 0 {
            let i = m.trailing_zeros() as usize;
            m &= m - 1;
            let (ax, ay, bx, by, cx, cy) = (
                lane(a[0], i),
                lane(a[1], i),
                lane(b[0], i),
                lane(b[1], i),
                lane(c[0], i),
                lane(c[1], i),
            );
            ua[i] = (cx * by - cy * bx) as f32;
            va[i] = (ax * cy - ay * cx) as f32;
            wa[i] = (bx * ay - by * ax) as f32;
        }
        (u, v, w) = (Vec4::from(ua), Vec4::from(va), Vec4::from(wa));
    }
    let z = Vec4::ZERO;
    let negative = u.cmplt(z) | v.cmplt(z) | w.cmplt(z);
    let positive = u.cmpgt(z) | v.cmpgt(z) | w.cmpgt(z);
    let det = u + v + w;
    let t_scaled = u * a[2] + v * b[2] + w * c[2];
    // Lanes with det = 0 divide by zero here; the mask drops them, as the scalar test returns
    // before its division.
    let rcp = Vec4::ONE / det;
    let t = t_scaled * rcp;
    let hit = !(negative & positive) & det.cmpne(z) & t.cmpgt(z) & t.cmplt(Vec4::splat(t_max));
    (hit.bitmask(), t, v * rcp, w * rcp)
}

impl TriangleMesh {
    /// The three vertex positions of triangle `i`.
    #[inline]
    pub fn triangle(&self, i: usize) -> [Vec3; 3] {
        let [a, b, c] = self.indices[i];
        [
            self.positions[a as usize],
            self.positions[b as usize],
            self.positions[c as usize],
        ]
    }

    /// Area of triangle `i` (0 for degenerate or non-finite triangles).
    pub fn triangle_area(&self, i: usize) -> f32 {
        let [p0, p1, p2] = self.triangle(i);
        let a = 0.5 * (p1 - p0).cross(p2 - p0).length();
        if a.is_finite() { a } else { 0.0 }
    }

    /// Total area of the mesh (sum in double precision).
    pub fn area(&self) -> f32 {
        (0..self.indices.len())
            .map(|i| self.triangle_area(i) as f64)
            .sum::<f64>() as f32
    }

    /// Bounds of the referenced, finite vertices (min, max); an empty box (min > max) when none.
    pub fn bounds(&self) -> (Vec3, Vec3) {
        let mut lo = Vec3::splat(f32::INFINITY);
        let mut hi = Vec3::splat(f32::NEG_INFINITY);
        for tri in &self.indices {
            for &i in tri {
                let p = self.positions[i as usize];
                if p.is_finite() {
                    lo = lo.min(p);
                    hi = hi.max(p);
                }
            }
        }
        (lo, hi)
    }

    /// Geometric normal of triangle `i` as Mitsuba defines it (flip-aware); zero when degenerate.
    pub fn geometric_normal(&self, i: usize) -> Vec3 {
        let [p0, p1, p2] = self.triangle(i);
        let n = (p1 - p0).cross(p2 - p0).normalize_or_zero();
        if self.flip_normals { -n } else { n }
    }

    /// Position, geometric normal (unit, flip-aware, +z for a degenerate triangle) and
    /// interpolated uv at barycentrics `bary = (b1, b2)` of triangle `prim`: the part of
    /// [`Self::surface_point_at`] that emitter sampling needs, without the shading normal and
    /// frame (two square roots and a division fewer per light sample). Same operations in the same
    /// order as there, so the values are bit-identical.
    #[inline]
    pub fn position_at(&self, prim: usize, bary: Vec2) -> (Vec3, Vec3, Vec2) {
        let [i0, i1, i2] = self.indices[prim].map(|i| i as usize);
        let (p, ng, b0) = self.point_and_normal(i0, i1, i2, bary);
        let uv = self.interpolate_uv(i0, i1, i2, b0, bary);
        (p, if self.flip_normals { -ng } else { ng }, uv)
    }

    /// Position and interpolated uv at barycentrics `bary` of triangle `prim`: what
    /// [`Self::position_at`] gives without the normal, for samplers that keep the normals of
    /// their triangles ([`super::sampling::ShapeSampler`]).
    #[inline]
    pub fn point_and_uv_at(&self, prim: usize, bary: Vec2) -> (Vec3, Vec2) {
        let [i0, i1, i2] = self.indices[prim].map(|i| i as usize);
        let (p, b0) = self.barycentric_point(i0, i1, i2, bary);
        (p, self.interpolate_uv(i0, i1, i2, b0, bary))
    }

    /// `p0·b0 + p1·b1 + p2·b2` and `b0 = 1 − b1 − b2`.
    #[inline(always)]
    fn barycentric_point(&self, i0: usize, i1: usize, i2: usize, bary: Vec2) -> (Vec3, f32) {
        let (p0, p1, p2) = (self.positions[i0], self.positions[i1], self.positions[i2]);
        let (b1, b2) = (bary.x, bary.y);
        let b0 = 1.0 - b1 - b2;
        (p0 * b0 + p1 * b1 + p2 * b2, b0)
    }

    /// Barycentric position, unflipped unit geometric normal (+z when degenerate) and `b0`.
    #[inline(always)]
    fn point_and_normal(&self, i0: usize, i1: usize, i2: usize, bary: Vec2) -> (Vec3, Vec3, f32) {
        let (p, b0) = self.barycentric_point(i0, i1, i2, bary);
        let (p0, p1, p2) = (self.positions[i0], self.positions[i1], self.positions[i2]);
        let mut ng = (p1 - p0).cross(p2 - p0).normalize_or_zero();
        if ng == Vec3::ZERO {
            ng = Vec3::Z;
        }
        (p, ng, b0)
    }

    /// Interpolated texture coordinates, or the barycentrics when the mesh has none.
    #[inline(always)]
    fn interpolate_uv(&self, i0: usize, i1: usize, i2: usize, b0: f32, bary: Vec2) -> Vec2 {
        if self.uvs.is_empty() {
            bary
        } else {
            let (t0, t1, t2) = (self.uvs[i0], self.uvs[i1], self.uvs[i2]);
            t0 * b0 + t1 * bary.x + t2 * bary.y
        }
    }

    /// The surface point at barycentrics `bary = (b1, b2)` of triangle `prim` (Mitsuba's
    /// conventions, see the module docs of [`super`]).
    #[inline]
    pub fn surface_point_at(&self, prim: usize, bary: Vec2) -> SurfacePoint {
        let [i0, i1, i2] = self.indices[prim].map(|i| i as usize);
        let (p, mut ng, b0) = self.point_and_normal(i0, i1, i2, bary);
        let (b1, b2) = (bary.x, bary.y);
        let mut ns = ng;
        if !self.normals.is_empty() {
            let n = (self.normals[i0] * b0 + self.normals[i1] * b1 + self.normals[i2] * b2)
                .normalize_or_zero();
            if n != Vec3::ZERO {
                ns = n;
            }
        }
        if self.flip_normals {
            ng = -ng;
            ns = -ns;
        }
        let (dpdu, _) = self.uv_derivatives(prim);
        let uv = self.interpolate_uv(i0, i1, i2, b0, bary);
        SurfacePoint {
            p,
            ng,
            shading: Frame::from_normal_tangent(ns, dpdu),
            ns_base: ns,
            uv,
        }
    }

    /// dp/du and dp/dv of triangle `prim` (constant over it): from its texture coordinates
    /// (Mitsuba's `Mesh::compute_surface_interaction`), or the edges p1 − p0 and p2 − p0 when the
    /// mesh has no uvs (uv is then the barycentric (b1, b2), so these are its derivatives too).
    /// A degenerate uv parameterisation keeps an edge for each (Mitsuba takes an arbitrary basis
    /// around the normal there). Inlined so that `surface_point_at`, which keeps only dp/du,
    /// shares its loads and drops the dp/dv arithmetic (`always`: left to itself the compiler
    /// kept it a call, ~170 instructions per hit).
    #[inline(always)]
    pub fn uv_derivatives(&self, prim: usize) -> (Vec3, Vec3) {
        let [i0, i1, i2] = self.indices[prim].map(|i| i as usize);
        let (p0, p1, p2) = (self.positions[i0], self.positions[i1], self.positions[i2]);
        let dp1 = p1 - p0;
        let dp2 = p2 - p0;
        let (mut dpdu, mut dpdv) = (dp1, dp2);
        if !self.uvs.is_empty() {
            let (t0, t1, t2) = (self.uvs[i0], self.uvs[i1], self.uvs[i2]);
            let duv1 = t1 - t0;
            let duv2 = t2 - t0;
            let det = duv1.x * duv2.y - duv1.y * duv2.x;
            if det != 0.0 {
                let du = (dp1 * duv2.y - dp2 * duv1.y) / det;
                let dv = (dp2 * duv1.x - dp1 * duv2.x) / det;
                if du.is_finite() && du.length_squared() > 0.0 {
                    dpdu = du;
                }
                if dv.is_finite() && dv.length_squared() > 0.0 {
                    dpdv = dv;
                }
            }
        }
        (dpdu, dpdv)
    }

    /// The surface point of a hit on this mesh.
    #[inline]
    pub fn surface_point(&self, hit: &Hit) -> SurfacePoint {
        self.surface_point_at(hit.prim as usize, hit.bary)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ray(o: Vec3, d: Vec3) -> WatertightRay {
        WatertightRay::new(o, d)
    }

    #[test]
    fn hits_inside_misses_outside_both_faces() {
        let (p0, p1, p2) = (
            Vec3A::new(0.0, 0.0, 0.0),
            Vec3A::new(1.0, 0.0, 0.0),
            Vec3A::new(0.0, 1.0, 0.0),
        );
        let r = ray(Vec3::new(0.25, 0.5, 2.0), -Vec3::Z);
        let (t, b) = intersect_triangle(&r, p0, p1, p2, 10.0).unwrap();
        assert!((t - 2.0).abs() < 1e-6 && (b - Vec2::new(0.25, 0.5)).length() < 1e-6);
        let r = ray(Vec3::new(0.25, 0.5, -2.0), Vec3::Z);
        assert!(
            intersect_triangle(&r, p0, p1, p2, 10.0).is_some(),
            "back face"
        );
        assert!(intersect_triangle(&r, p0, p1, p2, 1.5).is_none(), "t_max");
        let r = ray(Vec3::new(0.75, 0.5, 2.0), -Vec3::Z);
        assert!(intersect_triangle(&r, p0, p1, p2, 10.0).is_none());
        let r = ray(Vec3::new(0.25, 0.5, 2.0), Vec3::Z);
        assert!(intersect_triangle(&r, p0, p1, p2, 10.0).is_none(), "behind");
    }

    #[test]
    fn degenerate_and_nan_triangles_never_hit() {
        let r = ray(Vec3::new(0.1, 0.1, 1.0), -Vec3::Z);
        let z = Vec3A::ZERO;
        let x = Vec3A::X;
        assert!(intersect_triangle(&r, z, x, x * 2.0, 10.0).is_none());
        assert!(intersect_triangle(&r, z, z, z, 10.0).is_none());
        let nan = Vec3A::splat(f32::NAN);
        assert!(intersect_triangle(&r, z, x, nan, 10.0).is_none());
        assert!(intersect_triangle(&r, nan, nan, nan, 10.0).is_none());
    }

    #[test]
    fn uv_derivatives_are_those_of_the_uv_parameterisation() {
        // p is affine in uv on a triangle: p(uv_k) = p_k for each vertex determines dp/du, dp/dv.
        let mut mesh = TriangleMesh {
            positions: vec![
                Vec3::new(0.0, 0.0, 1.0),
                Vec3::new(2.0, 0.5, 0.0),
                Vec3::new(-0.5, 1.5, 0.3),
            ],
            uvs: vec![
                Vec2::new(0.1, 0.2),
                Vec2::new(0.9, 0.3),
                Vec2::new(0.3, 0.8),
            ],
            indices: vec![[0, 1, 2]],
            ..Default::default()
        };
        let (du, dv) = mesh.uv_derivatives(0);
        let p = &mesh.positions;
        for k in 1..3 {
            let duv = mesh.uvs[k] - mesh.uvs[0];
            let want = p[k] - p[0];
            assert!(
                (du * duv.x + dv * duv.y - want).length() < 1e-5,
                "vertex {k}"
            );
        }
        // Without uvs the parameterisation is barycentric: the edges.
        mesh.uvs.clear();
        assert_eq!(mesh.uv_derivatives(0), (p[1] - p[0], p[2] - p[0]));
    }

    #[test]
    fn surface_point_follows_mitsuba_conventions() {
        let mut mesh = TriangleMesh {
            positions: vec![
                Vec3::ZERO,
                Vec3::new(2.0, 0.0, 0.0),
                Vec3::new(0.0, 2.0, 0.0),
            ],
            indices: vec![[0, 1, 2]],
            ..Default::default()
        };
        let sp = mesh.surface_point_at(0, Vec2::new(0.25, 0.5));
        assert!((sp.p - Vec3::new(0.5, 1.0, 0.0)).length() < 1e-6);
        assert_eq!(sp.ng, Vec3::Z);
        assert_eq!(sp.uv, Vec2::new(0.25, 0.5));
        assert!((sp.shading.s - Vec3::X).length() < 1e-6);
        mesh.flip_normals = true;
        mesh.normals = vec![Vec3::Z, Vec3::Z, Vec3::new(0.0, 1.0, 1.0).normalize()];
        mesh.uvs = vec![Vec2::ZERO, Vec2::new(0.0, 1.0), Vec2::new(1.0, 0.0)];
        let sp = mesh.surface_point_at(0, Vec2::new(0.0, 1.0));
        assert_eq!(sp.ng, -Vec3::Z);
        assert!((sp.shading.n + Vec3::new(0.0, 1.0, 1.0).normalize()).length() < 1e-6);
        assert_eq!(sp.uv, Vec2::new(1.0, 0.0));
        // u runs along p2 − p0 (= +y) here, projected onto the shading plane.
        assert!(sp.shading.s.y > 0.7 && sp.shading.s.dot(sp.shading.n).abs() < 1e-6);
        assert!((mesh.area() - 2.0).abs() < 1e-6);
        assert_eq!(mesh.bounds(), (Vec3::ZERO, Vec3::new(2.0, 2.0, 0.0)));
    }

    #[test]
    fn position_at_is_bitwise_the_surface_points_position_normal_and_uv() {
        // Irregular vertices and uvs so rounding differences between two formulas would show.
        let mut mesh = TriangleMesh {
            positions: vec![
                Vec3::new(0.1, -0.3, 1.7),
                Vec3::new(2.3, 0.45, -0.2),
                Vec3::new(-0.55, 1.9, 0.35),
                Vec3::new(1.0, 1.0, 1.0),
            ],
            uvs: vec![
                Vec2::new(0.13, 0.21),
                Vec2::new(0.91, 0.37),
                Vec2::new(0.29, 0.83),
                Vec2::new(0.5, 0.5),
            ],
            // The second triangle is degenerate (+z fallback normal).
            indices: vec![[0, 1, 2], [3, 3, 3]],
            ..Default::default()
        };
        for flip in [false, true] {
            mesh.flip_normals = flip;
            for prim in 0..2 {
                for bary in [Vec2::new(0.3, 0.3), Vec2::new(0.123, 0.777), Vec2::ZERO] {
                    let sp = mesh.surface_point_at(prim, bary);
                    let (p, n, uv) = mesh.position_at(prim, bary);
                    assert_eq!((p, n, uv), (sp.p, sp.ng, sp.uv), "{flip} {prim} {bary}");
                    // What light sampling uses: position and uv here, the normal at any bary.
                    assert_eq!(mesh.point_and_uv_at(prim, bary), (sp.p, sp.uv));
                    assert_eq!(mesh.position_at(prim, Vec2::ZERO).1, sp.ng);
                }
            }
        }
    }

    #[test]
    fn four_wide_test_is_bitwise_the_scalar_test() {
        // Random triangles around random rays, plus the cases that take other branches: rays
        // through a shared edge and a vertex (edge functions of exactly zero, the f64 retry),
        // degenerate and NaN triangles, hits beyond t_max and behind the origin.
        let mut rng = crate::sampling::Pcg32::new(17, 3);
        let mut r3 = |s: f32| {
            Vec3A::new(
                rng.next_f32() - 0.5,
                rng.next_f32() - 0.5,
                rng.next_f32() - 0.5,
            ) * s
        };
        let mut cases: Vec<(Vec3, Vec3, Vec<[Vec3A; 3]>)> = Vec::new();
        for _ in 0..2000 {
            let o = Vec3::from(r3(4.0));
            let d = Vec3::from(r3(2.0)).normalize_or(Vec3::Z);
            let tris = (0..4)
                .map(|_| {
                    let c = Vec3A::from(o + d * 3.0) + r3(1.0);
                    [c + r3(2.0), c + r3(2.0), c + r3(2.0)]
                })
                .collect();
            cases.push((o, d, tris));
        }
        let (p0, p1, p2, p3) = (
            Vec3A::new(0.0, 0.0, 0.0),
            Vec3A::new(1.0, 0.0, 0.0),
            Vec3A::new(0.0, 1.0, 0.0),
            Vec3A::new(1.0, 1.0, 0.0),
        );
        let nan = Vec3A::splat(f32::NAN);
        let special = vec![
            [p0, p1, p2],
            [p1, p3, p2],
            [p0, p1, p1 * 2.0],
            [p0, nan, p2],
        ];
        cases.push((Vec3::new(0.5, 0.5, 1.0), -Vec3::Z, special.clone()));
        cases.push((Vec3::new(0.0, 0.0, 1.0), -Vec3::Z, special.clone()));
        cases.push((Vec3::new(0.25, 0.25, -1.0), -Vec3::Z, special));
        // Rays aimed at points of the shared edge of two random triangles: edge functions there
        // are zero up to rounding, and some are exactly zero in f32 but not in f64, the case the
        // double-precision retry decides.
        for _ in 0..4000 {
            let (a, b) = (r3(4.0), r3(4.0));
            let (c, d) = (r3(4.0), r3(4.0));
            let o = Vec3::from(r3(4.0)) + Vec3::new(0.0, 0.0, 6.0);
            let s = r3(1.0).x + 0.5;
            let target = Vec3::from(a + (b - a) * s);
            let dir = (target - o).normalize_or(Vec3::Z);
            cases.push((o, dir, vec![[a, b, c], [b, a, d]]));
        }
        let mut lanes_hit = 0;
        let mut retried = 0;
        for (o, d, tris) in &cases {
            let ray = WatertightRay::new(*o, *d);
            let ray4 = WatertightRay4::new(&ray);
            let packed = Triangle4::pack(tris);
            for t_max in [f32::INFINITY, 3.0] {
                let (mask, t, b1, b2) = intersect_triangle4(&ray4, &packed, t_max);
                for (i, tri) in tris.iter().enumerate() {
                    let want = intersect_triangle(&ray, tri[0], tri[1], tri[2], t_max);
                    let got = (mask >> i & 1 == 1).then(|| (t[i], Vec2::new(b1[i], b2[i])));
                    let bits = |h: Option<(f32, Vec2)>| {
                        h.map(|(t, b)| (t.to_bits(), b.x.to_bits(), b.y.to_bits()))
                    };
                    assert_eq!(bits(got), bits(want), "ray {o} {d}, lane {i}");
                    lanes_hit += want.is_some() as u32;
                }
                // Lanes whose f32 edge function is exactly zero and whose f64 one is not.
                for tri in tris {
                    let [a, b, c] = tri.map(|p| ray.project(p));
                    let f32_zero = c.x * b.y - c.y * b.x == 0.0
                        || a.x * c.y - a.y * c.x == 0.0
                        || b.x * a.y - b.y * a.x == 0.0;
                    let e64 =
                        |p: Vec3A, q: Vec3A| p.x as f64 * q.y as f64 - p.y as f64 * q.x as f64;
                    retried += (f32_zero
                        && (e64(c, b) != 0.0 || e64(a, c) != 0.0 || e64(b, a) != 0.0))
                        as u32;
                }
            }
        }
        // The comparison covered hits and retries that change an edge function, not only misses.
        assert!(
            lanes_hit > 1000 && retried > 0,
            "{lanes_hit} hits, {retried} retries"
        );
    }
}
