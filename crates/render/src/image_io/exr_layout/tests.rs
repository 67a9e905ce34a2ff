//! The layout checks against files `exr` writes, files edited to break them, and OpenEXR's
//! own most compressible files for the compression bounds.

use super::compression_bounds::max_expansion;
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
        let image = crate::image_io::decode_exr(bytes).unwrap_or_else(|e| panic!("{name}: {e}"));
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
