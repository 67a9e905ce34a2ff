//! Binned SAH construction of a binary BVH, collapsed into the 4-wide layout of [`super::bvh4`].
//!
//! The builder follows Wald, "On fast Construction of SAH-based Bounding Volume Hierarchies"
//! (IEEE Symposium on Interactive Ray Tracing, 2007): primitive centroids are binned into
//! [`BINS`] equal intervals along each axis of the node's centroid bounds, the surface area
//! heuristic (Goldsmith and Salmon 1987; MacDonald and Booth 1990) is evaluated at every bin
//! boundary by two sweeps, and the cheapest split wins unless a leaf is cheaper. Subtrees above
//! [`PARALLEL_THRESHOLD`] primitives are built in parallel with rayon. The binary tree is then
//! collapsed into 4-wide nodes by repeatedly opening the child of largest surface area (as
//! in the BVH4 construction of Dammertz, Hanika and Keller, "Shallow Bounding Volume
//! Hierarchies for Fast SIMD Ray Tracing of Incoherent Rays", EGSR 2008).
//!
//! Cost per level of the tree (what decides the build time of a million-triangle scene): one
//! binning pass over the node's references, run in chunks in parallel for nodes above
//! [`PARALLEL_BINNING`] references, and one partition pass that also accumulates both
//! children's bounds and centroid bounds, so no node needs a separate bounds pass. The splits
//! are those of the straightforward form of the algorithm (a bounds pass, binning and a
//! partition per node), kept in the tests as `build_reference`: bounds are unions (min/max),
//! so gathering them in another order or in chunks gives the same boxes, and the trees are the
//! same.

use super::bvh4::{Bvh4, EMPTY, Node4, encode_leaf};
use glam::{Vec3A, Vec4};
use rayon::prelude::*;

/// Number of SAH bins per axis.
pub const BINS: usize = 16;
/// Largest number of primitives in a leaf.
pub const MAX_LEAF: usize = 8;
/// Subtrees with more primitives than this are built with `rayon::join`.
pub const PARALLEL_THRESHOLD: usize = 4096;
/// Nodes with more primitives than this bin them in parallel chunks of this size.
pub const PARALLEL_BINNING: usize = 1 << 16;
/// Past this depth splits are object medians, which bounds the depth (and the traversal stack).
const MAX_DEPTH: usize = 48;
/// SAH cost of one traversal step relative to one primitive test.
const TRAVERSAL_COST: f32 = 1.0;

/// An axis-aligned box.
#[derive(Clone, Copy, Debug)]
pub struct Aabb {
    pub lo: Vec3A,
    pub hi: Vec3A,
}

impl Aabb {
    /// The empty box (min = +∞, max = −∞).
    pub const EMPTY: Aabb = Aabb {
        lo: Vec3A::splat(f32::INFINITY),
        hi: Vec3A::splat(f32::NEG_INFINITY),
    };
    #[inline]
    pub(crate) fn union(self, o: Aabb) -> Aabb {
        Aabb {
            lo: self.lo.min(o.lo),
            hi: self.hi.max(o.hi),
        }
    }
    #[inline]
    pub(crate) fn grow(self, p: Vec3A) -> Aabb {
        Aabb {
            lo: self.lo.min(p),
            hi: self.hi.max(p),
        }
    }
    /// Half the surface area (0 for empty boxes).
    #[inline]
    pub fn half_area(self) -> f32 {
        let d = (self.hi - self.lo).max(Vec3A::ZERO);
        d.x * d.y + d.y * d.z + d.z * d.x
    }
    /// True when both corners are finite and ordered.
    #[inline]
    pub fn is_valid(self) -> bool {
        self.lo.is_finite() && self.hi.is_finite() && self.lo.cmple(self.hi).all()
    }
}

/// A primitive's box, its centroid and its index.
#[derive(Clone, Copy)]
struct Ref {
    bounds: Aabb,
    centroid: Vec3A,
    index: u32,
}

