//! Shapes as the renderer sees them after loading: world-space triangle meshes and analytic
//! spheres, what a ray hit on them means (`Hit` → `SurfacePoint`), and sampling points on them.
//!
//! Mitsuba's conventions are kept: a triangle's geometric normal is
//! `normalize((p1 − p0) × (p2 − p0))`, shading normals are interpolated vertex normals, and
//! `flip_normals` negates both. Spheres are analytic; their normals point outwards unless flipped.

pub mod primitives;
pub mod sampling;
pub mod sphere;
pub mod triangle;

use crate::math::{Frame, Vec2, Vec3};

/// A triangle mesh in world space.
#[derive(Clone, Debug, Default)]
pub struct TriangleMesh {
    pub positions: Vec<Vec3>,
    /// Per-vertex shading normals (world space, unit), or empty for face normals only.
    pub normals: Vec<Vec3>,
    /// Per-vertex texture coordinates, or empty.
    pub uvs: Vec<Vec2>,
    pub indices: Vec<[u32; 3]>,
    /// Negate geometric and shading normals (Mitsuba's `flip_normals`).
    pub flip_normals: bool,
}

/// An analytic sphere in world space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sphere {
    pub center: Vec3,
    pub radius: f32,
    /// Normals point inwards when set (Mitsuba's `flip_normals`).
    pub flip_normals: bool,
}

/// The geometry of one shape.
#[derive(Clone, Debug)]
pub enum ShapeGeometry {
    Mesh(TriangleMesh),
    Sphere(Sphere),
}

/// What the acceleration structure reports for a ray: enough to rebuild the surface point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// Ray parameter (distance along the unit direction).
    pub t: f32,
    /// Index of the shape in the scene's shape list.
    pub shape: u32,
    /// Triangle index within a mesh (0 for spheres).
    pub prim: u32,
    /// Barycentric `(b1, b2)` of vertices 1 and 2 for triangles; unused for spheres.
    pub bary: Vec2,
}

/// A point on a surface with its frames.
#[derive(Clone, Copy, Debug)]
pub struct SurfacePoint {
    pub p: Vec3,
    /// Geometric normal (unit, oriented as the shape defines it, not towards the ray).
    pub ng: Vec3,
    /// Shading frame: `shading.n` is the shading normal, `shading.s` follows dp/du where defined.
    /// A `bumpmap` or `normalmap` BSDF replaces it by its perturbed frame
    /// ([`crate::bsdf::perturb`]).
    pub shading: Frame,
    /// The shading normal before any perturbation (world, unit): `shading.n` unless the frame
    /// was perturbed.
    pub ns_base: Vec3,
    pub uv: Vec2,
}

/// A sampled point on a shape's surface with its density with respect to area.
#[derive(Clone, Copy, Debug)]
pub struct PositionSample {
    pub p: Vec3,
    /// Geometric normal at `p` (oriented as the shape defines it).
    pub n: Vec3,
    pub uv: Vec2,
    pub pdf_area: f32,
}

/// A point on a shape sampled as seen from a reference point, with its density with respect to
/// solid angle at the reference point.
#[derive(Clone, Copy, Debug)]
pub struct DirectionSample {
    pub p: Vec3,
    pub n: Vec3,
    pub uv: Vec2,
    /// Unit direction from the reference point to `p`.
    pub dir: Vec3,
    pub dist: f32,
    pub pdf_solid_angle: f32,
}
