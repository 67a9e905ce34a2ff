//! Mitsuba 3's `sunsky` emitter (RGB variants): the Hošek–Wilkie sky dome (Hošek and Wilkie,
//! "An Analytic Model for Full Spectral Sky-Dome Radiance", SIGGRAPH 2012) plus a sun disc
//! (Hošek and Wilkie, "Adding a Solar-Radiance Function to the Hošek-Wilkie Skylight Model",
//! IEEE CG&A 2013), as Mitsuba 3.9 evaluates them (`sunsky.cpp`, `render/sunsky.h`).
//!
//! **Frame.** Local +z is up; a local direction has polar angle θ from +z and azimuth
//! φ = atan2(y, x). `to_world` rotates local directions into the world. The sun's direction
//! `s` (unit, local) has polar angle θ_s and elevation η = π/2 − θ_s; γ is the angle between
//! the viewing direction and `s`. Nothing is emitted below the horizon (cos θ < 0), and nothing
//! at all when the sun is below it (θ_s > π/2).
//!
//! **Sky** (paper, eq. 9 with the paper's coefficient letters, per RGB channel):
//! `L = sky_scale · k_Y · (1 + A·exp(B/(cos θ + 0.01))) · (C + D·exp(E·γ) + F·cos²γ +
//! G·χ(H, γ) + I·√cos θ) · L_M`, with `χ(H, γ) = (1 + cos²γ)/(1 + H² − 2H·cos γ)^{3/2}` and
//! `k_Y = 1/106.75…` (Mitsuba's `MI_CIE_Y_NORMALIZATION`, applied to the RGB datasets). The nine
//! coefficients A…I and the mean radiance L_M come from the RGB datasets: linear in
//! turbidity between the ten tabulated levels 1…10, linear in ground albedo (per channel)
//! between albedo 0 and 1, and a quintic Bézier over the six control points in
//! `x = (2η/π)^{1/3}` (paper, §5).
//!
//! **Sun** (`complex_sun = false`, Mitsuba's default): a disc of half-angle α (half of
//! `sun_aperture`, default 0.5358°) of constant radiance `E/Ω(α)` inside it, where
//! `Ω(α) = 2π(1 − cos α)` and E is the tabulated spectral solar irradiance (Mitsuba's
//! `sampling_data.bin`: 10 turbidities × elevations 2°, 5°, …, 89°, linear in both) turned
//! into RGB as Mitsuba's `spectrum_to_srgb` does (the mean over the 11 wavelengths 320…720 nm of
//! the CIE 1931 → linear sRGB response times the value, times k_Y) and multiplied by Mitsuba's
//! `SPEC_TO_RGB_SUN_CONV = 467.069280386` and `sun_scale`. Keeping E fixed, a wider aperture
//! makes the disc dimmer (the disc is the cone `s·d ≥ cos α` with cos α in f32, as Mitsuba
//! tests it; see [`disc_one_minus_cos`]). With `complex_sun = true` the disc has the 2013 model's radiance
//! with limb darkening baked into the RGB dataset: on segment `p = ⌊(2η_v/π)^{1/3}·45⌋` of the
//! viewing elevation η_v, `L_c = Σ_k Σ_j x^k · cos^j ψ · D[p][c][k][j]` with `x = η_v −
//! (π/2)(p/45)³` and `cos ψ = √(1 − sin²γ / sin²α)`, times the same `k_Y · 467.07 · sun_scale`
//! and the area ratio `(1 − cos α₀)/(1 − cos α)` of the default aperture α₀ to α.
//!
//! **Sampling** (ours; Mitsuba uses a fitted analytic mixture instead, and both are unbiased
//! for the same integral). With probability `w_sky` (the sky's share of the luminance of
//! ∫ L dω, the sun's share taken as `L_sun · Ω(α)`), the sky: a piecewise-constant 2D
//! distribution ([`Distribution2D`]) over `(φ/2π, cos θ)` on the upper hemisphere, 128 × 64
//! cells weighted by the mean luminance of five points of the cell (plus a floor of 10⁻³ of
//! the mean so every direction above the horizon can be drawn); as `dω = dφ d(cos θ)` its
//! solid-angle density is `p(u, v)·cells/2π`. Otherwise the sun: a uniform direction in the
//! cone of half-angle α around `s`, density `1/Ω(α)`. The density of a direction is the
//! mixture of both. Whether a direction lies in the disc is decided by the chord,
//! `|d − s|²/2 ≤ 1 − cos α`, which keeps its precision in f32 for the tiny disc, and the same
//! test serves evaluation and density.
//!
//! **Power** (for choosing emitters): `πR²` times the sky's ∫ L dω (the cells' quadrature)
//! plus the sun's `L_sun·Ω(α)`; emission samples carry their exact weights whatever it is.
//!
//! **Sun position from date and place** ([`sun_direction_from_time`]): Blanco-Muriel et al.,
//! "Computing the Solar Vector", Solar Energy 70(5), 2001, the formulas and constants that
//! Mitsuba 3 uses (including its azimuth convention, φ = azimuth − π, and its parallax term),
//! in f32 arithmetic as Mitsuba's RGB variants compute them.
//!
//! The datasets are Hošek and Wilkie's (3-clause BSD, `crates/render/data/SUNSKY_LICENSE`),
//! extracted from Mitsuba 3's `data/sunsky/` by `scripts/sunsky_data.py`.

