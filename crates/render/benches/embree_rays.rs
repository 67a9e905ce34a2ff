//! Rays/s of manylight's default BVH on rays recorded from a path-traced render
//! ([`render::accel::raydump`] files written by `crates/cli/examples/dump_rays.rs`): the
//! manylight half of the Embree comparison that `scripts/embree_rays.py` runs (the other half,
//! `embree_rays.c` beside this file, traces the same file through Embree 3).
//!
//! `cargo bench -p render --bench embree_rays -- FILE.rays…`. Single thread; closest-hit and
//! occlusion queries are timed separately, each as the median of [`RUNS`] passes over all rays
//! of that kind. Times are the thread's CPU time (`CLOCK_THREAD_CPUTIME_ID`), not wall time,
//! so that other processes on a shared machine do not count against either side. Besides the rates it prints the number of hits and the sum of closest-hit
//! distances, which the script compares with Embree's to check that both traced the same rays
//! through the same triangles. One line per file:
//! `ours FILE tris=N closest=N occluded=N closest_mrays=X occluded_mrays=Y closest_hits=N
//! occluded_hits=N sum_t=X build_s=X width=W` (W the triangle hierarchy's node width);
//! where the default is 8-wide, a second line `ours4 …` for the 4-wide hierarchy.

use render::accel::Accel;
use render::accel::bvh::{Bvh, Width};
use render::accel::raydump::{RayDump, RayKind};
use render::geometry::{ShapeGeometry, TriangleMesh};
use render::math::Ray;
use std::hint::black_box;
use std::time::Instant;

/// CPU time of the calling thread, in seconds.
fn thread_cpu_s() -> f64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid, writable timespec and the clock id is a constant Linux knows.
    unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    ts.tv_sec as f64 + 1e-9 * ts.tv_nsec as f64
}

const RUNS: usize = 5;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn bench(path: &str) -> std::io::Result<()> {
    let dump = RayDump::read(&mut std::io::BufReader::new(std::fs::File::open(path)?))?;
    // One mesh holding every triangle, vertices unshared: the triangles Embree gets.
    let mesh = TriangleMesh {
        positions: dump.triangles.iter().flatten().copied().collect(),
        indices: (0..dump.triangles.len() as u32)
            .map(|i| [3 * i, 3 * i + 1, 3 * i + 2])
            .collect(),
        ..Default::default()
    };
    let shapes = [ShapeGeometry::Mesh(mesh)];
    let of_kind = |k: RayKind| -> Vec<(Ray, f32)> {
        dump.rays
            .iter()
            .filter(|r| r.kind == k)
            .map(|r| (Ray::new(r.origin, r.dir), r.t_max))
            .collect()
    };
    let closest = of_kind(RayKind::Closest);
    let occluded = of_kind(RayKind::Occluded);
    // The default hierarchy ("ours"), and the 4-wide one ("ours4") when the default is wider,
    // alternately in one process so the two compare under the same load.
    let mut widths = vec![("ours", Width::Auto)];
    if render::accel::bvh8::supported() {
        widths.push(("ours4", Width::Four));
    }
    for (label, width) in widths {
        let start = Instant::now();
        let bvh = Bvh::with_width(&shapes, width);
        let build_s = start.elapsed().as_secs_f64();
        let mut closest_hits = 0usize;
        let mut sum_t = 0.0f64;
        let mut rates = Vec::new();
        for _ in 0..RUNS {
            let (mut hits, mut sum) = (0usize, 0.0f64);
            let start = thread_cpu_s();
            for (ray, t_max) in &closest {
                if let Some(h) = bvh.closest_hit(black_box(ray), *t_max) {
                    hits += 1;
                    sum += h.t as f64;
                }
            }
            rates.push(closest.len() as f64 / (thread_cpu_s() - start) / 1e6);
            (closest_hits, sum_t) = (hits, sum);
        }
        let closest_mrays = median(rates);
        let mut occluded_hits = 0usize;
        let mut rates = Vec::new();
        for _ in 0..RUNS {
            let mut hits = 0usize;
            let start = thread_cpu_s();
            for (ray, t_max) in &occluded {
                hits += bvh.occluded(black_box(ray), *t_max) as usize;
            }
            rates.push(occluded.len() as f64 / (thread_cpu_s() - start) / 1e6);
            occluded_hits = hits;
        }
        let occluded_mrays = median(rates);
        println!(
            "{label} {path} tris={} closest={} occluded={} closest_mrays={closest_mrays:.4} \
             occluded_mrays={occluded_mrays:.4} closest_hits={closest_hits} \
             occluded_hits={occluded_hits} sum_t={sum_t:.6e} build_s={build_s:.4} width={}",
            dump.triangles.len(),
            closest.len(),
            occluded.len(),
            bvh.triangle_width()
        );
    }
    Ok(())
}

fn main() {
    let files: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with('-'))
        .collect();
    if files.is_empty() {
        println!("embree_rays: no ray files given (see scripts/embree_rays.py); nothing to do");
        return;
    }
    for f in &files {
        if let Err(e) = bench(f) {
            eprintln!("embree_rays: {f}: {e}");
            std::process::exit(1);
        }
    }
}
