//! Metric values against hand-computed cases: constant images, a single differing pixel,
//! identical images, and the input checks. Tolerances are stated per assertion (relative 1e-9
//! for the f64 means of f32 data that is exactly representable, 1e-4 for FLIP's f32 pipeline).

use metrics::{CompareOptions, FlipMode, MetricsError, compare};
use render::film::Image;
use render::math::Rgb;

fn constant(w: u32, h: u32, v: Rgb) -> Image {
    let mut img = Image::new(w, h);
    img.pixels.fill(v);
    img
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs().max(1e-300)
}

fn srgb(x: f64) -> f64 {
    if x <= 0.0031308 {
        12.92 * x
    } else {
        1.055 * x.powf(1.0 / 2.4) - 0.055
    }
}

#[test]
fn constant_images() {
    // x = 0.5, r = 0.25 in every channel of every pixel.
    let (t, r) = (
        constant(20, 12, Rgb::splat(0.5)),
        constant(20, 12, Rgb::splat(0.25)),
    );
    let m = compare(&t, &r, &CompareOptions::default()).unwrap().metrics;
    assert!(close(m.means.mse, 0.0625, 1e-9), "{}", m.means.mse);
    assert!(close(m.means.rmse, 0.25, 1e-9));
    assert!(
        close(m.means.relmse, 0.0625 / 0.0725, 1e-9),
        "{}",
        m.means.relmse
    );
    assert!(close(m.means.smape, 0.5 / 0.76, 1e-9), "{}", m.means.smape);
    let psnr = -20.0 * (srgb(0.5) - srgb(0.25)).log10(); // 14.0555 dB
    assert!(
        close(m.means.psnr, psnr, 1e-6),
        "{} vs {psnr}",
        m.means.psnr
    );
    assert!(close(m.bias.block_max, 0.25 / 0.26, 1e-9));
    assert!(close(m.bias.mean, 1.0, 1e-9));
}

/// FLIP of two constant grey images worked out by hand from the paper's equations: no features,
/// so ΔE = ΔE_c, the compressed HyAB distance of the two greys in Hunt-adjusted CIELAB.
#[test]
fn ldr_flip_of_constant_greys() {
    let lab_l = |y: f64| 116.0 * y.cbrt() - 16.0; // grey: X/Xn = Y = Z/Zn, a* = b* = 0
    let d = (lab_l(0.5) - lab_l(0.25)).abs().powf(0.7); // HyAB^0.7 = 18.9935^0.7
    // c_max: HyAB between Hunt-adjusted green and blue, ^0.7.
    let white = [0.950428545, 1.0, 1.088900371];
    let lab = |xyz: [f64; 3]| {
        let f = |t: f64| {
            if t > (6.0f64 / 29.0).powi(3) {
                t.cbrt()
            } else {
                t / (3.0 * (6.0f64 / 29.0).powi(2)) + 4.0 / 29.0
            }
        };
        let (x, y, z) = (
            f(xyz[0] / white[0]),
            f(xyz[1] / white[1]),
            f(xyz[2] / white[2]),
        );
        let l = 116.0 * y - 16.0;
        [l, 0.01 * l * 500.0 * (x - y), 0.01 * l * 200.0 * (y - z)]
    };
    let green = lab([
        8788810.0 / 24577794.0,
        8788810.0 / 12288897.0,
        8788810.0 / 73733382.0,
    ]);
    let blue = lab([
        4435075.0 / 24577794.0,
        887015.0 / 12288897.0,
        70074185.0 / 73733382.0,
    ]);
    let cmax = ((green[0] - blue[0]).abs()
        + ((green[1] - blue[1]).powi(2) + (green[2] - blue[2]).powi(2)).sqrt())
    .powf(0.7);
    let expected = if d < 0.4 * cmax {
        0.95 / (0.4 * cmax) * d
    } else {
        0.95 + (d - 0.4 * cmax) / (0.6 * cmax) * 0.05
    };
    let (t, r) = (
        constant(24, 16, Rgb::splat(0.5)),
        constant(24, 16, Rgb::splat(0.25)),
    );
    let opts = CompareOptions {
        flip_mode: FlipMode::Ldr,
        ..Default::default()
    };
    let c = compare(&t, &r, &opts).unwrap();
    assert!(
        (c.metrics.flip - expected).abs() < 1e-4,
        "FLIP {} vs hand {expected}",
        c.metrics.flip
    );
    assert!(
        c.flip_map
            .iter()
            .all(|v| (*v as f64 - expected).abs() < 1e-4)
    );
}