use super::distribution2d::Distribution2D;
use super::{DirectSample, EmissionSample, SceneSphere};
use crate::math::{Frame, Mat3, Mat4, Rgb, Vec2, Vec3, luminance};
use std::f32::consts::PI;
use std::sync::OnceLock;

/// Mitsuba's `MI_CIE_Y_NORMALIZATION`.
const CIE_Y_NORMALIZATION: f64 = 1.0 / 106.750_259_399_414_06;
/// Mitsuba's `SPEC_TO_RGB_SUN_CONV`.
const SPEC_TO_RGB_SUN_CONV: f64 = 467.069_280_386;
/// Half-angle of the default sun disc (0.5358°/2), Mitsuba's `SUN_HALF_APERTURE`.
const DEFAULT_HALF_APERTURE: f64 = std::f64::consts::PI * (0.5 * 0.5358) / 180.0;
/// Grid of the sky's sampling distribution: φ cells × cos θ cells.
const SKY_NX: usize = 128;
const SKY_NY: usize = 64;

/// The RGB datasets (see `scripts/sunsky_data.py` for the layout).
struct Datasets {
    /// [turbidity 10][albedo 2][control 6][channel 3][parameter 9]
    sky_params: Vec<f32>,
    /// [turbidity 10][albedo 2][control 6][channel 3]
    sky_rad: Vec<f32>,
    /// [turbidity 10][segment 45][channel 3][polynomial 4][limb darkening 6]
    sun_rad: Vec<f32>,
    /// [turbidity 10][elevation 30][wavelength 11]
    sun_irradiance: Vec<f32>,
    /// [wavelength 11][channel 3]
    srgb_response: Vec<f32>,
}

fn datasets() -> &'static Datasets {
    static DATA: OnceLock<Datasets> = OnceLock::new();
    DATA.get_or_init(|| {
        let bytes: &[u8] = include_bytes!("../../data/sunsky_rgb.bin");
        assert!(
            &bytes[..8] == b"MLSUNSKY",
            "corrupt embedded sunsky dataset"
        );
        let u32_at = |o: usize| u32::from_le_bytes(bytes[o..o + 4].try_into().unwrap()) as usize;
        let mut pos = 16;
        let mut blocks = Vec::new();
        for _ in 0..u32_at(12) {
            let n = u32_at(pos);
            pos += 4;
            let block: Vec<f32> = bytes[pos..pos + 4 * n]
                .chunks_exact(4)
                .map(|c| f32::from_le_bytes(c.try_into().unwrap()))
                .collect();
            pos += 4 * n;
            blocks.push(block);
        }
        let sizes = [3240, 360, 32400, 3300, 33];
        assert!(
            blocks.len() == 5 && blocks.iter().zip(sizes).all(|(b, n)| b.len() == n),
            "corrupt embedded sunsky dataset"
        );
        let mut it = blocks.into_iter();
        Datasets {
            sky_params: it.next().unwrap(),
            sky_rad: it.next().unwrap(),
            sun_rad: it.next().unwrap(),
            sun_irradiance: it.next().unwrap(),
            srgb_response: it.next().unwrap(),
        }
    })
}

