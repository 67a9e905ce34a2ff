//! A reader for Mitsuba's `.serialized` meshes, following the format description in Mitsuba 3's
//! `src/shapes/serialized.cpp` and what Mitsuba 3.9.1 reads from such files.
//!
//! Layout (all little endian): each mesh is an uncompressed `u16` format id `0x041C` and `u16`
//! version (3 or 4), then a zlib (DEFLATE) stream holding
//! - `u32` flags: `0x0001` vertex normals, `0x0002` texture coordinates, `0x0008` vertex
//!   colours, `0x0010` face normals, `0x1000` single precision, `0x2000` double precision;
//! - version 4 only: the mesh's name, UTF-8, NUL-terminated;
//! - `u64` vertex count and `u64` triangle count;
//! - positions (x y z per vertex), then normals, texture coordinates (u v) and colours (r g b)
//!   when flagged, as `f32` or (double precision) `f64`;
//! - triangles as three `u32` vertex indices each.
//!
//! Several meshes may be concatenated; the file then ends with the byte offset of each mesh
//! (`u32` in version 3, `u64` in version 4) and the `u32` number of meshes, and `shape_index`
//! picks one (the first mesh is read from the start of the file without the table, as Mitsuba
//! does). Like Mitsuba 3, texture coordinates are not flipped, colours are skipped and the
//! face-normals flag is ignored (with a warning here: use the `face_normals` property).
//!
//! Robustness: counts never size an allocation; a header whose counts need more data than the
//! compressed stream could expand to (DEFLATE expands at most 1032:1) is rejected at once;
//! truncated or corrupt streams, indices out of range and non-finite values are errors with
//! the offset in the decompressed data and the stream's offset in the file.

use std::io::{BufReader, ErrorKind, Read};

use flate2::read::ZlibDecoder;
use glam::{Vec2, Vec3};

use crate::meshfile::{FilePos, MeshData, MeshFile, MeshFileError, bounded_capacity};

/// The format identifier at the start of every mesh.
pub const FORMAT_ID: u16 = 0x041C;

/// Flag: the mesh has vertex normals.
pub const HAS_NORMALS: u32 = 0x0001;
/// Flag: the mesh has texture coordinates.
pub const HAS_TEXCOORDS: u32 = 0x0002;
/// Flag: the mesh has vertex colours.
pub const HAS_COLORS: u32 = 0x0008;
/// Flag: render with face normals (ignored by Mitsuba 3).
pub const FACE_NORMALS: u32 = 0x0010;
/// Flag: values are single precision.
pub const SINGLE_PRECISION: u32 = 0x1000;
/// Flag: values are double precision.
pub const DOUBLE_PRECISION: u32 = 0x2000;

/// Largest expansion of a DEFLATE stream (258-byte matches coded in about 2 bits: 1032:1).
const MAX_DEFLATE_RATIO: u64 = 1032;

/// Longest mesh name accepted.
const MAX_NAME: usize = 1 << 16;

fn err(offset: u64, message: impl Into<String>) -> MeshFileError {
    MeshFileError::new(FilePos::Byte(offset), message)
}

fn u16_at(b: &[u8], at: usize) -> Option<u16> {
    Some(u16::from_le_bytes(
        b.get(at..at.checked_add(2)?)?.try_into().ok()?,
    ))
}

fn u32_at(b: &[u8], at: usize) -> Option<u32> {
    Some(u32::from_le_bytes(
        b.get(at..at.checked_add(4)?)?.try_into().ok()?,
    ))
}

fn u64_at(b: &[u8], at: usize) -> Option<u64> {
    Some(u64::from_le_bytes(
        b.get(at..at.checked_add(8)?)?.try_into().ok()?,
    ))
}

/// The version of the mesh header at `at`, checked.
fn header(bytes: &[u8], at: usize) -> Result<u16, MeshFileError> {
    let (Some(id), Some(version)) = (u16_at(bytes, at), u16_at(bytes, at + 2)) else {
        return Err(err(
            at as u64,
            "the file ends inside a mesh header (4 bytes: format id and version)",
        ));
    };
    if id != FORMAT_ID {
        return Err(err(
            at as u64,
            format!("not a Mitsuba serialized mesh (format id 0x{id:04X}, expected 0x041C)"),
        ));
    }
    if version != 3 && version != 4 {
        return Err(err(
            at as u64 + 2,
            format!("unsupported serialized format version {version} (3 and 4 are supported)"),
        ));
    }
    Ok(version)
}

