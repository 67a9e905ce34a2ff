//! Sampling points on shapes, by area and by solid angle from a reference point.
//!
//! Meshes choose a triangle in proportion to its area and a uniform point in it, so the area
//! density is `1/A`; seen from a reference point that becomes `d²/(A·|cos θ|)` per unit solid
//! angle. Spheres seen from outside sample the cone of directions subtended by the sphere
//! uniformly (pbrt, "Sampling Spheres", Pharr, Jakob and Humphreys, *Physically Based Rendering*,
//! 3rd ed., §14.2.2): density `1/(2π(1 − cos θmax))` with `sin θmax = r/|c − x|`, and the returned
//! point is the first intersection of the sampled direction with the sphere. From inside they
//! use uniform area sampling.

use super::{DirectionSample, Hit, PositionSample, ShapeGeometry, Sphere, SurfacePoint};
use crate::math::{Frame, Vec2, Vec3};
use crate::sampling::alias::AliasTable;
use crate::sampling::warp;
use std::f32::consts::PI;

impl ShapeGeometry {
    /// The surface point of a hit on this shape.
    #[inline]
    pub fn surface_point(&self, hit: &Hit) -> SurfacePoint {
        match self {
            ShapeGeometry::Mesh(m) => m.surface_point(hit),
            ShapeGeometry::Sphere(s) => s.surface_point(hit),
        }
    }

    /// dp/du and dp/dv (world) at a hit on this shape, for frame perturbations.
    pub fn uv_derivatives(&self, hit: &Hit) -> (Vec3, Vec3) {
        match self {
            ShapeGeometry::Mesh(m) => m.uv_derivatives(hit.prim as usize),
            ShapeGeometry::Sphere(s) => s.uv_derivatives(hit.bary),
        }
    }
    /// Axis-aligned bounds (min, max); empty (min > max) for a mesh without finite vertices.
    pub fn bounds(&self) -> (Vec3, Vec3) {
        match self {
            ShapeGeometry::Mesh(m) => m.bounds(),
            ShapeGeometry::Sphere(s) => s.bounds(),
        }
    }
    /// Total surface area.
    pub fn area(&self) -> f32 {
        match self {
            ShapeGeometry::Mesh(m) => m.area(),
            ShapeGeometry::Sphere(s) => s.area(),
        }
    }
}

/// Precomputed sampling data for one shape (e.g. the triangle-area distribution of a mesh).
#[derive(Clone, Debug)]
pub struct ShapeSampler {
    area: f32,
    /// Triangle selection ∝ area (meshes with non-zero area only).
    triangles: Option<AliasTable>,
    /// Each triangle's unit geometric normal as [`super::TriangleMesh::position_at`] gives it
    /// (flip-aware, +z when degenerate), kept because a light sample otherwise recomputes it:
    /// a cross product, a square root and a division on the latency path of every shadow ray.
    normals: Vec<Vec3>,
}

/// Solid-angle density at `ref_p` of a point `p` (normal `n`) sampled with area density
/// `pdf_area`; 0 when degenerate. Shared by sampling and the pdf query so they agree exactly.
#[inline]
fn area_to_solid_angle(pdf_area: f32, ref_p: Vec3, p: Vec3, n: Vec3) -> f32 {
    let d = p - ref_p;
    let dist2 = d.length_squared();
    area_to_solid_angle_along(pdf_area, d, dist2, dist2.sqrt(), n)
}

/// [`area_to_solid_angle`] for the offset `d = p − ref_p` with `dist2 = |d|²` and `dist = √dist2`
/// already at hand (the sampler needs them for the direction too).
#[inline(always)]
fn area_to_solid_angle_along(pdf_area: f32, d: Vec3, dist2: f32, dist: f32, n: Vec3) -> f32 {
    if !(dist2 > 0.0) {
        return 0.0;
    }
    let cos = n.dot(d).abs() / dist;
    let pdf = pdf_area * dist2 / cos;
    if cos > 0.0 && pdf.is_finite() {
        pdf
    } else {
        0.0
    }
}

