//! What loads: parameters, includes, transforms, shapes, BSDFs, the sensor and warnings.

mod common;

use std::path::Path;

use glam::{Mat4, Vec3, Vec4};
use render::bsdf::BsdfModel;
use render::camera::FovAxis;
use render::film::ReconstructionFilter;
use render::geometry::ShapeGeometry;
use scene::LoadOptions;

use common::{load, load_in, scene, temp_dir};

fn camera_matrix(transform_children: &str) -> Mat4 {
    let xml = scene(&format!(
        "<sensor type=\"perspective\"><float name=\"fov\" value=\"45\"/>\
         <transform name=\"to_world\">{transform_children}</transform></sensor>"
    ));
    load(&xml)
        .unwrap_or_else(|e| panic!("{e}"))
        .camera
        .world_from_camera()
}

fn assert_mat(a: Mat4, b: Mat4) {
    assert!(a.abs_diff_eq(b, 1e-6), "\n{a}\n!=\n{b}");
}

#[test]
fn transforms_compose_in_document_order() {
    // translate then rotate: R · T. Rotating (1,0,0) by 90° about z gives (0,1,0).
    let rt = camera_matrix("<translate x=\"1\"/><rotate z=\"1\" angle=\"90\"/>");
    let expected_rt = Mat4::from_cols(
        Vec4::new(0.0, 1.0, 0.0, 0.0),
        Vec4::new(-1.0, 0.0, 0.0, 0.0),
        Vec4::new(0.0, 0.0, 1.0, 0.0),
        Vec4::new(0.0, 1.0, 0.0, 1.0),
    );
    assert_mat(rt, expected_rt);
    // rotate then translate: T · R keeps the translation (1,0,0).
    let tr = camera_matrix("<rotate value=\"0 0 1\" angle=\"90\"/><translate value=\"1 0 0\"/>");
    let expected_tr = Mat4::from_cols(
        Vec4::new(0.0, 1.0, 0.0, 0.0),
        Vec4::new(-1.0, 0.0, 0.0, 0.0),
        Vec4::new(0.0, 0.0, 1.0, 0.0),
        Vec4::new(1.0, 0.0, 0.0, 1.0),
    );
    assert_mat(tr, expected_tr);
    // scale: one value is uniform, missing components default to 1.
    assert_mat(
        camera_matrix("<scale value=\"2\"/>"),
        Mat4::from_scale(Vec3::splat(2.0)),
    );
    assert_mat(
        camera_matrix("<scale y=\"3\"/><translate y=\"1\"/>"),
        Mat4::from_cols(
            Vec4::X,
            Vec4::Y * 3.0,
            Vec4::Z,
            Vec4::new(0.0, 1.0, 0.0, 1.0),
        ),
    );
    // a 3×3 matrix is the linear part.
    assert_mat(
        camera_matrix("<matrix value=\"0 -1 0 1 0 0 0 0 1\"/>"),
        Mat4::from_rotation_z(std::f32::consts::FRAC_PI_2),
    );
}

#[test]
fn lookat_basis_is_mitsubas() {
    let m = camera_matrix("<lookat origin=\"1, 2, 3\" target=\"1 2 2\" up=\"0 1 0\"/>");
    // dir = −z; left = up × dir = y × (−z) = −x; up' = dir × left = +y.
    let expected = Mat4::from_cols(
        Vec4::new(-1.0, 0.0, 0.0, 0.0),
        Vec4::new(0.0, 1.0, 0.0, 0.0),
        Vec4::new(0.0, 0.0, -1.0, 0.0),
        Vec4::new(1.0, 2.0, 3.0, 1.0),
    );
    assert_mat(m, expected);
    // A lookat after a translation composes (translation applied first, then replaced frame).
    let m = camera_matrix(
        "<translate z=\"1\"/><lookat origin=\"0 0 0\" target=\"1 0 0\" up=\"0 0 1\"/>",
    );
    // dir = +x, left = z × x = +y, up' = x × y = +z; local (0,0,1) → (0,0,1) → lookat → dir.
    assert!((m.transform_point3(Vec3::ZERO) - Vec3::X).length() < 1e-6);
}

