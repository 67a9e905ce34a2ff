//! Clustering of reduced columns for matrix row-column sampling (Hašan, Pellacini, Bala,
//! "Matrix Row-Column Sampling for the Many-Light Problem", SIGGRAPH 2007; docs/algorithms.md §6.3–§6.6).
//!
//! Reduced column ρ_j holds light j's contribution (RGB) to each of the r sampled rows, a vector
//! of length 3r. Clusters minimise Σ_C Σ_{i,j∈C} (‖ρ_i‖‖ρ_j‖ − ρ_i·ρ_j), which is zero when the
//! columns of a cluster are parallel (they differ only by a factor, so one scaled representative
//! reproduces them all). The cost of one cluster is (Σ‖ρ_i‖)² − ‖Σρ_i‖², O(|C|·3r).
//!
//! Two phases, as the paper: *sampling clustering* picks about 2c/3 centres with probability ∝
//! α_i = Σ_j d(ρ_i, ρ_j) = ‖ρ_i‖·Σ_j‖ρ_j‖ − ρ_i·Σ_jρ_j (linear in the number of lights), weights
//! each by 1/(k p_i) and assigns every column to the centre k minimising d(ρ_i, w_k ρ_k) —
//! O(n·k·3r); *top-down splitting* then repeatedly takes the cluster of largest cost, projects its
//! columns on a random line, and cuts the sorted order where the two halves' costs sum lowest,
//! until there are c clusters. Nothing is quadratic in the number of lights.
//!
//! Columns of zero norm (lights no sampled row sees) are not evidence that a light lights
//! nothing: [`cluster_unseen`] groups them by position (a VSL lights the surfaces near itself, so
//! near lights have overlapping footprints) into clusters of their own, which get a share of the
//! representatives, drawn by power instead of norm ([`pick_representatives`] takes any
//! selection weight). Every light is then in some cluster and the estimate is unbiased over the
//! representative draws, for a fixed clustering.

use rayon::prelude::*;
use render::sampling::Pcg32;
use render::sampling::distribution::Distribution1D;
use std::collections::BinaryHeap;

/// The reduced matrix stored by column: column j is `data[j·dim .. (j+1)·dim]`.
#[derive(Clone, Debug, Default)]
pub struct ReducedColumns {
    /// Length of one reduced column (3 × rows).
    pub dim: usize,
    pub data: Vec<f32>,
}

impl ReducedColumns {
    pub fn zeros(dim: usize, n_lights: usize) -> Self {
        Self {
            dim,
            data: vec![0.0; dim * n_lights],
        }
    }

    pub fn len(&self) -> usize {
        self.data.len().checked_div(self.dim).unwrap_or(0)
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    #[inline]
    pub fn column(&self, j: usize) -> &[f32] {
        &self.data[j * self.dim..(j + 1) * self.dim]
    }

    #[inline]
    pub fn column_mut(&mut self, j: usize) -> &mut [f32] {
        &mut self.data[j * self.dim..(j + 1) * self.dim]
    }

    /// The columns of `self` followed, in each, by the same light's column of `other` (more rows).
    pub fn stacked(&self, other: &ReducedColumns) -> ReducedColumns {
        assert_eq!(
            self.len(),
            other.len(),
            "stacking columns of different lights"
        );
        let dim = self.dim + other.dim;
        let mut data = Vec::with_capacity(dim * self.len());
        for j in 0..self.len() {
            data.extend_from_slice(self.column(j));
            data.extend_from_slice(other.column(j));
        }
        ReducedColumns { dim, data }
    }

    /// Euclidean norm of every column.
    pub fn norms(&self) -> Vec<f32> {
        (0..self.len())
            .into_par_iter()
            .map(|j| dot(self.column(j), self.column(j)).sqrt())
            .collect()
    }
}

/// Dot product with eight partial sums, so that the compiler vectorises it.
#[inline]
pub fn dot(a: &[f32], b: &[f32]) -> f32 {
    let mut acc = [0.0f32; 8];
    let (ca, cb) = (a.chunks_exact(8), b.chunks_exact(8));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        for k in 0..8 {
            acc[k] += x[k] * y[k];
        }
    }
    let mut s: f32 = acc.iter().sum();
    for (x, y) in ra.iter().zip(rb) {
        s += x * y;
    }
    s
}

