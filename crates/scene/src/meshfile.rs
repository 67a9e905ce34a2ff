//! What the binary and text mesh readers ([`crate::ply`], [`crate::serialized`]) share: the
//! mesh they produce, where in a file a problem lies, and the checks every mesh passes before
//! it reaches the renderer (indices in range, finite positions, normals and texture
//! coordinates).
//!
//! The readers never size an allocation from a count written in the file: vectors grow with
//! the data actually read, or are reserved for at most what the remaining bytes can hold.

use std::fmt;

use glam::{Vec2, Vec3};

/// A triangle mesh as read from a file, in the file's (local) coordinates.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MeshData {
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// One normal per vertex, or empty when the file has none.
    pub normals: Vec<Vec3>,
    /// One texture coordinate per vertex, or empty when the file has none.
    pub uvs: Vec<Vec2>,
    /// Triangles as vertex indices.
    pub indices: Vec<[u32; 3]>,
}

/// Where in a mesh file a problem lies.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FilePos {
    /// The file as a whole.
    File,
    /// A byte offset in the file.
    Byte(u64),
    /// A byte offset in the decompressed data of mesh `mesh` of a `.serialized` file (its
    /// compressed stream starts at file offset `stream_start`).
    Decompressed {
        /// Index of the mesh in the file.
        mesh: u32,
        /// File offset of that mesh's compressed stream.
        stream_start: u64,
        /// Offset in the decompressed data.
        offset: u64,
    },
    /// A 1-based line and column of a text file.
    Text {
        /// 1-based line.
        line: u32,
        /// 1-based column.
        col: u32,
    },
}

/// A problem in a mesh file: where, and what (one line, no trailing period).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MeshFileError {
    /// Where the problem lies.
    pub pos: FilePos,
    /// What is wrong.
    pub message: String,
}

impl MeshFileError {
    /// An error at `pos`.
    pub fn new(pos: FilePos, message: impl Into<String>) -> Self {
        Self {
            pos,
            message: message.into(),
        }
    }

    /// The message followed by the byte position when the position is one (text positions
    /// are given as the diagnostic's `LINE:COL` instead).
    pub fn message_with_offset(&self) -> String {
        match self.pos {
            FilePos::Byte(b) => format!("{} (at byte offset {b})", self.message),
            FilePos::Decompressed {
                mesh,
                stream_start,
                offset,
            } => format!(
                "{} (mesh {mesh}: at byte {offset} of the data decompressed from the stream at file offset {stream_start})",
                self.message
            ),
            FilePos::File | FilePos::Text { .. } => self.message.clone(),
        }
    }
}

impl fmt::Display for MeshFileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.pos {
            FilePos::Text { line, col } => write!(f, "{line}:{col}: {}", self.message),
            _ => f.write_str(&self.message_with_offset()),
        }
    }
}

impl std::error::Error for MeshFileError {}

/// A mesh read from a file with the warnings found on the way (messages without location).
#[derive(Clone, Debug, Default)]
pub struct MeshFile {
    /// The mesh.
    pub mesh: MeshData,
    /// Problems that did not stop reading.
    pub warnings: Vec<String>,
}

