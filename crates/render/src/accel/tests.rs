//! Accelerators against the brute-force reference, occlusion against closest hits, and
//! watertightness on closed meshes.

use super::brute::BruteForce;
use super::bvh::{Bvh, Width};
use super::obvhs_cwbvh::ObvhsCwBvh;
use super::{Accel, build};
use crate::geometry::sampling::ShapeSampler;
use crate::geometry::{ShapeGeometry, Sphere, TriangleMesh, primitives};
use crate::math::{Mat4, Ray, Vec3};
use crate::sampling::{Pcg32, warp};
use std::f32::consts::FRAC_PI_2;

fn rand_vec(rng: &mut Pcg32, lo: f32, hi: f32) -> Vec3 {
    Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * (hi - lo) + Vec3::splat(lo)
}

/// Three meshes of random small triangles (with a few degenerate and NaN ones) and spheres.
fn random_scene(seed: u64, tris_per_mesh: usize, spheres: usize) -> Vec<ShapeGeometry> {
    let mut rng = Pcg32::new(seed, 1);
    let mut shapes = Vec::new();
    for m in 0..3 {
        let mut mesh = TriangleMesh::default();
        for i in 0..tris_per_mesh {
            let c = rand_vec(&mut rng, -5.0, 5.0);
            let size = 0.05 + 0.6 * rng.next_f32();
            let base = mesh.positions.len() as u32;
            for _ in 0..3 {
                mesh.positions.push(c + rand_vec(&mut rng, -size, size));
            }
            if i % 97 == 5 {
                // Degenerate: all three vertices on a line.
                let p = mesh.positions[base as usize];
                mesh.positions[base as usize + 2] =
                    p + (mesh.positions[base as usize + 1] - p) * 0.5;
            }
            if i % 101 == 7 {
                mesh.positions[base as usize + 1] = Vec3::splat(f32::NAN);
            }
            mesh.indices.push([base, base + 1, base + 2]);
        }
        mesh.flip_normals = m == 1;
        shapes.push(ShapeGeometry::Mesh(mesh));
        // Interleave spheres between meshes so shape indices are mixed.
        for _ in 0..spheres / 3 {
            shapes.push(ShapeGeometry::Sphere(Sphere {
                center: rand_vec(&mut rng, -4.0, 4.0),
                radius: 0.1 + 0.7 * rng.next_f32(),
                flip_normals: false,
            }));
        }
    }
    shapes
}

/// Random rays through the scene box plus rays starting exactly on sampled surface points.
fn random_rays(shapes: &[ShapeGeometry], seed: u64, n: usize) -> Vec<(Ray, f32)> {
    let mut rng = Pcg32::new(seed, 2);
    let samplers: Vec<ShapeSampler> = shapes.iter().map(ShapeSampler::new).collect();
    (0..n)
        .map(|i| {
            let dir = warp::square_to_uniform_sphere(rng.next_2d());
            let origin = if i % 2 == 0 {
                rand_vec(&mut rng, -7.0, 7.0)
            } else {
                let s = (rng.next_u32() as usize) % shapes.len();
                samplers[s]
                    .sample_position(&shapes[s], rng.next_2d(), rng.next_f32())
                    .p
            };
            let t_max = if i % 3 == 0 {
                2.0 + 10.0 * rng.next_f32()
            } else {
                f32::INFINITY
            };
            (Ray::new(origin, dir), t_max)
        })
        .collect()
}

/// `strict_near`: also require occlusion of segments just past hits at t < 10⁻³ (the self-hits
/// of rays leaving a surface), which needs conservative box tests.
fn check_against_reference(
    strict_near: bool,
    accel: &dyn Accel,
    reference: &BruteForce,
    rays: &[(Ray, f32)],
    name: &str,
) {
    let mut hits = 0;
    for (k, (ray, t_max)) in rays.iter().enumerate() {
        let got = accel.closest_hit(ray, *t_max);
        let want = reference.closest_hit(ray, *t_max);
        match (got, want) {
            (None, None) => {}
            (Some(g), Some(w)) => {
                hits += 1;
                assert_eq!(
                    (g.shape, g.prim),
                    (w.shape, w.prim),
                    "{name} ray {k}: {g:?} vs {w:?}"
                );
                assert!(
                    (g.t - w.t).abs() <= 1e-4 * w.t,
                    "{name} ray {k}: t {} vs {}",
                    g.t,
                    w.t
                );
                assert!((g.bary - w.bary).length() < 1e-4, "{name} ray {k}: bary");
            }
            _ => panic!("{name} ray {k} {ray:?} t_max {t_max}: {got:?} vs {want:?}"),
        }
        assert_eq!(
            accel.occluded(ray, *t_max),
            want.is_some(),
            "{name} ray {k}: occluded"
        );
        if let Some(w) = want {
            // The segment up to just before the hit is free, just after it is not.
            assert!(
                !accel.occluded(ray, w.t * (1.0 - 1e-5)) || w.t < 1e-3,
                "{name} ray {k}"
            );
            assert!(
                accel.occluded(ray, w.t * (1.0 + 1e-5) + 1e-30) || (!strict_near && w.t < 1e-3),
                "{name} ray {k}"
            );
        }
    }
    assert!(
        hits > rays.len() / 10,
        "{name}: the test must exercise hits ({hits})"
    );
}