/// `Some(cos θmax)` of the cone subtended by `s` from `ref_p` when `ref_p` is outside it.
#[inline]
fn sphere_cone(s: &Sphere, ref_p: Vec3) -> Option<(f32, f32)> {
    let dc2 = (s.center - ref_p).length_squared();
    let r2 = s.radius * s.radius;
    // Points on or within a hair of the surface use area sampling: the cone degenerates there
    // (θmax → 90°, the sampled point collapses onto the reference point).
    if dc2 > r2 * (1.0 + 1e-3) {
        let sin2 = r2 / dc2;
        let cos_max = (1.0 - sin2).max(0.0).sqrt();
        // 1 − cos θmax without cancellation for small cones.
        let one_minus = sin2 / (1.0 + cos_max);
        Some((cos_max, 1.0 / (2.0 * PI * one_minus)))
    } else {
        None
    }
}

impl ShapeSampler {
    /// Precomputes the sampling data of `geometry`.
    pub fn new(geometry: &ShapeGeometry) -> Self {
        match geometry {
            ShapeGeometry::Mesh(m) => {
                let areas: Vec<f32> = (0..m.indices.len()).map(|i| m.triangle_area(i)).collect();
                let triangles = AliasTable::new(&areas);
                let area = triangles.as_ref().map_or(0.0, |d| d.total() as f32);
                let normals = (0..m.indices.len())
                    .map(|i| m.position_at(i, Vec2::ZERO).1)
                    .collect();
                Self {
                    area,
                    triangles,
                    normals,
                }
            }
            ShapeGeometry::Sphere(s) => Self {
                area: s.area(),
                triangles: None,
                normals: Vec::new(),
            },
        }
    }

    /// Total area of the shape.
    pub fn area(&self) -> f32 {
        self.area
    }

    /// Area density of [`Self::sample_position`]: `1/area` (0 for an empty shape).
    pub fn pdf_area(&self) -> f32 {
        if self.area > 0.0 {
            1.0 / self.area
        } else {
            0.0
        }
    }

    /// A point uniformly distributed over the surface (pdf = 1/area). `u_prim` chooses the
    /// primitive; `u` the point within it. A shape of zero area gives `pdf_area = 0`.
    #[inline]
    pub fn sample_position(
        &self,
        geometry: &ShapeGeometry,
        u: Vec2,
        u_prim: f32,
    ) -> PositionSample {
        let pdf_area = self.pdf_area();
        match geometry {
            ShapeGeometry::Mesh(m) => {
                let Some(dist) = &self.triangles else {
                    return PositionSample {
                        p: m.positions.first().copied().unwrap_or(Vec3::ZERO),
                        n: Vec3::Z,
                        uv: Vec2::ZERO,
                        pdf_area: 0.0,
                    };
                };
                let (i, _, _) = dist.sample(u_prim);
                // Position, normal and uv only: the shading frame is never used for a light sample.
                let (p, uv) = m.point_and_uv_at(i, warp::square_to_uniform_triangle(u));
                PositionSample {
                    p,
                    n: self.normals[i],
                    uv,
                    pdf_area,
                }
            }
            ShapeGeometry::Sphere(s) => {
                let w = warp::square_to_uniform_sphere(u);
                let sp = s.surface_point_at(Sphere::uv_of_direction(w));
                PositionSample {
                    p: sp.p,
                    n: sp.ng,
                    uv: sp.uv,
                    pdf_area,
                }
            }
        }
    }

    /// A point on the surface sampled as seen from `ref_p`, with solid-angle density at `ref_p`.
    /// Spheres use cone sampling of the visible cap when `ref_p` is outside. `None` when the
    /// sample is degenerate (zero distance, grazing, zero-area shape).
    #[inline]
    pub fn sample_direction(
        &self,
        geometry: &ShapeGeometry,
        ref_p: Vec3,
        u: Vec2,
        u_prim: f32,
    ) -> Option<DirectionSample> {
        if let ShapeGeometry::Sphere(s) = geometry
            && let Some((cos_max, pdf)) = sphere_cone(s, ref_p)
        {
            let to_c = s.center - ref_p;
            let dc = to_c.length();
            let frame = Frame::from_normal(to_c / dc);
            let local = warp::square_to_uniform_cone(u, cos_max);
            let dir = frame.to_world(local).normalize();
            // First root of |ref + t·dir − c| = r, clamped at grazing angles.
            let cos_t = local.z;
            let sin2_t = (1.0 - cos_t * cos_t).max(0.0);
            let h = (s.radius * s.radius - dc * dc * sin2_t).max(0.0).sqrt();
            let dist = dc * cos_t - h;
            let w = ref_p + dir * dist - s.center;
            let sp = s.surface_point_at(Sphere::uv_of_direction(w));
            if !(dist > 0.0) || !pdf.is_finite() {
                return None;
            }
            return Some(DirectionSample {
                p: sp.p,
                n: sp.ng,
                uv: sp.uv,
                dir,
                dist,
                pdf_solid_angle: pdf,
            });
        }
        let ps = self.sample_position(geometry, u, u_prim);
        let d = ps.p - ref_p;
        let dist2 = d.length_squared();
        // `d.length()` is this square root: computed once for the density and the direction.
        let dist = dist2.sqrt();
        let pdf = area_to_solid_angle_along(ps.pdf_area, d, dist2, dist, ps.n);
        if !(pdf > 0.0) {
            return None;
        }
        Some(DirectionSample {
            p: ps.p,
            n: ps.n,
            uv: ps.uv,
            dir: d / dist,
            dist,
            pdf_solid_angle: pdf,
        })
    }

