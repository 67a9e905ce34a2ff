//! Tests T1–T5 and T8 of docs/algorithms.md §5.11 for the VSL cone integral (`virtual_lights::vsl`),
//! against closed forms and against its own single strategies. Every statistical check states
//! its seed and sample count; the tolerance is 4 standard errors of the estimated mean (a
//! two-sided normal tail of 6·10⁻⁵ per check, so the file's ~60 checks fail by chance with
//! probability below 0.5%), plus the stated deterministic error where there is one.

use render::bsdf::{
    Bsdf, BsdfModel, Diffuse, MicrofacetDistribution, RoughConductor, RoughDielectric, Ward,
};
use render::geometry::SurfacePoint;
use render::math::{Frame, Rgb, Vec2, Vec3};
use render::sampling::Pcg32;
use render::sampling::warp::square_to_cosine_hemisphere;
use std::f32::consts::PI;
use virtual_lights::vpl::Vpl;
use virtual_lights::vsl::ends::{LightEnd, ReceiverEnd};
use virtual_lights::vsl::{ConeEnd, ConeGeometry, Strategies, estimate};

/// Test lobe: f = `scale` (constant) times cos⁺ about `n`, cosine-sampled when `sampled`.
struct Lobe {
    n: Vec3,
    scale: f32,
    sampled: bool,
}

impl ConeEnd for Lobe {
    fn value(&self, w: Vec3) -> Rgb {
        Rgb::splat(self.scale * self.n.dot(w).max(0.0))
    }
    fn pdf(&self, w: Vec3) -> f32 {
        self.n.dot(w).max(0.0) / PI
    }
    fn sample(&self, _u_lobe: f32, u: Vec2) -> Option<Vec3> {
        Some(Frame::from_normal(self.n).to_world(square_to_cosine_hemisphere(u)))
    }
    fn worth_sampling(&self) -> bool {
        self.sampled
    }
}

/// Mean and standard error of `runs` independent estimates (first channel).
fn mean_se(
    receiver: &impl ConeEnd,
    light: &impl ConeEnd,
    geometry: ConeGeometry,
    max_samples: u32,
    strategies: Strategies,
    runs: u32,
    seed: u64,
) -> (f64, f64, f64) {
    let mut rng = Pcg32::new(seed, 0);
    let (mut s, mut s2) = (0.0f64, 0.0f64);
    for _ in 0..runs {
        let v = estimate(
            receiver,
            light,
            Rgb::ONE,
            geometry,
            max_samples,
            strategies,
            &mut rng,
        )
        .radiance
        .x as f64;
        s += v;
        s2 += v * v;
    }
    let n = runs as f64;
    let mean = s / n;
    let var = (s2 / n - mean * mean).max(0.0) * n / (n - 1.0);
    (mean, (var / n).sqrt(), var)
}

fn head_on(d: f32, r: f32) -> ConeGeometry {
    ConeGeometry {
        axis: Vec3::Z,
        dist: d,
        radius: r,
    }
}

/// T1: f ≡ 1 at both ends, facing each other on the axis, Φ = 1:
/// L = 2/(3r²) (1 − c³), c = √(1 − r²/d²) (0 inside the sphere). Seeds 1–5, 4000 estimates of
/// up to 64 samples per strategy each.
#[test]
fn t1_head_on_closed_form() {
    let recv = Lobe {
        n: Vec3::Z,
        scale: 1.0,
        sampled: true,
    };
    let light = Lobe {
        n: -Vec3::Z,
        scale: 1.0,
        sampled: true,
    };
    let r = 1.0f32;
    for (seed, d) in [0.5f32, 1.0, 2.0, 5.0, 20.0].into_iter().enumerate() {
        let (d64, r64) = (d as f64, r as f64);
        let c = if d > r {
            (1.0 - r64 * r64 / (d64 * d64)).sqrt()
        } else {
            0.0
        };
        let exact = 2.0 / (3.0 * r64 * r64) * (1.0 - c * c * c);
        let (m, se, _) = mean_se(
            &recv,
            &light,
            head_on(d, r),
            64,
            Strategies::ALL,
            4000,
            seed as u64 + 1,
        );
        assert!(
            (m - exact).abs() < 4.0 * se + 1e-6 * exact,
            "d/r = {d}: {m} ± {se}, closed form {exact}"
        );
    }
    // The table of docs/algorithms.md §5.11 for d/r = 2 and 5.
    let c2 = (1.0f64 - 0.25).sqrt();
    assert!((2.0 / 3.0 * (1.0 - c2.powi(3)) - 0.233654).abs() < 1e-6);
}

