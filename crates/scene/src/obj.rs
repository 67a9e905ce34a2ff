//! A Wavefront OBJ reader following Mitsuba 3's `obj` shape: `v`, `vt`, `vn` and `f` lines (other
//! statements ignored); face corners `v`, `v/vt`, `v//vn`, `v/vt/vn` with 1-based or negative
//! (relative) indices; polygons fan-triangulated from their first corner; one output vertex per
//! distinct (v, vt, vn) triple; texture coordinates flipped vertically (`1 − v`) by default, as
//! Mitsuba's `flip_tex_coords` does.
//!
//! Allocation grows only with what the file actually contains (no capacity taken from counts in
//! the input). Negative indices are an extension: Mitsuba itself rejects them.

use glam::{Vec2, Vec3};

use crate::numparse::{parse_f32, parse_i64};

/// A mesh as read from an OBJ file, in the file's (local) coordinates.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ObjMesh {
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// One per vertex when every face corner names a normal; empty otherwise.
    pub normals: Vec<Vec3>,
    /// One per vertex when any face corner names a texture coordinate (zero where one does not).
    pub uvs: Vec<Vec2>,
    /// Triangles as vertex indices.
    pub indices: Vec<[u32; 3]>,
}

/// A problem at a line and column of the OBJ file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ObjIssue {
    /// 1-based line.
    pub line: u32,
    /// 1-based column.
    pub col: u32,
    /// What is wrong.
    pub message: String,
}

/// The reader's result: the mesh and the warnings found on the way.
#[derive(Clone, Debug, Default)]
pub struct ObjOutput {
    /// The mesh.
    pub mesh: ObjMesh,
    /// Problems that did not stop reading.
    pub warnings: Vec<ObjIssue>,
}

/// A token of a line: 1-based character column and byte range in the line.
#[derive(Clone, Copy)]
struct Tok {
    col: u32,
    start: usize,
    end: usize,
}

/// Whether `b` is an ASCII character that `char::is_whitespace` accepts (U+0009–U+000D, space).
#[inline]
fn ascii_space(b: u8) -> bool {
    matches!(b, b'\t'..=b'\r' | b' ')
}

/// Splits `line` at whitespace into `out` (cleared first), with 1-based character columns: a
/// byte loop for ASCII lines, `char::is_whitespace` over the characters otherwise, so that every
/// line is tokenised as the characters it holds.
fn tokens(line: &str, out: &mut Vec<Tok>) {
    if line.is_ascii() {
        return tokens_ascii(line, out);
    }
    out.clear();
    let mut start: Option<(usize, u32)> = None;
    let mut col = 0u32;
    for (i, c) in line.char_indices() {
        col += 1;
        if c.is_whitespace() {
            if let Some((s, sc)) = start.take() {
                out.push(Tok {
                    col: sc,
                    start: s,
                    end: i,
                });
            }
        } else if start.is_none() {
            start = Some((i, col));
        }
    }
    if let Some((s, sc)) = start {
        out.push(Tok {
            col: sc,
            start: s,
            end: line.len(),
        });
    }
}

/// [`tokens`] for an ASCII line: columns are byte offsets plus one.
#[inline]
fn tokens_ascii(line: &str, out: &mut Vec<Tok>) {
    out.clear();
    let b = line.as_bytes();
    let mut i = 0;
    while i < b.len() {
        if ascii_space(b[i]) {
            i += 1;
            continue;
        }
        let start = i;
        while i < b.len() && !ascii_space(b[i]) {
            i += 1;
        }
        out.push(Tok {
            col: start as u32 + 1,
            start,
            end: i,
        });
    }
}

/// One output vertex's (texture coordinate, normal) indices and the next output vertex made
/// from the same position, for the deduplication of (v, vt, vn) triples without hashing.
#[derive(Clone, Copy)]
struct Variant {
    vt: u32,
    vn: u32,
    next: u32,
}

struct Reader {
    line: u32,
    v: Vec<Vec3>,
    vt: Vec<Vec2>,
    vn: Vec<Vec3>,
    /// For each position index, the last output vertex made from it (`NONE` if none).
    first_variant: Vec<u32>,
    /// One per output vertex.
    variants: Vec<Variant>,
    mesh: ObjMesh,
    vertex_uv: Vec<Option<Vec2>>,
    vertex_n: Vec<Option<Vec3>>,
    warnings: Vec<ObjIssue>,
    /// Face corners of the current face (reused).
    ids: Vec<u32>,
}