/// Clusters the columns with non-zero `norm` into at most `clusters` clusters (fewer only when
/// there are fewer such columns). Each cluster lists light indices in increasing order; the
/// clusters come in a fixed order for a given input and generator.
pub fn cluster_columns(
    columns: &ReducedColumns,
    norm: &[f32],
    clusters: usize,
    rng: &mut Pcg32,
) -> Vec<Vec<u32>> {
    let seen: Vec<u32> = (0..norm.len() as u32)
        .filter(|&j| norm[j as usize] > 0.0)
        .collect();
    let target = clusters.max(1);
    if seen.len() <= target {
        return seen.into_iter().map(|j| vec![j]).collect();
    }
    let sampled = (2 * target / 3).max(1);
    let mut out = sampling_clustering(columns, norm, &seen, sampled, rng);
    split_top_down(
        columns,
        norm,
        &mut out,
        target,
        f64::NEG_INFINITY,
        f64::NEG_INFINITY,
        rng,
    );
    out
}

/// Splits `clusters` further, top down by cost in `columns` (another set of rows of the same
/// lights, with their norms `norm`), until there are `cap` clusters, no cluster has a positive
/// cost (where the columns of a cluster are parallel or all zero these rows cannot tell its
/// lights apart, and it is left whole), or the summed cost falls to `tolerance` times ‖Σ_j ρ_j‖²
/// ([`predicted_error`] ≤ `tolerance`; 0: refine to the cap). Used for the per-slice refinement
/// of [`crate::mrcs::slice`].
pub fn refine_clusters(
    columns: &ReducedColumns,
    norm: &[f32],
    mut clusters: Vec<Vec<u32>>,
    cap: usize,
    tolerance: f64,
    rng: &mut Pcg32,
) -> Vec<Vec<u32>> {
    let budget = if tolerance > 0.0 {
        tolerance * squared_norm_of_sum(columns)
    } else {
        f64::NEG_INFINITY
    };
    split_top_down(columns, norm, &mut clusters, cap, 0.0, budget, rng);
    clusters
}

/// ‖Σ_j ρ_j‖² over all columns: the squared norm of the rows' true sums.
pub fn squared_norm_of_sum(columns: &ReducedColumns) -> f64 {
    let mut sum = vec![0.0f64; columns.dim];
    for j in 0..columns.len() {
        for (s, &x) in sum.iter_mut().zip(columns.column(j)) {
            *s += x as f64;
        }
    }
    sum.iter().map(|s| s * s).sum()
}

/// The clustering's predicted relative squared error over the rows of `columns`,
/// Σ_C cost(C) / ‖Σ_j ρ_j‖² (0 where every column is zero). For representatives drawn with
/// p_j = ‖ρ_j‖/Σ_C ‖ρ_i‖ (δ = 0) the cluster cost (Σ_C ‖ρ_i‖)² − ‖Σ_C ρ_i‖² is exactly the
/// variance of that cluster's estimate summed over the rows, E‖X_C‖² − ‖E X_C‖² with
/// X_C = ρ_j/p_j; so this is E‖X − Σρ‖²/‖Σρ‖² of the whole estimate at those rows.
pub fn predicted_error(columns: &ReducedColumns, norm: &[f32], clusters: &[Vec<u32>]) -> f64 {
    let total = squared_norm_of_sum(columns);
    if !(total > 0.0) {
        return 0.0;
    }
    clusters
        .iter()
        .map(|c| cluster_cost(columns, norm, c))
        .sum::<f64>()
        / total
}

