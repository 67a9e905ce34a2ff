//! `ply` shapes: round trips through a small PLY writer (ASCII, binary little and big endian),
//! Mitsuba's property names, polygons, computed normals, a file written by Mitsuba 3 itself,
//! the shading frame's tangent, and clear errors for broken files.

mod common;

use std::path::{Path, PathBuf};

use glam::{Vec2, Vec3};
use render::geometry::{ShapeGeometry, TriangleMesh};
use render::scene::SceneDescription;
use scene::LoadError;

use common::{load_in, scene, temp_dir};

#[derive(Clone, Copy, PartialEq)]
enum Fmt {
    Ascii,
    Le,
    Be,
}

/// A PLY property type and how to encode a value of it.
#[derive(Clone, Copy)]
enum Ty {
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Ty {
    fn name(self) -> &'static str {
        match self {
            Ty::U8 => "uchar",
            Ty::I16 => "short",
            Ty::U16 => "ushort",
            Ty::I32 => "int",
            Ty::U32 => "uint",
            Ty::F32 => "float",
            Ty::F64 => "double",
        }
    }

    fn put(self, out: &mut Vec<u8>, v: f64, fmt: Fmt) {
        let mut b: Vec<u8> = match self {
            Ty::U8 => vec![v as u8],
            Ty::I16 => (v as i16).to_le_bytes().to_vec(),
            Ty::U16 => (v as u16).to_le_bytes().to_vec(),
            Ty::I32 => (v as i32).to_le_bytes().to_vec(),
            Ty::U32 => (v as u32).to_le_bytes().to_vec(),
            Ty::F32 => (v as f32).to_le_bytes().to_vec(),
            Ty::F64 => v.to_le_bytes().to_vec(),
        };
        if fmt == Fmt::Be {
            b.reverse();
        }
        out.extend(b);
    }
}

