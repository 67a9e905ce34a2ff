//! Per-slice refinement of the clustering (LightSlice: Ou and Pellacini, "LightSlice: Matrix
//! Slice Sampling for the Many-Lights Problem", SIGGRAPH Asia 2011; docs/algorithms.md §6.7).
//!
//! One global clustering serves every pixel alike, but in an occluded interior the lights that
//! matter differ from room to room: a cluster whose members look alike over all rows may hold
//! lights that light this pixel and lights that do not. The image is cut into slices — the
//! blocks of the row grid ([`SliceGrid`]), one row each — and for every slice the global clusters
//! are split further by the rows *near* it: the rows of the neighbouring blocks in the image and
//! the rows whose first hits lie closest in position and orientation
//! ([`neighbour_rows`]). Splitting uses the same cost and random-line cuts as the global
//! clustering, on these local columns only (each row relative to its sum), and stops where the
//! local rows see no difference, at the cap, or — adaptive — where the predicted relative error
//! is at most a tolerance both over the local rows (the clustering cost of Hašan et al. 2007 is
//! the estimate's variance summed over the rows) and out of sample: at a few probe pixels of the
//! slice, where every light's contribution is evaluated with and without visibility
//! ([`Probes`]), and, where asked, at the nearest rows held out of the refinement
//! (`MrcsConfig::slice_held_out`). Each slice
//! then draws its own representatives, by a mixture of the local norms, BSDF-free footprints
//! and the probes' unshadowed contributions, and its pixels gather only those.
//!
//! Every slice's clustering is a partition of all lights and every light of a cluster has a
//! positive probability (the defensive share), so each pixel's estimate stays unbiased over the
//! representative draws, as with the global clustering.

use super::cluster::{ReducedColumns, Representative, dot, pick_representatives, refine_clusters};
use render::math::{Rgb, Vec3, Vec4, luminance};
use render::sampling::Pcg32;

/// Runs of a slice's pixels whose footprints are rows of its refinement
/// ([`footprints_by_group`]): 16 runs of about 4 pixels on the 8 × 8 slices of a 128² film with
/// 256 rows. At 10⁵ lights (cap 4 096 per slice, six draws) staircase2's relMSE against brute force
/// went from 0.0060–0.036 (median 0.0093) without them to 0.0041–0.019 (median 0.0050), lower in
/// every draw (docs/results/mrcs.md).
pub const FOOTPRINT_ROWS: usize = 16;

/// The grid of `gx × gy` blocks that cuts a `width × height` film into about `rows` blocks of
/// about square shape; block (bx, by) covers x in [bx·width/gx, (bx+1)·width/gx), likewise y.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SliceGrid {
    pub width: u32,
    pub height: u32,
    pub gx: u32,
    pub gy: u32,
}

impl SliceGrid {
    pub fn new(width: u32, height: u32, rows: u32) -> Self {
        let rows = rows.max(1) as f64;
        let aspect = width as f64 / height as f64;
        let gx = ((rows * aspect).sqrt().round() as u32).clamp(1, width);
        let gy = ((rows / gx as f64).round() as u32).clamp(1, height);
        Self {
            width,
            height,
            gx,
            gy,
        }
    }

