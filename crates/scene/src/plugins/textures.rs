//! Texture plugins: `bitmap` and `checkerboard` with Mitsuba 3's parameter names and defaults
//! (`filename`, `filter_type` nearest | bilinear, `wrap_mode` repeat | mirror | clamp, `raw`,
//! `to_uv`; `color0`, `color1`). Mitsuba 0.5's `trilinear` and `ewa` filters (mipmapping) become
//! `bilinear` with a warning, as the Mitsuba 3 references were rendered; a `gamma` override is
//! ignored with a warning (8-bit images are decoded as sRGB unless `raw`).
//!
//! Images are decoded once per file: the decoded pixels are shared (`Arc`) between every texture
//! that names the same file with the same `raw` setting, through a process-wide cache of weak
//! references (keyed by canonical path, modification time and `raw`), so nothing outlives the
//! scenes that use it.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, Weak};

use glam::{DMat4, DVec3};
use render::texture::{
    BitmapImage, BitmapTexture, Checkerboard, FilterType, Texture, UvTransform, WrapMode,
};

use super::Builder;
use crate::error::{LoadError, Location, Result};
use crate::graph::{Kind, Object};

type CacheKey = (PathBuf, Option<std::time::SystemTime>, bool);

fn cache() -> &'static Mutex<HashMap<CacheKey, Weak<BitmapImage>>> {
    static CACHE: std::sync::OnceLock<Mutex<HashMap<CacheKey, Weak<BitmapImage>>>> =
        std::sync::OnceLock::new();
    CACHE.get_or_init(|| Mutex::new(HashMap::new()))
}

/// Loads (or reuses) the decoded image at `path`.
pub fn shared_image(path: &Path, raw: bool) -> std::result::Result<Arc<BitmapImage>, String> {
    let canonical = std::fs::canonicalize(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mtime = std::fs::metadata(&canonical)
        .and_then(|m| m.modified())
        .ok();
    let key = (canonical, mtime, raw);
    if let Ok(map) = cache().lock()
        && let Some(img) = map.get(&key).and_then(Weak::upgrade)
    {
        return Ok(img);
    }
    let img = Arc::new(BitmapImage::load(path, raw)?);
    if let Ok(mut map) = cache().lock() {
        map.retain(|_, w| w.strong_count() > 0);
        map.insert(key, Arc::downgrade(&img));
    }
    Ok(img)
}

/// The 2-D affine part of a `to_uv` transform: the upper-left 2×2 block and the translation
/// column of the 4×4 matrix (Mitsuba's `Transform4f::extract`).
pub fn uv_transform(m: &DMat4) -> UvTransform {
    let c = |col: usize, row: usize| m.col(col)[row] as f32;
    UvTransform {
        m: [[c(0, 0), c(1, 0), c(3, 0)], [c(0, 1), c(1, 1), c(3, 1)]],
    }
}

fn string_choice<'a>(o: &'a Object, name: &str) -> Result<Option<(&'a str, Location)>> {
    let p = &o.props;
    let loc = p.get(name).map(|q| q.loc.clone());
    Ok(p.string(name)?
        .map(|s| (s, loc.unwrap_or_else(|| o.loc.clone()))))
}

/// Builds texture object `i`.
pub fn build(b: &mut Builder, i: usize) -> Result<Texture> {
    let o = b.object(i)?;
    if o.kind != Kind::Texture {
        return Err(LoadError::new(
            &o.loc,
            format!("{} is not a texture", o.describe()),
        ));
    }
    if let Some((c, _, co)) = b.children(i)?.first() {
        return Err(b.reject_child(o, c, co));
    }
    let p = &o.props;
    let to_uv = p
        .transform("to_uv")?
        .map(|m| uv_transform(&m))
        .unwrap_or_default();
    let t = match o.plugin.as_str() {
        "bitmap" => {
            let Some(name) = p.string("filename")? else {
                return Err(LoadError::new(
                    &o.loc,
                    "a bitmap texture needs a 'filename'",
                ));
            };
            let name_loc = p
                .get("filename")
                .map(|q| q.loc.clone())
                .unwrap_or_else(|| o.loc.clone());
            let filter = match string_choice(o, "filter_type")? {
                None => FilterType::Bilinear,
                Some(("bilinear", _)) => FilterType::Bilinear,
                Some(("nearest", _)) => FilterType::Nearest,
                Some((f @ ("trilinear" | "ewa" | "EWA"), loc)) => {
                    b.warn(&loc, format!("filter_type '{f}' (mipmapping) is not supported; using 'bilinear' as Mitsuba 3 does"));
                    FilterType::Bilinear
                }
                Some((f, loc)) => {
                    return Err(LoadError::new(
                        &loc,
                        format!("unknown filter_type '{f}' (expected nearest or bilinear)"),
                    ));
                }
            };
            let wrap = match string_choice(o, "wrap_mode")? {
                None | Some(("repeat", _)) => WrapMode::Repeat,
                Some(("mirror", _)) => WrapMode::Mirror,
                Some(("clamp", _)) => WrapMode::Clamp,
                Some((w, loc)) => {
                    return Err(LoadError::new(
                        &loc,
                        format!("unknown wrap_mode '{w}' (expected repeat, mirror or clamp)"),
                    ));
                }
            };
            let raw = p.boolean("raw", false)?;
            if p.has("gamma") {
                let loc = p
                    .get("gamma")
                    .map(|q| q.loc.clone())
                    .unwrap_or_else(|| o.loc.clone());
                b.warn(&loc, "the 'gamma' override of old bitmap textures is ignored (decoded as sRGB unless 'raw', as in Mitsuba 3)");
            }
            if p.has("max_anisotropy") || p.has("maxAnisotropy") {
                for n in ["max_anisotropy", "maxAnisotropy"] {
                    let _ = p.get(n);
                }
            }
            let path = b.resolve_file(name, &name_loc)?;
            let image = shared_image(&path, raw).map_err(|e| {
                LoadError::new(&name_loc, format!("cannot read texture image: {e}"))
            })?;
            Texture::Bitmap(BitmapTexture {
                image,
                filter,
                wrap,
                to_uv,
            })
        }
        "checkerboard" => Texture::Checkerboard(Checkerboard {
            color0: p.rgb("color0", DVec3::splat(0.4))?.as_vec3(),
            color1: p.rgb("color1", DVec3::splat(0.2))?.as_vec3(),
            to_uv,
        }),
        other => {
            return Err(LoadError::new(
                &o.loc,
                format!("unsupported texture plugin '{other}'"),
            ));
        }
    };
    b.finish(i);
    Ok(t)
}
