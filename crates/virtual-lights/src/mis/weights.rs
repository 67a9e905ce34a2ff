//! Multiple-importance weights of one full path over every strategy of the `mis` integrator
//! (Veach 1997, §10.2–10.3: the power heuristic over the bidirectional strategies; the
//! multi-sample counts of a light-vertex cache as in Davidovič et al. 2014, "Progressive
//! Light Transport Simulation on the GPU", §4.2).
//!
//! A full path has surface vertices z_0 … z_n: z_0 on an emitter, z_n the camera ray's first hit
//! (the camera itself is not a vertex here). Strategy `s` takes z_0 … z_{s−1} from the light side
//! and z_s … z_n from the camera side:
//!
//! - s = 0: the camera path hits the emitter (BSDF sampling);
//! - s = 1: next-event estimation (the emitter point sampled from z_1);
//! - s ≥ 2: a connection of camera vertex z_s to a cached light vertex z_{s−1};
//! - s = n + 1: light tracing, the light vertex z_n connected to the camera.
//!
//! The density of strategy s ≤ n, in area measure (solid angle for a vertex at infinity), is
//! p_s = n_s · o_s · ∏_{1 ≤ i < s} L_i · ∏_{s ≤ i < n} C_i · P(z_n), where L_i (C_i) is the density of
//! z_i sampled from the light (camera) side, o_s the density of the light end (o_0 = C_0, the
//! camera side's; o_1 the next-event density; o_{s≥2} the light-path origin density), n_s the
//! samples per camera path (1 for s ≤ 1, the cache's [`Strategies::connections`] for s ≥ 2), and
//! P(z_n) the camera's area density of its first hit (the film density of the pixel's filter
//! times the film's pixels per unit area at z_n). Light tracing has p_{n+1} = n_{n+1} · o_2 ·
//! ∏_{1 ≤ i ≤ n} L_i, n_{n+1} the light paths per camera sample of the pixel. The weights are
//! ratios, so P(z_n) is divided out of all of them: it is left out of p_s ≤ n and enters as
//! [`Strategies::light_tracing`] = n_{n+1} / P(z_n). A density through a
//! delta lobe is stored as 1 (the delta cancels between the strategies that can contain it);
//! a strategy that would connect at a delta vertex cannot produce the path and is skipped.
//! Russian roulette is left out of the densities, which keeps the weights summing to one.

/// The densities of one surface vertex z_i of a full path.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct VertexPdfs {
    /// Area density of z_i when sampled from z_{i−1} (the light side); for z_0 the light-path
    /// origin density (emitter choice × position), 0 where light paths do not start.
    pub from_light: f32,
    /// Area density of z_i when sampled from z_{i+1} (the camera side); for z_0 at infinity,
    /// the solid-angle density of the direction.
    pub from_camera: f32,
    /// The path scatters at z_i through a delta lobe: no connection ends at z_i.
    pub delta: bool,
}

/// What the integrator does per camera path: which strategies exist for this path.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Strategies {
    /// Next-event density of z_0 as sampled from z_1 (emitter choice included; 1 × choice for a
    /// delta light; solid angle for an environment).
    pub nee_origin: f32,
    /// Whether a camera path can reach z_0 by BSDF sampling (false for delta lights).
    pub emitter_hittable: bool,
    /// Expected light-cache samples per camera vertex, n_s for every s ≥ 2 (0: no connections).
    pub connections: f32,
    /// n_{n+1} / P(z_n): light paths per camera sample of the pixel over the camera's area
    /// density of z_n (0: no light tracing).
    pub light_tracing: f32,
}

/// Largest full path the weights take (vertices z_0 … z_n, n < this).
pub const MAX_VERTICES: usize = 66;

/// Whether strategy `s` can produce the path: a connection joins z_{s−1} and z_s (z_n and the
/// camera for light tracing), and neither may scatter through a delta lobe (z_0 is an emitter
/// point, connectable when s = 1).
#[inline]
fn possible(vertices: &[VertexPdfs], strategies: &Strategies, s: usize) -> bool {
    let n = vertices.len() - 1;
    let (count, origin) = match s {
        0 if strategies.emitter_hittable => (1.0, vertices[0].from_camera),
        0 => return false,
        1 => (1.0, strategies.nee_origin),
        _ if s == n + 1 => (strategies.light_tracing, vertices[0].from_light),
        _ => (strategies.connections, vertices[0].from_light),
    };
    if !(count > 0.0 && origin > 0.0) {
        return false;
    }
    if s == n + 1 {
        return n >= 1 && !vertices[n].delta;
    }
    s <= n && !(s >= 1 && (vertices[s].delta || (s >= 2 && vertices[s - 1].delta)))
}

