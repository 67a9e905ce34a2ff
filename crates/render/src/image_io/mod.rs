//! Reading and writing images: OpenEXR (linear float RGB, scan lines, ZIP compression, as
//! Mitsuba writes them) and PNG (sRGB-encoded 8-bit).
//!
//! Files are written atomically: to a temporary file beside the target, then renamed, so an
//! interrupted write never leaves a truncated image under the target's name. Non-finite values are
//! refused rather than written.
//!
//! Key–value metadata (the completed passes and samples of a render, say) travels as EXR header
//! text attributes and as PNG `tEXt` chunks.

//!
//! Reading is where untrusted bytes come in, so it is guarded in layers, one module each:
//! [`files`] opens regular files only (also for scene and mesh files), [`exr_layout`] checks
//! an OpenEXR file's headers, offset tables and chunks against its length before `exr` decodes
//! it, and [`decoder_guard`] turns a panic inside a third-party decoder into an error. The
//! decoding itself (pixel budgets by format, EXR layer choice, sRGB decoding) is in `read`;
//! the atomic EXR and PNG writers are in `write`.

pub mod decoder_guard;
pub mod exr_layout;
pub mod files;
mod read;
mod write;

use std::path::{Path, PathBuf};

pub use read::{
    MAX_READ_PIXELS, decode_dynamic, decode_exr, decode_png_jpeg_hdr, exr_layer_pixel_limit,
    read_exr, read_exr_text_attributes, read_image,
};
pub use write::{write_exr_rgb, write_image, write_image_with_metadata};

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

#[cfg(test)]
mod tests;
