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

use glam::{Vec2, Vec3};

use crate::meshfile::{FilePos, MeshData, MeshFile, MeshFileError, bounded_capacity};

/// A scalar type of the PLY format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    I64,
    U64,
    F16,
    F32,
    F64,
}

impl Scalar {
    fn from_name(s: &str) -> Option<Scalar> {
        Some(match s {
            "char" | "int8" => Scalar::I8,
            "uchar" | "uint8" => Scalar::U8,
            "short" | "int16" => Scalar::I16,
            "ushort" | "uint16" => Scalar::U16,
            "int" | "int32" => Scalar::I32,
            "uint" | "uint32" => Scalar::U32,
            "long" | "int64" => Scalar::I64,
            "ulong" | "uint64" => Scalar::U64,
            "half" | "float16" => Scalar::F16,
            "float" | "float32" => Scalar::F32,
            "double" | "float64" => Scalar::F64,
            _ => return None,
        })
    }

    fn size(self) -> u64 {
        match self {
            Scalar::I8 | Scalar::U8 => 1,
            Scalar::I16 | Scalar::U16 | Scalar::F16 => 2,
            Scalar::I32 | Scalar::U32 | Scalar::F32 => 4,
            Scalar::I64 | Scalar::U64 | Scalar::F64 => 8,
        }
    }

    fn name(self) -> &'static str {
        match self {
            Scalar::I8 => "char",
            Scalar::U8 => "uchar",
            Scalar::I16 => "short",
            Scalar::U16 => "ushort",
            Scalar::I32 => "int",
            Scalar::U32 => "uint",
            Scalar::I64 => "long",
            Scalar::U64 => "ulong",
            Scalar::F16 => "half",
            Scalar::F32 => "float",
            Scalar::F64 => "double",
        }
    }
}

/// A value read from the file.
#[derive(Clone, Copy, Debug)]
enum Num {
    Int(i128),
    Float(f64),
}

impl Num {
    fn as_f32(self) -> f32 {
        match self {
            Num::Int(i) => i as f32,
            Num::Float(f) => f as f32,
        }
    }

    /// The value as a non-negative integer (integral floats are accepted).
    fn as_count(self) -> Option<u64> {
        match self {
            Num::Int(i) => u64::try_from(i).ok(),
            Num::Float(f) if f >= 0.0 && f.fract() == 0.0 && f < 1.8e19 => Some(f as u64),
            Num::Float(_) => None,
        }
    }
}

#[derive(Clone, Debug)]
enum PropKind {
    Scalar(Scalar),
    List { count: Scalar, item: Scalar },
}

#[derive(Clone, Debug)]
struct Property {
    name: String,
    kind: PropKind,
}

#[derive(Clone, Debug)]
struct Element {
    name: String,
    count: u64,
    props: Vec<Property>,
    line: u32,
}

impl Element {
    /// The smallest number of bytes one element takes in a binary file.
    fn min_size(&self) -> u64 {
        self.props
            .iter()
            .map(|p| match p.kind {
                PropKind::Scalar(s) => s.size(),
                PropKind::List { count, .. } => count.size(),
            })
            .sum()
    }

