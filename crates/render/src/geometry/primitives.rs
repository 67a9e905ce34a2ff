//! Mitsuba's built-in shapes as meshes in their local frames: `rectangle`, `cube`, `disk`,
//! `cylinder`, and the transform of a mesh to world space.

use super::TriangleMesh;
use crate::math::{Mat3, Mat4, Vec2, Vec3};
use std::f32::consts::PI;

/// Mitsuba's `rectangle`: [−1, 1]² in the z = 0 plane, normal +z, uv (0,0) at (−1,−1).
pub fn rectangle() -> TriangleMesh {
    TriangleMesh {
        positions: vec![
            Vec3::new(-1.0, -1.0, 0.0),
            Vec3::new(1.0, -1.0, 0.0),
            Vec3::new(1.0, 1.0, 0.0),
            Vec3::new(-1.0, 1.0, 0.0),
        ],
        normals: vec![Vec3::Z; 4],
        uvs: vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(0.0, 1.0),
        ],
        indices: vec![[0, 1, 2], [2, 3, 0]],
        flip_normals: false,
    }
}

/// Mitsuba's `cube`: [−1, 1]³ with outward face normals and per-face uvs (24 vertices,
/// 12 triangles). Each face is a quad `n ± u ± v` with `u × v = n`, so its triangles wind
/// counter-clockwise seen from outside and their geometric normals point outwards.
pub fn cube() -> TriangleMesh {
    let faces = [
        (Vec3::X, Vec3::Y, Vec3::Z),
        (-Vec3::X, -Vec3::Y, Vec3::Z),
        (Vec3::Y, Vec3::Z, Vec3::X),
        (-Vec3::Y, -Vec3::Z, Vec3::X),
        (Vec3::Z, Vec3::X, Vec3::Y),
        (-Vec3::Z, -Vec3::X, Vec3::Y),
    ];
    let mut mesh = TriangleMesh::default();
    for (n, u, v) in faces {
        let base = mesh.positions.len() as u32;
        for (su, sv) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
            mesh.positions.push(n + u * su + v * sv);
            mesh.normals.push(n);
            mesh.uvs.push(Vec2::new((su + 1.0) * 0.5, (sv + 1.0) * 0.5));
        }
        mesh.indices.push([base, base + 1, base + 2]);
        mesh.indices.push([base + 2, base + 3, base]);
    }
    mesh
}

/// Number of rim segments of [`disk`].
///
/// An inscribed regular n-gon has area `(n/2)·sin(2π/n) = π·(1 − (2π/n)²/6 + …)`; with
/// n = 512 the relative area error is ≈ 2.5·10⁻⁵ (< 10⁻⁴ as required) and the rim deviates from
/// the circle by at most `1 − cos(π/n)` ≈ 1.9·10⁻⁵.
pub const DISK_SEGMENTS: u32 = 512;

/// Mitsuba's `disk`: the unit disk in the z = 0 plane, normal +z, as a fan of
/// [`DISK_SEGMENTS`] triangles. uv follows Mitsuba: `(r, φ/2π)`; the seam at φ = 0 has its own
/// vertices (v = 0 and v = 1) and each fan triangle its own centre vertex (v at the triangle's
/// mid angle), so uvs interpolate without wrapping.
pub fn disk() -> TriangleMesh {
    let n = DISK_SEGMENTS;
    let mut mesh = TriangleMesh::default();
    for k in 0..=n {
        let phi = 2.0 * PI * k as f32 / n as f32;
        let (s, c) = if k == n { (0.0, 1.0) } else { phi.sin_cos() };
        mesh.positions.push(Vec3::new(c, s, 0.0));
        mesh.uvs.push(Vec2::new(1.0, k as f32 / n as f32));
    }
    for k in 0..n {
        mesh.positions.push(Vec3::ZERO);
        mesh.uvs.push(Vec2::new(0.0, (k as f32 + 0.5) / n as f32));
        mesh.indices.push([n + 1 + k, k, k + 1]);
    }
    mesh.normals = vec![Vec3::Z; mesh.positions.len()];
    mesh
}

