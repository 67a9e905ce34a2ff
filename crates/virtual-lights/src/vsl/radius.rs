//! VSL radii (docs/algorithms.md §5.8; the rule is our choice, the paper's is not known):
//!
//! * k nearest neighbours (default): r_i = s · d_k(i), the distance from VPL i to the k-th
//!   nearest other VPL of the same set, so that each sphere covers about k lights and the blur
//!   follows the VPL density, like a k-NN density-estimation kernel; clamped to
//!   [`MIN_RADIUS_FRACTION`, `MAX_RADIUS_FRACTION`] of the scene's bounding radius R;
//! * global: r = p · R for every VPL (the evplp port's rule, p = 0.05 there).
//!
//! Progressive rendering shrinks the radii per pass with the progressive-photon-mapping schedule
//! r_{t+1} = r_t √((t + α)/(t + 1)), α = 0.7 ([`progressive_radius_scale`]), so averages
//! converge.
//!
//! Neighbours come from a k-d tree over the positions (median splits on the widest axis; a
//! query keeps the k best in a sorted list and skips subtrees farther than the current k-th).

use render::math::Vec3;

/// Smallest radius, as a fraction of the scene's bounding radius.
pub const MIN_RADIUS_FRACTION: f32 = 1e-4;
/// Largest radius, as a fraction of the scene's bounding radius.
pub const MAX_RADIUS_FRACTION: f32 = 0.25;
/// α of the progressive shrinking schedule.
pub const PROGRESSIVE_ALPHA: f32 = 0.7;

/// How VSL radii are chosen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RadiusRule {
    /// r_i = scale · distance to the k-th nearest VPL.
    Knn { k: u32, scale: f32 },
    /// r = fraction · scene radius.
    Global { fraction: f32 },
}

impl Default for RadiusRule {
    fn default() -> Self {
        RadiusRule::Knn { k: 10, scale: 1.0 }
    }
}

/// Radius factor of pass `t` (1-based): Π_{s<t} √((s + α)/(s + 1)).
pub fn progressive_radius_scale(t: u32) -> f32 {
    let mut scale = 1.0f64;
    for s in 1..t {
        scale *= ((s as f64 + PROGRESSIVE_ALPHA as f64) / (s as f64 + 1.0)).sqrt();
    }
    scale as f32
}

/// The radius of every VPL at `positions` under `rule`, for a scene of bounding radius
/// `scene_radius`.
pub fn radii(positions: &[Vec3], rule: RadiusRule, scene_radius: f32) -> Vec<f32> {
    let lo = MIN_RADIUS_FRACTION * scene_radius;
    let hi = MAX_RADIUS_FRACTION * scene_radius;
    let clamp = |r: f32| if r.is_finite() { r.clamp(lo, hi) } else { hi };
    match rule {
        RadiusRule::Global { fraction } => vec![clamp(fraction * scene_radius); positions.len()],
        RadiusRule::Knn { k, scale } => {
            let tree = KdTree::new(positions);
            let k = (k.max(1) as usize).min(positions.len().saturating_sub(1));
            positions
                .iter()
                .enumerate()
                .map(|(i, &p)| {
                    if k == 0 {
                        return hi; // a lone VPL: no neighbour to measure density by
                    }
                    clamp(scale * tree.kth_neighbour_distance(p, k, i))
                })
                .collect()
        }
    }
}

/// A k-d tree over points, stored as a permutation of their indices (implicit balanced tree:
/// the median of each range is its node).
pub struct KdTree<'a> {
    points: &'a [Vec3],
    /// Point indices, arranged so that each range's middle element splits it.
    order: Vec<u32>,
    /// Split axis of the node at each position of `order`.
    axis: Vec<u8>,
}

impl<'a> KdTree<'a> {
    pub fn new(points: &'a [Vec3]) -> Self {
        let mut order: Vec<u32> = (0..points.len() as u32).collect();
        let mut axis = vec![0u8; points.len()];
        build(points, &mut order, &mut axis);
        Self {
            points,
            order,
            axis,
        }
    }

    /// Distance from `p` to its `k`-th nearest point, not counting point `skip` (itself).
    pub fn kth_neighbour_distance(&self, p: Vec3, k: usize, skip: usize) -> f32 {
        let mut best: Vec<(f32, u32)> = Vec::with_capacity(k + 1);
        self.search(0, self.order.len(), p, k, skip as u32, &mut best);
        best.last().map_or(f32::INFINITY, |b| b.0.sqrt())
    }

