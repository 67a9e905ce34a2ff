//! Reading and writing images: OpenEXR (linear float RGB, scan lines, ZIP compression, as
//! Mitsuba writes them) and PNG (sRGB-encoded 8-bit).
//!
//! Files are written atomically: to a temporary file beside the target, then renamed, so an
//! interrupted write never leaves a truncated image under the target's name. Non-finite values are
//! refused rather than written.
//!
//! Key–value metadata (the completed passes and samples of a render, say) travels as EXR header
//! text attributes and as PNG `tEXt` chunks.

use crate::film::Image;
use crate::math::Rgb;
use std::path::{Path, PathBuf};

/// Errors while reading or writing images.
#[derive(Debug, thiserror::Error)]
pub enum ImageError {
    #[error("{path}: {message}")]
    Io { path: PathBuf, message: String },
    #[error("{path}: unsupported image format (expected .exr or .png)")]
    UnsupportedFormat { path: PathBuf },
    #[error("{path}: image contains {count} non-finite values; refusing to write it")]
    NonFinite { path: PathBuf, count: usize },
}

fn io_err(path: &Path, e: impl std::fmt::Display) -> ImageError {
    ImageError::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

/// The output format implied by a file name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ImageFormat {
    Exr,
    Png,
}

impl ImageFormat {
    pub fn from_path(path: &Path) -> Option<Self> {
        match path
            .extension()
            .and_then(|e| e.to_str())
            .map(|e| e.to_ascii_lowercase())
            .as_deref()
        {
            Some("exr") => Some(Self::Exr),
            Some("png") => Some(Self::Png),
            _ => None,
        }
    }
}

/// Rec. 709 / sRGB opto-electronic transfer function.
#[inline]
pub fn linear_to_srgb(x: f32) -> f32 {
    if x <= 0.0031308 {
        12.92 * x
    } else {
        1.055 * x.powf(1.0 / 2.4) - 0.055
    }
}

/// Inverse of [`linear_to_srgb`].
#[inline]
pub fn srgb_to_linear(x: f32) -> f32 {
    if x <= 0.04045 {
        x / 12.92
    } else {
        ((x + 0.055) / 1.055).powf(2.4)
    }
}

fn temp_path_beside(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "image".into());
    let tmp = format!(".{name}.{}.tmp", std::process::id());
    path.with_file_name(tmp)
}

/// Writes `image` to `path` in the format its extension names.
pub fn write_image(path: &Path, image: &Image) -> Result<(), ImageError> {
    write_image_with_metadata(path, image, &[])
}

/// Writes `image` to `path` (atomically, as [`write_image`]) with `metadata` as EXR header text
/// attributes or PNG `tEXt` chunks.
pub fn write_image_with_metadata(
    path: &Path,
    image: &Image,
    metadata: &[(&str, String)],
) -> Result<(), ImageError> {
    let format = ImageFormat::from_path(path).ok_or_else(|| ImageError::UnsupportedFormat {
        path: path.to_path_buf(),
    })?;
    let bad = image.pixels.iter().filter(|p| !p.is_finite()).count();
    if bad > 0 {
        return Err(ImageError::NonFinite {
            path: path.to_path_buf(),
            count: bad,
        });
    }
    let tmp = temp_path_beside(path);
    let result = match format {
        ImageFormat::Exr => write_exr(&tmp, image.width, image.height, &image.pixels, metadata),
        ImageFormat::Png => write_png(&tmp, image, metadata),
    };
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(match e {
            ImageError::Io { message, .. } => io_err(path, message),
            other => other,
        });
    }
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        io_err(path, e)
    })
}

/// Writes linear RGB as a scan-line, ZIP-compressed, 32-bit float OpenEXR file (not atomic; see
/// [`write_image`]).
pub fn write_exr_rgb(
    path: &Path,
    width: u32,
    height: u32,
    pixels: &[Rgb],
) -> Result<(), ImageError> {
    write_exr(path, width, height, pixels, &[])
}

