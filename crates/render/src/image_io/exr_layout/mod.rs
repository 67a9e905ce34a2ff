//! The byte layout of an OpenEXR file, checked against the file's length before the `exr` crate
//! decodes it: every offset in the offset tables must lie in the file, every chunk at the
//! positions `exr` actually reads ([`check_read_order`]) must hold the bytes it claims, and no
//! layer may have more pixels than its compression method can expand the file into
//! ([`max_layer_pixels`]).
//!
//! The checks are split by what they bound: `compression_bounds` holds how far each
//! compression method can expand a byte (which bounds a layer's pixels and a section's size),
//! `dwa` the section sizes inside DWAA and DWAB chunks; the offset tables and the chunks at the
//! positions `exr` reads them are checked here.
//!
//! Layout (OpenEXR file layout document, "Structure"): 4 bytes magic, 4 bytes version and flags;
//! one header (or, for a multi-part file, headers ended by a null byte), each a list of
//! attributes `name\0 type\0 size:i32 value[size]` ended by a null byte; then one offset table
//! per header (`chunk_count` u64 byte offsets); then the chunks. A chunk is `[part:i32]`
//! (multi-part files only), then `y:i32` for scan lines or four i32 tile coordinates for tiles,
//! then `data_size:i32` and the data. Where the headers end is taken from `exr`'s own parse
//! ([`read_headers`]), which differs from the document's on some malformed headers.
//!
//! Why: `exr` allocates a chunk's declared `data_size` before reading it, bounded only by the
//! largest block the header's layer could need (a block of 16 scan lines of a very wide layer),
//! so a 3 822-byte file whose chunk claimed 1 869 442 915 bytes made it allocate 1.9 GB (found
//! by fuzzing); `exr` also sizes a scan-line block by its full line count even when the layer
//! has fewer lines (4 GB for a 2-line DWAB layer 1 310 728 pixels wide). No chunk of a valid
//! file extends past its end, so the check refuses nothing `exr` could have read. The chunks of
//! the smaller mip and rip levels, which `exr` skips, are not checked: OpenEXR leaves the table
//! entries of levels it was never given 0 (its Python bindings write level 0 alone), and
//! Mitsuba 3 and `exr` read the full-resolution level of such a file. Deep-data
//! parts are not checked: `exr` reads their data a 393 KB piece at a time, and this renderer
//! does not read them.

mod compression_bounds;
mod dwa;

use exr::compression::Compression;
use exr::meta::{BlockDescription, MetaData};

pub use compression_bounds::max_layer_pixels;

/// The headers of an OpenEXR file parsed exactly as `exr`'s image reader parses them, and the
/// byte offset where that parse ends, which is where `exr` reads the offset tables from.
///
/// Both matter. `exr::image::read::ReadImage::from_buffered` parses headers with its `pedantic`
/// flag inverted (`MetaData::read_validated_from_buffered_peekable` passes `!pedantic`), so the
/// non-pedantic image read parses them pedantically, and this does the same. And `exr` reads
/// every attribute name and type name as at least one byte, even an empty one (a leading null
/// byte is taken as text), so a parse of the format as documented can end elsewhere and find
/// another offset table: a 710-byte file whose empty type name made the two disagree by 280
/// bytes had `exr` read a chunk claiming 1 751 318 528 bytes and allocate them (found by
/// fuzzing, `regression-exr-header-end-read-as-exr-reads-it-in-710-bytes`).
pub fn read_headers(bytes: &[u8]) -> Result<(MetaData, usize), String> {
    let mut cursor = std::io::Cursor::new(bytes);
    let meta = MetaData::read_from_buffered(&mut cursor, true).map_err(|e| e.to_string())?;
    // Validated as the reader then validates them (non-pedantically), before anything here
    // lists their blocks.
    MetaData::validate(&meta.headers, false).map_err(|e| e.to_string())?;
    // Nothing is left peeked: a header ends with the null byte `exr` consumes to end it (and a
    // multi-part list with one more).
    let tables_at = usize::try_from(cursor.position()).expect("within the bytes");
    Ok((meta, tables_at))
}

/// Checks that the offset tables, which start at `tables_at` ([`read_headers`]), fit in
/// `bytes`, that every offset in them lies inside the file, and that every chunk at the
/// positions `exr` will actually read ([`check_read_order`]) holds all the data it declares.
/// `meta` is what [`read_headers`] read from the same bytes.
pub fn check_chunks_fit(bytes: &[u8], meta: &MetaData, tables_at: usize) -> Result<(), String> {
    let n_chunks: usize = meta.headers.iter().map(|h| h.chunk_count).sum();
    let tables_end = n_chunks
        .checked_mul(8)
        .and_then(|n| n.checked_add(tables_at))
        .filter(|&end| end <= bytes.len())
        .ok_or_else(|| {
            format!(
                "EXR offset tables of {n_chunks} chunks at byte offset {tables_at} run past the end of the {}-byte file",
                bytes.len()
            )
        })?;
    let offsets: Vec<u64> = bytes[tables_at..tables_end]
        .chunks_exact(8)
        .map(|entry| u64::from_le_bytes(entry.try_into().expect("8-byte entry")))
        .collect();
    if let Some(&offset) = offsets.iter().find(|&&at| at > bytes.len() as u64) {
        return Err(format!(
            "EXR chunk at byte offset {offset} lies outside the {}-byte file",
            bytes.len()
        ));
    }
    check_read_order(bytes, meta, &offsets, tables_end)
}