    pub fn len(&self) -> usize {
        (self.gx * self.gy) as usize
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Pixel range [lo, hi) of block `b` of `blocks` along an axis of `size` pixels.
    #[inline]
    pub fn block_range(b: u32, blocks: u32, size: u32) -> (u32, u32) {
        (
            (b as u64 * size as u64 / blocks as u64) as u32,
            ((b as u64 + 1) * size as u64 / blocks as u64) as u32,
        )
    }

    /// The block, in row-major order, that holds pixel (x, y): the largest b with
    /// ⌊b·size/blocks⌋ ≤ x, i.e. b = ⌊((x + 1)·blocks − 1)/size⌋.
    #[inline]
    pub fn slice_of(&self, (x, y): (u32, u32)) -> usize {
        let axis = |p: u32, blocks: u32, size: u32| {
            (((p.min(size - 1) as u64 + 1) * blocks as u64 - 1) / size as u64) as u32
        };
        let bx = axis(x, self.gx, self.width);
        let by = axis(y, self.gy, self.height);
        (by * self.gx + bx) as usize
    }

    /// Whether block `t` is block `s` or one of the up to eight around it in the image.
    pub fn adjacent(&self, s: usize, t: usize) -> bool {
        let gx = self.gx as usize;
        (s % gx).abs_diff(t % gx) <= 1 && (s / gx).abs_diff(t / gx) <= 1
    }
}

/// For every slice (the row of the same index), the rows that refine its clustering: itself,
/// the rows of the up to eight blocks around it in the image, and the `k` rows whose first hits
/// (`points`: position and camera-facing normal, `None` where the camera ray left the scene)
/// are nearest in d² = ‖p − p'‖²/`length`² + (1 − n·n'). Sorted, without repeats.
pub fn neighbour_rows(
    grid: &SliceGrid,
    points: &[Option<(Vec3, Vec3)>],
    length: f32,
    k: usize,
) -> Vec<Vec<usize>> {
    let inv_len2 = 1.0 / (length * length).max(1e-30);
    (0..grid.len())
        .map(|s| {
            let (bx, by) = ((s as u32) % grid.gx, (s as u32) / grid.gx);
            let mut out = Vec::new();
            for dy in -1i64..=1 {
                for dx in -1i64..=1 {
                    let (x, y) = (bx as i64 + dx, by as i64 + dy);
                    if x >= 0 && y >= 0 && x < grid.gx as i64 && y < grid.gy as i64 {
                        out.push((y * grid.gx as i64 + x) as usize);
                    }
                }
            }
            if let Some(Some((p, n))) = points.get(s) {
                let mut by_distance: Vec<(f32, usize)> = points
                    .iter()
                    .enumerate()
                    .filter(|&(t, _)| t != s)
                    .filter_map(|(t, q)| {
                        let (pq, nq) = (*q)?;
                        let d2 = (pq - *p).length_squared() * inv_len2 + (1.0 - n.dot(nq));
                        d2.is_finite().then_some((d2, t))
                    })
                    .collect();
                by_distance.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
                out.extend(by_distance.iter().take(k).map(|&(_, t)| t));
            }
            out.sort_unstable();
            out.dedup();
            out.retain(|&t| t < points.len());
            out
        })
        .collect()
}

/// The reduced matrix by row (row r holds every light's RGB entry, light after light), so that
/// a slice's few rows are read as a few contiguous runs instead of one cache line per light and
/// row; with each row's scale to relative entries, 1/(luminance of its sum over all lights + 0.01)
/// (relMSE's ε), which every slice that uses the row shares.
pub struct RowMatrix {
    pub lights: usize,
    pub data: Vec<f32>,
    pub relative_scale: Vec<f32>,
}

impl RowMatrix {
    /// Rows 0..`rows` of `columns` (row r is entries 3r..3r+3 of every column).
    pub fn new(columns: &ReducedColumns, rows: usize) -> Self {
        let order: Vec<u32> = (0..columns.len() as u32).collect();
        Self::in_order(columns, rows, &order)
    }

    /// [`RowMatrix::new`] with the lights in `order`: entry p of each row is light order[p]'s.
    pub fn in_order(columns: &ReducedColumns, rows: usize, order: &[u32]) -> Self {
        let lights = order.len();
        let mut data = vec![0.0f32; 3 * lights * rows];
        let mut sum = vec![0.0f64; 3 * rows];
        for (p, &j) in order.iter().enumerate() {
            let col = columns.column(j as usize);
            for r in 0..rows {
                let at = 3 * (r * lights + p);
                data[at..at + 3].copy_from_slice(&col[3 * r..3 * r + 3]);
            }
            for (s, &x) in sum.iter_mut().zip(col) {
                *s += x as f64;
            }
        }
        let relative_scale = sum
            .chunks_exact(3)
            .map(|s| {
                let l = 0.2126 * s[0] + 0.7152 * s[1] + 0.0722 * s[2];
                (1.0 / (l.max(0.0) + 0.01)) as f32
            })
            .collect();
        Self {
            lights,
            data,
            relative_scale,
        }
    }

    /// Row `r`'s entries as luminances, light after light.
    pub fn row_luminance(&self, r: usize) -> Vec<f32> {
        self.data[3 * r * self.lights..3 * (r + 1) * self.lights]
            .chunks_exact(3)
            .map(|c| luminance(Rgb::new(c[0], c[1], c[2])))
            .collect()
    }
}

/// What one slice's refinement reads, built in one pass over the lights: each light's column
/// of RGB entries at the slice's rows (`local_norm`, its norm, weighs representatives), and the
/// column the refinement splits by — those entries relative to their rows' sums (so that the
/// predicted error is the rows' mean relative variance) followed by the light's share of each
/// footprint row (each row at sum 1, as much as a row that saw that part of the slice:
/// [`footprints_by_group`]) — with its norms.
#[derive(Default)]
pub struct SliceColumns {
    pub local_norm: Vec<f32>,
    pub relative: ReducedColumns,
    pub relative_norm: Vec<f32>,
}

impl SliceColumns {
    pub fn new(matrix: &RowMatrix, rows: &[usize], footprint_rows: &[Vec<f32>]) -> Self {
        let mut out = Self::default();
        out.rebuild(matrix, rows, footprint_rows);
        out
    }