/// Number of segments around [`cylinder`]. As for [`disk`], the inscribed 512-gon's perimeter
/// is `2π·(1 − (π/n)²/6 + …)`, within 6.3·10⁻⁶ of the circle's, and its faces lie within
/// `1 − cos(π/n)` ≈ 1.9·10⁻⁵ radii of the surface.
pub const CYLINDER_SEGMENTS: u32 = 512;

/// Mitsuba's `cylinder` in its local frame: radius 1 around the z axis from z = 0 to z = 1, open
/// at both ends, normals outwards, uv = (φ/2π, z) with φ = atan2(y, x) ∈ [0, 2π), as
/// [`CYLINDER_SEGMENTS`] quads. The vertex normals are the analytic surface's, so the
/// interpolated shading normal at a hit points along the radius through it (the chord's point
/// (1−s)·p₀ + s·p₁ is r times the interpolated normal), which is Mitsuba's normal there; the seam
/// at φ = 0 has its own vertices with u = 0 and u = 1.
pub fn cylinder() -> TriangleMesh {
    let n = CYLINDER_SEGMENTS;
    let mut mesh = TriangleMesh::default();
    for k in 0..=n {
        let u = k as f32 / n as f32;
        let (s, c) = if k == n {
            (0.0, 1.0)
        } else {
            (2.0 * PI * u).sin_cos()
        };
        for z in [0.0, 1.0] {
            mesh.positions.push(Vec3::new(c, s, z));
            mesh.normals.push(Vec3::new(c, s, 0.0));
            mesh.uvs.push(Vec2::new(u, z));
        }
    }
    for k in 0..n {
        // Vertices 2k, 2k+1 at φ_k (z = 0, 1) and 2k+2, 2k+3 at φ_{k+1}: counter-clockwise seen
        // from outside, so the geometric normals point outwards like the vertex normals.
        let (a, d, b, c) = (2 * k, 2 * k + 1, 2 * k + 2, 2 * k + 3);
        mesh.indices.push([a, b, c]);
        mesh.indices.push([c, d, a]);
    }
    mesh
}