/// Linear interpolation weights of a continuous index `t` in `[0, n − 1]`: (lower, upper, f).
fn lerp_index(t: f64, n: usize) -> (usize, usize, f64) {
    let t = t.clamp(0.0, (n - 1) as f64);
    let i = (t.floor() as usize).min(n - 1);
    let j = (i + 1).min(n - 1);
    (i, j, t - i as f64)
}

/// 1 − cos α of the sun disc of half-angle `half`, with cos α rounded to f32 first: Mitsuba
/// tests `s·d ≥ cos α` with the f32 cosine, so its disc, whose radiance is `E/Ω`, is the cone
/// of that cosine (for the default α, 0.2% wider than the exact one).
fn disc_one_minus_cos(half: f64) -> f64 {
    1.0 - (half.cos() as f32) as f64
}

/// The parameters of a `sunsky` emitter, with Mitsuba's names (angles in degrees).
#[derive(Clone, Copy, Debug)]
pub struct SunskyParams {
    /// Unit direction towards the sun in world space.
    pub sun_direction: Vec3,
    /// Atmospheric turbidity in [1, 10] (default 3).
    pub turbidity: f32,
    /// Ground albedo per channel in [0, 1] (default 0.3).
    pub albedo: Rgb,
    /// Multiplier of the sun's radiance (default 1).
    pub sun_scale: f32,
    /// Multiplier of the sky's radiance (default 1).
    pub sky_scale: f32,
    /// Full aperture angle of the sun disc in degrees, in (0, 180) (default 0.5358).
    pub sun_aperture: f32,
    /// Limb-darkened sun (default false).
    pub complex_sun: bool,
    /// Emitter → world transform.
    pub to_world: Mat4,
}

impl Default for SunskyParams {
    fn default() -> Self {
        Self {
            sun_direction: Vec3::Z,
            turbidity: 3.0,
            albedo: Rgb::splat(0.3),
            sun_scale: 1.0,
            sky_scale: 1.0,
            sun_aperture: 0.5358,
            complex_sun: false,
            to_world: Mat4::IDENTITY,
        }
    }
}

/// Date, time and place for [`sun_direction_from_time`] (Mitsuba's names and defaults: Tokyo,
/// 10 July 2010, 15:00 local time).
#[derive(Clone, Copy, Debug)]
pub struct DateTimePlace {
    /// Degrees north.
    pub latitude: f32,
    /// Degrees east.
    pub longitude: f32,
    /// Hours ahead of UTC.
    pub timezone: f32,
    pub year: i32,
    pub month: i32,
    pub day: i32,
    pub hour: f32,
    pub minute: f32,
    pub second: f32,
}

impl Default for DateTimePlace {
    fn default() -> Self {
        Self {
            latitude: 35.6894,
            longitude: 139.6917,
            timezone: 9.0,
            year: 2010,
            month: 7,
            day: 10,
            hour: 15.0,
            minute: 0.0,
            second: 0.0,
        }
    }
}

