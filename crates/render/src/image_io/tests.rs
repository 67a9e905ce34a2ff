//! Round trips, refused writes, pixel budgets and the decoder guard, through the public API.

use std::path::Path;

use super::*;
use crate::film::Image;
use crate::math::Rgb;

#[test]
fn exr_round_trip_is_exact_and_png_is_srgb() {
    let dir = std::env::temp_dir().join(format!("manylight-io-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut img = Image::new(5, 3);
    for (i, p) in img.pixels.iter_mut().enumerate() {
        *p = Rgb::new(i as f32 * 0.25, 1e-3 * i as f32, 100.0 + i as f32);
    }
    let exr = dir.join("a.exr");
    write_image(&exr, &img).unwrap();
    let back = read_exr(&exr).unwrap();
    assert_eq!((back.width, back.height), (5, 3));
    assert_eq!(back.pixels, img.pixels);

    let png = dir.join("a.png");
    let mut grey = Image::new(1, 1);
    grey.pixels[0] = Rgb::splat(0.2159); // sRGB code value 128 decodes to 0.21586
    write_image(&png, &grey).unwrap();
    let decoded = image::open(&png).unwrap().to_rgb8();
    assert_eq!(decoded.get_pixel(0, 0)[0], 128);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn non_finite_images_are_refused_and_nothing_is_written() {
    let dir = std::env::temp_dir().join(format!("manylight-io-nan-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut img = Image::new(2, 2);
    img.pixels[3] = Rgb::new(f32::NAN, 0.0, 0.0);
    let path = dir.join("b.exr");
    assert!(matches!(
        write_image(&path, &img),
        Err(ImageError::NonFinite { count: 1, .. })
    ));
    assert!(!path.exists());
    std::fs::remove_dir_all(&dir).ok();
}

/// Headers claiming more pixels than the file's bytes can encode are refused before
/// decoding: the two inputs fuzzing found (an EXR of 33 554 440 × 4 in 758 bytes, a
/// truncated JPEG of 14 856 × 255 in 717), while a real, maximally compressible JPEG (a
/// uniform 2048² written by the `image` crate) still decodes.
#[test]
fn headers_claiming_more_pixels_than_the_bytes_hold_are_refused() {
    let corpus = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/corpus/texture");
    // The fuzz target's first byte picks the reader; the file follows it.
    let exr =
        std::fs::read(corpus.join("regression-exr-data-window-33554440x4-in-758-bytes")).unwrap();
    let e = decode_exr(&exr[1..]).unwrap_err();
    assert!(e.contains("cannot be held"), "{e}");
    let jpeg = std::fs::read(corpus.join("regression-jpeg-14856x255-in-717-bytes")).unwrap();
    let e = decode_png_jpeg_hdr(&jpeg[1..]).unwrap_err();
    assert!(
        e.contains("14856×255") && e.contains("cannot be held"),
        "{e}"
    );

    let flat = image::RgbImage::from_pixel(2048, 2048, image::Rgb([200, 200, 200]));
    let mut bytes = Vec::new();
    flat.write_to(
        &mut std::io::Cursor::new(&mut bytes),
        image::ImageFormat::Jpeg,
    )
    .unwrap();
    assert!(
        (2048 * 2048) as f64 / bytes.len() as f64 > 30.0,
        "not a dense JPEG: {} bytes",
        bytes.len()
    );
    let img = decode_png_jpeg_hdr(&bytes).unwrap();
    assert_eq!((img.width, img.height), (2048, 2048));
}

/// A decoder's panic is an error naming the decoder: the 805-byte progressive JPEG on which
/// zune-jpeg 0.5.15 fails an assertion in its AVX2 upsampler (found by fuzzing). Without the
/// guard this test panics (on CPUs with AVX2; others take zune-jpeg's scalar path).
#[test]
#[cfg(target_arch = "x86_64")]
fn a_panicking_decoder_is_an_error() {
    let corpus = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/corpus/texture");
    let jpeg =
        std::fs::read(corpus.join("regression-jpeg-zune-avx2-upsampler-assertion-in-805-bytes"))
            .unwrap();
    match decode_png_jpeg_hdr(&jpeg[1..]) {
        Err(e) => assert!(
            e.starts_with("internal error in the JPEG decoder (zune-jpeg)")
                || !std::arch::is_x86_feature_detected!("avx2"),
            "{e}"
        ),
        Ok(_) => assert!(!std::arch::is_x86_feature_detected!("avx2")),
    }
}
