//! `serialized` shapes: versions 3 and 4 written by a small writer that follows the format
//! description in Mitsuba 3's `src/shapes/serialized.cpp` (Mitsuba 3 cannot write the format),
//! multi-mesh files and `shape_index`, fixtures checked against what Mitsuba 3.9.1 loads, and
//! clear errors for broken files.

mod common;

use std::io::Write;
use std::path::{Path, PathBuf};

use flate2::Compression;
use flate2::write::ZlibEncoder;
use glam::{Vec2, Vec3};
use render::geometry::{ShapeGeometry, TriangleMesh};
use render::scene::SceneDescription;
use scene::LoadError;

use common::{load_in, scene, temp_dir};

/// One mesh for the writer.
#[derive(Clone, Default)]
struct M {
    flags: u32,
    name: &'static str,
    double: bool,
    positions: Vec<[f64; 3]>,
    normals: Vec<[f64; 3]>,
    uvs: Vec<[f64; 2]>,
    colors: Vec<[f64; 3]>,
    indices: Vec<[u32; 3]>,
    /// Vertex count written instead of the real one.
    claimed_vertices: Option<u64>,
}

impl M {
    fn triangle() -> M {
        M {
            positions: vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
            indices: vec![[0, 1, 2]],
            ..Default::default()
        }
    }

    /// The uncompressed header and the zlib stream of this mesh.
    fn bytes(&self, version: u16) -> Vec<u8> {
        let mut body = Vec::new();
        let mut flags = self.flags | if self.double { 0x2000 } else { 0x1000 };
        if !self.normals.is_empty() {
            flags |= 0x1;
        }
        if !self.uvs.is_empty() {
            flags |= 0x2;
        }
        if !self.colors.is_empty() {
            flags |= 0x8;
        }
        body.extend(flags.to_le_bytes());
        if version == 4 {
            body.extend(self.name.bytes());
            body.push(0);
        }
        let n = self.claimed_vertices.unwrap_or(self.positions.len() as u64);
        body.extend(n.to_le_bytes());
        body.extend((self.indices.len() as u64).to_le_bytes());
        let mut real = |v: f64| {
            if self.double {
                body.extend(v.to_le_bytes());
            } else {
                body.extend((v as f32).to_le_bytes());
            }
        };
        for p in self.positions.iter().chain(&self.normals) {
            p.iter().for_each(|&v| real(v));
        }
        for t in &self.uvs {
            t.iter().for_each(|&v| real(v));
        }
        for c in &self.colors {
            c.iter().for_each(|&v| real(v));
        }
        for t in &self.indices {
            for i in t {
                body.extend(i.to_le_bytes());
            }
        }
        let mut z = ZlibEncoder::new(Vec::new(), Compression::default());
        z.write_all(&body).unwrap();
        let mut out = vec![0x1C, 0x04];
        out.extend(version.to_le_bytes());
        out.extend(z.finish().unwrap());
        out
    }
}

/// A file of several meshes with the offset table and count at the end.
fn file(version: u16, meshes: &[M]) -> Vec<u8> {
    let mut out = Vec::new();
    let mut offsets = Vec::new();
    for m in meshes {
        offsets.push(out.len() as u64);
        out.extend(m.bytes(version));
    }
    for o in offsets {
        if version == 4 {
            out.extend(o.to_le_bytes());
        } else {
            out.extend((o as u32).to_le_bytes());
        }
    }
    out.extend((meshes.len() as u32).to_le_bytes());
    out
}

fn write(dir: &Path, name: &str, bytes: &[u8]) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, bytes).unwrap();
    p
}

fn load(dir: &Path, file: &str, extra: &str) -> Result<SceneDescription, LoadError> {
    load_in(
        dir,
        "scene.xml",
        &scene(&format!(
            "<shape type=\"serialized\">\n  <string name=\"filename\" value=\"{file}\"/>{extra}\n</shape>"
        )),
    )
}

fn index(i: i64) -> String {
    format!("<integer name=\"shape_index\" value=\"{i}\"/>")
}

fn mesh(d: &SceneDescription) -> &TriangleMesh {
    match &d.shapes[0].geometry {
        ShapeGeometry::Mesh(m) => m,
        other => panic!("not a mesh: {other:?}"),
    }
}

