//! The contribution of one virtual spherical light (Hašan, Křivánek, Walter, Bala, "Virtual
//! Spherical Lights for Many-Light Rendering of Glossy Scenes", SIGGRAPH Asia 2009;
//! docs/algorithms.md §5).
//!
//! A VSL is a VPL (position y, power Φ, BSDF f_y, incident direction ω_in) whose power is spread
//! over a sphere of radius r. Its reflected radiance at a receiver x is the integral over the cone
//! of directions ω (at x, solid angle measure) that the sphere subtends,
//!
//! L = V(x, y) · Φ / (π r²) · ∫_cone f_x(ω → ω_o) cos θ_x · f_y(ω_in → −ω) cos θ_y dω,
//!
//! with the half-angle θ_max = asin(min(1, r/d)) about ω_c = (y − x)/d (the hemisphere about ω_c
//! when x is inside the sphere, §5.3), and visibility tested once, to the centre (§5.7).
//!
//! The integral is estimated with three strategies over the same variable ω — uniform cone
//! sampling, sampling f_x, and sampling f_y (ω = −u for a sampled light direction u, no
//! Jacobian), each stratified by its own scrambling of a (0, 2) sequence — combined with the
//! balance heuristic in its multi-sample form (Veach 1997, §9.2): every sample is divided by
//! Σ_t n_t p_t(ω), with the pdfs of all strategies in use evaluated for every sample inside the
//! cone (outside it the integrand is zero, §5.5). A Lambertian end draws no samples (n_t = 0):
//! cone sampling already follows its cosine closely; nor does a lobe broader than the cone at
//! its axis ([`LOBE_CONCENTRATION`]). The sample
//! count per strategy grows with the cone, n = ⌈n_max √(1 − cos θ_max)⌉ clamped to [1, n_max]
//! (§5.6), and for r/d below [`FAR_FIELD_RATIO`] the VPL formula is used (relative difference
//! ≈ (r/d)²/4, §5.4). Two Lambertian ends whose cosine lobes cover the whole cone draw no
//! samples either: the integral of two linear functions over a cone is known in closed form
//! ([`cosine_lobes_integral`]), so those pairs are exact and cheap. A pair whose centres are
//! behind either surface is culled (see [`estimate`]).
//!
//! The approximations behind the integral (§5.2): the surfaces inside the sphere are replaced by
//! the VPL's own plane, normal and BSDF; all of its light arrives from ω_in; visibility is the
//! centre's; the sphere's cone weighted by cos θ_y stands in for the disc that carries the power;
//! illumination is blurred over about r (bias O(r²) where it is smooth, more near creases).
//!
//! The two ends are abstract ([`ConeEnd`]): a surface with its BSDF in a renderer, or the
//! constant and analytic lobes the tests use.

pub mod ends;
pub mod radius;

use render::math::{Frame, Rgb, Vec2, Vec3};
use render::sampling::Pcg32;
use render::sampling::sobol::sobol_2d;
use std::f32::consts::PI;

/// Below this r/d the VSL is evaluated as a VPL (relative difference ≈ 2.5·10⁻⁷).
pub const FAR_FIELD_RATIO: f32 = 1e-3;

/// A BSDF strategy is used when its density at the cone's axis exceeds this multiple of the
/// uniform cone density 1/Ω.
pub const LOBE_CONCENTRATION: f32 = 1.0;

/// One end of a VSL–receiver pair, seen through world-space unit directions that point away
/// from its surface.
pub trait ConeEnd {
    /// f · cos θ for direction `w`: at the receiver f_x(w → ω_o) |cos θ_x|, at the light
    /// f_y(ω_in → w) |cos θ_y| (with the adjoint shading correction).
    fn value(&self, w: Vec3) -> Rgb;
    /// Solid-angle density with which [`ConeEnd::sample`] draws `w`.
    fn pdf(&self, w: Vec3) -> f32;
    /// A direction drawn from this end's BSDF (`None` when the draw fails).
    fn sample(&self, u_lobe: f32, u: Vec2) -> Option<Vec3>;
    /// Whether sampling this end adds anything to cone sampling (false for Lambertian lobes).
    fn worth_sampling(&self) -> bool;
    /// Whether the other end's centre, in direction `axis`, lies behind this end's surface,
    /// where it neither reflects nor transmits (then the pair exchanges no light).
    fn behind(&self, _axis: Vec3) -> bool {
        false
    }
    /// This end's value as a cosine lobe, when it is one ([`CosineLobe`]; a Lambertian
    /// surface's): then a cone inside the lobe's region is integrated in closed form.
    fn cosine_lobe(&self) -> Option<CosineLobe> {
        None
    }
}

