//! The `obvhs` crate's compressed 8-wide BVH (Ylitie, Karras and Laine, "Efficient Incoherent
//! Ray Traversal on GPUs Through Compressed Wide BVHs", HPG 2017; built by PLOC, Meister and
//! Bittner 2018) with our watertight triangle test in its leaf callback. Kept for comparison in
//! the `accel` benchmark; spheres are tested in a plain loop (the benchmark scenes have none).

use super::Accel;
use crate::geometry::triangle::{WatertightRay, intersect_triangle};
use crate::geometry::{Hit, ShapeGeometry, Sphere};
use crate::math::{Ray, Vec2};
use glam::Vec3A;
use obvhs::{BvhBuildParams, aabb::Aabb, cwbvh::CwBvh, ray::RayHit};

struct TriBox(Aabb);

impl obvhs::Boundable for TriBox {
    fn aabb(&self) -> Aabb {
        self.0
    }
}

/// A CWBVH from `obvhs` over all triangles, plus a linear list of spheres.
pub struct ObvhsCwBvh {
    bvh: CwBvh,
    /// Vertices and (shape, triangle) ids in the BVH's primitive order.
    tris: Vec<([Vec3A; 3], [u32; 2])>,
    spheres: Vec<(u32, Sphere)>,
}

impl ObvhsCwBvh {
    /// Builds with `obvhs`'s `medium_build` preset.
    pub fn new(shapes: &[ShapeGeometry]) -> Self {
        let mut tris = Vec::new();
        let mut spheres = Vec::new();
        for (si, s) in shapes.iter().enumerate() {
            match s {
                ShapeGeometry::Mesh(m) => {
                    for (pi, t) in m.indices.iter().enumerate() {
                        let v = t.map(|i| Vec3A::from(m.positions[i as usize]));
                        if v.iter().all(|p| p.is_finite()) {
                            tris.push((v, [si as u32, pi as u32]));
                        }
                    }
                }
                ShapeGeometry::Sphere(sp) => spheres.push((si as u32, *sp)),
            }
        }
        let boxes: Vec<TriBox> = tris
            .iter()
            .map(|(v, _)| {
                TriBox(Aabb::new(
                    v[0].min(v[1]).min(v[2]),
                    v[0].max(v[1]).max(v[2]),
                ))
            })
            .collect();
        let mut time = std::time::Duration::default();
        let bvh =
            obvhs::cwbvh::builder::build_cwbvh(&boxes, BvhBuildParams::medium_build(), &mut time);
        let tris = bvh
            .primitive_indices
            .iter()
            .map(|&i| tris[i as usize])
            .collect();
        Self { bvh, tris, spheres }
    }

    fn obvhs_ray(ray: &Ray, t_max: f32) -> obvhs::ray::Ray {
        obvhs::ray::Ray::new(ray.origin.into(), ray.dir.into(), 0.0, t_max)
    }
}

impl Accel for ObvhsCwBvh {
    fn closest_hit(&self, ray: &Ray, t_max: f32) -> Option<Hit> {
        let mut best: Option<Hit> = None;
        if !self.tris.is_empty() {
            let wt = WatertightRay::new(ray.origin, ray.dir);
            let mut rh = RayHit::none();
            let mut bary = Vec2::ZERO;
            self.bvh
                .ray_traverse(Self::obvhs_ray(ray, t_max), &mut rh, |r, id| {
                    let (v, _) = &self.tris[id];
                    match intersect_triangle(&wt, v[0], v[1], v[2], r.tmax) {
                        Some((t, b)) => {
                            bary = b;
                            t
                        }
                        None => f32::INFINITY,
                    }
                });
            if rh.t < t_max {
                let [shape, prim] = self.tris[rh.primitive_id as usize].1;
                best = Some(Hit {
                    t: rh.t,
                    shape,
                    prim,
                    bary,
                });
            }
        }
        let mut t = best.map_or(t_max, |h| h.t);
        for (si, s) in &self.spheres {
            if let Some(th) = s.intersect(ray.origin, ray.dir, t) {
                t = th;
                best = Some(Hit {
                    t,
                    shape: *si,
                    prim: 0,
                    bary: s.hit_uv(ray.origin, ray.dir, th),
                });
            }
        }
        best
    }

    fn occluded(&self, ray: &Ray, t_max: f32) -> bool {
        if !self.tris.is_empty() {
            let wt = WatertightRay::new(ray.origin, ray.dir);
            let miss = self
                .bvh
                .ray_traverse_miss(Self::obvhs_ray(ray, t_max), |r, id| {
                    let (v, _) = &self.tris[id];
                    intersect_triangle(&wt, v[0], v[1], v[2], r.tmax).map_or(f32::INFINITY, |h| h.0)
                });
            if !miss {
                return true;
            }
        }
        self.spheres
            .iter()
            .any(|(_, s)| s.intersect(ray.origin, ray.dir, t_max).is_some())
    }
}