impl Ref {
    #[inline]
    fn new(b: Aabb, index: u32) -> Self {
        Ref {
            bounds: b,
            centroid: (b.lo + b.hi) * 0.5,
            index,
        }
    }
    #[inline]
    fn bounds(&self) -> Aabb {
        self.bounds
    }
    #[inline]
    fn centroid(&self) -> Vec3A {
        self.centroid
    }
    #[inline]
    fn index(&self) -> u32 {
        self.index
    }
}

enum BNode {
    Leaf {
        bounds: Aabb,
        start: u32,
        count: u32,
    },
    Inner {
        bounds: Aabb,
        children: Box<[BNode; 2]>,
    },
}

impl BNode {
    fn bounds(&self) -> Aabb {
        match self {
            BNode::Leaf { bounds, .. } | BNode::Inner { bounds, .. } => *bounds,
        }
    }
}

/// Builds a 4-wide BVH over primitive boxes. Boxes that are not valid (non-finite, inverted) are
/// left out, so such primitives are never tested. Returns the BVH and, for each leaf slot, the
/// index of the primitive in `boxes`.
pub fn build_bvh4(boxes: &[Aabb]) -> (Bvh4, Vec<u32>) {
    let mut refs: Vec<Ref> = boxes
        .iter()
        .enumerate()
        .filter(|(_, b)| b.is_valid())
        .map(|(i, &b)| Ref::new(b, i as u32))
        .collect();
    if refs.is_empty() {
        return (
            Bvh4 {
                nodes: Vec::new(),
                root: EMPTY,
            },
            Vec::new(),
        );
    }
    let (bounds, cb) = bounds_of(&refs);
    let root = build_node(&mut refs, 0, 0, bounds, cb);
    let order: Vec<u32> = refs.iter().map(Ref::index).collect();
    let mut nodes = Vec::with_capacity(refs.len() / 2 + 1);
    let root = collapse(&root, &mut nodes);
    (Bvh4 { nodes, root }, order)
}

/// The union of the boxes and the bounds of the centroids (in parallel chunks for many).
fn bounds_of(refs: &[Ref]) -> (Aabb, Aabb) {
    let serial = |refs: &[Ref]| {
        let mut b = Aabb::EMPTY;
        let mut cb = Aabb::EMPTY;
        for r in refs {
            b = b.union(r.bounds());
            cb = cb.grow(r.centroid());
        }
        (b, cb)
    };
    if refs.len() <= PARALLEL_BINNING {
        return serial(refs);
    }
    refs.par_chunks(PARALLEL_BINNING).map(serial).reduce(
        || (Aabb::EMPTY, Aabb::EMPTY),
        |a, b| (a.0.union(b.0), a.1.union(b.1)),
    )
}

/// Builds the subtree of `refs` (leaf slots from `offset`), whose boxes' union is `bounds` and
/// whose centroids' bounds are `cb`.
fn build_node(refs: &mut [Ref], offset: u32, depth: usize, bounds: Aabb, cb: Aabb) -> BNode {
    let n = refs.len();
    let leaf = || BNode::Leaf {
        bounds,
        start: offset,
        count: n as u32,
    };
    if n == 1 {
        return leaf();
    }
    let extent = cb.hi - cb.lo;
    let median = |refs: &mut [Ref]| {
        let mid = median_split(refs, extent);
        let (l, r) = refs.split_at(mid);
        let (lb, lc) = bounds_of(l);
        let (rb, rc) = bounds_of(r);
        (mid, [lb, rb], [lc, rc])
    };
    let (mid, child_bounds, child_cb) = if depth >= MAX_DEPTH || !(extent.max_element() > 0.0) {
        if n <= MAX_LEAF {
            return leaf();
        }
        median(refs)
    } else {
        match sah_split(refs, cb, bounds) {
            Some((axis, split)) => {
                let scale = BINS as f32 / extent[axis];
                let lo = cb.lo[axis];
                let (m, b, c) = partition(refs, |r| bin_of(r.centroid()[axis], lo, scale) < split);
                if m == 0 || m == n {
                    median(refs)
                } else {
                    (m, b, c)
                }
            }
            None if n <= MAX_LEAF => return leaf(),
            None => median(refs),
        }
    };
    let (left, right) = refs.split_at_mut(mid);
    let (l, r) = if n > PARALLEL_THRESHOLD {
        rayon::join(
            || build_node(left, offset, depth + 1, child_bounds[0], child_cb[0]),
            || {
                build_node(
                    right,
                    offset + mid as u32,
                    depth + 1,
                    child_bounds[1],
                    child_cb[1],
                )
            },
        )
    } else {
        (
            build_node(left, offset, depth + 1, child_bounds[0], child_cb[0]),
            build_node(
                right,
                offset + mid as u32,
                depth + 1,
                child_bounds[1],
                child_cb[1],
            ),
        )
    };
    BNode::Inner {
        bounds,
        children: Box::new([l, r]),
    }
}

