//! EXR decoding time: `cargo bench -p render --bench image_read`.
//!
//! `image_io::decode_exr` decompresses on the calling thread, so that a panic inside the `exr`
//! crate stays under the decoder guard. This measures what that costs against `exr`'s own
//! parallel reader (the same builder without `non_parallel`, default threads) on the same bytes,
//! for a 4096 × 2048 image written by `write_image` (ZIP, 16 lines a block): smooth gradients
//! with 1 % noise, as a rendered image has.
//! Each figure is the median of 5 runs.

use render::film::Image;
use render::image_io::{decode_exr, write_image};
use render::math::Rgb;
use render::sampling::Pcg32;
use std::hint::black_box;
use std::time::Instant;

const RUNS: usize = 5;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn time_runs(mut f: impl FnMut()) -> f64 {
    median(
        (0..RUNS)
            .map(|_| {
                let start = Instant::now();
                f();
                start.elapsed().as_secs_f64()
            })
            .collect(),
    )
}

/// `exr`'s default reader: blocks decompressed on a rayon pool.
fn decode_exr_parallel(bytes: &[u8]) -> Image {
    use exr::prelude::{ReadChannels as _, ReadLayers as _};
    let image = exr::prelude::read()
        .no_deep_data()
        .largest_resolution_level()
        .rgba_channels(
            |res, _| Image::new(res.width() as u32, res.height() as u32),
            |img: &mut Image, pos, (r, g, b, _a): (f32, f32, f32, f32)| {
                let w = img.width as usize;
                img.pixels[pos.y() * w + pos.x()] = Rgb::new(r, g, b);
            },
        )
        .first_valid_layer()
        .all_attributes()
        .from_buffered(std::io::Cursor::new(bytes))
        .expect("the benchmark's own file decodes");
    image.layer_data.channel_data.pixels
}

fn main() {
    let (width, height) = (4096u32, 2048u32);
    let mut image = Image::new(width, height);
    let mut rng = Pcg32::new(7, 0);
    for y in 0..height {
        for x in 0..width {
            let (u, v) = (x as f32 / width as f32, y as f32 / height as f32);
            let noise = 1.0 + 0.02 * (rng.next_f32() - 0.5);
            image.pixels[(y * width + x) as usize] =
                Rgb::new((u * 40.0).sin() + 1.5, (v * 25.0).cos() + 1.2, u + v) * noise;
        }
    }
    let dir = std::env::temp_dir().join(format!("manylight-image-read-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temporary directory");
    let path = dir.join("smooth.exr");
    write_image(&path, &image).expect("write the benchmark image");
    let bytes = std::fs::read(&path).expect("read it back");
    std::fs::remove_dir_all(&dir).ok();

    let sequential = time_runs(|| {
        black_box(decode_exr(black_box(&bytes)).expect("decodes"));
    });
    let parallel = time_runs(|| {
        black_box(decode_exr_parallel(black_box(&bytes)));
    });
    let mpix = (width * height) as f64 / 1e6;
    println!(
        "EXR {width}×{height} ZIP16, {:.1} MB, {} threads available",
        bytes.len() as f64 / 1e6,
        std::thread::available_parallelism().map_or(1, |n| n.get())
    );
    println!(
        "  decode_exr (sequential, guarded): {:.3} s  ({:.1} Mpixel/s)",
        sequential,
        mpix / sequential
    );
    println!(
        "  exr parallel reader:              {:.3} s  ({:.1} Mpixel/s)",
        parallel,
        mpix / parallel
    );
    println!("  sequential / parallel: {:.2}", sequential / parallel);
}
