//! Checks made before a render starts that its output can be written (the directory exists
//! and is writable, the disk has room), so that a bad `-o` fails in milliseconds, not after
//! hours of rendering.

use anyhow::{Context, Result, bail};
use render::image_io::ImageFormat;
use std::path::{Path, PathBuf};

/// A warning when a render took over 10% longer than its time budget: its first pass, which
/// always runs whole, was longer than the budget.
pub fn overrun_warning(what: &str, seconds: f64, budget: f64) -> Option<String> {
    (seconds > 1.1 * budget).then(|| {
        format!(
            "warning: {what}: rendered {seconds:.1} s for a budget of {budget} s (its first pass alone is longer; fewer light paths per pass or a longer budget keep to it)"
        )
    })
}

/// `out.exr` → `out.var.exr`.
pub fn variance_path(output: &Path) -> PathBuf {
    let stem = output
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    output.with_file_name(format!("{stem}.var.exr"))
}

/// An upper bound on the bytes of an image file of w × h pixels: uncompressed 32-bit float RGB
/// for EXR (its compression only ever helps, and incompressible blocks are stored raw), 8-bit
/// RGB for PNG, plus a margin for headers, line offsets and the temporary copy's name.
pub fn largest_image_bytes(output: &Path, w: u32, h: u32) -> u64 {
    let per_pixel = match ImageFormat::from_path(output) {
        Some(ImageFormat::Png) => 3,
        _ => 12,
    };
    let pixels = w as u64 * h as u64;
    pixels * per_pixel + 16 * h as u64 + (1 << 16)
}

/// Refuses to start a render whose image cannot fit in the free space of the output's file
/// system (a full disk is known before hours of rendering, not after).
pub fn check_free_space(output: &Path, needed: u64) -> Result<()> {
    let dir = output_dir(output);
    let Some(free) = free_bytes(&dir) else {
        return Ok(()); // Unknown (not a Unix file system): the write will say.
    };
    if free < needed {
        bail!(
            "{}: not enough free space for the image: it may need up to {:.1} MB, {:.1} MB are free",
            dir.display(),
            needed as f64 / 1e6,
            free as f64 / 1e6
        );
    }
    Ok(())
}

/// Bytes available to this user on the file system holding `dir`.
#[cfg(unix)]
fn free_bytes(dir: &Path) -> Option<u64> {
    use std::os::unix::ffi::OsStrExt;
    let c = std::ffi::CString::new(dir.as_os_str().as_bytes()).ok()?;
    // SAFETY: statvfs is plain old data, for which all-zero bytes are a valid value.
    let mut st: libc::statvfs = unsafe { std::mem::zeroed() };
    // SAFETY: `c` is a NUL-terminated path and `st` a properly sized out-parameter.
    if unsafe { libc::statvfs(c.as_ptr(), &mut st) } != 0 {
        return None;
    }
    Some(st.f_bavail as u64 * st.f_frsize as u64)
}

#[cfg(not(unix))]
fn free_bytes(_dir: &Path) -> Option<u64> {
    None
}

/// The directory an output file goes to.
fn output_dir(output: &Path) -> PathBuf {
    match output.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// Fails early, before any rendering, when the output cannot be written.
pub fn check_writable(output: &Path) -> Result<()> {
    let dir = output_dir(output);
    if !dir.is_dir() {
        bail!("{}: output directory does not exist", dir.display());
    }
    let probe = dir.join(format!(".manylight-write-test-{}", std::process::id()));
    std::fs::write(&probe, b"")
        .with_context(|| format!("{}: output directory is not writable", dir.display()))?;
    let _ = std::fs::remove_file(&probe);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The free-space check reads the real file system: an image larger than any disk is
    /// refused with a one-line message naming the directory, a small one passes.
    #[cfg(unix)]
    #[test]
    fn free_space_is_checked_before_rendering() {
        let out = std::env::temp_dir().join("manylight-free-space.exr");
        let free = free_bytes(&std::env::temp_dir()).expect("statvfs of the temp dir");
        assert!(free > 0);
        check_free_space(&out, 1024).expect("1 KB fits");
        let e = check_free_space(&out, free.saturating_mul(2).max(1 << 50)).unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.contains("not enough free space") && !msg.contains('\n'),
            "{msg}"
        );
        assert!(
            msg.starts_with(&std::env::temp_dir().display().to_string()),
            "{msg}"
        );
    }

    /// Within 10% of the budget is on time; beyond, the warning gives both figures.
    #[test]
    fn an_overrun_of_more_than_ten_percent_is_reported() {
        assert_eq!(overrun_warning("vsl", 5.4, 5.0), None);
        let w = overrun_warning("vsl", 23.07, 5.0).unwrap();
        assert!(
            w.starts_with("warning: vsl: rendered 23.1 s for a budget of 5 s"),
            "{w}"
        );
    }

    /// The bound holds for the worst case: incompressible (random) pixels, EXR and PNG.
    #[test]
    fn image_size_bound_holds_for_noise() {
        use render::image_io;
        let (w, h) = (64, 32);
        let mut image = render::film::Image::new(w, h);
        let mut rng = render::sampling::Pcg32::new(1, 2);
        for p in &mut image.pixels {
            *p = render::math::Rgb::new(rng.next_f32(), rng.next_f32() * 1e3, rng.next_f32());
        }
        for name in ["noise.exr", "noise.png"] {
            let path =
                std::env::temp_dir().join(format!("manylight-{}-{name}", std::process::id()));
            image_io::write_image(&path, &image).unwrap();
            let size = std::fs::metadata(&path).unwrap().len();
            std::fs::remove_file(&path).ok();
            let bound = largest_image_bytes(&path, w, h);
            assert!(size <= bound, "{name}: {size} bytes over the bound {bound}");
            assert!(
                size * 2 > bound - (1 << 16),
                "{name}: bound {bound} is loose for {size}"
            );
        }
    }
}