/// Checks each chunk where `exr` 1.74 reads it: for the layer it decodes (any layer, here),
/// `FilteredChunksReader` takes the table offsets of the full-resolution blocks, sorts them,
/// moves to each in turn (`Tracking::seek_read_to`) and reads a chunk there. A move forward by
/// fewer than 16 bytes is made by reading those bytes, which already count, and then counted a
/// second time, so the position `exr` believes it is at runs ahead of the real one by the
/// skipped bytes; at the next short move it lands that many bytes before the chunk it wants, and
/// reads a chunk header from whatever lies there. A longer move or a move back seeks to the
/// offset itself and puts both positions right again. `offsets` holds every header's table in
/// turn; the chunks follow the tables, at `tables_end`.
fn check_read_order(
    bytes: &[u8],
    meta: &MetaData,
    offsets: &[u64],
    tables_end: usize,
) -> Result<(), String> {
    let multi_part = meta.requirements.is_multilayer();
    let mut first = 0;
    for header in &meta.headers {
        let table = &offsets[first..first + header.chunk_count];
        first += header.chunk_count;
        // `exr`'s own block listing, so under the guard its decoding runs under.
        let mut wanted: Vec<u64> = super::decoder_guard::guarded("EXR decoder (exr)", || {
            Ok(header
                .blocks_increasing_y_order()
                .zip(table)
                .filter(|(block, _)| block.location.is_largest_resolution_level())
                .map(|(_, &offset)| offset)
                .collect())
        })?;
        wanted.sort_unstable();
        // (real, believed) positions: `exr` has just read the offset tables.
        let (mut real, mut believed) = (tables_end, tables_end);
        for offset in wanted {
            // Offsets were checked to lie within the file.
            let target = offset as usize;
            if target < tables_end {
                // No chunk precedes the tables; OpenEXR leaves unwritten chunks' entries 0.
                return Err(format!(
                    "EXR offset table puts a chunk at byte offset {target}, before the chunks start (byte offset {tables_end}): the file is incomplete or corrupt"
                ));
            }
            match target as i128 - believed as i128 {
                0 => {}
                skip @ 1..=15 => {
                    let skip = skip as usize;
                    real += skip;
                    believed += 2 * skip;
                }
                _ => (real, believed) = (target, target),
            }
            if real > bytes.len() {
                break; // `exr` fails to skip past the end, before reading a chunk
            }
            let end = chunk_data_end(bytes, real, meta, multi_part).map_err(|e| {
                format!(
                    "{e} (the exr crate reads the chunk the offset table puts at byte offset {target} from byte offset {real})"
                )
            })?;
            let Some(end) = end else {
                break; // `exr` stops there without allocating more than a piece
            };
            believed += end - real;
            real = end;
        }
    }
    Ok(())
}

/// Where the data of the chunk `exr` reads at byte offset `at` (at most the file's length) ends,
/// or `None` where `exr` stops at that chunk without allocating its declared size: a part
/// number out of range (refused) or a deep-data part (read a 393 KB piece at a time, and
/// refused by this renderer's reader when decompressed). Errs when the chunk claims more bytes
/// of data than follow it, which `exr` would allocate before reading.
fn chunk_data_end(
    bytes: &[u8],
    at: usize,
    meta: &MetaData,
    multi_part: bool,
) -> Result<Option<usize>, String> {
    let outside = || {
        format!(
            "EXR chunk at byte offset {at} lies outside the {}-byte file",
            bytes.len()
        )
    };
    let mut pos = at;
    let part = if multi_part {
        let part = read_i32(bytes, pos).ok_or_else(outside)?;
        pos += 4;
        part
    } else {
        0
    };
    let Some(header) = usize::try_from(part).ok().and_then(|p| meta.headers.get(p)) else {
        return Ok(None);
    };
    if header.deep {
        return Ok(None);
    }
    pos += match header.blocks {
        BlockDescription::ScanLines => 4, // y
        BlockDescription::Tiles(_) => 16, // tile x, tile y, level x, level y
    };
    let size = read_i32(bytes, pos).ok_or_else(outside)?;
    let data_at = pos + 4;
    let left = bytes.len() - data_at;
    match usize::try_from(size) {
        Ok(size) if size <= left => {
            if matches!(
                header.compression,
                Compression::DWAA(_) | Compression::DWAB(_)
            ) {
                dwa::check_dwa_sections(bytes, at, meta)?;
            }
            Ok(Some(data_at + size))
        }
        _ => Err(format!(
            "EXR chunk at byte offset {at} claims {size} bytes of pixel data; the file has {left} bytes after it"
        )),
    }
}

fn read_i32(bytes: &[u8], at: usize) -> Option<i32> {
    let field = bytes.get(at..at.checked_add(4)?)?;
    Some(i32::from_le_bytes(field.try_into().ok()?))
}

#[cfg(test)]
mod tests;
