//! The reference accelerator: every primitive of every shape, tested in a linear loop.

use super::Accel;
use crate::geometry::triangle::{WatertightRay, intersect_triangle};
use crate::geometry::{Hit, ShapeGeometry};
use crate::math::{Ray, Vec2};
use glam::Vec3A;

/// Tests all triangles and spheres for every ray (O(n) per query); the reference for tests.
#[derive(Clone, Debug)]
pub struct BruteForce {
    shapes: Vec<ShapeGeometry>,
}

impl BruteForce {
    /// Copies the shapes.
    pub fn new(shapes: &[ShapeGeometry]) -> Self {
        Self {
            shapes: shapes.to_vec(),
        }
    }
}

impl Accel for BruteForce {
    fn closest_hit(&self, ray: &Ray, t_max: f32) -> Option<Hit> {
        let wt = WatertightRay::new(ray.origin, ray.dir);
        let mut best: Option<Hit> = None;
        let mut t = t_max;
        for (si, shape) in self.shapes.iter().enumerate() {
            match shape {
                ShapeGeometry::Mesh(m) => {
                    for (pi, tri) in m.indices.iter().enumerate() {
                        let [a, b, c] = tri.map(|i| Vec3A::from(m.positions[i as usize]));
                        if let Some((th, bary)) = intersect_triangle(&wt, a, b, c, t) {
                            t = th;
                            best = Some(Hit {
                                t,
                                shape: si as u32,
                                prim: pi as u32,
                                bary,
                            });
                        }
                    }
                }
                ShapeGeometry::Sphere(s) => {
                    if let Some(th) = s.intersect(ray.origin, ray.dir, t) {
                        t = th;
                        best = Some(Hit {
                            t,
                            shape: si as u32,
                            prim: 0,
                            bary: Vec2::ZERO,
                        });
                    }
                }
            }
        }
        if let Some(h) = &mut best
            && let ShapeGeometry::Sphere(s) = &self.shapes[h.shape as usize]
        {
            h.bary = s.hit_uv(ray.origin, ray.dir, h.t);
        }
        best
    }

    fn occluded(&self, ray: &Ray, t_max: f32) -> bool {
        let wt = WatertightRay::new(ray.origin, ray.dir);
        self.shapes.iter().any(|shape| match shape {
            ShapeGeometry::Mesh(m) => m.indices.iter().any(|tri| {
                let [a, b, c] = tri.map(|i| Vec3A::from(m.positions[i as usize]));
                intersect_triangle(&wt, a, b, c, t_max).is_some()
            }),
            ShapeGeometry::Sphere(s) => s.intersect(ray.origin, ray.dir, t_max).is_some(),
        })
    }
}
