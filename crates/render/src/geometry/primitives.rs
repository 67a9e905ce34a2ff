//! Mitsuba's built-in shapes as meshes in their local frames: `rectangle`, `cube`, `disk`, and
//! the transform of a mesh to world space.

use super::TriangleMesh;
use crate::math::Mat4;

/// Mitsuba's `rectangle`: [−1, 1]² in the z = 0 plane, normal +z, uv (0,0) at (−1,−1).
pub fn rectangle() -> TriangleMesh {
    todo!()
}

/// Mitsuba's `cube`: [−1, 1]³ with outward face normals and per-face uvs.
pub fn cube() -> TriangleMesh {
    todo!()
}

/// Mitsuba's `disk`: the unit disk in the z = 0 plane, normal +z.
pub fn disk() -> TriangleMesh {
    todo!()
}

impl TriangleMesh {
    /// Applies `world_from_local` to positions, and its inverse transpose to normals
    /// (renormalised). A transform with negative determinant keeps Mitsuba's behaviour: the
    /// winding, hence the geometric normal, follows the transformed vertices.
    pub fn transform(&mut self, world_from_local: Mat4) {
        let _ = world_from_local;
        todo!()
    }
}
