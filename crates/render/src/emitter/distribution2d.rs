//! A piecewise-constant 2D distribution on `[0, nx) × [0, ny)` (cells of unit size), sampled
//! by inversion of a marginal distribution over rows and a conditional distribution over the
//! cells of the chosen row (Pharr, Jakob and Humphreys, *Physically Based Rendering*, 3rd ed.,
//! §13.6.7 "Piecewise-Constant 2D Distributions").

use crate::math::Vec2;
use crate::sampling::Distribution1D;

/// Piecewise-constant distribution over an `nx × ny` grid of cells.
#[derive(Clone, Debug)]
pub struct Distribution2D {
    nx: usize,
    ny: usize,
    /// Row choice ∝ row sums.
    marginal: Distribution1D,
    /// Cell choice within each row (`None` for rows of zero weight, which are never chosen).
    conditional: Vec<Option<Distribution1D>>,
}

impl Distribution2D {
    /// Builds the distribution from row-major non-negative `weights` (`nx * ny` of them;
    /// negative and non-finite weights count as zero). `None` when every weight is zero or the
    /// sizes do not match.
    pub fn new(weights: &[f32], nx: usize, ny: usize) -> Option<Self> {
        if nx == 0 || ny == 0 || weights.len() != nx * ny {
            return None;
        }
        let conditional: Vec<Option<Distribution1D>> =
            weights.chunks(nx).map(Distribution1D::new).collect();
        let rows: Vec<f32> = conditional
            .iter()
            .map(|c| c.as_ref().map_or(0.0, |d| d.total() as f32))
            .collect();
        let marginal = Distribution1D::new(&rows)?;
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
        match &self.conditional[y] {
            Some(c) => self.marginal.pmf(y) * c.pmf(x),
            None => 0.0,
        }
    }

    /// A continuous point in `[0, nx) × [0, ny)` for uniform `u`, with its density with respect
    /// to the area of the grid (cell pmf, since cells have unit area).
    pub fn sample(&self, u: Vec2) -> (Vec2, f32) {
        let (y, pmf_y, uy) = self.marginal.sample(u.y);
        let Some(cond) = &self.conditional[y] else {
            // Unreachable: the marginal never picks an empty row.
            return (Vec2::ZERO, 0.0);
        };
        let (x, pmf_x, ux) = cond.sample(u.x);
        let p = Vec2::new(x as f32 + ux, y as f32 + uy);
        (p, pmf_y * pmf_x)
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
}