/// T2: far field. Lambertian ends at random orientations facing each other: VSL / VPL → 1 with
/// error O((r/d)²) (≈ s²/4 head-on; allowed s² here), seeds 11–13, 2000 estimates.
#[test]
fn t2_far_field_limit() {
    let mut rng = Pcg32::new(10, 0);
    for (k, s) in [0.2f32, 0.05, 0.01].into_iter().enumerate() {
        let nx = (Vec3::Z + 0.4 * Vec3::new(rng.next_f32(), rng.next_f32(), 0.0)).normalize();
        let ny = (-Vec3::Z + 0.4 * Vec3::new(rng.next_f32(), 0.0, rng.next_f32())).normalize();
        let recv = Lobe {
            n: nx,
            scale: 1.0 / PI,
            sampled: false,
        };
        let light = Lobe {
            n: ny,
            scale: 0.8 / PI,
            sampled: false,
        };
        let d = 3.0;
        let g = ConeGeometry {
            axis: Vec3::Z,
            dist: d,
            radius: s * d,
        };
        let vpl = (recv.value(Vec3::Z).x * light.value(-Vec3::Z).x / (d * d)) as f64;
        let (m, se, _) = mean_se(&recv, &light, g, 64, Strategies::ALL, 2000, 11 + k as u64);
        let ratio = m / vpl;
        assert!(
            (ratio - 1.0).abs() < (s * s) as f64 + 4.0 * se / vpl,
            "s = {s}: VSL/VPL = {ratio} (± {})",
            se / vpl
        );
    }
}

/// T3: bounded near field. Lambertian ρ = 1 at both ends (sup f = 1/π, albedo 1):
/// L ≤ Φ/(πr²) · 1/π for every receiver, here at random points inside and around the sphere
/// (seed 21; 500 estimates per point, the bound checked against mean − 4 SE).
#[test]
fn t3_near_field_bound() {
    let mut rng = Pcg32::new(21, 0);
    let r = 0.5f32;
    let bound = 1.0 / (PI * r * r) / PI;
    let mut largest = 0.0f64;
    for i in 0..40 {
        let d = 0.05 + 1.5 * rng.next_f32();
        let tilt = Vec3::new(rng.next_f32() - 0.5, rng.next_f32() - 0.5, 0.0);
        let recv = Lobe {
            n: (Vec3::Z + tilt).normalize(),
            scale: 1.0 / PI,
            sampled: true,
        };
        let light = Lobe {
            n: (-Vec3::Z + Vec3::new(tilt.y, tilt.x, 0.0)).normalize(),
            scale: 1.0 / PI,
            sampled: true,
        };
        let (m, se, _) = mean_se(
            &recv,
            &light,
            head_on(d, r),
            32,
            Strategies::ALL,
            500,
            100 + i,
        );
        assert!(
            m - 4.0 * se <= bound as f64,
            "d = {d}: {m} ± {se} > {bound}"
        );
        largest = largest.max(m / bound as f64);
    }
    // The bound is nearly reached head-on inside the sphere (2/3 of it for f = cos⁺ ends).
    assert!(largest > 0.3, "largest fraction of the bound {largest}");
}