#[test]
fn defaults_defines_and_type_substitution() {
    let xml = scene(
        "<default name=\"integrator\" value=\"path\"/>\n<default name=\"d\" value=\"4\"/>\n\
         <integrator type=\"$integrator\"><integer name=\"max_depth\" value=\"$d\"/>\
         <string name=\"note\" value=\"x$d-y\"/></integrator>",
    );
    let d = load(&xml).unwrap();
    assert_eq!(d.integrator.kind, "path");
    assert_eq!(d.integrator.max_depth, 4);
    assert_eq!(d.integrator.rr_depth, 5);
    assert!(!d.integrator.hide_emitters);
    // The base properties are read by the loader; the rest go on, located, to the integrator.
    let props: Vec<(&str, &str, &str)> = d
        .integrator
        .properties
        .iter()
        .map(|p| (p.name.as_str(), p.value.as_str(), p.origin.as_str()))
        .collect();
    assert_eq!(props, vec![("note", "x4-y", "test.xml:4:70")]);
    let opts = LoadOptions {
        defines: vec![
            ("integrator".into(), "vpl".into()),
            ("unused".into(), "1".into()),
        ],
    };
    let d = scene::load_str(&xml, Path::new("t.xml"), &opts).unwrap();
    assert_eq!(d.integrator.kind, "vpl");
    assert!(
        d.warnings
            .iter()
            .any(|w| w.contains("warning: unused parameter 'unused'")),
        "{:?}",
        d.warnings
    );
}

#[test]
fn spheres_bsdfs_and_emitters() {
    let xml = scene(
        r#"<bsdf type="roughconductor" id="metal">
  <string name="material" value="Au"/>
  <string name="distribution" value="ggx"/>
  <float name="alpha_u" value="0.2"/><float name="alpha_v" value="0.3"/>
</bsdf>
<shape type="sphere">
  <point name="center" x="1" y="2" z="3"/>
  <float name="radius" value="0.5"/>
  <transform name="to_world"><scale value="2"/><translate x="10"/></transform>
  <ref id="metal"/>
</shape>
<shape type="sphere">
  <boolean name="flip_normals" value="true"/>
  <emitter type="area"><float name="radiance" value="3"/></emitter>
</shape>
<shape type="sphere">
  <bsdf type="dielectric"><string name="int_ior" value="water"/></bsdf>
</shape>
<shape type="sphere"><bsdf type="conductor"/></shape>"#,
    );
    let d = load(&xml).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(d.shapes.len(), 4);
    let ShapeGeometry::Sphere(s) = &d.shapes[0].geometry else {
        panic!()
    };
    assert_eq!((s.center, s.radius), (Vec3::new(12.0, 4.0, 6.0), 1.0));
    assert_eq!(
        d.shapes[1]
            .area_radiance
            .as_ref()
            .and_then(|t| t.as_constant()),
        Some(Vec3::splat(3.0))
    );
    let ShapeGeometry::Sphere(s) = &d.shapes[1].geometry else {
        panic!()
    };
    assert!(s.flip_normals);
    // Shape 1, an emitter naming no BSDF, gets Mitsuba's all-absorbing diffuse.
    let BsdfModel::Diffuse(diffuse) = &d.bsdfs[d.shapes[1].bsdf].model else {
        panic!()
    };
    assert_eq!(diffuse.reflectance.as_constant(), Some(Vec3::ZERO));
    let BsdfModel::RoughConductor(r) = &d.bsdfs[d.shapes[0].bsdf].model else {
        panic!()
    };
    assert_eq!(
        (r.alpha_u.as_constant(), r.alpha_v.as_constant()),
        (Some(Vec3::splat(0.2)), Some(Vec3::splat(0.3)))
    );
    assert_eq!(r.distribution, render::bsdf::MicrofacetDistribution::Ggx);
    assert_eq!(r.eta, Vec3::new(0.143036, 0.375307, 1.442045));
    assert!(r.sample_visible);
    let BsdfModel::Dielectric(g) = &d.bsdfs[d.shapes[2].bsdf].model else {
        panic!()
    };
    assert!((g.eta - 1.3330 / 1.000277).abs() < 1e-6);
    let BsdfModel::Conductor(c) = &d.bsdfs[d.shapes[3].bsdf].model else {
        panic!()
    };
    assert_eq!((c.eta, c.k), (Vec3::ZERO, Vec3::ONE));
    assert!(
        d.warnings.iter().any(|w| w.contains("no sensor")),
        "{:?}",
        d.warnings
    );
    assert_eq!(d.spp, 4);
}

