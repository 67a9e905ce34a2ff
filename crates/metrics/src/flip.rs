//! LDR-FLIP, the perceptual difference of two low-dynamic-range images as seen when flipping
//! between them: Andersson, Nilsson, Akenine-Möller, Oskarsson, Åström and Fairchild 2020,
//! "FLIP: A Difference Evaluator for Alternating Images", Proc. ACM Comput. Graph. Interact.
//! Tech. 3(2), Article 15.
//!
//! The per-pixel error ΔE = ΔE_c^(1 − ΔE_f) (Eq. 12) combines
//! - the **colour pipeline** (Section 3.1): both images in YCxCz are convolved with the contrast
//!   sensitivity functions of the achromatic and the two chromatic channels — spatial kernels
//!   `a₁√(π/b₁)·exp(−π²r²/b₁) + a₂√(π/b₂)·exp(−π²r²/b₂)` with r in degrees of visual angle
//!   (Eq. 2, parameters of Table 1), normalised to sum 1 over a square of radius
//!   ⌈3·√(b_max/(2π²))·ppd⌉ pixels — clamped to the RGB cube, taken to Hunt-adjusted CIELAB
//!   (Eq. 3) and compared with HyAB (Eq. 4); the distance raised to q_c = 0.7 is compressed by
//!   Eq. 5 with p_c = 0.4, p_t = 0.95 and c_max the distance between Hunt-adjusted green and blue;
//! - the **feature pipeline** (Section 3.2): the normalised achromatic channel (Y + 16)/116 is
//!   filtered with the first (edges) and second (points) derivatives of a Gaussian of standard
//!   deviation σ = ½·w·ppd, w = 0.082° (Eqs. 7–9), each kernel's positive and negative weights
//!   normalised to sum ±1 over a radius ⌈3σ⌉; ΔE_f = (max(|‖e_r‖ − ‖e_t‖|, |‖p_r‖ − ‖p_t‖|)/√2)^q_f
//!   with q_f = 0.5 (Eq. 10).
//!
//! Inputs are linear RGB in [0, 1] (the decoded sRGB values FLIP specifies). All kernels are
//! applied separably (the chromatic Cz kernel as a weighted sum of two separable Gaussians, which
//! equals the 2D kernel exactly) with clamp-to-edge borders, as NVIDIA's reference code does.

use crate::color::{Col, ColorSpaces, hyab};
use rayon::prelude::*;

/// Default pixels per degree: a 0.7 m wide, 3840-pixel monitor seen from 0.7 m (the FLIP
/// tools' default, ≈ 67.02).
pub fn default_pixels_per_degree() -> f32 {
    pixels_per_degree(0.7, 3840.0, 0.7)
}

/// Pixels per degree of visual angle for a display `width_m` metres wide with
/// `width_px` pixels seen from `distance_m` metres (FLIP paper, Section 3).
pub fn pixels_per_degree(distance_m: f32, width_px: f32, width_m: f32) -> f32 {
    distance_m * (width_px / width_m) * (std::f32::consts::PI / 180.0)
}

const QC: f32 = 0.7;
const QF: f32 = 0.5;
const PC: f32 = 0.4;
const PT: f32 = 0.95;
const GW: f32 = 0.082;

/// Contrast sensitivity parameters (a₁, b₁, a₂, b₂) of Table 1: achromatic, red–green,
/// blue–yellow. b₂ = 1e−5 where a₂ = 0 only avoids a division by zero.
const CSF: [[f32; 4]; 3] = [
    [1.0, 0.0047, 0.0, 1e-5],
    [1.0, 0.0053, 0.0, 1e-5],
    [34.1, 0.04, 13.5, 0.025],
];

/// A single-channel image, row-major.
#[derive(Clone)]
struct Plane {
    w: usize,
    h: usize,
    v: Vec<f32>,
}

impl Plane {
    fn from_fn(w: usize, h: usize, f: impl Fn(usize) -> f32) -> Self {
        Self {
            w,
            h,
            v: (0..w * h).map(f).collect(),
        }
    }