    /// [`SliceColumns::new`] in the storage of `self`: the relative columns are 3·rows +
    /// footprint rows wide for every light (tens of MB at 10⁵ lights), and a slice that reuses
    /// the previous one's allocation neither faults its pages in again nor zeroes them.
    pub fn rebuild(&mut self, matrix: &RowMatrix, rows: &[usize], footprint_rows: &[Vec<f32>]) {
        let n = matrix.lights;
        let runs: Vec<(&[f32], f32)> = rows
            .iter()
            .map(|&r| {
                (
                    &matrix.data[3 * r * n..3 * (r + 1) * n],
                    matrix.relative_scale[r],
                )
            })
            .collect();
        // A footprint row of zeros (or of no finite sum) stays zero.
        let unit: Vec<(&[f32], f64)> = footprint_rows
            .iter()
            .map(|row| {
                let total: f64 = row.iter().map(|&w| w as f64).sum();
                let inv = if total > 0.0 && total.is_finite() {
                    1.0 / total
                } else {
                    0.0
                };
                (row.as_slice(), inv)
            })
            .collect();
        let dim = 3 * runs.len() + unit.len();
        self.relative.dim = dim;
        // Every entry is written below: keep what the last slice left, fill only new length.
        self.relative.data.truncate(dim * n);
        self.relative.data.resize(dim * n, 0.0);
        self.local_norm.clear();
        self.relative_norm.clear();
        // A block of lights at a time: each run is read contiguously, and the block's columns
        // being written stay in the first-level cache.
        const BLOCK: usize = 32;
        let mut local_sq = [0.0f32; BLOCK];
        for (block, columns) in self
            .relative
            .data
            .chunks_mut(BLOCK * dim.max(1))
            .enumerate()
        {
            let j0 = block * BLOCK;
            let lights = columns.len() / dim;
            local_sq[..lights].fill(0.0);
            for (k, &(run, scale)) in runs.iter().enumerate() {
                let entries = &run[3 * j0..3 * (j0 + lights)];
                for (b, rgb) in entries.chunks_exact(3).enumerate() {
                    let column = &mut columns[b * dim + 3 * k..b * dim + 3 * k + 3];
                    for c in 0..3 {
                        column[c] = rgb[c] * scale;
                    }
                    local_sq[b] += rgb[0] * rgb[0] + rgb[1] * rgb[1] + rgb[2] * rgb[2];
                }
            }
            for (k, &(row, inv)) in unit.iter().enumerate() {
                for (b, &w) in row[j0..j0 + lights].iter().enumerate() {
                    columns[b * dim + 3 * runs.len() + k] = (w as f64 * inv) as f32;
                }
            }
            self.local_norm
                .extend(local_sq[..lights].iter().map(|&q| q.sqrt()));
            self.relative_norm.extend(
                columns
                    .chunks_exact(dim.max(1))
                    .map(|column| dot(column, column).sqrt()),
            );
        }
        // No rows at all (dim 0): nothing was written, every light is unseen.
        self.local_norm.resize(n, 0.0);
        self.relative_norm.resize(n, 0.0);
    }
}

/// Each light's footprints on a slice: its power's luminance times the summed unshadowed,
/// BSDF-free transfer to the first hits of the slice's pixels, c_l · c_q / max(d², r²), with
/// plain cosines ([`super::unshadowed_transfer`]) and with each cosine widened by the sphere's
/// angular radius, c = min(1, max(0, cos θ + r/d)) (|cos θ| at the light, which lights both
/// sides). The widened one counts a VSL lying on the surface it lights — both cosines 0 at its
/// centre, but its sphere reaches over the surface, and within r it covers the whole hemisphere;
/// the plain one does not spread a light's share over surfaces it only grazes. Cheap (no rays),
/// and nonzero for a light that lights a pixel of the slice although no row near it saw it — a
/// VSL's small bright spot between rows, the case that makes a representative's scale blow up.
pub fn footprint_weights(lights: &LightPositions, points: &[(Vec3, Vec3)]) -> [Vec<f32>; 2] {
    footprints_by_group(lights, points, 1).0
}

/// [`footprint_weights`] over the whole slice (`points` its pixels' first hits, in raster
/// order), and the widened ones of each of at most `groups` runs of consecutive points (whole
/// multiples of four points, about `points.len()/groups` each): the rows that let the
/// refinement tell apart lights lighting different parts of the slice
/// ([`slice_representatives`]). One pass over the points gives both.
pub fn footprints_by_group(
    lights: &LightPositions,
    points: &[(Vec3, Vec3)],
    groups: usize,
) -> ([Vec<f32>; 2], Vec<Vec<f32>>) {
    let n = lights.len;
    // Four lights in the SIMD lanes, one point broadcast to all four: every lane's sum is one
    // light's, so that no horizontal sum is needed.
    let broadcast: Vec<[Vec4; 6]> = points
        .iter()
        .map(|(q, nq)| [q.x, q.y, q.z, nq.x, nq.y, nq.z].map(Vec4::splat))
        .collect();
    let per_run = 4 * points.len().div_ceil(4).div_ceil(groups.max(1)).max(1);
    let (mut plain, mut widened) = (vec![0.0f32; n], vec![0.0f32; n]);
    let mut rows = vec![vec![0.0f32; n]; points.len().div_ceil(per_run)];
    let finite = |w: Vec4| Vec4::select(w.is_finite_mask(), w, Vec4::ZERO);
    for (g, [px, py, pz, lx, ly, lz, power, r, inv_r2]) in lights.lanes.iter().enumerate() {
        let (j, lanes) = (4 * g, (n - 4 * g).min(4));
        let store =
            |out: &mut [f32], w: Vec4| out[j..j + lanes].copy_from_slice(&w.to_array()[..lanes]);
        let mut acc_plain = Vec4::ZERO;
        let mut acc_widened = Vec4::ZERO;
        for (run, run_points) in broadcast.chunks(per_run).enumerate() {
            let mut acc_run = Vec4::ZERO;
            for [qx, qy, qz, nx, ny, nz] in run_points {
                let (dx, dy, dz) = (*qx - *px, *qy - *py, *qz - *pz);
                // A point at the light's centre gets 1/r² widened (inside the sphere) and 0
                // plain (and 0 for a point light), never 0 · ∞.
                let d2 = (dx * dx + dy * dy + dz * dz).max(Vec4::splat(1e-30));
                let inv = Vec4::ONE / d2.sqrt();
                let cos_light = (*lx * dx + *ly * dy + *lz * dz).abs() * inv;
                let cos_point = -(*nx * dx + *ny * dy + *nz * dz) * inv;
                // 1 / max(d², r²) without a division.
                let falloff = (inv * inv).min(*inv_r2);
                acc_plain += cos_light * cos_point.max(Vec4::ZERO) * falloff;
                let spread = *r * inv;
                acc_run += (cos_light + spread).min(Vec4::ONE)
                    * (cos_point + spread).clamp(Vec4::ZERO, Vec4::ONE)
                    * falloff;
            }
            let w = finite(*power * acc_run);
            store(&mut rows[run], w);
            acc_widened += w;
        }
        store(&mut plain, finite(*power * acc_plain));
        store(&mut widened, acc_widened);
    }
    ([plain, widened], rows)
}

/// Where the lights are, for [`footprint_weights`]: in groups of four (SIMD lanes; the last
/// padded with lights of power 0) position, normal, luminance of power, VSL radius r (0 for
/// point lights) and 1/max(r², 10⁻¹²).
pub struct LightPositions {
    len: usize,
    lanes: Vec<[Vec4; 9]>,
}

impl LightPositions {
    /// `radius` empty for point lights.
    pub fn new(position: &[Vec3], normal: &[Vec3], power: &[f32], radius: &[f32]) -> Self {
        let lanes = (0..position.len().div_ceil(4))
            .map(|g| {
                let lane = |f: &dyn Fn(usize) -> f32| {
                    Vec4::from_array(std::array::from_fn(|l| {
                        let j = 4 * g + l;
                        if j < position.len() { f(j) } else { 0.0 }
                    }))
                };
                let r = |j: usize| radius.get(j).copied().unwrap_or(0.0);
                [
                    lane(&|j| position[j].x),
                    lane(&|j| position[j].y),
                    lane(&|j| position[j].z),
                    lane(&|j| normal[j].x),
                    lane(&|j| normal[j].y),
                    lane(&|j| normal[j].z),
                    lane(&|j| power[j]),
                    lane(&r),
                    lane(&|j| 1.0 / (r(j) * r(j)).max(1e-12)),
                ]
            })
            .collect();
        Self {
            len: position.len(),
            lanes,
        }
    }

