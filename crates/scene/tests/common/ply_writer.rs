//! A tiny PLY writer for the `ply` shape tests (every format and property type the tests
//! need, and headers that lie about counts), and loading a scene with one `ply` shape.

use std::path::{Path, PathBuf};

use render::geometry::{ShapeGeometry, TriangleMesh};
use render::scene::SceneDescription;
use scene::LoadError;

use super::{load_in, scene};

#[derive(Clone, Copy, PartialEq)]
pub enum Fmt {
    Ascii,
    Le,
    Be,
}

/// A PLY property type and how to encode a value of it.
#[derive(Clone, Copy)]
pub enum Ty {
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Ty {
    pub fn name(self) -> &'static str {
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

    pub fn put(self, out: &mut Vec<u8>, v: f64, fmt: Fmt) {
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
pub struct Ply {
    pub fmt: Fmt,
    pub vprops: Vec<(&'static str, Ty)>,
    pub verts: Vec<Vec<f64>>,
    pub count_ty: Ty,
    pub index_ty: Ty,
    pub list_name: &'static str,
    pub faces: Vec<Vec<f64>>,
    /// The face count written in the header (the real count when `None`).
    pub claimed_faces: Option<u64>,
}

impl Ply {
    pub fn new(fmt: Fmt, vprops: &[(&'static str, Ty)], verts: &[&[f64]], faces: &[&[u32]]) -> Ply {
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

    pub fn bytes(&self) -> Vec<u8> {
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

pub const XYZ: [(&str, Ty); 3] = [("x", Ty::F32), ("y", Ty::F32), ("z", Ty::F32)];

pub fn write(dir: &Path, name: &str, bytes: &[u8]) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, bytes).unwrap();
    p
}

pub fn shape_xml(file: &str, extra: &str) -> String {
    scene(&format!(
        "<shape type=\"ply\">\n  <string name=\"filename\" value=\"{file}\"/>{extra}\n</shape>"
    ))
}

pub fn load_ply(dir: &Path, file: &str, extra: &str) -> Result<SceneDescription, LoadError> {
    load_in(dir, "scene.xml", &shape_xml(file, extra))
}

pub fn mesh(d: &SceneDescription) -> &TriangleMesh {
    match &d.shapes[0].geometry {
        ShapeGeometry::Mesh(m) => m,
        other => panic!("not a mesh: {other:?}"),
    }
}
