//! The film: size, reconstruction filter, and the accumulated image.
//!
//! Pixel values are filtered with Mitsuba's reconstruction filters (box, tent, gaussian,
//! mitchell, lanczos, with Mitsuba's default radii). Instead of splatting each sample into
//! several pixels and dividing by the summed weights, as Mitsuba does, every sample's film
//! position is drawn from the filter itself around the pixel centre (filter importance sampling,
//! as pbrt-v4 does), so each sample of a non-negative filter has weight 1. Both estimate the same
//! filtered value `∫ w(x) L(x) dx / ∫ w` (over the part of the footprint inside the film), and
//! each pixel is computed independently, which keeps renders deterministic under any thread
//! count.
//!
//! The Mitchell–Netravali cubic and the Lanczos windowed sinc have negative lobes. Their film
//! positions are drawn per axis from a density p proportional to |w|, tabulated as piecewise
//! constant over cells of 1/64 pixel (cell masses ∫|w| by Gauss–Legendre quadrature), and each
//! sample carries the signed weight w(x) / (W · p(x)) with W = ∫ w over the film-clipped
//! footprint: its expectation is exactly `∫ w L / W`, what Mitsuba's weighted splatting
//! converges to. Inside a cell p differs from |w|/∫|w| by O(cell²), so the weight is
//! sign(w) · ∫|w| / W up to that. As in Mitsuba (whose film divides by the summed weights and
//! clamps nothing), a pixel may come out negative next to a bright edge; nothing clamps it.

use crate::math::{Rgb, Vec2};
use std::cell::Cell;
use std::sync::{Mutex, OnceLock};

/// A separable reconstruction filter; radii in pixels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ReconstructionFilter {
    /// Uniform over [−radius, radius]² (Mitsuba default radius 0.5).
    Box { radius: f32 },
    /// 1 − |x|/radius per axis (Mitsuba default radius 1).
    Tent { radius: f32 },
    /// exp(−x²/2σ²) − exp(−r²/2σ²) per axis, clipped at r (Mitsuba: σ = 0.5, r = 4σ).
    Gaussian { stddev: f32, radius: f32 },
    /// The Mitchell–Netravali cubic (Mitchell & Netravali 1988, eq. 8) with parameters B and C
    /// (Mitsuba: B = C = 1/3), support [−2, 2] pixels as in Mitsuba 3; negative lobes for
    /// most (B, C).
    Mitchell { b: f32, c: f32 },
    /// The Lanczos windowed sinc sinc(x) · sinc(x / a), a = `lobes` (Mitsuba: 3), support
    /// [−a, a] pixels.
    Lanczos { lobes: u32 },
}

impl Default for ReconstructionFilter {
    /// Mitsuba 3's default film filter is the Gaussian.
    fn default() -> Self {
        ReconstructionFilter::Gaussian {
            stddev: 0.5,
            radius: 2.0,
        }
    }
}

impl ReconstructionFilter {
    /// Unnormalised 1D weight at offset `x` (pixels).
    pub fn eval_1d(&self, x: f32) -> f32 {
        match *self {
            ReconstructionFilter::Box { radius } => {
                if x.abs() <= radius {
                    1.0
                } else {
                    0.0
                }
            }
            ReconstructionFilter::Tent { radius } => (1.0 - x.abs() / radius).max(0.0),
            ReconstructionFilter::Gaussian { stddev, radius } => {
                let a = -1.0 / (2.0 * stddev * stddev);
                if x.abs() > radius {
                    0.0
                } else {
                    ((a * x * x).exp() - (a * radius * radius).exp()).max(0.0)
                }
            }
            ReconstructionFilter::Mitchell { b, c } => {
                // Mitchell & Netravali's piecewise cubic k(x), 6k(x) in Horner form.
                let x = x.abs();
                let (x2, x3) = (x * x, x * x * x);
                let v = if x < 1.0 {
                    (12.0 - 9.0 * b - 6.0 * c) * x3
                        + (-18.0 + 12.0 * b + 6.0 * c) * x2
                        + (6.0 - 2.0 * b)
                } else if x < 2.0 {
                    (-b - 6.0 * c) * x3
                        + (6.0 * b + 30.0 * c) * x2
                        + (-12.0 * b - 48.0 * c) * x
                        + (8.0 * b + 24.0 * c)
                } else {
                    0.0
                };
                v / 6.0
            }
            ReconstructionFilter::Lanczos { lobes } => {
                let (x, a) = (x.abs(), lobes as f32);
                if x < f32::EPSILON {
                    1.0
                } else if x > a {
                    0.0
                } else {
                    let x1 = std::f32::consts::PI * x;
                    let x2 = x1 / a;
                    x1.sin() * x2.sin() / (x1 * x2)
                }
            }
        }
    }

