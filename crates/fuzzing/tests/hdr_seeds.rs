//! The Radiance HDR seeds of `fuzz/corpus/texture` (written by `fuzz/make_seeds.py`) must be
//! files the reader accepts, pixel for pixel, or the fuzzer starts from refused headers again:
//! until round 15 no input in the corpus had a valid "-Y h +X w" line, so the scanline decoders
//! were never reached. Each seed is one encoding of the same pattern, and the expected pixels are
//! computed here from the RGBE definition (Ward, "Real pixels", Graphics Gems II), not by the
//! reader under test.

use std::path::Path;

/// The RGBE bytes make_seeds.py writes at column x of row y.
fn pattern(x: u32, y: u32) -> [u8; 4] {
    [
        ((x * 37 + y * 11) % 256) as u8,
        ((x * 5) % 256) as u8,
        128,
        (128 + (x + y) % 3) as u8,
    ]
}

/// Linear value of mantissa `c` with shared exponent `e`; RGBE leaves the rounding of the
/// mantissa to the reader (c or c + 1/2 steps), so the tolerance is half a step.
fn rgbe_to_float(c: u8, e: u8) -> (f32, f32) {
    let step = (2.0f32).powi(e as i32 - 136);
    (c as f32 * step, 0.5 * step)
}

/// Decodes `fuzz/corpus/texture/seed-hdr-NAME` and checks size and every pixel against the
/// pattern, where `source(x, y)` names the pattern pixel that the encoding stores at (x, y).
fn check(name: &str, width: u32, height: u32, source: impl Fn(u32, u32) -> (u32, u32)) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fuzz/corpus/texture")
        .join(format!("seed-hdr-{name}"));
    let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!(
        bytes[0], 1,
        "{name}: the first byte picks PNG/JPEG/HDR and the RGB reader"
    );
    let image = render::image_io::decode_png_jpeg_hdr(&bytes[1..])
        .unwrap_or_else(|e| panic!("{name}: refused: {e}"));
    assert_eq!((image.width, image.height), (width, height), "{name}");
    for y in 0..height {
        for x in 0..width {
            let (sx, sy) = source(x, y);
            let rgbe = pattern(sx, sy);
            let got = image.pixels[(y * width + x) as usize];
            for (channel, value) in [got.x, got.y, got.z].into_iter().enumerate() {
                let (want, tolerance) = rgbe_to_float(rgbe[channel], rgbe[3]);
                assert!(
                    (value - want).abs() <= tolerance * 1.0001,
                    "{name} ({x}, {y}) channel {channel}: {value} against {want} ± {tolerance}"
                );
            }
        }
    }
}

#[test]
fn flat_scanlines_decode() {
    check("flat", 3, 2, |x, y| (x, y));
}

#[test]
fn run_length_scanlines_decode() {
    // Each component: a run of its first value over the first half, literals after.
    check("rle", 16, 3, |x, y| (if x < 8 { 0 } else { x }, y));
}

#[test]
fn old_run_length_scanlines_decode() {
    // The first pixel, then a 1, 1, 1, n marker repeating it over the row.
    check("old-rle", 8, 2, |_, y| (0, y));
}