const NONE: u32 = u32::MAX;

impl Reader {
    fn issue(&self, col: u32, message: impl Into<String>) -> ObjIssue {
        ObjIssue {
            line: self.line,
            col,
            message: message.into(),
        }
    }

    fn floats<const N: usize>(
        &self,
        line: &str,
        toks: &[Tok],
        min: usize,
    ) -> Result<[f32; N], ObjIssue> {
        let mut out = [0.0f32; N];
        let mut n = 0;
        for (i, t) in toks.iter().enumerate().skip(1).take(N) {
            let text = &line[t.start..t.end];
            out[i - 1] = parse_f32(text)
                .map_err(|_| self.issue(t.col, format!("could not parse number '{text}'")))?;
            n += 1;
        }
        if n < min {
            let col = toks.first().map(|t| t.col).unwrap_or(1);
            let keyword = toks.first().map(|t| &line[t.start..t.end]).unwrap_or("");
            return Err(self.issue(col, format!("'{keyword}' needs {min} numbers")));
        }
        Ok(out)
    }

    /// Resolves a 1-based or negative index into a list of `count` items.
    #[inline]
    fn index(&self, text: &str, count: usize, what: &str, col: u32) -> Result<u32, ObjIssue> {
        let i: i64 = parse_i64(text)
            .map_err(|_| self.issue(col, format!("could not parse {what} index '{text}'")))?;
        let resolved = if i > 0 {
            i - 1
        } else if i < 0 {
            count as i64 + i
        } else {
            -1
        };
        if resolved < 0 || resolved >= count as i64 {
            return Err(self.issue(
                col,
                format!("{what} index {i} is out of range (the file has {count} so far)"),
            ));
        }
        Ok(resolved as u32)
    }

    fn corner(&mut self, col: u32, tok: &str) -> Result<u32, ObjIssue> {
        // The parts of `tok.split('/')`: the vertex, then the texture coordinate and the
        // normal when present; a fourth part makes the corner malformed.
        let b = tok.as_bytes();
        let slash = |from: usize| b[from..].iter().position(|&c| c == b'/').map(|k| from + k);
        let s1 = slash(0);
        let s2 = s1.and_then(|k| slash(k + 1));
        let s3 = s2.and_then(|k| slash(k + 1));
        let end1 = s1.unwrap_or(b.len());
        let v = self.index(&tok[..end1], self.v.len(), "vertex", col)?;
        let vt = match s1 {
            None => NONE,
            Some(k) => match &tok[k + 1..s2.unwrap_or(b.len())] {
                "" => NONE,
                s => self.index(s, self.vt.len(), "texture coordinate", col)?,
            },
        };
        let vn = match s2 {
            None => NONE,
            Some(k) => match &tok[k + 1..s3.unwrap_or(b.len())] {
                "" => NONE,
                s => self.index(s, self.vn.len(), "normal", col)?,
            },
        };
        if s3.is_some() {
            return Err(self.issue(col, format!("malformed face corner '{tok}'")));
        }
        let mut k = self.first_variant[v as usize];
        while k != NONE {
            let var = self.variants[k as usize];
            if var.vt == vt && var.vn == vn {
                return Ok(k);
            }
            k = var.next;
        }
        let id = u32::try_from(self.mesh.positions.len())
            .ok()
            .filter(|&id| id != NONE)
            .ok_or_else(|| self.issue(col, "too many vertices"))?;
        self.variants.push(Variant {
            vt,
            vn,
            next: self.first_variant[v as usize],
        });
        self.first_variant[v as usize] = id;
        self.mesh.positions.push(self.v[v as usize]);
        self.vertex_uv.push(self.vt.get(vt as usize).copied());
        self.vertex_n.push(self.vn.get(vn as usize).copied());
        Ok(id)
    }