#[inline]
fn bin_of(c: f32, lo: f32, scale: f32) -> usize {
    (((c - lo) * scale) as usize).min(BINS - 1)
}

/// Per axis and bin: the union of the boxes and the number of references binned there.
struct Bins {
    boxes: [[Aabb; BINS]; 3],
    counts: [[u32; BINS]; 3],
}

impl Bins {
    fn merge(mut self, o: Bins) -> Bins {
        for axis in 0..3 {
            for b in 0..BINS {
                self.boxes[axis][b] = self.boxes[axis][b].union(o.boxes[axis][b]);
                self.counts[axis][b] += o.counts[axis][b];
            }
        }
        self
    }
}

/// The best (axis, first bin of the right side) by SAH, or `None` when a leaf is cheaper (only
/// possible for `n <= MAX_LEAF`).
fn sah_split(refs: &[Ref], cb: Aabb, bounds: Aabb) -> Option<(usize, usize)> {
    let extent = cb.hi - cb.lo;
    let scale = Vec3A::splat(BINS as f32) / extent;
    let best = best_split_binned(refs, cb.lo, extent, scale);
    if !best.0.is_finite() {
        return None;
    }
    let area = bounds.half_area();
    let split_cost = TRAVERSAL_COST * area + best.0;
    let leaf_cost = refs.len() as f32 * area;
    if refs.len() <= MAX_LEAF && leaf_cost <= split_cost {
        return None;
    }
    Some((best.1, best.2))
}

/// The cheapest (cost, axis, first bin of the right side) by binned SAH over all bin
/// boundaries with references on both sides (cost ∞ when there is none).
fn best_split_binned(refs: &[Ref], lo: Vec3A, extent: Vec3A, scale: Vec3A) -> (f32, usize, usize) {
    let bin = |refs: &[Ref]| {
        let mut bins = Bins {
            boxes: [[Aabb::EMPTY; BINS]; 3],
            counts: [[0u32; BINS]; 3],
        };
        for r in refs {
            let bounds = r.bounds;
            let k = (r.centroid - lo) * scale;
            for axis in 0..3 {
                if extent[axis] > 0.0 {
                    let b = (k[axis] as usize).min(BINS - 1);
                    bins.boxes[axis][b] = bins.boxes[axis][b].union(bounds);
                    bins.counts[axis][b] += 1;
                }
            }
        }
        bins
    };
    let Bins {
        boxes: bin_box,
        counts: bin_count,
    } = if refs.len() > PARALLEL_BINNING {
        refs.par_chunks(PARALLEL_BINNING)
            .map(bin)
            .reduce_with(Bins::merge)
            .unwrap_or_else(|| bin(&[]))
    } else {
        bin(refs)
    };
    let mut best = (f32::INFINITY, 0usize, 0usize);
    for axis in 0..3 {
        if !(extent[axis] > 0.0) {
            continue;
        }
        // right_cost[i] = area·count of bins i.. (the right side when splitting before bin i).
        let mut right_cost = [0.0f32; BINS];
        let mut acc = Aabb::EMPTY;
        let mut cnt = 0u32;
        for i in (1..BINS).rev() {
            acc = acc.union(bin_box[axis][i]);
            cnt += bin_count[axis][i];
            right_cost[i] = if cnt > 0 {
                acc.half_area() * cnt as f32
            } else {
                0.0
            };
        }
        let mut acc = Aabb::EMPTY;
        let mut cnt = 0u32;
        for i in 1..BINS {
            acc = acc.union(bin_box[axis][i - 1]);
            cnt += bin_count[axis][i - 1];
            let cost = if cnt > 0 {
                acc.half_area() * cnt as f32
            } else {
                0.0
            } + right_cost[i];
            if cnt > 0 && (cnt as usize) < refs.len() && cost < best.0 {
                best = (cost, axis, i);
            }
        }
    }
    best
}