/// The squared densities (power heuristic, β = 2) of strategy `s` and of all the others of the
/// full path `vertices` (z_0 … z_n), in O(n): p_s for every s from one prefix product of the L_i
/// and one suffix product of the C_i. `None` when `s` cannot produce the path.
fn squared_densities(
    vertices: &[VertexPdfs],
    strategies: &Strategies,
    s: usize,
) -> Option<(f64, f64)> {
    let n = vertices.len() - 1;
    if n + 1 > MAX_VERTICES || !possible(vertices, strategies, s) {
        return None;
    }
    // suffix[k] = ∏_{k ≤ i < n} C_i for k ≥ 1 (1 for k ≥ n).
    let mut suffix = [1.0f64; MAX_VERTICES + 1];
    for k in (1..n).rev() {
        suffix[k] = suffix[k + 1] * vertices[k].from_camera as f64;
    }
    let origin = |k: usize| match k {
        0 => vertices[0].from_camera as f64,
        1 => strategies.nee_origin as f64,
        _ if k == n + 1 => strategies.light_tracing as f64 * vertices[0].from_light as f64,
        _ => strategies.connections as f64 * vertices[0].from_light as f64,
    };
    // prefix = ∏_{1 ≤ i < k} L_i, advanced as k grows.
    let mut prefix = 1.0f64;
    let mut own = 0.0f64;
    let mut others = 0.0f64;
    for k in 0..=n + 1 {
        if k >= 2 {
            prefix *= vertices[k - 1].from_light as f64;
        }
        if !possible(vertices, strategies, k) {
            continue;
        }
        let p = origin(k) * prefix * suffix[k.max(1)];
        let t = p * p;
        if !t.is_finite() {
            continue;
        }
        if k == s {
            own = t;
        } else {
            others += t;
        }
    }
    (own > 0.0).then_some((own, others))
}

/// The power-heuristic weight of strategy `s` (0 … n + 1) for the full path `vertices`.
pub fn weight(vertices: &[VertexPdfs], strategies: &Strategies, s: usize) -> f32 {
    match squared_densities(vertices, strategies, s) {
        Some((own, others)) => (own / (own + others)) as f32,
        None => 0.0,
    }
}

/// The light-tracing weight of the path `vertices` for every pixel at once: with
/// `strategies.light_tracing` = n_{n+1} (P(z_n) not divided out), returns (a, b) such that the
/// weight for a pixel whose camera density of z_n is P is a / (a + b · P²); `None` when light
/// tracing cannot produce the path.
pub fn light_tracing_terms(vertices: &[VertexPdfs], strategies: &Strategies) -> Option<(f64, f64)> {
    squared_densities(vertices, strategies, vertices.len())
}

#[cfg(test)]
mod tests {
    use super::*;
    use render::sampling::Pcg32;

    fn random_path(rng: &mut Pcg32, n: usize) -> Vec<VertexPdfs> {
        (0..=n)
            .map(|i| VertexPdfs {
                from_light: 0.1 + 10.0 * rng.next_f32(),
                from_camera: 0.1 + 10.0 * rng.next_f32(),
                delta: i > 0 && rng.next_f32() < 0.2,
            })
            .collect()
    }

    #[test]
    fn weights_of_all_strategies_sum_to_one() {
        let mut rng = Pcg32::for_item(7, 0, 0);
        for case in 0..2000 {
            let n = 1 + case % 7;
            let path = random_path(&mut rng, n);
            let strategies = Strategies {
                nee_origin: 0.5 + rng.next_f32(),
                emitter_hittable: case % 3 != 0,
                connections: [0.0, 0.25, 2.0][case % 3],
                light_tracing: [0.0, 3.0][case % 2],
            };
            let sum: f32 = (0..=n + 1).map(|s| weight(&path, &strategies, s)).sum();
            let any = (0..=n + 1).any(|s| possible(&path, &strategies, s));
            if any {
                assert!(
                    (sum - 1.0).abs() < 1e-5,
                    "case {case}: Σw = {sum} for {path:?}"
                );
            } else {
                assert_eq!(sum, 0.0);
            }
        }
    }