/// The sun's direction in the emitter's local frame (+z up) at the given date, time and place:
/// Blanco-Muriel et al. 2001 with Mitsuba 3's constants and conventions (see the module doc).
// The paper's constants are kept as published; f32 rounds them as Mitsuba's f32 literals do.
#[allow(clippy::excessive_precision)]
pub fn sun_direction_from_time(t: &DateTimePlace) -> Vec3 {
    // Elapsed days since JD 2451545.0 (noon, 1 January 2000 UT); integer part as the paper's
    // Julian day formula (truncating division), the rest in f32 as Mitsuba computes it.
    let dec_hours = t.hour - t.timezone + (t.minute + t.second / 60.0) / 60.0;
    let aux1 = (t.month - 14) / 12;
    let aux2 = (1461 * (t.year + 4800 + aux1)) / 4 + (367 * (t.month - 2 - 12 * aux1)) / 12
        - (3 * ((t.year + 4900 + aux1) / 100)) / 4
        + t.day
        - 32075;
    let julian = aux2 as f32 - 0.5 + dec_hours / 24.0;
    let n = julian - 2_451_545.0;

    // Ecliptic coordinates.
    let omega = 2.1429f32 - 0.001_039_459_4 * n;
    let mean_longitude = 4.895_063f32 + 0.017_202_791_698 * n;
    let anomaly = 6.240_06f32 + 0.017_201_969_9 * n;
    let ecl_longitude =
        mean_longitude + 0.033_416_07 * anomaly.sin() + 0.000_348_94 * (2.0 * anomaly).sin()
            - 0.000_113_4
            - 0.000_020_3 * omega.sin();
    let ecl_obliquity = 0.409_092_8f32 - 6.2140e-9 * n + 0.000_039_6 * omega.cos();

    // Celestial coordinates.
    let sin_l = ecl_longitude.sin();
    let mut right_ascension = (ecl_obliquity.cos() * sin_l).atan2(ecl_longitude.cos());
    if right_ascension < 0.0 {
        right_ascension += 2.0 * PI;
    }
    let declination = (ecl_obliquity.sin() * sin_l).asin();

    // Local coordinates: zenith angle and azimuth.
    let gmst = 6.697_424_3f32 + 0.065_709_83 * n + dec_hours;
    let lmst = (gmst * 15.0 + t.longitude).to_radians();
    let lat = t.latitude.to_radians();
    let hour_angle = lmst - right_ascension;
    let zenith = (lat.cos() * hour_angle.cos() * declination.cos() + declination.sin() * lat.sin())
        .clamp(-1.0, 1.0)
        .acos();
    let mut azimuth =
        (-hour_angle.sin()).atan2(declination.tan() * lat.cos() - lat.sin() * hour_angle.cos());
    if azimuth < 0.0 {
        azimuth += 2.0 * PI;
    }
    // Parallax: Earth's mean radius over the astronomical unit (km).
    let zenith = zenith + (6371.01f32 / 149_597_890.0) * zenith.sin();
    let phi = azimuth - PI;
    let (st, ct) = zenith.sin_cos();
    Vec3::new(st * phi.cos(), st * phi.sin(), ct)
}

/// The sun-and-sky environment.
#[derive(Clone, Debug)]
pub struct SunskyEmitter {
    /// Local → world rotation (linear part of `to_world`).
    pub to_world: Mat3,
    /// World → local.
    pub to_local: Mat3,
    /// Unit direction towards the sun, local frame.
    sun: Vec3,
    /// Whether the sun is above the horizon (otherwise nothing is emitted).
    sun_up: bool,
    /// Sky coefficients A…I per channel (index order A, B, C, D, E, F, G, I, H as stored).
    sky_params: [[f32; 9]; 3],
    /// Sky mean radiance L_M per channel, times `sky_scale · k_Y`.
    sky_rad: [f32; 3],
    /// 1 − cos α of the disc, and sin² α.
    one_minus_cos: f32,
    sin2_aperture: f32,
    /// Radiance of the uniform disc (sun_scale included).
    sun_radiance: Rgb,
    /// Limb-darkened sun: the turbidity-interpolated [segment 45][channel 3][4][6] table, and
    /// its factor `k_Y · 467.07 · sun_scale · area ratio`.
    complex_sun: Option<(Vec<f32>, f32)>,
    sky_distribution: Option<Distribution2D>,
    /// ∫ L_sky dω over the upper hemisphere (cell quadrature).
    sky_integral: Rgb,
    /// Probability of sampling the sky rather than the sun.
    sky_weight: f32,
    /// The scene's bounding sphere (set when the scene is compiled).
    pub sphere: SceneSphere,
}