/// An end whose value is k (w·m) for every direction w with w·m > 0 and w·v > 0 (`m`, `v`
/// unit): a Lambertian surface, k its ρ/π (times the light's adjoint factor), m the normal of
/// its cosine, v the side of the shading plane where its BSDF is not zero.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CosineLobe {
    pub k: Rgb,
    pub m: Vec3,
    pub v: Vec3,
}

impl CosineLobe {
    /// The end's value in direction `w` everywhere, not only inside the region: k |w·m| on the
    /// side of the shading plane where the BSDF is not zero (w·v > 0), 0 on the other — a
    /// Lambertian end's `value` without its BSDF's dispatch and texture lookup.
    #[inline]
    pub fn value(&self, w: Vec3) -> Rgb {
        if w.dot(self.v) > 0.0 {
            self.k * w.dot(self.m).abs()
        } else {
            Rgb::ZERO
        }
    }
}

/// The cone integral of two cosine lobes, ∫_cone k_x (ω·m_x) · k_y (−ω·m_y) dω, when the cone
/// (about `axis`, 1 − cos θ_max = `t`) lies inside both regions — the light's seen at −ω —
/// so that both factors are the linear functions they are there: with the cone's second moment
/// ∫ ω ωᵀ dω = A·aaᵀ + B·(I − aaᵀ), A = ∫ (ω·a)² dω = 2πt(3 − 3t + t²)/3 and
/// B = (Ω − A)/2 = πt²(3 − t)/3 (Ω = 2πt; both written without cancellation for small cones),
/// the integral is k_x k_y [B (m_x·q) + (A − B)(m_x·a)(q·a)], q = −m_y. A cone lies inside
/// {ω·v > 0} when a·v > sin θ_max. `None` when the cone reaches outside a region (then it is
/// sampled).
pub fn cosine_lobes_integral(x: &CosineLobe, y: &CosineLobe, axis: Vec3, t: f32) -> Option<Rgb> {
    let sin_max = (t * (2.0 - t)).max(0.0).sqrt();
    let inside = |v: Vec3| axis.dot(v) > sin_max;
    if !(inside(x.m) && inside(x.v) && inside(-y.m) && inside(-y.v)) {
        return None;
    }
    let a = 2.0 * PI * t * (3.0 - t * (3.0 - t)) / 3.0;
    let b = PI * t * t * (3.0 - t) / 3.0;
    let q = -y.m;
    let integral = b * x.m.dot(q) + (a - b) * x.m.dot(axis) * q.dot(axis);
    Some(x.k * y.k * integral)
}

/// What [`estimate`] returns, before visibility, for a pair it does not cull whose ends are
/// the cosine lobes `x` (receiver) and `y` (light), where it takes the closed form
/// ([`cosine_lobes_integral`]) rather than sampling; `None` where it would not (degenerate
/// geometry, the far field, a cone outside a lobe's region). A caller with the lobes at hand
/// can ask before building the ends.
pub fn cosine_lobes_estimate(
    x: &CosineLobe,
    y: &CosineLobe,
    power: Rgb,
    geometry: &ConeGeometry,
) -> Option<Rgb> {
    let near = geometry.dist > 0.0
        && geometry.radius > 0.0
        && geometry.axis.is_finite()
        && geometry.ratio() >= FAR_FIELD_RATIO;
    if !near {
        return None;
    }
    let f = cosine_lobes_integral(x, y, geometry.axis, geometry.one_minus_cos_max())?;
    let radiance = f * (power / (PI * geometry.radius * geometry.radius));
    Some(if radiance.is_finite() {
        radiance
    } else {
        Rgb::ZERO
    })
}

/// Which strategies to use (all three in rendering; single ones to test the combination).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Strategies {
    pub cone: bool,
    pub receiver: bool,
    pub light: bool,
}

impl Strategies {
    /// Cone, receiver-BSDF and light-BSDF sampling.
    pub const ALL: Self = Self {
        cone: true,
        receiver: true,
        light: true,
    };
}

/// The geometry of one pair: receiver → light direction, distance, and the light's radius.
#[derive(Clone, Copy, Debug)]
pub struct ConeGeometry {
    /// Unit direction from the receiver to the VSL's centre (ω_c).
    pub axis: Vec3,
    /// Distance d from the receiver to the centre.
    pub dist: f32,
    /// The sphere's radius r.
    pub radius: f32,
}