    #[test]
    fn without_connections_it_is_the_path_tracers_power_heuristic() {
        // n = 2: the camera reaches z_1, then the emitter point z_0 is either hit (s = 0) or
        // sampled by next-event estimation (s = 1); C_1 is common and cancels.
        let path = [
            VertexPdfs {
                from_light: 3.0,
                from_camera: 0.8,
                delta: false,
            },
            VertexPdfs {
                from_light: 5.0,
                from_camera: 2.0,
                delta: false,
            },
            VertexPdfs::default(),
        ];
        let strategies = Strategies {
            nee_origin: 0.2,
            emitter_hittable: true,
            connections: 0.0,
            light_tracing: 0.0,
        };
        let w0 = weight(&path, &strategies, 0);
        let expected = 0.8f32 * 0.8 / (0.8 * 0.8 + 0.2 * 0.2);
        assert!((w0 - expected).abs() < 1e-6, "{w0} vs {expected}");
        // A delta scattering at z_1 leaves only the emitter hit.
        let mut mirror = path;
        mirror[1].delta = true;
        assert_eq!(weight(&mirror, &strategies, 0), 1.0);
        assert_eq!(weight(&mirror, &strategies, 1), 0.0);
    }

    #[test]
    fn connections_count_as_their_expected_number_of_samples() {
        // n = 2, s = 2 connects z_1 (light) to z_2 (camera): p_2 = n_c · o · L_1.
        let path = [
            VertexPdfs {
                from_light: 0.5,
                from_camera: 1.0,
                delta: false,
            },
            VertexPdfs {
                from_light: 2.0,
                from_camera: 3.0,
                delta: false,
            },
            VertexPdfs::default(),
        ];
        let strategies = Strategies {
            nee_origin: 1.0,
            emitter_hittable: false,
            connections: 0.5,
            light_tracing: 0.0,
        };
        // p_1 = 1 · 1 · C_1 = 3, p_2 = 0.5 · 0.5 · 2 = 0.5.
        let w2 = weight(&path, &strategies, 2);
        assert!((w2 - 0.25 / (9.0 + 0.25)).abs() < 1e-6, "{w2}");
    }

    #[test]
    fn light_tracing_weight_per_pixel_is_the_strategy_weight() {
        // The closed form a / (a + b P²) for a pixel of camera density P equals the weight of
        // strategy n + 1 with n_{n+1} / P, and the camera strategies take the rest.
        let mut rng = Pcg32::for_item(9, 0, 0);
        for case in 0..500 {
            let n = 1 + case % 5;
            let mut path = random_path(&mut rng, n);
            path[n].delta = false;
            let mut strategies = Strategies {
                nee_origin: 0.5 + rng.next_f32(),
                emitter_hittable: true,
                connections: 0.5,
                light_tracing: 40.0,
            };
            let (a, b) = light_tracing_terms(&path, &strategies).expect("possible");
            let p_cam = 0.1 + 20.0 * rng.next_f32();
            let closed = (a / (a + b * (p_cam * p_cam) as f64)) as f32;
            strategies.light_tracing = 40.0 / p_cam;
            let w = weight(&path, &strategies, n + 1);
            assert!((w - closed).abs() < 1e-5, "case {case}: {w} vs {closed}");
            let rest: f32 = (0..=n).map(|s| weight(&path, &strategies, s)).sum();
            assert!((rest + w - 1.0).abs() < 1e-5, "case {case}: {rest} + {w}");
        }
        // A delta lobe at z_n: the camera cannot be connected there.
        let mut path = random_path(&mut rng, 2);
        path[2].delta = true;
        let strategies = Strategies {
            nee_origin: 1.0,
            emitter_hittable: true,
            connections: 0.0,
            light_tracing: 1.0,
        };
        assert!(light_tracing_terms(&path, &strategies).is_none());
        assert_eq!(weight(&path, &strategies, 3), 0.0);
    }
}
