//! Building the mesh from the PLY body: positions, normals and texture coordinates from the
//! `vertex` element, triangles (fan-triangulating polygons) from the `face` element, and
//! skipping every other element and property.

use glam::{Vec2, Vec3};

use crate::meshfile::{MeshData, MeshFile, MeshFileError, bounded_capacity};

use super::header::{Header, PropKind, Scalar, header_error};
use super::source::{Num, Source};

const X: usize = 0;
const NX: usize = 3;
const U: usize = 6;

pub(super) fn read_body<S: Source>(
    src: &mut S,
    header: &Header,
) -> Result<MeshFile, MeshFileError> {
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
