//! The default accelerator: one BVH over all triangles of all meshes and one 4-wide BVH over all
//! spheres, queried one after the other with a shrinking `t_max`. The triangle hierarchy is
//! 8-wide ([`super::bvh8`], AVX2) when the CPU has AVX2 and FMA, and 4-wide ([`super::bvh4`],
//! SSE) otherwise. Both come from the same binary SAH tree and find the same hits except on
//! near-ties: when two triangles' distances are equal or within rounding (coplanar, touching
//! geometry), which one is reported follows the visiting order, and the box test's rounding can
//! cull a leaf whose triangle is nearer than the current hit by a few ulps. On living-room's
//! 527 786 recorded closest-hit rays the two widths differ on two such rays (the 8-wide result
//! is the brute-force one both times).
//!
//! Triangle vertices are copied into leaf order, four triangles to a [`Triangle4`] group in
//! structure-of-arrays form (a leaf of n triangles owns ⌈n/4⌉ consecutive groups, the last one
//! padded with NaN triangles), so one ray is tested against four triangles at once
//! ([`intersect_triangle4`], bit-identical to the scalar watertight test) and a leaf's
//! triangles are contiguous in memory, as Embree's `triangle4` leaves (Wald et al., "Embree: A
//! Kernel Framework for Efficient CPU Ray Tracing", ACM TOG 33(4), 2014). The (shape, triangle)
//! ids live in a separate array touched only on a hit.

use super::Accel;
use super::build::{Aabb, build_bvh4, build_bvh8};
use super::bvh4::{BoxRay, Bvh4};
use super::bvh8::{self, AnyLeaf, BoxRay8, Bvh8, ClosestLeaf};
use crate::geometry::triangle::{Triangle4, WatertightRay, WatertightRay4, intersect_triangle4};
use crate::geometry::{Hit, ShapeGeometry, Sphere};
use crate::math::{Ray, Vec2, Vec3};
use glam::Vec3A;
use rayon::prelude::*;

/// The triangle hierarchy, of the width the CPU traverses fastest.
#[derive(Clone, Debug)]
enum TriBvh {
    Wide4(Bvh4),
    /// Only built when [`bvh8::supported`].
    Wide8(Bvh8),
}

/// Which triangle hierarchy [`Bvh::with_width`] builds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Width {
    /// 8-wide where the CPU supports it, else 4-wide ([`Bvh::new`]).
    Auto,
    /// 4-wide on every CPU.
    Four,
}

/// Triangles and spheres of a scene in two BVHs.
#[derive(Clone, Debug)]
pub struct Bvh {
    /// Leaves hold ranges of groups in `tris`.
    tri_bvh: TriBvh,
    /// Four triangles per group, leaf by leaf.
    tris: Vec<Triangle4>,
    /// (shape, triangle) of group g's lane i at 4g + i (`u32::MAX` for padding).
    tri_ids: Vec<[u32; 2]>,
    sphere_bvh: Bvh4,
    spheres: Vec<Sphere>,
    sphere_ids: Vec<u32>,
}

impl Bvh {
    /// Builds both hierarchies (in parallel with rayon), the triangles' 8-wide where the CPU
    /// supports it.
    pub fn new(shapes: &[ShapeGeometry]) -> Self {
        Self::with_width(shapes, Width::Auto)
    }

    /// Builds both hierarchies with the triangle hierarchy's width chosen by `width`.
    pub fn with_width(shapes: &[ShapeGeometry], width: Width) -> Self {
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
        let eight = width == Width::Auto && bvh8::supported();
        let (mut tri_bvh, order) = if eight {
            let (b, order) = build_bvh8(&boxes);
            (TriBvh::Wide8(b), order)
        } else {
            let (b, order) = build_bvh4(&boxes);
            (TriBvh::Wide4(b), order)
        };
        let slot_ids: Vec<[u32; 2]> = order.iter().map(|&i| all_ids[i as usize]).collect();
        let slot_tris: Vec<[Vec3A; 3]> = slot_ids.par_iter().map(verts).collect();
        let mut tris = Vec::with_capacity(slot_tris.len() / 3 + 1);
        let mut tri_ids = Vec::with_capacity(slot_tris.len() * 4 / 3 + 4);
        let regroup = |start: u32, count: u32| {
            let group = tris.len() as u32;
            let range = start as usize..(start + count) as usize;
            for (chunk, ids) in slot_tris[range.clone()]
                .chunks(4)
                .zip(slot_ids[range].chunks(4))
            {
                tris.push(Triangle4::pack(chunk));
                tri_ids.extend_from_slice(ids);
                tri_ids.resize(tris.len() * 4, [u32::MAX; 2]);
            }
            (group, tris.len() as u32 - group)
        };
        match &mut tri_bvh {
            TriBvh::Wide4(b) => b.map_leaves(regroup),
            TriBvh::Wide8(b) => b.map_leaves(regroup),
        }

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

    /// Number of nodes (triangles, spheres).
    pub fn node_counts(&self) -> (usize, usize) {
        let tri = match &self.tri_bvh {
            TriBvh::Wide4(b) => b.nodes.len(),
            TriBvh::Wide8(b) => b.nodes.len(),
        };
        (tri, self.sphere_bvh.nodes.len())
    }

    /// Children per node of the triangle hierarchy (4 or 8).
    pub fn triangle_width(&self) -> usize {
        match self.tri_bvh {
            TriBvh::Wide4(_) => 4,
            TriBvh::Wide8(_) => 8,
        }
    }
}

/// Closest-hit leaf test over [`Triangle4`] groups, keeping the nearest hit's slot.
struct TriClosest<'a> {
    tris: &'a [Triangle4],
    ray: &'a WatertightRay4,
    /// 4 × group + lane of the nearest hit so far, or `u32::MAX`.
    best_tri: u32,
    best_bary: Vec2,
}