    /// Separable convolution: `kx` along rows then `ky` along columns (odd lengths, centred),
    /// borders clamped to the edge.
    fn convolve(&self, kx: &[f32], ky: &[f32]) -> Plane {
        let (w, h) = (self.w, self.h);
        let (rx, ry) = ((kx.len() / 2) as isize, (ky.len() / 2) as isize);
        let mut tmp = vec![0.0f32; w * h];
        tmp.par_chunks_mut(w).enumerate().for_each(|(y, row)| {
            let src = &self.v[y * w..(y + 1) * w];
            for (x, out) in row.iter_mut().enumerate() {
                let mut s = 0.0;
                for (i, k) in kx.iter().enumerate() {
                    let xx = (x as isize + i as isize - rx).clamp(0, w as isize - 1) as usize;
                    s += k * src[xx];
                }
                *out = s;
            }
        });
        let mut out = vec![0.0f32; w * h];
        out.par_chunks_mut(w).enumerate().for_each(|(y, row)| {
            for (i, k) in ky.iter().enumerate() {
                let yy = (y as isize + i as isize - ry).clamp(0, h as isize - 1) as usize;
                let src = &tmp[yy * w..(yy + 1) * w];
                for (o, s) in row.iter_mut().zip(src) {
                    *o += k * s;
                }
            }
        });
        Plane { w, h, v: out }
    }
}

/// The precomputed kernels and constants for one pixels-per-degree value.
#[derive(Clone, Debug)]
pub struct Flip {
    cs: ColorSpaces,
    /// Per CSF channel: the normalised 1D Gaussians and the weight of each in the 2D kernel.
    csf: [[(Vec<f32>, f32); 2]; 3],
    gauss: Vec<f32>,
    edge: Vec<f32>,
    point: Vec<f32>,
    cmax: f32,
}

fn normalised(v: Vec<f32>) -> Vec<f32> {
    let s: f32 = v.iter().sum();
    v.into_iter().map(|x| x / s).collect()
}

impl Flip {
    /// Builds the filters for viewing conditions of `ppd` pixels per degree.
    pub fn new(ppd: f32) -> Self {
        let cs = ColorSpaces::new();
        // Colour pipeline: one radius for all channels, from the widest CSF.
        let b_max = CSF.iter().flat_map(|p| [p[1], p[3]]).fold(0.0f32, f32::max);
        let r = (3.0 * (b_max / (2.0 * std::f32::consts::PI.powi(2))).sqrt() * ppd).ceil() as i32;
        let pi2 = std::f32::consts::PI.powi(2);
        let csf = CSF.map(|[a1, b1, a2, b2]| {
            let part = |a: f32, b: f32| {
                let e: Vec<f32> = (-r..=r)
                    .map(|i| (-pi2 * (i as f32 / ppd).powi(2) / b).exp())
                    .collect();
                let s: f32 = e.iter().sum();
                // Sum of this part of the 2D kernel over the square: a√(π/b)·s².
                (normalised(e), a * (std::f32::consts::PI / b).sqrt() * s * s)
            };
            let (p1, p2) = (part(a1, b1), part(a2, b2));
            let total = p1.1 + p2.1;
            [(p1.0, p1.1 / total), (p2.0, p2.1 / total)]
        });
        // Feature pipeline.
        let sd = 0.5 * GW * ppd;
        let rf = (3.0 * sd).ceil() as i32;
        let g: Vec<f32> = (-rf..=rf)
            .map(|i| (-((i * i) as f32) / (2.0 * sd * sd)).exp())
            .collect();
        let signed_normalised = |v: Vec<f32>| {
            let pos: f32 = v.iter().filter(|x| **x > 0.0).sum();
            let neg: f32 = -v.iter().filter(|x| **x < 0.0).sum::<f32>();
            v.into_iter()
                .map(|x| if x > 0.0 { x / pos } else { x / neg })
                .collect::<Vec<f32>>()
        };
        let edge = signed_normalised((-rf..=rf).zip(&g).map(|(i, g)| -(i as f32) * g).collect());
        let point = signed_normalised(
            (-rf..=rf)
                .zip(&g)
                .map(|(i, g)| ((i * i) as f32 / (sd * sd) - 1.0) * g)
                .collect(),
        );
        let cmax = hyab(
            cs.rgb_to_hunt_lab([0.0, 1.0, 0.0]),
            cs.rgb_to_hunt_lab([0.0, 0.0, 1.0]),
        )
        .powf(QC);
        Self {
            cs,
            csf,
            gauss: normalised(g),
            edge,
            point,
            cmax,
        }
    }

