//! Walker's alias method: O(1) sampling of a discrete distribution from one table entry
//! (Walker, "An efficient method for generating discrete random variables with general
//! distributions", *ACM TOMS* 3(3), 1977), the table built in O(n) by Vose's two-list algorithm
//! (Vose, "A linear algorithm for generating random numbers with a given distribution", *IEEE
//! TSE* 17(9), 1991).
//!
//! Item `i` owns the slot `[i/n, (i+1)/n)` of [0, 1). A uniform `u` picks the slot
//! `i = ⌊u·n⌋`; the fraction `f = u·n − i` then keeps `i` when `f < qᵢ` and takes the slot's
//! alias `aᵢ` otherwise. Vose's construction makes `P(k) = (q_k + Σ_{i: aᵢ = k} (1 − qᵢ)) / n`
//! equal to `w_k / Σw` up to rounding. Either way the chosen part of the slot, rescaled to
//! [0, 1) (`f/qᵢ` or `(f − qᵢ)/(1 − qᵢ)`), is uniform and independent of the item, so it can be
//! reused like the rescaled `u` of CDF inversion. Unlike inversion the map from `u` to items is
//! not monotonic; for independent uniforms the (item, rescaled u) pair has the same law.
//!
//! Each [`AliasEntry`] holds the probability of its own item and of its alias (16 bytes, four
//! per cache line), so a sample costs one memory access wherever the table lives — against the
//! two or three dependent accesses (guide table, CDF, weights) of guided inversion, which is
//! what made the environment map's per-row tables slow (issue 30's profile).
//! Emitter selection and the triangle choice of area lights use it too (6–7% of a diffuse path
//! tracer's time went to the guided inversion's search there).

/// One slot of an alias table.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C, align(16))]
pub struct AliasEntry {
    /// Probability, within the slot, of keeping the slot's own item (in [0, 1]).
    pub threshold: f32,
    /// The item taken when the slot's own item is not kept.
    pub alias: u32,
    /// Probability of the slot's own item (what [`AliasTable::pmf`] returns for it).
    pub pmf: f32,
    /// Probability of the alias item (a copy of its own entry's `pmf`).
    pub alias_pmf: f32,
}

impl AliasEntry {
    /// The item for the fraction `f ∈ [0, 1)` of this slot (`own` is the slot's item), its
    /// probability and the fraction rescaled to [0, 1) within the chosen part.
    #[inline]
    pub fn choose(&self, own: usize, f: f64) -> (usize, f32, f32) {
        let q = self.threshold as f64;
        let (i, pmf, r) = if f < q {
            (own, self.pmf, f / q)
        } else {
            (self.alias as usize, self.alias_pmf, (f - q) / (1.0 - q))
        };
        (i, pmf, (r as f32).clamp(0.0, ONE_MINUS_EPS))
    }
}

/// The largest f32 below one.
const ONE_MINUS_EPS: f32 = 1.0 - f32::EPSILON / 2.0;

/// Builds the alias slots of `weights` (non-negative and finite; at least one positive) with
/// each entry's `pmf` = its weight / `total`. `alias` indices are relative to `weights`.
pub fn build_entries(weights: &[f64], total: f64) -> Vec<AliasEntry> {
    let n = weights.len();
    let mut entries: Vec<AliasEntry> = weights
        .iter()
        .map(|&w| AliasEntry {
            threshold: 1.0,
            alias: 0,
            pmf: (w / total) as f32,
            alias_pmf: 0.0,
        })
        .collect();
    // Scaled probabilities n·pᵢ; "small" below 1, "large" at or above it.
    let mut scaled: Vec<f64> = weights.iter().map(|&w| w * n as f64 / total).collect();
    let mut small: Vec<usize> = Vec::new();
    let mut large: Vec<usize> = Vec::new();
    for (i, &s) in scaled.iter().enumerate() {
        if s < 1.0 {
            small.push(i);
        } else {
            large.push(i);
        }
    }
    // Any item of positive weight, the alias of leftover zero-weight slots.
    let heaviest = (0..n)
        .max_by(|&a, &b| weights[a].total_cmp(&weights[b]))
        .unwrap_or(0);
    while let (Some(&s), Some(&l)) = (small.last(), large.last()) {
        small.pop();
        entries[s].threshold = scaled[s].clamp(0.0, 1.0) as f32;
        entries[s].alias = l as u32;
        scaled[l] = (scaled[l] + scaled[s]) - 1.0;
        if scaled[l] < 1.0 {
            large.pop();
            small.push(l);
        }
    }
    // Leftovers hold (up to rounding) exactly one slot's worth: they keep their slot, except
    // that an item of zero weight must never be chosen.
    for i in small.into_iter().chain(large) {
        if weights[i] > 0.0 {
            entries[i].threshold = 1.0;
            entries[i].alias = i as u32;
        } else {
            entries[i].threshold = 0.0;
            entries[i].alias = heaviest as u32;
        }
    }
    for i in 0..n {
        let a = entries[i].alias as usize;
        entries[i].alias_pmf = entries[a].pmf;
    }
    entries
}

