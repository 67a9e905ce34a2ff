//! Warps from the unit square to common domains, each with its density (measure in the name) and,
//! where it is a bijection, its inverse for round-trip tests.

use crate::math::{Vec2, Vec3};
use std::f32::consts::{FRAC_1_PI, PI};

/// Uniform point on the unit disk by Shirley–Chiu's concentric map (area density 1/π).
pub fn square_to_concentric_disk(u: Vec2) -> Vec2 {
    let a = 2.0 * u.x - 1.0;
    let b = 2.0 * u.y - 1.0;
    if a == 0.0 && b == 0.0 {
        return Vec2::ZERO;
    }
    // φ = (π/4)(b/a), or π/2 − (π/4)(a/b) in the upper and lower wedges, whose cosine and sine
    // are the sine and cosine of (π/4)(a/b): either way one angle in [−π/4, π/4].
    if a * a > b * b {
        let (sin, cos) = sin_cos_quarter_turn((PI / 4.0) * (b / a));
        Vec2::new(a * cos, a * sin)
    } else {
        let (sin, cos) = sin_cos_quarter_turn((PI / 4.0) * (a / b));
        Vec2::new(b * sin, b * cos)
    }
}

/// `(sin x, cos x)` for |x| ≤ π/4 by their Taylor polynomials to x⁹ and x¹⁰ (truncation below
/// 2·10⁻⁹ there, so the f32 rounding of Horner's rule dominates: within an ulp of the true
/// values: 6.4·10⁻⁸ at worst, the test below). A libm `sincosf` call was 3% of a diffuse path
/// tracer's time.
#[inline]
fn sin_cos_quarter_turn(x: f32) -> (f32, f32) {
    let x2 = x * x;
    let sin = x
        * (1.0
            + x2 * (-1.0 / 6.0
                + x2 * (1.0 / 120.0 + x2 * (-1.0 / 5040.0 + x2 * (1.0 / 362_880.0)))));
    let cos = 1.0
        + x2 * (-0.5
            + x2 * (1.0 / 24.0
                + x2 * (-1.0 / 720.0 + x2 * (1.0 / 40_320.0 + x2 * (-1.0 / 3_628_800.0)))));
    (sin, cos)
}

/// Inverse of [`square_to_concentric_disk`].
pub fn concentric_disk_to_square(p: Vec2) -> Vec2 {
    let r = p.length();
    if r == 0.0 {
        return Vec2::splat(0.5);
    }
    let mut phi = p.y.atan2(p.x);
    if phi < -PI / 4.0 {
        phi += 2.0 * PI;
    }
    let (a, b) = if phi < PI / 4.0 {
        (r, phi * r / (PI / 4.0))
    } else if phi < 3.0 * PI / 4.0 {
        (-(phi - PI / 2.0) * r / (PI / 4.0), r)
    } else if phi < 5.0 * PI / 4.0 {
        (-r, -(phi - PI) * r / (PI / 4.0))
    } else {
        ((phi - 3.0 * PI / 2.0) * r / (PI / 4.0), -r)
    };
    Vec2::new((a + 1.0) * 0.5, (b + 1.0) * 0.5)
}

/// Cosine-weighted direction on the +z hemisphere (Malley's method).
pub fn square_to_cosine_hemisphere(u: Vec2) -> Vec3 {
    let d = square_to_concentric_disk(u);
    let z = (1.0 - d.length_squared()).max(0.0).sqrt();
    Vec3::new(d.x, d.y, z)
}

/// Solid-angle density of [`square_to_cosine_hemisphere`].
#[inline]
pub fn cosine_hemisphere_pdf_solid_angle(w: Vec3) -> f32 {
    if w.z > 0.0 { w.z * FRAC_1_PI } else { 0.0 }
}

/// Inverse of [`square_to_cosine_hemisphere`].
pub fn cosine_hemisphere_to_square(w: Vec3) -> Vec2 {
    concentric_disk_to_square(Vec2::new(w.x, w.y))
}

/// Uniform direction on the unit sphere.
pub fn square_to_uniform_sphere(u: Vec2) -> Vec3 {
    let z = 1.0 - 2.0 * u.x;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let phi = 2.0 * PI * u.y;
    Vec3::new(r * phi.cos(), r * phi.sin(), z)
}

/// Solid-angle density of [`square_to_uniform_sphere`].
pub const UNIFORM_SPHERE_PDF_SOLID_ANGLE: f32 = 1.0 / (4.0 * PI);

