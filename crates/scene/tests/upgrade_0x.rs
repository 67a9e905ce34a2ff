//! Mitsuba 0.5/0.6 scene files: the version upgrade (as Mitsuba 3's `upgrade_tree`), the 0.5
//! plugins and options accepted with warnings, media dropped, and the two shared 0.5 scenes.

mod common;

use std::path::Path;
use std::sync::Arc;

use render::geometry::ShapeGeometry;
use scene::ir::Element;
use scene::passes::{self, Context};

use common::{load, temp_dir};

/// Runs the tree passes over `xml` (as `test.xml`) and returns the tree and the warnings.
fn passes(xml: &str) -> (Element, Vec<String>) {
    let mut ctx = Context::default();
    let root = passes::load_document(xml, Arc::from(Path::new("test.xml")), &mut ctx)
        .unwrap_or_else(|e| panic!("{e}"));
    (root, ctx.warnings)
}

fn find<'a>(e: &'a Element, f: &dyn Fn(&Element) -> bool) -> Vec<&'a Element> {
    let mut out = Vec::new();
    if f(e) {
        out.push(e);
    }
    for c in &e.children {
        out.extend(find(c, f));
    }
    out
}

fn names(e: &Element) -> Vec<String> {
    find(e, &|c| c.attr("name").is_some())
        .iter()
        .filter_map(|c| c.attr_value("name").map(str::to_string))
        .collect()
}

const OLD: &str = r#"<?xml version="1.0" encoding="utf-8"?>
<scene version="0.5.0">
  <default name="sampleCount" value="8"/>
  <integrator type="volpath">
    <integer name="maxDepth" value="7"/>
    <boolean name="strictNormals" value="true"/>
  </integrator>
  <sensor type="perspective">
    <float name="fov" value="45"/>
    <transform name="toWorld"><lookAt origin="0 0 5" target="0 0 0" up="0 1 0"/></transform>
    <sampler type="sobol"><integer name="sampleCount" value="$sampleCount"/></sampler>
    <film type="ldrfilm">
      <integer name="width" value="64"/><integer name="height" value="32"/>
      <string name="fileFormat" value="png"/><string name="pixelFormat" value="rgb"/>
      <float name="gamma" value="2.2"/><boolean name="banner" value="false"/>
      <rfilter type="box"/>
    </film>
  </sensor>
  <bsdf type="diffuse" id="_wall">
    <rgb name="diffuseReflectance" value="0.2 0.4 0.6"/>
  </bsdf>
  <bsdf type="conductor" id="metal">
    <float name="extEta" value="1"/>
    <rgb name="specularReflectance" value="1"/>
  </bsdf>
  <bsdf type="roughconductor" id="brushed">
    <float name="extEta" value="1.5"/>
  </bsdf>
  <shape type="sphere">
    <ref id="_wall"/>
    <medium type="homogeneous" name="interior">
      <rgb name="sigmaA" value="0.5, 0.2, 0.4"/>
    </medium>
  </shape>
  <medium type="homogeneous" id="fog"/>
  <shape type="sphere">
    <point name="center" x="3" y="0" z="0"/>
    <ref name="exterior" id="fog"/>
    <ref id="metal"/>
  </shape>
  <shape type="sphere"><point name="center" x="-3" y="0" z="0"/><ref id="brushed"/></shape>
</scene>
"#;

#[test]
fn names_follow_mitsubas_upgrade() {
    let (root, warnings) = passes(OLD);
    let n = names(&root);
    for expected in [
        "max_depth",
        "strict_normals",
        "to_world",
        "sample_count",
        "file_format",
        "pixel_format",
        "reflectance",
        "specular_reflectance",
    ] {
        assert!(n.iter().any(|x| x == expected), "{expected} not in {n:?}");
    }
    // No camelCase is left, `diffuse_reflectance` became `reflectance` on the diffuse BSDF, and
    // the ext_eta floats are gone.
    assert!(
        n.iter().all(|x| x.chars().all(|c| !c.is_ascii_uppercase())),
        "{n:?}"
    );
    assert!(
        !n.iter()
            .any(|x| x == "diffuse_reflectance" || x == "ext_eta"),
        "{n:?}"
    );
    assert_eq!(find(&root, &|c| c.tag == "lookat").len(), 1);
    assert!(find(&root, &|c| c.tag == "lookAt").is_empty());
    // The reserved id and its reference are renamed alike.
    let ids: Vec<_> = find(&root, &|c| c.attr_value("id") == Some("ID_wall__UPGR"));
    assert_eq!(ids.len(), 2, "the bsdf and the ref");
    // Media are gone, with their references.
    assert!(find(&root, &|c| c.tag == "medium").is_empty());
    assert!(find(&root, &|c| c.attr_value("id") == Some("fog")).is_empty());
    let w = warnings.join("\n");
    assert!(
        w.contains("changing identifier '_wall' to 'ID_wall__UPGR'"),
        "{w}"
    );
    assert!(w.contains("ext_eta = 1.5 is ignored"), "{w}");
    assert!(!w.contains("ext_eta = 1 "), "{w}");
    assert_eq!(
        w.matches("participating media are not supported").count(),
        3,
        "{w}"
    );
    assert!(
        w.contains("test.xml:31:5: warning: <medium type=\"homogeneous\"> ('interior' of <shape>)"),
        "{w}"
    );
    assert!(
        w.contains("test.xml:38:5: warning: reference to medium 'fog' is ignored"),
        "{w}"
    );
}

