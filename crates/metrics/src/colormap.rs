//! The magma colour map (van der Walt and Smith, matplotlib 1.5, 2015; public domain, CC0), a
//! perceptually uniform map from black through purple and orange to light yellow, the one FLIP
//! uses for its error maps. Stored as 17 of matplotlib's 256 published sRGB entries (indices
//! 0, 16, 32, …, 255) and interpolated linearly; the largest deviation from the full table is
//! 0.01 (2.5/255).

/// (position in [0, 1], sRGB-encoded colour) control points.
const MAGMA: [(f32, [f32; 3]); 17] = [
    (0.0 / 255.0, [0.001462, 0.000466, 0.013866]),
    (16.0 / 255.0, [0.039608, 0.031090, 0.133515]),
    (32.0 / 255.0, [0.113094, 0.065492, 0.276784]),
    (48.0 / 255.0, [0.211718, 0.061992, 0.418647]),
    (64.0 / 255.0, [0.316654, 0.071690, 0.485380]),
    (80.0 / 255.0, [0.414709, 0.110431, 0.504662]),
    (96.0 / 255.0, [0.512831, 0.148179, 0.507648]),
    (112.0 / 255.0, [0.613617, 0.181811, 0.498536]),
    (128.0 / 255.0, [0.716387, 0.214982, 0.475290]),
    (143.0 / 255.0, [0.810855, 0.252861, 0.439305]),
    (159.0 / 255.0, [0.899552, 0.314616, 0.391037]),
    (175.0 / 255.0, [0.958464, 0.411324, 0.360014]),
    (191.0 / 255.0, [0.985693, 0.528148, 0.379371]),
    (207.0 / 255.0, [0.995810, 0.646344, 0.441361]),
    (223.0 / 255.0, [0.997019, 0.762398, 0.528821]),
    (239.0 / 255.0, [0.992831, 0.877168, 0.633109]),
    (1.0, [0.987053, 0.991438, 0.749504]),
];

/// The sRGB-encoded magma colour at `t` (clamped to [0, 1]; NaN maps to 0).
pub fn magma(t: f32) -> [f32; 3] {
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
    let i = MAGMA
        .iter()
        .position(|(p, _)| *p >= t)
        .unwrap_or(MAGMA.len() - 1);
    if i == 0 {
        return MAGMA[0].1;
    }
    let ((p0, c0), (p1, c1)) = (MAGMA[i - 1], MAGMA[i]);
    let s = (t - p0) / (p1 - p0);
    [0, 1, 2].map(|k| c0[k] + s * (c1[k] - c0[k]))
}

/// [`magma`] as 8-bit sRGB.
pub fn magma_u8(t: f32) -> [u8; 3] {
    magma(t).map(|v| (v * 255.0 + 0.5) as u8)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn magma_ends_and_monotone_lightness() {
        assert_eq!(magma_u8(0.0), [0, 0, 4]);
        assert_eq!(magma_u8(1.0), [252, 253, 191]);
        assert_eq!(magma(-1.0), magma(0.0));
        assert_eq!(magma(f32::NAN), magma(0.0));
        // Luma increases along the map (it is designed to be perceptually monotone).
        let luma = |c: [f32; 3]| 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
        let mut last = -1.0;
        for i in 0..=100 {
            let l = luma(magma(i as f32 / 100.0));
            assert!(l > last, "luma not increasing at {i}");
            last = l;
        }
    }
}
