//! The byte layout of an OpenEXR file, checked against the file's length before the `exr` crate
//! decodes it: every offset in the offset tables must lie in the file, every chunk at the
//! positions `exr` actually reads ([`check_read_order`]) must hold the bytes it claims, and no
//! layer may have more pixels than its compression method can expand the file into
//! ([`max_layer_pixels`]).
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

use exr::compression::Compression;
use exr::meta::header::Header;
use exr::meta::{BlockDescription, MetaData};

/// Most pixels a layer described by `header` can hold in a file of `n_bytes`: its compression
/// method expands a byte to at most `max_expansion` bytes, and each pixel takes the bytes of
/// all its channels (a deep layer at least its 4-byte sample count). `exr` allocates the whole
/// layer before it reads the first chunk, so a header claiming more is refused by the caller.
/// Errs for the compression methods `exr` cannot decode.
pub fn max_layer_pixels(header: &Header, n_bytes: usize) -> Result<u64, String> {
    let expansion = max_expansion(header.compression).ok_or_else(|| {
        format!(
            "EXR {} is not supported (supported: none, RLE, ZIP, ZIPS, PIZ, PXR24, B44, B44A, DWAA, DWAB)",
            header.compression
        )
    })?;
    let bytes_per_pixel: u64 = if header.deep {
        4
    } else {
        header
            .channels
            .list
            .iter()
            .map(|c| c.sample_type.bytes_per_sample() as u64)
            .sum()
    };
    Ok((n_bytes as u64).saturating_mul(expansion) / bytes_per_pixel.max(1))
}

/// Most bytes one byte of RLE data decodes to: a run of at most 128 equal bytes costs a count
/// byte and a value byte.
const RLE_EXPANSION: u64 = 64;

/// Most bytes one byte of deflate data decodes to: a 258-byte match coded in 2 bits.
const DEFLATE_EXPANSION: u64 = 1_032;

/// The largest factor by which `compression` can expand stored bytes into pixel bytes, or
/// `None` where `exr` has no decoder. From each method's coding (OpenEXR "Technical
/// Introduction", compression section), a bound no encoder can beat:
/// - RLE: a run of at most 128 equal bytes costs a count byte and a value byte (64);
/// - ZIP, ZIPS: deflate codes a 258-byte match in no fewer than 2 bits (1 032);
/// - PIZ: its Huffman coder spends at least 10 bits (symbol code, run code, 8-bit count) on a
///   run of at most 256 equal 16-bit symbols, about 410; deflate's 1 032 is kept as the looser
///   bound;
/// - PXR24: deflate after 32-bit floats are cut to 24 bits (1 032 · 4/3 = 1 376);
/// - B44, B44A: a 4 × 4 block of halves (32 bytes) takes at least 3 bytes (under 11);
/// - DWAA, DWAB: a uniform 8 × 8 block of halves (128 bytes) leaves one DC value and one
///   end-of-block symbol, 4 bytes before deflate (128 · 1 032 / 4 = 33 024); 32-bit channels are
///   coded as halves or run-length coded before deflate (64 · 1 032), which gives 66 048.
///
/// `exr_compression_bounds_hold_for_the_most_compressible_files` checks each against files of a
/// uniform colour written by OpenEXR and by `exr`.
fn max_expansion(compression: Compression) -> Option<u64> {
    Some(match compression {
        Compression::Uncompressed => 1,
        Compression::RLE => RLE_EXPANSION,
        Compression::ZIP1 | Compression::ZIP16 | Compression::PIZ => DEFLATE_EXPANSION,
        Compression::PXR24 => 1_376,
        Compression::B44 | Compression::B44A => 11,
        Compression::DWAA(_) | Compression::DWAB(_) => 66_048,
        Compression::HTJ2K32 | Compression::HTJ2K256 => return None,
    })
}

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
        let mut wanted: Vec<u64> = crate::decoder_guard::guarded("EXR decoder (exr)", || {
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
                check_dwa_sections(bytes, at, meta)?;
            }
            Ok(Some(data_at + size))
        }
        _ => Err(format!(
            "EXR chunk at byte offset {at} claims {size} bytes of pixel data; the file has {left} bytes after it"
        )),
    }
}