#[test]
fn old_scene_loads_with_the_expected_warnings() {
    let d = load(OLD).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((d.film.width, d.film.height), (64, 32));
    assert!(matches!(
        d.film.filter,
        render::film::ReconstructionFilter::Box { .. }
    ));
    assert_eq!(d.spp, 8);
    assert_eq!(d.integrator.kind, "volpath");
    assert_eq!(d.integrator.max_depth, 7);
    assert_eq!(d.shapes.len(), 3);
    // The camera looks from (0, 0, 5) along −z.
    let o = d
        .camera
        .world_from_camera()
        .transform_point3(glam::Vec3::ZERO);
    assert!((o - glam::Vec3::new(0.0, 0.0, 5.0)).length() < 1e-6);
    let w = d.warnings.join("\n");
    for needle in [
        "strict_normals = true is not supported",
        "sampler 'sobol' is read for its sample_count only",
        "ldrfilm is read as an hdrfilm",
        "ext_eta = 1.5 is ignored",
        "participating media are not supported",
    ] {
        assert!(w.contains(needle), "'{needle}' missing in:\n{w}");
    }
    // The ldrfilm's tone-mapping options and the 0.5 names are all consumed.
    assert!(!w.contains("unused property"), "{w}");
    assert!(!w.contains("never used"), "{w}");
}

#[test]
fn uv_offsets_and_scales_become_to_uv() {
    let (root, _) = passes(
        r#"<scene version="0.6.0"><texture type="checkerboard" id="c">
             <float name="uoffset" value="0.5"/><float name="vscale" value="4"/>
           </texture><texture type="checkerboard" id="d"><float name="uscale" value="2"/></texture></scene>"#,
    );
    let t = find(&root, &|c| c.tag == "transform");
    assert_eq!(t.len(), 2);
    assert_eq!(t[0].attr_value("name"), Some("to_uv"));
    let ops: Vec<(&str, Option<&str>, Option<&str>)> = t[0]
        .children
        .iter()
        .map(|c| (c.tag.as_str(), c.attr_value("x"), c.attr_value("y")))
        .collect();
    assert_eq!(
        ops,
        vec![
            ("translate", Some("0.5"), Some("0")),
            ("scale", Some("1"), Some("4"))
        ]
    );
    assert_eq!(t[1].children.len(), 1);
    assert_eq!(t[1].children[0].tag, "scale");
    assert!(find(&root, &|c| c.tag == "float").is_empty());
}

#[test]
fn version_3_files_are_not_upgraded() {
    // maxRadius is not upgraded in a 3.0 file, and max_radius (its 0.6 upgrade) is no sphere
    // parameter in Mitsuba 3 either: both are unreferenced-property errors, naming the name read.
    let e = load(
        "<scene version=\"3.0.0\"><shape type=\"sphere\"><float name=\"maxRadius\" value=\"1\"/></shape></scene>",
    )
    .expect_err("loaded");
    assert!(
        e.to_string().contains("unreferenced property 'maxRadius'"),
        "{e}"
    );
    let e = load(
        "<scene version=\"0.6.0\"><shape type=\"sphere\"><float name=\"maxRadius\" value=\"1\"/></shape></scene>",
    )
    .expect_err("loaded");
    assert!(
        e.to_string().contains("unreferenced property 'max_radius'"),
        "{e}"
    );
}

