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
    if exr && exr_too_large_to_fuzz(bytes) {
        return;
    }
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

/// Most bytes an EXR layer may decode to, counted as its channels' bytes a pixel plus the 12 of
/// the RGB pixel it becomes, for [`texture`] to decode a file the reader's size guards accept.
/// Those guards let a file of n bytes describe as many pixels as its compression can expand it
/// into, and DWA's run-length coding followed by deflate can expand a byte of float data 66 048
/// times; `exr` decodes such a layer with about 32 bytes of heap a pixel, so a 2 339-byte DWAA
/// file found in round 12 held 373 MB and a 4 KB one could pass [`FUZZ_HEAP_LIMIT`], which
/// libFuzzer would report as a crash although the file is within the guards. The branches of
/// the decoders are reached by small layers as well; files the guards refuse are still decoded
/// (and refused), so the guards stay fuzzed.
pub const EXR_TARGET_MAX_LAYER_BYTES: u64 = 64 << 20;

/// Whether the EXR `bytes` are within the reader's size guards
/// ([`render::image_io::exr_layer_pixel_limit`]) but have a layer that decodes to more than
/// [`EXR_TARGET_MAX_LAYER_BYTES`]. Unreadable headers are not: their errors stay covered.
pub fn exr_too_large_to_fuzz(bytes: &[u8]) -> bool {
    let Ok((meta, _)) = render::image_io::exr_layout::read_headers(bytes) else {
        return false;
    };
    let pixels = |h: &exr::meta::header::Header| h.layer_size.area() as u64;
    let within_guards = meta.headers.iter().all(|h| {
        render::image_io::exr_layer_pixel_limit(h, bytes.len()).is_ok_and(|max| pixels(h) <= max)
    });
    within_guards
        && meta.headers.iter().any(|h| {
            pixels(h).saturating_mul(h.channels.bytes_per_pixel as u64 + 12)
                > EXR_TARGET_MAX_LAYER_BYTES
        })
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
/// image any of them decodes, under the readers' size guards and [`EXR_TARGET_MAX_LAYER_BYTES`],
/// takes well under this).
pub const FUZZ_HEAP_LIMIT: usize = 512 << 20;

#[cfg(test)]
mod tests {
    use super::exr_too_large_to_fuzz;

    fn corpus_input(name: &str) -> Vec<u8> {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../fuzz/corpus/texture")
            .join(name);
        let data = std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        // The first byte picks the reader; the file follows.
        data[1..].to_vec()
    }

    /// 5 832 816 × 2 float RGB pixels (280 MB decoded by the count of
    /// `EXR_TARGET_MAX_LAYER_BYTES`) in 2 339 bytes, within the DWA guard of 66 048 pixel bytes a
    /// file byte: skipped.
    const DWAA: &str = "regression-exr-dwaa-5832816x2-float-373MB-heap-in-2339-bytes";

    #[test]
    fn a_layer_within_the_guards_but_large_is_skipped() {
        assert!(exr_too_large_to_fuzz(&corpus_input(DWAA)));
    }

    #[test]
    fn a_small_layer_is_decoded() {
        assert!(!exr_too_large_to_fuzz(&corpus_input(
            "seed-exr-dwaa-float-rgb"
        )));
    }

    /// The same header in 1 000 bytes claims more pixels than the guard allows
    /// (1 000 · 66 048 / 12 + 2¹⁶ < 11 665 632), so the reader refuses it and the harness must
    /// let it: the guard stays fuzzed.
    #[test]
    fn a_layer_beyond_the_guards_is_decoded_and_refused() {
        let truncated = &corpus_input(DWAA)[..1000];
        assert!(!exr_too_large_to_fuzz(truncated));
        let refused = render::image_io::decode_exr(truncated).unwrap_err();
        assert!(
            refused.contains("cannot be held by a file of 1000 bytes"),
            "{refused}"
        );
    }

    #[test]
    fn an_unreadable_header_is_decoded() {
        assert!(!exr_too_large_to_fuzz(b"v/1\x01 not a header"));
    }
}
