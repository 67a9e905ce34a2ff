//! Adaptive Gauss–Legendre quadrature over the unit sphere in spherical coordinates.
//!
//! θ is measured from the +z axis, φ from +x towards +y; the solid-angle element is
//! sin θ dθ dφ. Each cell of a θ×φ grid is integrated by a 4×4-point Gauss–Legendre rule and
//! compared with the sum over its four quarters; quarters are refined recursively until the two
//! estimates agree to the requested absolute tolerance (or a depth limit is reached). This copes
//! with the narrow lobes of glossy BSDFs as long as a lobe is not much narrower than a quarter of
//! a grid cell; put discontinuities of the integrand (e.g. the horizon) on grid lines.

use std::f64::consts::PI;

/// Nodes of the 4-point Gauss–Legendre rule on [−1, 1].
const GL_X: [f64; 4] = [
    -0.861_136_311_594_052_6,
    -0.339_981_043_584_856_3,
    0.339_981_043_584_856_3,
    0.861_136_311_594_052_6,
];
/// Weights of the 4-point Gauss–Legendre rule on [−1, 1].
const GL_W: [f64; 4] = [
    0.347_854_845_137_453_9,
    0.652_145_154_862_546_1,
    0.652_145_154_862_546_1,
    0.347_854_845_137_453_9,
];

/// Maximum number of quarterings of a grid cell.
const MAX_DEPTH: u32 = 7;

/// The unit direction with spherical angles (θ, φ).
#[inline]
pub fn direction(theta: f64, phi: f64) -> [f64; 3] {
    let (st, ct) = theta.sin_cos();
    let (sp, cp) = phi.sin_cos();
    [st * cp, st * sp, ct]
}

/// The spherical angles (θ ∈ [0, π], φ ∈ [0, 2π)) of a (not necessarily unit) direction.
#[inline]
pub fn angles(w: [f64; 3]) -> (f64, f64) {
    let l = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
    let theta = (w[2] / l).clamp(-1.0, 1.0).acos();
    let mut phi = w[1].atan2(w[0]);
    if phi < 0.0 {
        phi += 2.0 * PI;
    }
    if phi >= 2.0 * PI {
        phi = 0.0;
    }
    (theta, phi)
}

/// 4×4 Gauss–Legendre estimate of ∫∫ f(ω(θ, φ)) sin θ dθ dφ over one (θ, φ) rectangle.
fn gl_rect(f: &impl Fn([f64; 3]) -> f64, t0: f64, t1: f64, p0: f64, p1: f64) -> f64 {
    let (tc, th) = (0.5 * (t0 + t1), 0.5 * (t1 - t0));
    let (pc, ph) = (0.5 * (p0 + p1), 0.5 * (p1 - p0));
    let mut sum = 0.0;
    for i in 0..4 {
        let t = tc + th * GL_X[i];
        let st = t.sin();
        let mut row = 0.0;
        for j in 0..4 {
            let p = pc + ph * GL_X[j];
            row += GL_W[j] * f(direction(t, p));
        }
        sum += GL_W[i] * st * row;
    }
    sum * th * ph
}

fn refine(
    f: &impl Fn([f64; 3]) -> f64,
    (t0, t1, p0, p1): (f64, f64, f64, f64),
    whole: f64,
    tol: f64,
    depth: u32,
) -> f64 {
    let (tm, pm) = (0.5 * (t0 + t1), 0.5 * (p0 + p1));
    let quads = [
        (t0, tm, p0, pm),
        (t0, tm, pm, p1),
        (tm, t1, p0, pm),
        (tm, t1, pm, p1),
    ];
    let parts = quads.map(|q| gl_rect(f, q.0, q.1, q.2, q.3));
    let sum: f64 = parts.iter().sum();
    if depth >= MAX_DEPTH || (sum - whole).abs() <= tol {
        return sum;
    }
    quads
        .iter()
        .zip(parts)
        .map(|(&q, part)| refine(f, q, part, 0.5 * tol, depth + 1))
        .sum()
}

/// ∫∫ f(ω) dω over the rectangle θ ∈ [t0, t1], φ ∈ [p0, p1], adaptively to about `abs_tol`.
pub fn integrate_cell(
    f: &impl Fn([f64; 3]) -> f64,
    t0: f64,
    t1: f64,
    p0: f64,
    p1: f64,
    abs_tol: f64,
) -> f64 {
    let whole = gl_rect(f, t0, t1, p0, p1);
    refine(f, (t0, t1, p0, p1), whole, abs_tol, 0)
}

/// Integrals of `f` over each cell of a `theta_bins` × `phi_bins` grid covering the whole sphere
/// (row-major, θ rows from the +z pole), each adaptive to `abs_tol_per_cell`.
pub fn integrate_sphere_grid(
    f: impl Fn([f64; 3]) -> f64,
    theta_bins: usize,
    phi_bins: usize,
    abs_tol_per_cell: f64,
) -> Vec<f64> {
    let dt = PI / theta_bins as f64;
    let dp = 2.0 * PI / phi_bins as f64;
    let mut out = Vec::with_capacity(theta_bins * phi_bins);
    for i in 0..theta_bins {
        for j in 0..phi_bins {
            let (t0, p0) = (i as f64 * dt, j as f64 * dp);
            out.push(integrate_cell(
                &f,
                t0,
                t0 + dt,
                p0,
                p0 + dp,
                abs_tol_per_cell,
            ));
        }
    }
    out
}

/// ∫ f(ω) dω over the whole sphere on a `theta_bins` × `phi_bins` grid of adaptively refined
/// cells (`abs_tol_per_cell` each).
pub fn integrate_sphere_adaptive(
    f: impl Fn([f64; 3]) -> f64,
    theta_bins: usize,
    phi_bins: usize,
    abs_tol_per_cell: f64,
) -> f64 {
    integrate_sphere_grid(f, theta_bins, phi_bins, abs_tol_per_cell)
        .iter()
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integrates_constants_and_polynomials() {
        let a = integrate_sphere_adaptive(|_| 1.0, 8, 16, 1e-12);
        assert!((a - 4.0 * PI).abs() < 1e-10, "{a}");
        let c = integrate_sphere_adaptive(|w| w[2].max(0.0), 10, 20, 1e-12);
        assert!((c - PI).abs() < 1e-8, "∫cos⁺ = {c}");
        let x2 = integrate_sphere_adaptive(|w| w[0] * w[0], 8, 16, 1e-12);
        assert!((x2 - 4.0 * PI / 3.0).abs() < 1e-9);
    }

    #[test]
    fn resolves_a_narrow_peak() {
        // Normalised von Mises–Fisher lobe of concentration κ = 10⁴ (width ≈ 0.01 rad) around a
        // direction off the pole: integrates to 1.
        let kappa = 1.0e4f64;
        let mu = direction(1.0, 2.0);
        let f = |w: [f64; 3]| {
            let d = w[0] * mu[0] + w[1] * mu[1] + w[2] * mu[2];
            kappa / (2.0 * PI) * (kappa * (d - 1.0)).exp()
        };
        let i = integrate_sphere_adaptive(f, 100, 200, 1e-9);
        assert!((i - 1.0).abs() < 1e-4, "{i}");
    }

    #[test]
    fn angles_round_trip() {
        for (t, p) in [(0.3, 0.1), (2.0, 5.9), (1.2, 3.2)] {
            let (t2, p2) = angles(direction(t, p));
            assert!((t - t2).abs() < 1e-12 && (p - p2).abs() < 1e-12);
        }
    }
}
