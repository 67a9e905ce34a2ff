//! Ray-rate benchmark of the acceleration structures: `cargo bench -p render --bench accel`.
//!
//! Scenes: fields of tessellated spheres (~100k and ~1M triangles) and, when present, the
//! meshes of `/work/shared/scenes/veach-bidir/models/*.obj`. Queries, single-threaded:
//! closest hits and shadow (occluded) segments for coherent camera rays and for incoherent rays
//! between random points. Each figure is the median of 5 runs; build times use all threads.
//! Pass scene names as arguments to run a subset (`cargo bench -p render --bench accel -- 100k`).

use render::accel::Accel;
use render::accel::bvh::Bvh;
use render::accel::obvhs_cwbvh::ObvhsCwBvh;
use render::geometry::{ShapeGeometry, TriangleMesh};
use render::math::{Ray, Vec3, offset_ray_origin};
use render::sampling::{Pcg32, warp};
use std::hint::black_box;
use std::time::Instant;

const RUNS: usize = 5;
const RAYS: usize = 1 << 18;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// An icosphere-like sphere: a latitude/longitude grid of `n` × `2n` quads (4n² triangles).
fn uv_sphere(center: Vec3, radius: f32, n: u32, mesh: &mut TriangleMesh) {
    let base = mesh.positions.len() as u32;
    let m = 2 * n;
    for i in 0..=n {
        let theta = std::f32::consts::PI * i as f32 / n as f32;
        for j in 0..m {
            let phi = 2.0 * std::f32::consts::PI * j as f32 / m as f32;
            let d = Vec3::new(
                theta.sin() * phi.cos(),
                theta.sin() * phi.sin(),
                theta.cos(),
            );
            mesh.positions.push(center + d * radius);
        }
    }
    for i in 0..n {
        for j in 0..m {
            let a = base + i * m + j;
            let b = base + i * m + (j + 1) % m;
            let c = a + m;
            let d = b + m;
            mesh.indices.push([a, c, d]);
            mesh.indices.push([a, d, b]);
        }
    }
}

fn sphere_field(count: usize, n: u32, seed: u64) -> Vec<ShapeGeometry> {
    let mut rng = Pcg32::new(seed, 0);
    let side = (count as f32).cbrt() * 3.0;
    (0..count)
        .map(|_| {
            let mut mesh = TriangleMesh::default();
            let c = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * side;
            uv_sphere(c, 0.5 + rng.next_f32(), n, &mut mesh);
            ShapeGeometry::Mesh(mesh)
        })
        .collect()
}

/// Bench-only OBJ reader: `v` and `f` lines (polygons fanned, `v/vt/vn` and negative indices).
fn read_obj(path: &std::path::Path) -> Option<TriangleMesh> {
    let text = std::fs::read_to_string(path).ok()?;
    let mut mesh = TriangleMesh::default();
    for line in text.lines() {
        let mut it = line.split_whitespace();
        match it.next() {
            Some("v") => {
                let c: Vec<f32> = it.take(3).filter_map(|s| s.parse().ok()).collect();
                if c.len() == 3 {
                    mesh.positions.push(Vec3::new(c[0], c[1], c[2]));
                }
            }
            Some("f") => {
                let n = mesh.positions.len() as i64;
                let idx: Vec<u32> = it
                    .filter_map(|s| s.split('/').next()?.parse::<i64>().ok())
                    .map(|i| if i < 0 { n + i } else { i - 1 })
                    .filter(|&i| i >= 0 && i < n)
                    .map(|i| i as u32)
                    .collect();
                for k in 1..idx.len().saturating_sub(1) {
                    mesh.indices.push([idx[0], idx[k], idx[k + 1]]);
                }
            }
            _ => {}
        }
    }
    Some(mesh)
}

fn veach_bidir() -> Option<Vec<ShapeGeometry>> {
    let shared = testkit::shared_dir::locate(std::path::Path::new(env!("CARGO_MANIFEST_DIR")));
    let mut paths: Vec<_> = std::fs::read_dir(shared.join("scenes/veach-bidir/models"))
        .ok()?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "obj"))
        .collect();
    paths.sort();
    let shapes: Vec<ShapeGeometry> = paths
        .iter()
        .filter_map(|p| read_obj(p))
        .map(ShapeGeometry::Mesh)
        .collect();
    (!shapes.is_empty()).then_some(shapes)
}