    /// Whether the filter has negative lobes, so that its samples carry signed weights drawn
    /// from the tabulated |w| ([`sample_film`](Self::sample_film)).
    pub fn is_signed(&self) -> bool {
        matches!(
            self,
            ReconstructionFilter::Mitchell { .. } | ReconstructionFilter::Lanczos { .. }
        )
    }

    /// The |w| table of a signed filter.
    fn table(&self) -> Option<&'static AbsTable> {
        self.is_signed().then(|| AbsTable::of(*self))
    }

    /// The unnormalised density film positions are drawn with along one axis at offset `x`:
    /// the filter itself when it is non-negative, the tabulated |w| (piecewise constant)
    /// otherwise. It integrates to [`integral_1d`](Self::integral_1d).
    pub fn sampling_weight_1d(&self, x: f32) -> f32 {
        match self.table() {
            None => self.eval_1d(x),
            Some(t) => t.cell_density(x as f64) as f32,
        }
    }

    /// Half-width of the filter's support in pixels.
    pub fn radius(&self) -> f32 {
        match *self {
            ReconstructionFilter::Box { radius }
            | ReconstructionFilter::Tent { radius }
            | ReconstructionFilter::Gaussian { radius, .. } => radius,
            ReconstructionFilter::Mitchell { .. } => 2.0,
            ReconstructionFilter::Lanczos { lobes } => lobes as f32,
        }
    }

    /// Cumulative distribution of the normalised 1D sampling density
    /// ([`sampling_weight_1d`](Self::sampling_weight_1d)) at offset `x`.
    pub fn cdf_1d(&self, x: f64) -> f64 {
        if let Some(t) = self.table() {
            return t.abs_cumulative(x) / t.total_abs();
        }
        let r = self.radius() as f64;
        if x <= -r {
            return 0.0;
        }
        if x >= r {
            return 1.0;
        }
        match *self {
            ReconstructionFilter::Box { .. } => (x + r) / (2.0 * r),
            ReconstructionFilter::Tent { .. } => {
                let t = x / r;
                if t < 0.0 {
                    0.5 * (1.0 + t) * (1.0 + t)
                } else {
                    1.0 - 0.5 * (1.0 - t) * (1.0 - t)
                }
            }
            ReconstructionFilter::Mitchell { .. } | ReconstructionFilter::Lanczos { .. } => {
                unreachable!("tabulated above")
            }
            ReconstructionFilter::Gaussian { stddev, radius } => {
                GaussianCdf::of(stddev, radius).cdf(x)
            }
        }
    }

    /// Inverse of [`cdf_1d`](Self::cdf_1d): the offset whose CDF is `u` (closed form for box and
    /// tent, safeguarded Newton iteration for the Gaussian, table search for the signed filters).
    pub fn quantile_1d(&self, u: f64) -> f64 {
        let r = self.radius() as f64;
        let u = u.clamp(0.0, 1.0);
        if let Some(t) = self.table() {
            return t.quantile(u * t.total_abs());
        }
        match *self {
            ReconstructionFilter::Mitchell { .. } | ReconstructionFilter::Lanczos { .. } => {
                unreachable!("tabulated above")
            }
            ReconstructionFilter::Box { .. } => r * (2.0 * u - 1.0),
            ReconstructionFilter::Tent { .. } => {
                if u < 0.5 {
                    r * ((2.0 * u).sqrt() - 1.0)
                } else {
                    r * (1.0 - (2.0 - 2.0 * u).sqrt())
                }
            }
            ReconstructionFilter::Gaussian { stddev, radius } => {
                GaussianCdf::of(stddev, radius).quantile(u)
            }
        }
    }

    /// A film position around the centre of pixel (`px`, `py`) drawn from the filter restricted
    /// to the film [0, width) × [0, height), by inversion of each axis' CDF from the uniform
    /// pair `u` (so stratified `u` give stratified positions). Mitsuba only takes samples inside
    /// the film and normalises each pixel by the filter weight that reached it, so border pixels
    /// average over the part of their footprint inside the image; the truncated filter
    /// reproduces that.
    pub fn sample_film_position(&self, px: u32, py: u32, width: u32, height: u32, u: Vec2) -> Vec2 {
        let r = self.radius() as f64;
        let axis = |centre: f64, extent: f64, u: f32| -> f32 {
            // A footprint inside the film has CDF bounds 0 and 1 exactly (the closed forms and
            // the tables return them at and beyond the support); skip evaluating them for all but
            // border pixels.
            let (lo, hi) = if footprint_inside(centre, r, extent) {
                (0.0, 1.0)
            } else {
                (self.cdf_1d(-centre), self.cdf_1d(extent - centre))
            };
            let p = centre + self.quantile_1d(lo + (hi - lo) * u as f64);
            // Stay strictly inside the film.
            (p.clamp(0.0, extent) as f32).min((extent as f32).next_down())
        };
        Vec2::new(
            axis(px as f64 + 0.5, width as f64, u.x),
            axis(py as f64 + 0.5, height as f64, u.y),
        )
    }

    /// [`sample_film_position`](Self::sample_film_position) and the weight the sample's radiance
    /// gets: 1 for a non-negative filter (the density is the normalised filter), else
    /// [`film_weight`](Self::film_weight) / [`film_density`](Self::film_density), signed, so that
    /// the pixel's mean estimates `∫ w L / ∫ w` over the film-clipped footprint. Never NaN: 0 where
    /// the density is 0.
    pub fn sample_film(&self, px: u32, py: u32, width: u32, height: u32, u: Vec2) -> (Vec2, f32) {
        let pos = self.sample_film_position(px, py, width, height, u);
        if !self.is_signed() {
            return (pos, 1.0);
        }
        let axis = |x: f32, index: u32, extent: u32| -> f64 {
            let x = x - (index as f32 + 0.5);
            let density = self.sampling_weight_1d(x) as f64 * self.axis_scale(index, extent);
            let weight = self.eval_1d(x) as f64 * self.axis_weight_scale(index, extent);
            if density > 0.0 { weight / density } else { 0.0 }
        };
        let w = axis(pos.x, px, width) * axis(pos.y, py, height);
        (pos, if w.is_finite() { w as f32 } else { 0.0 })
    }
}

