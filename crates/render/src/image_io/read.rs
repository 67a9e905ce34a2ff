//! Reading images: whole regular files, decoded under pixel budgets that no honest file of
//! that many bytes can exceed, EXR through the layout checks of [`super::exr_layout`] and every
//! third-party decoder under [`super::decoder_guard`].

use std::path::Path;

use super::{ImageError, ImageFormat, io_err, srgb_to_linear};
use crate::film::Image;
use crate::math::Rgb;

/// The text attributes of an OpenEXR file's first header (the metadata
/// [`write_image_with_metadata`] writes), sorted by name.
pub fn read_exr_text_attributes(path: &Path) -> Result<Vec<(String, String)>, ImageError> {
    let bytes = super::files::read_regular_file(path).map_err(|e| io_err(path, e))?;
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

/// Largest image read (pixels): far above any texture in use, and a guard against headers that
/// claim absurd sizes.
pub const MAX_READ_PIXELS: u64 = 1 << 28;

/// Most pixels `n_bytes` of a PNG or Radiance HDR file can honestly hold: deflate expands at
/// most about 1032:1 and a PNG pixel takes at least one bit (1-bit PNG), so 8 256 pixels a byte;
/// HDR's densest coding, chained run markers, fills a scan line of at most 2¹⁶ pixels from 16
/// bytes (4 096 a byte). With 2¹⁶ pixels of slack for tiny files. A header claiming more is
/// refused before anything is allocated. (EXR layers are bounded by their own compression and
/// channels: [`super::exr_layout::max_layer_pixels`].)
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
    let bytes = super::files::read_regular_file(path).map_err(|e| io_err(path, e))?;
    decode_exr(&bytes).map_err(|e| io_err(path, e))
}

/// Reads an image: EXR (by extension) and Radiance HDR as linear, PNG/JPEG decoded from sRGB
/// to linear.
pub fn read_image(path: &Path) -> Result<Image, ImageError> {
    let bytes = super::files::read_regular_file(path).map_err(|e| io_err(path, e))?;
    let decoded = match ImageFormat::from_path(path) {
        Some(ImageFormat::Exr) => decode_exr(&bytes),
        _ => decode_png_jpeg_hdr(&bytes),
    };
    decoded.map_err(|e| io_err(path, e))
}

/// Most pixels [`decode_exr`] accepts in a layer described by `header` in a file of `n_bytes`:
/// what its compression and channels let the bytes hold
/// ([`super::exr_layout::max_layer_pixels`]), with slack for tiny files, capped at
/// [`MAX_READ_PIXELS`]. Errs for compression methods `exr` cannot decode.
pub fn exr_layer_pixel_limit(
    header: &exr::meta::header::Header,
    n_bytes: usize,
) -> Result<u64, String> {
    Ok(with_slack(super::exr_layout::max_layer_pixels(
        header, n_bytes,
    )?))
}

/// Decodes OpenEXR bytes: the first layer with R, G and B channels (alpha dropped) or, in a file
/// without one, the first with a Y channel, read as grey (R = G = B = Y) as Mitsuba 3 reads a
/// luminance image (roughness and bump maps are often stored so). The header and the chunk layout
/// are read first, so that a layer larger than the file can hold (or than [`MAX_READ_PIXELS`])
/// or a chunk claiming more bytes than follow it ([`super::exr_layout`]) is refused before
/// anything is allocated.
pub fn decode_exr(bytes: &[u8]) -> Result<Image, String> {
    let (meta, tables_at) = super::exr_layout::read_headers(bytes)?;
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
    super::exr_layout::check_chunks_fit(bytes, &meta, tables_at)?;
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
    super::decoder_guard::guarded("EXR decoder (exr)", read)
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
    super::decoder_guard::guarded(decoder, || pixels.decode().map_err(|e| e.to_string()))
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
