//! Every kind of bad input gives a one-line `FILE:LINE:COL: message` error at the right place.

mod common;

use common::{load, load_in, scene, temp_dir};
use scene::LoadError;

fn err(xml: &str) -> LoadError {
    match load(xml) {
        Ok(_) => panic!("loaded without error:\n{xml}"),
        Err(e) => e,
    }
}

/// Asserts the error is one line at `line` of `file` and mentions `needle`.
fn check(e: &LoadError, file: &str, line: u32, needle: &str) {
    let s = e.to_string();
    assert!(!s.contains('\n'), "not one line: {s}");
    assert!(
        s.starts_with(&format!("{file}:{line}:")),
        "expected {file}:{line}: …, got: {s}"
    );
    assert!(s.contains(needle), "expected '{needle}' in: {s}");
}

#[test]
fn malformed_xml() {
    let e = err("<scene version=\"3.0.0\">\n<shape type=\"sphere\">\n</scene>\n");
    check(&e, "test.xml", 3, "malformed XML");
    let e = err("<scene version=\"3.0.0\">\n<float name=\"a\" value=\"1\" value=\"2\"/></scene>");
    check(&e, "test.xml", 2, "malformed XML");
    let e = err("");
    assert!(e.to_string().contains("malformed XML"), "{e}");
}

#[test]
fn missing_version_and_wrong_root() {
    check(&err("<scene>\n</scene>"), "test.xml", 1, "'version'");
    check(&err("\n<shape type=\"sphere\"/>"), "test.xml", 2, "<scene>");
}

#[test]
fn unknown_plugin() {
    let e = err(&scene("  <bsdf type=\"hair\" id=\"a\"/>"));
    check(&e, "test.xml", 2, "unsupported bsdf plugin 'hair'");
    let e = err(&scene(
        "<shape type=\"sphere\">\n  <bsdf type=\"diffuse\">\n    <texture type=\"noise\" name=\"reflectance\"/>\n  </bsdf>\n</shape>",
    ));
    check(&e, "test.xml", 4, "unsupported texture plugin 'noise'");
    let e = err(&scene("\n<emitter type=\"projector\"/>"));
    check(&e, "test.xml", 3, "unsupported emitter plugin 'projector'");
    let e = err(&scene("<shape type=\"bsplinecurve\"/>"));
    check(&e, "test.xml", 2, "unsupported shape plugin 'bsplinecurve'");
    let e = err(&scene(
        "<sensor type=\"perspective\"><film type=\"specfilm\"/></sensor>",
    ));
    check(&e, "test.xml", 2, "unsupported film plugin 'specfilm'");
    let e = err(&scene("<frobnicate/>"));
    check(&e, "test.xml", 2, "unexpected element <frobnicate>");
}

#[test]
fn bad_numbers() {
    let e = err(&scene(
        "<shape type=\"sphere\">\n  <float name=\"radius\" value=\"1.O\"/>\n</shape>",
    ));
    check(&e, "test.xml", 3, "'1.O'");
    let e = err(&scene(
        "\n\n<integrator type=\"path\"><integer name=\"max_depth\" value=\"x3\"/></integrator>",
    ));
    check(&e, "test.xml", 4, "'x3'");
    let e = err(&scene(
        "<shape type=\"sphere\"><rgb name=\"c\" value=\"1, 2\"/></shape>",
    ));
    check(&e, "test.xml", 2, "1 or 3 values");
    let e = err(&scene(
        "<shape type=\"sphere\">\n<transform name=\"to_world\">\n<matrix value=\"1 0 0\"/></transform></shape>",
    ));
    check(&e, "test.xml", 4, "9 or 16 values");
    let e = err(&scene(
        "<shape type=\"sphere\"><boolean name=\"flip_normals\" value=\"yes\"/></shape>",
    ));
    check(&e, "test.xml", 2, "'yes'");
    let e = err(&scene(
        "<shape type=\"sphere\"><float name=\"radius\" value=\"1\"/><float name=\"radius\" value=\"2\"/></shape>",
    ));
    check(&e, "test.xml", 2, "specified twice");
    let e = err(&scene(
        "<shape type=\"sphere\">\n<string name=\"radius\" value=\"big\"/></shape>",
    ));
    check(&e, "test.xml", 3, "is a string, expected a float");
}

#[test]
fn undefined_parameter() {
    let e = err(&scene(
        "<default name=\"a\" value=\"1\"/>\n<integrator type=\"$integrator\"/>",
    ));
    check(&e, "test.xml", 3, "undefined parameter '$integrator'");
}

#[test]
fn dangling_and_cyclic_refs() {
    let e = err(&scene(
        "<shape type=\"sphere\">\n  <ref id=\"nothing\"/>\n</shape>",
    ));
    check(&e, "test.xml", 3, "unknown id 'nothing'");
    let e = err(&scene(
        "<bsdf type=\"twosided\" id=\"me\">\n  <ref id=\"me\"/>\n</bsdf>",
    ));
    check(&e, "test.xml", 3, "reference cycle");
    let e = err(&scene(
        "<bsdf type=\"twosided\" id=\"a\"><ref id=\"b\"/></bsdf>\n<bsdf type=\"twosided\" id=\"b\">\n<ref id=\"a\"/></bsdf>",
    ));
    assert!(
        e.message.contains("reference cycle: 'a' -> 'b' -> 'a'"),
        "{e}"
    );
    let e = err(&scene(
        "<bsdf type=\"diffuse\" id=\"x\"/>\n<bsdf type=\"diffuse\" id=\"x\"/>",
    ));
    check(&e, "test.xml", 3, "already used");
}