/// Checks what every reader must guarantee: indices address existing vertices, every
/// position, normal and texture coordinate is finite, and the attribute arrays are either
/// empty or one per vertex. `face_pos(i)` locates face `i` in the file for the message.
pub fn validate(
    mesh: &MeshData,
    face_pos: impl Fn(usize) -> FilePos,
    vertex_pos: impl Fn(usize) -> FilePos,
) -> Result<(), MeshFileError> {
    let n = mesh.positions.len();
    for (what, len) in [("normals", mesh.normals.len()), ("uvs", mesh.uvs.len())] {
        if len != 0 && len != n {
            return Err(MeshFileError::new(
                FilePos::File,
                format!("internal error: {len} {what} for {n} vertices"),
            ));
        }
    }
    for (i, p) in mesh.positions.iter().enumerate() {
        if !p.is_finite() {
            return Err(MeshFileError::new(
                vertex_pos(i),
                format!(
                    "vertex {i} has a non-finite position ({}, {}, {})",
                    p.x, p.y, p.z
                ),
            ));
        }
    }
    for (i, v) in mesh.normals.iter().enumerate() {
        if !v.is_finite() {
            return Err(MeshFileError::new(
                vertex_pos(i),
                format!(
                    "vertex {i} has a non-finite normal ({}, {}, {})",
                    v.x, v.y, v.z
                ),
            ));
        }
    }
    for (i, t) in mesh.uvs.iter().enumerate() {
        if !t.is_finite() {
            return Err(MeshFileError::new(
                vertex_pos(i),
                format!(
                    "vertex {i} has a non-finite texture coordinate ({}, {})",
                    t.x, t.y
                ),
            ));
        }
    }
    for (f, tri) in mesh.indices.iter().enumerate() {
        if let Some(&bad) = tri.iter().find(|&&k| k as usize >= n) {
            return Err(MeshFileError::new(
                face_pos(f),
                format!("face {f}: vertex index {bad} is out of range (the file has {n} vertices)"),
            ));
        }
    }
    Ok(())
}

/// Capacity to reserve for `claimed` items of at least `min_size` bytes each when only
/// `remaining` bytes are left: never more than the bytes can hold (nor than 2²⁰ up front).
pub fn bounded_capacity(claimed: u64, min_size: u64, remaining: u64) -> usize {
    let fit = remaining / min_size.max(1);
    claimed.min(fit).min(1 << 20) as usize
}

/// Converts an IEEE 754 half-precision value to `f32`.
pub fn f16_to_f32(h: u16) -> f32 {
    let sign = if h & 0x8000 != 0 { -1.0f32 } else { 1.0 };
    let exp = ((h >> 10) & 0x1f) as i32;
    let mant = (h & 0x3ff) as f32;
    match exp {
        0 => sign * mant * 2f32.powi(-24),
        31 if mant == 0.0 => sign * f32::INFINITY,
        31 => f32::NAN,
        e => sign * (1.0 + mant / 1024.0) * 2f32.powi(e - 15),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn half_floats() {
        assert_eq!(f16_to_f32(0x3c00), 1.0);
        assert_eq!(f16_to_f32(0xc000), -2.0);
        assert_eq!(f16_to_f32(0x3555), 0.333_251_95);
        assert_eq!(f16_to_f32(0x0001), 2f32.powi(-24));
        assert_eq!(f16_to_f32(0x7c00), f32::INFINITY);
        assert!(f16_to_f32(0x7e00).is_nan());
    }

    #[test]
    fn validation_names_the_face_and_vertex() {
        let mut m = MeshData {
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y],
            indices: vec![[0, 1, 2], [0, 1, 3]],
            ..Default::default()
        };
        let e = validate(&m, |f| FilePos::Byte(f as u64 * 10), |_| FilePos::File).unwrap_err();
        assert_eq!(e.pos, FilePos::Byte(10));
        assert!(e.message.contains("face 1: vertex index 3"), "{e}");
        m.indices.pop();
        m.positions[1].y = f32::NAN;
        let e = validate(&m, |_| FilePos::File, |v| FilePos::Byte(v as u64)).unwrap_err();
        assert_eq!(e.pos, FilePos::Byte(1));
        assert!(e.message.contains("vertex 1"), "{e}");
    }

    #[test]
    fn capacity_is_bounded_by_the_bytes_left() {
        assert_eq!(bounded_capacity(1_000_000_000_000_000, 13, 130), 10);
        assert_eq!(bounded_capacity(5, 4, 1 << 40), 5);
        assert_eq!(bounded_capacity(u64::MAX, 0, u64::MAX), 1 << 20);
    }
}