fn write_exr(
    path: &Path,
    width: u32,
    height: u32,
    pixels: &[Rgb],
    metadata: &[(&str, String)],
) -> Result<(), ImageError> {
    use exr::prelude::*;
    let w = width as usize;
    let mut attributes = LayerAttributes::default();
    for (key, value) in metadata {
        let (Some(k), Some(v)) = (Text::new_or_none(key), Text::new_or_none(value)) else {
            return Err(io_err(path, format!("metadata '{key}' is not plain text")));
        };
        attributes.other.insert(k, AttributeValue::Text(v));
    }
    let layer = Layer::new(
        (w, height as usize),
        attributes,
        Encoding {
            compression: Compression::ZIP16,
            blocks: Blocks::ScanLines,
            line_order: LineOrder::Increasing,
        },
        SpecificChannels::rgb(|pos: Vec2<usize>| {
            let p = pixels[pos.y() * w + pos.x()];
            (p.x, p.y, p.z)
        }),
    );
    Image::from_layer(layer)
        .write()
        .to_file(path)
        .map_err(|e| io_err(path, e))
}

/// The text attributes of an OpenEXR file's first header (the metadata
/// [`write_image_with_metadata`] writes), sorted by name.
pub fn read_exr_text_attributes(path: &Path) -> Result<Vec<(String, String)>, ImageError> {
    let bytes = crate::files::read_regular_file(path).map_err(|e| io_err(path, e))?;
    let meta = exr::meta::MetaData::read_from_buffered(std::io::Cursor::new(bytes), false)
        .map_err(|e| io_err(path, e))?;
    let mut out: Vec<(String, String)> = meta
        .headers
        .first()
        .map(|h| {
            h.own_attributes
                .other
                .iter()
                .chain(h.shared_attributes.other.iter())
                .filter_map(|(k, v)| match v {
                    exr::meta::attribute::AttributeValue::Text(t) => {
                        Some((k.to_string(), t.to_string()))
                    }
                    _ => None,
                })
                .collect()
        })
        .unwrap_or_default();
    out.sort();
    Ok(out)
}