    fn scalar_index(&self, name: &str) -> Option<usize> {
        self.props
            .iter()
            .position(|p| p.name == name && matches!(p.kind, PropKind::Scalar(_)))
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Format {
    Ascii,
    BinaryLe,
    BinaryBe,
}

struct Header {
    format: Format,
    elements: Vec<Element>,
    /// Byte offset where the data starts.
    data_start: usize,
}

fn header_error(line: u32, message: impl Into<String>) -> MeshFileError {
    MeshFileError::new(FilePos::Text { line, col: 1 }, message)
}

fn parse_header(bytes: &[u8]) -> Result<Header, MeshFileError> {
    let mut pos = 0usize;
    let mut line_no = 0u32;
    let mut format = None;
    let mut elements: Vec<Element> = Vec::new();
    loop {
        if pos >= bytes.len() {
            return Err(header_error(
                line_no.max(1),
                "the PLY header has no 'end_header' line",
            ));
        }
        let end = bytes[pos..]
            .iter()
            .position(|&b| b == b'\n')
            .map(|i| pos + i)
            .unwrap_or(bytes.len());
        let raw = &bytes[pos..end];
        pos = (end + 1).min(bytes.len());
        line_no = line_no.saturating_add(1);
        let line = std::str::from_utf8(raw)
            .map_err(|_| header_error(line_no, "the PLY header is not text"))?;
        let toks: Vec<&str> = line.split_whitespace().collect();
        if line_no == 1 && toks.as_slice() != ["ply"] {
            return Err(header_error(
                1,
                "not a PLY file (the first line must be 'ply')",
            ));
        }
        let Some(&keyword) = toks.first() else {
            continue;
        };
        match keyword {
            "ply" if line_no == 1 => {}
            "ply" => return Err(header_error(line_no, "duplicate 'ply' line")),
            "comment" | "obj_info" => {}
            "format" => {
                if format.is_some() {
                    return Err(header_error(line_no, "duplicate 'format' line"));
                }
                let f = match toks.get(1).copied() {
                    Some("ascii") => Format::Ascii,
                    Some("binary_little_endian") => Format::BinaryLe,
                    Some("binary_big_endian") => Format::BinaryBe,
                    other => {
                        return Err(header_error(
                            line_no,
                            format!(
                                "unknown PLY format '{}' (expected ascii, binary_little_endian or binary_big_endian)",
                                other.unwrap_or("")
                            ),
                        ));
                    }
                };
                if toks.get(2).copied() != Some("1.0") || toks.len() != 3 {
                    return Err(header_error(
                        line_no,
                        format!("unsupported PLY version in '{line}' (expected 1.0)"),
                    ));
                }
                format = Some(f);
            }
            "element" => {
                let (Some(name), Some(count), 3) = (toks.get(1), toks.get(2), toks.len()) else {
                    return Err(header_error(
                        line_no,
                        format!("malformed element line '{line}' (expected 'element NAME COUNT')"),
                    ));
                };
                let count: u64 = count.parse().map_err(|_| {
                    header_error(
                        line_no,
                        format!("element count '{count}' is not a non-negative integer"),
                    )
                })?;
                elements.push(Element {
                    name: name.to_string(),
                    count,
                    props: Vec::new(),
                    line: line_no,
                });
            }
            "property" => {
                let Some(el) = elements.last_mut() else {
                    return Err(header_error(line_no, "'property' before any 'element'"));
                };
                let ty = |s: &str| {
                    Scalar::from_name(s).ok_or_else(|| {
                        header_error(line_no, format!("unknown PLY property type '{s}'"))
                    })
                };
                let prop = match toks.as_slice() {
                    ["property", "list", c, i, name] => Property {
                        name: name.to_string(),
                        kind: PropKind::List {
                            count: ty(c)?,
                            item: ty(i)?,
                        },
                    },
                    ["property", t, name] if *t != "list" => Property {
                        name: name.to_string(),
                        kind: PropKind::Scalar(ty(t)?),
                    },
                    _ => {
                        return Err(header_error(
                            line_no,
                            format!("malformed property line '{line}'"),
                        ));
                    }
                };
                el.props.push(prop);
            }
            "end_header" => {
                if toks.len() != 1 {
                    return Err(header_error(line_no, "excess tokens after 'end_header'"));
                }
                let format = format
                    .ok_or_else(|| header_error(line_no, "the PLY header has no 'format' line"))?;
                return Ok(Header {
                    format,
                    elements,
                    data_start: pos,
                });
            }
            other => {
                return Err(header_error(
                    line_no,
                    format!("unknown PLY header keyword '{other}'"),
                ));
            }
        }
    }
}

/// Where values come from: binary bytes or ASCII tokens.
trait Source {
    /// Reads one value of type `t`.
    fn num(&mut self, t: Scalar) -> Result<Num, MeshFileError>;
    /// The position of the next value.
    fn here(&mut self) -> FilePos;
    /// Whether values have fixed sizes (binary), so that counts can be checked against the
    /// bytes left exactly.
    const BINARY: bool;
    /// Bytes of the file not read yet, binary or text: every value takes at least one, which
    /// bounds what may be reserved up front.
    fn bytes_left(&self) -> u64;
    /// Bytes left for the absurd-count check of binary files; `None` for text.
    fn remaining_bytes(&self) -> Option<u64> {
        Self::BINARY.then(|| self.bytes_left())
    }
    /// Fails if anything but whitespace follows the last element.
    fn finish(&mut self) -> Result<(), MeshFileError>;
}

struct Binary<'a> {
    data: &'a [u8],
    pos: usize,
    big_endian: bool,
}

impl Binary<'_> {
    fn take<const N: usize>(&mut self) -> Result<[u8; N], MeshFileError> {
        let b = self
            .data
            .get(self.pos..self.pos.saturating_add(N))
            .ok_or_else(|| MeshFileError::new(self.here(), "unexpected end of file"))?;
        let mut a = [0u8; N];
        a.copy_from_slice(b);
        if self.big_endian {
            a.reverse();
        }
        self.pos += N;
        Ok(a)
    }
}