fn two_meshes() -> [M; 2] {
    let a = M {
        name: "first",
        uvs: vec![[0.0, 0.0], [1.0, 0.0], [0.25, 0.75]],
        colors: vec![[1.0, 0.0, 0.0]; 3],
        ..M::triangle()
    };
    let b = M {
        name: "second",
        double: true,
        positions: vec![
            [0.0, 0.0, 1.0],
            [2.0, 0.0, 1.0],
            [2.0, 2.0, 1.0],
            [0.0, 2.0, 1.0],
        ],
        normals: vec![[0.0, 0.0, 3.0]; 4],
        indices: vec![[0, 1, 2], [2, 3, 0]],
        ..Default::default()
    };
    [a, b]
}

#[test]
fn versions_3_and_4_with_shape_index() {
    let dir = temp_dir("serialized-roundtrip");
    for version in [3u16, 4] {
        let name = format!("v{version}.serialized");
        write(&dir, &name, &file(version, &two_meshes()));
        for extra in [String::new(), index(0)] {
            let d = load(&dir, &name, &extra).unwrap_or_else(|e| panic!("v{version}: {e}"));
            let m = mesh(&d);
            assert_eq!(m.positions, vec![Vec3::ZERO, Vec3::X, Vec3::Y]);
            assert_eq!(
                m.uvs,
                vec![Vec2::ZERO, Vec2::X, Vec2::new(0.25, 0.75)],
                "uvs are not flipped"
            );
            assert_eq!(m.indices, vec![[0, 1, 2]]);
            assert_eq!(m.normals, vec![Vec3::Z; 3], "computed normals");
            assert!(common::own_warnings(&d).is_empty(), "{:#?}", d.warnings);
        }
        let d = load(&dir, &name, &index(1)).unwrap_or_else(|e| panic!("v{version}: {e}"));
        let m = mesh(&d);
        assert_eq!(m.positions[2], Vec3::new(2.0, 2.0, 1.0));
        assert_eq!(m.normals, vec![Vec3::Z; 4], "normals are normalised");
        assert!(m.uvs.is_empty());
        assert_eq!(m.indices, vec![[0, 1, 2], [2, 3, 0]]);
        let d = load(
            &dir,
            &name,
            &(index(1) + "<boolean name=\"face_normals\" value=\"true\"/>"),
        )
        .unwrap();
        assert!(mesh(&d).normals.is_empty());

        let e = load(&dir, &name, &index(2)).unwrap_err().to_string();
        assert!(
            e.contains("shape_index 2 is out of range: the file's table lists 2 meshes (0..1)"),
            "{e}"
        );
        let e = load(&dir, &name, &index(-1)).unwrap_err().to_string();
        assert!(
            e.contains("shape_index") && e.contains("out of range"),
            "{e}"
        );
    }
    // A single mesh without a table is fine for shape_index 0.
    write(&dir, "one.serialized", &M::triangle().bytes(4));
    let d = load(&dir, "one.serialized", "").unwrap();
    assert_eq!(mesh(&d).indices, vec![[0, 1, 2]]);
}

#[test]
fn face_normals_flag_is_ignored_with_a_warning() {
    let dir = temp_dir("serialized-flag");
    let m = M {
        flags: 0x10,
        normals: vec![[0.0, 0.0, 1.0]; 3],
        ..M::triangle()
    };
    write(&dir, "f.serialized", &file(4, &[m]));
    let d = load(&dir, "f.serialized", "").unwrap();
    assert_eq!(mesh(&d).normals, vec![Vec3::Z; 3]);
    let w = d.warnings.join("\n");
    assert!(w.contains("face-normals flag (0x0010) is ignored"), "{w}");
    assert!(w.contains("f.serialized"), "{w}");
}

fn expected(path: &Path) -> Vec<(String, Vec<f64>)> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(|l| {
            let mut it = l.split_whitespace();
            let label = format!("{} {}", it.next().unwrap(), it.next().unwrap());
            (label, it.map(|t| t.parse().unwrap()).collect())
        })
        .collect()
}