#[test]
fn sensor_film_filter_and_sampler() {
    let xml = scene(
        r#"<sensor type="perspective">
  <float name="fov" value="30"/><string name="fov_axis" value="smaller"/>
  <float name="near_clip" value="0.5"/>
  <sampler type="stratified"><integer name="sample_count" value="9"/></sampler>
  <film type="hdrfilm"><integer name="width" value="32"/>
    <rfilter type="gaussian"><float name="stddev" value="0.25"/></rfilter></film>
  <float name="shutter_close" value="1"/>
</sensor>"#,
    );
    let d = load(&xml).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        (
            d.camera.perspective().unwrap().fov_deg,
            d.camera.perspective().unwrap().fov_axis
        ),
        (30.0, FovAxis::Smaller)
    );
    assert_eq!(
        (
            d.camera.perspective().unwrap().near_clip,
            d.camera.perspective().unwrap().far_clip
        ),
        (0.5, 1e4)
    );
    assert_eq!((d.film.width, d.film.height, d.spp), (32, 576, 9));
    assert_eq!(
        d.film.filter,
        ReconstructionFilter::Gaussian {
            stddev: 0.25,
            radius: 1.0
        }
    );
    let w = d.warnings.join("\n");
    assert!(
        w.contains("test.xml:8:3: warning: unused property 'shutter_close'"),
        "{w}"
    );
    assert!(
        w.contains("test.xml:5:3: warning: sampler 'stratified'"),
        "{w}"
    );
    // No rfilter → gaussian; no fov → 50mm focal length along the diagonal.
    let d = load(&scene(
        "<sensor type=\"perspective\"><film type=\"hdrfilm\"/></sensor>",
    ))
    .unwrap();
    assert_eq!(
        d.film.filter,
        ReconstructionFilter::Gaussian {
            stddev: 0.5,
            radius: 2.0
        }
    );
    assert_eq!(d.camera.perspective().unwrap().fov_axis, FovAxis::Diagonal);
    assert!(
        (d.camera.perspective().unwrap().fov_deg - 46.793).abs() < 1e-2,
        "{}",
        d.camera.perspective().unwrap().fov_deg
    );
}

#[test]
fn include_splices_children_and_parameters_reach_it() {
    let dir = temp_dir("include");
    std::fs::create_dir_all(dir.join("sub")).unwrap();
    std::fs::write(
        dir.join("sub/part.xml"),
        scene("<shape type=\"sphere\"><float name=\"radius\" value=\"$r\"/></shape>"),
    )
    .unwrap();
    let xml = scene(
        "<default name=\"r\" value=\"2\"/><include filename=\"sub/part.xml\"/>\n<shape type=\"sphere\"/>",
    );
    let d = load_in(&dir, "main.xml", &xml).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(d.shapes.len(), 2);
    let ShapeGeometry::Sphere(s) = &d.shapes[0].geometry else {
        panic!()
    };
    assert_eq!(s.radius, 2.0);
}