/// The number of meshes the table at the end of a file gives (`None` when the file is too
/// short to hold one; a file with one mesh may have no table at all).
pub fn mesh_count(bytes: &[u8]) -> Option<u32> {
    bytes.len().checked_sub(4).and_then(|at| u32_at(bytes, at))
}

/// File offset of the compressed stream of mesh `index`.
fn stream_start(bytes: &[u8], version: u16, index: u32) -> Result<usize, MeshFileError> {
    if index == 0 {
        return Ok(4);
    }
    let len = bytes.len();
    let Some(count) = mesh_count(bytes) else {
        return Err(err(0, "the file is too short to hold a table of meshes"));
    };
    if index >= count {
        return Err(err(
            len.saturating_sub(4) as u64,
            format!(
                "shape_index {index} is out of range: the file's table lists {count} meshes (0..{})",
                count.saturating_sub(1)
            ),
        ));
    }
    let entry = if version == 4 { 8u64 } else { 4 };
    let back = entry * (count - index) as u64 + 4;
    let Some(at) = (len as u64).checked_sub(back) else {
        return Err(err(
            0,
            format!("the table of {count} meshes does not fit in the file ({len} bytes)"),
        ));
    };
    let at = at as usize;
    let offset = if version == 4 {
        u64_at(bytes, at)
    } else {
        u32_at(bytes, at).map(u64::from)
    }
    .unwrap_or(u64::MAX);
    if offset.saturating_add(4) > len as u64 {
        return Err(err(
            at as u64,
            format!(
                "mesh {index} starts at offset {offset}, past the end of the file ({len} bytes)"
            ),
        ));
    }
    let offset = offset as usize;
    let v = header(bytes, offset)?;
    if v != version {
        return Err(err(
            offset as u64 + 2,
            format!("mesh {index} has format version {v}, the file's first mesh {version}"),
        ));
    }
    Ok(offset + 4)
}

/// The decompressed stream of one mesh, counting the bytes read.
struct Stream<'a> {
    inner: BufReader<ZlibDecoder<&'a [u8]>>,
    offset: u64,
    mesh: u32,
    start: u64,
}

impl Stream<'_> {
    fn pos(&self) -> FilePos {
        FilePos::Decompressed {
            mesh: self.mesh,
            stream_start: self.start,
            offset: self.offset,
        }
    }

    fn bytes<const N: usize>(
        &mut self,
        what: &dyn Fn() -> String,
    ) -> Result<[u8; N], MeshFileError> {
        let mut a = [0u8; N];
        match self.inner.read_exact(&mut a) {
            Ok(()) => {
                self.offset += N as u64;
                Ok(a)
            }
            Err(e) if e.kind() == ErrorKind::UnexpectedEof => Err(MeshFileError::new(
                self.pos(),
                format!("the compressed data ends early, in {}", what()),
            )),
            Err(e) => Err(MeshFileError::new(
                self.pos(),
                format!("corrupt compressed data in {}: {e}", what()),
            )),
        }
    }

    fn u32(&mut self, what: &dyn Fn() -> String) -> Result<u32, MeshFileError> {
        Ok(u32::from_le_bytes(self.bytes(what)?))
    }

    fn u64(&mut self, what: &dyn Fn() -> String) -> Result<u64, MeshFileError> {
        Ok(u64::from_le_bytes(self.bytes(what)?))
    }

    fn real(&mut self, double: bool, what: &dyn Fn() -> String) -> Result<f32, MeshFileError> {
        Ok(if double {
            f64::from_le_bytes(self.bytes(what)?) as f32
        } else {
            f32::from_le_bytes(self.bytes(what)?)
        })
    }

    fn vec3(&mut self, double: bool, what: &dyn Fn() -> String) -> Result<Vec3, MeshFileError> {
        Ok(Vec3::new(
            self.real(double, what)?,
            self.real(double, what)?,
            self.real(double, what)?,
        ))
    }
}