impl SunskyEmitter {
    /// Builds the emitter. Fails on parameters outside Mitsuba's ranges.
    pub fn new(p: &SunskyParams) -> Result<Self, String> {
        if !(p.turbidity >= 1.0 && p.turbidity <= 10.0) {
            return Err(format!(
                "'turbidity' must be in [1, 10], not {}",
                p.turbidity
            ));
        }
        if !(p.albedo.is_finite() && p.albedo.min_element() >= 0.0 && p.albedo.max_element() <= 1.0)
        {
            return Err("'albedo' must be in [0, 1] in every channel".into());
        }
        if !(p.sun_scale.is_finite() && p.sun_scale >= 0.0) {
            return Err("'sun_scale' must be finite and non-negative".into());
        }
        if !(p.sky_scale.is_finite() && p.sky_scale >= 0.0) {
            return Err("'sky_scale' must be finite and non-negative".into());
        }
        if !(p.sun_aperture > 0.0 && p.sun_aperture < 180.0) {
            return Err("'sun_aperture' must be in (0, 180) degrees".into());
        }
        let lin = Mat3::from_mat4(p.to_world);
        let inv = lin.inverse();
        let (to_world, to_local) = if inv.is_finite() {
            (lin, inv)
        } else {
            (Mat3::IDENTITY, Mat3::IDENTITY)
        };
        let sun = (to_local * p.sun_direction).normalize_or_zero();
        if !(sun.is_finite() && sun != Vec3::ZERO) {
            return Err("'sun_direction' must be a finite non-zero vector".into());
        }
        let data = datasets();
        let sun_theta = (sun.z as f64).clamp(-1.0, 1.0).acos();
        let eta = std::f64::consts::FRAC_PI_2 - sun_theta;
        let turb = lerp_index(p.turbidity as f64 - 1.0, 10);
        let albedo = [p.albedo.x as f64, p.albedo.y as f64, p.albedo.z as f64];

        // Sky: turbidity (linear), albedo (linear, per channel), Bézier in x = (2η/π)^{1/3}.
        let x = (2.0 * eta / std::f64::consts::PI)
            .max(0.0)
            .cbrt()
            .min(1.0 - 1e-7);
        let bezier = |i: usize| -> f64 {
            const BINOMIAL: [f64; 6] = [1.0, 5.0, 10.0, 10.0, 5.0, 1.0];
            BINOMIAL[i] * x.powi(i as i32) * (1.0 - x).powi(5 - i as i32)
        };
        // Value of a [10][2][6][3][m] table at (turbidity, albedo, η) for channel c, entry k.
        let sky_value = |table: &[f32], m: usize, c: usize, k: usize| -> f64 {
            let at = |t: usize, a: usize, ctrl: usize| {
                table[(((t * 2 + a) * 6 + ctrl) * 3 + c) * m + k] as f64
            };
            (0..6)
                .map(|ctrl| {
                    let by_albedo =
                        |a| at(turb.0, a, ctrl) * (1.0 - turb.2) + at(turb.1, a, ctrl) * turb.2;
                    bezier(ctrl) * (by_albedo(0) * (1.0 - albedo[c]) + by_albedo(1) * albedo[c])
                })
                .sum()
        };
        let mut sky_params = [[0.0f32; 9]; 3];
        let mut sky_rad = [0.0f32; 3];
        for c in 0..3 {
            for (k, v) in sky_params[c].iter_mut().enumerate() {
                *v = sky_value(&data.sky_params, 9, c, k) as f32;
            }
            sky_rad[c] = (sky_value(&data.sky_rad, 1, c, 0)
                * p.sky_scale as f64
                * CIE_Y_NORMALIZATION) as f32;
        }

        // Sun disc.
        let half = (p.sun_aperture as f64 * 0.5).to_radians();
        let one_minus_cos = disc_one_minus_cos(half);
        let solid_angle = 2.0 * std::f64::consts::PI * one_minus_cos;
        let elev = lerp_index((eta.to_degrees() - 2.0) / 3.0, 30);
        let mut irradiance = [0.0f64; 3];
        for w in 0..11 {
            let e = |t: usize| {
                let at = |el: usize| data.sun_irradiance[(t * 30 + el) * 11 + w] as f64;
                at(elev.0) * (1.0 - elev.2) + at(elev.1) * elev.2
            };
            let e = e(turb.0) * (1.0 - turb.2) + e(turb.1) * turb.2;
            for (c, v) in irradiance.iter_mut().enumerate() {
                *v += data.srgb_response[w * 3 + c] as f64 * e / 11.0 * CIE_Y_NORMALIZATION;
            }
        }
        let k_sun = SPEC_TO_RGB_SUN_CONV * p.sun_scale as f64;
        let sun_radiance = Rgb::new(
            (irradiance[0] * k_sun / solid_angle) as f32,
            (irradiance[1] * k_sun / solid_angle) as f32,
            (irradiance[2] * k_sun / solid_angle) as f32,
        );
        let complex_sun = p.complex_sun.then(|| {
            let n = 45 * 72;
            let table: Vec<f32> = (0..n)
                .map(|i| {
                    let a = data.sun_rad[turb.0 * n + i] as f64;
                    let b = data.sun_rad[turb.1 * n + i] as f64;
                    (a * (1.0 - turb.2) + b * turb.2) as f32
                })
                .collect();
            let area_ratio = disc_one_minus_cos(DEFAULT_HALF_APERTURE) / one_minus_cos;
            (table, (CIE_Y_NORMALIZATION * k_sun * area_ratio) as f32)
        });

        let mut e = Self {
            to_world,
            to_local,
            sun,
            sun_up: sun.z >= 0.0,
            sky_params,
            sky_rad,
            one_minus_cos: one_minus_cos as f32,
            sin2_aperture: half.sin().powi(2) as f32,
            sun_radiance,
            complex_sun,
            sky_distribution: None,
            sky_integral: Rgb::ZERO,
            sky_weight: 0.0,
            sphere: SceneSphere::default(),
        };
        e.build_sampling(solid_angle as f32);
        Ok(e)
    }