#[test]
fn single_differing_pixel() {
    let (w, h) = (40u32, 24u32);
    let r = constant(w, h, Rgb::splat(0.2));
    let mut t = r.clone();
    let (px, py) = (5u32, 3u32);
    t.pixels[(py * w + px) as usize] = Rgb::new(1.2, 0.2, 0.2);
    let n = (3 * w * h) as f64;
    let c = compare(&t, &r, &CompareOptions::default()).unwrap();
    let m = &c.metrics;
    assert!(close(m.means.mse, 1.0 / n, 1e-6), "{}", m.means.mse);
    assert!(close(m.means.relmse, 1.0 / (0.04 + 0.01) / n, 1e-6));
    assert!(close(m.means.smape, 2.0 / (1.4 + 0.01) / n, 1e-6));
    // Tone mapped: red 1.2 clamps to 1.
    let psnr = 10.0 * (n / (1.0 - srgb(0.2)).powi(2)).log10();
    assert!(
        close(m.means.psnr, psnr, 1e-5),
        "{} vs {psnr}",
        m.means.psnr
    );
    // The pixel lies in the block at (0, 0): block mean +1/192, relative to 0.2 + 0.01.
    assert_eq!(m.bias.block_at, (0, 0));
    assert!(close(m.bias.block_max, (1.0 / 192.0) / 0.21, 1e-6));
    assert!(close(m.bias.mean, (1.0 / n) / 0.2, 1e-6));
    // FLIP: largest at the pixel; zero beyond the filter reach (10 px colour, 9 px features).
    let (imax, _) = c
        .flip_map
        .iter()
        .enumerate()
        .fold((0, 0.0f32), |a, (i, v)| if *v > a.1 { (i, *v) } else { a });
    assert_eq!(imax as u32, py * w + px);
    for y in 0..h {
        for x in 0..w {
            let far = (x as i32 - px as i32).abs() > 10 || (y as i32 - py as i32).abs() > 10;
            if far {
                assert_eq!(c.flip_map[(y * w + x) as usize], 0.0, "({x}, {y})");
            }
        }
    }
    assert!(m.flip > 0.0);
}

#[test]
fn identical_images_have_zero_error_and_infinite_psnr() {
    let mut r = Image::new(17, 9);
    for (i, p) in r.pixels.iter_mut().enumerate() {
        *p = Rgb::new(i as f32 * 0.1, 0.5, 3.0);
    }
    for mode in [FlipMode::Ldr, FlipMode::Hdr] {
        let opts = CompareOptions {
            flip_mode: mode,
            ..Default::default()
        };
        let m = compare(&r, &r, &opts).unwrap().metrics;
        assert_eq!(
            (m.means.mse, m.means.relmse, m.means.smape, m.flip),
            (0.0, 0.0, 0.0, 0.0)
        );
        assert_eq!(m.means.psnr, f64::INFINITY);
        assert_eq!((m.bias.block_max, m.bias.mean), (0.0, 0.0));
        // JSON writes the infinite PSNR as null.
        let json = serde_json::to_value(&m).unwrap();
        assert!(json["psnr"].is_null());
    }
}

#[test]
fn invalid_inputs_are_errors_not_panics() {
    let a = constant(4, 4, Rgb::ONE);
    let b = constant(4, 5, Rgb::ONE);
    let e = compare(&a, &b, &CompareOptions::default()).unwrap_err();
    assert!(matches!(e, MetricsError::SizeMismatch { .. }), "{e}");
    assert!(e.to_string().contains("4×4") && e.to_string().contains("4×5"));
    let mut nan = a.clone();
    nan.pixels[6] = Rgb::new(f32::NAN, 0.0, f32::INFINITY);
    let e = compare(&nan, &a, &CompareOptions::default()).unwrap_err();
    assert_eq!(
        e.to_string(),
        "test image has 2 non-finite (NaN or Inf) pixel values, the first at pixel (2, 1)"
    );
    let e = compare(&a, &nan, &CompareOptions::default()).unwrap_err();
    assert!(e.to_string().starts_with("reference image"));
    let empty = Image::new(0, 0);
    assert!(matches!(
        compare(&empty, &empty, &CompareOptions::default()),
        Err(MetricsError::Malformed { .. })
    ));
}

/// The 99.9th-percentile relative error is the 999th smallest of 1000 pixel errors (nearest
/// rank): one bad pixel in 1000 does not move it, two do.
#[test]
fn relative_error_percentile() {
    let reference = {
        let mut r = Image::new(40, 25);
        r.pixels.iter_mut().for_each(|p| *p = Rgb::ONE);
        r
    };
    let mut test = reference.clone();
    test.pixels[7] = Rgb::splat(3.0);
    let one = metrics::pixel::pixel_means(&test, &reference).rel_error_p999;
    assert_eq!(one, 0.0);
    test.pixels[300] = Rgb::splat(1.5);
    let two = metrics::pixel::pixel_means(&test, &reference).rel_error_p999;
    assert!((two - 0.5 / 1.01).abs() < 1e-12, "{two}");
}
