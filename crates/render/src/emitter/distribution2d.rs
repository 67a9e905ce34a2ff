//! A piecewise-constant 2D distribution on `[0, nx) × [0, ny)` (cells of unit size), sampled
//! by a marginal distribution over rows and a conditional distribution over the cells of the
//! chosen row (Pharr, Jakob and Humphreys, *Physically Based Rendering*, 3rd ed., §13.6.7
//! "Piecewise-Constant 2D Distributions"), both drawn by the alias method
//! ([`crate::sampling::alias`]) instead of CDF inversion.
//!
//! Why alias tables: an environment map has millions of cells, so every table lookup is a cache
//! miss; guided inversion touched a guide table, the CDF and the weights of the chosen row
//! (three misses per sample), the alias method one 16-byte entry. All rows' entries live in one
//! contiguous array, and each entry carries the joint pmf (weight / total) of its own cell and
//! of its alias, so the sample's density and [`Distribution2D::pdf`] read the same stored f32:
//! the density returned with a sample is exactly the one MIS evaluates for that point.

use crate::math::Vec2;
use crate::sampling::alias::{AliasEntry, AliasTable, build_entries, slot};
use crate::sampling::huge::prefetch;
use rayon::prelude::*;

/// Piecewise-constant distribution over an `nx × ny` grid of cells.
#[derive(Clone, Debug)]
pub struct Distribution2D {
    nx: usize,
    ny: usize,
    /// Row choice ∝ row sums.
    marginal: AliasTable,
    /// Cell choice within each row, row-major (`nx` entries per row, aliases relative to the
    /// row); `pmf` fields are the joint cell probabilities. Rows of zero weight (never chosen)
    /// hold entries of zero pmf.
    conditional: Vec<AliasEntry>,
}

impl Distribution2D {
    /// Builds the distribution from row-major non-negative `weights` (`nx * ny` of them;
    /// negative and non-finite weights count as zero). `None` when every weight is zero or the
    /// sizes do not match.
    pub fn new(weights: &[f32], nx: usize, ny: usize) -> Option<Self> {
        if nx == 0 || ny == 0 || weights.len() != nx * ny || nx > u32::MAX as usize {
            return None;
        }
        let clean: Vec<f64> = weights
            .iter()
            .map(|&w| {
                if w.is_finite() && w > 0.0 {
                    w as f64
                } else {
                    0.0
                }
            })
            .collect();
        let rows: Vec<f64> = clean.chunks(nx).map(|r| r.iter().sum()).collect();
        let total: f64 = rows.iter().sum();
        if !(total > 0.0) || !total.is_finite() {
            return None;
        }
        let marginal = AliasTable::from_f64(&rows)?;
        // Rows in parallel, each written in place.
        let mut conditional = crate::sampling::huge::vec_with(nx * ny, |_| AliasEntry::default());
        conditional
            .par_chunks_mut(nx)
            .zip(clean.par_chunks(nx).zip(&rows))
            .for_each(|(out, (row, &sum))| {
                if sum > 0.0 {
                    // Thresholds and aliases from the row's own weights, pmf from the total.
                    out.copy_from_slice(&build_entries(row, sum));
                    for (entry, &w) in out.iter_mut().zip(row) {
                        entry.pmf = (w / total) as f32;
                    }
                    for k in 0..out.len() {
                        out[k].alias_pmf = out[out[k].alias as usize].pmf;
                    }
                } else {
                    for (k, entry) in out.iter_mut().enumerate() {
                        *entry = AliasEntry {
                            threshold: 1.0,
                            alias: k as u32,
                            pmf: 0.0,
                            alias_pmf: 0.0,
                        };
                    }
                }
            });
        Some(Self {
            nx,
            ny,
            marginal,
            conditional,
        })
    }

    /// Grid size (nx, ny).
    pub fn size(&self) -> (usize, usize) {
        (self.nx, self.ny)
    }