impl ReconstructionFilter {
    /// ∫ [`sampling_weight_1d`](Self::sampling_weight_1d) over the support (closed forms; the
    /// table's ∫|w| for the signed filters).
    pub fn integral_1d(&self) -> f64 {
        if let Some(t) = self.table() {
            return t.total_abs();
        }
        match *self {
            ReconstructionFilter::Mitchell { .. } | ReconstructionFilter::Lanczos { .. } => {
                unreachable!("tabulated above")
            }
            ReconstructionFilter::Box { radius } => 2.0 * radius as f64,
            ReconstructionFilter::Tent { radius } => radius as f64,
            ReconstructionFilter::Gaussian { stddev, radius } => {
                1.0 / GaussianCdf::of(stddev, radius).inv_total
            }
        }
    }

    /// The density (per pixel²) with which [`sample_film_position`](Self::sample_film_position)
    /// draws film position `pos` for pixel (`px`, `py`): the filter around the pixel centre,
    /// normalised over the part of its footprint inside the film. Light paths that reach the
    /// camera splat with it, so that their estimate of a pixel is the camera samples' one.
    pub fn film_density(&self, px: u32, py: u32, width: u32, height: u32, pos: Vec2) -> f32 {
        let x =
            self.sampling_weight_1d(pos.x - (px as f32 + 0.5)) as f64 * self.axis_scale(px, width);
        let y =
            self.sampling_weight_1d(pos.y - (py as f32 + 0.5)) as f64 * self.axis_scale(py, height);
        (x * y) as f32
    }

    /// The filter's normalised, signed weight of film position `pos` in pixel (`px`, `py`):
    /// w(x) w(y) / ∫∫ w over the part of the footprint inside the film. A pixel is
    /// ∫ film_weight · L; for a non-negative filter it equals
    /// [`film_density`](Self::film_density). Light paths splat with it, and weight their MIS
    /// against the camera samples with the density.
    pub fn film_weight(&self, px: u32, py: u32, width: u32, height: u32, pos: Vec2) -> f32 {
        if !self.is_signed() {
            return self.film_density(px, py, width, height, pos);
        }
        let x = self.eval_1d(pos.x - (px as f32 + 0.5)) as f64 * self.axis_weight_scale(px, width);
        let y = self.eval_1d(pos.y - (py as f32 + 0.5)) as f64 * self.axis_weight_scale(py, height);
        (x * y) as f32
    }

    /// 1 / ∫ w over the film [0, `extent`) around pixel `index` (signed): what turns
    /// [`eval_1d`](Self::eval_1d) into one axis of [`film_weight`](Self::film_weight); 0 when
    /// that integral is not positive (no pixel of Mitsuba's filters comes near).
    pub fn axis_weight_scale(&self, index: u32, extent: u32) -> f64 {
        let Some(t) = self.table() else {
            return self.axis_scale(index, extent);
        };
        let centre = index as f64 + 0.5;
        let w = if footprint_inside(centre, t.radius, extent as f64) {
            t.signed_total()
        } else {
            t.signed_cumulative(extent as f64 - centre) - t.signed_cumulative(-centre)
        };
        if w > 1e-9 * t.total_abs() {
            1.0 / w
        } else {
            0.0
        }
    }

    /// 1 / ∫ of the 1D sampling density around pixel `index` over the film [0, `extent`): what
    /// turns [`sampling_weight_1d`](Self::sampling_weight_1d) into the density of one axis of
    /// [`film_density`](Self::film_density).
    pub fn axis_scale(&self, index: u32, extent: u32) -> f64 {
        let centre = index as f64 + 0.5;
        let inside = if footprint_inside(centre, self.radius() as f64, extent as f64) {
            1.0
        } else {
            self.cdf_1d(extent as f64 - centre) - self.cdf_1d(-centre)
        };
        if inside > 0.0 {
            1.0 / (self.integral_1d() * inside)
        } else {
            0.0
        }
    }
}