    fn face(&mut self, line: &str, toks: &[Tok]) -> Result<(), ObjIssue> {
        let corners = toks.get(1..).unwrap_or(&[]);
        if corners.len() < 3 {
            let col = toks.first().map(|t| t.col).unwrap_or(1);
            let w = self.issue(col, "face with fewer than 3 corners skipped");
            self.warnings.push(w);
            return Ok(());
        }
        let mut ids = std::mem::take(&mut self.ids);
        ids.clear();
        for t in corners {
            match self.corner(t.col, &line[t.start..t.end]) {
                Ok(id) => ids.push(id),
                Err(e) => return Err(e),
            }
        }
        for k in 1..ids.len() - 1 {
            self.mesh.indices.push([ids[0], ids[k], ids[k + 1]]);
        }
        self.ids = ids;
        Ok(())
    }

    /// Reads one line (already split into `toks`).
    #[inline]
    fn statement(
        &mut self,
        line: &str,
        toks: &[Tok],
        flip_tex_coords: bool,
    ) -> Result<(), ObjIssue> {
        let Some(&first) = toks.first() else {
            return Ok(());
        };
        let col = first.col;
        match &line[first.start..first.end] {
            "v" => {
                let p = Vec3::from_array(self.floats::<3>(line, toks, 3)?);
                if !p.is_finite() {
                    return Err(self.issue(col, "vertex position is not finite"));
                }
                self.v.push(p);
                self.first_variant.push(NONE);
            }
            "vt" => {
                let [u, v] = self.floats::<2>(line, toks, 1)?;
                self.vt
                    .push(Vec2::new(u, if flip_tex_coords { 1.0 - v } else { v }));
            }
            "vn" => {
                let n = Vec3::from_array(self.floats::<3>(line, toks, 3)?);
                let n = n
                    .try_normalize()
                    .ok_or_else(|| self.issue(col, "invalid vertex normal"))?;
                self.vn.push(n);
            }
            "f" => self.face(line, toks)?,
            _ => {}
        }
        Ok(())
    }
}

/// Reads OBJ text. `flip_tex_coords` maps each `vt`'s v to 1 − v (Mitsuba's default).
pub fn parse(text: &str, flip_tex_coords: bool) -> Result<ObjOutput, ObjIssue> {
    parse_bytes(text.as_bytes(), flip_tex_coords)
}