#[test]
fn ref_to_wrong_kind() {
    let e = err(&scene(
        "<shape type=\"sphere\" id=\"ball\"/>\n<shape type=\"sphere\">\n  <ref id=\"ball\"/>\n</shape>",
    ));
    check(&e, "test.xml", 4, "reference 'ball' names a shape");
    let e = err(&scene(
        "<sensor type=\"perspective\">\n<bsdf type=\"diffuse\"/></sensor>",
    ));
    check(&e, "test.xml", 3, "cannot contain a bsdf");
}

#[test]
fn missing_mesh_file() {
    let dir = temp_dir("missing-mesh");
    let xml = scene(
        "<shape type=\"obj\">\n  <string name=\"filename\" value=\"models/none.obj\"/>\n</shape>",
    );
    let e = load_in(&dir, "s.xml", &xml).unwrap_err();
    let file = dir.join("s.xml").display().to_string();
    check(&e, &file, 3, "cannot read mesh file");
    assert!(e.message.contains("none.obj"), "{e}");
}

#[test]
fn obj_index_out_of_range() {
    let dir = temp_dir("obj-range");
    std::fs::write(
        dir.join("tri.obj"),
        "v 0 0 0\nv 1 0 0\nv 0 1 0\n# a comment\nf 1 2 4\n",
    )
    .unwrap();
    let xml =
        scene("\n<shape type=\"obj\">\n  <string name=\"filename\" value=\"tri.obj\"/>\n</shape>");
    let e = load_in(&dir, "s.xml", &xml).unwrap_err();
    let mesh = dir.join("tri.obj").display().to_string();
    check(&e, &mesh, 5, "vertex index 4 is out of range");
    let s = e.to_string();
    assert!(s.starts_with(&format!("{mesh}:5:7:")), "{s}");
    let scene_file = dir.join("s.xml").display().to_string();
    assert!(
        s.contains(&format!("{scene_file}:3:1")),
        "names the <shape>: {s}"
    );
}

#[test]
fn include_loop_and_missing_include() {
    let dir = temp_dir("include-loop");
    std::fs::write(dir.join("a.xml"), scene("<include filename=\"b.xml\"/>")).unwrap();
    std::fs::write(dir.join("b.xml"), scene("\n<include filename=\"a.xml\"/>")).unwrap();
    let e = scene::load_file(&dir.join("a.xml"), &Default::default()).unwrap_err();
    let b = dir.join("b.xml").display().to_string();
    check(&e, &b, 3, "include cycle");
    let e = load_in(&dir, "c.xml", &scene("<include filename=\"nope.xml\"/>")).unwrap_err();
    check(
        &e,
        &dir.join("c.xml").display().to_string(),
        2,
        "cannot read included file",
    );
}

#[test]
fn twosided_with_three_bsdfs_is_an_error() {
    let e = err(&scene(
        "<bsdf type=\"twosided\">\n<bsdf type=\"diffuse\"/>\n<bsdf type=\"diffuse\"/>\n<bsdf type=\"plastic\"/>\n</bsdf>",
    ));
    check(&e, "test.xml", 5, "cannot contain");
}

/// A property neither manylight nor Mitsuba 3 references is an error (as in Mitsuba, which
/// reports "unreferenced property"), at the property's line; one Mitsuba 3 knows and manylight
/// ignores is a warning there.
#[test]
fn unknown_parameters() {
    let e = err(&scene(
        "<shape type=\"sphere\">\n  <float name=\"radius\" value=\"1\"/>\n  <float name=\"radiu\" value=\"2\"/>\n</shape>",
    ));
    check(
        &e,
        "test.xml",
        4,
        "unreferenced property 'radiu' in <shape type=\"sphere\">",
    );
    assert!(
        e.to_string().contains("center, flip_normals, radius"),
        "{e}"
    );
    let e = err(&scene(
        "<bsdf type=\"roughconductor\" id=\"m\">\n<float name=\"roughness\" value=\"0.1\"/></bsdf>",
    ));
    check(&e, "test.xml", 3, "unreferenced property 'roughness'");
    let e = err(&scene(
        "<emitter type=\"point\"><rgb name=\"radiance\" value=\"1\"/></emitter>",
    ));
    check(
        &e,
        "test.xml",
        2,
        "unreferenced property 'radiance' in <emitter type=\"point\">",
    );
    let d = load(&scene(
        "<shape type=\"sphere\">\n<float name=\"silhouette_sampling_weight\" value=\"2\"/></shape>",
    ))
    .unwrap_or_else(|e| panic!("{e}"));
    let w = common::own_warnings(&d);
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(
        w[0].starts_with("test.xml:3:")
            && w[0].contains("unused property 'silhouette_sampling_weight'"),
        "{w:?}"
    );
}
