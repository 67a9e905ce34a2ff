//! `ply` shapes read from valid files: round trips through a small PLY writer (ASCII, binary
//! little and big endian), Mitsuba's property names, polygons, computed normals, a file
//! written by Mitsuba 3 itself, and the shading frame's tangent. Broken files are in
//! `meshes_ply_errors.rs`.

mod common;

use std::path::{Path, PathBuf};

use glam::{Vec2, Vec3};
use render::geometry::TriangleMesh;

use common::ply_writer::{Fmt, Ply, Ty, XYZ, load_ply, mesh, write};
use common::{load_in, scene, temp_dir};

fn close3(a: &[Vec3], b: &[Vec3]) {
    assert_eq!(a.len(), b.len(), "{a:?} vs {b:?}");
    for (x, y) in a.iter().zip(b) {
        assert!((*x - *y).length() < 1e-6, "{a:?} vs {b:?}");
    }
}

#[test]
fn round_trips_in_every_format() {
    let dir = temp_dir("ply-roundtrip");
    let n = 0.6f64;
    let props = [
        ("x", Ty::F32),
        ("y", Ty::F32),
        ("z", Ty::F32),
        ("nx", Ty::F32),
        ("ny", Ty::F32),
        ("nz", Ty::F32),
        ("u", Ty::F64),
        ("v", Ty::F64),
        ("red", Ty::U8),
    ];
    let verts: [&[f64]; 4] = [
        &[0.0, 0.0, 0.0, 0.0, n, 0.8, 0.0, 0.0, 255.0],
        &[1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0],
        &[1.0, 1.0, 0.5, 0.0, 0.0, 1.0, 1.0, 1.0, 7.0],
        &[0.0, 1.0, -2.5, 0.0, 0.0, 1.0, 0.25, 0.75, 9.0],
    ];
    for (fmt, name) in [
        (Fmt::Ascii, "a.ply"),
        (Fmt::Le, "le.ply"),
        (Fmt::Be, "be.ply"),
    ] {
        let mut ply = Ply::new(fmt, &props, &verts, &[&[0, 1, 2], &[2, 3, 0]]);
        ply.count_ty = Ty::U16;
        ply.index_ty = Ty::U32;
        write(&dir, name, &ply.bytes());
        let d = load_ply(&dir, name, "").unwrap_or_else(|e| panic!("{name}: {e}"));
        let m = mesh(&d);
        close3(
            &m.positions,
            &[
                Vec3::ZERO,
                Vec3::X,
                Vec3::new(1.0, 1.0, 0.5),
                Vec3::new(0.0, 1.0, -2.5),
            ],
        );
        close3(
            &m.normals,
            &[Vec3::new(0.0, 0.6, 0.8), Vec3::Z, Vec3::Z, Vec3::Z],
        );
        // Mitsuba's PLY reader keeps v as written (no 1 − v flip, unlike OBJ).
        assert_eq!(
            m.uvs,
            vec![Vec2::ZERO, Vec2::X, Vec2::ONE, Vec2::new(0.25, 0.75)],
            "{name}"
        );
        assert_eq!(m.indices, vec![[0, 1, 2], [2, 3, 0]], "{name}");
        assert!(
            common::own_warnings(&d).is_empty(),
            "{name}: {:#?}",
            d.warnings
        );
    }
}

#[test]
fn quads_are_fan_triangulated_and_missing_normals_computed() {
    let dir = temp_dir("ply-quads");
    let verts: [&[f64]; 5] = [
        &[0.0, 0.0, 0.0],
        &[1.0, 0.0, 0.0],
        &[1.0, 1.0, 0.0],
        &[0.0, 1.0, 0.0],
        &[0.5, 2.0, 0.0],
    ];
    for fmt in [Fmt::Ascii, Fmt::Le] {
        let mut ply = Ply::new(fmt, &XYZ, &verts, &[&[0, 1, 2, 4, 3], &[0, 1]]);
        ply.index_ty = Ty::I16;
        ply.list_name = "vertex_index";
        write(&dir, "q.ply", &ply.bytes());
        let d = load_ply(&dir, "q.ply", "").unwrap_or_else(|e| panic!("{e}"));
        let m = mesh(&d);
        assert_eq!(m.indices, vec![[0, 1, 2], [0, 2, 4], [0, 4, 3]]);
        assert!(m.uvs.is_empty());
        // Computed (angle-weighted) vertex normals of a flat polygon are its normal.
        close3(&m.normals, &[Vec3::Z; 5]);
        let w = d.warnings.join("\n");
        assert!(
            w.contains("1 faces with more than 3 vertices were fan-triangulated"),
            "{w}"
        );
        assert!(
            w.contains("1 faces with fewer than 3 vertices were skipped"),
            "{w}"
        );
        assert!(w.contains("q.ply"), "{w}");
    }
}

