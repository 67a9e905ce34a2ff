//! A reader for Stanford PLY meshes following Mitsuba 3's `ply` shape (`src/shapes/ply.cpp`).
//!
//! The format (Greg Turk, "The PLY Polygon File Format", 1994): a text header — `ply`,
//! `format ascii|binary_little_endian|binary_big_endian 1.0`, `comment` lines, and
//! `element NAME COUNT` declarations each followed by its `property TYPE NAME` or
//! `property list COUNT_TYPE ITEM_TYPE NAME` lines — ended by `end_header`, then the elements'
//! data in declaration order: whitespace-separated numbers (ASCII) or packed values (binary).
//!
//! What is read, as in Mitsuba 3:
//! - types `char uchar short ushort int uint float double` and Mitsuba's extensions
//!   `int8 … uint32`, `long ulong`, `half float16 float32 float64` (plus `int64 uint64`);
//! - the `vertex` element's `x y z`; `nx ny nz` when all three exist; texture coordinates from
//!   `u v`, else `texture_u texture_v`, else `s t` — **not flipped** (Mitsuba's PLY reader,
//!   unlike its OBJ reader, keeps `v` as written; confirmed with Mitsuba 3.9.1);
//! - the `face` element's `vertex_index` (preferred) or `vertex_indices` list, of any count and
//!   index types; other properties and elements are skipped;
//! - content after the last element is an error, as in Mitsuba.
//!
//! Deviations: Mitsuba accepts triangles only; polygons with more corners are fan-triangulated
//! here (with a warning) and faces with fewer than 3 corners are skipped (with a warning).
//! Integer-typed coordinates are read by value (Mitsuba normalises integer vertex properties,
//! which is meant for colours). `obj_info` header lines are accepted as comments.
//!
//! Robustness: counts in the header never size an allocation beyond what the remaining bytes
//! can hold; a count larger than the data is an error naming the element and the offset where
//! the data ran out; indices out of range, negative indices and non-finite positions, normals
//! and texture coordinates are errors with the element's position (byte offset for binary
//! files, line and column for ASCII files).
//!
//! The reader is split by stage: `header` parses the text header into element declarations,
//! `source` decodes the values of the body (binary or ASCII), and `assemble` walks the
//! declared elements and builds the mesh from the `vertex` and `face` data.

mod assemble;
mod header;
mod source;

use crate::meshfile::{MeshFile, MeshFileError};

use header::{Format, parse_header};
use source::{Ascii, Binary};

/// Reads a PLY file's bytes into a mesh (positions, optional normals and texture coordinates,
/// triangles) in the file's coordinates.
pub fn parse(bytes: &[u8]) -> Result<MeshFile, MeshFileError> {
    let header = parse_header(bytes)?;
    match header.format {
        Format::Ascii => {
            let line = header_lines(bytes, header.data_start);
            let mut src = Ascii {
                data: bytes,
                pos: header.data_start,
                line,
                line_start: header.data_start,
            };
            assemble::read_body(&mut src, &header)
        }
        Format::BinaryLe | Format::BinaryBe => {
            let mut src = Binary {
                data: bytes,
                pos: header.data_start,
                big_endian: header.format == Format::BinaryBe,
            };
            assemble::read_body(&mut src, &header)
        }
    }
}

/// The 1-based line number at byte offset `at`.
fn header_lines(bytes: &[u8], at: usize) -> u32 {
    let n = bytes[..at.min(bytes.len())]
        .iter()
        .filter(|&&b| b == b'\n')
        .count();
    u32::try_from(n + 1).unwrap_or(u32::MAX)
}

#[cfg(test)]
mod tests {
    use glam::Vec3;

    use super::*;
    use crate::meshfile::FilePos;

    fn ascii(body: &str) -> String {
        format!(
            "ply\nformat ascii 1.0\ncomment test\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n{body}"
        )
    }

    #[test]
    fn reads_a_triangle() {
        let m = parse(ascii("0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n").as_bytes()).unwrap();
        assert_eq!(m.mesh.positions, vec![Vec3::ZERO, Vec3::X, Vec3::Y]);
        assert_eq!(m.mesh.indices, vec![[0, 1, 2]]);
        assert!(m.mesh.normals.is_empty() && m.mesh.uvs.is_empty());
    }

    #[test]
    fn errors_carry_line_and_column() {
        let e = parse(ascii("0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n").as_bytes()).unwrap_err();
        assert_eq!(e.pos, FilePos::Text { line: 14, col: 7 }, "{e}");
        assert!(e.message.contains("vertex index 7 is out of range"), "{e}");
        let e = parse(ascii("0 0 0\n1 0 0\n0 1 0\n3 0 1\n").as_bytes()).unwrap_err();
        assert!(e.message.contains("unexpected end of file"), "{e}");
        let e = parse(ascii("0 0 0\n1 x 0\n0 1 0\n3 0 1 2\n").as_bytes()).unwrap_err();
        assert_eq!(e.pos, FilePos::Text { line: 12, col: 3 }, "{e}");
        let e = parse(ascii("0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n9\n").as_bytes()).unwrap_err();
        assert!(e.message.contains("trailing"), "{e}");
    }
}