#[test]
fn old_mesh_shapes_take_upgraded_names() {
    let dir = temp_dir("upgrade-mesh");
    std::fs::write(
        dir.join("m.obj"),
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nvn 0 0 1\nvn 0 0 1\nf 1//1 2//2 3//3\n",
    )
    .unwrap();
    let d = common::load_in(
        &dir,
        "s.xml",
        r#"<scene version="0.5.0"><shape type="obj"><string name="filename" value="m.obj"/>
           <boolean name="faceNormals" value="true"/><boolean name="flipNormals" value="true"/>
           <transform name="toWorld"><translate x="1"/></transform></shape></scene>"#,
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let ShapeGeometry::Mesh(m) = &d.shapes[0].geometry else {
        panic!("not a mesh");
    };
    assert!(m.normals.is_empty() && m.flip_normals);
    assert_eq!(m.positions[0], glam::Vec3::X);
}

/// Loads a shared 0.5 scene. Until the BSDF, texture and emitter plugins it uses exist, the load
/// stops at the first of them; the error must then be exactly that. Otherwise the passes' effects
/// are checked on the loaded scene.
fn shared_old_scene(name: &str, film: (u32, u32), media_warnings: usize) {
    let path = testkit::shared_dir!()
        .join("scenes")
        .join(name)
        .join("scene.xml");
    let text = std::fs::read_to_string(&path).unwrap();
    // The tree passes alone: upgraded names, no media.
    let mut ctx = Context::default();
    let root = passes::load_document(&text, Arc::from(path.as_path()), &mut ctx)
        .unwrap_or_else(|e| panic!("{e}"));
    let n = names(&root);
    assert!(
        n.iter().all(|x| x.chars().all(|c| !c.is_ascii_uppercase())),
        "{n:?}"
    );
    assert!(n.iter().any(|x| x == "to_world") && n.iter().any(|x| x == "face_normals"));
    assert!(find(&root, &|c| c.tag == "medium").is_empty());
    let media = ctx
        .warnings
        .iter()
        .filter(|w| w.contains("participating media"))
        .count();
    assert_eq!(media, media_warnings, "{:#?}", ctx.warnings);
    // The object graph: the film, sampler and integrator as read by our plugins.
    match scene::load_file(&path, &Default::default()) {
        Err(e) => {
            let s = e.to_string();
            let allowed = [
                "unsupported bsdf plugin",
                "unsupported texture plugin",
                "unsupported emitter plugin",
            ];
            assert!(
                allowed.iter().any(|a| s.contains(a)),
                "the load may only stop at a BSDF, texture or emitter plugin not yet written: {s}"
            );
            assert!(s.starts_with(&format!("{}:", path.display())), "{s}");
        }
        Ok(d) => {
            assert_eq!((d.film.width, d.film.height), film);
            assert_eq!(d.spp, 64);
            let w = d.warnings.join("\n");
            assert!(w.contains("ldrfilm is read as an hdrfilm"), "{w}");
            assert!(w.contains("sampler 'sobol'"), "{w}");
            assert!(w.contains("strict_normals = true"), "{w}");
            assert_eq!(
                w.matches("participating media").count(),
                media_warnings,
                "{w}"
            );
        }
    }
}

#[test]
#[cfg_attr(no_shared, ignore = "needs ../shared/scenes beside the repository")]
fn shared_staircase2() {
    shared_old_scene("staircase2", (1024, 1024), 1);
}

#[test]
#[cfg_attr(no_shared, ignore = "needs ../shared/scenes beside the repository")]
fn shared_living_room() {
    shared_old_scene("living-room", (1280, 720), 0);
}

/// A 0.x `<rotate>` axis is normalised (Mitsuba 0.x's rigid rotation); the same axis in a 3.x
/// file is used as written (Mitsuba 3's matrix, which also rotates and scales).
#[test]
fn rotate_axis_is_normalised_in_0x_files_only() {
    let cube = |version: &str| {
        let d = load(&format!(
            r#"<scene version="{version}"><shape type="cube"><transform name="to_world">
  <rotate x="1" y="1" angle="12"/></transform></shape></scene>"#
        ))
        .unwrap();
        let ShapeGeometry::Mesh(m) = &d.shapes[0].geometry else {
            panic!()
        };
        m.positions.clone()
    };
    // A rigid rotation keeps every corner of [−1, 1]³ at distance √3 from the centre.
    for p in cube("0.6.0") {
        assert!((p.length() - 3f32.sqrt()).abs() < 1e-5, "{p:?}");
    }
    // Mitsuba 3.9.1 puts the first corner of its cube at (0.770236, −0.770236, −1.393971).
    let p = cube("3.0.0")[0];
    let mitsuba = render::math::Vec3::new(0.77023596, -0.77023596, -1.393971);
    assert!((p - mitsuba).length() < 1e-5, "{p:?}");
}