fn scene_bounds(shapes: &[ShapeGeometry]) -> (Vec3, Vec3) {
    shapes.iter().fold(
        (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
        |(lo, hi), s| {
            let (a, b) = s.bounds();
            (lo.min(a), hi.max(b))
        },
    )
}

struct RaySets {
    camera: Vec<(Ray, f32)>,
    camera_shadow: Vec<(Ray, f32)>,
    random: Vec<(Ray, f32)>,
    random_shadow: Vec<(Ray, f32)>,
}

fn make_rays(shapes: &[ShapeGeometry], reference: &dyn Accel) -> RaySets {
    let (lo, hi) = scene_bounds(shapes);
    let center = (lo + hi) * 0.5;
    let extent = hi - lo;
    let eye = center + Vec3::new(0.3, 0.4, 1.2) * extent.length();
    let forward = (center - eye).normalize();
    let right = forward.cross(Vec3::Y).normalize();
    let up = right.cross(forward);
    let res = (RAYS as f64).sqrt() as usize;
    let fov = 0.45f32;
    let mut camera = Vec::with_capacity(RAYS);
    for y in 0..res {
        for x in 0..res {
            let sx = ((x as f32 + 0.5) / res as f32 * 2.0 - 1.0) * fov;
            let sy = ((y as f32 + 0.5) / res as f32 * 2.0 - 1.0) * fov;
            camera.push((
                Ray::new(eye, (forward + right * sx + up * sy).normalize()),
                f32::INFINITY,
            ));
        }
    }
    // Shadow rays from the camera hits to a light above the scene.
    let light = center + Vec3::new(0.1, 0.6, 0.2) * extent.length();
    let mut camera_shadow = Vec::new();
    for (ray, _) in &camera {
        if let Some(h) = reference.closest_hit(ray, f32::INFINITY) {
            let p = ray.at(h.t);
            let sp = shapes[h.shape as usize].surface_point(&h);
            let d = light - p;
            let o = offset_ray_origin(p, sp.ng, d);
            let len = (light - o).length();
            camera_shadow.push((Ray::new(o, (light - o) / len), len));
        }
    }
    let mut rng = Pcg32::new(42, 7);
    let point =
        |rng: &mut Pcg32| lo + Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * extent;
    let random = (0..RAYS)
        .map(|_| {
            let o = point(&mut rng);
            (
                Ray::new(o, warp::square_to_uniform_sphere(rng.next_2d())),
                f32::INFINITY,
            )
        })
        .collect();
    let random_shadow = (0..RAYS)
        .map(|_| {
            let a = point(&mut rng);
            let b = point(&mut rng);
            let len = (b - a).length();
            (Ray::new(a, (b - a) / len), len)
        })
        .collect();
    RaySets {
        camera,
        camera_shadow,
        random,
        random_shadow,
    }
}

/// Median rays per second (millions) of closest-hit or occlusion queries.
fn rate(accel: &dyn Accel, rays: &[(Ray, f32)], occlusion: bool) -> f64 {
    let mut runs = Vec::new();
    for _ in 0..RUNS {
        let start = Instant::now();
        let mut count = 0usize;
        for (ray, t_max) in rays {
            if occlusion {
                count += accel.occluded(ray, *t_max) as usize;
            } else {
                count += accel.closest_hit(ray, *t_max).is_some() as usize;
            }
        }
        black_box(count);
        runs.push(rays.len() as f64 / start.elapsed().as_secs_f64() / 1e6);
    }
    median(runs)
}

fn bench_scene(name: &str, shapes: Vec<ShapeGeometry>) {
    let tris: usize = shapes
        .iter()
        .map(|s| match s {
            ShapeGeometry::Mesh(m) => m.indices.len(),
            ShapeGeometry::Sphere(_) => 0,
        })
        .sum();
    println!("\n## {name}: {} shapes, {tris} triangles", shapes.len());
    let time = |f: &dyn Fn() -> Box<dyn Accel>| {
        let start = Instant::now();
        let a = f();
        (a, start.elapsed().as_secs_f64())
    };
    let (ours, t_ours) = time(&|| Box::new(Bvh::new(&shapes)));
    let (theirs, t_theirs) = time(&|| Box::new(ObvhsCwBvh::new(&shapes)));
    let rays = make_rays(&shapes, ours.as_ref());
    println!(
        "| query (Mrays/s, 1 thread) | manylight BVH4 | obvhs CWBVH | BVH4 / CWBVH |\n|---|---|---|---|"
    );
    println!(
        "| build (s, {} threads) | {t_ours:.3} | {t_theirs:.3} | {:.2} |",
        rayon::current_num_threads(),
        t_theirs / t_ours
    );
    for (label, set, occ) in [
        ("camera closest", &rays.camera, false),
        ("camera shadow", &rays.camera_shadow, true),
        ("random closest", &rays.random, false),
        ("random shadow", &rays.random_shadow, true),
    ] {
        let a = rate(ours.as_ref(), set, occ);
        let b = rate(theirs.as_ref(), set, occ);
        println!(
            "| {label} ({} rays) | {a:.2} | {b:.2} | {:.2} |",
            set.len(),
            a / b
        );
    }
}

fn main() {
    let filter: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with('-'))
        .collect();
    let wanted = |n: &str| filter.is_empty() || filter.iter().any(|f| n.contains(f.as_str()));
    if wanted("veach-bidir") {
        match veach_bidir() {
            Some(s) => bench_scene("veach-bidir", s),
            None => println!("(veach-bidir models not found; skipped)"),
        }
    }
    if wanted("spheres-100k") {
        bench_scene("spheres-100k", sphere_field(98, 16, 1));
    }
    if wanted("spheres-1M") {
        bench_scene("spheres-1M", sphere_field(977, 16, 2));
    }
}