#[test]
fn bvh_matches_brute_force_on_random_soups() {
    for seed in [1, 2] {
        let shapes = random_scene(seed, 1500, 12);
        let reference = BruteForce::new(&shapes);
        let rays = random_rays(&shapes, seed, 3000);
        let auto = Bvh::new(&shapes);
        // The 8-wide AVX2 hierarchy where this CPU has it; the 4-wide one is checked on its own.
        assert_eq!(
            auto.triangle_width(),
            if super::bvh8::supported() { 8 } else { 4 }
        );
        check_against_reference(true, &auto, &reference, &rays, "bvh");
        let four = Bvh::with_width(&shapes, Width::Four);
        assert_eq!(four.triangle_width(), 4);
        check_against_reference(true, &four, &reference, &rays, "bvh 4-wide");
        check_against_reference(true, build(&shapes).as_ref(), &reference, &rays, "default");
    }
}

#[test]
fn obvhs_backend_matches_brute_force() {
    let shapes = random_scene(3, 800, 6);
    let reference = BruteForce::new(&shapes);
    let rays = random_rays(&shapes, 3, 1500);
    check_against_reference(false, &ObvhsCwBvh::new(&shapes), &reference, &rays, "obvhs");
}

#[test]
fn empty_and_single_primitive_scenes() {
    let ray = Ray::new(Vec3::new(0.0, 0.0, 5.0), -Vec3::Z);
    let empty = Bvh::new(&[]);
    assert!(empty.closest_hit(&ray, f32::INFINITY).is_none());
    assert!(!empty.occluded(&ray, f32::INFINITY));
    let one = Bvh::new(&[ShapeGeometry::Mesh(primitives::rectangle())]);
    let hit = one.closest_hit(&ray, f32::INFINITY).unwrap();
    assert!((hit.t - 5.0).abs() < 1e-6 && hit.shape == 0);
    let nan = Ray::new(Vec3::splat(f32::NAN), -Vec3::Z);
    assert!(one.closest_hit(&nan, f32::INFINITY).is_none());
    let zero = Ray::new(Vec3::ZERO, Vec3::ZERO);
    assert!(one.closest_hit(&zero, f32::INFINITY).is_none());
}