/// The slot of uniform `u` among `n` slots and the fraction of `u` within it, from the exact
/// product `u·n` in f64 (u has 24 bits, n < 2³²). `u` outside [0, 1) is clamped, NaN to 0.
#[inline]
pub fn slot(u: f32, n: usize) -> (usize, f64) {
    let u = if u >= 0.0 { u.min(ONE_MINUS_EPS) } else { 0.0 };
    let x = u as f64 * n as f64;
    let i = (x as usize).min(n - 1);
    (i, (x - i as f64).clamp(0.0, 1.0))
}

/// Discrete distribution proportional to non-negative weights, sampled by the alias method.
#[derive(Clone, Debug, Default)]
pub struct AliasTable {
    entries: Vec<AliasEntry>,
    total: f64,
}

impl AliasTable {
    /// Builds the table; negative or non-finite weights count as zero. Returns `None` when
    /// every weight is zero.
    pub fn new(weights: &[f32]) -> Option<Self> {
        let weights: Vec<f64> = weights.iter().map(|&w| w as f64).collect();
        Self::from_f64(&weights)
    }

    /// [`Self::new`] from f64 weights (sums of many f32 weights keep their precision).
    pub fn from_f64(weights: &[f64]) -> Option<Self> {
        let weights: Vec<f64> = weights
            .iter()
            .map(|&w| if w.is_finite() && w > 0.0 { w } else { 0.0 })
            .collect();
        let total: f64 = weights.iter().sum();
        if !(total > 0.0) || !total.is_finite() || weights.len() > u32::MAX as usize {
            return None;
        }
        Some(Self {
            entries: build_entries(&weights, total),
            total,
        })
    }

    pub fn len(&self) -> usize {
        self.entries.len()
    }

    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// Sum of the (clamped) weights.
    pub fn total(&self) -> f64 {
        self.total
    }

    /// Probability of item `i` (weight / total, rounded to f32); what [`Self::sample`] returns.
    pub fn pmf(&self, i: usize) -> f32 {
        self.entries[i].pmf
    }