impl ConeGeometry {
    /// r/d capped at 1 (the receiver inside the sphere sees the whole hemisphere about ω_c).
    #[inline]
    pub fn ratio(&self) -> f32 {
        (self.radius / self.dist).min(1.0)
    }

    /// 1 − cos θ_max, computed stably as s² / (1 + √(1 − s²)).
    #[inline]
    pub fn one_minus_cos_max(&self) -> f32 {
        let s = self.ratio();
        if s >= 1.0 {
            1.0
        } else {
            s * s / (1.0 + (1.0 - s * s).sqrt())
        }
    }

    /// Solid angle of the cone, 2π (1 − cos θ_max).
    #[inline]
    pub fn solid_angle(&self) -> f32 {
        2.0 * PI * self.one_minus_cos_max()
    }
}

/// The estimate of one VSL's contribution, before visibility.
#[derive(Clone, Copy, Debug)]
pub struct VslEstimate {
    pub radiance: Rgb,
    /// Directions drawn (over all strategies); 0 for the far-field formula, a culled pair or
    /// one integrated in closed form ([`cosine_lobes_integral`]).
    pub samples: u32,
}

/// Samples per strategy for a cone with 1 − cos θ_max = `one_minus_cos`.
#[inline]
pub fn samples_per_strategy(one_minus_cos: f32, max_samples: u32) -> u32 {
    let n = (max_samples as f32 * one_minus_cos.max(0.0).sqrt()).ceil();
    (n as u32).clamp(1, max_samples.max(1))
}

/// Direction in the cone about `frame`'s normal with 1 − cos θ_max = `one_minus_cos`, uniform in
/// solid angle, from `u` ∈ [0, 1)².
#[inline]
fn cone_direction(frame: &Frame, one_minus_cos: f32, u: Vec2) -> Vec3 {
    // 1 − cos θ = u₁ (1 − cos θ_max), and sin θ from it without cancellation.
    let a = u.x * one_minus_cos;
    let cos_theta = 1.0 - a;
    let sin_theta = (a * (2.0 - a)).max(0.0).sqrt();
    let phi = 2.0 * PI * u.y;
    frame.to_world(Vec3::new(
        sin_theta * phi.cos(),
        sin_theta * phi.sin(),
        cos_theta,
    ))
}

/// Whether [`estimate`] culls a pair before integrating: a pair in the near field (r/d at
/// least [`FAR_FIELD_RATIO`]) with either centre behind the other's surface — `receiver_behind`
/// the receiver's [`ConeEnd::behind`] at the axis, `light_behind` the light's at −axis. A
/// caller can ask before building a light end.
pub fn culled_at_centres(
    geometry: &ConeGeometry,
    receiver_behind: bool,
    light_behind: bool,
) -> bool {
    geometry.ratio() >= FAR_FIELD_RATIO && (receiver_behind || light_behind)
}

