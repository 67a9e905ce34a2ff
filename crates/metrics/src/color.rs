//! Colour-space conversions used by FLIP: linear sRGB ↔ CIE XYZ (D65), XYZ ↔ YCxCz (the
//! linearised opponent space of Flohr et al. in which FLIP applies its contrast sensitivity
//! functions) and XYZ → CIELAB, plus the Hunt adjustment and the HyAB distance.
//!
//! All follow Section 3 of Andersson et al. 2020, "FLIP: A Difference Evaluator for Alternating
//! Images" (Proc. ACM Comput. Graph. Interact. Tech. 3(2)). The reference white of YCxCz and
//! CIELAB is XYZ of linear RGB (1, 1, 1), i.e. D65 with Y = 1.

/// An RGB or other three-component colour, stored as plain `f32`s for the image pipelines.
pub type Col = [f32; 3];

/// Linear sRGB → XYZ (D65), with the exact rational coefficients of the sRGB primaries.
const XYZ_FROM_RGB: [[f64; 3]; 3] = [
    [
        10135552.0 / 24577794.0,
        8788810.0 / 24577794.0,
        4435075.0 / 24577794.0,
    ],
    [
        2613072.0 / 12288897.0,
        8788810.0 / 12288897.0,
        887015.0 / 12288897.0,
    ],
    [
        1425312.0 / 73733382.0,
        8788810.0 / 73733382.0,
        70074185.0 / 73733382.0,
    ],
];

/// The conversions, with the inverse matrix and the reference white precomputed.
#[derive(Clone, Debug)]
pub struct ColorSpaces {
    xyz_from_rgb: [[f32; 3]; 3],
    rgb_from_xyz: [[f32; 3]; 3],
    white: Col,
}

impl Default for ColorSpaces {
    fn default() -> Self {
        Self::new()
    }
}

fn mul(m: &[[f32; 3]; 3], c: Col) -> Col {
    [
        m[0][0] * c[0] + m[0][1] * c[1] + m[0][2] * c[2],
        m[1][0] * c[0] + m[1][1] * c[1] + m[1][2] * c[2],
        m[2][0] * c[0] + m[2][1] * c[1] + m[2][2] * c[2],
    ]
}

/// Inverse of a 3×3 matrix by cofactors (the sRGB matrix is well conditioned).
fn inverse(m: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let c = |r: usize, s: usize| {
        let (r1, r2) = ((r + 1) % 3, (r + 2) % 3);
        let (s1, s2) = ((s + 1) % 3, (s + 2) % 3);
        m[r1][s1] * m[r2][s2] - m[r1][s2] * m[r2][s1]
    };
    let det = m[0][0] * c(0, 0) + m[0][1] * c(0, 1) + m[0][2] * c(0, 2);
    let mut out = [[0.0; 3]; 3];
    for (i, row) in out.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = c(j, i) / det;
        }
    }
    out
}

fn to_f32(m: &[[f64; 3]; 3]) -> [[f32; 3]; 3] {
    m.map(|r| r.map(|v| v as f32))
}

impl ColorSpaces {
    /// Builds the conversion matrices.
    pub fn new() -> Self {
        let w = XYZ_FROM_RGB.map(|r| (r[0] + r[1] + r[2]) as f32);
        Self {
            xyz_from_rgb: to_f32(&XYZ_FROM_RGB),
            rgb_from_xyz: to_f32(&inverse(&XYZ_FROM_RGB)),
            white: w,
        }
    }

    /// Linear sRGB → XYZ.
    pub fn rgb_to_xyz(&self, c: Col) -> Col {
        mul(&self.xyz_from_rgb, c)
    }

    /// XYZ → linear sRGB.
    pub fn xyz_to_rgb(&self, c: Col) -> Col {
        mul(&self.rgb_from_xyz, c)
    }

    /// XYZ → YCxCz: Y = 116·y − 16, Cx = 500·(x − y), Cz = 200·(y − z), with x, y, z the
    /// coordinates divided by the reference white (FLIP paper, Section 3.1).
    pub fn xyz_to_ycxcz(&self, c: Col) -> Col {
        let (x, y, z) = (
            c[0] / self.white[0],
            c[1] / self.white[1],
            c[2] / self.white[2],
        );
        [116.0 * y - 16.0, 500.0 * (x - y), 200.0 * (y - z)]
    }

    /// Inverse of [`ColorSpaces::xyz_to_ycxcz`].
    pub fn ycxcz_to_xyz(&self, c: Col) -> Col {
        let y = (c[0] + 16.0) / 116.0;
        let x = y + c[1] / 500.0;
        let z = y - c[2] / 200.0;
        [x * self.white[0], y * self.white[1], z * self.white[2]]
    }

    /// XYZ → CIELAB (L*, a*, b*) with the reference white above.
    pub fn xyz_to_lab(&self, c: Col) -> Col {
        const DELTA: f32 = 6.0 / 29.0;
        let f = |t: f32| {
            if t > DELTA * DELTA * DELTA {
                t.cbrt()
            } else {
                t / (3.0 * DELTA * DELTA) + 4.0 / 29.0
            }
        };
        let (x, y, z) = (
            f(c[0] / self.white[0]),
            f(c[1] / self.white[1]),
            f(c[2] / self.white[2]),
        );
        [116.0 * y - 16.0, 500.0 * (x - y), 200.0 * (y - z)]
    }

    /// Linear sRGB → Hunt-adjusted CIELAB: (L, 0.01·L·a, 0.01·L·b) (FLIP paper, Eq. 3).
    pub fn rgb_to_hunt_lab(&self, c: Col) -> Col {
        let lab = self.xyz_to_lab(self.rgb_to_xyz(c));
        let s = 0.01 * lab[0];
        [lab[0], s * lab[1], s * lab[2]]
    }

    /// Luminance Y of linear sRGB (the middle row of the XYZ matrix).
    pub fn luminance(&self, c: Col) -> f32 {
        let m = &self.xyz_from_rgb[1];
        m[0] * c[0] + m[1] * c[1] + m[2] * c[2]
    }
}

/// HyAB distance |ΔL| + ‖(Δa, Δb)‖₂ (Abasi et al. 2020; FLIP paper, Eq. 4).
pub fn hyab(a: Col, b: Col) -> f32 {
    let (dl, da, db) = (a[0] - b[0], a[1] - b[1], a[2] - b[2]);
    dl.abs() + (da * da + db * db).sqrt()
}

/// sRGB encoding (IEC 61966-2-1) of a linear value.
pub fn srgb_encode(x: f32) -> f32 {
    render::image_io::linear_to_srgb(x)
}

/// sRGB decoding of an encoded value.
pub fn srgb_decode(x: f32) -> f32 {
    render::image_io::srgb_to_linear(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trips_and_white_point() {
        let cs = ColorSpaces::new();
        let c = [0.2, 0.5, 0.9];
        let back = cs.xyz_to_rgb(cs.ycxcz_to_xyz(cs.xyz_to_ycxcz(cs.rgb_to_xyz(c))));
        for k in 0..3 {
            assert!((back[k] - c[k]).abs() < 1e-5, "{back:?}");
        }
        // White has L* = 100, a* = b* = 0; YCxCz Y = 100.
        let lab = cs.xyz_to_lab(cs.rgb_to_xyz([1.0; 3]));
        assert!((lab[0] - 100.0).abs() < 1e-4 && lab[1].abs() < 1e-4 && lab[2].abs() < 1e-4);
        assert!((cs.luminance([1.0, 0.0, 0.0]) - 0.2126).abs() < 1e-4);
    }
}