/// T4: exact energy conservation. A Lambertian VSL (ρ = 0.7, lit head-on) at the centre of a
/// sphere of radius R ≥ r: the power received over the sphere, ∫_A ∫_cone Φ/(πr²) f_y cos θ_y
/// cos θ_x dω dA, equals ρΦ for every R. Receivers uniform on the sphere facing inwards,
/// f_x ≡ 1; seeds 31–34, 20 000 receivers, one estimate of up to 16 samples each.
#[test]
fn t4_energy_conservation_in_a_closed_sphere() {
    let rho = 0.7f32;
    let r = 1.0f32;
    for (k, big_r) in [1.0f32, 2.0, 5.0, 20.0].into_iter().enumerate() {
        let mut pos = Pcg32::new(31 + k as u64, 1);
        let mut rng = Pcg32::new(31 + k as u64, 2);
        let light = Lobe {
            n: Vec3::Z,
            scale: rho / PI,
            sampled: true,
        };
        let n = 20_000;
        let (mut s, mut s2) = (0.0f64, 0.0f64);
        for _ in 0..n {
            let u = pos.next_2d();
            let z = 1.0 - 2.0 * u.x;
            let rr = (1.0 - z * z).max(0.0).sqrt();
            let dir = Vec3::new(rr * (2.0 * PI * u.y).cos(), rr * (2.0 * PI * u.y).sin(), z);
            // Receiver at R·dir, normal −dir; the light at the origin.
            let recv = Lobe {
                n: -dir,
                scale: 1.0,
                sampled: true,
            };
            let g = ConeGeometry {
                axis: -dir,
                dist: big_r,
                radius: r,
            };
            let e = estimate(&recv, &light, Rgb::ONE, g, 16, Strategies::ALL, &mut rng);
            let p = (4.0 * PI * big_r * big_r * e.radiance.x) as f64;
            s += p;
            s2 += p * p;
        }
        let mean = s / n as f64;
        let se = ((s2 / n as f64 - mean * mean) / n as f64).sqrt();
        assert!(
            (mean - rho as f64).abs() < 4.0 * se,
            "R = {big_r}: received {mean} ± {se}, emitted {rho}"
        );
    }
}

fn lambert(rho: f32) -> Bsdf {
    Bsdf::new(BsdfModel::Diffuse(Diffuse {
        reflectance: Rgb::splat(rho).into(),
    }))
}

fn ggx(alpha: f32) -> Bsdf {
    Bsdf::new(BsdfModel::RoughConductor(RoughConductor {
        distribution: MicrofacetDistribution::Ggx,
        alpha_u: alpha.into(),
        alpha_v: alpha.into(),
        eta: Rgb::new(0.2, 0.9, 1.1),
        k: Rgb::new(3.9, 2.4, 2.2),
        specular_reflectance: Rgb::ONE.into(),
        sample_visible: true,
    }))
}

fn ward(alpha: f32) -> Bsdf {
    Bsdf::new(BsdfModel::Ward(Ward {
        alpha_u: alpha,
        alpha_v: alpha,
        diffuse_reflectance: Rgb::splat(0.1).into(),
        specular_reflectance: Rgb::splat(0.6).into(),
    }))
}

/// A surface point at `p` with normal `n` (tangent frame from the normal).
fn surface(p: Vec3, n: Vec3) -> SurfacePoint {
    SurfacePoint {
        p,
        ng: n,
        shading: Frame::from_normal(n),
        ns_base: n,
        uv: Vec2::ZERO,
    }
}

fn vpl_at(p: Vec3, n: Vec3, w_in: Vec3) -> Vpl {
    let f = Frame::from_normal(n);
    Vpl {
        position: p,
        normal_geometric: n,
        normal_shading: n,
        tangent_shading: f.s,
        normal_base: n,
        uv: Vec2::ZERO,
        w_in,
        power: Rgb::ONE,
        shape: 0,
        bounce: 1,
        path: 0,
    }
}