/// Reads mesh `shape_index` of a `.serialized` file's bytes, in the file's coordinates.
pub fn parse(bytes: &[u8], shape_index: u32) -> Result<MeshFile, MeshFileError> {
    let version = header(bytes, 0)?;
    let start = stream_start(bytes, version, shape_index)?;
    let compressed = &bytes[start..];
    let mut s = Stream {
        inner: BufReader::new(ZlibDecoder::new(compressed)),
        offset: 0,
        mesh: shape_index,
        start: start as u64,
    };
    let mut out = MeshFile::default();
    let flags = s.u32(&|| "the flags".to_string())?;
    if version == 4 {
        let mut name = Vec::new();
        loop {
            let [c] = s.bytes::<1>(&|| "the mesh name".to_string())?;
            if c == 0 {
                break;
            }
            if name.len() >= MAX_NAME {
                return Err(MeshFileError::new(
                    s.pos(),
                    format!("the mesh name is longer than {MAX_NAME} bytes"),
                ));
            }
            name.push(c);
        }
    }
    let vertex_count = s.u64(&|| "the vertex count".to_string())?;
    let face_count = s.u64(&|| "the triangle count".to_string())?;
    let double = flags & DOUBLE_PRECISION != 0;
    let has_n = flags & HAS_NORMALS != 0;
    let has_uv = flags & HAS_TEXCOORDS != 0;
    let has_c = flags & HAS_COLORS != 0;
    if flags & FACE_NORMALS != 0 {
        out.warnings.push(
            "the mesh's face-normals flag (0x0010) is ignored, as Mitsuba 3 ignores it; set the shape's face_normals property instead"
                .to_string(),
        );
    }
    if vertex_count >= u32::MAX as u64 {
        return Err(MeshFileError::new(
            s.pos(),
            format!("{vertex_count} vertices are more than a mesh can index"),
        ));
    }
    let real = if double { 8u64 } else { 4 };
    let per_vertex = real * (3 + 3 * has_n as u64 + 2 * has_uv as u64 + 3 * has_c as u64);
    let needed = vertex_count
        .saturating_mul(per_vertex)
        .saturating_add(face_count.saturating_mul(12));
    let available = (compressed.len() as u64).saturating_mul(MAX_DEFLATE_RATIO);
    if needed > available.saturating_add(1024) {
        return Err(MeshFileError::new(
            s.pos(),
            format!(
                "the mesh claims {vertex_count} vertices and {face_count} triangles ({needed} bytes), more than its {} compressed bytes can hold (truncated file or wrong counts)",
                compressed.len()
            ),
        ));
    }
    let vc = vertex_count as u32;
    let cap = bounded_capacity(vertex_count, per_vertex, available);
    let mut mesh = MeshData {
        positions: Vec::with_capacity(cap),
        ..Default::default()
    };
    let check = |v: Vec3, i: u32, what: &str, at: FilePos| {
        if v.is_finite() {
            Ok(v)
        } else {
            Err(MeshFileError::new(
                at,
                format!(
                    "vertex {i} has a non-finite {what} ({}, {}, {})",
                    v.x, v.y, v.z
                ),
            ))
        }
    };
    for i in 0..vc {
        let at = s.pos();
        let what = || format!("the position of vertex {i} of {vc}");
        let p = s.vec3(double, &what)?;
        mesh.positions.push(check(p, i, "position", at)?);
    }
    if has_n {
        mesh.normals.reserve(cap);
        for i in 0..vc {
            let at = s.pos();
            let what = || format!("the normal of vertex {i} of {vc}");
            let n = s.vec3(double, &what)?;
            mesh.normals.push(check(n, i, "normal", at)?);
        }
    }
    if has_uv {
        mesh.uvs.reserve(cap);
        for i in 0..vc {
            let at = s.pos();
            let what = || format!("the texture coordinates of vertex {i} of {vc}");
            let uv = Vec2::new(s.real(double, &what)?, s.real(double, &what)?);
            check(uv.extend(0.0), i, "texture coordinate", at)?;
            mesh.uvs.push(uv);
        }
    }
    if has_c {
        for i in 0..vc {
            let what = || format!("the colour of vertex {i} of {vc}");
            s.vec3(double, &what)?;
        }
    }
    mesh.indices
        .reserve(bounded_capacity(face_count, 12, available));
    for f in 0..face_count {
        let mut tri = [0u32; 3];
        for k in &mut tri {
            let at = s.pos();
            let what = || format!("triangle {f} of {face_count}");
            *k = s.u32(&what)?;
            if *k >= vc {
                return Err(MeshFileError::new(
                    at,
                    format!(
                        "triangle {f}: vertex index {k} is out of range (the mesh has {vc} vertices)"
                    ),
                ));
            }
        }
        mesh.indices.push(tri);
    }
    out.mesh = mesh;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_foreign_files() {
        let e = parse(b"PK\x03\x04rest", 0).unwrap_err();
        assert!(e.message.contains("format id"), "{e}");
        let e = parse(&[0x1C, 0x04, 9, 0], 0).unwrap_err();
        assert!(e.message.contains("version 9"), "{e}");
        let e = parse(&[0x1C], 0).unwrap_err();
        assert!(e.message.contains("ends inside"), "{e}");
        let e = parse(&[0x1C, 0x04, 4, 0, 1, 2, 3], 0).unwrap_err();
        assert!(e.message.contains("compressed"), "{e}");
    }
}
