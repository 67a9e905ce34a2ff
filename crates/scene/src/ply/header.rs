//! The PLY header: the scalar types, the `element` and `property` declarations and the
//! `format` line, parsed from the text before `end_header`.

use crate::meshfile::{FilePos, MeshFileError};

/// A scalar type of the PLY format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Scalar {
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

    pub(super) fn size(self) -> u64 {
        match self {
            Scalar::I8 | Scalar::U8 => 1,
            Scalar::I16 | Scalar::U16 | Scalar::F16 => 2,
            Scalar::I32 | Scalar::U32 | Scalar::F32 => 4,
            Scalar::I64 | Scalar::U64 | Scalar::F64 => 8,
        }
    }

    pub(super) fn name(self) -> &'static str {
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

#[derive(Clone, Debug)]
pub(super) enum PropKind {
    Scalar(Scalar),
    List { count: Scalar, item: Scalar },
}

#[derive(Clone, Debug)]
pub(super) struct Property {
    pub(super) name: String,
    pub(super) kind: PropKind,
}

#[derive(Clone, Debug)]
pub(super) struct Element {
    pub(super) name: String,
    pub(super) count: u64,
    pub(super) props: Vec<Property>,
    pub(super) line: u32,
}

impl Element {
    /// The smallest number of bytes one element takes in a binary file.
    pub(super) fn min_size(&self) -> u64 {
        self.props
            .iter()
            .map(|p| match p.kind {
                PropKind::Scalar(s) => s.size(),
                PropKind::List { count, .. } => count.size(),
            })
            .sum()
    }

    pub(super) fn scalar_index(&self, name: &str) -> Option<usize> {
        self.props
            .iter()
            .position(|p| p.name == name && matches!(p.kind, PropKind::Scalar(_)))
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Format {
    Ascii,
    BinaryLe,
    BinaryBe,
}

pub(super) struct Header {
    pub(super) format: Format,
    pub(super) elements: Vec<Element>,
    /// Byte offset where the data starts.
    pub(super) data_start: usize,
}

pub(super) fn header_error(line: u32, message: impl Into<String>) -> MeshFileError {
    MeshFileError::new(FilePos::Text { line, col: 1 }, message)
}

pub(super) fn parse_header(bytes: &[u8]) -> Result<Header, MeshFileError> {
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