    /// Picks an item for uniform `u`; returns the index, its pmf and a uniform number in [0, 1)
    /// independent of the index, so it can be reused.
    #[inline]
    pub fn sample(&self, u: f32) -> (usize, f32, f32) {
        let (i, f) = slot(u, self.entries.len());
        self.entries[i].choose(i, f)
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::sampling::Pcg32;

    /// Upper α-quantile of χ² with `dof` degrees of freedom by the Wilson–Hilferty cube
    /// approximation (relative error < 1 % for dof ≥ 10 at these levels), `z` the standard
    /// normal quantile of 1 − α.
    pub(crate) fn chi2_critical(dof: usize, z: f64) -> f64 {
        let k = dof as f64;
        let c = 2.0 / (9.0 * k);
        k * (1.0 - c + z * c.sqrt()).powi(3)
    }

    /// Pearson's statistic of `counts` against `n`·`pmf` (cells with expected count below 5
    /// pooled), with its degrees of freedom; panics when a zero-probability cell was hit.
    pub(crate) fn pearson(counts: &[u64], pmf: &[f64], n: u64) -> (f64, usize) {
        let (mut chi2, mut cells) = (0.0, 0usize);
        let (mut pool_o, mut pool_e) = (0.0, 0.0);
        for (&c, &p) in counts.iter().zip(pmf) {
            let e = p * n as f64;
            if p == 0.0 {
                assert_eq!(c, 0, "an item of zero probability was sampled");
            } else if e < 5.0 {
                pool_o += c as f64;
                pool_e += e;
            } else {
                chi2 += (c as f64 - e).powi(2) / e;
                cells += 1;
            }
        }
        if pool_e > 0.0 {
            chi2 += (pool_o - pool_e).powi(2) / pool_e;
            cells += 1;
        }
        (chi2, cells.saturating_sub(1))
    }

    fn weights(n: usize, seed: u64) -> Vec<f32> {
        // Zero runs, a spike, heavy and light items, a non-power-of-two count.
        let mut rng = Pcg32::new(seed, 11);
        (0..n)
            .map(|i| match i % 9 {
                0 | 4 => 0.0,
                5 => 40.0 * rng.next_f32(),
                _ => rng.next_f32().powi(3),
            })
            .collect()
    }

    /// Exact selection probabilities from the table: (q_k + Σ_{aᵢ = k} (1 − qᵢ)) / n.
    fn table_probabilities(t: &AliasTable) -> Vec<f64> {
        let n = t.len();
        let mut p = vec![0.0f64; n];
        for (i, e) in t.entries.iter().enumerate() {
            p[i] += e.threshold as f64 / n as f64;
            p[e.alias as usize] += (1.0 - e.threshold as f64) / n as f64;
        }
        p
    }

    #[test]
    fn table_probabilities_equal_the_weights() {
        for (n, seed) in [(1, 1), (2, 2), (37, 3), (1000, 4), (2048, 5)] {
            let w = weights(n, seed);
            let Some(t) = AliasTable::new(&w) else {
                assert!(w.iter().all(|&x| x == 0.0));
                continue;
            };
            let total: f64 = w.iter().map(|&x| x as f64).sum();
            for (k, p) in table_probabilities(&t).into_iter().enumerate() {
                let exact = w[k] as f64 / total;
                assert!((p - exact).abs() <= 1e-6 * exact + 1e-12, "n {n} item {k}");
                if w[k] == 0.0 {
                    assert_eq!(p, 0.0, "zero weight must have zero probability");
                }
                assert_eq!(t.pmf(k), exact as f32);
            }
        }
    }

    /// Frequencies against the pmf: 257 items (two thirds non-zero), Pcg32 seed (7, 9),
    /// 2·10⁶ draws, Pearson's χ² rejected above its 1 − 10⁻⁴ quantile (z = 3.719).
    #[test]
    fn sampled_frequencies_pass_chi2_and_pmf_matches() {
        let w = weights(257, 6);
        let t = AliasTable::new(&w).unwrap();
        let n = 2_000_000u64;
        let mut counts = vec![0u64; w.len()];
        let mut rng = Pcg32::new(7, 9);
        let mut rescaled_mean = 0.0f64;
        for _ in 0..n {
            let (i, pmf, r) = t.sample(rng.next_f32());
            assert_eq!(pmf, t.pmf(i));
            assert!((0.0..1.0).contains(&r));
            rescaled_mean += r as f64;
            counts[i] += 1;
        }
        let pmf: Vec<f64> = (0..w.len()).map(|i| t.pmf(i) as f64).collect();
        let (chi2, dof) = pearson(&counts, &pmf, n);
        let crit = chi2_critical(dof, 3.719);
        assert!(chi2 < crit, "χ² {chi2:.1} ≥ {crit:.1} (dof {dof})");
        // The rescaled number is uniform: mean ½ within 5σ (σ = 1/√(12 n)).
        let m = rescaled_mean / n as f64;
        assert!((m - 0.5).abs() < 5.0 / (12.0 * n as f64).sqrt(), "mean {m}");
    }

    #[test]
    fn edges_and_all_zero() {
        let t = AliasTable::new(&[0.0, 1.0, 0.0]).unwrap();
        for u in [
            0.0,
            0.3,
            0.5,
            0.9999,
            ONE_MINUS_EPS,
            1.0,
            2.0,
            -1.0,
            f32::NAN,
        ] {
            let (i, pmf, r) = t.sample(u);
            assert_eq!((i, pmf), (1, 1.0), "u = {u}");
            assert!((0.0..1.0).contains(&r));
        }
        assert!(AliasTable::new(&[0.0, -1.0, f32::NAN, f32::INFINITY]).is_none());
    }
}
