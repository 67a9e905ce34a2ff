//! What `manylight info` prints about a loaded scene.

use render::geometry::ShapeGeometry;
use render::scene::SceneDescription;
use std::collections::BTreeMap;
use std::path::Path;

/// The summary of `desc` loaded from `scene`: shapes, BSDFs, emitters, camera, film,
/// integrator, warnings and their details, one item a line.
pub fn describe(scene: &Path, desc: &SceneDescription) -> String {
    let mut s = String::new();
    let mut line = |l: String| {
        s.push_str(&l);
        s.push('\n');
    };
    line(format!("scene      {}", scene.display()));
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
    line(format!(
        "shapes     {} ({} triangles in meshes, {} analytic spheres)",
        desc.shapes.len(),
        triangles,
        spheres
    ));
    let mut kinds: BTreeMap<String, usize> = BTreeMap::new();
    for b in &desc.bsdfs {
        let name = b.describe();
        *kinds.entry(name).or_default() += 1;
    }
    let kinds: Vec<String> = kinds.iter().map(|(k, n)| format!("{n}× {k}")).collect();
    line(format!(
        "bsdfs      {} ({})",
        desc.bsdfs.len(),
        kinds.join(", ")
    ));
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
    line(format!("emitters   {}", emitters.len()));
    for e in &emitters {
        line(format!("           {e}"));
    }
    let c = &desc.camera;
    let world_from_camera = c.world_from_camera();
    let origin = world_from_camera.transform_point3(render::math::Vec3::ZERO);
    let forward = world_from_camera
        .transform_vector3(render::math::Vec3::Z)
        .normalize();
    let view = match c {
        render::camera::Camera::Perspective(p) => {
            format!("perspective fov {}° ({:?} axis)", p.fov_deg, p.fov_axis)
        }
        render::camera::Camera::ThinLens(t) => format!(
            "thinlens fov {}° ({:?} axis), aperture radius {}, focus distance {}",
            t.perspective.fov_deg, t.perspective.fov_axis, t.aperture_radius, t.focus_distance
        ),
        render::camera::Camera::Orthographic(_) => "orthographic".to_string(),
    };
    line(format!(
        "camera     {view}, at ({:.4}, {:.4}, {:.4}) looking ({:.4}, {:.4}, {:.4})",
        origin.x, origin.y, origin.z, forward.x, forward.y, forward.z
    ));
    line(format!(
        "film       {}×{}, filter {:?}, {} spp",
        desc.film.width, desc.film.height, desc.film.filter, desc.spp
    ));
    line(format!(
        "integrator {} (max_depth {}, rr_depth {})",
        desc.integrator.kind, desc.integrator.max_depth, desc.integrator.rr_depth
    ));
    line(format!("warnings   {}", desc.warnings.len()));
    for w in &desc.warnings {
        line(format!("  {w}"));
    }
    // What summary warnings stand for (each mesh's zero-area triangles), which renders omit.
    if !desc.details.is_empty() {
        line(format!("details    {}", desc.details.len()));
        for d in &desc.details {
            line(format!("  {d}"));
        }
    }
    s
}