/// Icosphere of `level` subdivisions with shared vertices (unit radius).
fn icosphere(level: u32) -> TriangleMesh {
    let g = (1.0 + 5.0f32.sqrt()) / 2.0;
    let mut positions: Vec<Vec3> = [
        (-1.0, g, 0.0),
        (1.0, g, 0.0),
        (-1.0, -g, 0.0),
        (1.0, -g, 0.0),
        (0.0, -1.0, g),
        (0.0, 1.0, g),
        (0.0, -1.0, -g),
        (0.0, 1.0, -g),
        (g, 0.0, -1.0),
        (g, 0.0, 1.0),
        (-g, 0.0, -1.0),
        (-g, 0.0, 1.0),
    ]
    .iter()
    .map(|&(x, y, z)| Vec3::new(x, y, z).normalize())
    .collect();
    let mut indices: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..level {
        let mut mid = std::collections::HashMap::new();
        let mut midpoint = |a: u32, b: u32, positions: &mut Vec<Vec3>| -> u32 {
            *mid.entry((a.min(b), a.max(b))).or_insert_with(|| {
                positions.push(((positions[a as usize] + positions[b as usize]) * 0.5).normalize());
                positions.len() as u32 - 1
            })
        };
        let mut next = Vec::new();
        for [a, b, c] in indices {
            let ab = midpoint(a, b, &mut positions);
            let bc = midpoint(b, c, &mut positions);
            let ca = midpoint(c, a, &mut positions);
            next.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        indices = next;
    }
    TriangleMesh {
        positions,
        indices,
        ..Default::default()
    }
}

/// Rays from inside closed meshes aimed exactly at vertices and at points of shared edges
/// always hit (a non-watertight test lets some of them slip through the cracks).
#[test]
fn rays_at_shared_edges_and_vertices_never_escape_closed_meshes() {
    let world = Mat4::from_translation(Vec3::new(3.3, -1.7, 0.9))
        * Mat4::from_rotation_x(0.7)
        * Mat4::from_rotation_z(0.3)
        * Mat4::from_scale(Vec3::new(1.3, 0.8, 2.1));
    let mut ico = icosphere(3);
    ico.transform(world);
    let mut cube = primitives::cube();
    cube.transform(world);
    let mut rng = Pcg32::new(11, 4);
    for mesh in [ico, cube] {
        let center = world.transform_point3(Vec3::ZERO);
        let shapes = [ShapeGeometry::Mesh(mesh.clone())];
        let bvh = Bvh::new(&shapes);
        let bvh4 = Bvh::with_width(&shapes, Width::Four);
        let brute = BruteForce::new(&shapes);
        let mut targets: Vec<Vec3> = mesh.positions.clone();
        for tri in &mesh.indices {
            for e in 0..3 {
                let a = mesh.positions[tri[e] as usize];
                let b = mesh.positions[tri[(e + 1) % 3] as usize];
                for s in [0.5, rng.next_f32(), rng.next_f32()] {
                    targets.push(a + (b - a) * s);
                }
            }
        }
        let mut tested = 0;
        for k in 0..4 {
            let origin = center
                + if k == 0 {
                    Vec3::ZERO
                } else {
                    rand_vec(&mut rng, -0.2, 0.2)
                };
            for &target in &targets {
                let ray = Ray::new(origin, (target - origin).normalize());
                for accel in [&bvh as &dyn Accel, &bvh4, &brute] {
                    assert!(
                        accel.closest_hit(&ray, f32::INFINITY).is_some(),
                        "escaped: {ray:?}"
                    );
                    assert!(accel.occluded(&ray, f32::INFINITY), "escaped: {ray:?}");
                }
                tested += 1;
            }
        }
        assert!(tested > 500);
    }
}

/// Whether a ray spawned from barycentrics `bary` of triangle `prim` of `mesh`, in a uniformly
/// random direction, hits the mesh again (`brute` holds the mesh alone).
fn spawned_ray_hits_again(
    mesh: &TriangleMesh,
    brute: &BruteForce,
    prim: usize,
    bary: crate::math::Vec2,
    rng: &mut Pcg32,
) -> bool {
    let sp = mesh.surface_point_at(prim, bary);
    let dir =
        warp::square_to_uniform_sphere(crate::math::Vec2::new(rng.next_f32(), rng.next_f32()));
    let ray = crate::math::spawn_ray(sp.p, sp.ng, dir);
    brute.closest_hit(&ray, f32::INFINITY).is_some()
}

/// Rays spawned (`spawn_ray`) from points of large planes, through the origin and away from it,
/// axis-aligned and tilted, never find their own plane again, on either side. Before the offset
/// grew with the largest coordinate, 1.4% of such rays on a 400 × 400 ground (as in
/// scenes/sunsky) hit it again at t ≈ 2·10⁻⁵, and the BVH hid some of them depending on its
/// tree, so images depended on the build. (Points within a few units of that ground's centre
/// are still not safe: `offset_ray_origin` says why.)
#[test]
fn rays_spawned_from_large_planes_never_hit_them_again() {
    let placements = [
        // scenes/sunsky's ground: rotate x by −90°, scale 400 (vertices y ≈ 0).
        Mat4::from_scale(Vec3::new(400.0, 1.0, 400.0)) * Mat4::from_rotation_x(-FRAC_PI_2),
        // Tilted and moved off the origin.
        Mat4::from_translation(Vec3::new(30.0, -7.0, 120.0))
            * Mat4::from_rotation_z(0.3)
            * Mat4::from_rotation_x(-1.2)
            * Mat4::from_scale(Vec3::splat(250.0)),
        // A plane of unit size far from the origin.
        Mat4::from_translation(Vec3::new(1.0e3, 2.0e3, -500.0)) * Mat4::from_rotation_y(0.8),
    ];
    let mut rng = Pcg32::new(5, 9);
    for (k, world) in placements.iter().enumerate() {
        let mut mesh = primitives::rectangle();
        mesh.transform(*world);
        let shapes = [ShapeGeometry::Mesh(mesh.clone())];
        let brute = BruteForce::new(&shapes);
        let mut self_hits = 0;
        let rays = 20_000;
        for i in 0..rays {
            let prim = i % mesh.indices.len();
            let (u, v) = (rng.next_f32(), rng.next_f32());
            let bary = if u + v > 1.0 {
                crate::math::Vec2::new(1.0 - u, 1.0 - v)
            } else {
                crate::math::Vec2::new(u, v)
            };
            if spawned_ray_hits_again(&mesh, &brute, prim, bary, &mut rng) {
                self_hits += 1;
            }
        }
        assert_eq!(
            self_hits, 0,
            "placement {k}: {self_hits} of {rays} rays hit their plane"
        );
    }
}
