//! Decoding the PLY body: the [`Source`] of values, read either from packed binary data
//! (either byte order) or from whitespace-separated ASCII tokens, each with its position.

use crate::meshfile::{FilePos, MeshFileError};

use super::header::Scalar;

/// A value read from the file.
#[derive(Clone, Copy, Debug)]
pub(super) enum Num {
    Int(i128),
    Float(f64),
}

impl Num {
    pub(super) fn as_f32(self) -> f32 {
        match self {
            Num::Int(i) => i as f32,
            Num::Float(f) => f as f32,
        }
    }

    /// The value as a non-negative integer (integral floats are accepted).
    pub(super) fn as_count(self) -> Option<u64> {
        match self {
            Num::Int(i) => u64::try_from(i).ok(),
            Num::Float(f) if f >= 0.0 && f.fract() == 0.0 && f < 1.8e19 => Some(f as u64),
            Num::Float(_) => None,
        }
    }
}
/// Where values come from: binary bytes or ASCII tokens.
pub(super) trait Source {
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

pub(super) struct Binary<'a> {
    pub(super) data: &'a [u8],
    pub(super) pos: usize,
    pub(super) big_endian: bool,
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

pub(super) struct Ascii<'a> {
    pub(super) data: &'a [u8],
    pub(super) pos: usize,
    pub(super) line: u32,
    pub(super) line_start: usize,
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
