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
//! - s = n + 1: light tracing, the light vertex z_n connected to the camera;
//! - merging at s ≥ 2: the same pair as the connection, the light vertex z_{s−1} spread over a
//!   virtual spherical light of radius r (a VSL merge, [`merge_weight`]).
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
//!
//! **Merging** (vertex merging of Georgiev et al. 2012, "Light Transport Simulation with Vertex
//! Connection and Merging", §4, with a VSL's kernel): a VSL at z_{s−1} gathered at z_s counts the
//! camera ray from z_s as reaching z_{s−1} when it meets the disc of radius r about z_{s−1} in
//! its tangent plane (the disc whose cone, weighted by cos θ_y, is the VSL's integral;
//! docs/algorithms.md §5.2). Its density is the connection's times the probability of that,
//! π r² · C_{s−1}: p_merge,s = p_s · π r² · C_{s−1}, drawn at the same pairs as the connections.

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
    /// π r², the area of a merge's disc, at every connection pair (0: no merging).
    pub merging: f32,
}

/// Which strategy's weight to compute.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Own {
    /// Strategy s: 0, 1, a connection (2 … n) or light tracing (n + 1).
    Strategy(usize),
    /// The merge at the connection pair of strategy s (2 … n).
    Merge(usize),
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

/// The squared densities (power heuristic, β = 2) of `own` and of all the other strategies of
/// the full path `vertices` (z_0 … z_n), in O(n): p_s for every s from one prefix product of the
/// L_i and one suffix product of the C_i. `None` when `own` cannot produce the path.
fn squared_densities(
    vertices: &[VertexPdfs],
    strategies: &Strategies,
    own: Own,
) -> Option<(f64, f64)> {
    let n = vertices.len() - 1;
    let s = match own {
        Own::Strategy(s) => s,
        Own::Merge(s) if (2..=n).contains(&s) && strategies.merging > 0.0 => s,
        Own::Merge(_) => return None,
    };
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
    let mut mine = 0.0f64;
    let mut others = 0.0f64;
    let mut add = |t: f64, is_own: bool| {
        if !t.is_finite() {
            return;
        }
        if is_own {
            mine = t;
        } else {
            others += t;
        }
    };
    for k in 0..=n + 1 {
        if k >= 2 {
            prefix *= vertices[k - 1].from_light as f64;
        }
        if !possible(vertices, strategies, k) {
            continue;
        }
        let p = origin(k) * prefix * suffix[k.max(1)];
        add(p * p, own == Own::Strategy(k));
        if strategies.merging > 0.0 && (2..=n).contains(&k) {
            let m = p * strategies.merging as f64 * vertices[k - 1].from_camera as f64;
            add(m * m, own == Own::Merge(k));
        }
    }
    (mine > 0.0).then_some((mine, others))
}

/// The power-heuristic weight of strategy `s` (0 … n + 1) for the full path `vertices`.
pub fn weight(vertices: &[VertexPdfs], strategies: &Strategies, s: usize) -> f32 {
    own_weight(vertices, strategies, Own::Strategy(s))
}

/// The power-heuristic weight of the merge at the connection pair of strategy `s` (2 … n).
pub fn merge_weight(vertices: &[VertexPdfs], strategies: &Strategies, s: usize) -> f32 {
    own_weight(vertices, strategies, Own::Merge(s))
}

fn own_weight(vertices: &[VertexPdfs], strategies: &Strategies, own: Own) -> f32 {
    match squared_densities(vertices, strategies, own) {
        Some((own, others)) => (own / (own + others)) as f32,
        None => 0.0,
    }
}

/// The light-tracing weight of the path `vertices` for every pixel at once: with
/// `strategies.light_tracing` = n_{n+1} (P(z_n) not divided out), returns (a, b) such that the
/// weight for a pixel whose camera density of z_n is P is a / (a + b · P²); `None` when light
/// tracing cannot produce the path.
pub fn light_tracing_terms(vertices: &[VertexPdfs], strategies: &Strategies) -> Option<(f64, f64)> {
    squared_densities(vertices, strategies, Own::Strategy(vertices.len()))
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
                merging: [0.0, 0.7][(case / 2) % 2],
            };
            let sum: f32 = (0..=n + 1)
                .map(|s| weight(&path, &strategies, s))
                .sum::<f32>()
                + (2..=n)
                    .map(|s| merge_weight(&path, &strategies, s))
                    .sum::<f32>();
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
            merging: 0.0,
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

    /// z_0 (light), z_1, z_2 (the camera's first hit).
    fn two_segments() -> [VertexPdfs; 3] {
        [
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
        ]
    }

    #[test]
    fn connections_count_as_their_expected_number_of_samples() {
        // n = 2, s = 2 connects z_1 (light) to z_2 (camera): p_2 = n_c · o · L_1.
        let path = two_segments();
        let strategies = Strategies {
            nee_origin: 1.0,
            emitter_hittable: false,
            connections: 0.5,
            light_tracing: 0.0,
            merging: 0.0,
        };
        // p_1 = 1 · 1 · C_1 = 3, p_2 = 0.5 · 0.5 · 2 = 0.5.
        let w2 = weight(&path, &strategies, 2);
        assert!((w2 - 0.25 / (9.0 + 0.25)).abs() < 1e-6, "{w2}");
    }

    #[test]
    fn a_merge_counts_as_the_connection_times_its_disc() {
        // n = 2 as above: p_1 = C_1 = 3, p_2 = n_c · o · L_1 = 0.5, and the merge at that pair
        // p_2 · π r² · C_1 = 0.5 · 2 · 3 = 3.
        let path = two_segments();
        let strategies = Strategies {
            nee_origin: 1.0,
            emitter_hittable: false,
            connections: 0.5,
            light_tracing: 0.0,
            merging: 2.0,
        };
        let total = 9.0 + 0.25 + 9.0;
        let w2 = weight(&path, &strategies, 2);
        let m2 = merge_weight(&path, &strategies, 2);
        assert!((w2 - 0.25 / total).abs() < 1e-6, "{w2}");
        assert!((m2 - 9.0 / total).abs() < 1e-6, "{m2}");
        // No merge where there is no connection: at the emitter (s = 1) or at a delta vertex.
        assert_eq!(merge_weight(&path, &strategies, 1), 0.0);
        let mut mirror = path;
        mirror[1].delta = true;
        assert_eq!(merge_weight(&mirror, &strategies, 2), 0.0);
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
                merging: [0.0, 0.3][case % 2],
            };
            let (a, b) = light_tracing_terms(&path, &strategies).expect("possible");
            let p_cam = 0.1 + 20.0 * rng.next_f32();
            let closed = (a / (a + b * (p_cam * p_cam) as f64)) as f32;
            strategies.light_tracing = 40.0 / p_cam;
            let w = weight(&path, &strategies, n + 1);
            assert!((w - closed).abs() < 1e-5, "case {case}: {w} vs {closed}");
            let rest: f32 = (0..=n).map(|s| weight(&path, &strategies, s)).sum::<f32>()
                + (2..=n)
                    .map(|s| merge_weight(&path, &strategies, s))
                    .sum::<f32>();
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
            merging: 0.0,
        };
        assert!(light_tracing_terms(&path, &strategies).is_none());
        assert_eq!(weight(&path, &strategies, 3), 0.0);
    }
}
