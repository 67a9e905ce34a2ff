//! Records the ray queries of a path-traced render and writes them, with the scene's triangles,
//! as a [`render::accel::raydump`] file: the input of the Embree comparison
//! (`scripts/embree_rays.py`, `crates/render/benches/embree_rays.rs`).
//!
//! `cargo run --release -p manylight --example dump_rays -- SCENE.xml OUT.rays [--width W]
//! [--height H] [--spp N] [--max-depth D] [--seed S]` (defaults 64 × 64, 4 spp, the scene's
//! depth, seed 0). The render runs on one thread so the rays come in the order one render
//! thread asks them: camera ray, shadow ray, bounce, … per sample, tile by tile.

use anyhow::{Context, Result, bail};
use render::accel::brute::BruteForce;
use render::accel::raydump::{RayDump, RayKind, Recording};
use render::integrator::path::PathTracer;
use render::integrator::{RenderSettings, render};
use render::scene::Scene;
use std::sync::atomic::AtomicBool;

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut positional = Vec::new();
    let (mut width, mut height, mut spp, mut seed) = (64u32, 64u32, 4u32, 0u64);
    let mut max_depth = None;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let mut value = |name: &str| -> Result<String> {
            it.next()
                .cloned()
                .with_context(|| format!("{name} needs a value"))
        };
        match a.as_str() {
            "--width" => width = value(a)?.parse()?,
            "--height" => height = value(a)?.parse()?,
            "--spp" => spp = value(a)?.parse()?,
            "--seed" => seed = value(a)?.parse()?,
            "--max-depth" => max_depth = Some(value(a)?.parse::<i32>()?),
            _ if a.starts_with("--") => bail!("unknown option {a}"),
            _ => positional.push(a.clone()),
        }
    }
    let [scene_path, out] = positional.as_slice() else {
        bail!(
            "usage: dump_rays SCENE.xml OUT.rays [--width W] [--height H] [--spp N] [--max-depth D] [--seed S]"
        );
    };
    let mut desc = scene::load_file(scene_path.as_ref(), &scene::LoadOptions::default())
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    desc.film.width = width;
    desc.film.height = height;
    let integrator = PathTracer {
        max_depth: max_depth.unwrap_or(desc.integrator.max_depth),
        rr_depth: desc.integrator.rr_depth,
        hide_emitters: desc.integrator.hide_emitters,
    };
    let mut scene = Scene::build(desc);
    let triangles = RayDump::triangles_of(
        &scene
            .shapes
            .iter()
            .map(|s| s.geometry.clone())
            .collect::<Vec<_>>(),
    );
    let inner = std::mem::replace(&mut scene.accel, Box::new(BruteForce::new(&[])));
    let recording = Recording::new(inner);
    let log = recording.log();
    scene.accel = Box::new(recording);
    let settings = RenderSettings {
        width,
        height,
        spp,
        seed,
        spp_per_pass: spp,
    };
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build()?;
    let cancel = AtomicBool::new(false);
    pool.install(|| render(&scene, &integrator, &settings, &|_, _| {}, &cancel));
    let rays = log.take();
    let closest = rays.iter().filter(|r| r.kind == RayKind::Closest).count();
    let dump = RayDump { triangles, rays };
    let mut file = std::io::BufWriter::new(
        std::fs::File::create(out).with_context(|| format!("cannot create {out}"))?,
    );
    dump.write(&mut file)?;
    println!(
        "{out}: {} triangles, {} rays ({closest} closest-hit, {} occlusion)",
        dump.triangles.len(),
        dump.rays.len(),
        dump.rays.len() - closest
    );
    Ok(())
}