    fn build_sampling(&mut self, sun_solid_angle: f32) {
        if !self.sun_up {
            return;
        }
        let mut weights = Vec::with_capacity(SKY_NX * SKY_NY);
        let mut integral = [0.0f64; 3];
        let cell = 2.0 * std::f64::consts::PI / (SKY_NX * SKY_NY) as f64;
        for j in 0..SKY_NY {
            for i in 0..SKY_NX {
                let mut lum = 0.0f64;
                for (du, dv) in [(0.5, 0.5), (0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)] {
                    let uv = Vec2::new(
                        (i as f32 + du) / SKY_NX as f32,
                        (j as f32 + dv) / SKY_NY as f32,
                    );
                    let l = self.sky(Self::uv_to_local(uv));
                    lum += luminance(l).max(0.0) as f64 / 5.0;
                    if (du, dv) == (0.5, 0.5) {
                        for (k, v) in integral.iter_mut().enumerate() {
                            *v += l[k] as f64 * cell;
                        }
                    }
                }
                weights.push(lum as f32);
            }
        }
        let mean = weights.iter().map(|&w| w as f64).sum::<f64>() / weights.len() as f64;
        for w in &mut weights {
            *w = (*w as f64 + 1e-3 * mean) as f32;
        }
        self.sky_distribution = Distribution2D::new(&weights, SKY_NX, SKY_NY);
        self.sky_integral = Rgb::new(integral[0] as f32, integral[1] as f32, integral[2] as f32);
        let sky = luminance(self.sky_integral).max(0.0);
        let sun = luminance(self.sun_radiance).max(0.0) * sun_solid_angle;
        self.sky_weight = if self.sky_distribution.is_none() || !(sky > 0.0) {
            0.0
        } else {
            sky / (sky + sun)
        };
    }