/// Phase one: `k` centres drawn ∝ α_i, every seen column assigned to its nearest weighted centre.
fn sampling_clustering(
    columns: &ReducedColumns,
    norm: &[f32],
    seen: &[u32],
    k: usize,
    rng: &mut Pcg32,
) -> Vec<Vec<u32>> {
    let dim = columns.dim;
    let mut sum = vec![0.0f64; dim];
    let mut norm_sum = 0.0f64;
    for &j in seen {
        for (s, &x) in sum.iter_mut().zip(columns.column(j as usize)) {
            *s += x as f64;
        }
        norm_sum += norm[j as usize] as f64;
    }
    let sum_f32: Vec<f32> = sum.iter().map(|&s| s as f32).collect();
    let alpha: Vec<f32> = seen
        .par_iter()
        .map(|&j| {
            let a = norm[j as usize] as f64 * norm_sum
                - dot(columns.column(j as usize), &sum_f32) as f64;
            a.max(0.0) as f32
        })
        .collect();
    // All columns parallel: every clustering costs nothing; sample by norm instead.
    let weights_for_sampling: Vec<f32> = if alpha.iter().any(|&a| a > 0.0) {
        alpha
    } else {
        seen.iter().map(|&j| norm[j as usize]).collect()
    };
    let dist = Distribution1D::new(&weights_for_sampling).expect("seen columns have norm > 0");
    // Distinct centres (as positions in `seen`) with accumulated weights 1/(k p).
    let mut centre_weight: Vec<(usize, f64)> = Vec::with_capacity(k);
    for _ in 0..k {
        let (idx, pmf, _) = dist.sample(rng.next_f32());
        let w = 1.0 / (k as f64 * pmf as f64);
        match centre_weight.iter_mut().find(|(c, _)| *c == idx) {
            Some(entry) => entry.1 += w,
            None => centre_weight.push((idx, w)),
        }
    }
    // d(ρ_i, w ρ_c) = w‖ρ_c‖ (‖ρ_i‖ − ρ_i·ρ̂_c): keep unit centres and the factor w‖ρ_c‖.
    let unit: Vec<f32> = centre_weight
        .iter()
        .flat_map(|&(c, _)| {
            let j = seen[c] as usize;
            let inv = 1.0 / norm[j];
            columns.column(j).iter().map(move |&x| x * inv)
        })
        .collect();
    let factor: Vec<f32> = centre_weight
        .iter()
        .map(|&(c, w)| (w * norm[seen[c] as usize] as f64) as f32)
        .collect();
    let nearest: Vec<u32> = seen
        .par_iter()
        .map(|&j| {
            let col = columns.column(j as usize);
            let n_j = norm[j as usize];
            let mut best = (f32::INFINITY, 0u32);
            for (c, centre) in unit.chunks_exact(dim).enumerate() {
                let d = factor[c] * (n_j - dot(col, centre)).max(0.0);
                if d < best.0 {
                    best = (d, c as u32);
                }
            }
            best.1
        })
        .collect();
    let mut out = vec![Vec::new(); centre_weight.len()];
    for (&j, &c) in seen.iter().zip(&nearest) {
        out[c as usize].push(j);
    }
    out.retain(|c| !c.is_empty());
    out
}

/// (Σ‖ρ_i‖)² − ‖Σρ_i‖² over `members`, never negative.
fn cluster_cost(columns: &ReducedColumns, norm: &[f32], members: &[u32]) -> f64 {
    let mut sum = vec![0.0f64; columns.dim];
    let mut norm_sum = 0.0f64;
    for &j in members {
        for (s, &x) in sum.iter_mut().zip(columns.column(j as usize)) {
            *s += x as f64;
        }
        norm_sum += norm[j as usize] as f64;
    }
    cost_of(norm_sum, sum.iter().map(|s| s * s).sum::<f64>())
}

/// (Σ‖ρ_i‖)² − ‖Σρ_i‖² from its two terms, 0 where it is below f32 rounding of the columns
/// (10⁻⁶ of (Σ‖ρ_i‖)²): parallel columns whose entries are not exact in f32 cost nothing.
#[inline]
fn cost_of(norm_sum: f64, sum_sq: f64) -> f64 {
    let square = norm_sum * norm_sum;
    let cost = square - sum_sq;
    if cost > 1e-6 * square { cost } else { 0.0 }
}

/// Heap entry: the cluster of largest cost first; among equal costs, the largest.
#[derive(PartialEq)]
struct ByCost {
    cost: f64,
    size: usize,
    index: usize,
}

impl Eq for ByCost {}

impl PartialOrd for ByCost {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for ByCost {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.cost
            .total_cmp(&other.cost)
            .then(self.size.cmp(&other.size))
            .then(other.index.cmp(&self.index))
    }
}

