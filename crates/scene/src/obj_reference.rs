//! The OBJ reader as it was before [`crate::obj`] was rewritten for speed (one allocation per
//! line, `str::parse`, a hashed (v, vt, vn) map over `String::from_utf8_lossy` text), kept only
//! for the tests: [`crate::obj`] must give exactly its meshes, warnings and errors.

use std::collections::HashMap;

use glam::{Vec2, Vec3};

pub use crate::obj::{ObjIssue, ObjMesh, ObjOutput};

/// Tokens of a line with their 1-based character columns.
fn tokens(line: &str) -> Vec<(u32, &str)> {
    let mut out = Vec::new();
    let mut start: Option<(usize, u32)> = None;
    let mut col = 0u32;
    for (i, c) in line.char_indices() {
        col += 1;
        if c.is_whitespace() {
            if let Some((s, sc)) = start.take() {
                out.push((sc, &line[s..i]));
            }
        } else if start.is_none() {
            start = Some((i, col));
        }
    }
    if let Some((s, sc)) = start {
        out.push((sc, &line[s..]));
    }
    out
}

struct Reader {
    line: u32,
    v: Vec<Vec3>,
    vt: Vec<Vec2>,
    vn: Vec<Vec3>,
    map: HashMap<(u32, u32, u32), u32>,
    mesh: ObjMesh,
    vertex_uv: Vec<Option<Vec2>>,
    vertex_n: Vec<Option<Vec3>>,
    warnings: Vec<ObjIssue>,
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
        toks: &[(u32, &str)],
        min: usize,
    ) -> Result<[f32; N], ObjIssue> {
        let mut out = [0.0f32; N];
        let mut n = 0;
        for (i, (col, t)) in toks.iter().enumerate().skip(1).take(N) {
            out[i - 1] = t
                .parse::<f32>()
                .map_err(|_| self.issue(*col, format!("could not parse number '{t}'")))?;
            n += 1;
        }
        if n < min {
            let col = toks.first().map(|t| t.0).unwrap_or(1);
            return Err(self.issue(col, format!("'{}' needs {min} numbers", toks[0].1)));
        }
        Ok(out)
    }

    /// Resolves a 1-based or negative index into a list of `count` items.
    fn index(&self, text: &str, count: usize, what: &str, col: u32) -> Result<u32, ObjIssue> {
        let i: i64 = text
            .parse()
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
        let mut parts = tok.split('/');
        let v = self.index(parts.next().unwrap_or(""), self.v.len(), "vertex", col)?;
        let vt = match parts.next() {
            None | Some("") => NONE,
            Some(s) => self.index(s, self.vt.len(), "texture coordinate", col)?,
        };
        let vn = match parts.next() {
            None | Some("") => NONE,
            Some(s) => self.index(s, self.vn.len(), "normal", col)?,
        };
        if parts.next().is_some() {
            return Err(self.issue(col, format!("malformed face corner '{tok}'")));
        }
        if let Some(&id) = self.map.get(&(v, vt, vn)) {
            return Ok(id);
        }
        let id = u32::try_from(self.mesh.positions.len())
            .ok()
            .filter(|&id| id != NONE)
            .ok_or_else(|| self.issue(col, "too many vertices"))?;
        self.map.insert((v, vt, vn), id);
        self.mesh.positions.push(self.v[v as usize]);
        self.vertex_uv.push(self.vt.get(vt as usize).copied());
        self.vertex_n.push(self.vn.get(vn as usize).copied());
        Ok(id)
    }

    fn face(&mut self, toks: &[(u32, &str)]) -> Result<(), ObjIssue> {
        let corners = toks.get(1..).unwrap_or(&[]);
        if corners.len() < 3 {
            let col = toks.first().map(|t| t.0).unwrap_or(1);
            let w = self.issue(col, "face with fewer than 3 corners skipped");
            self.warnings.push(w);
            return Ok(());
        }
        let mut ids = Vec::with_capacity(corners.len().min(64));
        for (col, tok) in corners {
            ids.push(self.corner(*col, tok)?);
        }
        for k in 1..ids.len() - 1 {
            self.mesh.indices.push([ids[0], ids[k], ids[k + 1]]);
        }
        Ok(())
    }
}

/// Reads OBJ text. `flip_tex_coords` maps each `vt`'s v to 1 − v (Mitsuba's default).
pub fn parse(text: &str, flip_tex_coords: bool) -> Result<ObjOutput, ObjIssue> {
    let mut r = Reader {
        line: 0,
        v: Vec::new(),
        vt: Vec::new(),
        vn: Vec::new(),
        map: HashMap::new(),
        mesh: ObjMesh::default(),
        vertex_uv: Vec::new(),
        vertex_n: Vec::new(),
        warnings: Vec::new(),
    };
    for line in text.split('\n') {
        r.line += 1;
        let toks = tokens(line);
        let Some(&(col, keyword)) = toks.first() else {
            continue;
        };
        match keyword {
            "v" => {
                let p = r.floats::<3>(&toks, 3)?;
                let p = Vec3::from_array(p);
                if !p.is_finite() {
                    return Err(r.issue(col, "vertex position is not finite"));
                }
                r.v.push(p);
            }
            "vt" => {
                let [u, v] = r.floats::<2>(&toks, 1)?;
                r.vt.push(Vec2::new(u, if flip_tex_coords { 1.0 - v } else { v }));
            }
            "vn" => {
                let n = Vec3::from_array(r.floats::<3>(&toks, 3)?);
                let n = n
                    .try_normalize()
                    .ok_or_else(|| r.issue(col, "invalid vertex normal"))?;
                r.vn.push(n);
            }
            "f" => r.face(&toks)?,
            _ => {}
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
