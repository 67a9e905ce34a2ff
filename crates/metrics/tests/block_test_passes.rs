//! The pass-based block test on synthetic many-light renders: every pass is the truth plus an
//! error shared by all pixels of the pass (as one VPL set lights the whole image) plus a little
//! independent noise. It must accept unbiased passes, reject a bias of a few standard errors,
//! and shows why the per-pixel test cannot be used for such images. The two-sample form compares
//! two such sets with each other.

use metrics::block_test::{block_test, block_test_pass_sets, block_test_passes};
use render::film::Image;
use render::math::Rgb;
use render::sampling::Pcg32;

const W: u32 = 32;
const H: u32 = 32;

/// A smooth "truth" image.
fn truth() -> Image {
    let mut img = Image::new(W, H);
    for y in 0..H {
        for x in 0..W {
            img.pixels[(y * W + x) as usize] =
                Rgb::new(1.0 + x as f32 / W as f32, 0.5 + y as f32 / H as f32, 0.8);
        }
    }
    img
}

/// Standard normal by Box–Muller.
fn normal(rng: &mut Pcg32) -> f32 {
    let (u1, u2) = (1.0 - rng.next_f32(), rng.next_f32());
    (-2.0 * u1.ln()).sqrt() * (2.0 * std::f32::consts::PI * u2).cos()
}

/// `p` passes: truth × (1 + bias + shared + pixel noise), shared noise σ = 0.1 per pass.
fn passes(p: usize, bias: f32, seed: u64) -> Vec<Image> {
    let t = truth();
    let mut rng = Pcg32::new(seed, 0);
    (0..p)
        .map(|_| {
            let shared = 0.1 * normal(&mut rng);
            let mut img = t.clone();
            for px in &mut img.pixels {
                *px *= 1.0 + bias + shared + 0.01 * normal(&mut rng);
            }
            img
        })
        .collect()
}

/// The mean of the passes with per-pixel variance of that mean, as a render would report it.
fn mean_with_variance(passes: &[Image]) -> Image {
    let pf = passes.len() as f32;
    let mut out = Image::new(W, H);
    out.variance = vec![Rgb::ZERO; out.pixels.len()];
    for i in 0..out.pixels.len() {
        let m = passes.iter().map(|p| p.pixels[i]).sum::<Rgb>() / pf;
        let s2 = passes
            .iter()
            .map(|p| (p.pixels[i] - m) * (p.pixels[i] - m))
            .sum::<Rgb>()
            / (pf - 1.0);
        out.pixels[i] = m;
        out.variance[i] = s2 / pf;
    }
    out
}

#[test]
fn accepts_unbiased_and_rejects_biased_correlated_passes() {
    let reference = truth();
    let ref_var = Image::new(W, H); // an exact reference: zero variance
    // Unbiased: 20 independent runs of 40 passes; at significance 0.01 all but rarely one pass.
    let mut rejected = 0;
    for seed in 0..20 {
        let r = block_test_passes(&passes(40, 0.0, seed), &reference, &ref_var, 8).unwrap();
        if !r.passed() {
            rejected += 1;
        }
    }
    assert!(rejected <= 1, "{rejected} of 20 unbiased runs rejected");
    // Biased by 8% ≈ 5 standard errors of the 40-pass mean (0.1/√40 = 1.6%): rejected.
    let r = block_test_passes(&passes(40, 0.08, 99), &reference, &ref_var, 8).unwrap();
    assert!(!r.passed(), "{r:?}");
    assert!((r.mean_rel_diff - 0.08).abs() < 4.0 * r.mean_rel_std_error + 0.001);
    // The per-pixel test treats the shared error as independent per pixel, so it takes a block
    // mean to be 8× more precise than it is and rejects unbiased correlated passes (seed 3: the
    // shared error of the mean is −1.9%, about one standard error).
    let unbiased = passes(40, 0.0, 3);
    let per_pixel = block_test(&mean_with_variance(&unbiased), &reference, &ref_var, 8).unwrap();
    let by_pass = block_test_passes(&unbiased, &reference, &ref_var, 8).unwrap();
    assert!(by_pass.passed(), "{by_pass:?}");
    assert!(!per_pixel.passed(), "{per_pixel:?}");
}

#[test]
fn needs_two_passes_of_the_right_size() {
    let reference = truth();
    let ref_var = Image::new(W, H);
    assert!(block_test_passes(&passes(1, 0.0, 1), &reference, &ref_var, 8).is_err());
    let small = vec![Image::new(8, 8), Image::new(8, 8)];
    assert!(block_test_passes(&small, &reference, &ref_var, 8).is_err());
}

/// Two sets of passes of the same expectation pass the two-sample test at its significance; a
/// set biased by about 5.4 standard errors of the difference (12% against 0.1·√(2/40) = 2.2%)
/// fails it.
#[test]
fn two_sets_of_passes_agree_unless_one_is_biased() {
    let mut rejected = 0;
    for seed in 0..20 {
        let r =
            block_test_pass_sets(&passes(40, 0.0, seed), &passes(40, 0.0, 100 + seed), 8).unwrap();
        if !r.passed() {
            rejected += 1;
        }
    }
    assert!(rejected <= 1, "{rejected} of 20 unbiased pairs rejected");
    let r = block_test_pass_sets(&passes(40, 0.12, 7), &passes(40, 0.0, 8), 8).unwrap();
    assert!(!r.passed(), "{r:?}");
    assert!((r.mean_rel_diff - 0.12).abs() < 4.0 * r.mean_rel_std_error + 0.001);
    assert!(block_test_pass_sets(&passes(1, 0.0, 1), &passes(40, 0.0, 2), 8).is_err());
}