#[test]
fn uv_name_variants() {
    let dir = temp_dir("ply-uv-names");
    for (u, v) in [("u", "v"), ("texture_u", "texture_v"), ("s", "t")] {
        let props = [
            ("x", Ty::F32),
            ("y", Ty::F32),
            ("z", Ty::F32),
            (u, Ty::F32),
            (v, Ty::F32),
        ];
        let verts: [&[f64]; 3] = [
            &[0.0, 0.0, 0.0, 0.1, 0.2],
            &[1.0, 0.0, 0.0, 0.3, 0.4],
            &[0.0, 1.0, 0.0, 0.5, 0.6],
        ];
        write(
            &dir,
            "t.ply",
            &Ply::new(Fmt::Le, &props, &verts, &[&[0, 1, 2]]).bytes(),
        );
        let d = load_ply(&dir, "t.ply", "").unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(
            mesh(&d).uvs,
            vec![
                Vec2::new(0.1, 0.2),
                Vec2::new(0.3, 0.4),
                Vec2::new(0.5, 0.6)
            ],
            "{u}/{v}"
        );
    }
    // Only one of a pair: no texture coordinates.
    let props = [
        ("x", Ty::F32),
        ("y", Ty::F32),
        ("z", Ty::F32),
        ("u", Ty::F32),
    ];
    let verts: [&[f64]; 3] = [
        &[0.0, 0.0, 0.0, 0.1],
        &[1.0, 0.0, 0.0, 0.3],
        &[0.0, 1.0, 0.0, 0.5],
    ];
    write(
        &dir,
        "t.ply",
        &Ply::new(Fmt::Ascii, &props, &verts, &[&[0, 1, 2]]).bytes(),
    );
    let d = load_ply(&dir, "t.ply", "").unwrap();
    assert!(mesh(&d).uvs.is_empty());
}

#[test]
fn face_normals_flip_normals_and_to_world() {
    let dir = temp_dir("ply-options");
    let props = [
        ("x", Ty::F32),
        ("y", Ty::F32),
        ("z", Ty::F32),
        ("nx", Ty::F32),
        ("ny", Ty::F32),
        ("nz", Ty::F32),
    ];
    let verts: [&[f64]; 3] = [
        &[0.0, 0.0, 0.0, 0.0, 0.0, 2.0],
        &[1.0, 0.0, 0.0, 0.0, 0.0, 2.0],
        &[0.0, 1.0, 0.0, 0.0, 0.0, 2.0],
    ];
    write(
        &dir,
        "n.ply",
        &Ply::new(Fmt::Le, &props, &verts, &[&[0, 1, 2]]).bytes(),
    );
    let d = load_ply(
        &dir,
        "n.ply",
        "<boolean name=\"face_normals\" value=\"true\"/>",
    )
    .unwrap();
    assert!(mesh(&d).normals.is_empty());
    // Normals are normalised, flip_normals is passed on, and to_world moves positions and turns
    // normals (x → y under a 90° rotation about z).
    let d = load_ply(
        &dir,
        "n.ply",
        "<boolean name=\"flip_normals\" value=\"true\"/><transform name=\"to_world\"><rotate y=\"1\" angle=\"90\"/><translate x=\"5\"/></transform>",
    )
    .unwrap();
    let m = mesh(&d);
    assert!(m.flip_normals);
    close3(
        &m.positions,
        &[
            Vec3::new(5.0, 0.0, 0.0),
            Vec3::new(5.0, 0.0, -1.0),
            Vec3::new(5.0, 1.0, 0.0),
        ],
    );
    close3(&m.normals, &[Vec3::X; 3]);
}