impl Source for Binary<'_> {
    const BINARY: bool = true;

    fn num(&mut self, t: Scalar) -> Result<Num, MeshFileError> {
        Ok(match t {
            Scalar::I8 => Num::Int(i8::from_le_bytes(self.take()?) as i128),
            Scalar::U8 => Num::Int(u8::from_le_bytes(self.take()?) as i128),
            Scalar::I16 => Num::Int(i16::from_le_bytes(self.take()?) as i128),
            Scalar::U16 => Num::Int(u16::from_le_bytes(self.take()?) as i128),
            Scalar::I32 => Num::Int(i32::from_le_bytes(self.take()?) as i128),
            Scalar::U32 => Num::Int(u32::from_le_bytes(self.take()?) as i128),
            Scalar::I64 => Num::Int(i64::from_le_bytes(self.take()?) as i128),
            Scalar::U64 => Num::Int(u64::from_le_bytes(self.take()?) as i128),
            Scalar::F16 => {
                Num::Float(crate::meshfile::f16_to_f32(u16::from_le_bytes(self.take()?)) as f64)
            }
            Scalar::F32 => Num::Float(f32::from_le_bytes(self.take()?) as f64),
            Scalar::F64 => Num::Float(f64::from_le_bytes(self.take()?)),
        })
    }

    fn here(&mut self) -> FilePos {
        FilePos::Byte(self.pos as u64)
    }

    fn bytes_left(&self) -> u64 {
        self.data.len().saturating_sub(self.pos) as u64
    }

    fn finish(&mut self) -> Result<(), MeshFileError> {
        let left = self.data.len().saturating_sub(self.pos);
        if left > 0 {
            return Err(MeshFileError::new(
                self.here(),
                format!("{left} bytes of trailing content after the last element"),
            ));
        }
        Ok(())
    }
}

struct Ascii<'a> {
    data: &'a [u8],
    pos: usize,
    line: u32,
    line_start: usize,
}

impl Ascii<'_> {
    fn skip_space(&mut self) {
        while let Some(&b) = self.data.get(self.pos) {
            if b == b'\n' {
                self.line = self.line.saturating_add(1);
                self.line_start = self.pos + 1;
            } else if !b.is_ascii_whitespace() {
                break;
            }
            self.pos += 1;
        }
    }

    /// The next token, with its position.
    fn token(&mut self) -> Option<(&str, FilePos)> {
        self.skip_space();
        let start = self.pos;
        if start >= self.data.len() {
            return None;
        }
        let at = self.here();
        while self
            .data
            .get(self.pos)
            .is_some_and(|b| !b.is_ascii_whitespace())
        {
            self.pos += 1;
        }
        let t = std::str::from_utf8(&self.data[start..self.pos]).unwrap_or("\u{fffd}");
        Some((t, at))
    }
}