/// Phase two: splits the costliest cluster until there are `target` clusters, all are single
/// columns, the costliest costs no more than `min_cost`, or all together cost no more than
/// `max_total`.
fn split_top_down(
    columns: &ReducedColumns,
    norm: &[f32],
    clusters: &mut Vec<Vec<u32>>,
    target: usize,
    min_cost: f64,
    max_total: f64,
    rng: &mut Pcg32,
) {
    let costs: Vec<f64> = clusters
        .par_iter()
        .map(|c| cluster_cost(columns, norm, c))
        .collect();
    let mut total: f64 = costs.iter().sum();
    let mut heap: BinaryHeap<ByCost> = costs
        .into_iter()
        .enumerate()
        .map(|(index, cost)| ByCost {
            cost,
            size: clusters[index].len(),
            index,
        })
        .collect();
    while clusters.len() < target && total > max_total {
        let Some(top) = heap.pop() else { break };
        if top.size < 2 || top.cost <= min_cost {
            break;
        }
        let members = std::mem::take(&mut clusters[top.index]);
        let (a, b, cost_a, cost_b) = split_on_random_line(columns, norm, members, rng);
        total += cost_a + cost_b - top.cost;
        clusters[top.index] = a;
        clusters.push(b);
        let new = clusters.len() - 1;
        for (index, cost) in [(top.index, cost_a), (new, cost_b)] {
            heap.push(ByCost {
                cost,
                size: clusters[index].len(),
                index,
            });
        }
    }
    for c in clusters.iter_mut() {
        c.sort_unstable();
    }
}

/// Projects the members on a random Gaussian direction, sorts them, and cuts where
/// cost(prefix) + cost(suffix) is least; returns both parts and their costs.
fn split_on_random_line(
    columns: &ReducedColumns,
    norm: &[f32],
    members: Vec<u32>,
    rng: &mut Pcg32,
) -> (Vec<u32>, Vec<u32>, f64, f64) {
    let dim = columns.dim;
    let line: Vec<f32> = (0..dim).map(|_| standard_normal(rng)).collect();
    let mut order: Vec<(f32, u32)> = members
        .iter()
        .map(|&j| (dot(columns.column(j as usize), &line), j))
        .collect();
    order.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    let order: Vec<u32> = order.into_iter().map(|(_, j)| j).collect();
    let s = order.len();
    // prefix_cost[m] = cost of order[..m]; suffix_cost[m] = cost of order[m..].
    let running_costs = |sequence: &mut dyn Iterator<Item = u32>| -> Vec<f64> {
        let mut sum = vec![0.0f64; dim];
        let (mut sum_sq, mut norm_sum) = (0.0f64, 0.0f64);
        let mut out = vec![0.0];
        for j in sequence {
            let col = columns.column(j as usize);
            let n = norm[j as usize] as f64;
            // ‖S + ρ‖² = ‖S‖² + 2 S·ρ + ‖ρ‖²; S·ρ in four partial sums, so that the additions
            // do not wait on each other (one chain of 3·rows additions bounded this loop).
            let mut s_dot = [0.0f64; 4];
            let mut acc4 = sum.chunks_exact_mut(4);
            let mut col4 = col.chunks_exact(4);
            for (acc, x) in (&mut acc4).zip(&mut col4) {
                for k in 0..4 {
                    s_dot[k] += acc[k] * x[k] as f64;
                    acc[k] += x[k] as f64;
                }
            }
            for (acc, &x) in acc4.into_remainder().iter_mut().zip(col4.remainder()) {
                s_dot[0] += *acc * x as f64;
                *acc += x as f64;
            }
            let s_dot = (s_dot[0] + s_dot[1]) + (s_dot[2] + s_dot[3]);
            sum_sq += 2.0 * s_dot + n * n;
            norm_sum += n;
            out.push(cost_of(norm_sum, sum_sq));
        }
        out
    };
    let prefix = running_costs(&mut order.iter().copied());
    let mut suffix = running_costs(&mut order.iter().rev().copied());
    suffix.reverse();
    let mut best = (f64::INFINITY, 1usize);
    for m in 1..s {
        let c = prefix[m] + suffix[m];
        if c < best.0 {
            best = (c, m);
        }
    }
    let m = best.1;
    let (a, b) = order.split_at(m);
    (a.to_vec(), b.to_vec(), prefix[m], suffix[m])
}