    /// Probability of cell (`x`, `y`); 0 outside the grid.
    pub fn cell_pmf(&self, x: usize, y: usize) -> f32 {
        if x >= self.nx || y >= self.ny {
            return 0.0;
        }
        self.conditional[y * self.nx + x].pmf
    }

    /// A continuous point in `[0, nx) × [0, ny)` for uniform `u`, with its density with respect
    /// to the area of the grid (cell pmf, since cells have unit area). The point lies inside
    /// the chosen cell (offsets rounded down where `x + offset` would round up to `x + 1`), so
    /// [`Self::pdf`] of the point is the returned density.
    pub fn sample(&self, u: Vec2) -> (Vec2, f32) {
        self.sample_touching(u, |_, _| {})
    }

    /// [`Self::sample`], calling `touch(x, y)` with the chosen row and the column of the alias
    /// slot before that slot is read: the slot keeps its own cell `(x, y)` with probability
    /// `threshold`, so a caller that needs the cell's data can start loading it while the slot
    /// itself is still on its way from memory (two overlapping cache misses instead of two in
    /// sequence).
    #[inline]
    pub fn sample_touching(&self, u: Vec2, touch: impl FnOnce(usize, usize)) -> (Vec2, f32) {
        let (y, _, uy) = self.marginal.sample(u.y);
        let row = &self.conditional[y * self.nx..(y + 1) * self.nx];
        let (x, f) = slot(u.x, self.nx);
        touch(x, y);
        let (x, pmf, ux) = row[x].choose(x, f);
        let p = Vec2::new(inside(x, ux), inside(y, uy));
        (p, pmf)
    }

    /// Starts loading what [`Self::sample_touching`] will read for the same `u`: the chosen
    /// row's alias slot (the marginal table is read now; it is small and mostly cached), and
    /// calls `touch(x, y)` with that slot's own cell as `sample_touching` does. A hint only:
    /// nothing is returned and nothing changes.
    #[inline]
    pub fn prefetch(&self, u: Vec2, touch: impl FnOnce(usize, usize)) {
        let (y, _, _) = self.marginal.sample(u.y);
        let (x, _) = slot(u.x, self.nx);
        prefetch(&self.conditional[y * self.nx + x]);
        touch(x, y);
    }

    /// Density (per unit grid area) at continuous grid point `p`.
    pub fn pdf(&self, p: Vec2) -> f32 {
        if !(p.x >= 0.0 && p.y >= 0.0) {
            return 0.0;
        }
        let x = (p.x as usize).min(self.nx - 1);
        let y = (p.y as usize).min(self.ny - 1);
        self.cell_pmf(x, y)
    }
}

