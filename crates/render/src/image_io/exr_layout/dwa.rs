//! The section sizes a DWAA or DWAB chunk declares, checked against what its compressed bytes
//! and its block can hold before `exr` allocates them.

use exr::meta::MetaData;

use super::compression_bounds::{RLE_EXPANSION, max_inflated};

/// Checks the section sizes a DWAA or DWAB chunk at byte offset `at` (its data within the file,
/// see [`super::chunk_data_end`]) declares, which `exr` 1.74 allocates before decoding them. The data
/// opens with 11 little-endian u64 counters (OpenEXR's DWA compressor: version, the unknown
/// section's uncompressed and compressed sizes, the AC, DC and RLE sections' compressed sizes,
/// the RLE section's inflated and raw sizes, the AC and DC value counts, the AC coding), and
/// `exr` sizes the zlib output of each section by its counter: a chunk whose unknown section
/// declared 376 750 236 238 188 bytes made it allocate them and abort (found by fuzzing). No
/// section of a valid chunk decodes to more than its compressed bytes can hold
/// ([`max_inflated`]; RLE expands a two-byte run to at most 128 bytes), and the unknown and RLE
/// sections hold some of the block's pixel bytes, so these bounds refuse nothing `exr` could
/// read. A chunk stored raw (its data exactly the block's pixel bytes, which
/// `exr` then copies) and anything `exr` itself refuses before allocating are let through.
pub(super) fn check_dwa_sections(bytes: &[u8], at: usize, meta: &MetaData) -> Result<(), String> {
    use exr::block::chunk::{Chunk, CompressedBlock};
    // The chunk and its block as `exr` reads them; its data fits in the file (checked).
    let read = || {
        let chunk = Chunk::read(&mut std::io::Cursor::new(&bytes[at..]), meta);
        Ok(chunk.ok().and_then(|chunk| {
            let header = meta.headers.get(chunk.layer_index)?;
            let block = header
                .get_block_data_indices(&chunk.compressed_block)
                .ok()?;
            let pixels = header.get_absolute_block_pixel_coordinates(block).ok()?;
            let raw_size = pixels.size.area() * header.channels.bytes_per_pixel;
            match chunk.compressed_block {
                CompressedBlock::ScanLine(b) => Some((b.compressed_pixels_le, raw_size)),
                CompressedBlock::Tile(b) => Some((b.compressed_pixels_le, raw_size)),
                _ => None,
            }
        }))
    };
    let Some((data, raw_size)) =
        crate::image_io::decoder_guard::guarded("EXR decoder (exr)", read)?
    else {
        return Ok(());
    };
    if data.is_empty() || data.len() == raw_size || data.len() < 88 {
        return Ok(()); // zeros, a raw copy, or a header `exr` refuses as truncated
    }
    let counter = |k: usize| u64::from_le_bytes(data[8 * k..8 * k + 8].try_into().expect("8"));
    let (unknown, unknown_compressed) = (counter(1), counter(2));
    let (ac_compressed, dc_compressed, rle_compressed) = (counter(3), counter(4), counter(5));
    let (rle_inflated, rle_raw, ac_count, dc_count) =
        (counter(6), counter(7), counter(8), counter(9));
    // The unknown and RLE sections hold some channels' pixel bytes, so no more than the block's.
    let block = raw_size as u64;
    let sections = [
        (
            "unknown",
            unknown,
            max_inflated(unknown_compressed).min(block),
        ),
        (
            "AC",
            ac_count.saturating_mul(2),
            max_inflated(ac_compressed),
        ),
        (
            "DC",
            dc_count.saturating_mul(2),
            max_inflated(dc_compressed),
        ),
        ("inflated RLE", rle_inflated, max_inflated(rle_compressed)),
        (
            "raw RLE",
            rle_raw,
            rle_inflated
                .saturating_mul(RLE_EXPANSION)
                .saturating_add(64)
                .min(block),
        ),
    ];
    for (name, declared, most) in sections {
        if declared > most {
            return Err(format!(
                "EXR DWA chunk at byte offset {at} declares {declared} bytes for its {name} section, more than its compressed size or its block allows ({most})"
            ));
        }
    }
    Ok(())
}