    /// Local direction of sky-grid coordinates `uv` = (φ/2π, cos θ).
    fn uv_to_local(uv: Vec2) -> Vec3 {
        let z = uv.y.clamp(0.0, 1.0);
        let r = (1.0 - z * z).max(0.0).sqrt();
        let (s, c) = (uv.x * 2.0 * PI).sin_cos();
        Vec3::new(r * c, r * s, z)
    }

    /// The local direction towards the sun.
    pub fn sun_direction_local(&self) -> Vec3 {
        self.sun
    }

    /// ∫ L_sky dω over the upper hemisphere (quadrature on the sampling grid).
    pub fn sky_integral(&self) -> Rgb {
        self.sky_integral
    }

    /// Sky radiance (scale included) towards local unit direction `v`, zero below the horizon.
    fn sky(&self, v: Vec3) -> Rgb {
        let cos_theta = v.z;
        if !(cos_theta >= 0.0) || self.sky_rad == [0.0; 3] {
            return Rgb::ZERO;
        }
        let cos_gamma = v.dot(self.sun).clamp(-1.0, 1.0);
        let gamma = cos_gamma.acos();
        let cg2 = cos_gamma * cos_gamma;
        let mut out = [0.0f32; 3];
        for (c, o) in out.iter_mut().enumerate() {
            // Stored order: A, B, C, D, E, F, G, I, H (the zenith weight before the Mie
            // anisotropy), as in Hošek and Wilkie's reference implementation.
            let [a, b, cc, d, e, f, g, i, h] = self.sky_params[c];
            let chi = (1.0 + cg2) / (1.0 + h * h - 2.0 * h * cos_gamma).powf(1.5);
            let c1 = 1.0 + a * (b / (cos_theta + 0.01)).exp();
            let c2 = cc + d * (e * gamma).exp() + f * cg2 + g * chi + i * cos_theta.max(0.0).sqrt();
            *o = c1 * c2 * self.sky_rad[c];
        }
        Rgb::new(out[0], out[1], out[2])
    }

    /// 1 − cos γ between local unit direction `v` and the sun, from the chord.
    fn one_minus_cos_gamma(&self, v: Vec3) -> f32 {
        0.5 * (v - self.sun).length_squared()
    }

    fn in_sun(&self, v: Vec3) -> bool {
        self.one_minus_cos_gamma(v) <= self.one_minus_cos
    }

    /// Sun radiance towards local unit direction `v` (zero outside the disc).
    fn sun_at(&self, v: Vec3) -> Rgb {
        if !self.in_sun(v) {
            return Rgb::ZERO;
        }
        let Some((table, factor)) = &self.complex_sun else {
            return self.sun_radiance;
        };
        let elevation = std::f32::consts::FRAC_PI_2 - v.z.clamp(-1.0, 1.0).acos();
        let pos = (((2.0 * elevation / PI).max(0.0).cbrt() * 45.0) as usize).min(44);
        let x = elevation - 0.5 * PI * (pos as f32 / 45.0).powi(3);
        // sin²γ = (1 − cos γ)(1 + cos γ).
        let omc = self.one_minus_cos_gamma(v);
        let sin2_gamma = omc * (2.0 - omc);
        let cos_psi = (1.0 - sin2_gamma / self.sin2_aperture).max(0.0).sqrt();
        let mut out = [0.0f32; 3];
        for (c, o) in out.iter_mut().enumerate() {
            let base = pos * 72 + c * 24;
            let mut xk = 1.0;
            for k in 0..4 {
                let mut psi_j = 1.0;
                for j in 0..6 {
                    *o += xk * psi_j * table[base + k * 6 + j];
                    psi_j *= cos_psi;
                }
                xk *= x;
            }
        }
        Rgb::new(out[0], out[1], out[2]) * *factor
    }

    fn eval_local(&self, v: Vec3) -> Rgb {
        if !self.sun_up || !(v.z >= 0.0) {
            return Rgb::ZERO;
        }
        self.sky(v) + self.sun_at(v)
    }

    /// Radiance arriving from world direction `dir` (pointing towards the sky).
    pub fn eval(&self, dir: Vec3) -> Rgb {
        self.eval_local((self.to_local * dir).normalize_or_zero())
    }

