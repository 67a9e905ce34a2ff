//! The block z-test of a render against a reference with known per-pixel variance, as Mitsuba's
//! render regression tests do per pixel, here over blocks: it shows a render is unbiased
//! relative to the reference up to the measured noise.

use render::film::Image;

/// Result of comparing block means of two images.
#[derive(Clone, Debug, serde::Serialize)]
pub struct BlockReport {
    /// Number of blocks compared.
    pub blocks: usize,
    /// Largest |z| over blocks and channels.
    pub max_abs_z: f64,
    /// Where it occurred: (block x, block y, channel).
    pub worst: (usize, usize, usize),
    /// Two-sided critical |z| for significance 0.01, Šidák-corrected over all block channels.
    pub z_critical: f64,
    /// Relative difference of the image means, (ours − reference) / reference.
    pub mean_rel_diff: f64,
    /// Standard error of that relative difference, from both images' variances.
    pub mean_rel_std_error: f64,
}

/// Upper-tail quantile of the standard normal: the z with P(Z > z) = p.
pub fn normal_upper_quantile(p: f64) -> f64 {
    use statrs::distribution::{ContinuousCDF, Normal};
    Normal::standard().inverse_cdf(1.0 - p)
}

/// Compares `ours` with `reference` over `block`×`block` pixel blocks: for each block and channel,
/// z = (mean_ours − mean_ref) / sqrt(var), where a block mean's variance is the sum of its
/// pixels' variances of the mean (ours plus the reference's) divided by the pixel count squared.
///
/// Path-traced noise is heavy-tailed (rare, very bright paths): in a block that happened to draw
/// none, the sample variance underestimates the true one, and the mean sits below the expectation
/// — the z-scores skew negative. So the variance used for each block is the larger of its own and
/// the mean over its 3×3 block neighbourhood: noise is locally stationary away from edges, and a
/// bright path that landed next door is evidence of the tail this block missed. This is
/// conservative at edges (where the neighbourhood variance is larger) and leaves a bias that
/// shifts a block by several of its standard deviations detectable.
pub fn block_test(
    ours: &Image,
    reference: &Image,
    ref_var: &Image,
    block: u32,
) -> Result<BlockReport, String> {
    if (ours.width, ours.height) != (reference.width, reference.height)
        || (ref_var.width, ref_var.height) != (reference.width, reference.height)
    {
        return Err(format!(
            "image sizes differ: {}×{}, reference {}×{}, reference variance {}×{}",
            ours.width,
            ours.height,
            reference.width,
            reference.height,
            ref_var.width,
            ref_var.height
        ));
    }
    if ours.variance.len() != ours.pixels.len() {
        return Err("the test image carries no variance".into());
    }
    if block == 0 || ours.width < block || ours.height < block {
        return Err(format!(
            "block size {block} does not fit a {}×{} image",
            ours.width, ours.height
        ));
    }
    let bx = (ours.width / block) as usize;
    let by = (ours.height / block) as usize;
    let n = (block * block) as f64;
    // Per block and channel: mean difference and variance of that difference.
    let mut diff = vec![[0.0f64; 3]; bx * by];
    let mut var = vec![[0.0f64; 3]; bx * by];
    for j in 0..by {
        for i in 0..bx {
            for y in j as u32 * block..(j as u32 + 1) * block {
                for x in i as u32 * block..(i as u32 + 1) * block {
                    let p = (y * ours.width + x) as usize;
                    for c in 0..3 {
                        diff[j * bx + i][c] +=
                            (ours.pixels[p][c] as f64 - reference.pixels[p][c] as f64) / n;
                        var[j * bx + i][c] +=
                            (ours.variance[p][c] as f64 + ref_var.pixels[p][c] as f64) / (n * n);
                    }
                }
            }
        }
    }
    let n_values = (ours.pixels.len() * 3) as f64;
    let var_sum: f64 = ours
        .variance
        .iter()
        .chain(&ref_var.pixels)
        .map(|v| (v.x + v.y + v.z) as f64)
        .sum();
    let mean_se = var_sum.sqrt() / n_values;
    let tests = (bx * by * 3) as f64;
    let (max_abs_z, worst) = largest_z(&diff, &var, bx, by);
    Ok(BlockReport {
        blocks: bx * by,
        max_abs_z,
        worst,
        z_critical: normal_upper_quantile(sidak_each(tests) / 2.0),
        mean_rel_diff: (ours.mean() - reference.mean()) / reference.mean(),
        mean_rel_std_error: mean_se / reference.mean(),
    })
}

/// Per-test significance so that `tests` tests together have significance 0.01 (Šidák).
fn sidak_each(tests: f64) -> f64 {
    1.0 - (1.0f64 - 0.01).powf(1.0 / tests)
}