/// Reads OBJ bytes as [`parse`] reads `String::from_utf8_lossy(bytes)`: lines are split at
/// `\n` bytes (which never occur inside a UTF-8 sequence, so each line decodes as it would in
/// the whole text) and a line that is not valid UTF-8 is decoded with replacement characters,
/// so columns count characters as they do there; valid lines are read in place.
pub fn parse_bytes(bytes: &[u8], flip_tex_coords: bool) -> Result<ObjOutput, ObjIssue> {
    let mut r = Reader {
        line: 0,
        v: Vec::new(),
        vt: Vec::new(),
        vn: Vec::new(),
        first_variant: Vec::new(),
        variants: Vec::new(),
        mesh: ObjMesh::default(),
        vertex_uv: Vec::new(),
        vertex_n: Vec::new(),
        warnings: Vec::new(),
        ids: Vec::new(),
    };
    let mut toks = Vec::new();
    if let Some(text) = std::str::from_utf8(bytes).ok().filter(|t| t.is_ascii()) {
        // The common case, validated once: every line is ASCII.
        // The segments of `text.split('\n')` (the last one, after the last newline, included),
        // tokenised in the same pass that finds their end.
        let b = text.as_bytes();
        let mut start = 0;
        loop {
            toks.clear();
            let mut i = start;
            loop {
                while i < b.len() && b[i] != b'\n' && ascii_space(b[i]) {
                    i += 1;
                }
                if i == b.len() || b[i] == b'\n' {
                    break;
                }
                let tok = i;
                // `\n` is white space, so a token ends at the line's end too.
                while i < b.len() && !ascii_space(b[i]) {
                    i += 1;
                }
                toks.push(Tok {
                    col: (tok - start) as u32 + 1,
                    start: tok - start,
                    end: i - start,
                });
            }
            let line = &text[start..i];
            r.line += 1;
            r.statement(line, &toks, flip_tex_coords)?;
            if i == b.len() {
                break;
            }
            start = i + 1;
        }
    } else {
        for raw in bytes.split(|&b| b == b'\n') {
            r.line += 1;
            match std::str::from_utf8(raw) {
                Ok(line) => {
                    tokens(line, &mut toks);
                    r.statement(line, &toks, flip_tex_coords)?;
                }
                Err(_) => {
                    let line = String::from_utf8_lossy(raw);
                    tokens(&line, &mut toks);
                    r.statement(&line, &toks, flip_tex_coords)?;
                }
            }
        }
    }
    let Reader {
        mut mesh,
        vertex_uv,
        vertex_n,
        mut warnings,
        line,
        ..
    } = r;
    if vertex_uv.iter().any(Option::is_some) {
        mesh.uvs = vertex_uv.iter().map(|u| u.unwrap_or(Vec2::ZERO)).collect();
    }
    let with_normals = vertex_n.iter().filter(|n| n.is_some()).count();
    if with_normals == vertex_n.len() {
        mesh.normals = vertex_n.into_iter().flatten().collect();
    } else if with_normals > 0 {
        warnings.push(ObjIssue {
            line,
            col: 1,
            message: format!(
                "{} of {} vertices have no normal; all vertex normals are recomputed",
                vertex_n.len() - with_normals,
                vertex_n.len()
            ),
        });
    }
    Ok(ObjOutput { mesh, warnings })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quad_is_fan_triangulated_and_shared_corners_deduplicated() {
        let out = parse("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n", true).unwrap();
        assert_eq!(out.mesh.indices, vec![[0, 1, 2], [0, 2, 3]]);
        assert_eq!(out.mesh.positions.len(), 4);
        assert!(out.mesh.normals.is_empty() && out.mesh.uvs.is_empty());
    }

    #[test]
    fn negative_indices_and_corner_forms() {
        let src = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0.25\nvn 0 0 2\n\
                   f -3/1/1 -2//-1 -1/-1/1\n";
        let out = parse(src, true).unwrap();
        let m = &out.mesh;
        assert_eq!(m.indices, vec![[0, 1, 2]]);
        assert_eq!(m.positions[2], Vec3::new(0.0, 1.0, 0.0));
        assert_eq!(m.normals, vec![Vec3::Z; 3], "normalised");
        // vt flipped: 1 − 0.25; the corner without vt gets zero.
        assert_eq!(
            m.uvs,
            vec![Vec2::new(0.0, 0.75), Vec2::ZERO, Vec2::new(0.0, 0.75)]
        );
    }

    #[test]
    fn distinct_triples_make_distinct_vertices() {
        let src =
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nvn 0 0 -1\nf 1//1 2//1 3//1\nf 1//2 3//2 2//2\n";
        let out = parse(src, true).unwrap();
        assert_eq!(out.mesh.positions.len(), 6);
        let src = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 3 2 1\n";
        assert_eq!(parse(src, true).unwrap().mesh.positions.len(), 3);
    }

    #[test]
    fn out_of_range_index_names_line_and_column() {
        let err = parse("v 0 0 0\nv 1 0 0\n\nf 1 2 7\n", true).unwrap_err();
        assert_eq!((err.line, err.col), (4, 7), "{err:?}");
        assert!(err.message.contains("vertex index 7"), "{err:?}");
        let err = parse("v 0 0 0\nf 1 -2 1\n", true).unwrap_err();
        assert_eq!(err.line, 2);
        let err = parse("v 0 0 0\nf 0 1 1\n", true).unwrap_err();
        assert!(err.message.contains("index 0"), "{err:?}");
        let err = parse("v 0 0 0\nvt 0 0\nf 1/2 1/1 1/1\n", true).unwrap_err();
        assert!(err.message.contains("texture coordinate"), "{err:?}");
    }

    #[test]
    fn bad_numbers_and_partial_normals() {
        let err = parse("v 0 zero 0\n", true).unwrap_err();
        assert_eq!((err.line, err.col), (1, 5));
        let out = parse("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2 3\n", true).unwrap();
        assert!(out.mesh.normals.is_empty());
        assert_eq!(out.warnings.len(), 1);
    }
}

/// The rewritten reader against the one it replaced ([`crate::obj_reference`]), which read
/// `String::from_utf8_lossy` text with `str::parse` and a hashed vertex map: on generated files
/// mixing every statement, corner form, error and kind of whitespace (Unicode ones and invalid
/// UTF-8 included), meshes, warnings and errors must be the same to the bit.
#[cfg(test)]
mod same_as_before {
    use super::*;
    use crate::obj_reference as old;