    fn pdf_local(&self, v: Vec3) -> f32 {
        if !self.sun_up || !(v.z >= 0.0) {
            return 0.0;
        }
        let mut pdf = 0.0;
        if let Some(d) = &self.sky_distribution {
            let mut u = v.y.atan2(v.x) / (2.0 * PI);
            u -= u.floor();
            let g = Vec2::new(u * SKY_NX as f32, v.z.clamp(0.0, 1.0) * SKY_NY as f32);
            pdf += self.sky_weight * d.pdf(g) * (SKY_NX * SKY_NY) as f32 / (2.0 * PI);
        }
        if self.in_sun(v) {
            pdf += (1.0 - self.sky_weight) / (2.0 * PI * self.one_minus_cos);
        }
        pdf
    }

    /// Solid-angle density of [`Self::sample_direct`] for world direction `dir`.
    pub fn pdf_direct(&self, dir: Vec3) -> f32 {
        self.pdf_local((self.to_local * dir).normalize_or_zero())
    }

    /// A world direction towards the sky with its radiance and solid-angle density.
    fn sample_dir(&self, u: Vec2) -> Option<(Vec3, Rgb, f32)> {
        if !self.sun_up || !(self.sky_weight > 0.0 || self.sun_radiance.max_element() > 0.0) {
            return None;
        }
        let local = if u.x < self.sky_weight {
            let d = self.sky_distribution.as_ref()?;
            let ux = (u.x / self.sky_weight).min(1.0 - f32::EPSILON);
            let (g, _) = d.sample(Vec2::new(ux, u.y));
            Self::uv_to_local(Vec2::new(g.x / SKY_NX as f32, g.y / SKY_NY as f32))
        } else {
            // Uniform in the cone around the sun, from 1 − cos θ directly for precision.
            let ux = ((u.x - self.sky_weight) / (1.0 - self.sky_weight)).clamp(0.0, 1.0);
            let omc = ux * self.one_minus_cos;
            let sin_t = (omc * (2.0 - omc)).max(0.0).sqrt();
            let (s, c) = (u.y * 2.0 * PI).sin_cos();
            Frame::from_normal(self.sun).to_world(Vec3::new(sin_t * c, sin_t * s, 1.0 - omc))
        };
        let local = local.normalize_or_zero();
        let pdf = self.pdf_local(local);
        let radiance = self.eval_local(local);
        let dir = (self.to_world * local).normalize_or_zero();
        if !(pdf > 0.0) || !pdf.is_finite() || dir == Vec3::ZERO || !radiance.is_finite() {
            return None;
        }
        Some((dir, radiance, pdf))
    }

    /// Direct-light sample (sky grid or sun cone, see the module doc); weight `L/pdf`.
    pub fn sample_direct(&self, u: Vec2) -> Option<DirectSample> {
        let (dir, radiance, pdf) = self.sample_dir(u)?;
        Some(DirectSample::infinite(dir, radiance, pdf))
    }

    /// An emitted ray entering the scene through the bounding disc; weight `L·πR²/pdf_dir`.
    pub fn sample_emission(&self, u_pos: Vec2, u_dir: Vec2) -> Option<EmissionSample> {
        let (towards_light, radiance, pdf) = self.sample_dir(u_dir)?;
        Some(self.sphere.emission(towards_light, radiance, pdf, u_pos))
    }

    /// Power through the bounding disc: πR²·(∫ L_sky dω + L_sun·Ω(α)).
    pub fn power(&self) -> Rgb {
        if !self.sun_up {
            return Rgb::ZERO;
        }
        let sun = self.sun_radiance * (2.0 * PI * self.one_minus_cos);
        (self.sky_integral + sun) * self.sphere.disc_area()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dataset_parses() {
        let d = datasets();
        assert!(d.sky_params.iter().all(|v| v.is_finite()));
        // 320 nm lies below the CIE tables' 360 nm: no response.
        assert_eq!(&d.srgb_response[..3], &[0.0, 0.0, 0.0]);
    }
}