fn write_png(path: &Path, image: &Image, metadata: &[(&str, String)]) -> Result<(), ImageError> {
    let mut bytes = Vec::with_capacity(image.pixels.len() * 3);
    for p in &image.pixels {
        for c in [p.x, p.y, p.z] {
            bytes.push((linear_to_srgb(c.clamp(0.0, 1.0)) * 255.0 + 0.5) as u8);
        }
    }
    let file = std::fs::File::create(path).map_err(|e| io_err(path, e))?;
    let mut encoder = png::Encoder::new(std::io::BufWriter::new(file), image.width, image.height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    for (key, value) in metadata {
        encoder
            .add_text_chunk(key.to_string(), value.clone())
            .map_err(|e| io_err(path, e))?;
    }
    let mut writer = encoder.write_header().map_err(|e| io_err(path, e))?;
    writer
        .write_image_data(&bytes)
        .map_err(|e| io_err(path, e))?;
    writer.finish().map_err(|e| io_err(path, e))
}

/// Largest image read (pixels): far above any texture in use, and a guard against headers that
/// claim absurd sizes.
pub const MAX_READ_PIXELS: u64 = 1 << 28;

/// Most pixels `n_bytes` of a PNG or Radiance HDR file can honestly hold: deflate expands at
/// most about 1032:1 and a PNG pixel takes at least one bit (1-bit PNG), so 8 256 pixels a byte;
/// HDR's densest coding, chained run markers, fills a scan line of at most 2¹⁶ pixels from 16
/// bytes (4 096 a byte). With 2¹⁶ pixels of slack for tiny files. A header claiming more is
/// refused before anything is allocated. (EXR layers are bounded by their own compression and
/// channels: [`crate::exr_layout::max_layer_pixels`].)
fn png_or_hdr_pixel_budget(n_bytes: usize) -> u64 {
    budget(n_bytes, 8256)
}

/// The same for JPEG: every 8 × 8 block of a scan costs at least one bit of DC code, so a byte
/// holds at most 512 pixels; 1 024 leaves a factor of two (the densest files libjpeg writes, a
/// uniform grey at quality 75 with optimised Huffman tables, hold 255). Without it a truncated
/// 717-byte JPEG claiming 14 856 × 255 pixels decoded to grey for most of a second (found by
/// fuzzing).
fn jpeg_pixel_budget(n_bytes: usize) -> u64 {
    budget(n_bytes, 1024)
}

fn budget(n_bytes: usize, pixels_per_byte: u64) -> u64 {
    with_slack((n_bytes as u64).saturating_mul(pixels_per_byte))
}

/// A pixel bound with 2¹⁶ pixels of slack for tiny files (headers and tables cost bytes the
/// bounds do not count), capped at [`MAX_READ_PIXELS`].
fn with_slack(max_pixels: u64) -> u64 {
    max_pixels.saturating_add(1 << 16).min(MAX_READ_PIXELS)
}

/// Reads an OpenEXR file as linear RGB ([`decode_exr`]: the first RGB(A) layer, else Y as grey).
pub fn read_exr(path: &Path) -> Result<Image, ImageError> {
    let bytes = crate::files::read_regular_file(path).map_err(|e| io_err(path, e))?;
    decode_exr(&bytes).map_err(|e| io_err(path, e))
}

/// Reads an image: EXR (by extension) and Radiance HDR as linear, PNG/JPEG decoded from sRGB
/// to linear.
pub fn read_image(path: &Path) -> Result<Image, ImageError> {
    let bytes = crate::files::read_regular_file(path).map_err(|e| io_err(path, e))?;
    let decoded = match ImageFormat::from_path(path) {
        Some(ImageFormat::Exr) => decode_exr(&bytes),
        _ => decode_png_jpeg_hdr(&bytes),
    };
    decoded.map_err(|e| io_err(path, e))
}

/// Most pixels [`decode_exr`] accepts in a layer described by `header` in a file of `n_bytes`:
/// what its compression and channels let the bytes hold
/// ([`crate::exr_layout::max_layer_pixels`]), with slack for tiny files, capped at
/// [`MAX_READ_PIXELS`]. Errs for compression methods `exr` cannot decode.
pub fn exr_layer_pixel_limit(
    header: &exr::meta::header::Header,
    n_bytes: usize,
) -> Result<u64, String> {
    Ok(with_slack(crate::exr_layout::max_layer_pixels(
        header, n_bytes,
    )?))
}

/// Decodes OpenEXR bytes: the first layer with R, G and B channels (alpha dropped) or, in a file
/// without one, the first with a Y channel, read as grey (R = G = B = Y) as Mitsuba 3 reads a
/// luminance image (roughness and bump maps are often stored so). The header and the chunk layout
/// are read first, so that a layer larger than the file can hold (or than [`MAX_READ_PIXELS`])
/// or a chunk claiming more bytes than follow it ([`crate::exr_layout`]) is refused before
/// anything is allocated.
pub fn decode_exr(bytes: &[u8]) -> Result<Image, String> {
    let (meta, tables_at) = crate::exr_layout::read_headers(bytes)?;
    for header in &meta.headers {
        let size = header.layer_size;
        let pixels = size.width() as u64 * size.height() as u64;
        if pixels > exr_layer_pixel_limit(header, bytes.len())? {
            return Err(format!(
                "EXR layer of {}×{} pixels cannot be held by a file of {} bytes (or exceeds the {MAX_READ_PIXELS} accepted)",
                size.width(),
                size.height(),
                bytes.len()
            ));
        }
    }
    crate::exr_layout::check_chunks_fit(bytes, &meta, tables_at)?;
    let has = |names: &[&str]| {
        meta.headers.iter().any(|h| {
            names
                .iter()
                .all(|&n| h.channels.list.iter().any(|c| c.name.eq(n)))
        })
    };
    let rgb = has(&["R", "G", "B"]);
    if !rgb && !has(&["Y"]) {
        let names: Vec<String> = meta
            .headers
            .iter()
            .flat_map(|h| h.channels.list.iter().map(|c| c.name.to_string()))
            .collect();
        // The first few name the file well enough and keep the message to one line.
        let shown = names.iter().take(8).cloned().collect::<Vec<_>>().join(", ");
        let more = names.len().saturating_sub(8);
        let more = if more > 0 {
            format!(" and {more} more")
        } else {
            String::new()
        };
        return Err(format!(
            "EXR has no layer with R, G and B channels or a Y channel (it has {shown}{more})"
        ));
    }
    use exr::prelude::{ReadChannels as _, ReadLayers as _, ReadSpecificChannel as _};
    fn new_image(res: exr::prelude::Vec2<usize>) -> Image {
        Image::new(res.width() as u32, res.height() as u32)
    }
    fn set(img: &mut Image, pos: exr::prelude::Vec2<usize>, rgb: Rgb) {
        let w = img.width as usize;
        img.pixels[pos.y() * w + pos.x()] = rgb;
    }
    // Sequential on purpose: exr's parallel reader decompresses blocks on a rayon pool it
    // spawns, and a panic there is outside this thread's guard (rayon aborts the process).
    let read = || {
        let levels = exr::prelude::read()
            .no_deep_data()
            .largest_resolution_level();
        let source = std::io::Cursor::new(bytes);
        let decoded = if rgb {
            levels
                .rgba_channels(
                    |res, _| new_image(res),
                    |img: &mut Image, pos, (r, g, b, _a): (f32, f32, f32, f32)| {
                        set(img, pos, Rgb::new(r, g, b))
                    },
                )
                .first_valid_layer()
                .all_attributes()
                .non_parallel()
                .from_buffered(source)
                .map(|img| img.layer_data.channel_data.pixels)
        } else {
            levels
                .specific_channels()
                .required("Y")
                .collect_pixels(
                    |res, _| new_image(res),
                    |img: &mut Image, pos, (y,): (f32,)| set(img, pos, Rgb::splat(y)),
                )
                .first_valid_layer()
                .all_attributes()
                .non_parallel()
                .from_buffered(source)
                .map(|img| img.layer_data.channel_data.pixels)
        };
        decoded.map_err(|e| e.to_string())
    };
    crate::decoder_guard::guarded("EXR decoder (exr)", read)
}

/// Decodes PNG, JPEG or Radiance HDR bytes (the format read from the bytes) as the `image`
/// crate stores them, within its allocation limit (512 MB), at most 65 536 pixels a side and no
/// more pixels than the bytes can hold, so that a header claiming more is refused before
/// anything is allocated. Every non-EXR image a scene or a command reads goes through here.
pub fn decode_dynamic(bytes: &[u8]) -> Result<image::DynamicImage, String> {
    let reader = || {
        image::ImageReader::new(std::io::Cursor::new(bytes))
            .with_guessed_format()
            .map_err(|e| e.to_string())
    };
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(1 << 16);
    limits.max_image_height = Some(1 << 16);
    let mut header = reader()?;
    header.limits(limits.clone());
    let budget = match header.format() {
        Some(image::ImageFormat::Jpeg) => jpeg_pixel_budget(bytes.len()),
        _ => png_or_hdr_pixel_budget(bytes.len()),
    };
    let (w, h) = header.into_dimensions().map_err(|e| e.to_string())?;
    if w as u64 * h as u64 > budget {
        return Err(format!(
            "image of {w}×{h} pixels cannot be held by a file of {} bytes (or exceeds the {MAX_READ_PIXELS} accepted)",
            bytes.len()
        ));
    }
    let mut pixels = reader()?;
    pixels.limits(limits);
    let decoder = match pixels.format() {
        Some(image::ImageFormat::Jpeg) => "JPEG decoder (zune-jpeg)",
        Some(image::ImageFormat::Png) => "PNG decoder (png)",
        _ => "Radiance HDR decoder (image)",
    };
    crate::decoder_guard::guarded(decoder, || pixels.decode().map_err(|e| e.to_string()))
}

/// Decodes PNG, JPEG or Radiance HDR bytes ([`decode_dynamic`]) to linear RGB: HDR values as
/// stored, the rest decoded from 8-bit sRGB (alpha dropped).
pub fn decode_png_jpeg_hdr(bytes: &[u8]) -> Result<Image, String> {
    let img = decode_dynamic(bytes)?;
    if matches!(
        img.color(),
        image::ColorType::Rgb32F | image::ColorType::Rgba32F
    ) {
        let img = img.to_rgb32f();
        let mut out = Image::new(img.width(), img.height());
        for (dst, px) in out.pixels.iter_mut().zip(img.pixels()) {
            *dst = Rgb::new(px[0], px[1], px[2]);
        }
        return Ok(out);
    }
    let img = img.to_rgb8();
    // 8-bit sRGB has 256 values: decode each once.
    let linear: Vec<f32> = (0..=255u8)
        .map(|v| srgb_to_linear(v as f32 / 255.0))
        .collect();
    let mut out = Image::new(img.width(), img.height());
    for (dst, px) in out.pixels.iter_mut().zip(img.pixels()) {
        *dst = Rgb::new(
            linear[px[0] as usize],
            linear[px[1] as usize],
            linear[px[2] as usize],
        );
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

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
        let exr = std::fs::read(corpus.join("regression-exr-data-window-33554440x4-in-758-bytes"))
            .unwrap();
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
        let jpeg = std::fs::read(
            corpus.join("regression-jpeg-zune-avx2-upsampler-assertion-in-805-bytes"),
        )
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
}
