//! The default accelerator: one 4-wide BVH over all triangles of all meshes and one over all
//! spheres, queried one after the other with a shrinking `t_max`.
//!
//! Triangle vertices are copied into leaf order (three `Vec3A` per slot) so a leaf's triangles
//! are contiguous in memory; the (shape, triangle) ids live in a separate array touched only on
//! a hit.

use super::Accel;
use super::build::{Aabb, build_bvh4};
use super::bvh4::{BoxRay, Bvh4};
use crate::geometry::triangle::{WatertightRay, intersect_triangle};
use crate::geometry::{Hit, ShapeGeometry, Sphere};
use crate::math::{Ray, Vec2, Vec3};
use glam::Vec3A;
use rayon::prelude::*;

/// Triangles and spheres of a scene in two 4-wide BVHs.
#[derive(Clone, Debug)]
pub struct Bvh {
    tri_bvh: Bvh4,
    /// Vertices per leaf slot.
    tris: Vec<[Vec3A; 3]>,
    /// (shape, triangle) per leaf slot.
    tri_ids: Vec<[u32; 2]>,
    sphere_bvh: Bvh4,
    spheres: Vec<Sphere>,
    sphere_ids: Vec<u32>,
}

impl Bvh {
    /// Builds both hierarchies (in parallel with rayon).
    pub fn new(shapes: &[ShapeGeometry]) -> Self {
        let mut all_ids: Vec<[u32; 2]> = Vec::new();
        for (si, s) in shapes.iter().enumerate() {
            if let ShapeGeometry::Mesh(m) = s {
                all_ids.extend((0..m.indices.len() as u32).map(|p| [si as u32, p]));
            }
        }
        let verts = |id: &[u32; 2]| -> [Vec3A; 3] {
            let ShapeGeometry::Mesh(m) = &shapes[id[0] as usize] else {
                unreachable!()
            };
            m.indices[id[1] as usize].map(|i| Vec3A::from(m.positions[i as usize]))
        };
        let boxes: Vec<Aabb> = all_ids
            .par_iter()
            .map(|id| {
                let [a, b, c] = verts(id);
                // Degenerate triangles never hit, so they need no place in the tree.
                if (b - a).cross(c - a) == Vec3A::ZERO {
                    return Aabb::EMPTY;
                }
                Aabb {
                    lo: a.min(b).min(c),
                    hi: a.max(b).max(c),
                }
            })
            .collect();
        let (tri_bvh, order) = build_bvh4(&boxes);
        let tri_ids: Vec<[u32; 2]> = order.iter().map(|&i| all_ids[i as usize]).collect();
        let tris: Vec<[Vec3A; 3]> = tri_ids.par_iter().map(verts).collect();

        let mut all_spheres = Vec::new();
        for (si, s) in shapes.iter().enumerate() {
            if let ShapeGeometry::Sphere(sp) = s {
                all_spheres.push((si as u32, *sp));
            }
        }
        let boxes: Vec<Aabb> = all_spheres
            .iter()
            .map(|(_, s)| {
                let (lo, hi) = s.bounds();
                Aabb {
                    lo: lo.into(),
                    hi: hi.into(),
                }
            })
            .collect();
        let (sphere_bvh, order) = build_bvh4(&boxes);
        let spheres = order.iter().map(|&i| all_spheres[i as usize].1).collect();
        let sphere_ids = order.iter().map(|&i| all_spheres[i as usize].0).collect();
        Self {
            tri_bvh,
            tris,
            tri_ids,
            sphere_bvh,
            spheres,
            sphere_ids,
        }
    }

    /// Number of 4-wide nodes (triangles, spheres).
    pub fn node_counts(&self) -> (usize, usize) {
        (self.tri_bvh.nodes.len(), self.sphere_bvh.nodes.len())
    }
}

impl Accel for Bvh {
    #[inline]
    fn closest_hit(&self, ray: &Ray, t_max: f32) -> Option<Hit> {
        let box_ray = BoxRay::new(ray.origin, ray.dir);
        let mut t = t_max;
        let mut best_tri = u32::MAX;
        let mut best_bary = Vec2::ZERO;
        if !self.tris.is_empty() {
            let wt = WatertightRay::new(ray.origin, ray.dir);
            self.tri_bvh.closest(&box_ray, &mut t, |start, count, t| {
                for slot in start..start + count {
                    let [a, b, c] = self.tris[slot as usize];
                    if let Some((th, bary)) = intersect_triangle(&wt, a, b, c, *t) {
                        *t = th;
                        best_tri = slot;
                        best_bary = bary;
                    }
                }
            });
        }
        let mut best_sphere = u32::MAX;
        if !self.spheres.is_empty() {
            let (o, d) = (ray.origin, ray.dir);
            self.sphere_bvh
                .closest(&box_ray, &mut t, |start, count, t| {
                    for slot in start..start + count {
                        if let Some(th) = self.spheres[slot as usize].intersect(o, d, *t) {
                            *t = th;
                            best_sphere = slot;
                        }
                    }
                });
        }
        if best_sphere != u32::MAX {
            let s = &self.spheres[best_sphere as usize];
            Some(Hit {
                t,
                shape: self.sphere_ids[best_sphere as usize],
                prim: 0,
                bary: s.hit_uv(ray.origin, ray.dir, t),
            })
        } else if best_tri != u32::MAX {
            let [shape, prim] = self.tri_ids[best_tri as usize];
            Some(Hit {
                t,
                shape,
                prim,
                bary: best_bary,
            })
        } else {
            None
        }
    }

    #[inline]
    fn occluded(&self, ray: &Ray, t_max: f32) -> bool {
        let box_ray = BoxRay::new(ray.origin, ray.dir);
        if !self.tris.is_empty() {
            let wt = WatertightRay::new(ray.origin, ray.dir);
            let hit = self.tri_bvh.any(&box_ray, t_max, |start, count| {
                (start..start + count).any(|slot| {
                    let [a, b, c] = self.tris[slot as usize];
                    intersect_triangle(&wt, a, b, c, t_max).is_some()
                })
            });
            if hit {
                return true;
            }
        }
        let (o, d): (Vec3, Vec3) = (ray.origin, ray.dir);
        !self.spheres.is_empty()
            && self.sphere_bvh.any(&box_ray, t_max, |start, count| {
                (start..start + count)
                    .any(|slot| self.spheres[slot as usize].intersect(o, d, t_max).is_some())
            })
    }
}