impl bvh8::ClosestLeaf for TriClosest<'_> {
    #[inline(always)]
    fn leaf(&mut self, start: u32, count: u32, t: &mut f32) {
        for g in start..start + count {
            let (mask, th, b1, b2) = intersect_triangle4(self.ray, &self.tris[g as usize], *t);
            if mask != 0 {
                // The nearest lane, the lowest on ties: what testing the four in slot order
                // with a shrinking t_max would keep.
                let ta = th.to_array();
                let mut best = mask.trailing_zeros() as usize;
                let mut m = mask & (mask - 1);
                while m != 0 {
                    let i = m.trailing_zeros() as usize;
                    if ta[i] < ta[best] {
                        best = i;
                    }
                    m &= m - 1;
                }
                *t = ta[best];
                self.best_tri = 4 * g + best as u32;
                self.best_bary = Vec2::new(b1[best], b2[best]);
            }
        }
    }
}

/// Any-hit leaf test over [`Triangle4`] groups.
struct TriAny<'a> {
    tris: &'a [Triangle4],
    ray: &'a WatertightRay4,
    t_max: f32,
}

impl bvh8::AnyLeaf for TriAny<'_> {
    #[inline(always)]
    fn leaf(&mut self, start: u32, count: u32) -> bool {
        for g in start..start + count {
            if intersect_triangle4(self.ray, &self.tris[g as usize], self.t_max).0 != 0 {
                return true;
            }
        }
        false
    }
}

impl Accel for Bvh {
    #[inline]
    fn closest_hit(&self, ray: &Ray, t_max: f32) -> Option<Hit> {
        let mut t = t_max;
        let mut best_tri = u32::MAX;
        let mut best_bary = Vec2::ZERO;
        if !self.tris.is_empty() {
            let wt = WatertightRay4::new(&WatertightRay::new(ray.origin, ray.dir));
            let mut leaf = TriClosest {
                tris: &self.tris,
                ray: &wt,
                best_tri: u32::MAX,
                best_bary: Vec2::ZERO,
            };
            match &self.tri_bvh {
                TriBvh::Wide4(b) => b.closest(
                    &BoxRay::new(ray.origin, ray.dir),
                    &mut t,
                    |start, count, t| leaf.leaf(start, count, t),
                ),
                TriBvh::Wide8(b) => {
                    let ray8 = BoxRay8::new(ray.origin, ray.dir);
                    // SAFETY: `Wide8` is only built when `bvh8::supported()` found AVX2 and FMA.
                    #[cfg(target_arch = "x86_64")]
                    unsafe {
                        bvh8::closest(b, &ray8, &mut t, &mut leaf)
                    };
                    #[cfg(not(target_arch = "x86_64"))]
                    unreachable!("{b:?} {ray8:?}");
                }
            }
            (best_tri, best_bary) = (leaf.best_tri, leaf.best_bary);
        }
        let mut best_sphere = u32::MAX;
        if !self.spheres.is_empty() {
            let (o, d) = (ray.origin, ray.dir);
            self.sphere_bvh.closest(
                &BoxRay::new(ray.origin, ray.dir),
                &mut t,
                |start, count, t| {
                    for slot in start..start + count {
                        if let Some(th) = self.spheres[slot as usize].intersect(o, d, *t) {
                            *t = th;
                            best_sphere = slot;
                        }
                    }
                },
            );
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
        if !self.tris.is_empty() {
            let wt = WatertightRay4::new(&WatertightRay::new(ray.origin, ray.dir));
            let mut leaf = TriAny {
                tris: &self.tris,
                ray: &wt,
                t_max,
            };
            let hit = match &self.tri_bvh {
                TriBvh::Wide4(b) => {
                    b.any(&BoxRay::new(ray.origin, ray.dir), t_max, |start, count| {
                        leaf.leaf(start, count)
                    })
                }
                TriBvh::Wide8(b) => {
                    let ray8 = BoxRay8::new(ray.origin, ray.dir);
                    // SAFETY: `Wide8` is only built when `bvh8::supported()` found AVX2 and FMA.
                    #[cfg(target_arch = "x86_64")]
                    unsafe {
                        bvh8::any(b, &ray8, t_max, &mut leaf)
                    }
                    #[cfg(not(target_arch = "x86_64"))]
                    unreachable!("{b:?} {ray8:?}");
                }
            };
            if hit {
                return true;
            }
        }
        let (o, d): (Vec3, Vec3) = (ray.origin, ray.dir);
        !self.spheres.is_empty()
            && self
                .sphere_bvh
                .any(&BoxRay::new(ray.origin, ray.dir), t_max, |start, count| {
                    (start..start + count)
                        .any(|slot| self.spheres[slot as usize].intersect(o, d, t_max).is_some())
                })
    }
}
