//! Small scenes read from Mitsuba 3 files whose pixels are known in closed form.

mod common;

use common::*;

/// A masked diffuse in front of an area light that names no BSDF (Mitsuba gives such emitters
/// an all-absorbing one), under a constant environment L_env: every pixel sees, with
/// probability 1 − opacity, the light through the mask, and otherwise the diffuse front face
/// lit by the environment alone: L = (1 − o) L_e + o ρ L_env = 0.4·5 + 0.6·ρ·0.2, i.e.
/// (2.072, 2.06, 2.048). A default 0.5 reflectance on the light (what manylight gave it before)
/// reflects the mask's lit back face through the mask and adds about 0.14 (issue 33).
/// Seed 3, 256 spp on 16² pixels; tolerance 4 standard errors of the image mean (from the
/// per-pixel variances; the pixels are independent), about 0.04.
#[test]
fn masked_diffuse_over_an_absorbing_light() {
    let file = repo_root().join("crates/cli/tests/data/mask-over-light.xml");
    let image = render_path(load(&file, &[]), 256, 3);
    let n = image.pixels.len() as f64;
    for (c, rho) in [0.6f64, 0.5, 0.4].into_iter().enumerate() {
        let expected = 0.4 * 5.0 + 0.6 * rho * 0.2;
        let mean = image.pixels.iter().map(|p| p[c] as f64).sum::<f64>() / n;
        let var = image.variance.iter().map(|v| v[c] as f64).sum::<f64>() / (n * n);
        let tolerance = 4.0 * var.sqrt();
        assert!(
            (mean - expected).abs() < tolerance,
            "channel {c}: {mean:.4} against the closed form {expected:.4} (± {tolerance:.4})"
        );
    }
}
