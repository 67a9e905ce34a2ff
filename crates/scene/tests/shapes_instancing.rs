//! `cylinder`, `shapegroup`/`instance` and the `null` BSDF as the loader builds them: the
//! cylinder's placement from p0, p1 and radius (against points computed by hand), an instance's
//! shapes against the same shapes written out with the composed transform, and the errors
//! Mitsuba 3 gives for what it does not instance.

mod common;

use common::{load, own_warnings, scene};
use render::bsdf::BsdfModel;
use render::geometry::ShapeGeometry;
use render::math::Vec3;
use render::scene::SceneDescription;

fn mesh(d: &SceneDescription, k: usize) -> &render::geometry::TriangleMesh {
    match &d.shapes[k].geometry {
        ShapeGeometry::Mesh(m) => m,
        other => panic!("shape {k} is not a mesh: {other:?}"),
    }
}

#[test]
fn cylinder_from_p0_p1_radius() {
    let d = load(&scene(
        r#"<shape type="cylinder">
  <point name="p0" x="1" y="0" z="0"/><point name="p1" x="1" y="3" z="0"/>
  <float name="radius" value="0.5"/>
</shape>"#,
    ))
    .unwrap();
    assert!(own_warnings(&d).is_empty(), "{:?}", d.warnings);
    let m = mesh(&d, 0);
    // Every vertex lies on the circle of radius 0.5 around the line x = 1, z = 0, between
    // y = 0 and y = 3, and its normal points away from the axis.
    for (p, n) in m.positions.iter().zip(&m.normals) {
        let radial = Vec3::new(p.x - 1.0, 0.0, p.z);
        assert!((radial.length() - 0.5).abs() < 1e-5, "{p:?}");
        assert!(p.y.abs() < 1e-5 || (p.y - 3.0).abs() < 1e-5, "{p:?}");
        assert!((*n - radial / 0.5).length() < 1e-4, "{n:?} at {p:?}");
    }
    let area = 2.0 * std::f32::consts::PI * 0.5 * 3.0;
    assert!(((m.area() - area) / area).abs() < 1e-5, "{}", m.area());
    // u = 0 lies along s of Mitsuba's coordinate_system(d): for d = (0, 1, 0), sign = 1,
    // a = −1, b = 0, so s = (1 + sign·x²·a, sign·b, −sign·x) = (1, 0, 0).
    let seam = m
        .positions
        .iter()
        .zip(&m.uvs)
        .find(|(_, uv)| uv.x == 0.0)
        .unwrap();
    assert!(
        (*seam.0 - Vec3::new(1.5, seam.0.y, 0.0)).length() < 1e-5,
        "{seam:?}"
    );
}

#[test]
fn cylinder_flip_normals_and_degenerate() {
    let d = load(&scene(
        r#"<shape type="cylinder"><boolean name="flip_normals" value="true"/></shape>
<shape type="cylinder"><float name="radius" value="0"/></shape>"#,
    ))
    .unwrap();
    assert_eq!(d.shapes.len(), 1);
    assert!(mesh(&d, 0).flip_normals);
    assert!(
        own_warnings(&d).iter().any(|w| w.contains("zero radius")),
        "{:?}",
        d.warnings
    );
    let e = load(&scene(
        r#"<shape type="cylinder"><float name="radius" value="-1"/></shape>"#,
    ))
    .unwrap_err()
    .to_string();
    assert!(e.contains("test.xml:2:") && e.contains("radius"), "{e}");
}

const GROUP: &str = r#"<shape type="shapegroup" id="g">
  <shape type="cube"><transform name="to_world"><scale value="0.5"/><translate x="1"/></transform></shape>
  <shape type="sphere"><point name="center" x="0" y="1" z="0"/><float name="radius" value="0.25"/>
    <bsdf type="null"/></shape>
</shape>"#;

#[test]
fn instance_places_the_group_by_its_transform() {
    let d = load(&scene(&format!(
        r#"{GROUP}
<shape type="instance" id="a"><ref id="g"/>
  <transform name="to_world"><rotate y="1" angle="90"/><scale value="2"/><translate z="5"/></transform>
</shape>
<shape type="instance"><ref id="g"/></shape>"#
    )))
    .unwrap();
    assert!(own_warnings(&d).is_empty(), "{:?}", d.warnings);
    assert_eq!(
        d.shapes.len(),
        4,
        "two shapes per instance, none for the group itself"
    );
    // The same cube written out with instance ∘ own transform.
    let direct = load(&scene(
        r#"<shape type="cube"><transform name="to_world"><scale value="0.5"/><translate x="1"/>
  <rotate y="1" angle="90"/><scale value="2"/><translate z="5"/></transform></shape>"#,
    ))
    .unwrap();
    let (a, b) = (mesh(&d, 0), mesh(&direct, 0));
    for (p, q) in a.positions.iter().zip(&b.positions) {
        assert!((*p - *q).length() < 1e-5, "{p:?} vs {q:?}");
    }
    assert_eq!(d.shapes[0].name, "a/cube_0");
    // The sphere: centre (0,1,0) → rotated (0,1,0) → scaled (0,2,0) → (0,2,5); radius 0.5.
    let ShapeGeometry::Sphere(s) = &d.shapes[1].geometry else {
        panic!("{:?}", d.shapes[1].geometry)
    };
    assert!(
        (s.center - Vec3::new(0.0, 2.0, 5.0)).length() < 1e-5,
        "{s:?}"
    );
    assert!((s.radius - 0.5).abs() < 1e-6);
    assert!(matches!(d.bsdfs[d.shapes[1].bsdf].model, BsdfModel::Null));
    // Both instances share one BSDF per group shape.
    assert_eq!(d.shapes[1].bsdf, d.shapes[3].bsdf);
}

#[test]
fn unused_group_is_reported_and_instancing_errors_are_located() {
    let d = load(&scene(GROUP)).unwrap();
    assert!(d.shapes.is_empty());
    assert!(
        own_warnings(&d).iter().any(|w| w.contains("never used")),
        "{:?}",
        d.warnings
    );
    let cases = [
        (
            r#"<shape type="instance"/>"#,
            "test.xml:2:",
            "needs a shapegroup",
        ),
        (
            r#"<shape type="shapegroup" id="g"><shape type="sphere"><emitter type="area"/></shape></shape>
<shape type="instance"><ref id="g"/></shape>"#,
            "test.xml:2:",
            "emitter",
        ),
        (
            r#"<shape type="shapegroup" id="h"><shape type="sphere"/></shape>
<shape type="shapegroup" id="g"><shape type="instance"><ref id="h"/></shape></shape>
<shape type="instance"><ref id="g"/></shape>"#,
            "test.xml:3:",
            "nested instancing",
        ),
        (
            r#"<shape type="shapegroup" id="g"><shape type="sphere"/></shape>
<shape type="instance"><ref id="g"/><transform name="to_world"><scale x="2"/></transform></shape>"#,
            "test.xml:2:",
            "ellipsoid",
        ),
        (
            r#"<shape type="shapegroup" id="g"><shape type="sphere"/></shape>
<shape type="instance"><ref id="g"/><bsdf type="diffuse"/></shape>"#,
            "test.xml:3:",
            "bsdf",
        ),
    ];
    for (body, at, needle) in cases {
        let e = load(&scene(body)).unwrap_err().to_string();
        assert!(e.starts_with(at) && e.contains(needle), "{body}\n→ {e}");
    }
}
