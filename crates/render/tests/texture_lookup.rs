//! Texture lookups (Mitsuba 3's `bitmap` conventions): nearest and bilinear at known texel
//! centres, the three wrap modes, `to_uv`, sRGB decoding of a PNG written here, raw and grey
//! images, RGBA alpha dropped, the checkerboard, and non-finite uv.

use render::math::{Rgb, Vec2};
use render::texture::{
    BitmapImage, BitmapTexture, Checkerboard, FilterType, Texture, UvTransform, WrapMode,
};
use std::sync::Arc;

/// A 4×2 RGB image whose texel (x, y) is (x, y, 10·y + x).
fn image() -> Arc<BitmapImage> {
    let mut d = Vec::new();
    for y in 0..2 {
        for x in 0..4 {
            d.extend([x as f32, y as f32, (10 * y + x) as f32]);
        }
    }
    Arc::new(BitmapImage::from_linear(4, 2, 3, d).unwrap())
}

fn tex(filter: FilterType, wrap: WrapMode) -> Texture {
    Texture::Bitmap(BitmapTexture {
        image: image(),
        filter,
        wrap,
        to_uv: UvTransform::IDENTITY,
    })
}

fn centre(x: f32, y: f32) -> Vec2 {
    Vec2::new((x + 0.5) / 4.0, (y + 0.5) / 2.0)
}

fn close(a: Rgb, b: Rgb) -> bool {
    (a - b).abs().max_element() < 1e-5
}

#[test]
fn texel_centres_are_exact_for_both_filters() {
    for f in [FilterType::Nearest, FilterType::Bilinear] {
        let t = tex(f, WrapMode::Repeat);
        for y in 0..2 {
            for x in 0..4 {
                let v = t.eval(centre(x as f32, y as f32));
                assert!(
                    close(v, Rgb::new(x as f32, y as f32, (10 * y + x) as f32)),
                    "{f:?} {x} {y}: {v}"
                );
            }
        }
    }
    // v = 0 is the first row of the image (top of the file), as Mitsuba reads it.
    assert!(close(
        tex(FilterType::Nearest, WrapMode::Clamp).eval(Vec2::new(0.1, 0.01)),
        Rgb::new(0.0, 0.0, 0.0)
    ));
}

#[test]
fn bilinear_interpolates_between_centres_and_nearest_picks_the_cell() {
    let b = tex(FilterType::Bilinear, WrapMode::Clamp);
    // Halfway between texels (1, 0) and (2, 0), a quarter of the way down to row 1.
    let uv = Vec2::new(2.0 / 4.0, (0.5 + 0.25) / 2.0);
    assert!(
        close(b.eval(uv), Rgb::new(1.5, 0.25, 4.0)),
        "{}",
        b.eval(uv)
    );
    let n = tex(FilterType::Nearest, WrapMode::Clamp);
    assert!(close(
        n.eval(Vec2::new(0.49, 0.49)),
        Rgb::new(1.0, 0.0, 1.0)
    ));
    assert!(close(
        n.eval(Vec2::new(0.51, 0.51)),
        Rgb::new(2.0, 1.0, 12.0)
    ));
}

#[test]
fn wrap_modes() {
    let uv = centre(-1.0, 0.0); // one texel left of the image
    assert!(close(
        tex(FilterType::Nearest, WrapMode::Repeat).eval(uv),
        Rgb::new(3.0, 0.0, 3.0)
    ));
    assert!(close(
        tex(FilterType::Nearest, WrapMode::Mirror).eval(uv),
        Rgb::new(0.0, 0.0, 0.0)
    ));
    assert!(close(
        tex(FilterType::Nearest, WrapMode::Clamp).eval(uv),
        Rgb::new(0.0, 0.0, 0.0)
    ));
    let uv = centre(5.0, 3.0); // beyond the right and bottom edges
    assert!(close(
        tex(FilterType::Nearest, WrapMode::Repeat).eval(uv),
        Rgb::new(1.0, 1.0, 11.0)
    ));
    assert!(close(
        tex(FilterType::Nearest, WrapMode::Mirror).eval(uv),
        Rgb::new(2.0, 0.0, 2.0)
    ));
    assert!(close(
        tex(FilterType::Nearest, WrapMode::Clamp).eval(uv),
        Rgb::new(3.0, 1.0, 13.0)
    ));
    // Bilinear across the seam: repeat blends the last and first columns.
    let seam = Vec2::new(0.0, 0.25);
    assert!(close(
        tex(FilterType::Bilinear, WrapMode::Repeat).eval(seam),
        Rgb::new(1.5, 0.0, 1.5)
    ));
    assert!(close(
        tex(FilterType::Bilinear, WrapMode::Clamp).eval(seam),
        Rgb::new(0.0, 0.0, 0.0)
    ));
    // Far away and non-finite coordinates stay finite.
    for uv in [
        Vec2::new(1e30, -1e30),
        Vec2::new(f32::NAN, 0.5),
        Vec2::splat(f32::INFINITY),
    ] {
        assert!(
            tex(FilterType::Bilinear, WrapMode::Repeat)
                .eval(uv)
                .is_finite()
        );
    }
}