/// `i + t` in f32, below `i + 1` (for `t` in [0, 1)).
#[inline]
fn inside(i: usize, t: f32) -> f32 {
    let v = i as f32 + t;
    let next = (i + 1) as f32;
    if v < next { v } else { next.next_down() }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::Pcg32;

    #[test]
    fn sampled_cells_follow_the_weights_and_pdf_agrees() {
        let w = [1.0, 0.0, 2.0, 0.0, 0.0, 0.0, 3.0, 4.0, 0.5];
        let d = Distribution2D::new(&w, 3, 3).unwrap();
        let total: f32 = w.iter().sum();
        let mut counts = [0usize; 9];
        let mut rng = Pcg32::new(3, 4);
        let n = 200_000;
        for _ in 0..n {
            let (p, pdf) = d.sample(rng.next_2d());
            assert_eq!(pdf, d.pdf(p));
            counts[(p.y as usize) * 3 + p.x as usize] += 1;
        }
        for (i, &c) in counts.iter().enumerate() {
            let e = w[i] / total;
            assert!((d.cell_pmf(i % 3, i / 3) - e).abs() < 1e-6);
            let sigma = (n as f32 * e * (1.0 - e)).sqrt();
            assert!(
                (c as f32 - n as f32 * e).abs() <= 5.0 * sigma + 1e-3,
                "cell {i}"
            );
        }
        assert!(Distribution2D::new(&[0.0; 4], 2, 2).is_none());
        assert!(Distribution2D::new(&[1.0; 3], 2, 2).is_none());
    }

    /// The prefetch hint names the cell the sample reads, for every `u` (so it cannot drift
    /// from `sample_touching`): 10⁴ draws (Pcg32 seed (7, 8)) on a grid with empty rows.
    #[test]
    fn prefetch_touches_the_cell_the_sample_touches() {
        let (nx, ny) = (13usize, 9usize);
        let w: Vec<f32> = (0..nx * ny)
            .map(|k| {
                if (k / nx) % 4 == 1 {
                    0.0
                } else {
                    (k % 5) as f32
                }
            })
            .collect();
        let d = Distribution2D::new(&w, nx, ny).unwrap();
        let mut rng = Pcg32::new(7, 8);
        for _ in 0..10_000 {
            let u = rng.next_2d();
            let (mut hinted, mut read) = (None, None);
            d.prefetch(u, |x, y| hinted = Some((x, y)));
            d.sample_touching(u, |x, y| read = Some((x, y)));
            assert_eq!(hinted, read, "u = {u}");
        }
    }

    /// Cell frequencies against the pmf by Pearson's χ² on a 37 × 23 grid with empty rows,
    /// empty cells and a spike (Pcg32 seed (5, 6), 10⁶ samples, rejected above the 1 − 10⁻⁴
    /// quantile, z = 3.719); every returned density equals `pdf` at the point, and the points
    /// are uniform inside their cells (quarters of the cells: χ² with 3 dof, critical 21.1 at
    /// 1 − 10⁻⁴).
    #[test]
    fn chi2_on_a_larger_grid_and_uniform_within_cells() {
        use crate::sampling::alias::tests::{chi2_critical, pearson};
        let (nx, ny) = (37usize, 23usize);
        let mut rng = Pcg32::new(1, 2);
        let w: Vec<f32> = (0..nx * ny)
            .map(|k| {
                let (x, y) = (k % nx, k / nx);
                if y % 5 == 2 || (x + y) % 7 == 0 {
                    0.0
                } else if (x, y) == (20, 11) {
                    300.0
                } else {
                    rng.next_f32() * (1.0 + y as f32)
                }
            })
            .collect();
        let d = Distribution2D::new(&w, nx, ny).unwrap();
        let n = 1_000_000u64;
        let mut counts = vec![0u64; nx * ny];
        let mut quarters = [0u64; 4];
        let mut rng = Pcg32::new(5, 6);
        for _ in 0..n {
            let (p, pdf) = d.sample(rng.next_2d());
            assert_eq!(pdf, d.pdf(p), "{p}");
            let (x, y) = (p.x as usize, p.y as usize);
            counts[y * nx + x] += 1;
            let q = (p.x.fract() >= 0.5) as usize + 2 * (p.y.fract() >= 0.5) as usize;
            quarters[q] += 1;
        }
        let pmf: Vec<f64> = (0..nx * ny)
            .map(|k| d.cell_pmf(k % nx, k / nx) as f64)
            .collect();
        let total: f64 = w.iter().map(|&x| x as f64).sum();
        for (k, &p) in pmf.iter().enumerate() {
            assert!((p - w[k] as f64 / total).abs() < 1e-7, "cell {k}");
        }
        let (chi2, dof) = pearson(&counts, &pmf, n);
        let crit = chi2_critical(dof, 3.719);
        assert!(chi2 < crit, "cells: χ² {chi2:.1} ≥ {crit:.1} (dof {dof})");
        let e = n as f64 / 4.0;
        let chi2_q: f64 = quarters.iter().map(|&c| (c as f64 - e).powi(2) / e).sum();
        assert!(chi2_q < 21.1, "quarters {quarters:?}: χ² {chi2_q:.1}");
    }
}