/// Largest |z| over blocks and channels, each block's variance raised to the mean over its 3×3
/// neighbourhood (see [`block_test`]).
fn largest_z(
    diff: &[[f64; 3]],
    var: &[[f64; 3]],
    bx: usize,
    by: usize,
) -> (f64, (usize, usize, usize)) {
    let mut max_abs_z = 0.0f64;
    let mut worst = (0, 0, 0);
    for j in 0..by {
        for i in 0..bx {
            for c in 0..3 {
                let (mut sum, mut count) = (0.0, 0.0);
                for jj in j.saturating_sub(1)..(j + 2).min(by) {
                    for ii in i.saturating_sub(1)..(i + 2).min(bx) {
                        sum += var[jj * bx + ii][c];
                        count += 1.0;
                    }
                }
                let v = var[j * bx + i][c].max(sum / count);
                let d = diff[j * bx + i][c];
                let z = if v > 0.0 {
                    d / v.sqrt()
                } else if d == 0.0 {
                    0.0
                } else {
                    f64::INFINITY
                };
                if z.abs() > max_abs_z {
                    max_abs_z = z.abs();
                    worst = (i, j, c);
                }
            }
        }
    }
    (max_abs_z, worst)
}

/// The block test for a render made of independent passes whose pixels are correlated within a
/// pass — a many-light render, where one set of virtual lights lights every pixel, so a pixel's
/// own variance says nothing about its block's. The variance of each block mean comes instead
/// from the spread of that block's mean over the `passes` (sample variance / P), plus the
/// reference's independent per-pixel variances; the image-mean error likewise from the spread of
/// the passes' image means. The critical value is Student's t with P − 1 degrees of freedom
/// (the pass variance is estimated from P values), Šidák-corrected over blocks and channels.
/// Needs at least 2 passes of the reference's size.
pub fn block_test_passes(
    passes: &[Image],
    reference: &Image,
    ref_var: &Image,
    block: u32,
) -> Result<BlockReport, String> {
    let p_count = passes.len();
    if p_count < 2 {
        return Err(format!("{p_count} pass(es): at least 2 are needed"));
    }
    let (w, h) = (reference.width, reference.height);
    if passes.iter().any(|p| (p.width, p.height) != (w, h))
        || (ref_var.width, ref_var.height) != (w, h)
    {
        return Err(format!(
            "image sizes differ from the reference's {w}×{h} (passes or reference variance)"
        ));
    }
    if block == 0 || w < block || h < block {
        return Err(format!("block size {block} does not fit a {w}×{h} image"));
    }
    let bx = (w / block) as usize;
    let by = (h / block) as usize;
    let n = (block * block) as f64;
    let block_of = |x: u32, y: u32| (y / block) as usize * bx + (x / block) as usize;
    let inside = |x: u32, y: u32| ((x / block) as usize) < bx && ((y / block) as usize) < by;
    // Block means of each pass, and of the reference with its variance.
    let mut pass_means = vec![vec![[0.0f64; 3]; bx * by]; p_count];
    let mut ref_mean = vec![[0.0f64; 3]; bx * by];
    let mut ref_block_var = vec![[0.0f64; 3]; bx * by];
    for y in 0..h {
        for x in 0..w {
            if !inside(x, y) {
                continue;
            }
            let (b, p) = (block_of(x, y), (y * w + x) as usize);
            for c in 0..3 {
                ref_mean[b][c] += reference.pixels[p][c] as f64 / n;
                ref_block_var[b][c] += ref_var.pixels[p][c] as f64 / (n * n);
                for (t, pass) in passes.iter().enumerate() {
                    pass_means[t][b][c] += pass.pixels[p][c] as f64 / n;
                }
            }
        }
    }
    let pf = p_count as f64;
    let mut diff = vec![[0.0f64; 3]; bx * by];
    let mut var = vec![[0.0f64; 3]; bx * by];
    for b in 0..bx * by {
        for c in 0..3 {
            let mean = pass_means.iter().map(|m| m[b][c]).sum::<f64>() / pf;
            let s2 = pass_means
                .iter()
                .map(|m| (m[b][c] - mean).powi(2))
                .sum::<f64>()
                / (pf - 1.0);
            diff[b][c] = mean - ref_mean[b][c];
            var[b][c] = s2 / pf + ref_block_var[b][c];
        }
    }
    let image_means: Vec<f64> = passes.iter().map(|p| p.mean()).collect();
    let mean = image_means.iter().sum::<f64>() / pf;
    let s2 = image_means.iter().map(|m| (m - mean).powi(2)).sum::<f64>() / (pf - 1.0);
    let ref_var_sum: f64 = ref_var
        .pixels
        .iter()
        .map(|v| (v.x + v.y + v.z) as f64)
        .sum();
    let n_values = (reference.pixels.len() * 3) as f64;
    let mean_se = (s2 / pf + ref_var_sum / (n_values * n_values)).sqrt();
    let tests = (bx * by * 3) as f64;
    let (max_abs_z, worst) = largest_z(&diff, &var, bx, by);
    Ok(BlockReport {
        blocks: bx * by,
        max_abs_z,
        worst,
        z_critical: student_t_upper_quantile(sidak_each(tests) / 2.0, pf - 1.0),
        mean_rel_diff: (mean - reference.mean()) / reference.mean(),
        mean_rel_std_error: mean_se / reference.mean(),
    })
}