    /// Per-pixel LDR-FLIP error in [0, 1] of `test` against `reference`, both linear RGB
    /// (values are clamped to [0, 1]) of `width × height` pixels, row-major. An empty map when
    /// either slice does not hold `width × height` colours.
    pub fn error_map(
        &self,
        test: &[Col],
        reference: &[Col],
        width: usize,
        height: usize,
    ) -> Vec<f32> {
        if test.len() != width * height || reference.len() != width * height || test.is_empty() {
            return Vec::new();
        }
        let (hunt_r, feat_r) = self.prepare(reference, width, height);
        let (hunt_t, feat_t) = self.prepare(test, width, height);
        let pccmax = PC * self.cmax;
        (0..width * height)
            .into_par_iter()
            .map(|i| {
                let d = hyab(hunt_r[i], hunt_t[i]).powf(QC);
                let de_c = if d < pccmax {
                    (PT / pccmax) * d
                } else {
                    PT + (d - pccmax) / (self.cmax - pccmax) * (1.0 - PT)
                };
                let de_e = (feat_r[i][0] - feat_t[i][0]).abs();
                let de_p = (feat_r[i][1] - feat_t[i][1]).abs();
                let de_f = (de_e.max(de_p) / std::f32::consts::SQRT_2).powf(QF);
                de_c.powf(1.0 - de_f)
            })
            .collect()
    }

    /// Both pipelines' per-image parts: the filtered Hunt-adjusted Lab colours, and the edge and
    /// point feature magnitudes.
    fn prepare(&self, img: &[Col], w: usize, h: usize) -> (Vec<Col>, Vec<[f32; 2]>) {
        let cs = &self.cs;
        let ycc: Vec<Col> = img
            .iter()
            .map(|c| cs.xyz_to_ycxcz(cs.rgb_to_xyz(c.map(|v| v.clamp(0.0, 1.0)))))
            .collect();
        let filtered: Vec<Plane> = (0..3)
            .map(|ch| {
                let p = Plane::from_fn(w, h, |i| ycc[i][ch]);
                let mut acc = vec![0.0f32; w * h];
                for (k, weight) in &self.csf[ch] {
                    if *weight == 0.0 {
                        continue;
                    }
                    let f = p.convolve(k, k);
                    for (a, v) in acc.iter_mut().zip(&f.v) {
                        *a += weight * v;
                    }
                }
                Plane { w, h, v: acc }
            })
            .collect();
        let hunt: Vec<Col> = (0..w * h)
            .map(|i| {
                let c = [filtered[0].v[i], filtered[1].v[i], filtered[2].v[i]];
                let rgb = cs.xyz_to_rgb(cs.ycxcz_to_xyz(c)).map(|v| v.clamp(0.0, 1.0));
                cs.rgb_to_hunt_lab(rgb)
            })
            .collect();
        let y = Plane::from_fn(w, h, |i| (ycc[i][0] + 16.0) / 116.0);
        let ex = y.convolve(&self.edge, &self.gauss);
        let ey = y.convolve(&self.gauss, &self.edge);
        let px = y.convolve(&self.point, &self.gauss);
        let py = y.convolve(&self.gauss, &self.point);
        let feat = (0..w * h)
            .map(|i| [ex.v[i].hypot(ey.v[i]), px.v[i].hypot(py.v[i])])
            .collect();
        (hunt, feat)
    }
}