/// Estimates the contribution of a VSL of power `power` to the receiver (before visibility),
/// with at most `max_samples` samples per strategy.
pub fn estimate(
    receiver: &impl ConeEnd,
    light: &impl ConeEnd,
    power: Rgb,
    geometry: ConeGeometry,
    max_samples: u32,
    strategies: Strategies,
    rng: &mut Pcg32,
) -> VslEstimate {
    let none = VslEstimate {
        radiance: Rgb::ZERO,
        samples: 0,
    };
    let axis = geometry.axis;
    if !(geometry.dist > 0.0) || !(geometry.radius > 0.0) || !axis.is_finite() {
        return none;
    }
    let s = geometry.ratio();
    if s < FAR_FIELD_RATIO {
        // Far field: the unclamped VPL formula (docs/algorithms.md §5.4).
        let radiance =
            power * receiver.value(axis) * light.value(-axis) / (geometry.dist * geometry.dist);
        return VslEstimate {
            radiance,
            samples: 0,
        };
    }
    // Cull the pair when either centre is behind the other's surface. docs/algorithms.md §5.7 weighs culling only
    // when the whole cone is below a horizon, but the cone integral knows nothing of positions:
    // a VPL on the lit inside of a thin two-sided shell (a lamp shade) would then light points
    // on the outside that lie within r of it, through the surface — on veach-bidir such leaks
    // made pixels 100× too bright. Testing the centres (as the public ports do) removes them,
    // at the price of the part of a cone that straddles a horizon.
    if culled_at_centres(&geometry, receiver.behind(axis), light.behind(-axis)) {
        return none;
    }
    let one_minus_cos = geometry.one_minus_cos_max();
    let all = strategies == Strategies::ALL;
    // Two Lambertian ends whose lobes cover the cone: the integral is known exactly, so no
    // direction is drawn (forced single strategies still sample, to be tested as such).
    // The light's lobe is asked for only when the receiver has one (it costs a texture lookup).
    let lobes = if all {
        receiver
            .cosine_lobe()
            .and_then(|x| light.cosine_lobe().map(|y| (x, y)))
    } else {
        None
    };
    if let Some((x, y)) = &lobes
        && let Some(radiance) = cosine_lobes_estimate(x, y, power, &geometry)
    {
        return VslEstimate {
            radiance,
            samples: 0,
        };
    }
    let cos_max = 1.0 - one_minus_cos;
    let n = samples_per_strategy(one_minus_cos, max_samples);
    let p_cone = 1.0 / (2.0 * PI * one_minus_cos);
    // A BSDF strategy draws samples only where its lobe is more concentrated than the cone at
    // the cone's axis; a broader lobe mostly misses the cone, and its few hits would dilute the
    // stratified cone estimate (T5). Only the cone is always used — unless the caller forces
    // single strategies. The choice depends on the geometry alone, so the estimate stays
    // unbiased.
    let concentrated = |p_axis: f32| !all || p_axis > LOBE_CONCENTRATION * p_cone;
    let n_cone = if strategies.cone { n } else { 0 };
    let n_recv =
        if strategies.receiver && receiver.worth_sampling() && concentrated(receiver.pdf(axis)) {
            n
        } else {
            0
        };
    let n_light = if strategies.light && light.worth_sampling() && concentrated(light.pdf(-axis)) {
        n
    } else {
        0
    };
    if n_cone + n_recv + n_light == 0 {
        return none;
    }
    let frame = Frame::from_normal(axis);
    // The balance-heuristic contribution of direction w: F(w) / Σ_t n_t p_t(w).
    let weighted = |w: Vec3| -> Rgb {
        if !(w.dot(axis) >= cos_max) {
            return Rgb::ZERO; // outside the cone: F = 0 (its pdfs would only divide zero)
        }
        // Two Lambertian ends whose cone crosses a horizon: their lobes are their values.
        let f = match &lobes {
            Some((x, y)) => x.value(w) * y.value(-w),
            None => receiver.value(w) * light.value(-w),
        };
        if f == Rgb::ZERO {
            return Rgb::ZERO;
        }
        let mut denom = n_cone as f32 * p_cone;
        if n_recv > 0 {
            denom += n_recv as f32 * receiver.pdf(w);
        }
        if n_light > 0 {
            denom += n_light as f32 * light.pdf(-w);
        }
        if denom > 0.0 && denom.is_finite() {
            f / denom
        } else {
            Rgb::ZERO
        }
    };
    // Every strategy draws its 2D points from its own scrambling of the (0, 2) sequence: a
    // stratified cone estimate alone is very precise for broad lobes, and unstratified BSDF
    // samples beside it would add more variance than the combination removes
    // (A random XOR scramble keeps each point uniformly distributed, and the lobe choice is
    // stratified by a random rotation of i/n, so each sample is still drawn from its p_t.)
    let mut sum = Rgb::ZERO;
    let mut scramble = || [rng.next_u32(), rng.next_u32()];
    let (sc_cone, sc_recv, sc_light) = (scramble(), scramble(), scramble());
    let (shift_recv, shift_light) = (rng.next_f32(), rng.next_f32());
    let rotated = |i: u32, n: u32, shift: f32| {
        let u = i as f32 / n as f32 + shift;
        let u = u - u.floor();
        if u < 1.0 { u } else { 0.0 }
    };
    for i in 0..n_cone {
        sum += weighted(cone_direction(&frame, one_minus_cos, sobol_2d(i, sc_cone)));
    }
    for i in 0..n_recv {
        let u_lobe = rotated(i, n_recv, shift_recv);
        if let Some(w) = receiver.sample(u_lobe, sobol_2d(i, sc_recv)) {
            sum += weighted(w);
        }
    }
    for i in 0..n_light {
        let u_lobe = rotated(i, n_light, shift_light);
        if let Some(u_dir) = light.sample(u_lobe, sobol_2d(i, sc_light)) {
            sum += weighted(-u_dir);
        }
    }
    let radiance = sum * (power / (PI * geometry.radius * geometry.radius));
    VslEstimate {
        radiance: if radiance.is_finite() {
            radiance
        } else {
            Rgb::ZERO
        },
        samples: n_cone + n_recv + n_light,
    }
}