/// Whether the filter support [centre − r, centre + r] lies inside the film [0, `extent`]: then
/// the clipped integrals are the whole ones, bit for bit (the CDFs are exactly 0 and 1 at and
/// beyond the support), and border-only arithmetic can be skipped.
#[inline]
fn footprint_inside(centre: f64, radius: f64, extent: f64) -> bool {
    centre >= radius && centre + radius <= extent
}

/// The error function, by Abramowitz & Stegun 7.1.26 (absolute error below 1.5·10⁻⁷), enough
/// for filter sampling where it is inverted numerically against itself.
fn erf(x: f64) -> f64 {
    erf_given_gaussian(x, (-x * x).exp())
}

/// [`erf`] at `x` from `gaussian` = exp(−x²), which callers that also need that value compute
/// once.
#[inline]
fn erf_given_gaussian(x: f64, gaussian: f64) -> f64 {
    let t = 1.0 / (1.0 + 0.3275911 * x.abs());
    let poly = t
        * (0.254829592
            + t * (-0.284496736 + t * (1.421413741 + t * (-1.453152027 + t * 1.061405429))));
    let y = 1.0 - poly * gaussian;
    if x >= 0.0 { y } else { -y }
}

/// The Gaussian filter's CDF in closed form, ∫ exp(−t²/2σ²) − exp(−r²/2σ²) dt from −r to x over
/// the same from −r to r, its constants, and its inverse: safeguarded Newton iteration started
/// from a table of quantiles. Each camera sample inverts it twice; 40 bisection steps of the
/// closed form there made a render with Mitsuba's default filter 4.5 times as expensive as one
/// with a tent.
#[derive(Debug)]
struct GaussianCdf {
    stddev: f32,
    radius: f32,
    /// 1 / (σ√2): the argument scale of erf.
    erf_scale: f64,
    /// σ√(π/2): ∫ exp(−t²/2σ²) dt from 0 to x is this times erf(x / σ√2).
    erf_factor: f64,
    /// exp(−r²/2σ²), the value subtracted so that the filter ends at 0.
    bias: f64,
    /// erf(r / σ√2).
    erf_radius: f64,
    /// 1 / the unnormalised integral over [−r, r].
    inv_total: f64,
    /// The quantiles at u = k / [`GAUSSIAN_STARTS`], k = 0 ..= it: brackets and starting points.
    starts: [f64; GAUSSIAN_STARTS + 1],
}

/// Intervals of the quantile table of [`GaussianCdf`].
const GAUSSIAN_STARTS: usize = 128;

impl GaussianCdf {
    fn new(stddev: f32, radius: f32) -> Self {
        let (s, r) = (stddev as f64, radius as f64);
        let erf_scale = 1.0 / (s * std::f64::consts::SQRT_2);
        let erf_factor = s * (std::f64::consts::PI / 2.0).sqrt();
        let bias = (-r * r / (2.0 * s * s)).exp();
        let erf_radius = erf(r * erf_scale);
        let total = 2.0 * (erf_factor * erf_radius - bias * r);
        let mut g = Self {
            stddev,
            radius,
            erf_scale,
            erf_factor,
            bias,
            erf_radius,
            inv_total: 1.0 / total,
            starts: [0.0; GAUSSIAN_STARTS + 1],
        };
        for k in 0..=GAUSSIAN_STARTS {
            g.starts[k] = g.bisect(k as f64 / GAUSSIAN_STARTS as f64, -r, r);
        }
        g.starts[0] = -r;
        g.starts[GAUSSIAN_STARTS] = r;
        g
    }