impl TriangleMesh {
    /// Applies `world_from_local` to positions, and its inverse transpose to normals
    /// (renormalised). A transform with negative determinant keeps Mitsuba's behaviour: the
    /// winding, hence the geometric normal, follows the transformed vertices. A singular
    /// transform leaves zero normals, which surface points replace by the geometric normal.
    pub fn transform(&mut self, world_from_local: Mat4) {
        for p in &mut self.positions {
            *p = world_from_local.transform_point3(*p);
        }
        let linear = Mat3::from_mat4(world_from_local);
        let normal_m = linear.inverse().transpose();
        for n in &mut self.normals {
            let m = normal_m * *n;
            *n = if m.is_finite() {
                m.normalize_or_zero()
            } else {
                Vec3::ZERO
            };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::ShapeGeometry;

    fn check_normals_agree(mesh: &TriangleMesh) {
        for i in 0..mesh.indices.len() {
            let ng = mesh.geometric_normal(i);
            for &v in &mesh.indices[i] {
                let n = mesh.normals[v as usize];
                assert!(
                    (n - ng).length() < 1e-5,
                    "triangle {i}: ng {ng:?} vs vertex {n:?}"
                );
            }
        }
    }

    #[test]
    fn rectangle_area_normal_uv() {
        let m = rectangle();
        assert!((m.area() - 4.0).abs() < 1e-6);
        check_normals_agree(&m);
        assert_eq!(m.geometric_normal(0), Vec3::Z);
        let sp = m.surface_point_at(0, Vec2::new(0.5, 0.25));
        // b0 = 0.25: p = 0.25·(−1,−1) + 0.5·(1,−1) + 0.25·(1,1) = (0.5, −0.5)
        assert!((sp.p - Vec3::new(0.5, -0.5, 0.0)).length() < 1e-6);
        assert!((sp.uv - Vec2::new(0.75, 0.25)).length() < 1e-6);
        assert!((sp.shading.s - Vec3::X).length() < 1e-6);
    }

    #[test]
    fn cube_is_closed_with_outward_normals() {
        let m = cube();
        assert_eq!((m.positions.len(), m.indices.len()), (24, 12));
        assert!((m.area() - 24.0).abs() < 1e-5);
        check_normals_agree(&m);
        for i in 0..12 {
            let [a, b, c] = m.triangle(i);
            let centroid = (a + b + c) / 3.0;
            assert!(m.geometric_normal(i).dot(centroid) > 0.0, "outward");
        }
        assert_eq!(
            ShapeGeometry::Mesh(m).bounds(),
            (Vec3::splat(-1.0), Vec3::splat(1.0))
        );
    }

    #[test]
    fn disk_area_is_within_1e4_and_faces_up() {
        let m = disk();
        assert!(((m.area() - PI) / PI).abs() < 1e-4, "{}", m.area());
        check_normals_agree(&m);
        let sp = m.surface_point_at(3, Vec2::new(0.5, 0.5));
        assert!((sp.uv.x - 1.0).abs() < 1e-6, "u = r on the rim");
        assert!(
            (sp.uv.y - 3.5 / DISK_SEGMENTS as f32).abs() < 1e-6,
            "v = φ/2π"
        );
    }

    #[test]
    fn cylinder_area_normals_and_uv() {
        let m = cylinder();
        let rel = (m.area() - 2.0 * PI) / (2.0 * PI);
        assert!(rel.abs() < 1e-5, "relative area error {rel}");
        for i in 0..m.indices.len() {
            let [a, b, c] = m.triangle(i);
            let centroid = (a + b + c) / 3.0;
            let radial = Vec3::new(centroid.x, centroid.y, 0.0).normalize();
            assert!(
                m.geometric_normal(i).dot(radial) > 0.9999,
                "triangle {i} faces outwards"
            );
            // The faces stay within 1 − cos(π/n) of the unit circle.
            let r = Vec3::new(centroid.x, centroid.y, 0.0).length();
            assert!(
                1.0 - r < 2e-5 && r <= 1.0 + 1e-6,
                "triangle {i}: radius {r}"
            );
        }
        // A hit halfway across a quad: the shading normal is the radius through the point, uv
        // the point's (φ/2π, z).
        let k = 100;
        let sp = m.surface_point_at(2 * k, Vec2::new(0.25, 0.25));
        let radial = Vec3::new(sp.p.x, sp.p.y, 0.0).normalize();
        assert!(
            (sp.shading.n - radial).length() < 1e-5,
            "{:?}",
            sp.shading.n
        );
        let phi = sp.p.y.atan2(sp.p.x).rem_euclid(2.0 * PI);
        assert!(
            (sp.uv.x - phi / (2.0 * PI)).abs() < 1e-5,
            "u {} vs φ/2π",
            sp.uv.x
        );
        assert!((sp.uv.y - sp.p.z).abs() < 1e-6, "v = z");
        assert!(
            sp.shading.s.dot(Vec3::new(-radial.y, radial.x, 0.0)) > 0.9999,
            "s along dp/du"
        );
    }

    #[test]
    fn transform_nonuniform_scale_uses_inverse_transpose() {
        // A plane tilted 45° around y, scaled by 4 along x: the normal must stay perpendicular.
        let mut m = rectangle();
        let tilt = Mat4::from_rotation_y(PI / 4.0);
        let scale = Mat4::from_scale(Vec3::new(4.0, 1.0, 1.0));
        m.transform(scale * tilt);
        let ng = m.geometric_normal(0);
        for n in &m.normals {
            assert!((n.length() - 1.0).abs() < 1e-5);
            assert!((*n - ng).length() < 1e-5, "{n:?} vs {ng:?}");
        }
        let expected = Vec3::new(1.0 / 4.0, 0.0, 1.0).normalize();
        assert!((ng - expected).length() < 1e-5, "{ng:?}");
        // A mirror reverses the winding, hence the geometric normal (Mitsuba's behaviour), while
        // the inverse transpose keeps the vertex normals of the plane.
        let mut m = rectangle();
        m.transform(Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0)));
        assert_eq!(m.geometric_normal(0), -Vec3::Z);
        assert!((m.normals[0] - Vec3::Z).length() < 1e-6);
    }
}