/// The block test of two renders made of independent passes (two estimators of the same image,
/// neither a reference): each block's mean and its variance come from the spread of its mean
/// over each set's passes, as in [`block_test_passes`], and z = (mean_a − mean_b) /
/// sqrt(var_a / P_a + var_b / P_b) (Welch). The critical value is Student's t with
/// min(P_a, P_b) − 1 degrees of freedom (below Welch–Satterthwaite's, so conservative),
/// Šidák-corrected over blocks and channels. `mean_rel_diff` is relative to `b`.
pub fn block_test_pass_sets(a: &[Image], b: &[Image], block: u32) -> Result<BlockReport, String> {
    let (Some(first), Some(_)) = (a.first(), b.first()) else {
        return Err("a set without passes".to_string());
    };
    if a.len() < 2 || b.len() < 2 {
        return Err(format!(
            "{} and {} passes: at least 2 of each are needed",
            a.len(),
            b.len()
        ));
    }
    let (w, h) = (first.width, first.height);
    if a.iter().chain(b).any(|p| (p.width, p.height) != (w, h)) {
        return Err(format!("pass sizes differ from {w}×{h}"));
    }
    if block == 0 || w < block || h < block {
        return Err(format!("block size {block} does not fit a {w}×{h} image"));
    }
    let (bx, by) = ((w / block) as usize, (h / block) as usize);
    // Per block and channel: the mean over the passes and its variance (sample variance / P).
    let spread = |passes: &[Image]| -> (Vec<[f64; 3]>, Vec<[f64; 3]>) {
        let n = (block * block) as f64;
        let means: Vec<Vec<[f64; 3]>> = passes
            .iter()
            .map(|img| {
                let mut m = vec![[0.0f64; 3]; bx * by];
                for y in 0..by as u32 * block {
                    for x in 0..bx as u32 * block {
                        let b = (y / block) as usize * bx + (x / block) as usize;
                        let v = img.pixels[(y * w + x) as usize];
                        for c in 0..3 {
                            m[b][c] += v[c] as f64 / n;
                        }
                    }
                }
                m
            })
            .collect();
        let pf = passes.len() as f64;
        let mut mean = vec![[0.0f64; 3]; bx * by];
        let mut var = vec![[0.0f64; 3]; bx * by];
        for blk in 0..bx * by {
            for c in 0..3 {
                let mu = means.iter().map(|m| m[blk][c]).sum::<f64>() / pf;
                let s2 = means.iter().map(|m| (m[blk][c] - mu).powi(2)).sum::<f64>() / (pf - 1.0);
                mean[blk][c] = mu;
                var[blk][c] = s2 / pf;
            }
        }
        (mean, var)
    };
    let ((mean_a, var_a), (mean_b, var_b)) = (spread(a), spread(b));
    let diff: Vec<[f64; 3]> = (0..bx * by)
        .map(|k| std::array::from_fn(|c| mean_a[k][c] - mean_b[k][c]))
        .collect();
    let var: Vec<[f64; 3]> = (0..bx * by)
        .map(|k| std::array::from_fn(|c| var_a[k][c] + var_b[k][c]))
        .collect();
    let image_means = |passes: &[Image]| {
        let m: Vec<f64> = passes.iter().map(|p| p.mean()).collect();
        let pf = m.len() as f64;
        let mu = m.iter().sum::<f64>() / pf;
        let s2 = m.iter().map(|x| (x - mu).powi(2)).sum::<f64>() / (pf - 1.0);
        (mu, s2 / pf)
    };
    let ((ma, va), (mb, vb)) = (image_means(a), image_means(b));
    let (max_abs_z, worst) = largest_z(&diff, &var, bx, by);
    let dof = (a.len().min(b.len()) - 1) as f64;
    Ok(BlockReport {
        blocks: bx * by,
        max_abs_z,
        worst,
        z_critical: student_t_upper_quantile(sidak_each((bx * by * 3) as f64) / 2.0, dof),
        mean_rel_diff: (ma - mb) / mb,
        mean_rel_std_error: (va + vb).sqrt() / mb,
    })
}

/// Upper-tail quantile of Student's t with `dof` degrees of freedom: the t with P(T > t) = p.
pub fn student_t_upper_quantile(p: f64, dof: f64) -> f64 {
    use statrs::distribution::{ContinuousCDF, StudentsT};
    match StudentsT::new(0.0, 1.0, dof) {
        Ok(t) => t.inverse_cdf(1.0 - p),
        Err(_) => f64::INFINITY,
    }
}

impl BlockReport {
    /// Whether every block agrees within the critical value.
    pub fn passed(&self) -> bool {
        self.max_abs_z < self.z_critical
    }
}