    /// The CDF of a parameter set, built once per process and found without a lock by the
    /// thread that asked last.
    fn of(stddev: f32, radius: f32) -> &'static GaussianCdf {
        thread_local! {
            static LAST: Cell<Option<&'static GaussianCdf>> = const { Cell::new(None) };
        }
        if let Some(g) = LAST.get()
            && g.stddev == stddev
            && g.radius == radius
        {
            return g;
        }
        static ALL: Mutex<Vec<&'static GaussianCdf>> = Mutex::new(Vec::new());
        let mut all = ALL.lock().unwrap_or_else(|e| e.into_inner());
        let g = match all
            .iter()
            .find(|g| g.stddev == stddev && g.radius == radius)
        {
            Some(g) => *g,
            None => {
                let g: &'static GaussianCdf = Box::leak(Box::new(Self::new(stddev, radius)));
                all.push(g);
                g
            }
        };
        LAST.set(Some(g));
        g
    }

    fn cdf(&self, x: f64) -> f64 {
        let r = self.radius as f64;
        if x <= -r {
            return 0.0;
        }
        if x >= r {
            return 1.0;
        }
        let integral =
            self.erf_factor * (erf(x * self.erf_scale) + self.erf_radius) - self.bias * (x + r);
        integral * self.inv_total
    }

    /// [`Self::cdf`] at x inside (−r, r) and the normalised filter there, its derivative (up to
    /// erf's approximation, which only slows Newton's convergence, not where it converges to):
    /// both from one exponential, exp(−x²/2σ²) being erf's exp(−(x/σ√2)²).
    fn cdf_and_density(&self, x: f64) -> (f64, f64) {
        let z = x * self.erf_scale;
        let gaussian = (-z * z).exp();
        let r = self.radius as f64;
        let integral = self.erf_factor * (erf_given_gaussian(z, gaussian) + self.erf_radius)
            - self.bias * (x + r);
        (
            integral * self.inv_total,
            (gaussian - self.bias) * self.inv_total,
        )
    }

    /// The x in [lo, hi] with cdf(x) = u, by 40 halvings.
    fn bisect(&self, u: f64, mut lo: f64, mut hi: f64) -> f64 {
        for _ in 0..40 {
            let mid = 0.5 * (lo + hi);
            if self.cdf(mid) < u {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }

    /// The x with cdf(x) = u: Newton steps from the table's linear interpolation, kept inside
    /// the table's bracket (a step that leaves it halves the bracket instead), until the step or
    /// the residual is at rounding level. Converges in three to four steps.
    fn quantile(&self, u: f64) -> f64 {
        let t = u.clamp(0.0, 1.0) * GAUSSIAN_STARTS as f64;
        let k = (t as usize).min(GAUSSIAN_STARTS - 1);
        let (mut lo, mut hi) = (self.starts[k], self.starts[k + 1]);
        let mut x = lo + (hi - lo) * (t - k as f64);
        for _ in 0..60 {
            let (cdf, density) = self.cdf_and_density(x);
            let f = cdf - u;
            if f.abs() <= 1e-15 {
                break;
            }
            if f < 0.0 {
                lo = x;
            } else {
                hi = x;
            }
            let step = f / density;
            let next = x - step;
            let next = if next > lo && next < hi {
                next
            } else {
                0.5 * (lo + hi)
            };
            let moved = (next - x).abs();
            x = next;
            if moved <= 1e-13 || hi - lo <= 1e-13 {
                break;
            }
        }
        x
    }
}

/// Cells of a signed filter's |w| table per pixel: pixel centres and the film's edges fall on
/// half-integer offsets, which are cell boundaries for the integer radii of Mitchell (2) and
/// Lanczos (lobes), so the clipped integrals are read off exactly.
const CELLS_PER_PIXEL: f64 = 64.0;

/// Cumulative ∫|w| and ∫w of a signed filter at the boundaries of equal cells over [−r, r].
#[derive(Debug)]
struct AbsTable {
    radius: f64,
    cell: f64,
    abs_cumulative: Vec<f64>,
    signed_cumulative: Vec<f64>,
}

impl AbsTable {
    /// The table of `filter`, built once per parameter set and kept for the process (a few KB).
    fn of(filter: ReconstructionFilter) -> &'static AbsTable {
        // Each camera sample asks several times: the thread's last table answers without a lock.
        thread_local! {
            static LAST: Cell<Option<(ReconstructionFilter, &'static AbsTable)>> =
                const { Cell::new(None) };
        }
        if let Some((f, t)) = LAST.get()
            && f == filter
        {
            return t;
        }
        let t = Self::shared(filter);
        LAST.set(Some((filter, t)));
        t
    }

    fn shared(filter: ReconstructionFilter) -> &'static AbsTable {
        type Tables = Mutex<Vec<(ReconstructionFilter, &'static AbsTable)>>;
        static TABLES: OnceLock<Tables> = OnceLock::new();
        let mut tables = TABLES
            .get_or_init(|| Mutex::new(Vec::new()))
            .lock()
            .unwrap_or_else(|e| e.into_inner());
        if let Some((_, t)) = tables.iter().find(|(f, _)| *f == filter) {
            return t;
        }
        let t: &'static AbsTable = Box::leak(Box::new(AbsTable::build(filter)));
        tables.push((filter, t));
        t
    }

    fn build(filter: ReconstructionFilter) -> AbsTable {
        // 5-point Gauss–Legendre nodes and weights on [−1, 1].
        const GL: [(f64, f64); 5] = [
            (0.0, 0.568_888_888_888_888_9),
            (-0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
            (0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
            (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
            (0.906_179_845_938_664, 0.236_926_885_056_189_1),
        ];
        let radius = filter.radius() as f64;
        let cells = (2.0 * radius * CELLS_PER_PIXEL).round().max(1.0) as usize;
        let cell = 2.0 * radius / cells as f64;
        let (mut abs_cumulative, mut signed_cumulative) = (vec![0.0], vec![0.0]);
        let (mut a, mut s) = (0.0, 0.0);
        for i in 0..cells {
            let mid = -radius + (i as f64 + 0.5) * cell;
            for (node, weight) in GL {
                let w = filter.eval_1d((mid + 0.5 * cell * node) as f32) as f64;
                a += 0.5 * cell * weight * w.abs();
                s += 0.5 * cell * weight * w;
            }
            abs_cumulative.push(a);
            signed_cumulative.push(s);
        }
        AbsTable {
            radius,
            cell,
            abs_cumulative,
            signed_cumulative,
        }
    }

    fn total_abs(&self) -> f64 {
        *self.abs_cumulative.last().unwrap_or(&0.0)
    }

    /// The cell holding offset `x` and the fraction of it below `x`; `None` outside [−r, r].
    fn locate(&self, x: f64) -> Option<(usize, f64)> {
        let t = (x + self.radius) / self.cell;
        let cells = self.abs_cumulative.len() - 1;
        if !(t >= 0.0 && t < cells as f64) {
            return None;
        }
        let i = (t as usize).min(cells - 1);
        Some((i, t - i as f64))
    }

    /// Linear interpolation of a cumulative table at `x` (0 below −r, the total above r).
    fn interpolate(&self, table: &[f64], x: f64) -> f64 {
        match self.locate(x) {
            Some((i, f)) => table[i] + f * (table[i + 1] - table[i]),
            None if x < 0.0 => 0.0,
            None => *table.last().unwrap_or(&0.0),
        }
    }

    fn abs_cumulative(&self, x: f64) -> f64 {
        self.interpolate(&self.abs_cumulative, x)
    }

    fn signed_cumulative(&self, x: f64) -> f64 {
        self.interpolate(&self.signed_cumulative, x)
    }

    /// ∫ w over the whole support: what [`Self::signed_cumulative`] returns at and beyond r.
    fn signed_total(&self) -> f64 {
        *self.signed_cumulative.last().unwrap_or(&0.0)
    }

    /// The piecewise-constant density of the table at `x` (the cell's ∫|w| over its width).
    fn cell_density(&self, x: f64) -> f64 {
        match self.locate(x) {
            Some((i, _)) => (self.abs_cumulative[i + 1] - self.abs_cumulative[i]) / self.cell,
            None => 0.0,
        }
    }

    /// The offset whose ∫|w| from −r is `mass` (linear in its cell, which has mass > 0).
    fn quantile(&self, mass: f64) -> f64 {
        let c = &self.abs_cumulative;
        // First boundary with cumulative ≥ mass, so that cell i − 1 has positive mass.
        let i = c.partition_point(|&v| v < mass).clamp(1, c.len() - 1);
        let (lo, hi) = (c[i - 1], c[i]);
        let f = if hi > lo {
            ((mass - lo) / (hi - lo)).clamp(0.0, 1.0)
        } else {
            0.0
        };
        -self.radius + (i as f64 - 1.0 + f) * self.cell
    }
}

/// Film size and filter as described by the scene.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FilmDesc {
    pub width: u32,
    pub height: u32,
    pub filter: ReconstructionFilter,
}

impl Default for FilmDesc {
    fn default() -> Self {
        // Mitsuba's hdrfilm defaults.
        Self {
            width: 768,
            height: 576,
            filter: ReconstructionFilter::default(),
        }
    }
}

/// A rendered image: per-pixel mean and the variance of that mean, row-major from the top-left.
#[derive(Clone, Debug)]
pub struct Image {
    pub width: u32,
    pub height: u32,
    pub pixels: Vec<Rgb>,
    /// Variance of each pixel's mean (per channel); empty when not estimated.
    pub variance: Vec<Rgb>,
}

impl Image {
    pub fn new(width: u32, height: u32) -> Self {
        Self {
            width,
            height,
            pixels: vec![Rgb::ZERO; (width * height) as usize],
            variance: Vec::new(),
        }
    }

    #[inline]
    pub fn get(&self, x: u32, y: u32) -> Rgb {
        self.pixels[(y * self.width + x) as usize]
    }

    /// Mean over all pixels and channels.
    pub fn mean(&self) -> f64 {
        let s: f64 = self.pixels.iter().map(|p| (p.x + p.y + p.z) as f64).sum();
        s / (3.0 * self.pixels.len().max(1) as f64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::Pcg32;

    /// Every filter, the signed ones with Mitsuba's defaults and with other parameters.
    const FILTERS: [ReconstructionFilter; 7] = [
        ReconstructionFilter::Box { radius: 0.5 },
        ReconstructionFilter::Tent { radius: 1.0 },
        ReconstructionFilter::Gaussian {
            stddev: 0.5,
            radius: 2.0,
        },
        ReconstructionFilter::Mitchell {
            b: 1.0 / 3.0,
            c: 1.0 / 3.0,
        },
        ReconstructionFilter::Mitchell { b: 0.0, c: 0.75 },
        ReconstructionFilter::Lanczos { lobes: 3 },
        ReconstructionFilter::Lanczos { lobes: 2 },
    ];

    /// Histogram of filter samples (inverted from uniform numbers) against the normalised |w|
    /// by quadrature of the exact filter (not its table), for each filter: seed (11, 5),
    /// 400 000 samples, 40 bins; for the signed filters this is the claim that positions follow
    /// |w|.
    #[test]
    fn filter_samples_follow_filter_weights() {
        let filters = FILTERS;
        for f in filters {
            let r = f.radius();
            let bins = 40usize;
            let n = 400_000usize;
            let mut hist = vec![0usize; bins];
            let mut rng = Pcg32::new(11, 5);
            for _ in 0..n {
                let x = f.quantile_1d(rng.next_f32() as f64) as f32;
                assert!(x.abs() <= r);
                let b = (((x + r) / (2.0 * r)) * bins as f32) as usize;
                hist[b.min(bins - 1)] += 1;
            }
            let fine = 200;
            let mut expected = vec![0.0f64; bins];
            for (b, e) in expected.iter_mut().enumerate() {
                for k in 0..fine {
                    let x =
                        -r + 2.0 * r * (b as f32 + (k as f32 + 0.5) / fine as f32) / bins as f32;
                    *e += f.eval_1d(x).abs() as f64;
                }
            }
            let total: f64 = expected.iter().sum();
            let (stat, dof) = expected
                .iter()
                .zip(&hist)
                .fold((0.0, 0), |(s, d), (e, &o)| {
                    let e = e / total * n as f64;
                    if e < 5.0 {
                        (s, d)
                    } else {
                        (s + (o as f64 - e).powi(2) / e, d + 1)
                    }
                });
            // χ² with ≤ 39 degrees of freedom: the 0.999 quantile is below 73.4.
            assert!(stat < 73.4, "{f:?}: chi2 = {stat} over {dof} bins");
        }
    }

    /// The density of film positions integrates to one over the film for every pixel, borders
    /// included (midpoint quadrature), for each filter.
    #[test]
    fn film_density_is_normalised_over_the_film() {
        let filters = FILTERS;
        let (w, h) = (5u32, 4u32);
        let steps = 100;
        for f in filters {
            for (px, py) in [(0, 0), (2, 1), (4, 3)] {
                let mut total = 0.0f64;
                for i in 0..steps * w {
                    for k in 0..steps * h {
                        let pos = Vec2::new(
                            (i as f32 + 0.5) / steps as f32,
                            (k as f32 + 0.5) / steps as f32,
                        );
                        total += f.film_density(px, py, w, h, pos) as f64;
                    }
                }
                total /= (steps * steps) as f64;
                assert!((total - 1.0).abs() < 2e-3, "{f:?} ({px}, {py}): {total}");
            }
        }
    }

    #[test]
    fn quantile_inverts_cdf_and_film_positions_stay_inside() {
        let f = ReconstructionFilter::Gaussian {
            stddev: 0.5,
            radius: 2.0,
        };
        for k in 1..100 {
            let u = k as f64 / 100.0;
            assert!((f.cdf_1d(f.quantile_1d(u)) - u).abs() < 1e-6);
        }
        for k in 0..1000 {
            let u = Vec2::new((k as f32 * 0.618).fract(), (k as f32 * 0.371).fract());
            let p = f.sample_film_position(0, 4, 5, 5, u);
            assert!((0.0..5.0).contains(&p.x) && (0.0..5.0).contains(&p.y) && p.x < 2.5);
        }
    }

    /// The Gaussian's quantile (Newton from a table) against plain bisection of its CDF, for
    /// Mitsuba's default and a wider filter, at random u, at the table's nodes and next to
    /// them, and in both tails where the density vanishes.
    #[test]
    fn gaussian_quantile_matches_bisection_of_its_cdf() {
        for (stddev, radius) in [(0.5f32, 2.0f32), (1.3, 3.0)] {
            let f = ReconstructionFilter::Gaussian { stddev, radius };
            let r = radius as f64;
            let bisect = |u: f64| {
                let (mut lo, mut hi) = (-r, r);
                for _ in 0..60 {
                    let mid = 0.5 * (lo + hi);
                    if f.cdf_1d(mid) < u {
                        lo = mid
                    } else {
                        hi = mid
                    }
                }
                0.5 * (lo + hi)
            };
            let mut rng = crate::sampling::Pcg32::new(4, 1);
            let mut us: Vec<f64> = (0..2000).map(|_| rng.next_f32() as f64).collect();
            for k in 0..=GAUSSIAN_STARTS {
                let node = k as f64 / GAUSSIAN_STARTS as f64;
                us.extend([node, node + 1e-9, node - 1e-9]);
            }
            us.extend([1e-12, 1e-7, 1e-4, 1.0 - 1e-4, 1.0 - 1e-7, 1.0 - 1e-12]);
            for u in us.into_iter().filter(|u| (0.0..=1.0).contains(u)) {
                let (x, reference) = (f.quantile_1d(u), bisect(u));
                // Where the density is tiny the CDF is flat and x is set by the residual.
                assert!(
                    (x - reference).abs() < 1e-9 || (f.cdf_1d(x) - u).abs() < 1e-14,
                    "σ {stddev} r {radius} u {u}: {x} against {reference}"
                );
            }
        }
    }

    /// The weighted film weight of the signed filters integrates, over the film, to 1 for every
    /// pixel (it is w / ∫ w over the clipped footprint), and equals the density for the others.
    #[test]
    fn film_weight_is_normalised_and_is_the_density_for_positive_filters() {
        let (w, h) = (5u32, 4u32);
        let steps = 100;
        for f in FILTERS {
            for (px, py) in [(0, 0), (2, 1), (4, 3)] {
                let mut total = 0.0f64;
                for i in 0..steps * w {
                    for k in 0..steps * h {
                        let pos = Vec2::new(
                            (i as f32 + 0.5) / steps as f32,
                            (k as f32 + 0.5) / steps as f32,
                        );
                        let g = f.film_weight(px, py, w, h, pos);
                        if !f.is_signed() {
                            assert_eq!(g, f.film_density(px, py, w, h, pos));
                        }
                        total += g as f64;
                    }
                }
                total /= (steps * steps) as f64;
                assert!((total - 1.0).abs() < 2e-3, "{f:?} ({px}, {py}): {total}");
            }
        }
    }

    /// The pixel estimator — mean of `L(position) · weight` over camera samples — against the
    /// filtered value ∫ w L / ∫ w of known functions: L = 1 gives 1 for every pixel, borders
    /// included (the signed weights must cancel exactly), and L = |x − c|² (squared distance to
    /// the pixel centre) gives twice the filter's normalised second moment in an interior pixel:
    /// 2 · 1/9 for Mitchell with B = C = 1/3 (∫ k(x) x² dx = 1/9, the cubic integrated piece by
    /// piece; ∫ k = 1), and for Lanczos the midpoint quadrature of the exact filter. 200 000
    /// samples per case from Pcg32 (3, 9); the z of each mean against the closed form must be
    /// below 4 (two-sided p ≈ 6·10⁻⁵ per case, 12 cases).
    #[test]
    fn signed_filter_estimator_integrates_known_functions() {
        let mitchell = ReconstructionFilter::Mitchell {
            b: 1.0 / 3.0,
            c: 1.0 / 3.0,
        };
        let lanczos = ReconstructionFilter::Lanczos { lobes: 3 };
        let second_moment = |f: ReconstructionFilter| -> f64 {
            let r = f.radius() as f64;
            let n = 200_000;
            let (mut m0, mut m2) = (0.0, 0.0);
            for i in 0..n {
                let x = -r + 2.0 * r * (i as f64 + 0.5) / n as f64;
                let w = f.eval_1d(x as f32) as f64;
                m0 += w;
                m2 += w * x * x;
            }
            m2 / m0
        };
        let lanczos_m2 = second_moment(lanczos);
        let (w, h) = (9u32, 7u32);
        let mut rng = Pcg32::new(3, 9);
        for (f, m2) in [(mitchell, 1.0 / 9.0), (lanczos, lanczos_m2)] {
            assert!((second_moment(f) - m2).abs() < 1e-4, "{f:?}");
            for (px, py, squared) in [
                (0, 0, false),
                (4, 3, false),
                (8, 1, false),
                (1, 6, false),
                (4, 3, true),
                (5, 3, true),
            ] {
                let n = 200_000;
                let (mut s, mut s2) = (0.0f64, 0.0f64);
                let centre = Vec2::new(px as f32 + 0.5, py as f32 + 0.5);
                for _ in 0..n {
                    let u = Vec2::new(rng.next_f32(), rng.next_f32());
                    let (pos, weight) = f.sample_film(px, py, w, h, u);
                    assert!(weight.is_finite());
                    let l = if squared {
                        (pos - centre).length_squared() as f64
                    } else {
                        1.0
                    };
                    let v = l * weight as f64;
                    s += v;
                    s2 += v * v;
                }
                let mean = s / n as f64;
                let std_error = ((s2 / n as f64 - mean * mean) / (n - 1) as f64).sqrt();
                let expected = if squared { 2.0 * m2 } else { 1.0 };
                let z = (mean - expected) / std_error.max(1e-12);
                assert!(
                    z.abs() < 4.0,
                    "{f:?} pixel ({px}, {py}) squared {squared}: {mean} vs {expected}, z = {z:.2}"
                );
            }
        }
    }
}
