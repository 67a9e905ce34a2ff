//! The published Mitsuba 3 scenes under ../shared/scenes (beside the repository) load with the
//! expected content; without them these tests show as ignored.

mod common;

use std::path::{Path, PathBuf};

use render::bsdf::BsdfModel;
use render::scene::SceneDescription;
use scene::LoadOptions;

/// The `scene.xml` of the shared scene `name`.
fn shared(name: &str) -> PathBuf {
    testkit::shared_dir!()
        .join("scenes")
        .join(name)
        .join("scene.xml")
}

fn load(path: &Path, defines: &[(&str, &str)]) -> SceneDescription {
    let options = LoadOptions {
        defines: defines
            .iter()
            .map(|(a, b)| (a.to_string(), b.to_string()))
            .collect(),
    };
    scene::load_file(path, &options).unwrap_or_else(|e| panic!("{e}"))
}

fn count_models(d: &SceneDescription, f: fn(&BsdfModel) -> bool) -> usize {
    d.bsdfs.iter().filter(|b| f(&b.model)).count()
}

fn emitters(d: &SceneDescription) -> usize {
    d.shapes
        .iter()
        .filter(|s| s.area_radiance.is_some())
        .count()
}

#[test]
#[cfg_attr(no_shared, ignore = "needs ../shared/scenes beside the repository")]
fn cornell_box() {
    let p = shared("cornell-box");
    let d = load(&p, &[]);
    assert_eq!(d.shapes.len(), 8);
    assert_eq!(emitters(&d), 1);
    let light = d.shapes.iter().find(|s| s.name == "Light").unwrap();
    assert_eq!(
        light.area_radiance.as_ref().and_then(|t| t.as_constant()),
        Some(glam::Vec3::new(17.0, 12.0, 4.0))
    );
    assert_eq!(d.bsdfs.len(), 8);
    assert!(d.bsdfs.iter().all(|b| b.two_sided));
    assert_eq!(count_models(&d, |m| matches!(m, BsdfModel::Diffuse(_))), 8);
    assert_eq!(d.camera.perspective().unwrap().fov_deg, 19.5);
    assert_eq!((d.film.width, d.film.height), (1024, 1024));
    assert_eq!(d.spp, 512);
    assert_eq!(d.integrator.kind, "mat");
    assert_eq!(d.integrator.max_depth, 65);
    assert!(matches!(
        d.film.filter,
        render::film::ReconstructionFilter::Tent { radius: 1.0 }
    ));
    assert!(d.warnings.is_empty(), "{:#?}", d.warnings);
    // The camera sits at (0, 1, 6.8) looking down −z.
    let o = d
        .camera
        .world_from_camera()
        .transform_point3(glam::Vec3::ZERO);
    assert_eq!(o, glam::Vec3::new(0.0, 1.0, 6.8));
    let d = load(
        &p,
        &[
            ("resx", "64"),
            ("resy", "48"),
            ("spp", "8"),
            ("integrator", "path"),
        ],
    );
    assert_eq!((d.film.width, d.film.height, d.spp), (64, 48, 8));
    assert_eq!(d.integrator.kind, "path");
}

#[test]
#[cfg_attr(no_shared, ignore = "needs ../shared/scenes beside the repository")]
fn veach_mis() {
    let p = shared("veach-mis");
    let d = load(&p, &[("max_depth", "5")]);
    assert_eq!(d.shapes.len(), 9);
    assert_eq!(emitters(&d), 3);
    let spheres = d
        .shapes
        .iter()
        .filter(|s| matches!(s.geometry, render::geometry::ShapeGeometry::Sphere(_)))
        .count();
    assert_eq!(spheres, 3);
    assert_eq!(
        count_models(&d, |m| matches!(m, BsdfModel::RoughConductor(_))),
        4
    );
    assert_eq!(count_models(&d, |m| matches!(m, BsdfModel::Diffuse(_))), 2);
    let alphas: Vec<f32> = d
        .bsdfs
        .iter()
        .filter_map(|b| match &b.model {
            BsdfModel::RoughConductor(r) => r.alpha_u.as_constant().map(|a| a.x),
            _ => None,
        })
        .collect();
    assert_eq!(alphas, vec![0.01, 0.05, 0.1, 0.25]);
    assert_eq!(d.camera.perspective().unwrap().fov_deg, 35.0);
    assert_eq!((d.film.width, d.film.height), (1280, 720));
    assert_eq!(d.spp, 64);
    assert_eq!(d.integrator.max_depth, 5, "-D overrides the default 3");
    assert_eq!(d.integrator.kind, "path_guiding_integrator");
    assert_eq!(load(&p, &[]).integrator.max_depth, 3);
}

#[test]
#[cfg_attr(no_shared, ignore = "needs ../shared/scenes beside the repository")]
fn veach_bidir() {
    let p = shared("veach-bidir");
    let d = load(&p, &[]);
    assert_eq!(d.shapes.len(), 14);
    assert_eq!(emitters(&d), 2);
    assert_eq!(
        count_models(&d, |m| matches!(m, BsdfModel::Dielectric(_))),
        1
    );
    assert_eq!(
        count_models(&d, |m| matches!(m, BsdfModel::RoughConductor(_))),
        1
    );
    assert_eq!(count_models(&d, |m| matches!(m, BsdfModel::Diffuse(_))), 2);
    let glass = d.bsdfs.iter().find_map(|b| match &b.model {
        BsdfModel::Dielectric(g) => Some((g.eta, b.two_sided)),
        _ => None,
    });
    assert_eq!(glass, Some((1.5, false)));
    assert_eq!(d.integrator.max_depth, 7);
    assert_eq!((d.film.width, d.film.height, d.spp), (1024, 1024, 64));
    // Mesh002 (the glass) has 7936 faces; face_normals meshes have no vertex normals.
    let mesh = |name: &str| match &d.shapes.iter().find(|s| s.name == name).unwrap().geometry {
        render::geometry::ShapeGeometry::Mesh(m) => m.clone(),
        _ => panic!("{name} is not a mesh"),
    };
    assert_eq!(mesh("Glass").indices.len(), 7936);
    assert!(mesh("Wood").normals.is_empty());
    let lamp = mesh("Lamp_0002");
    assert_eq!(lamp.normals.len(), lamp.positions.len());
    assert!(d.warnings.is_empty(), "{:#?}", d.warnings);
}