/// A standard normal variate (Box–Muller, one of the pair).
fn standard_normal(rng: &mut Pcg32) -> f32 {
    let u1 = 1.0 - rng.next_f32(); // (0, 1]
    let u2 = rng.next_f32();
    (-2.0 * u1.ln()).sqrt() * (std::f32::consts::TAU * u2).cos()
}

/// One light of the reduced set: the representative of a cluster and the factor on its column.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Representative {
    pub light: u32,
    pub scale: f32,
}

/// Picks one light per cluster with probability p_j = (1 − δ) w_j / Σ_C w_i + δ / |C| (`weight`
/// is the reduced-column norm for seen lights, as the paper, and a power proxy for unseen ones;
/// uniform where a cluster's weights are all zero; δ = `defensive`, 0 for the paper's estimator)
/// and scales it by 1/p_j, so that for a fixed clustering the expected sum of scaled columns is
/// the sum of all clustered columns, whatever δ. δ > 0 is defensive mixing (Hesterberg 1995):
/// it caps every scale at |C|/δ, so that a light the rows saw faintly but that is bright at
/// pixels no row sampled cannot be drawn with a huge scale and paint a splotch; it gives up the
/// paper's zero variance for exactly parallel columns of unequal norm.
/// Sorted by light index.
pub fn pick_representatives(
    weight: &[f32],
    clusters: &[Vec<u32>],
    defensive: f32,
    rng: &mut Pcg32,
) -> Vec<Representative> {
    let defensive = defensive.clamp(0.0, 1.0);
    let mut out: Vec<Representative> = clusters
        .iter()
        .filter_map(|members| {
            let u = rng.next_f32();
            if members.len() == 1 {
                return Some(Representative {
                    light: members[0],
                    scale: 1.0,
                });
            }
            let mut weights: Vec<f32> = members
                .iter()
                .map(|&j| weight[j as usize].max(0.0))
                .map(|w| if w.is_finite() { w } else { 0.0 })
                .collect();
            let total: f32 = weights.iter().sum();
            if !(total > 0.0) {
                weights.fill(1.0);
            } else {
                let m = members.len() as f32;
                weights
                    .iter_mut()
                    .for_each(|w| *w = (1.0 - defensive) * *w / total + defensive / m);
            }
            let dist = Distribution1D::new(&weights)?;
            let (k, pmf, _) = dist.sample(u);
            Some(Representative {
                light: members[k],
                scale: 1.0 / pmf,
            })
        })
        .collect();
    out.sort_unstable_by_key(|r| r.light);
    out
}

/// Splits the lights `members` (positions `position`) into `k` clusters of about equal size by
/// recursive median cuts along the longest side of their bounding box (a k-d tree with `k`
/// leaves). Used for lights no row saw: their reduced columns say nothing, but a VSL lights the
/// surfaces within a few radii of itself, so lights close together light about the same pixels.
/// Each cluster lists light indices in increasing order.
pub fn cluster_unseen(position: &[[f32; 3]], members: &[u32], k: usize) -> Vec<Vec<u32>> {
    fn split(position: &[[f32; 3]], mut members: Vec<u32>, k: usize, out: &mut Vec<Vec<u32>>) {
        if k <= 1 || members.len() <= 1 {
            members.sort_unstable();
            out.push(members);
            return;
        }
        let (mut lo, mut hi) = ([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]);
        for &j in &members {
            for a in 0..3 {
                lo[a] = lo[a].min(position[j as usize][a]);
                hi[a] = hi[a].max(position[j as usize][a]);
            }
        }
        let axis = (0..3)
            .max_by(|&a, &b| (hi[a] - lo[a]).total_cmp(&(hi[b] - lo[b])))
            .unwrap_or(0);
        members.sort_unstable_by(|&a, &b| {
            position[a as usize][axis]
                .total_cmp(&position[b as usize][axis])
                .then(a.cmp(&b))
        });
        // Cluster counts proportional to the member counts on each side.
        let k_left = k / 2;
        let cut = (members.len() * k_left / k).clamp(1, members.len() - 1);
        let right = members.split_off(cut);
        split(position, members, k_left, out);
        split(position, right, k - k_left, out);
    }
    let mut out = Vec::with_capacity(k);
    if !members.is_empty() {
        split(
            position,
            members.to_vec(),
            k.clamp(1, members.len()),
            &mut out,
        );
    }
    out
}
