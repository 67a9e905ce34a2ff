//! The fuzz targets' bodies: each takes arbitrary bytes and feeds them to one reader exactly as
//! the loader would, and must return (with an error or not) without panicking, hanging or
//! allocating beyond what the bytes hold. `fuzz/` runs them under libFuzzer (nightly,
//! `cargo fuzz run TARGET`); `tests/corpus.rs` replays every saved input in the ordinary suite.
//! Both run under [`alloc_cap::CappedAllocator`], so that a brief allocation far beyond the
//! input's size is caught too.

pub mod alloc_cap;

use render::scene::Scene;
use scene::meshfile::{self, FilePos, MeshData};
use std::path::{Path, PathBuf};

/// The folder the `xml` target's scenes are loaded from: files to include (one of them
/// including itself), meshes of every format and textures.
pub fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/fixtures")
}

/// A Mitsuba XML scene as if read from `fixtures()/main.xml`; a scene that loads is also built
/// (BVH, emitters) — unless it asks for more than a small film, which building does not need.
pub fn xml(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let path = fixtures().join("main.xml");
    if let Ok(desc) = scene::load_str(text, &path, &scene::LoadOptions::default()) {
        let _ = Scene::build(desc);
    }
}

/// Validation as the loader does it, on whatever a reader returned.
fn validate(mesh: &MeshData) {
    let _ = meshfile::validate(mesh, |_| FilePos::File, |_| FilePos::File);
}

/// OBJ text (bytes that are not UTF-8 are read lossily, as the loader does).
pub fn obj(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    if let Ok(out) = scene::obj::parse(&text, true) {
        let m = out.mesh;
        validate(&MeshData {
            positions: m.positions,
            normals: m.normals,
            uvs: m.uvs,
            indices: m.indices,
        });
    }
}

/// PLY, ASCII or binary.
pub fn ply(data: &[u8]) {
    if let Ok(out) = scene::ply::parse(data) {
        validate(&out.mesh);
    }
}

/// Mitsuba `.serialized`: the first shapes of the file.
pub fn serialized(data: &[u8]) {
    let count = scene::serialized::mesh_count(data).unwrap_or(1).clamp(1, 4);
    for index in 0..count {
        if let Ok(out) = scene::serialized::parse(data, index) {
            validate(&out.mesh);
        }
    }
}

/// A texture file: the first byte picks the format (even: EXR, odd: PNG/JPEG/HDR by content)
/// and, by its second bit, the reader: the RGB images `compare` and environment maps read, or
/// the bitmap textures of scenes (grey, 16-bit and float kept, sRGB decoded or raw).
pub fn texture(data: &[u8]) {
    let Some((&pick, bytes)) = data.split_first() else {
        return;
    };
    let exr = pick % 2 == 0;
    if pick & 2 == 0 {
        let _ = if exr {
            render::image_io::decode_exr(bytes)
        } else {
            render::image_io::decode_png_jpeg_hdr(bytes)
        };
    } else {
        let raw = pick & 4 != 0;
        let _ = render::texture::BitmapImage::decode(bytes, exr, raw);
    }
}

/// Most pixels a header may claim for `texture_ldr` to decode the image. Under coverage
/// instrumentation a JPEG costs about 200 ns a pixel; mutants of the 8 × 11 784 progressive
/// JPEGs in the corpus took 20 ms each and held the target to 650 executions a second. The
/// decoders' branches (scan kinds, sampling factors, restart intervals, PNG filters and chunk
/// kinds) are reached by small images as well; the size guards stay fuzzed by `texture`.
pub const LDR_TARGET_MAX_PIXELS: u64 = 1 << 14;

/// [`texture`] for PNG, JPEG and HDR inputs (first byte odd) whose header does not claim more
/// than [`LDR_TARGET_MAX_PIXELS`]; inputs with an unreadable header are decoded too, so that
/// their errors stay covered.
pub fn texture_ldr(data: &[u8]) {
    let Some((&pick, bytes)) = data.split_first() else {
        return;
    };
    if pick % 2 == 0 {
        return;
    }
    let claimed = image::ImageReader::new(std::io::Cursor::new(bytes))
        .with_guessed_format()
        .ok()
        .and_then(|reader| reader.into_dimensions().ok());
    if claimed.is_none_or(|(w, h)| w as u64 * h as u64 <= LDR_TARGET_MAX_PIXELS) {
        texture(data);
    }
}

/// Live heap bytes the fuzz targets allow (inputs are at most a few kilobytes; the largest
/// image any of them may describe under the readers' size guards decodes to well under this).
pub const FUZZ_HEAP_LIMIT: usize = 512 << 20;