/// Most bytes a section of `compressed` bytes can decode to. Zlib: deflate codes a 258-byte
/// match in no fewer than 2 bits (1 032 bytes a byte); the static Huffman coder `exr` shares
/// with PIZ spends at least 10 bits on a run of at most 256 16-bit symbols (about 410). 64 bytes
/// of slack cover the streams' own headers.
fn max_inflated(compressed: u64) -> u64 {
    compressed
        .saturating_mul(DEFLATE_EXPANSION)
        .saturating_add(64)
}

/// Checks the section sizes a DWAA or DWAB chunk at byte offset `at` (its data within the file,
/// see [`chunk_data_end`]) declares, which `exr` 1.74 allocates before decoding them. The data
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
fn check_dwa_sections(bytes: &[u8], at: usize, meta: &MetaData) -> Result<(), String> {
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
    let Some((data, raw_size)) = crate::decoder_guard::guarded("EXR decoder (exr)", read)? else {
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

fn read_i32(bytes: &[u8], at: usize) -> Option<i32> {
    let field = bytes.get(at..at.checked_add(4)?)?;
    Some(i32::from_le_bytes(field.try_into().ok()?))
}

#[cfg(test)]
mod tests {
    use super::*;
    use exr::prelude::*;

    /// A layer whose pixel (x, y) is (x, y, 0.5), ZIP-compressed, in the given blocks.
    fn layer(size: Vec2<usize>, name: &str, blocks: Blocks) -> Layer<AnyChannels<FlatSamples>> {
        let channel = |name: &str, value: &dyn Fn(usize, usize) -> f32| {
            let samples = (0..size.area()).map(|i| value(i % size.x(), i / size.x()));
            AnyChannel::new(name, FlatSamples::F32(samples.collect()))
        };
        let encoding = Encoding {
            compression: Compression::ZIP16,
            blocks,
            line_order: LineOrder::Increasing,
        };
        let channels = AnyChannels::sort(SmallVec::from_vec(vec![
            channel("R", &|x, _| x as f32),
            channel("G", &|_, y| y as f32),
            channel("B", &|_, _| 0.5),
        ]));
        Layer::new(size, LayerAttributes::named(name), encoding, channels)
    }

    fn encode(layers: Vec<Layer<AnyChannels<FlatSamples>>>) -> Vec<u8> {
        let bounds = IntegerBounds::from_dimensions(layers[0].size);
        let image = Image::from_layers(ImageAttributes::new(bounds), layers);
        let mut bytes = std::io::Cursor::new(Vec::new());
        image.write().to_buffered(&mut bytes).expect("encode");
        bytes.into_inner()
    }

    fn meta(bytes: &[u8]) -> MetaData {
        read_headers(bytes).expect("header").0
    }

    fn check(bytes: &[u8]) -> std::result::Result<(), String> {
        let (meta, tables_at) = read_headers(bytes)?;
        check_chunks_fit(bytes, &meta, tables_at)
    }

    #[test]
    fn files_exr_writes_pass_scan_lines_tiles_and_multi_part() {
        let size = Vec2(40, 37);
        let scan_lines = encode(vec![layer(size, "a", Blocks::ScanLines)]);
        let tiles = encode(vec![layer(size, "a", Blocks::Tiles(Vec2(16, 8)))]);
        let two_parts = encode(vec![
            layer(size, "a", Blocks::Tiles(Vec2(16, 16))),
            layer(size, "b", Blocks::ScanLines),
        ]);
        for bytes in [&scan_lines, &tiles, &two_parts] {
            let meta = meta(bytes);
            assert!(meta.headers.iter().map(|h| h.chunk_count).sum::<usize>() > 1);
            check(bytes).expect("a valid file fits");
            let image = crate::image_io::decode_exr(bytes).expect("decodes");
            assert_eq!((image.width, image.height), (40, 37));
            // Pixel (x, y) was written as (x, y, 0.5).
            assert_eq!(image.pixels[3 * 40 + 7].x, 7.0);
            assert_eq!(image.pixels[3 * 40 + 7].y, 3.0);
        }
        assert!(meta(&two_parts).requirements.is_multilayer());
    }

    /// Where the offset table of a single-part file of `n_chunks` chunks starts: the table is
    /// the last thing before the chunks, so its first entry holds its own position plus the
    /// table's length. Found by search, not by the parser under test.
    fn offset_table(bytes: &[u8], n_chunks: usize) -> usize {
        (8..bytes.len() - 8)
            .find(|&q| {
                u64::from_le_bytes(bytes[q..q + 8].try_into().unwrap()) == (q + 8 * n_chunks) as u64
            })
            .expect("offset table")
    }

    #[test]
    fn a_chunk_claiming_more_bytes_than_follow_it_is_refused_with_its_offset() {
        // The first chunk of each layout is one block `exr` would let claim up to 16 lines ×
        // 65 536 pixels or 1 024² pixels, × 12 bytes (12.6 MB), allocated before reading.
        // `prefix`: the bytes before a chunk's size field (part number, y or tile coordinates).
        let wide = Vec2(1 << 16, 2);
        let small = Vec2(40, 37);
        let big_tiles = Blocks::Tiles(Vec2(1024, 1024));
        let layouts = [
            ("scan lines", vec![layer(wide, "a", Blocks::ScanLines)], 4),
            ("tiles", vec![layer(small, "a", big_tiles)], 16),
            (
                "two parts, tiles first",
                vec![
                    layer(small, "a", big_tiles),
                    layer(small, "b", Blocks::ScanLines),
                ],
                4 + 16,
            ),
        ];
        for (name, layers, prefix) in layouts {
            let mut bytes = encode(layers);
            let n_chunks: usize = meta(&bytes).headers.iter().map(|h| h.chunk_count).sum();
            let table = offset_table(&bytes, n_chunks);
            let chunk = table + 8 * n_chunks;
            // The chunk ends where the next one starts.
            let chunk_end = (0..n_chunks)
                .map(|k| u64::from_le_bytes(bytes[table + 8 * k..][..8].try_into().unwrap()))
                .filter(|&start| start as usize > chunk)
                .min()
                .map_or(bytes.len(), |next| next as usize);
            let size_at = chunk + prefix;
            let declared = i32::from_le_bytes(bytes[size_at..size_at + 4].try_into().unwrap());
            assert_eq!(
                declared as usize,
                chunk_end - size_at - 4,
                "{name}: size field"
            );
            check(&bytes).expect("as written");

            bytes[size_at..size_at + 4].copy_from_slice(&10_000_000i32.to_le_bytes());
            let err = crate::image_io::decode_exr(&bytes).expect_err("refused");
            let expected = format!("chunk at byte offset {chunk} claims 10000000 bytes");
            assert!(err.contains(&expected), "{name}: {err}");
            // The bound is exact: up to the end of the file is accepted, a byte more is not.
            let left = (bytes.len() - size_at - 4) as i32;
            bytes[size_at..size_at + 4].copy_from_slice(&left.to_le_bytes());
            check(&bytes).expect("up to the end of the file");
            bytes[size_at..size_at + 4].copy_from_slice(&(left + 1).to_le_bytes());
            assert!(check(&bytes).is_err(), "{name}");
            bytes[size_at..size_at + 4].copy_from_slice(&(-1i32).to_le_bytes());
            assert!(check(&bytes).is_err(), "{name}");
        }
    }

    #[test]
    fn offsets_outside_the_file_and_truncated_tables_are_refused() {
        let size = Vec2(40, 37);
        let bytes = encode(vec![layer(size, "a", Blocks::ScanLines)]);
        let meta = meta(&bytes);
        let n = meta.headers[0].chunk_count;
        let table = offset_table(&bytes, n);

        for offset in [bytes.len() as u64 - 3, bytes.len() as u64 + 3, u64::MAX - 1] {
            let mut far = bytes.clone();
            far[table..table + 8].copy_from_slice(&offset.to_le_bytes());
            let err = check(&far).expect_err("outside");
            assert!(
                err.contains(&format!("chunk at byte offset {offset} lies outside")),
                "{err}"
            );
        }

        let cut = &bytes[..table + 8 * n - 1];
        let err = check(cut).expect_err("truncated table");
        assert!(
            err.contains(&format!(
                "offset tables of {n} chunks at byte offset {table}"
            )),
            "{err}"
        );
    }

    #[test]
    fn dwa_sections_larger_than_their_compressed_bytes_allow_are_refused() {
        // A uniform DWAB file written by OpenEXR: its first chunk holds a compressed block.
        for (counter, section) in [(1, "unknown"), (8, "AC"), (9, "DC"), (6, "inflated RLE")] {
            let mut bytes = fixture("dwab-half-4096x256.exr");
            check(&bytes).expect("as written");
            let n = meta(&bytes).headers[0].chunk_count;
            let chunk = offset_table(&bytes, n) + 8 * n;
            let counter_at = chunk + 8 + 8 * counter; // after y and the data size
            bytes[counter_at..counter_at + 8].copy_from_slice(&(1u64 << 40).to_le_bytes());
            let err = crate::image_io::decode_exr(&bytes).expect_err("refused");
            let declared = if matches!(section, "AC" | "DC") {
                2 << 40
            } else {
                1u64 << 40
            };
            let expected = format!(
                "DWA chunk at byte offset {chunk} declares {declared} bytes for its {section} section"
            );
            assert!(err.contains(&expected), "{section}: {err}");
        }
    }

    #[test]
    fn a_chunk_left_unwritten_is_refused_as_an_incomplete_file() {
        // OpenEXR leaves the table entry of a chunk it was never given 0; the second block of
        // 16 lines is the one cleared, so the first still reads.
        let mut bytes = encode(vec![layer(Vec2(40, 37), "a", Blocks::ScanLines)]);
        let n = meta(&bytes).headers[0].chunk_count;
        let table = offset_table(&bytes, n);
        bytes[table + 8..table + 16].copy_from_slice(&0u64.to_le_bytes());
        let err = crate::image_io::decode_exr(&bytes).expect_err("refused");
        let expected = format!(
            "chunk at byte offset 0, before the chunks start (byte offset {})",
            table + 8 * n
        );
        assert!(
            err.contains(&expected) && err.contains("incomplete"),
            "{err}"
        );
    }

    /// The uncompressed pixel bytes of the first layer of `bytes` over the file's length.
    fn expansion(bytes: &[u8]) -> (f64, Compression) {
        let header = &meta(bytes).headers[0];
        let per_pixel: usize = header
            .channels
            .list
            .iter()
            .map(|c| c.sample_type.bytes_per_sample())
            .sum();
        let raw = header.layer_size.area() * per_pixel;
        (raw as f64 / bytes.len() as f64, header.compression)
    }

    fn uniform_grey(size: Vec2<usize>, compression: Compression, half: bool) -> Vec<u8> {
        let samples = |_: &str| {
            if half {
                FlatSamples::F16(vec![f16::from_f32(0.5); size.area()])
            } else {
                FlatSamples::F32(vec![0.5; size.area()])
            }
        };
        let channels = AnyChannels::sort(SmallVec::from_vec(
            ["R", "G", "B"]
                .map(|name| AnyChannel::new(name, samples(name)))
                .to_vec(),
        ));
        let encoding = Encoding {
            compression,
            blocks: Blocks::ScanLines,
            line_order: LineOrder::Increasing,
        };
        encode(vec![Layer::new(
            size,
            LayerAttributes::default(),
            encoding,
            channels,
        )])
    }

    fn fixture(name: &str) -> Vec<u8> {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/exr_uniform");
        std::fs::read(dir.join(name)).expect("fixture")
    }

    /// Each method's expansion bound holds for the most compressible content there is, a uniform
    /// colour, written by the reference OpenEXR 3.5.3 (`tests/data/exr_uniform`, DWAA and DWAB
    /// included, which `exr` cannot write) and by `exr` for every method it writes, in half and
    /// float; and every such file decodes, so the layer bound refuses none of them.
    #[test]
    fn exr_compression_bounds_hold_for_the_most_compressible_files() {
        let check = |name: &str, bytes: &[u8]| {
            let (expansion, compression) = expansion(bytes);
            let bound = max_expansion(compression).expect("a method exr decodes");
            assert!(
                expansion <= bound as f64,
                "{name}: {compression} expanded {expansion:.0}:1, past its bound {bound}"
            );
            let image =
                crate::image_io::decode_exr(bytes).unwrap_or_else(|e| panic!("{name}: {e}"));
            let grey = |v: f32| (v - 0.5).abs() < 1e-3;
            assert!(
                image
                    .pixels
                    .iter()
                    .all(|p| grey(p.x) && grey(p.y) && grey(p.z)),
                "{name}"
            );
        };
        for name in [
            "zip-half-4096x256.exr",
            "piz-half-4096x256.exr",
            "pxr24-float-4096x256.exr",
            "dwaa-half-16384x64.exr",
            "dwaa-float-16384x64.exr",
            "dwab-half-4096x256.exr",
            "dwab-float-4096x256.exr",
        ] {
            check(name, &fixture(name));
        }
        for compression in [
            Compression::Uncompressed,
            Compression::RLE,
            Compression::ZIP1,
            Compression::ZIP16,
            Compression::PIZ,
            Compression::PXR24,
            Compression::B44,
            Compression::B44A,
        ] {
            for half in [true, false] {
                let bytes = uniform_grey(Vec2(2048, 64), compression, half);
                check(&format!("exr {compression}, half {half}"), &bytes);
            }
        }
        let e = crate::image_io::decode_exr(&fixture("htj2k256-half-256x256.exr")).unwrap_err();
        assert!(e.contains("not supported"), "{e}");
    }

    /// A header claiming more pixels than its compression can expand the file into is refused
    /// before anything is allocated: OpenEXR's uniform 4096 × 256 ZIP file (7 366 bytes, 1.05 M
    /// pixels of 6 bytes; at most 1.27 M fit) with its data window raised to 4096 × 512. The
    /// one-size bound of 8 256 pixels a byte this replaced let it allocate the 2.1 M pixels.
    #[test]
    fn a_layer_larger_than_its_compression_allows_is_refused() {
        let mut bytes = fixture("zip-half-4096x256.exr");
        let tag = b"dataWindow\0box2i\0";
        let at = bytes
            .windows(tag.len())
            .position(|w| w == tag)
            .expect("dataWindow attribute")
            + tag.len()
            + 4; // attribute size
        let y_max_at = at + 12; // x_min, y_min, x_max, y_max
        assert_eq!(read_i32(&bytes, y_max_at), Some(255));
        bytes[y_max_at..y_max_at + 4].copy_from_slice(&511i32.to_le_bytes());
        let e = crate::image_io::decode_exr(&bytes).unwrap_err();
        assert!(
            e.contains("4096×512") && e.contains("cannot be held"),
            "{e}"
        );
    }

    /// A single-part scan-line file of `n_chunks` chunks rewritten with `pads[k]` inserted after
    /// chunk k (the offset table adjusted); returns the bytes and the new chunk offsets.
    fn with_gaps_after_chunks(
        bytes: &[u8],
        n_chunks: usize,
        pads: &[Vec<u8>],
    ) -> (Vec<u8>, Vec<usize>) {
        let table = offset_table(bytes, n_chunks);
        let read_u64 = |at: usize| u64::from_le_bytes(bytes[at..at + 8].try_into().unwrap());
        let starts: Vec<usize> = (0..n_chunks)
            .map(|k| read_u64(table + 8 * k) as usize)
            .collect();
        assert!(
            starts.windows(2).all(|w| w[0] < w[1]),
            "chunks in file order"
        );
        let mut out = bytes[..starts[0]].to_vec();
        let mut new_starts = Vec::new();
        for k in 0..n_chunks {
            new_starts.push(out.len());
            let end = starts.get(k + 1).copied().unwrap_or(bytes.len());
            out.extend_from_slice(&bytes[starts[k]..end]);
            out.extend_from_slice(pads.get(k).map_or(&[][..], |p| p.as_slice()));
        }
        for (k, &start) in new_starts.iter().enumerate() {
            out[table + 8 * k..table + 8 * k + 8].copy_from_slice(&(start as u64).to_le_bytes());
        }
        (out, new_starts)
    }

    /// `exr` moves forward by fewer than 16 bytes by reading them and counts them twice, so after
    /// one such gap between chunks the next one makes it read a chunk early. With gaps of 8 and
    /// 15 bytes after the first two of three chunks it reads the third from 8 bytes before its
    /// offset, the last 8 bytes of the second gap; there they claim 150 000 bytes (under the
    /// 196 608-byte block `exr` would allocate, past the file's end), which is refused; with
    /// zeros there `exr` misreads the file (the check passes: 0 bytes fit), which is what makes
    /// the check needed.
    #[test]
    fn a_chunk_exr_reads_early_after_a_short_skip_is_checked_where_exr_reads_it() {
        let bytes = encode(vec![layer(Vec2(1024, 40), "a", Blocks::ScanLines)]);
        assert_eq!(meta(&bytes).headers[0].chunk_count, 3);
        let claim = 150_000i32;
        let mut second_gap = vec![0u8; 15];
        second_gap[11..15].copy_from_slice(&claim.to_le_bytes());

        let (zeros, _) = with_gaps_after_chunks(&bytes, 3, &[vec![0; 8], vec![0; 15]]);
        check(&zeros).expect("a zero chunk header fits");
        assert!(
            crate::image_io::decode_exr(&zeros).is_err(),
            "exr reads the third chunk early"
        );

        let (claiming, starts) = with_gaps_after_chunks(&bytes, 3, &[vec![0; 8], second_gap]);
        assert!(claiming.len() - starts[2] < claim as usize);
        let err = crate::image_io::decode_exr(&claiming).expect_err("refused");
        let expected = format!(
            "chunk at byte offset {} claims {claim} bytes of pixel data",
            starts[2] - 8
        );
        assert!(err.contains(&expected), "{err}");
        assert!(
            err.contains(&format!("puts at byte offset {}", starts[2])),
            "{err}"
        );

        // Gaps of 16 bytes or more are crossed by seeking, and the file decodes.
        let (far, _) = with_gaps_after_chunks(&bytes, 3, &[vec![0; 16], vec![0; 16]]);
        let image = crate::image_io::decode_exr(&far).expect("decodes");
        assert_eq!(image.pixels[33 * 1024 + 700].x, 700.0);
    }

    /// `exr` reads an attribute's empty type name as one null byte of text followed by the next
    /// null-terminated run, so its header ends later than the format document's: an attribute
    /// `zz\0 \0abc\0 size 0` inserted at the end of a valid header is, to `exr`, of type
    /// "\0abc" with no value; by the document its type is empty and its size field reads
    /// "abc\0" (6 513 249 bytes, past the end). The offset table is looked for where `exr`'s
    /// parse ends, so the file decodes.
    #[test]
    fn the_offset_table_is_read_where_exr_ends_the_headers() {
        let bytes = encode(vec![layer(Vec2(40, 37), "a", Blocks::ScanLines)]);
        let n = meta(&bytes).headers[0].chunk_count;
        let table = offset_table(&bytes, n);
        assert_eq!(bytes[table - 1], 0, "the null byte ending the header");
        let attribute = b"zz\0\0abc\0\0\0\0\0";
        let mut edited = bytes[..table - 1].to_vec();
        edited.extend_from_slice(attribute);
        edited.extend_from_slice(&bytes[table - 1..]);
        for k in 0..n {
            let at = table + attribute.len() + 8 * k;
            let offset = u64::from_le_bytes(edited[at..at + 8].try_into().unwrap());
            let moved = offset + attribute.len() as u64;
            edited[at..at + 8].copy_from_slice(&moved.to_le_bytes());
        }
        assert_eq!(
            read_headers(&edited).expect("exr parses it").1,
            table + attribute.len()
        );
        let image = crate::image_io::decode_exr(&edited).expect("decodes");
        assert_eq!(image.pixels[3 * 40 + 7].x, 7.0);
        assert_eq!(image.pixels[3 * 40 + 7].y, 3.0);
    }
}