#[test]
fn obj_meshes_load_relative_to_the_scene() {
    let dir = temp_dir("obj");
    std::fs::write(
        dir.join("quad.obj"),
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nf 1/1 2/2 3/3 4/4\n",
    )
    .unwrap();
    let xml = scene(
        "<shape type=\"obj\" id=\"q\"><string name=\"filename\" value=\"quad.obj\"/></shape>\n\
         <shape type=\"obj\"><string name=\"filename\" value=\"quad.obj\"/>\
         <boolean name=\"face_normals\" value=\"true\"/></shape>",
    );
    let d = load_in(&dir, "s.xml", &xml).unwrap_or_else(|e| panic!("{e}"));
    let ShapeGeometry::Mesh(m) = &d.shapes[0].geometry else {
        panic!()
    };
    assert_eq!(d.shapes[0].name, "q");
    assert_eq!(m.indices.len(), 2);
    assert_eq!(m.normals, vec![Vec3::Z; 4], "recomputed, angle weighted");
    assert_eq!(m.uvs[2], glam::Vec2::new(1.0, 0.0), "v flipped");
    let ShapeGeometry::Mesh(m) = &d.shapes[1].geometry else {
        panic!()
    };
    assert!(m.normals.is_empty());
}

#[test]
fn old_versions_are_upgraded_to_snake_case() {
    let xml = "<scene version=\"0.5.0\"><integrator type=\"path\">\
               <integer name=\"maxDepth\" value=\"3\"/></integrator>\
               <bsdf type=\"dielectric\" id=\"g\"><float name=\"intIOR\" value=\"1.5\"/>\
               <float name=\"extIOR\" value=\"1\"/></bsdf></scene>";
    let d = load(xml).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(d.integrator.max_depth, 3);
    assert!(
        !d.warnings.iter().any(|w| w.contains("unused property")),
        "{:?}",
        d.warnings
    );
}

#[test]
fn rectangles_and_cubes_need_primitives() {
    let xml = scene(
        "<shape type=\"rectangle\"><transform name=\"to_world\"><translate z=\"2\"/></transform>\
         <boolean name=\"flip_normals\" value=\"true\"/></shape><shape type=\"cube\"/><shape type=\"disk\"/>",
    );
    let d = load(&xml).unwrap_or_else(|e| panic!("{e}"));
    let ShapeGeometry::Mesh(m) = &d.shapes[0].geometry else {
        panic!()
    };
    assert!(m.flip_normals);
    assert!(m.positions.iter().all(|p| (p.z - 2.0).abs() < 1e-6));
    assert_eq!(d.shapes.len(), 3);
}

/// A rectangle under a mirroring transform keeps Mitsuba's analytic normal (inverse transpose of
/// +z), so an area light on it still emits towards that side.
#[test]
fn mirrored_rectangle_keeps_the_inverse_transpose_normal() {
    use render::geometry::{Hit, ShapeGeometry};
    let xml = r#"<scene version="3.0.0">
        <shape type="rectangle">
            <transform name="to_world"><scale x="-1" y="1" z="1"/><translate z="2"/></transform>
        </shape>
    </scene>"#;
    let desc =
        scene::load_str(xml, std::path::Path::new("mirror.xml"), &Default::default()).unwrap();
    let ShapeGeometry::Mesh(m) = &desc.shapes[0].geometry else {
        panic!("rectangle is a mesh")
    };
    for prim in 0..m.indices.len() as u32 {
        let hit = Hit {
            t: 1.0,
            shape: 0,
            prim,
            bary: render::math::Vec2::new(0.2, 0.3),
        };
        let sp = desc.shapes[0].geometry.surface_point(&hit);
        // Inverse transpose of diag(−1, 1, 1) maps +z to +z.
        assert!(
            (sp.ng - render::math::Vec3::Z).length() < 1e-5,
            "normal {:?}",
            sp.ng
        );
        assert!(sp.shading.n.dot(sp.ng) > 0.99);
    }
}
