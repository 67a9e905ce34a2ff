//! A piecewise-constant discrete distribution over `n` items: sampling by inversion of the CDF and
//! the matching probability mass query.
//!
//! The inversion starts from a guide table (the "cutpoint method", Chen and Asau 1974; Devroye,
//! *Non-Uniform Random Variate Generation*, 1986, §III.2.4): for G = 2ᵏ ≥ n equal slices of
//! [0, 1), `guide[j]` holds the number of CDF entries ≤ j/G, so the search for u only looks at
//! the entries between `guide[⌊uG⌋]` and `guide[⌊uG⌋ + 1]` — usually one or two — instead of
//! binary-searching all n (an environment map's rows: ~11 dependent cache misses per sample). The
//! index found is the one the full search finds: with G a power of two, ⌊uG⌋ and j/G are exact in
//! f32, so j/G ≤ u < (j+1)/G holds exactly and the count of entries ≤ u lies in that range.

/// Discrete distribution proportional to non-negative weights.
#[derive(Clone, Debug, Default)]
pub struct Distribution1D {
    /// Normalised CDF: `cdf[0] = 0`, `cdf[n] = 1`.
    cdf: Vec<f32>,
    /// `guide[j]` = number of `cdf` entries ≤ j / (guide.len() − 1), for j = 0 … G.
    guide: Vec<u32>,
    weights: Vec<f32>,
    total: f64,
}

impl Distribution1D {
    /// Builds the distribution; negative or non-finite weights count as zero. Returns `None` when
    /// every weight is zero.
    pub fn new(weights: &[f32]) -> Option<Self> {
        let weights: Vec<f32> = weights
            .iter()
            .map(|&w| if w.is_finite() && w > 0.0 { w } else { 0.0 })
            .collect();
        let mut cdf = Vec::with_capacity(weights.len() + 1);
        let mut acc = 0.0f64;
        cdf.push(0.0);
        for &w in &weights {
            acc += w as f64;
            cdf.push(acc as f32);
        }
        if !(acc > 0.0) {
            return None;
        }
        for c in cdf.iter_mut() {
            *c = (*c as f64 / acc) as f32;
        }
        *cdf.last_mut().unwrap() = 1.0;
        let slices = weights.len().next_power_of_two();
        let guide = (0..=slices)
            .map(|j| cdf.partition_point(|&c| c <= j as f32 / slices as f32) as u32)
            .collect();
        Some(Self {
            cdf,
            guide,
            weights,
            total: acc,
        })
    }

    pub fn len(&self) -> usize {
        self.weights.len()
    }

    pub fn is_empty(&self) -> bool {
        self.weights.is_empty()
    }

    /// Sum of the (clamped) weights.
    pub fn total(&self) -> f64 {
        self.total
    }

    /// Probability of item `i`.
    pub fn pmf(&self, i: usize) -> f32 {
        (self.weights[i] as f64 / self.total) as f32
    }

    /// Picks an item for uniform `u`; returns the index, its pmf and `u` rescaled to [0, 1)
    /// within the chosen item so it can be reused.
    pub fn sample(&self, u: f32) -> (usize, f32, f32) {
        // Largest i with cdf[i] <= u, restricted to items of non-zero weight.
        let n = self.weights.len();
        let mut i = self.count_at_most(u).saturating_sub(1).min(n - 1);
        while self.weights[i] == 0.0 && i > 0 {
            i -= 1;
        }
        while self.weights[i] == 0.0 && i + 1 < n {
            i += 1;
        }
        let lo = self.cdf[i];
        let width = self.cdf[i + 1] - lo;
        let u_rescaled = if width > 0.0 {
            ((u - lo) / width).clamp(0.0, 1.0 - f32::EPSILON)
        } else {
            0.5
        };
        (i, self.pmf(i), u_rescaled)
    }

    /// The number of CDF entries ≤ `u` (what `cdf.partition_point(|c| c <= u)` gives), found
    /// between the guide table's bounds for u's slice.
    #[inline]
    fn count_at_most(&self, u: f32) -> usize {
        let slices = self.guide.len() - 1;
        if !(u >= 0.0) {
            return self.cdf.partition_point(|&c| c <= u);
        }
        let j = ((u * slices as f32) as usize).min(slices - 1);
        let (lo, hi) = (self.guide[j] as usize, self.guide[j + 1] as usize);
        lo + self.cdf[lo..hi].partition_point(|&c| c <= u)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sample_frequencies_match_pmf() {
        let d = Distribution1D::new(&[1.0, 0.0, 3.0, 6.0]).unwrap();
        let mut counts = [0usize; 4];
        let n = 100_000;
        for k in 0..n {
            let u = (k as f32 + 0.5) / n as f32;
            let (i, pmf, ur) = d.sample(u);
            assert!((0.0..1.0).contains(&ur));
            assert_eq!(pmf, d.pmf(i));
            counts[i] += 1;
        }
        assert_eq!(counts[1], 0, "zero-weight item is never chosen");
        for (i, &c) in counts.iter().enumerate() {
            // Stratified u: frequencies equal the pmf up to one stratum.
            assert!((c as f32 / n as f32 - d.pmf(i)).abs() < 2.0 / n as f32);
        }
    }

    #[test]
    fn guided_search_counts_as_the_full_search() {
        // Weights with zero runs, a spike and a non-power-of-two count; u on a fine grid, at
        // every CDF entry and its neighbours, and outside [0, 1).
        let weights: Vec<f32> = (0..37)
            .map(|i| match i % 7 {
                0 | 1 => 0.0,
                3 => 50.0,
                _ => (i as f32).sqrt(),
            })
            .collect();
        let d = Distribution1D::new(&weights).unwrap();
        let mut us: Vec<f32> = (0..=10_000).map(|k| k as f32 / 10_000.0).collect();
        for &c in &d.cdf {
            us.extend([c, c.next_down(), c.next_up()]);
        }
        us.extend([-0.5, 1.0, 1.5, f32::NAN]);
        for u in us {
            let full = d.cdf.partition_point(|&c| c <= u);
            assert_eq!(d.count_at_most(u), full, "u = {u}");
        }
    }

    #[test]
    fn all_zero_is_none() {
        assert!(Distribution1D::new(&[0.0, -1.0, f32::NAN]).is_none());
    }
}
