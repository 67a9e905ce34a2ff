//! Writing images atomically (to a temporary file beside the target, then renamed): OpenEXR
//! as 32-bit float RGB with text attributes, PNG as 8-bit sRGB with `tEXt` chunks.

use std::path::{Path, PathBuf};

use super::{ImageError, ImageFormat, io_err, linear_to_srgb};
use crate::film::Image;
use crate::math::Rgb;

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