/// Uniform direction inside the cone of half-angle θ_max around +z, given `cos_theta_max`.
pub fn square_to_uniform_cone(u: Vec2, cos_theta_max: f32) -> Vec3 {
    let cos_theta = 1.0 - u.x * (1.0 - cos_theta_max);
    let sin_theta = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
    let phi = 2.0 * PI * u.y;
    Vec3::new(sin_theta * phi.cos(), sin_theta * phi.sin(), cos_theta)
}

/// Solid-angle density of [`square_to_uniform_cone`] inside the cone.
#[inline]
pub fn uniform_cone_pdf_solid_angle(cos_theta_max: f32) -> f32 {
    1.0 / (2.0 * PI * (1.0 - cos_theta_max))
}

/// Inverse of [`square_to_uniform_cone`].
pub fn uniform_cone_to_square(w: Vec3, cos_theta_max: f32) -> Vec2 {
    let ux = (1.0 - w.z) / (1.0 - cos_theta_max);
    let mut phi = w.y.atan2(w.x);
    if phi < 0.0 {
        phi += 2.0 * PI;
    }
    Vec2::new(ux, phi / (2.0 * PI))
}

/// Uniform barycentric coordinates `(b1, b2)` on a triangle (b0 = 1 − b1 − b2), by the
/// square-root parameterisation.
pub fn square_to_uniform_triangle(u: Vec2) -> Vec2 {
    let su = u.x.sqrt();
    Vec2::new(1.0 - su, u.y * su)
}

/// Offset in [-r, r] distributed as the tent 1 − |x|/r (density (r − |x|)/r²).
pub fn interval_to_tent(u: f32, radius: f32) -> f32 {
    if u < 0.5 {
        radius * ((2.0 * u).sqrt() - 1.0)
    } else {
        radius * (1.0 - (2.0 - 2.0 * u).sqrt())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quarter_turn_sin_cos_is_within_a_few_ulp() {
        // 100 001 angles over [−π/4, π/4] against f64 sin/cos, within 1 ulp of 1 (1.2e-7; measured
        // 6.4e-8; without the x⁸ term of the cosine it is 3.6e-6).
        let mut worst = 0.0f64;
        for k in 0..=100_000 {
            let x = (k as f32 / 50_000.0 - 1.0) * (PI / 4.0);
            let (s, c) = sin_cos_quarter_turn(x);
            let (s64, c64) = (x as f64).sin_cos();
            worst = worst
                .max((s as f64 - s64).abs())
                .max((c as f64 - c64).abs());
        }
        assert!(worst < 1.2e-7, "worst error {worst:e}");
    }

    fn grid(n: usize) -> impl Iterator<Item = Vec2> {
        (0..n * n).map(move |k| {
            Vec2::new(
                ((k % n) as f32 + 0.37) / n as f32,
                ((k / n) as f32 + 0.61) / n as f32,
            )
        })
    }

    #[test]
    fn concentric_disk_round_trip() {
        for u in grid(40) {
            let p = square_to_concentric_disk(u);
            assert!(p.length() <= 1.0 + 1e-6);
            let back = concentric_disk_to_square(p);
            assert!((back - u).length() < 1e-4, "{u:?} -> {p:?} -> {back:?}");
        }
    }

    #[test]
    fn cone_round_trip_and_inside() {
        let cos_max = 0.8;
        for u in grid(30) {
            let w = square_to_uniform_cone(u, cos_max);
            assert!(w.z >= cos_max - 1e-6 && (w.length() - 1.0).abs() < 1e-5);
            let back = uniform_cone_to_square(w, cos_max);
            assert!((back - u).length() < 1e-3, "{u:?} {back:?}");
        }
    }

    #[test]
    fn cosine_hemisphere_round_trip() {
        for u in grid(30) {
            let w = square_to_cosine_hemisphere(u);
            let back = cosine_hemisphere_to_square(w);
            assert!((back - u).length() < 1e-3);
        }
    }

    #[test]
    fn tent_is_symmetric_and_bounded() {
        let n = 10_000;
        let mut mean = 0.0f64;
        let mut m2 = 0.0f64;
        for k in 0..n {
            let x = interval_to_tent((k as f32 + 0.5) / n as f32, 1.5);
            assert!(x.abs() <= 1.5);
            mean += x as f64;
            m2 += (x as f64).powi(2);
        }
        // Tent of radius r has mean 0 and variance r²/6.
        assert!((mean / n as f64).abs() < 1e-4);
        assert!((m2 / n as f64 - 1.5f64.powi(2) / 6.0).abs() < 1e-3);
    }
}