/// A tiny PLY writer: vertices with the named scalar properties, faces as lists.
struct Ply {
    fmt: Fmt,
    vprops: Vec<(&'static str, Ty)>,
    verts: Vec<Vec<f64>>,
    count_ty: Ty,
    index_ty: Ty,
    list_name: &'static str,
    faces: Vec<Vec<f64>>,
    /// The face count written in the header (the real count when `None`).
    claimed_faces: Option<u64>,
}

impl Ply {
    fn new(fmt: Fmt, vprops: &[(&'static str, Ty)], verts: &[&[f64]], faces: &[&[u32]]) -> Ply {
        Ply {
            fmt,
            vprops: vprops.to_vec(),
            verts: verts.iter().map(|v| v.to_vec()).collect(),
            count_ty: Ty::U8,
            index_ty: Ty::I32,
            list_name: "vertex_indices",
            faces: faces
                .iter()
                .map(|f| f.iter().map(|&i| i as f64).collect())
                .collect(),
            claimed_faces: None,
        }
    }

    fn bytes(&self) -> Vec<u8> {
        let format = match self.fmt {
            Fmt::Ascii => "ascii",
            Fmt::Le => "binary_little_endian",
            Fmt::Be => "binary_big_endian",
        };
        let mut h = format!(
            "ply\nformat {format} 1.0\ncomment written by the manylight tests\nelement vertex {}\n",
            self.verts.len()
        );
        for (n, t) in &self.vprops {
            h += &format!("property {} {n}\n", t.name());
        }
        h += &format!(
            "element face {}\nproperty list {} {} {}\nend_header\n",
            self.claimed_faces.unwrap_or(self.faces.len() as u64),
            self.count_ty.name(),
            self.index_ty.name(),
            self.list_name
        );
        let mut out = h.into_bytes();
        for v in &self.verts {
            if self.fmt == Fmt::Ascii {
                let s: Vec<String> = v.iter().map(|x| x.to_string()).collect();
                out.extend(format!("{}\n", s.join(" ")).bytes());
            } else {
                for (x, (_, t)) in v.iter().zip(&self.vprops) {
                    t.put(&mut out, *x, self.fmt);
                }
            }
        }
        for f in &self.faces {
            if self.fmt == Fmt::Ascii {
                let s: Vec<String> = f.iter().map(|x| x.to_string()).collect();
                out.extend(format!("{} {}\n", f.len(), s.join(" ")).bytes());
            } else {
                self.count_ty.put(&mut out, f.len() as f64, self.fmt);
                for &i in f {
                    self.index_ty.put(&mut out, i, self.fmt);
                }
            }
        }
        out
    }
}

const XYZ: [(&str, Ty); 3] = [("x", Ty::F32), ("y", Ty::F32), ("z", Ty::F32)];

fn write(dir: &Path, name: &str, bytes: &[u8]) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, bytes).unwrap();
    p
}

fn shape_xml(file: &str, extra: &str) -> String {
    scene(&format!(
        "<shape type=\"ply\">\n  <string name=\"filename\" value=\"{file}\"/>{extra}\n</shape>"
    ))
}

fn load_ply(dir: &Path, file: &str, extra: &str) -> Result<SceneDescription, LoadError> {
    load_in(dir, "scene.xml", &shape_xml(file, extra))
}

fn mesh(d: &SceneDescription) -> &TriangleMesh {
    match &d.shapes[0].geometry {
        ShapeGeometry::Mesh(m) => m,
        other => panic!("not a mesh: {other:?}"),
    }
}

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
    if common::primitives_ready() {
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
}

/// The error, which must be one line naming the mesh file and the scene element.
fn ply_error(dir: &Path, bytes: &[u8]) -> String {
    write(dir, "bad.ply", bytes);
    let e = load_ply(dir, "bad.ply", "")
        .expect_err("loaded a broken file")
        .to_string();
    assert!(!e.contains('\n'), "{e}");
    assert!(e.contains("bad.ply"), "{e}");
    assert!(e.contains("named by the element at"), "{e}");
    e
}

#[test]
fn broken_files_give_clear_errors() {
    let dir = temp_dir("ply-errors");
    let verts: [&[f64]; 3] = [&[0.0, 0.0, 0.0], &[1.0, 0.0, 0.0], &[0.0, 1.0, 0.0]];
    let good = Ply::new(Fmt::Le, &XYZ, &verts, &[&[0, 1, 2]]).bytes();
    let data_start = good.len() - 3 * 12 - 13;

    // Truncated in the middle of the face data.
    let e = ply_error(&dir, &good[..good.len() - 5]);
    assert!(e.contains("unexpected end of file"), "{e}");
    assert!(
        e.contains(&format!("byte offset {}", good.len() - 8)),
        "{e}"
    );
    assert!(e.contains("'face' element 0 of 1"), "{e}");

    // A header that claims 10^15 faces fails at once with the count, without allocating.
    let mut absurd = Ply::new(Fmt::Le, &XYZ, &verts, &[&[0, 1, 2]]);
    absurd.claimed_faces = Some(1_000_000_000_000_000);
    let absurd_bytes = absurd.bytes();
    let e = ply_error(&dir, &absurd_bytes);
    assert!(e.contains("1000000000000000 'face' elements"), "{e}");
    assert!(
        e.contains(&format!("byte offset {}", absurd_bytes.len() - 13)),
        "{e}"
    );
    // In ASCII the data simply runs out.
    absurd.fmt = Fmt::Ascii;
    let e = ply_error(&dir, &absurd.bytes());
    assert!(
        e.contains("'face' element 1 of 1000000000000000: unexpected end of file"),
        "{e}"
    );

    // Index out of range, with the face and the offset of the index.
    let e = ply_error(
        &dir,
        &Ply::new(Fmt::Le, &XYZ, &verts, &[&[0, 1, 3]]).bytes(),
    );
    assert!(
        e.contains("face 0: vertex index 3 is out of range (the file has 3 vertices)"),
        "{e}"
    );
    assert!(
        e.contains(&format!("byte offset {}", data_start + 36 + 9)),
        "{e}"
    );
    let mut neg = Ply::new(Fmt::Be, &XYZ, &verts, &[&[0, 1, 2]]);
    neg.faces[0][1] = -1.0;
    let e = ply_error(&dir, &neg.bytes());
    assert!(e.contains("vertex index -1 is out of range"), "{e}");

    // NaN and infinite positions.
    let nan: [&[f64]; 3] = [&[0.0, 0.0, 0.0], &[f64::NAN, 0.0, 0.0], &[0.0, 1.0, 0.0]];
    let e = ply_error(&dir, &Ply::new(Fmt::Le, &XYZ, &nan, &[&[0, 1, 2]]).bytes());
    assert!(e.contains("vertex 1 has a non-finite position"), "{e}");
    assert!(
        e.contains(&format!("byte offset {}", data_start + 12)),
        "{e}"
    );
    let inf: [&[f64]; 3] = [
        &[0.0, 0.0, 0.0],
        &[1.0, 0.0, 0.0],
        &[0.0, f64::INFINITY, 0.0],
    ];
    let e = ply_error(
        &dir,
        &Ply::new(Fmt::Ascii, &XYZ, &inf, &[&[0, 1, 2]]).bytes(),
    );
    assert!(e.contains("vertex 2 has a non-finite position"), "{e}");
    // ASCII errors are located by line and column of the PLY file.
    assert!(e.contains("bad.ply:13:1:"), "{e}");

    // Trailing content, a foreign file, a bad header, a missing face list.
    let mut trailing = good.clone();
    trailing.extend([0u8; 3]);
    let e = ply_error(&dir, &trailing);
    assert!(e.contains("3 bytes of trailing content"), "{e}");
    let e = ply_error(&dir, b"solid cube\nfacet normal 0 0 1\n");
    assert!(e.contains("not a PLY file"), "{e}");
    assert!(e.contains("bad.ply:1:1:"), "{e}");
    let e = ply_error(&dir, b"ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float128 x\nend_header\n");
    assert!(
        e.contains("bad.ply:4:1: unknown PLY property type 'float128'"),
        "{e}"
    );
    let e = ply_error(
        &dir,
        b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n",
    );
    assert!(e.contains("no 'end_header'"), "{e}");
    let e = ply_error(&dir, b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int corners\nend_header\n0 0 0\n3 0 0 0\n");
    assert!(
        e.contains("no 'vertex_index' or 'vertex_indices' list"),
        "{e}"
    );
    let e = ply_error(
        &dir,
        b"ply\nformat ascii 1.0\nelement vertex 99999999999999999999\nend_header\n",
    );
    assert!(e.contains("not a non-negative integer"), "{e}");

    // A file without faces is skipped with a warning, not an error.
    write(
        &dir,
        "empty.ply",
        &Ply::new(Fmt::Le, &XYZ, &verts, &[]).bytes(),
    );
    let d = load_ply(&dir, "empty.ply", "").unwrap();
    assert!(d.shapes.is_empty());
    assert!(
        d.warnings.join("\n").contains("has no faces"),
        "{:?}",
        d.warnings
    );
}

#[test]
fn arbitrary_bytes_never_panic() {
    // Every prefix and a few corruptions of a valid file load or fail cleanly.
    let dir = temp_dir("ply-fuzz");
    let verts: [&[f64]; 3] = [&[0.0, 0.0, 0.0], &[1.0, 0.0, 0.0], &[0.0, 1.0, 0.0]];
    for fmt in [Fmt::Ascii, Fmt::Le, Fmt::Be] {
        let good = Ply::new(fmt, &XYZ, &verts, &[&[0, 1, 2]]).bytes();
        for cut in 0..good.len() {
            let _ = scene::ply::parse(&good[..cut]);
        }
        for i in 0..good.len() {
            for x in [0u8, 0xff, b'9', b' '] {
                let mut b = good.clone();
                b[i] = x;
                let _ = scene::ply::parse(&b);
            }
        }
    }
    let _ = dir;
}
