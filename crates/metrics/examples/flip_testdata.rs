//! Writes the small image pairs of `tests/data/` (see its README) and prints this crate's FLIP
//! values for them: `cargo run -p metrics --example flip_testdata -- DIR`.

use metrics::{CompareOptions, FlipMode};
use render::film::Image;
use render::math::Rgb;
use std::path::Path;

/// A deterministic hash of (x, y, k) to [0, 1).
fn hash01(x: u32, y: u32, k: u32) -> f32 {
    let mut h =
        x.wrapping_mul(0x8da6b343) ^ y.wrapping_mul(0xd8163841) ^ k.wrapping_mul(0xcb1ab31f);
    h ^= h >> 15;
    h = h.wrapping_mul(0x2c1b3c6d);
    h ^= h >> 12;
    h = h.wrapping_mul(0x297a2d39);
    h ^= h >> 15;
    (h >> 8) as f32 / (1u32 << 24) as f32
}

/// Reference: gradients, a disc, a sharp edge and a bright spot (peak `peak`); test: the same
/// with multiplicative noise and the edge shifted by one pixel.
fn pair(w: u32, h: u32, peak: f32) -> (Image, Image) {
    let mut r = Image::new(w, h);
    let mut t = Image::new(w, h);
    for y in 0..h {
        for x in 0..w {
            let (u, v) = (x as f32 / w as f32, y as f32 / h as f32);
            let scene = |xe: f32| {
                let mut c = Rgb::new(0.05 + 0.6 * u, 0.1 + 0.5 * v, 0.3 * (1.0 - u));
                let d2 = (u - 0.35).powi(2) + (v - 0.45).powi(2);
                if d2 < 0.04 {
                    c = Rgb::new(0.8, 0.25, 0.1);
                }
                if (x as f32) > xe {
                    c *= 0.3;
                }
                let s2 = (u - 0.75).powi(2) + (v - 0.3).powi(2);
                c + Rgb::splat(peak * (-s2 / 0.002).exp())
            };
            let i = (y * w + x) as usize;
            r.pixels[i] = scene(0.8 * w as f32);
            let n = Rgb::new(hash01(x, y, 0), hash01(x, y, 1), hash01(x, y, 2)) - Rgb::splat(0.5);
            t.pixels[i] = (scene(0.8 * w as f32 - 1.0) * (Rgb::ONE + 0.6 * n)).max(Rgb::ZERO);
        }
    }
    (t, r)
}

fn main() {
    let dir = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "crates/metrics/tests/data".into());
    let dir = Path::new(&dir);
    std::fs::create_dir_all(dir).expect("creating the output folder");
    let (t, r) = pair(37, 29, 30.0);
    render::image_io::write_image(&dir.join("hdr_test.exr"), &t).unwrap();
    render::image_io::write_image(&dir.join("hdr_reference.exr"), &r).unwrap();
    let (t2, r2) = pair(36, 28, 12.0);
    render::image_io::write_image(&dir.join("hdr_even_test.exr"), &t2).unwrap();
    render::image_io::write_image(&dir.join("hdr_even_reference.exr"), &r2).unwrap();
    let (tl, rl) = pair(37, 29, 0.0);
    render::image_io::write_image(&dir.join("ldr_test.png"), &tl).unwrap();
    render::image_io::write_image(&dir.join("ldr_reference.png"), &rl).unwrap();
    for (name, mode) in [
        ("hdr", FlipMode::Hdr),
        ("hdr_even", FlipMode::Hdr),
        ("ldr", FlipMode::Ldr),
    ] {
        let ext = if mode == FlipMode::Ldr { "png" } else { "exr" };
        let t = render::image_io::read_image(&dir.join(format!("{name}_test.{ext}"))).unwrap();
        let r = render::image_io::read_image(&dir.join(format!("{name}_reference.{ext}"))).unwrap();
        let o = CompareOptions {
            flip_mode: mode,
            ..Default::default()
        };
        let c = metrics::compare(&t, &r, &o).unwrap();
        println!(
            "{name}: flip {:.6} exposures {:?}",
            c.metrics.flip, c.metrics.flip_exposures
        );
    }
}