impl Source for Ascii<'_> {
    const BINARY: bool = false;

    fn num(&mut self, t: Scalar) -> Result<Num, MeshFileError> {
        let Some((tok, at)) = self.token() else {
            return Err(MeshFileError::new(self.here(), "unexpected end of file"));
        };
        let bad = || {
            MeshFileError::new(
                at,
                format!("could not parse '{tok}' as a '{}' value", t.name()),
            )
        };
        Ok(match t {
            Scalar::F16 | Scalar::F32 | Scalar::F64 => Num::Float(tok.parse().map_err(|_| bad())?),
            _ => {
                let v: i128 = tok.parse().map_err(|_| bad())?;
                let (lo, hi): (i128, i128) = match t {
                    Scalar::I8 => (i8::MIN as i128, i8::MAX as i128),
                    Scalar::U8 => (0, u8::MAX as i128),
                    Scalar::I16 => (i16::MIN as i128, i16::MAX as i128),
                    Scalar::U16 => (0, u16::MAX as i128),
                    Scalar::I32 => (i32::MIN as i128, i32::MAX as i128),
                    Scalar::U32 => (0, u32::MAX as i128),
                    Scalar::I64 => (i64::MIN as i128, i64::MAX as i128),
                    _ => (0, u64::MAX as i128),
                };
                if !(lo..=hi).contains(&v) {
                    return Err(bad());
                }
                Num::Int(v)
            }
        })
    }

    fn here(&mut self) -> FilePos {
        self.skip_space();
        let col = self.pos.saturating_sub(self.line_start) + 1;
        FilePos::Text {
            line: self.line,
            col: u32::try_from(col).unwrap_or(u32::MAX),
        }
    }

    fn bytes_left(&self) -> u64 {
        self.data.len().saturating_sub(self.pos) as u64
    }

    fn finish(&mut self) -> Result<(), MeshFileError> {
        match self.token() {
            Some((tok, at)) => Err(MeshFileError::new(
                at,
                format!("trailing content '{tok}' after the last element"),
            )),
            None => Ok(()),
        }
    }
}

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
            read_body(&mut src, &header)
        }
        Format::BinaryLe | Format::BinaryBe => {
            let mut src = Binary {
                data: bytes,
                pos: header.data_start,
                big_endian: header.format == Format::BinaryBe,
            };
            read_body(&mut src, &header)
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

const X: usize = 0;
const NX: usize = 3;
const U: usize = 6;

fn read_body<S: Source>(src: &mut S, header: &Header) -> Result<MeshFile, MeshFileError> {
    let mut out = MeshFile::default();
    let mut mesh = MeshData::default();
    let vertex_decl = header.elements.iter().find(|e| e.name == "vertex");
    let Some(vertex_decl) = vertex_decl else {
        return Err(header_error(1, "the PLY file has no 'vertex' element"));
    };
    if header
        .elements
        .iter()
        .filter(|e| e.name == "vertex")
        .count()
        > 1
    {
        return Err(header_error(
            vertex_decl.line,
            "the PLY file has more than one 'vertex' element",
        ));
    }
    let vertex_count = u32::try_from(vertex_decl.count)
        .ok()
        .filter(|&n| n < u32::MAX)
        .ok_or_else(|| {
            header_error(
                vertex_decl.line,
                format!(
                    "{} vertices are more than a mesh can index",
                    vertex_decl.count
                ),
            )
        })?;
    let mut faces_seen = false;
    let (mut polygons, mut degenerate) = (0u64, 0u64);
    for el in &header.elements {
        if let Some(remaining) = src.remaining_bytes() {
            let min = el.min_size();
            if el.count.saturating_mul(min) > remaining {
                return Err(MeshFileError::new(
                    src.here(),
                    format!(
                        "the header declares {} '{}' elements of at least {min} bytes each, but only {remaining} bytes follow (truncated file or wrong count)",
                        el.count, el.name
                    ),
                ));
            }
        }
        if el.props.is_empty() {
            continue;
        }
        let context = |i: u64, e: MeshFileError| {
            MeshFileError::new(
                e.pos,
                format!("'{}' element {i} of {}: {}", el.name, el.count, e.message),
            )
        };
        match el.name.as_str() {
            "vertex" => {
                // Slots: x y z nx ny nz u v.
                let mut slot: Vec<Option<usize>> = vec![None; el.props.len()];
                let mut set = |names: &[&str], base: usize| -> bool {
                    let found: Vec<Option<usize>> =
                        names.iter().map(|n| el.scalar_index(n)).collect();
                    if found.iter().all(Option::is_some) {
                        for (k, j) in found.into_iter().flatten().enumerate() {
                            slot[j] = Some(base + k);
                        }
                        true
                    } else {
                        false
                    }
                };
                if !set(&["x", "y", "z"], X) {
                    return Err(header_error(
                        el.line,
                        "the 'vertex' element lacks one of the properties x, y, z",
                    ));
                }
                let has_normals = set(&["nx", "ny", "nz"], NX);
                let has_uvs = set(&["u", "v"], U)
                    || set(&["texture_u", "texture_v"], U)
                    || set(&["s", "t"], U);
                let cap = bounded_capacity(el.count, el.min_size(), src.bytes_left());
                mesh.positions.reserve(cap);
                if has_normals {
                    mesh.normals.reserve(cap);
                }
                if has_uvs {
                    mesh.uvs.reserve(cap);
                }
                for i in 0..el.count {
                    let at = src.here();
                    let mut v = [0.0f32; 8];
                    for (j, p) in el.props.iter().enumerate() {
                        match p.kind {
                            PropKind::Scalar(t) => {
                                let n = src.num(t).map_err(|e| context(i, e))?;
                                if let Some(s) = slot[j] {
                                    v[s] = n.as_f32();
                                }
                            }
                            PropKind::List { count, item } => {
                                skip_list(src, count, item).map_err(|e| context(i, e))?
                            }
                        }
                    }
                    let p = Vec3::new(v[0], v[1], v[2]);
                    let n = Vec3::new(v[3], v[4], v[5]);
                    let uv = Vec2::new(v[6], v[7]);
                    let bad = if !p.is_finite() {
                        Some("position")
                    } else if has_normals && !n.is_finite() {
                        Some("normal")
                    } else if has_uvs && !uv.is_finite() {
                        Some("texture coordinate")
                    } else {
                        None
                    };
                    if let Some(what) = bad {
                        return Err(MeshFileError::new(
                            at,
                            format!("vertex {i} has a non-finite {what}"),
                        ));
                    }
                    mesh.positions.push(p);
                    if has_normals {
                        mesh.normals.push(n);
                    }
                    if has_uvs {
                        mesh.uvs.push(uv);
                    }
                }
            }
            "face" if !faces_seen => {
                faces_seen = true;
                let list = ["vertex_index", "vertex_indices"].iter().find_map(|n| {
                    el.props
                        .iter()
                        .position(|p| p.name == *n && matches!(p.kind, PropKind::List { .. }))
                });
                let Some(list) = list else {
                    return Err(header_error(
                        el.line,
                        "the 'face' element has no 'vertex_index' or 'vertex_indices' list",
                    ));
                };
                let cap = bounded_capacity(el.count, el.min_size(), src.bytes_left());
                mesh.indices.reserve(cap);
                let mut poly: Vec<u32> = Vec::new();
                for i in 0..el.count {
                    for (j, p) in el.props.iter().enumerate() {
                        match p.kind {
                            PropKind::Scalar(t) => {
                                src.num(t).map_err(|e| context(i, e))?;
                            }
                            PropKind::List { count, item } if j == list => {
                                poly.clear();
                                let n = read_count(src, count).map_err(|e| context(i, e))?;
                                for _ in 0..n {
                                    let vat = src.here();
                                    let k = src.num(item).map_err(|e| context(i, e))?;
                                    let idx = k
                                        .as_count()
                                        .filter(|&k| k < vertex_count as u64)
                                        .ok_or_else(|| {
                                            let shown = match k {
                                                Num::Int(v) => v.to_string(),
                                                Num::Float(f) => f.to_string(),
                                            };
                                            MeshFileError::new(
                                                vat,
                                                format!(
                                                    "face {i}: vertex index {shown} is out of range (the file has {vertex_count} vertices)"
                                                ),
                                            )
                                        })?;
                                    poly.push(idx as u32);
                                }
                            }
                            PropKind::List { count, item } => {
                                skip_list(src, count, item).map_err(|e| context(i, e))?
                            }
                        }
                    }
                    match poly.len() {
                        0..=2 => degenerate += 1,
                        n => {
                            if n > 3 {
                                polygons += 1;
                            }
                            for k in 1..n - 1 {
                                mesh.indices.push([poly[0], poly[k], poly[k + 1]]);
                            }
                        }
                    }
                }
            }
            _ => {
                if el.name == "face" {
                    out.warnings
                        .push("a second 'face' element is skipped".to_string());
                }
                for i in 0..el.count {
                    for p in &el.props {
                        match p.kind {
                            PropKind::Scalar(t) => {
                                src.num(t).map_err(|e| context(i, e))?;
                            }
                            PropKind::List { count, item } => {
                                skip_list(src, count, item).map_err(|e| context(i, e))?
                            }
                        }
                    }
                }
            }
        }
    }
    src.finish()?;
    if polygons > 0 {
        out.warnings.push(format!(
            "{polygons} faces with more than 3 vertices were fan-triangulated (Mitsuba 3 accepts only triangles in PLY files)"
        ));
    }
    if degenerate > 0 {
        out.warnings.push(format!(
            "{degenerate} faces with fewer than 3 vertices were skipped"
        ));
    }
    out.mesh = mesh;
    Ok(out)
}

fn read_count<S: Source>(src: &mut S, t: Scalar) -> Result<u64, MeshFileError> {
    let at = src.here();
    src.num(t)?
        .as_count()
        .ok_or_else(|| MeshFileError::new(at, "a list length is negative or not an integer"))
}

fn skip_list<S: Source>(src: &mut S, count: Scalar, item: Scalar) -> Result<(), MeshFileError> {
    let n = read_count(src, count)?;
    if let Some(left) = src.remaining_bytes()
        && n.saturating_mul(item.size()) > left
    {
        return Err(MeshFileError::new(
            src.here(),
            format!("a list of {n} values runs past the end of the file"),
        ));
    }
    for _ in 0..n {
        src.num(item)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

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
