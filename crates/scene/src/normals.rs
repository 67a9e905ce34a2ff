//! Vertex normals for meshes that come without them, as Mitsuba's
//! `Mesh::recompute_vertex_normals`: each face's unit normal is added to its corners weighted by
//! the corner's angle (Thürmer and Wüthrich, "Computing Vertex Normals from Polygonal Facets",
//! JGT 3(1), 1998). Degenerate faces contribute nothing; a vertex left with a zero sum gets the
//! arbitrary normal +x, as in Mitsuba, and is counted.

use glam::Vec3;

/// The angle between unit vectors `a` and `b`, accurate near 0 and π.
fn unit_angle(a: Vec3, b: Vec3) -> f32 {
    if a.dot(b) < 0.0 {
        std::f32::consts::PI - 2.0 * ((a + b).length() * 0.5).min(1.0).asin()
    } else {
        2.0 * ((a - b).length() * 0.5).min(1.0).asin()
    }
}

/// Angle-weighted vertex normals of a triangle mesh and the number of vertices without a
/// defined normal. Faces with out-of-range indices are skipped.
pub fn vertex_normals(positions: &[Vec3], indices: &[[u32; 3]]) -> (Vec<Vec3>, usize) {
    let mut sum = vec![Vec3::ZERO; positions.len()];
    for f in indices {
        let (Some(&p0), Some(&p1), Some(&p2)) = (
            positions.get(f[0] as usize),
            positions.get(f[1] as usize),
            positions.get(f[2] as usize),
        ) else {
            continue;
        };
        let n = (p1 - p0).cross(p2 - p0);
        let len2 = n.length_squared();
        if !(len2 > 0.0) {
            continue;
        }
        let n = n / len2.sqrt();
        let corners = [(p0, p1, p2), (p1, p2, p0), (p2, p0, p1)];
        for (k, (p, a, b)) in corners.into_iter().enumerate() {
            let angle = unit_angle((a - p).normalize_or_zero(), (b - p).normalize_or_zero());
            sum[f[k] as usize] += n * angle;
        }
    }
    let mut invalid = 0;
    let normals = sum
        .into_iter()
        .map(|n| {
            let len = n.length();
            if len > 0.0 && len.is_finite() {
                n / len
            } else {
                invalid += 1;
                Vec3::X
            }
        })
        .collect();
    (normals, invalid)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights_are_corner_angles() {
        // Two faces meeting at vertex 0: a right angle in the z = 0 plane (normal +z) and a
        // 45° corner in the x = 0 plane (winding (0,1,1) × (0,0,1) = +x); the sum is weighted
        // π/2 : π/4.
        let p = [
            Vec3::ZERO,
            Vec3::X,
            Vec3::Y,
            Vec3::new(0.0, 1.0, 1.0),
            Vec3::new(0.0, 0.0, 1.0),
        ];
        let (n, invalid) = vertex_normals(&p, &[[0, 1, 2], [0, 3, 4]]);
        assert_eq!(invalid, 0);
        let expected = (Vec3::Z * std::f32::consts::FRAC_PI_2
            + Vec3::X * std::f32::consts::FRAC_PI_4)
            .normalize();
        assert!((n[0] - expected).length() < 1e-5, "{:?}", n[0]);
        assert_eq!(n[1], Vec3::Z);
    }

    #[test]
    fn unused_vertices_are_counted() {
        let p = [Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::ONE];
        let (n, invalid) = vertex_normals(&p, &[[0, 1, 2]]);
        assert_eq!((invalid, n[3]), (1, Vec3::X));
    }
}