/// T5: each single strategy and the MIS combination agree in expectation, for glossy pairs
/// through the renderer's own ends (receiver and light BSDFs as the integrator uses them), and
/// the MIS estimate's variance is within 2× of the best single strategy's (measured: 0.5–1.02×;
/// only strategies whose end is not Lambertian are used, and in MIS only lobes more
/// concentrated than the cone). The receiver looks
/// along the mirror direction of the light, where the glossy lobes meet the cone. Seeds 41+,
/// 3000 estimates of up to 16 samples per strategy.
#[test]
fn t5_single_strategies_agree_with_mis() {
    let pairs: Vec<(&str, Bsdf, Bsdf)> = vec![
        ("ggx 0.05 / lambert", ggx(0.05), lambert(0.8)),
        ("ggx 0.3 / lambert", ggx(0.3), lambert(0.8)),
        ("ggx 1.0 / lambert", ggx(1.0), lambert(0.8)),
        ("lambert / ggx 0.3", lambert(0.8), ggx(0.3)),
        ("ward 0.1 / lambert", ward(0.1), lambert(0.8)),
        ("ggx 0.3 / ward 0.2", ggx(0.3), ward(0.2)),
    ];
    let x = surface(Vec3::ZERO, Vec3::Z);
    let y_pos = Vec3::new(0.6, 0.0, 1.0);
    let axis = y_pos.normalize();
    // Eye along the mirror of the axis; light arriving at y from above-behind, so that its
    // glossy lobe points back towards x.
    let wo_world = Vec3::new(-axis.x, -axis.y, axis.z);
    let n_y = Vec3::new(-0.3, 0.0, -1.0).normalize();
    let w_in = (-axis - 2.0 * (-axis).dot(n_y) * n_y).normalize() * -1.0;
    let w_in = if w_in.dot(n_y) > 0.0 { w_in } else { -w_in };
    let geometry = ConeGeometry {
        axis,
        dist: y_pos.length(),
        radius: 0.4,
    };
    for (k, (name, bx, by)) in pairs.iter().enumerate() {
        let recv = ReceiverEnd::new(&x, bx, x.shading.to_local(wo_world));
        let light = LightEnd::new(&vpl_at(y_pos, n_y, w_in), by).unwrap();
        let seed = 41 + 10 * k as u64;
        let (m_all, se_all, var_all) =
            mean_se(&recv, &light, geometry, 16, Strategies::ALL, 3000, seed);
        assert!(m_all > 0.0, "{name}: no energy");
        let mut singles = vec![(
            "cone",
            Strategies {
                cone: true,
                receiver: false,
                light: false,
            },
        )];
        if recv.worth_sampling() {
            singles.push((
                "receiver",
                Strategies {
                    cone: false,
                    receiver: true,
                    light: false,
                },
            ));
        }
        if light.worth_sampling() {
            singles.push((
                "light",
                Strategies {
                    cone: false,
                    receiver: false,
                    light: true,
                },
            ));
        }
        let mut best_var = f64::INFINITY;
        for (j, (label, st)) in singles.into_iter().enumerate() {
            let (m, se, var) = mean_se(&recv, &light, geometry, 16, st, 3000, seed + 1 + j as u64);
            let tol = 4.0 * (se * se + se_all * se_all).sqrt();
            assert!(
                (m - m_all).abs() < tol,
                "{name}: {label} only {m} ± {se} vs MIS {m_all} ± {se_all}"
            );
            best_var = best_var.min(var);
        }
        assert!(
            var_all < 2.0 * best_var,
            "{name}: MIS variance {var_all} vs best single {best_var}"
        );
    }
}

/// T8: swapping the receiver's and the light's (reciprocal, isotropic) BSDFs, with the eye and
/// light directions mirrored through the plane halfway between the two points, gives the same
/// value (catches swapped arguments and cosines). Head-on geometry; seeds 81–84, 4000 estimates.
#[test]
fn t8_swapping_the_ends_mirrors_the_value() {
    let d = 1.5f32;
    let x = surface(Vec3::ZERO, Vec3::Z);
    let y_pos = Vec3::new(0.0, 0.0, d);
    let n_y = -Vec3::Z;
    let mirror = |w: Vec3| Vec3::new(w.x, w.y, -w.z);
    let wo = Vec3::new(0.3, 0.2, 0.93).normalize(); // at x, above its surface
    let w_in = Vec3::new(-0.5, 0.1, -0.86).normalize(); // at y, on its lit side (−z)
    let geometry = head_on(d, 0.6);
    for (k, (a, b)) in [(ggx(0.2), ward(0.3)), (ggx(0.5), lambert(0.6))]
        .iter()
        .enumerate()
    {
        let seed = 81 + 2 * k as u64;
        let recv1 = ReceiverEnd::new(&x, a, x.shading.to_local(wo));
        let light1 = LightEnd::new(&vpl_at(y_pos, n_y, w_in), b).unwrap();
        let (m1, se1, _) = mean_se(&recv1, &light1, geometry, 32, Strategies::ALL, 4000, seed);
        let recv2 = ReceiverEnd::new(&x, b, x.shading.to_local(mirror(w_in)));
        let light2 = LightEnd::new(&vpl_at(y_pos, n_y, mirror(wo)), a).unwrap();
        let (m2, se2, _) = mean_se(
            &recv2,
            &light2,
            geometry,
            32,
            Strategies::ALL,
            4000,
            seed + 1,
        );
        assert!(m1 > 0.0);
        assert!(
            (m1 - m2).abs() < 4.0 * (se1 * se1 + se2 * se2).sqrt(),
            "pair {k}: {m1} ± {se1} vs swapped {m2} ± {se2}"
        );
    }
}

