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
//! - s ≥ 2: a connection of camera vertex z_s to a cached light vertex z_{s−1}.
//!
//! Light tracing to the camera (s = n + 1) is not a strategy of this integrator and has no weight.
//! The density of strategy s, in area measure (solid angle for a vertex at infinity), is
//! p_s = n_s · o_s · ∏_{1 ≤ i < s} L_i · ∏_{s ≤ i < n} C_i, where L_i (C_i) is the density of
//! z_i sampled from the light (camera) side, o_s the density of the light end (o_0 = C_0, the
//! camera side's; o_1 the next-event density; o_{s≥2} the light-path origin density) and n_s the
//! samples per camera path (1 for s ≤ 1, the cache's [`Strategies::connections`] for s ≥ 2). The
//! camera's own density of z_n is common to all strategies and left out. A density through a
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
}

/// Largest full path the weights take (vertices z_0 … z_n, n < this).
pub const MAX_VERTICES: usize = 66;

/// Whether strategy `s` can produce the path: a connection joins z_{s−1} and z_s, and neither
/// may scatter through a delta lobe (z_0 is an emitter point, connectable when s = 1).
#[inline]
fn possible(vertices: &[VertexPdfs], strategies: &Strategies, s: usize) -> bool {
    let n = vertices.len() - 1;
    let (count, origin) = match s {
        0 if strategies.emitter_hittable => (1.0, vertices[0].from_camera),
        0 => return false,
        1 => (1.0, strategies.nee_origin),
        _ => (strategies.connections, vertices[0].from_light),
    };
    s <= n
        && count > 0.0
        && origin > 0.0
        && !(s >= 1 && (vertices[s].delta || (s >= 2 && vertices[s - 1].delta)))
}

/// The power-heuristic weight of strategy `s` for the full path `vertices` (z_0 … z_n), in O(n):
/// p_s for every s from one prefix product of the L_i and one suffix product of the C_i.
pub fn weight(vertices: &[VertexPdfs], strategies: &Strategies, s: usize) -> f32 {
    let n = vertices.len() - 1;
    if n + 1 > MAX_VERTICES || !possible(vertices, strategies, s) {
        return 0.0;
    }
    // suffix[k] = ∏_{k ≤ i < n} C_i for k ≥ 1.
    let mut suffix = [1.0f64; MAX_VERTICES];
    for k in (1..n).rev() {
        suffix[k] = suffix[k + 1] * vertices[k].from_camera as f64;
    }
    let origin = |k: usize| match k {
        0 => vertices[0].from_camera as f64,
        1 => strategies.nee_origin as f64,
        _ => strategies.connections as f64 * vertices[0].from_light as f64,
    };
    // prefix = ∏_{1 ≤ i < k} L_i, advanced as k grows.
    let mut prefix = 1.0f64;
    let mut own = 0.0f64;
    let mut total = 0.0f64;
    for k in 0..=n {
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
        total += t;
        if k == s {
            own = t;
        }
    }
    if own > 0.0 { (own / total) as f32 } else { 0.0 }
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
            };
            let sum: f32 = (0..=n).map(|s| weight(&path, &strategies, s)).sum();
            let any = (0..=n).any(|s| possible(&path, &strategies, s));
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
        };
        // p_1 = 1 · 1 · C_1 = 3, p_2 = 0.5 · 0.5 · 2 = 0.5.
        let w2 = weight(&path, &strategies, 2);
        assert!((w2 - 0.25 / (9.0 + 0.25)).abs() < 1e-6, "{w2}");
    }
}