fn expected_buffers(path: &Path) -> Vec<(String, Vec<f64>)> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| {
            let mut it = l.split_whitespace();
            let mut label: Vec<String> = Vec::new();
            let mut values = Vec::new();
            for t in it.by_ref() {
                match t.parse::<f64>() {
                    Ok(v) => values.push(v),
                    Err(_) => label.push(t.to_string()),
                }
            }
            (label.join(" "), values)
        })
        .collect()
}

fn data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data")
}

/// Flattens a mesh's buffers as Mitsuba's `vertex_*_buffer()` and `faces_buffer()` do.
pub fn buffers(m: &TriangleMesh) -> [Vec<f64>; 4] {
    [
        m.positions
            .iter()
            .flat_map(|p| p.to_array())
            .map(f64::from)
            .collect(),
        m.normals
            .iter()
            .flat_map(|p| p.to_array())
            .map(f64::from)
            .collect(),
        m.uvs
            .iter()
            .flat_map(|p| p.to_array())
            .map(f64::from)
            .collect(),
        m.indices.iter().flat_map(|t| *t).map(f64::from).collect(),
    ]
}

#[test]
fn reads_a_file_written_by_mitsuba_as_mitsuba_does() {
    let data = data_dir();
    let d = load_ply(&data, "mitsuba_cube.ply", "").unwrap_or_else(|e| panic!("{e}"));
    let got = buffers(mesh(&d));
    let expected = expected_buffers(&data.join("mitsuba_cube.expected.txt"));
    assert_eq!(expected.len(), 4);
    for ((label, want), have) in expected.iter().zip(&got) {
        assert_eq!(want.len(), have.len(), "{label}");
        for (a, b) in want.iter().zip(have) {
            assert!((a - b).abs() < 1e-6, "{label}: {want:?} vs {have:?}");
        }
    }
}

#[test]
fn shading_frame_s_follows_dp_du() {
    // Anisotropic BSDFs take alpha_u along the shading frame's s axis, which Mitsuba sets to
    // dp/du. Here u runs along +y of the triangle (and along world −z after to_world).
    let dir = temp_dir("ply-dpdu");
    let props = [
        ("x", Ty::F32),
        ("y", Ty::F32),
        ("z", Ty::F32),
        ("u", Ty::F32),
        ("v", Ty::F32),
    ];
    let verts: [&[f64]; 3] = [
        &[0.0, 0.0, 0.0, 0.0, 0.0],
        &[1.0, 0.0, 0.0, 0.0, 1.0],
        &[0.0, 1.0, 0.0, 1.0, 0.0],
    ];
    write(
        &dir,
        "uv.ply",
        &Ply::new(Fmt::Le, &props, &verts, &[&[0, 1, 2]]).bytes(),
    );
    let d = load_ply(&dir, "uv.ply", "").unwrap();
    let sp = mesh(&d).surface_point_at(0, Vec2::new(0.2, 0.2));
    assert!(
        (sp.shading.s - Vec3::Y).length() < 1e-5,
        "{:?}",
        sp.shading.s
    );
    let d = load_ply(
        &dir,
        "uv.ply",
        "<transform name=\"to_world\"><rotate x=\"1\" angle=\"-90\"/></transform>",
    )
    .unwrap();
    let sp = mesh(&d).surface_point_at(0, Vec2::new(0.2, 0.2));
    assert!(
        (sp.shading.s - Vec3::NEG_Z).length() < 1e-5,
        "{:?}",
        sp.shading.s
    );
    // Mitsuba's rectangle has u along its local +x: rotated 90° about z, s is world +y.
    let d = load_in(
        &dir,
        "scene.xml",
        &scene(
            "<shape type=\"rectangle\"><transform name=\"to_world\"><rotate z=\"1\" angle=\"90\"/></transform></shape>",
        ),
    )
    .unwrap();
    for prim in 0..2 {
        let sp = mesh(&d).surface_point_at(prim, Vec2::new(0.25, 0.25));
        assert!(
            (sp.shading.s - Vec3::Y).length() < 1e-5,
            "{:?}",
            sp.shading.s
        );
        assert!((sp.shading.n - Vec3::Z).length() < 1e-5);
    }
}