fn median_split(refs: &mut [Ref], extent: Vec3A) -> usize {
    let axis = extent.max_position();
    let mid = refs.len() / 2;
    refs.select_nth_unstable_by(mid, |a, b| {
        a.centroid()[axis].total_cmp(&b.centroid()[axis])
    });
    mid
}

/// Moves the references for which `left` holds to the front (each is tested once, the order
/// is that of a plain two-ended partition); returns their number and the bounds and centroid
/// bounds of both sides.
fn partition(refs: &mut [Ref], left: impl Fn(&Ref) -> bool) -> (usize, [Aabb; 2], [Aabb; 2]) {
    let mut bounds = [Aabb::EMPTY; 2];
    let mut cb = [Aabb::EMPTY; 2];
    let mut i = 0;
    let mut j = refs.len();
    while i < j {
        let r = refs[i];
        let side = if left(&r) {
            i += 1;
            0
        } else {
            j -= 1;
            refs.swap(i, j);
            1
        };
        bounds[side] = bounds[side].union(r.bounds);
        cb[side] = cb[side].grow(r.centroid);
    }
    (i, bounds, cb)
}

/// Writes the 4-wide node of `node` (and its subtree) and returns its child encoding.
fn collapse(node: &BNode, nodes: &mut Vec<Node4>) -> u32 {
    match node {
        BNode::Leaf { start, count, .. } => encode_leaf(*start, *count),
        BNode::Inner { children, .. } => {
            let index = nodes.len();
            nodes.push(Node4::empty());
            let mut kids: Vec<&BNode> = vec![&children[0], &children[1]];
            while kids.len() < 4 {
                let open = kids
                    .iter()
                    .enumerate()
                    .filter(|(_, k)| matches!(k, BNode::Inner { .. }))
                    .max_by(|a, b| {
                        a.1.bounds()
                            .half_area()
                            .total_cmp(&b.1.bounds().half_area())
                    })
                    .map(|(i, _)| i);
                let Some(i) = open else { break };
                let BNode::Inner { children, .. } = kids[i] else {
                    unreachable!()
                };
                kids[i] = &children[0];
                kids.push(&children[1]);
            }
            let mut out = Node4::empty();
            for (slot, kid) in kids.iter().enumerate() {
                let b = kid.bounds();
                let set = |v: &mut Vec4, x: f32| v[slot] = x;
                set(&mut out.bounds[0], b.lo.x);
                set(&mut out.bounds[1], b.hi.x);
                set(&mut out.bounds[2], b.lo.y);
                set(&mut out.bounds[3], b.hi.y);
                set(&mut out.bounds[4], b.lo.z);
                set(&mut out.bounds[5], b.hi.z);
                out.child[slot] = collapse(kid, nodes);
            }
            nodes[index] = out;
            index as u32
        }
    }
}

#[cfg(test)]
#[path = "build_reference.rs"]
mod reference;

#[cfg(test)]
mod tests {
    use super::*;