    pub fn len(&self) -> usize {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
}

/// One slice's representatives: `global` refined by the slice's `columns` (its local rows and
/// footprint rows: lights whose footprints fall on different parts of the slice are split even
/// where no row saw them), to at most `target` clusters,
/// or fewer where the refinement's predicted relative error over those rows — and, with
/// `probes`, at the probes ([`probe_error`]) — falls to `tolerance` first ([`refine_clusters`];
/// 0: always to `target`); then one representative per cluster drawn with probability
/// p_j = (1 − δ) · mean_k (w_kj / Σ_C w_k) + δ/|C| (δ = `defensive`), the mean over the
/// weightings w_k that are not all zero on the cluster: the local norms ‖ρ_j‖ (how the nearby
/// rows see the lights), each of `footprints` (where a light can reach the slice's pixels at
/// all) and the probes' sum (how much it would add there, glossy lobes included). A defensive
/// mixture: a light that any weighting favours keeps at least 1/(k + 1) of that share, so no
/// single proxy's blind spot can make its scale blow up. A cluster that no weighting sees uses
/// `fallback` (the global selection weight).
#[allow(clippy::too_many_arguments)]
pub fn slice_representatives(
    global: &[Vec<u32>],
    columns: &SliceColumns,
    probes: &Probes,
    footprints: &[Vec<f32>],
    fallback: &[f32],
    target: usize,
    tolerance: f64,
    defensive: f32,
    rng: &mut Pcg32,
) -> Vec<Representative> {
    let (norm, relative, relative_norm) = (
        &columns.local_norm,
        &columns.relative,
        &columns.relative_norm,
    );
    let probe_sum: Option<Vec<f32>> = (!probes.unshadowed.is_empty()).then(|| {
        (0..norm.len())
            .map(|j| probes.unshadowed.iter().map(|p| p[j]).sum())
            .collect()
    });
    let mut clusters = refine_clusters(
        relative,
        relative_norm,
        global.to_vec(),
        target,
        tolerance,
        rng,
    );
    let weightings: Vec<&[f32]> = std::iter::once(norm.as_slice())
        .chain(footprints.iter().map(|f| f.as_slice()))
        .chain(probe_sum.as_deref())
        .collect();
    let mut weight = mixture_weights(&clusters, &weightings, fallback);
    // The rows' predicted error is in-sample (they chose the splits); the probes say what the
    // drawn representatives would miss at other pixels of the slice. Refine on, by the rows'
    // cost order, in steps of a sixteenth of the cap, until the probes' error is down too.
    if tolerance > 0.0 && !probes.shadowed.is_empty() {
        let step = target.div_ceil(16).max(1);
        while clusters.len() < target
            && probe_error(&probes.shadowed, &weight, &clusters, defensive) > tolerance
        {
            let before = clusters.len();
            clusters = refine_clusters(
                relative,
                relative_norm,
                clusters,
                (before + step).min(target),
                0.0,
                rng,
            );
            if clusters.len() == before {
                break;
            }
            weight = mixture_weights(&clusters, &weightings, fallback);
        }
    }
    pick_representatives(&weight, &clusters, defensive, rng)
}

/// A slice's probes: at a few of its pixels, every light's contribution (luminance) without and
/// with visibility ([`crate::VplIntegrator::add_probe_luminance`]), one vector per pixel; a
/// held-out row is one more shadowed vector (its matrix entries), with no unshadowed one.
#[derive(Clone, Debug, Default)]
pub struct Probes {
    pub unshadowed: Vec<Vec<f32>>,
    pub shadowed: Vec<Vec<f32>>,
}

/// Each light's selection weight in its cluster, mean_k (w_kj / Σ_C w_k) over the weightings
/// that are not all zero on the cluster; `fallback` where all are.
fn mixture_weights(clusters: &[Vec<u32>], weightings: &[&[f32]], fallback: &[f32]) -> Vec<f32> {
    let mut weight = vec![0.0f32; fallback.len()];
    for members in clusters {
        let totals: Vec<f64> = weightings
            .iter()
            .map(|w| members.iter().map(|&j| w[j as usize] as f64).sum::<f64>())
            .collect();
        let used = totals.iter().filter(|&&t| t > 0.0).count();
        for &j in members {
            let j = j as usize;
            weight[j] = if used == 0 {
                fallback[j]
            } else {
                let share: f64 = weightings
                    .iter()
                    .zip(&totals)
                    .filter(|&(_, &t)| t > 0.0)
                    .map(|(w, &t)| w[j] as f64 / t)
                    .sum();
                (share / used as f64) as f32
            };
        }
    }
    weight
}

/// The representatives' relative variance at the probe pixels, mean over probes q of
/// Σ_C (Σ_{j∈C} a_qj²/p_j − (Σ_{j∈C} a_qj)²) / ((Σ_j a_qj)² + 0.01), with p_j the probabilities
/// [`pick_representatives`] draws by (`weight`, δ = `defensive`) and a_qj the probes' shadowed
/// luminances (or a held-out row's entries).
pub fn probe_error(
    probes: &[Vec<f32>],
    weight: &[f32],
    clusters: &[Vec<u32>],
    defensive: f32,
) -> f64 {
    if probes.is_empty() {
        return 0.0;
    }
    let defensive = defensive.clamp(0.0, 1.0) as f64;
    let (mut variance, mut total) = (vec![0.0f64; probes.len()], vec![0.0f64; probes.len()]);
    for members in clusters {
        let w: Vec<f64> = members
            .iter()
            .map(|&j| weight[j as usize].max(0.0) as f64)
            .map(|w| if w.is_finite() { w } else { 0.0 })
            .collect();
        let w_total: f64 = w.iter().sum();
        let m = members.len() as f64;
        for (q, probe) in probes.iter().enumerate() {
            let (mut second, mut first) = (0.0f64, 0.0f64);
            for (&j, &wj) in members.iter().zip(&w) {
                let a = probe[j as usize] as f64;
                first += a;
                if members.len() > 1 && a > 0.0 {
                    let p = if w_total > 0.0 {
                        (1.0 - defensive) * wj / w_total + defensive / m
                    } else {
                        1.0 / m
                    };
                    second += a * a / p;
                }
            }
            total[q] += first;
            if members.len() > 1 {
                variance[q] += (second - first * first).max(0.0);
            }
        }
    }
    variance
        .iter()
        .zip(&total)
        .map(|(v, t)| v / (t * t + 0.01))
        .sum::<f64>()
        / probes.len() as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `slice_of` puts every pixel in the block whose range holds it, for grids that do not
    /// divide the film evenly.
    #[test]
    fn slice_of_agrees_with_block_ranges() {
        for (w, h, rows) in [(128, 128, 256), (100, 37, 50), (7, 5, 300), (1, 1, 4)] {
            let g = SliceGrid::new(w, h, rows);
            for by in 0..g.gy {
                let (y0, y1) = SliceGrid::block_range(by, g.gy, h);
                for bx in 0..g.gx {
                    let (x0, x1) = SliceGrid::block_range(bx, g.gx, w);
                    for y in y0..y1 {
                        for x in x0..x1 {
                            assert_eq!(
                                g.slice_of((x, y)),
                                (by * g.gx + bx) as usize,
                                "{w}×{h}, {rows} rows: pixel ({x}, {y})"
                            );
                        }
                    }
                }
            }
        }
    }

    /// Neighbours: the 3×3 image blocks, plus the nearest first hits, with a facing normal
    /// weighing as much as the position.
    #[test]
    fn neighbours_are_image_blocks_and_nearest_hits() {
        let g = SliceGrid {
            width: 40,
            height: 10,
            gx: 4,
            gy: 1,
        };
        let up = Vec3::Y;
        let points = vec![
            Some((Vec3::ZERO, up)),
            None,
            Some((Vec3::new(10.0, 0.0, 0.0), up)),
            Some((Vec3::new(0.5, 0.0, 0.0), up)),
        ];
        let n = neighbour_rows(&g, &points, 1.0, 1);
        // Slice 0: image neighbour 1, nearest hit 3 (0.25 away against 100 for slice 2).
        assert_eq!(n[0], vec![0, 1, 3]);
        // Slice 1 has no hit: image neighbours only.
        assert_eq!(n[1], vec![0, 1, 2]);
        assert_eq!(n[3], vec![0, 2, 3]);
        // A flipped normal adds 2 to d² (2.25 against 100: slice 3 stays the nearest) …
        let mut flipped = points.clone();
        flipped[3] = Some((Vec3::new(0.5, 0.0, 0.0), -up));
        assert_eq!(neighbour_rows(&g, &flipped, 1.0, 1)[0], vec![0, 1, 3]);
        // … until a hit facing the same way lies closer than that (1.44).
        flipped[2] = Some((Vec3::new(1.2, 0.0, 0.0), up));
        assert_eq!(neighbour_rows(&g, &flipped, 1.0, 1)[0], vec![0, 1, 2]);
        // Image neighbours are the adjacent blocks, not the next index: on a 3 × 3 grid block 2
        // (end of the first row) and block 3 (start of the second) are not adjacent.
        let g = SliceGrid {
            width: 30,
            height: 30,
            gx: 3,
            gy: 3,
        };
        let none = vec![None; 9];
        for (s, rows) in neighbour_rows(&g, &none, 1.0, 0).iter().enumerate() {
            let adjacent: Vec<usize> = (0..9).filter(|&t| g.adjacent(s, t)).collect();
            assert_eq!(rows, &adjacent, "block {s}");
        }
        assert!(!g.adjacent(2, 3) && g.adjacent(2, 4) && g.adjacent(4, 0) && !g.adjacent(0, 8));
    }

    /// The vectorised footprints are the plain sums of the two transfers times the power, for
    /// point counts that do not fill the lanes, coincident points and lights on both sides.
    #[test]
    fn footprints_are_power_times_summed_transfer() {
        let mut rng = Pcg32::new(5, 6);
        let mut v = || Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 2.0 - 1.0;
        let position: Vec<Vec3> = (0..7).map(|_| v()).collect();
        let normal: Vec<Vec3> = (0..7).map(|_| v().normalize()).collect();
        let power = [1.0, 2.0, 0.5, 3.0, 1.0, 0.0, 4.0];
        let radius = [0.0, 0.1, 0.5, 0.01, 1.0, 0.2, 0.3];
        let mut points: Vec<(Vec3, Vec3)> = (0..13).map(|_| (v(), v().normalize())).collect();
        points.push((position[2], normal[0]));
        let lights = LightPositions::new(&position, &normal, &power, &radius);
        let [plain, widened] = footprint_weights(&lights, &points);
        for j in 0..7 {
            let r = radius[j];
            let r2 = r * r;
            // The widened transfer, written out plainly; at the light's own position (inside
            // its sphere) 1/r², and 0 for a point light.
            let wide = |(q, nq): (Vec3, Vec3)| {
                let d = q - position[j];
                if d.length() == 0.0 {
                    return if r > 0.0 { 1.0 / r2 } else { 0.0 };
                }
                let w = d.normalize();
                let spread = r / d.length();
                let cl = (normal[j].dot(w).abs() + spread).min(1.0);
                let cq = (nq.dot(-w) + spread).clamp(0.0, 1.0);
                cl * cq / d.length_squared().max(r2)
            };
            let flat = |(q, nq): (Vec3, Vec3)| {
                super::super::unshadowed_transfer(position[j], normal[j], r2, q, nq)
            };
            for (got, transfer, name) in [
                (plain[j], &flat as &dyn Fn((Vec3, Vec3)) -> f32, "plain"),
                (widened[j], &wide, "widened"),
            ] {
                let want: f32 = power[j] * points.iter().map(|&p| transfer(p)).sum::<f32>();
                assert!(
                    (got - want).abs() <= 1e-4 * want.abs().max(1e-6),
                    "light {j}, {name}: {got} against {want}"
                );
            }
        }
    }

    /// Grouping does not change the slice's footprints; the runs' rows sum to its widened one,
    /// and each is the widened footprint of its points alone.
    #[test]
    fn footprints_by_group_sum_to_the_slice() {
        let mut rng = Pcg32::new(8, 9);
        let mut v = || Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 2.0 - 1.0;
        let position: Vec<Vec3> = (0..5).map(|_| v()).collect();
        let normal: Vec<Vec3> = (0..5).map(|_| v().normalize()).collect();
        let power = [1.0, 2.0, 0.5, 3.0, 1.0];
        let radius = [0.1, 0.2, 0.05, 0.3, 0.01];
        let points: Vec<(Vec3, Vec3)> = (0..11).map(|_| (v(), v().normalize())).collect();
        let lights = LightPositions::new(&position, &normal, &power, &radius);
        let whole = footprint_weights(&lights, &points);
        let (total, rows) = footprints_by_group(&lights, &points, 4);
        assert_eq!(
            rows.len(),
            3,
            "11 points, three groups of four lanes, one group a run"
        );
        let close = |a: f32, b: f32| (a - b).abs() <= 1e-5 * b.abs().max(1e-6);
        for j in 0..5 {
            for k in 0..2 {
                assert!(close(total[k][j], whole[k][j]), "light {j}, footprint {k}");
            }
            let runs: f32 = rows.iter().map(|r| r[j]).sum();
            assert!(close(runs, whole[1][j]), "light {j}: runs {runs}");
            for (run, range) in [(0, 0..4), (1, 4..8), (2, 8..11)] {
                let alone = footprint_weights(&lights, &points[range])[1][j];
                assert!(close(rows[run][j], alone), "light {j}, run {run}");
            }
        }
    }

    /// The slice's columns, written out plainly: each chosen row's entries over the luminance of
    /// that row's sum over all lights plus 0.01, then each footprint row over its sum (a row of
    /// zeros stays zero), for more lights than one block and a partial last block; the norms
    /// are those of the raw local entries and of the relative columns.
    #[test]
    fn slice_columns_are_relative_rows_and_unit_footprints() {
        let (n, rows) = (70, 5);
        let mut rng = Pcg32::new(11, 12);
        let mut columns = ReducedColumns::zeros(3 * rows, n);
        for x in columns.data.iter_mut() {
            *x = if rng.next_f32() < 0.3 {
                0.0
            } else {
                rng.next_f32()
            };
        }
        let matrix = RowMatrix::new(&columns, rows);
        let chosen = [1, 4];
        let footprint_rows = vec![
            (0..n).map(|_| rng.next_f32()).collect::<Vec<f32>>(),
            vec![0.0; n],
        ];
        let got = SliceColumns::new(&matrix, &chosen, &footprint_rows);
        assert_eq!(got.relative.dim, 3 * chosen.len() + 2);
        assert_eq!(got.relative.len(), n);
        let row_sum =
            |r: usize, c: usize| (0..n).map(|j| columns.column(j)[3 * r + c]).sum::<f32>();
        let footprint_total: f32 = footprint_rows[0].iter().sum();
        let close = |a: f32, b: f32| (a - b).abs() <= 1e-5 * b.abs().max(1e-6);
        for (j, &footprint) in footprint_rows[0].iter().enumerate() {
            let mut want = Vec::new();
            let mut raw_sq = 0.0f32;
            for &r in &chosen {
                let l = 0.2126 * row_sum(r, 0) + 0.7152 * row_sum(r, 1) + 0.0722 * row_sum(r, 2);
                for c in 0..3 {
                    let x = columns.column(j)[3 * r + c];
                    want.push(x / (l + 0.01));
                    raw_sq += x * x;
                }
            }
            want.push(footprint / footprint_total);
            want.push(0.0);
            let column = got.relative.column(j);
            for (k, (&a, &b)) in column.iter().zip(&want).enumerate() {
                assert!(close(a, b), "light {j}, entry {k}: {a} against {b}");
            }
            assert!(
                close(got.local_norm[j], raw_sq.sqrt()),
                "light {j}: local norm"
            );
            let norm = want.iter().map(|x| x * x).sum::<f32>().sqrt();
            assert!(
                close(got.relative_norm[j], norm),
                "light {j}: relative norm"
            );
        }
        // Rebuilt in the same storage for fewer rows, nothing of the wider columns is left.
        let mut reused = got;
        reused.rebuild(&matrix, &[2], &[]);
        let fresh = SliceColumns::new(&matrix, &[2], &[]);
        assert_eq!(reused.relative.data, fresh.relative.data);
        assert_eq!(reused.local_norm, fresh.local_norm);
    }

    /// Lights that no local row sees stay in one cluster unless footprint rows tell them apart:
    /// two lights that light different runs of the slice are split by those rows.
    #[test]
    fn footprint_rows_split_lights_no_row_saw() {
        let matrix = RowMatrix::new(&ReducedColumns::zeros(3, 2), 1);
        let global = vec![vec![0, 1]];
        let fallback = [1.0, 1.0];
        let footprint = [vec![1.0, 1.0]];
        let draw = |rows: &[Vec<f32>]| {
            slice_representatives(
                &global,
                &SliceColumns::new(&matrix, &[0], rows),
                &Probes::default(),
                &footprint,
                &fallback,
                2,
                0.0,
                0.2,
                &mut Pcg32::new(3, 4),
            )
        };
        assert_eq!(draw(&[]).len(), 1, "no row tells the two apart");
        let apart = draw(&[vec![1.0, 0.0], vec![0.0, 1.0]]);
        assert_eq!(apart.len(), 2, "{apart:?}");
        assert!(apart.iter().all(|r| r.scale == 1.0));
        let alike = draw(&[vec![1.0, 1.0], vec![2.0, 2.0]]);
        assert_eq!(
            alike.len(),
            1,
            "footprints in proportion tell nothing: {alike:?}"
        );
    }

    /// Two lights that look alike over all rows but light different rows near a slice are
    /// split for that slice; where the local rows see no difference the cluster stays whole.
    #[test]
    fn refinement_splits_only_what_local_rows_tell_apart() {
        // Three rows; lights 0 and 1 light rows 0 and 1 in opposite proportions, both row 2.
        let mut columns = ReducedColumns::zeros(9, 2);
        columns
            .column_mut(0)
            .copy_from_slice(&[1., 1., 1., 0., 0., 0., 1., 1., 1.]);
        columns
            .column_mut(1)
            .copy_from_slice(&[0., 0., 0., 1., 1., 1., 1., 1., 1.]);
        let global = vec![vec![0, 1]];
        let fallback = [1.0, 1.0];
        let mut rng = Pcg32::new(3, 4);
        let matrix = RowMatrix::new(&columns, 3);
        let near = SliceColumns::new(&matrix, &[0, 1], &[]);
        let footprint = [vec![0.0, 0.0]];
        let reps = slice_representatives(
            &global,
            &near,
            &Probes::default(),
            &footprint,
            &fallback,
            2,
            0.0,
            0.2,
            &mut rng,
        );
        assert_eq!(reps.len(), 2, "rows 0 and 1 tell the lights apart");
        assert!(reps.iter().all(|r| r.scale == 1.0));
        let far = SliceColumns::new(&matrix, &[2], &[]);
        let reps = slice_representatives(
            &global,
            &far,
            &Probes::default(),
            &footprint,
            &fallback,
            2,
            0.0,
            0.2,
            &mut rng,
        );
        assert_eq!(reps.len(), 1, "row 2 sees the two alike");
        assert!((reps[0].scale - 2.0).abs() < 1e-6, "{:?}", reps);
    }
}