/// No light through a thin two-sided sheet: a VSL lit from below the plane z = 0 does not reach
/// a receiver just above it, within its radius (the centre-behind culling of `estimate`), while
/// a receiver on a floor below the sheet, facing its lit side, does receive light.
#[test]
fn no_leak_through_a_two_sided_sheet() {
    let sheet = Bsdf {
        two_sided: true,
        ..ggx(0.25)
    };
    let vsl = vpl_at(Vec3::ZERO, Vec3::Z, -Vec3::Z); // lit from below
    let light = LightEnd::new(&vsl, &sheet).unwrap();
    let mut rng = Pcg32::new(91, 0);
    for (p, wo, lit) in [
        (
            Vec3::new(0.05, 0.0, 0.001),
            Vec3::new(0.3, 0.0, 0.95),
            false,
        ),
        (Vec3::new(0.05, 0.0, -0.15), Vec3::new(0.3, 0.0, 0.95), true),
    ] {
        let x = surface(p, Vec3::Z);
        let recv = ReceiverEnd::new(&x, &sheet, x.shading.to_local(wo.normalize()));
        let to = vsl.position - p;
        let g = ConeGeometry {
            axis: to.normalize(),
            dist: to.length(),
            radius: 0.2,
        };
        let e = estimate(&recv, &light, Rgb::ONE, g, 32, Strategies::ALL, &mut rng);
        assert_eq!(e.radiance.x > 0.0, lit, "receiver at {p}: {:?}", e.radiance);
    }
}

/// `LightEnd::behind_of` (asked before a light end is built, to skip the pairs `estimate` culls)
/// is the built end's `behind`, for a reflecting and a rough transmitting BSDF: 2 000 random normals,
/// arriving and leaving directions (seed 61); both answers occur for the reflector, and a
/// transmitting end is never behind.
#[test]
fn behind_of_is_the_built_light_ends_behind() {
    let glass = Bsdf::new(BsdfModel::RoughDielectric(RoughDielectric {
        distribution: MicrofacetDistribution::Ggx,
        alpha_u: 0.2.into(),
        alpha_v: 0.2.into(),
        sample_visible: true,
        eta: 1.5,
        specular_reflectance: Rgb::ONE.into(),
        specular_transmittance: Rgb::ONE.into(),
    }));
    let mut rng = Pcg32::new(61, 1);
    let mut unit = || {
        let u = Vec2::new(rng.next_f32(), rng.next_f32());
        let z = 1.0 - 2.0 * u.x;
        let r = (1.0 - z * z).max(0.0).sqrt();
        let phi = 2.0 * PI * u.y;
        Vec3::new(r * phi.cos(), r * phi.sin(), z)
    };
    let reflector = lambert(0.5);
    let mut behind = [0usize; 2];
    for _ in 0..2000 {
        let (n, w_in, u) = (unit(), unit(), unit());
        let v = vpl_at(Vec3::ZERO, n, w_in);
        for (b, bsdf) in [&reflector, &glass].into_iter().enumerate() {
            let Some(end) = LightEnd::new(&v, bsdf) else {
                continue;
            };
            assert_eq!(
                LightEnd::behind_of(&v, bsdf, u),
                end.behind(u),
                "n {n:?}, w_in {w_in:?}, u {u:?}, bsdf {b}"
            );
            behind[b] += end.behind(u) as usize;
        }
    }
    assert!(
        behind[0] > 500 && behind[0] < 1500,
        "{} of 2000 behind",
        behind[0]
    );
    assert_eq!(behind[1], 0);
}

