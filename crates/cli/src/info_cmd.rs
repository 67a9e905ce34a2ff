//! `manylight info SCENE`: a summary of what was loaded.

use anyhow::Result;
use clap::Args;
use render::geometry::ShapeGeometry;
use std::collections::BTreeMap;
use std::path::PathBuf;

#[derive(Args)]
pub struct InfoArgs {
    /// Scene file (Mitsuba XML).
    scene: PathBuf,
    /// Define or override a scene parameter (`<default name=...>`), e.g. -D spp=64.
    #[arg(short = 'D', value_parser = crate::parse_define)]
    define: Vec<(String, String)>,
}

pub fn run(args: InfoArgs) -> Result<()> {
    let options = scene::LoadOptions {
        defines: args.define,
    };
    let desc = scene::load_file(&args.scene, &options)?;
    println!("scene      {}", args.scene.display());
    let triangles: usize = desc
        .shapes
        .iter()
        .map(|s| match &s.geometry {
            ShapeGeometry::Mesh(m) => m.indices.len(),
            ShapeGeometry::Sphere(_) => 0,
        })
        .sum();
    let spheres = desc
        .shapes
        .iter()
        .filter(|s| matches!(s.geometry, ShapeGeometry::Sphere(_)))
        .count();
    println!(
        "shapes     {} ({} triangles in meshes, {} analytic spheres)",
        desc.shapes.len(),
        triangles,
        spheres
    );
    let mut kinds: BTreeMap<String, usize> = BTreeMap::new();
    for b in &desc.bsdfs {
        let name = b.describe();
        *kinds.entry(name).or_default() += 1;
    }
    let kinds: Vec<String> = kinds.iter().map(|(k, n)| format!("{n}× {k}")).collect();
    println!("bsdfs      {} ({})", desc.bsdfs.len(), kinds.join(", "));
    let mut emitters: Vec<String> = desc
        .shapes
        .iter()
        .filter_map(|s| {
            s.area_radiance.as_ref().map(|t| match t.as_constant() {
                Some(l) => format!("area on '{}' radiance ({}, {}, {})", s.name, l.x, l.y, l.z),
                None => format!("area on '{}' radiance textured", s.name),
            })
        })
        .collect();
    emitters.extend(desc.emitters.iter().map(|e| e.plugin().to_string()));
    println!("emitters   {}", emitters.len());
    for e in &emitters {
        println!("           {e}");
    }
    let c = &desc.camera;
    let origin = c
        .world_from_camera
        .transform_point3(render::math::Vec3::ZERO);
    let forward = c
        .world_from_camera
        .transform_vector3(render::math::Vec3::Z)
        .normalize();
    println!(
        "camera     perspective fov {}° ({:?} axis), at ({:.4}, {:.4}, {:.4}) looking ({:.4}, {:.4}, {:.4})",
        c.fov_deg, c.fov_axis, origin.x, origin.y, origin.z, forward.x, forward.y, forward.z
    );
    println!(
        "film       {}×{}, filter {:?}, {} spp",
        desc.film.width, desc.film.height, desc.film.filter, desc.spp
    );
    println!(
        "integrator {} (max_depth {}, rr_depth {})",
        desc.integrator.kind, desc.integrator.max_depth, desc.integrator.rr_depth
    );
    println!("warnings   {}", desc.warnings.len());
    for w in &desc.warnings {
        println!("  {w}");
    }
    // What summary warnings stand for (each mesh's zero-area triangles), which renders omit.
    if !desc.details.is_empty() {
        println!("details    {}", desc.details.len());
        for d in &desc.details {
            println!("  {d}");
        }
    }
    Ok(())
}