    struct Mix(u64);
    impl Mix {
        fn next(&mut self) -> u64 {
            self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            z ^ (z >> 31)
        }
        fn below(&mut self, n: u64) -> u64 {
            self.next() % n
        }
        fn pick<'a>(&mut self, xs: &[&'a str]) -> &'a str {
            xs[self.below(xs.len() as u64) as usize]
        }
    }

    fn number(r: &mut Mix, clean: bool) -> String {
        match if clean { 2 } else { r.below(12) } {
            0 => r
                .pick(&["nan", "inf", "-inf", "1e40", "x", "", "1.5.2", "-0"])
                .to_string(),
            1 => format!("{}", f32::from_bits(r.next() as u32)),
            _ => {
                let v = (r.below(2_000_000) as f64 - 1_000_000.0) / 10f64.powi(r.below(7) as i32);
                match r.below(3) {
                    0 => format!("{v:e}"),
                    1 => format!("{v:.6}"),
                    _ => format!("{v}"),
                }
            }
        }
    }

    fn index(r: &mut Mix, count: usize, clean: bool) -> String {
        match if clean { 2 + r.below(8) } else { r.below(20) } {
            0 => r
                .pick(&["0", "x", "", "99999999999999999999", "+1", "-0"])
                .to_string(),
            1 => format!("-{}", 1 + r.below(count as u64 + 2)),
            2 => format!("-{}", 1 + r.below(count.max(1) as u64)),
            _ if clean => format!("{}", 1 + r.below(count.max(1) as u64)),
            _ => format!("{}", 1 + r.below(count as u64 + 1)),
        }
    }

    fn space(r: &mut Mix) -> &'static str {
        match r.below(40) {
            0 => "\t",
            1 => "\u{a0}",
            2 => "\u{3000}",
            3 => "\r",
            4 => "\x0b",
            5 => "  ",
            _ => " ",
        }
    }

    /// A generated file; `clean` leaves out what makes an error (bad numbers and indices,
    /// Unicode digits, invalid UTF-8), so that such files also test whole meshes.
    fn file(r: &mut Mix, clean: bool) -> Vec<u8> {
        let mut out = Vec::new();
        let (mut nv, mut nt, mut nn) = (0usize, 0usize, 0usize);
        let lines = 1 + r.below(60);
        if clean {
            for _ in 0..3 {
                out.extend_from_slice(
                    format!(
                        "v {} 0 {}\nvt 0.5 {}\nvn 0 1 {}\n",
                        number(r, true),
                        number(r, true),
                        number(r, true),
                        number(r, true)
                    )
                    .as_bytes(),
                );
            }
            (nv, nt, nn) = (3, 3, 3);
        }
        for _ in 0..lines {
            let mut line = String::new();
            if r.below(10) == 0 {
                line.push_str(space(r));
            }
            match r.below(14) {
                0..=3 => {
                    line.push('v');
                    for _ in 0..(if clean { 3 } else { 2 } + r.below(2)) {
                        line.push_str(space(r));
                        line.push_str(&number(r, clean));
                    }
                    nv += 1;
                }
                4 | 5 => {
                    line.push_str("vt");
                    for _ in 0..(1 + r.below(3)) {
                        line.push_str(space(r));
                        line.push_str(&number(r, clean));
                    }
                    nt += 1;
                }
                6 => {
                    line.push_str("vn");
                    for _ in 0..(if clean { 3 } else { 2 } + r.below(2)) {
                        line.push_str(space(r));
                        line.push_str(&number(r, clean));
                    }
                    nn += 1;
                }
                7..=11 => {
                    line.push('f');
                    let form = r.below(5);
                    for _ in 0..(2 + r.below(4)) {
                        line.push_str(space(r));
                        let v = index(r, nv, clean);
                        let t = index(r, nt, clean);
                        let n = index(r, nn, clean);
                        let c = match if !clean && r.below(30) == 0 {
                            r.below(5)
                        } else {
                            form.min(3)
                        } {
                            0 => v,
                            1 => format!("{v}/{t}"),
                            2 => format!("{v}//{n}"),
                            3 => format!("{v}/{t}/{n}"),
                            _ => format!("{v}/{t}/{n}/1"),
                        };
                        line.push_str(&c);
                    }
                }
                12 => line.push_str(r.pick(&["# comment", "o name", "usemtl x", "g", "s 1", ""])),
                _ if clean => line.push_str("vé 1 2 3"),
                _ => line.push_str(r.pick(&["vé 1 2 3", "f\u{a0}1 2 3", "v 1 2 ٣"])),
            }
            if r.below(8) == 0 {
                line.push_str(space(r));
            }
            out.extend_from_slice(line.as_bytes());
            if !clean && r.below(60) == 0 {
                // Invalid UTF-8: a lone continuation byte, a truncated sequence, an overlong.
                let bad: &[&[u8]] = &[b"\x80", b"\xe2\x82", b"\xc0\xaf", b"\xff"];
                out.extend_from_slice(bad[r.below(4) as usize]);
            }
            out.extend_from_slice(if r.below(15) == 0 { b"\r\n" } else { b"\n" });
        }
        if r.below(4) == 0 {
            out.pop();
        }
        out
    }

    fn same(bytes: &[u8], flip: bool) -> bool {
        let text = String::from_utf8_lossy(bytes);
        let a = old::parse(&text, flip);
        let b = parse_bytes(bytes, flip);
        let show = |r: &Result<ObjOutput, ObjIssue>| match r {
            Ok(o) => format!("{:?} {:?}", o.mesh, o.warnings),
            Err(e) => format!("error {e:?}"),
        };
        let (sa, sb) = (show(&a), show(&b));
        assert_eq!(sa, sb, "file {:?}", text);
        a.is_ok()
    }

    /// 20 000 generated files (seed 1), half of them clean and a quarter clean and ASCII only:
    /// every result equal; the clean ones mostly read without error, so both the meshes and
    /// the error paths are compared, on both of the reader's paths.
    #[test]
    fn generated_files_read_the_same() {
        let mut r = Mix(1);
        let (mut ok, mut failed) = (0, 0);
        for k in 0..20_000 {
            let mut bytes = file(&mut r, k % 2 == 0);
            if k % 4 == 0 {
                // ASCII only: the reader's fast path.
                let text = String::from_utf8(bytes).unwrap();
                bytes = text
                    .replace(['\u{a0}', '\u{3000}'], " ")
                    .replace('é', "e")
                    .into_bytes();
                assert!(bytes.is_ascii());
            }
            if same(&bytes, k % 3 != 0) {
                ok += 1;
            } else {
                failed += 1;
            }
        }
        assert!(
            ok > 5_000 && failed > 5_000,
            "{ok} files read, {failed} failed"
        );
    }

    /// A larger valid mesh (a 60 × 60 grid with shared corners, uvs and normals, some faces as
    /// quads, others with negative indices).
    #[test]
    fn a_grid_reads_the_same() {
        let n = 60;
        let mut s = String::new();
        for j in 0..=n {
            for i in 0..=n {
                s += &format!(
                    "v {:.6} {:.6} {:.6}\n",
                    i as f32 * 0.1,
                    j as f32 * 0.1,
                    (i * j) as f32 * 1e-3
                );
                s += &format!("vt {:.6} {:.6}\n", i as f32 / n as f32, j as f32 / n as f32);
                s += &format!("vn 0 {:.4} 1\n", i as f32 * 0.01);
            }
        }
        for j in 0..n {
            for i in 0..n {
                let a = j * (n + 1) + i + 1;
                let (b, c, d) = (a + 1, a + n + 2, a + n + 1);
                if (i + j) % 3 == 0 {
                    s += &format!("f {a}/{a}/{a} {b}/{b}/{b} {c}/{c}/{c} {d}/{d}/{d}\n");
                } else {
                    s += &format!(
                        "f {a}/{a}/{a} {b}/{b}/{b} {c}/{c}/{c}\nf {a}/{a}/{a} {c}/{c}/{c} {d}/{d}/{d}\n"
                    );
                }
            }
        }
        assert!(same(s.as_bytes(), true));
        let out = parse(&s, true).unwrap();
        assert_eq!(out.mesh.positions.len(), (n + 1) * (n + 1));
        assert_eq!(out.mesh.indices.len(), 2 * n * n);
    }
}