    /// SplitMix64: deterministic boxes.
    struct Mix(u64);
    impl Mix {
        fn next(&mut self) -> u64 {
            self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            z ^ (z >> 31)
        }
        fn unit(&mut self) -> f32 {
            (self.next() >> 40) as f32 / (1u64 << 24) as f32
        }
    }

    fn same_tree(boxes: &[Aabb]) {
        let (new, new_order) = build_bvh4(boxes);
        let (old, old_order) = reference::build_bvh4(boxes);
        assert_eq!(new_order, old_order, "leaf order");
        assert_eq!(new.root, old.root, "root");
        assert_eq!(new.nodes.len(), old.nodes.len(), "node count");
        for (k, (a, b)) in new.nodes.iter().zip(&old.nodes).enumerate() {
            assert_eq!(a.child, b.child, "node {k} children");
            // Equal as numbers (a union gathered in another order may differ in the sign of
            // a zero, which no box test can tell).
            assert_eq!(a.bounds, b.bounds, "node {k} boxes");
        }
    }

    /// Triangle-like boxes from several distributions (uniform, clustered, on a plane, many
    /// identical, some invalid), sizes around the parallel thresholds: the trees, leaf orders
    /// and boxes equal the reference builder's.
    #[test]
    fn trees_equal_the_reference_builders() {
        let mut r = Mix(5);
        for (case, n) in [1usize, 2, 7, 9, 100, 5_000, 70_000, 200_000]
            .into_iter()
            .enumerate()
        {
            let boxes: Vec<Aabb> = (0..n)
                .map(|i| {
                    let c = match (case + i) % 4 {
                        0 => Vec3A::new(r.unit(), r.unit(), r.unit()) * 100.0,
                        1 => Vec3A::new(r.unit(), r.unit() * 1e-3, r.unit()) - 0.5,
                        2 => Vec3A::new((i % 13) as f32, 0.0, -((i % 5) as f32)),
                        _ => Vec3A::splat((r.unit() * 8.0).floor()),
                    };
                    if i % 997 == 3 {
                        return Aabb {
                            lo: Vec3A::splat(f32::NAN),
                            hi: Vec3A::ONE,
                        };
                    }
                    let h = Vec3A::new(r.unit(), r.unit(), r.unit()) * 0.05;
                    Aabb {
                        lo: c - h,
                        hi: c + h,
                    }
                })
                .collect();
            same_tree(&boxes);
        }
    }
}

#[cfg(test)]
mod timing {
    use super::*;

    /// Not a check: build times of this builder and the reference on a million boxes
    /// (`cargo test -p render --lib -- --ignored build_timing --nocapture`).
    #[test]
    #[ignore]
    fn build_timing() {
        let mut s = 1u64;
        let mut unit = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 40) as f32 / (1u64 << 24) as f32
        };
        let boxes: Vec<Aabb> = (0..1_200_000)
            .map(|_| {
                let c = Vec3A::new(unit(), unit(), unit()) * 10.0;
                let h = Vec3A::splat(0.01);
                Aabb {
                    lo: c - h,
                    hi: c + h,
                }
            })
            .collect();
        // CPU seconds of this process (user + system, from /proc), less disturbed than wall
        // time on a shared machine.
        let cpu = || {
            let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
            let f: Vec<&str> = stat
                .rsplit(')')
                .next()
                .unwrap_or("")
                .split_whitespace()
                .collect();
            let ticks = |i: usize| f.get(i).and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.0);
            (ticks(11) + ticks(12)) / 100.0
        };
        for _ in 0..3 {
            let t = cpu();
            let a = build_bvh4(&boxes);
            let t1 = cpu() - t;
            let t = cpu();
            let b = reference::build_bvh4(&boxes);
            let t2 = cpu() - t;
            eprintln!(
                "new {t1:.2} s reference {t2:.2} s CPU ({} {})",
                a.0.nodes.len(),
                b.0.nodes.len()
            );
        }
    }
}