    /// Solid-angle density at `ref_p` with which `sample_direction` produces the surface point
    /// `p` with normal `n` (the first surface point along the ray from `ref_p`).
    pub fn pdf_direction(&self, geometry: &ShapeGeometry, ref_p: Vec3, p: Vec3, n: Vec3) -> f32 {
        if let ShapeGeometry::Sphere(s) = geometry
            && let Some((_, pdf)) = sphere_cone(s, ref_p)
        {
            return if pdf.is_finite() { pdf } else { 0.0 };
        }
        area_to_solid_angle(self.pdf_area(), ref_p, p, n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::accel::{Accel, brute::BruteForce};
    use crate::geometry::primitives;
    use crate::math::{Mat4, Ray};
    use crate::sampling::Pcg32;

    fn shapes() -> Vec<(&'static str, ShapeGeometry, f64)> {
        // (name, shape, crossings of a ray through the shape: 1 for flat and from inside, 2 for
        // a closed shape seen from outside under area sampling, 1 for the sphere's cone).
        let mut rect = primitives::rectangle();
        rect.transform(
            Mat4::from_translation(Vec3::new(0.3, -0.2, 2.0)) * Mat4::from_rotation_x(0.4),
        );
        let mut disk = primitives::disk();
        disk.transform(
            Mat4::from_translation(Vec3::new(-0.5, 0.1, 1.5)) * Mat4::from_scale(Vec3::splat(0.7)),
        );
        let mut cube = primitives::cube();
        cube.transform(
            Mat4::from_translation(Vec3::new(0.0, 2.5, 0.5))
                * Mat4::from_scale(Vec3::new(0.5, 1.0, 0.3)),
        );
        let sphere = Sphere {
            center: Vec3::new(1.0, 1.0, -2.0),
            radius: 0.8,
            flip_normals: false,
        };
        let around = Sphere {
            center: Vec3::new(0.2, 0.0, 0.1),
            radius: 3.0,
            flip_normals: true,
        };
        vec![
            ("rectangle", ShapeGeometry::Mesh(rect), 1.0),
            ("disk", ShapeGeometry::Mesh(disk), 1.0),
            ("cube", ShapeGeometry::Mesh(cube), 2.0),
            ("sphere outside", ShapeGeometry::Sphere(sphere), 1.0),
            ("sphere inside", ShapeGeometry::Sphere(around), 1.0),
        ]
    }

    /// Σ 1/pdf over direction samples estimates the solid angle (times the crossings); uniform
    /// sphere directions that hit the shape count it independently. Both estimators' standard
    /// errors are taken from the samples and the difference must stay within 5 σ.
    #[test]
    fn direction_sampling_integrates_to_the_solid_angle() {
        let ref_p = Vec3::ZERO;
        let n = 200_000;
        for (name, geom, crossings) in shapes() {
            let sampler = ShapeSampler::new(&geom);
            let mut rng = Pcg32::new(17, 3);
            let (mut s1, mut s2) = (0.0f64, 0.0f64);
            for _ in 0..n {
                let u = rng.next_2d();
                let up = rng.next_f32();
                if let Some(ds) = sampler.sample_direction(&geom, ref_p, u, up) {
                    let pdf = sampler.pdf_direction(&geom, ref_p, ds.p, ds.n);
                    assert_eq!(pdf, ds.pdf_solid_angle, "{name}: pdf_direction agrees");
                    assert!((ds.p - ref_p - ds.dir * ds.dist).length() < 1e-4 * (1.0 + ds.dist));
                    let w = 1.0 / pdf as f64;
                    s1 += w;
                    s2 += w * w;
                }
            }
            let est = s1 / n as f64;
            let var_est = (s2 / n as f64 - est * est) / n as f64;
            let accel = BruteForce::new(std::slice::from_ref(&geom));
            let mut rng = Pcg32::new(99, 5);
            let mut hits = 0usize;
            for _ in 0..n {
                let d = warp::square_to_uniform_sphere(rng.next_2d());
                if accel.occluded(&Ray::new(ref_p, d), f32::INFINITY) {
                    hits += 1;
                }
            }
            let p = hits as f64 / n as f64;
            let omega = 4.0 * std::f64::consts::PI * p * crossings;
            let var_omega =
                (4.0 * std::f64::consts::PI * crossings).powi(2) * p * (1.0 - p) / n as f64;
            let sigma = (var_est + var_omega).sqrt();
            assert!(
                (est - omega).abs() < 5.0 * sigma + 1e-4 * omega,
                "{name}: Σ1/pdf = {est}, counted {omega} (σ = {sigma})"
            );
        }
    }

    /// The mean of 1/pdf_area over position samples is the area, and samples lie on the shape.
    #[test]
    fn position_sampling_has_uniform_density_on_the_surface() {
        for (name, geom, _) in shapes() {
            let sampler = ShapeSampler::new(&geom);
            assert!(
                (sampler.area() - geom.area()).abs() < 1e-4 * geom.area(),
                "{name}"
            );
            let mut rng = Pcg32::new(5, 1);
            let (lo, hi) = geom.bounds();
            let mut sum = 0.0f64;
            let n = 10_000;
            for _ in 0..n {
                let ps = sampler.sample_position(&geom, rng.next_2d(), rng.next_f32());
                assert!(
                    ps.p.cmpge(lo - 1e-4).all() && ps.p.cmple(hi + 1e-4).all(),
                    "{name}"
                );
                assert!((ps.n.length() - 1.0).abs() < 1e-4);
                sum += 1.0 / ps.pdf_area as f64;
            }
            assert!((sum / n as f64 - geom.area() as f64).abs() < 1e-4 * geom.area() as f64);
        }
        // Area-proportional triangle choice: a mesh with triangles of areas 1 and 3.
        let mesh = crate::geometry::TriangleMesh {
            positions: vec![
                Vec3::ZERO,
                Vec3::new(2.0, 0.0, 0.0),
                Vec3::new(0.0, 1.0, 0.0),
                Vec3::new(0.0, 0.0, 5.0),
                Vec3::new(6.0, 0.0, 5.0),
                Vec3::new(0.0, 1.0, 5.0),
            ],
            indices: vec![[0, 1, 2], [3, 4, 5]],
            ..Default::default()
        };
        let geom = ShapeGeometry::Mesh(mesh);
        let sampler = ShapeSampler::new(&geom);
        let mut rng = Pcg32::new(8, 8);
        let n = 40_000;
        let upper = (0..n)
            .filter(|_| {
                sampler
                    .sample_position(&geom, rng.next_2d(), rng.next_f32())
                    .p
                    .z
                    > 1.0
            })
            .count();
        // Binomial(n, 3/4): σ ≈ 87; 5 σ.
        assert!((upper as f64 - 0.75 * n as f64).abs() < 5.0 * (n as f64 * 0.75 * 0.25).sqrt());
    }

    #[test]
    fn degenerate_meshes_do_not_panic() {
        let mesh = crate::geometry::TriangleMesh {
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::splat(f32::NAN)],
            indices: vec![[0, 1, 1], [0, 1, 2]],
            ..Default::default()
        };
        let geom = ShapeGeometry::Mesh(mesh);
        let s = ShapeSampler::new(&geom);
        assert_eq!(s.area(), 0.0);
        assert_eq!(
            s.sample_position(&geom, Vec2::splat(0.5), 0.5).pdf_area,
            0.0
        );
        assert!(
            s.sample_direction(&geom, Vec3::Z, Vec2::splat(0.5), 0.5)
                .is_none()
        );
        assert_eq!(s.pdf_direction(&geom, Vec3::Z, Vec3::ZERO, Vec3::Z), 0.0);
    }
}
