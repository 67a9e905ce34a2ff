//! How far each OpenEXR compression method can expand its stored bytes: the bound on a layer's
//! pixels for a file of a given length, and on what one compressed section can inflate to.

use exr::compression::Compression;
use exr::meta::header::Header;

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
pub(super) const RLE_EXPANSION: u64 = 64;

/// Most bytes one byte of deflate data decodes to: a 258-byte match coded in 2 bits.
pub(super) const DEFLATE_EXPANSION: u64 = 1_032;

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
pub(super) fn max_expansion(compression: Compression) -> Option<u64> {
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

/// Most bytes a section of `compressed` bytes can decode to. Zlib: deflate codes a 258-byte
/// match in no fewer than 2 bits (1 032 bytes a byte); the static Huffman coder `exr` shares
/// with PIZ spends at least 10 bits on a run of at most 256 16-bit symbols (about 410). 64 bytes
/// of slack cover the streams' own headers.
pub(super) fn max_inflated(compressed: u64) -> u64 {
    compressed
        .saturating_mul(DEFLATE_EXPANSION)
        .saturating_add(64)
}