#[test]
fn fixtures_load_as_mitsuba_3_loads_them() {
    // Written by tests/data/make_fixtures.py (Python's zlib), loaded there by Mitsuba 3.9.1;
    // mesh 0 has no normals, so this also compares the computed vertex normals with Mitsuba's.
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data");
    for version in [3, 4] {
        let name = format!("two_meshes_v{version}.serialized");
        let want = expected(&data.join(format!("two_meshes_v{version}.expected.txt")));
        for shape in 0..2 {
            let d = load(&data, &name, &index(shape)).unwrap_or_else(|e| panic!("{e}"));
            let m = mesh(&d);
            let have: [Vec<f64>; 4] = [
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
            ];
            let rows: Vec<_> = want
                .iter()
                .filter(|(l, _)| l.starts_with(&format!("mesh{shape} ")))
                .collect();
            assert_eq!(rows.len(), 4);
            for ((label, w), h) in rows.iter().zip(&have) {
                assert_eq!(w.len(), h.len(), "v{version} {label}");
                for (a, b) in w.iter().zip(h) {
                    assert!((a - b).abs() < 1e-6, "v{version} {label}: {w:?} vs {h:?}");
                }
            }
            if shape == 1 {
                assert!(d.warnings.join("\n").contains("0x0010"), "{:?}", d.warnings);
            }
        }
    }
}

fn error(dir: &Path, bytes: &[u8], extra: &str) -> String {
    write(dir, "bad.serialized", bytes);
    let e = load(dir, "bad.serialized", extra)
        .expect_err("loaded a broken file")
        .to_string();
    assert!(!e.contains('\n'), "{e}");
    assert!(e.contains("bad.serialized"), "{e}");
    e
}

#[test]
fn broken_files_give_clear_errors() {
    let dir = temp_dir("serialized-errors");
    let good = file(4, &two_meshes());

    // Truncated: the first mesh's stream is cut.
    let e = error(&dir, &good[..30], "");
    assert!(e.contains("the compressed data ends early"), "{e}");
    assert!(e.contains("mesh 0: at byte"), "{e}");
    // Truncated table: shape_index 1 cannot be found.
    let e = error(&dir, &good[..good.len() - 2], &index(1));
    assert!(
        e.contains("byte offset") || e.contains("out of range"),
        "{e}"
    );
    // Corrupt compressed data.
    let mut corrupt = good.clone();
    for b in &mut corrupt[6..20] {
        *b ^= 0x5a;
    }
    let e = error(&dir, &corrupt, "");
    assert!(
        e.contains("corrupt compressed data") || e.contains("ends early"),
        "{e}"
    );
    // Not the format, unknown version.
    let e = error(&dir, b"ply\nformat ascii 1.0\n", "");
    assert!(
        e.contains("not a Mitsuba serialized mesh") && e.contains("byte offset 0"),
        "{e}"
    );
    let e = error(&dir, &[0x1C, 0x04, 5, 0, 0, 0], "");
    assert!(e.contains("unsupported serialized format version 5"), "{e}");

    // Absurd counts fail at once.
    let absurd = M {
        claimed_vertices: Some(1 << 40),
        ..M::triangle()
    };
    let e = error(&dir, &absurd.bytes(4), "");
    assert!(e.contains("vertices are more than a mesh can index"), "{e}");
    let absurd = M {
        claimed_vertices: Some(4_000_000_000),
        ..M::triangle()
    };
    let e = error(&dir, &absurd.bytes(3), "");
    assert!(
        e.contains("more than its") && e.contains("compressed bytes can hold"),
        "{e}"
    );
    // More vertices claimed than stored (but plausible): the data runs out.
    let short = M {
        claimed_vertices: Some(5),
        ..M::triangle()
    };
    let e = error(&dir, &short.bytes(4), "");
    assert!(e.contains("ends early"), "{e}");

    // Index out of range, NaN.
    let bad_index = M {
        indices: vec![[0, 1, 3]],
        ..M::triangle()
    };
    let e = error(&dir, &bad_index.bytes(4), "");
    assert!(
        e.contains("triangle 0: vertex index 3 is out of range (the mesh has 3 vertices)"),
        "{e}"
    );
    assert!(e.contains("at byte 65 of the data"), "{e}");
    let mut nan = M::triangle();
    nan.positions[2][1] = f64::NAN;
    let e = error(&dir, &nan.bytes(3), "");
    assert!(e.contains("vertex 2 has a non-finite position"), "{e}");
}

#[test]
fn arbitrary_bytes_never_panic() {
    let good = file(3, &two_meshes());
    for cut in 0..good.len() {
        for index in [0, 1, 7] {
            let _ = scene::serialized::parse(&good[..cut], index);
        }
    }
    for i in 0..good.len() {
        let mut b = good.clone();
        b[i] ^= 0xff;
        for index in [0, 1] {
            let _ = scene::serialized::parse(&b, index);
        }
    }
}