    fn search(
        &self,
        lo: usize,
        hi: usize,
        p: Vec3,
        k: usize,
        skip: u32,
        best: &mut Vec<(f32, u32)>,
    ) {
        if lo >= hi {
            return;
        }
        let mid = (lo + hi) / 2;
        let idx = self.order[mid];
        let q = self.points[idx as usize];
        if idx != skip {
            let d2 = (q - p).length_squared();
            if best.len() < k || d2 < best[best.len() - 1].0 {
                let at = best.partition_point(|b| b.0 <= d2);
                best.insert(at, (d2, idx));
                best.truncate(k);
            }
        }
        let a = self.axis[mid] as usize;
        let delta = p[a] - q[a];
        let (near, far) = if delta < 0.0 {
            ((lo, mid), (mid + 1, hi))
        } else {
            ((mid + 1, hi), (lo, mid))
        };
        self.search(near.0, near.1, p, k, skip, best);
        if best.len() < k || delta * delta < best[best.len() - 1].0 {
            self.search(far.0, far.1, p, k, skip, best);
        }
    }
}

/// Arranges `order` (a range of the tree) so that its middle element is the median along the
/// widest axis of its points, recursively.
fn build(points: &[Vec3], order: &mut [u32], axis: &mut [u8]) {
    if order.len() <= 1 {
        return;
    }
    let (mut lo, mut hi) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
    for &i in order.iter() {
        lo = lo.min(points[i as usize]);
        hi = hi.max(points[i as usize]);
    }
    let ext = hi - lo;
    let a = if ext.x >= ext.y && ext.x >= ext.z {
        0
    } else if ext.y >= ext.z {
        1
    } else {
        2
    };
    let mid = order.len() / 2;
    order.select_nth_unstable_by(mid, |&i, &j| {
        points[i as usize][a].total_cmp(&points[j as usize][a])
    });
    axis[mid] = a as u8;
    let (left, rest) = order.split_at_mut(mid);
    let (la, ra) = axis.split_at_mut(mid);
    build(points, left, la);
    build(points, &mut rest[1..], &mut ra[1..]);
}

#[cfg(test)]
mod tests {
    use super::*;
    use render::sampling::Pcg32;

    /// The k-d tree's k-th neighbour distance equals a brute-force sort, duplicates included.
    #[test]
    fn knn_matches_brute_force() {
        let mut rng = Pcg32::new(5, 0);
        let mut pts: Vec<Vec3> = (0..500)
            .map(|_| Vec3::new(rng.next_f32(), rng.next_f32() * 0.1, rng.next_f32()))
            .collect();
        pts.extend_from_within(..20); // exact duplicates
        let tree = KdTree::new(&pts);
        for k in [1usize, 3, 10, 40] {
            for (i, &p) in pts.iter().enumerate().step_by(7) {
                let mut d: Vec<f32> = pts
                    .iter()
                    .enumerate()
                    .filter(|&(j, _)| j != i)
                    .map(|(_, q)| (*q - p).length())
                    .collect();
                d.sort_by(f32::total_cmp);
                let got = tree.kth_neighbour_distance(p, k, i);
                assert!(
                    (got - d[k - 1]).abs() <= 1e-6,
                    "k {k}, point {i}: {got} vs {}",
                    d[k - 1]
                );
            }
        }
    }

    #[test]
    fn radii_rules_and_progressive_schedule() {
        let pts: Vec<Vec3> = (0..11).map(|i| Vec3::new(i as f32, 0.0, 0.0)).collect();
        // On a line of unit spacing the 2nd neighbour of an inner point is at distance 1, of an
        // end point at 2; scale 0.5; the scene radius 100 keeps them inside the clamp.
        let r = radii(&pts, RadiusRule::Knn { k: 2, scale: 0.5 }, 100.0);
        assert_eq!((r[0], r[5], r[10]), (1.0, 0.5, 1.0));
        let g = radii(&pts, RadiusRule::Global { fraction: 0.05 }, 100.0);
        assert!(g.iter().all(|&x| x == 5.0));
        // Clamped to a quarter of the scene radius.
        let far = radii(&pts, RadiusRule::Knn { k: 2, scale: 50.0 }, 100.0);
        assert_eq!(far[5], 25.0);
        // r_{t+1} = r_t √((t + α)/(t + 1)).
        assert_eq!(progressive_radius_scale(1), 1.0);
        let s3 = progressive_radius_scale(3);
        assert!((s3 - ((1.7f32 / 2.0) * (2.7 / 3.0)).sqrt()).abs() < 1e-6);
        assert!(progressive_radius_scale(100) < progressive_radius_scale(10));
    }
}