#[test]
fn to_uv_scales_and_translates() {
    let t = Texture::Bitmap(BitmapTexture {
        image: image(),
        filter: FilterType::Nearest,
        wrap: WrapMode::Repeat,
        to_uv: UvTransform::scale_translate(Vec2::new(2.0, 1.0), Vec2::new(0.25, 0.5)),
    });
    // u' = 2·0.1 + 0.25 = 0.45 → column 1; v' = 0.1 + 0.5 = 0.6 → row 1.
    assert!(close(t.eval(Vec2::new(0.1, 0.1)), Rgb::new(1.0, 1.0, 11.0)));
}

#[test]
fn png_is_decoded_from_srgb_unless_raw() {
    let dir = std::env::temp_dir().join(format!("manylight-tex-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("t.png");
    // 2×1 RGB: codes (128, 0, 255) and (64, 200, 10).
    image::RgbImage::from_raw(2, 1, vec![128, 0, 255, 64, 200, 10])
        .unwrap()
        .save(&path)
        .unwrap();
    let img = BitmapImage::load(&path, false).unwrap();
    let srgb = |c: f32| {
        let x = c / 255.0;
        if x <= 0.04045 {
            x / 12.92
        } else {
            ((x + 0.055) / 1.055).powf(2.4)
        }
    };
    assert_eq!((img.width(), img.height(), img.channels()), (2, 1, 3));
    assert!(close(img.texel(0, 0), Rgb::new(srgb(128.0), 0.0, 1.0)));
    assert!((img.texel(0, 0).x - 0.21586).abs() < 1e-4);
    assert!(close(
        img.texel(1, 0),
        Rgb::new(srgb(64.0), srgb(200.0), srgb(10.0))
    ));
    let raw = BitmapImage::load(&path, true).unwrap();
    assert!(close(raw.texel(0, 0), Rgb::new(128.0 / 255.0, 0.0, 1.0)));
    // Grey images keep one channel; RGBA loses alpha.
    let grey = dir.join("g.png");
    image::GrayImage::from_raw(1, 1, vec![255])
        .unwrap()
        .save(&grey)
        .unwrap();
    let g = BitmapImage::load(&grey, false).unwrap();
    assert_eq!(g.channels(), 1);
    assert!((g.mean() - 1.0).abs() < 1e-6);
    let rgba = dir.join("a.png");
    image::RgbaImage::from_raw(1, 1, vec![255, 255, 255, 0])
        .unwrap()
        .save(&rgba)
        .unwrap();
    let a = BitmapImage::load(&rgba, false).unwrap();
    assert!(a.channels() == 3 && close(a.texel(0, 0), Rgb::ONE));
    // A texture's scalar value is the luminance (Mitsuba's eval_1).
    let t = Texture::Bitmap(BitmapTexture {
        image: Arc::new(a),
        filter: FilterType::Bilinear,
        wrap: WrapMode::Repeat,
        to_uv: UvTransform::IDENTITY,
    });
    assert!((t.eval_f(Vec2::splat(0.5)) - 1.0).abs() < 1e-5);
    // Unreadable files are errors, not panics.
    let bad = dir.join("bad.png");
    std::fs::write(&bad, b"not a png").unwrap();
    assert!(BitmapImage::load(&bad, false).is_err());
    assert!(BitmapImage::load(&dir.join("missing.png"), false).is_err());
    std::fs::remove_dir_all(&dir).ok();
}

/// Scene bitmaps go through the readers' guards: a header claiming more pixels than the bytes
/// hold is refused before decoding (the 717-byte JPEG claiming 14 856 × 255 that fuzzing found
/// against the `compare` reader), a directory named like an image is refused as not a regular
/// file (a FIFO would otherwise block the loader), and Radiance HDR keeps values above 1 both as
/// a bitmap and as an RGB image (2.5 is exact in RGBE).
#[test]
fn bitmaps_are_read_within_the_size_guards_and_hdr_stays_linear() {
    let corpus = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/corpus/texture");
    // The fuzz target's first byte picks the reader; the file follows it.
    let jpeg = std::fs::read(corpus.join("regression-jpeg-14856x255-in-717-bytes")).unwrap();
    let e = BitmapImage::decode(&jpeg[1..], false, false).unwrap_err();
    assert!(
        e.contains("14856×255") && e.contains("cannot be held"),
        "{e}"
    );

    let dir = std::env::temp_dir().join(format!("manylight-tex-guard-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("dir.png")).unwrap();
    let e = BitmapImage::load(&dir.join("dir.png"), false).unwrap_err();
    assert!(
        e.contains("dir.png") && e.contains("not a regular file"),
        "{e}"
    );

    let hdr = dir.join("bright.hdr");
    let pixels = [2.5f32, 0.5, 1.0, 2.5, 0.5, 1.0];
    image::Rgb32FImage::from_raw(2, 1, pixels.to_vec())
        .unwrap()
        .save(&hdr)
        .unwrap();
    let bitmap = BitmapImage::load(&hdr, false).unwrap();
    assert_eq!(bitmap.texel(1, 0), Rgb::new(2.5, 0.5, 1.0));
    let rgb = render::image_io::read_image(&hdr).unwrap();
    assert_eq!(rgb.pixels[1], Rgb::new(2.5, 0.5, 1.0));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn checkerboard_and_constants() {
    let c = Texture::Checkerboard(Checkerboard {
        color0: Rgb::splat(0.4),
        color1: Rgb::splat(0.2),
        to_uv: UvTransform::IDENTITY,
    });
    assert_eq!(c.eval(Vec2::new(0.25, 0.25)), Rgb::splat(0.4));
    assert_eq!(c.eval(Vec2::new(0.75, 0.75)), Rgb::splat(0.4));
    assert_eq!(c.eval(Vec2::new(0.75, 0.25)), Rgb::splat(0.2));
    assert_eq!(c.eval(Vec2::new(-0.25, 0.25)), Rgb::splat(0.2));
    assert!((c.mean() - 0.3).abs() < 1e-6);
    // Scalar lookups use Mitsuba 3's eval_1 parity, the opposite of eval: mitsuba 3.9.1 gives
    // 0.2 at (0.25, 0.25) and (0.75, 0.75), 0.4 at (0.75, 0.25), for this texture.
    let close_f = |a: f32, b: f32| (a - b).abs() < 1e-6;
    assert!(close_f(c.eval_f(Vec2::new(0.25, 0.25)), 0.2));
    assert!(close_f(c.eval_f(Vec2::new(0.75, 0.75)), 0.2));
    assert!(close_f(c.eval_f(Vec2::new(0.75, 0.25)), 0.4));
    let k = Texture::from(0.7);
    assert!(close_f(k.eval_f(Vec2::ZERO), 0.7));
    // A constant colour's scalar value and mean are its channel mean (mitsuba 3.9.1: srgb
    // (1, 0, 0) gives 1/3 for both).
    let red = Texture::from(Rgb::new(1.0, 0.0, 0.0));
    assert!(close_f(red.eval_f(Vec2::ZERO), 1.0 / 3.0) && close_f(red.mean(), 1.0 / 3.0));
    assert_eq!(k.as_constant(), Some(Rgb::splat(0.7)));
    assert!(BitmapImage::from_linear(2, 2, 3, vec![0.0; 11]).is_none());
    assert!(BitmapImage::from_linear(1, 1, 1, vec![f32::NAN]).is_none());
}
