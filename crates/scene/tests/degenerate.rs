//! Degenerate geometry is skipped with a warning, never an error or a NaN later: zero-area
//! triangles are dropped from their mesh (one summary warning for all meshes, each mesh in the
//! details), and a shape (or area emitter) with no area left — a zero-radius sphere, a
//! rectangle scaled flat, a mesh of collinear triangles — is left out of the scene.

mod common;

use common::{load, load_in, own_warnings, scene, temp_dir};
use render::geometry::ShapeGeometry;

#[test]
fn zero_radius_spheres_and_flat_rectangles_are_skipped() {
    let xml = scene(
        r#"<shape type="sphere">
  <float name="radius" value="0"/>
  <emitter type="area"><rgb name="radiance" value="1"/></emitter>
</shape>
<shape type="sphere">
  <transform name="to_world"><scale value="0"/></transform>
</shape>
<shape type="rectangle">
  <transform name="to_world"><scale x="0" y="1" z="1"/></transform>
  <emitter type="area"><rgb name="radiance" value="1"/></emitter>
</shape>
<shape type="sphere"><float name="radius" value="2"/></shape>"#,
    );
    let d = load(&xml).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(d.shapes.len(), 1, "only the sphere of radius 2 is left");
    let ShapeGeometry::Sphere(s) = &d.shapes[0].geometry else {
        panic!("not a sphere")
    };
    assert_eq!(s.radius, 2.0);
    assert!(d.shapes.iter().all(|s| s.area_radiance.is_none()));
    let w = own_warnings(&d);
    assert_eq!(w.len(), 3, "{w:?}");
    assert!(
        w[0].starts_with("test.xml:3:") && w[0].contains("radius is zero"),
        "{w:?}"
    );
    assert!(
        w[1].starts_with("test.xml:6:") && w[1].contains("zero radius"),
        "{w:?}"
    );
    assert!(
        w[2].starts_with("test.xml:9:") && w[2].contains("zero area"),
        "{w:?}"
    );
}

#[test]
fn negative_radius_is_still_an_error() {
    let e = load(&scene(
        "<shape type=\"sphere\">\n<float name=\"radius\" value=\"-1\"/></shape>",
    ))
    .expect_err("negative radius loaded");
    assert!(
        e.to_string().starts_with("test.xml:3:") && e.to_string().contains("positive"),
        "{e}"
    );
}

#[test]
fn degenerate_mesh_triangles_are_dropped() {
    let dir = temp_dir("degenerate");
    // Face 1 is a proper triangle; face 2 repeats a vertex; face 3 has collinear vertices.
    std::fs::write(
        dir.join("mixed.obj"),
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\nf 1 2 3\nf 1 2 2\nf 1 2 4\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("flat.obj"),
        "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 3 0 0\nf 1 2 3\nf 2 3 4\n",
    )
    .unwrap();
    let xml = scene(
        "<shape type=\"obj\"><string name=\"filename\" value=\"mixed.obj\"/></shape>\n\
         <shape type=\"obj\"><string name=\"filename\" value=\"flat.obj\"/>\
         <emitter type=\"area\"><rgb name=\"radiance\" value=\"1\"/></emitter></shape>",
    );
    let d = load_in(&dir, "s.xml", &xml).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(d.shapes.len(), 1, "the all-degenerate emitter is skipped");
    let ShapeGeometry::Mesh(m) = &d.shapes[0].geometry else {
        panic!("not a mesh")
    };
    assert_eq!(m.indices, vec![[0, 1, 2]]);
    let w: Vec<_> = own_warnings(&d)
        .into_iter()
        .filter(|w| !w.contains("vertex normals"))
        .collect();
    assert_eq!(w.len(), 2, "{w:?}");
    assert!(
        w[0].contains("s.xml:3:") && w[0].contains("zero area") && w[0].contains("shape skipped"),
        "{w:?}"
    );
    // The partly degenerate mesh is in one summary, its own line in the details.
    assert!(
        w[1].contains("s.xml:1:")
            && w[1].contains("2 triangles with zero area skipped in 1 mesh ")
            && w[1].contains("manylight info"),
        "{w:?}"
    );
    assert_eq!(d.details.len(), 1, "{:?}", d.details);
    assert!(
        d.details[0].contains("s.xml:2:") && d.details[0].contains("2 of 3 triangles"),
        "{:?}",
        d.details
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// Many meshes with a few zero-area triangles each make one warning line, not one per mesh;
/// each mesh keeps its line in the details.
#[test]
fn many_partly_degenerate_meshes_make_one_warning() {
    let dir = temp_dir("degenerate-many");
    // Two proper triangles and one with a repeated vertex.
    std::fs::write(
        dir.join("m.obj"),
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\nf 1 1 2\n",
    )
    .unwrap();
    let shapes: String = (0..5)
        .map(|_| "<shape type=\"obj\"><string name=\"filename\" value=\"m.obj\"/></shape>\n")
        .collect();
    let d = load_in(&dir, "s.xml", &scene(&shapes)).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(d.shapes.len(), 5);
    let w: Vec<_> = own_warnings(&d)
        .into_iter()
        .filter(|w| w.contains("zero area"))
        .collect();
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(
        w[0].contains("5 triangles with zero area skipped in 5 meshes"),
        "{w:?}"
    );
    assert_eq!(d.details.len(), 5, "{:?}", d.details);
    for (k, line) in d.details.iter().enumerate() {
        assert!(
            line.contains(&format!("s.xml:{}:", k + 2)) && line.contains("1 of 3 triangles"),
            "{:?}",
            d.details
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}