/// Two Lambertian ends integrated in closed form (`vsl::cosine_lobes_integral`): wherever
/// `estimate` draws no samples for a near-field pair, its value is the cone integral of the
/// ends' own `value`s, Φ/(πr²) ∫_cone value_x(ω) value_y(−ω) dω, by adaptive Gauss–Legendre
/// quadrature over the cone (absolute tolerance 10⁻⁹ of the cone's solid angle per cell; the
/// closed form in f32 is allowed 2·10⁻⁴ relative). One- and two-sided ends, shading normals
/// up to ~25° off the geometric ones (so the light's adjoint factor and its two regions
/// differ), r/d from 0.02 to 0.95; seed 71, 300 pairs. Pairs whose cone crosses a horizon must
/// be sampled, and both kinds must occur; `LightEnd::cosine_lobe_of` (asked before an end is
/// built) must be the built end's lobe, and each lobe's `value` its end's (16 random
/// directions per pair, 10⁻⁶ relative).
#[test]
fn lambertian_pairs_in_closed_form_equal_the_cone_quadrature() {
    use testkit::quadrature::integrate_cell;
    let mut rng = Pcg32::new(71, 0);
    let unit = |rng: &mut Pcg32| {
        let u = rng.next_2d();
        let z = 1.0 - 2.0 * u.x;
        let s = (1.0 - z * z).max(0.0).sqrt();
        Vec3::new(s * (2.0 * PI * u.y).cos(), s * (2.0 * PI * u.y).sin(), z)
    };
    let (mut closed, mut sampled) = (0, 0);
    for k in 0..300 {
        let two_sided = k % 2 == 1;
        let bsdf = |rho: f32| Bsdf {
            two_sided,
            ..lambert(rho)
        };
        let (bsdf_x, bsdf_y) = (bsdf(0.8), bsdf(0.5));
        let ng_x = unit(&mut rng);
        let ns_x = (ng_x + 0.4 * unit(&mut rng)).normalize();
        let x = SurfacePoint {
            shading: Frame::from_normal(ns_x),
            ns_base: ns_x,
            ..surface(Vec3::ZERO, ng_x)
        };
        // The eye and the light on random sides, the light's centre mostly in front.
        let wo_local = Frame::from_normal(ns_x).to_local(unit(&mut rng));
        let axis = (ns_x * wo_local.z.signum() + 0.8 * unit(&mut rng)).normalize();
        let dist = 0.5 + 2.0 * rng.next_f32();
        let ratio = 0.02 + 0.93 * rng.next_f32();
        let ng_y = unit(&mut rng);
        let ns_y = (ng_y + 0.4 * unit(&mut rng)).normalize();
        let w_in = (-axis + 0.9 * unit(&mut rng)).normalize();
        let v = Vpl {
            normal_geometric: ng_y,
            normal_shading: ns_y,
            tangent_shading: Frame::from_normal(ns_y).s,
            normal_base: ns_y,
            ..vpl_at(axis * dist, ng_y, w_in)
        };
        let geometry = ConeGeometry {
            axis,
            dist,
            radius: ratio * dist,
        };
        let receiver = ReceiverEnd::new(&x, &bsdf_x, wo_local);
        let Some(light) = LightEnd::new(&v, &bsdf_y) else {
            continue;
        };
        // What the integrator asks before building the end is the built end's lobe, and a
        // lobe's value is its end's in every direction (sampled pairs evaluate the lobes).
        assert_eq!(LightEnd::cosine_lobe_of(&v, &bsdf_y), light.cosine_lobe());
        if let (Some(lx), Some(ly)) = (receiver.cosine_lobe(), light.cosine_lobe()) {
            for _ in 0..16 {
                let w = unit(&mut rng);
                for (lobe, end) in [
                    (lx.value(w), receiver.value(w)),
                    (ly.value(w), light.value(w)),
                ] {
                    assert!(
                        (lobe - end).abs().max_element() <= 1e-6 * end.max_element() + 1e-12,
                        "pair {k}: lobe {lobe}, end {end} at {w}"
                    );
                }
            }
        }
        let e = estimate(
            &receiver,
            &light,
            Rgb::ONE,
            geometry,
            16,
            Strategies::ALL,
            &mut rng,
        );
        if e.samples > 0 {
            sampled += 1;
            continue;
        }
        let culled = receiver.behind(axis) || light.behind(-axis);
        if culled {
            continue;
        }
        closed += 1;
        let t = geometry.one_minus_cos_max() as f64;
        let frame = Frame::from_normal(axis);
        let f = |w: [f64; 3]| {
            let w = frame.to_world(Vec3::new(w[0] as f32, w[1] as f32, w[2] as f32));
            (receiver.value(w).x * light.value(-w).x) as f64
        };
        let omega = 2.0 * std::f64::consts::PI * t;
        let quad = integrate_cell(
            &f,
            0.0,
            (1.0 - t).acos(),
            0.0,
            2.0 * std::f64::consts::PI,
            1e-9 * omega,
        );
        let r = geometry.radius as f64;
        let expected = quad / (std::f64::consts::PI * r * r);
        let got = e.radiance.x as f64;
        assert!(
            (got - expected).abs() <= 2e-4 * expected.abs() + 1e-9,
            "pair {k}: closed form {got}, quadrature {expected} (r/d {ratio}, two-sided {two_sided})"
        );
    }
    assert!(
        closed >= 30 && sampled >= 30,
        "closed form {closed}, sampled {sampled}: both kinds must be exercised"
    );
}
