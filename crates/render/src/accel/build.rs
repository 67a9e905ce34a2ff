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

use super::bvh4::{Bvh4, EMPTY, Node4, encode_leaf};
use super::bvh8::{Bvh8, Node8};
use glam::{Vec3A, Vec4};

/// Number of SAH bins per axis.
pub const BINS: usize = 16;
/// Largest number of primitives in a leaf.
pub const MAX_LEAF: usize = 8;
/// Subtrees with more primitives than this are built with `rayon::join`.
pub const PARALLEL_THRESHOLD: usize = 4096;
/// Past this depth splits are object medians, which bounds the depth (and the traversal stack).
const MAX_DEPTH: usize = 48;
/// SAH cost of one traversal step relative to one primitive test. Leaves test four triangles in
/// one SIMD step and a node tests all its boxes in one, so a step costs about four triangle
/// tests, not one. Measured (renders, 2 threads): kitchen-1m (1.24 M triangles) 160×90 at 64 spp
/// 3.1–3.2 s with 1, 2.6–2.8 s with 2, 2.3 s with 4 or 8, and its build 1.1–1.5 → 0.6–0.9 s;
/// living-room about 3% faster; the 36-triangle cornell-box 10% slower (its leaves grow).
const TRAVERSAL_COST: f32 = 4.0;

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
    fn union(self, o: Aabb) -> Aabb {
        Aabb {
            lo: self.lo.min(o.lo),
            hi: self.hi.max(o.hi),
        }
    }
    #[inline]
    fn grow(self, p: Vec3A) -> Aabb {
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

#[derive(Clone, Copy)]
struct Ref {
    bounds: Aabb,
    centroid: Vec3A,
    index: u32,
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
    let Some((root, order)) = build_binary(boxes) else {
        return (
            Bvh4 {
                nodes: Vec::new(),
                root: EMPTY,
            },
            Vec::new(),
        );
    };
    let mut nodes = Vec::with_capacity(order.len() / 2 + 1);
    let root = collapse(&root, &mut nodes);
    (Bvh4 { nodes, root }, order)
}

/// [`build_bvh4`] with eight children per node ([`super::bvh8`]): the same binary tree,
/// collapsed by opening the largest child until eight are open.
pub fn build_bvh8(boxes: &[Aabb]) -> (Bvh8, Vec<u32>) {
    let Some((root, order)) = build_binary(boxes) else {
        return (
            Bvh8 {
                nodes: Vec::new(),
                root: EMPTY,
            },
            Vec::new(),
        );
    };
    let mut nodes = Vec::with_capacity(order.len() / 4 + 1);
    let root = collapse8(&root, &mut nodes);
    (Bvh8 { nodes, root }, order)
}

/// The binary SAH tree over the valid boxes and the primitive index of each leaf slot; `None`
/// when no box is valid.
fn build_binary(boxes: &[Aabb]) -> Option<(BNode, Vec<u32>)> {
    let mut refs: Vec<Ref> = boxes
        .iter()
        .enumerate()
        .filter(|(_, b)| b.is_valid())
        .map(|(i, &b)| Ref {
            bounds: b,
            centroid: (b.lo + b.hi) * 0.5,
            index: i as u32,
        })
        .collect();
    if refs.is_empty() {
        return None;
    }
    let root = build_node(&mut refs, 0, 0);
    let order: Vec<u32> = refs.iter().map(|r| r.index).collect();
    Some((root, order))
}

fn bounds_of(refs: &[Ref]) -> (Aabb, Aabb) {
    let mut b = Aabb::EMPTY;
    let mut cb = Aabb::EMPTY;
    for r in refs {
        b = b.union(r.bounds);
        cb = cb.grow(r.centroid);
    }
    (b, cb)
}

fn build_node(refs: &mut [Ref], offset: u32, depth: usize) -> BNode {
    let (bounds, cb) = bounds_of(refs);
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
    let mid = if depth >= MAX_DEPTH || !(extent.max_element() > 0.0) {
        if n <= MAX_LEAF {
            return leaf();
        }
        median_split(refs, extent)
    } else {
        match sah_split(refs, cb, bounds) {
            Some((axis, split)) => {
                let scale = BINS as f32 / extent[axis];
                let lo = cb.lo[axis];
                let m = partition(refs, |r| bin_of(r.centroid[axis], lo, scale) < split);
                if m == 0 || m == n {
                    median_split(refs, extent)
                } else {
                    m
                }
            }
            None if n <= MAX_LEAF => return leaf(),
            None => median_split(refs, extent),
        }
    };
    let (left, right) = refs.split_at_mut(mid);
    let (l, r) = if n > PARALLEL_THRESHOLD {
        rayon::join(
            || build_node(left, offset, depth + 1),
            || build_node(right, offset + mid as u32, depth + 1),
        )
    } else {
        (
            build_node(left, offset, depth + 1),
            build_node(right, offset + mid as u32, depth + 1),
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

/// The best (axis, first bin of the right side) by SAH, or `None` when a leaf is cheaper (only
/// possible for `n <= MAX_LEAF`).
fn sah_split(refs: &[Ref], cb: Aabb, bounds: Aabb) -> Option<(usize, usize)> {
    let extent = cb.hi - cb.lo;
    let mut bin_box = [[Aabb::EMPTY; BINS]; 3];
    let mut bin_count = [[0u32; BINS]; 3];
    let scale = Vec3A::splat(BINS as f32) / extent;
    for r in refs {
        let k = (r.centroid - cb.lo) * scale;
        for axis in 0..3 {
            if extent[axis] > 0.0 {
                let b = (k[axis] as usize).min(BINS - 1);
                bin_box[axis][b] = bin_box[axis][b].union(r.bounds);
                bin_count[axis][b] += 1;
            }
        }
    }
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

fn median_split(refs: &mut [Ref], extent: Vec3A) -> usize {
    let axis = extent.max_position();
    let mid = refs.len() / 2;
    refs.select_nth_unstable_by(mid, |a, b| a.centroid[axis].total_cmp(&b.centroid[axis]));
    mid
}

fn partition(refs: &mut [Ref], left: impl Fn(&Ref) -> bool) -> usize {
    let mut i = 0;
    let mut j = refs.len();
    while i < j {
        if left(&refs[i]) {
            i += 1;
        } else {
            j -= 1;
            refs.swap(i, j);
        }
    }
    i
}

/// The up to `width` nodes that replace an inner node's two children: children are opened,
/// largest surface area first, until `width` are open or all are leaves.
fn open_children(children: &[BNode; 2], width: usize) -> Vec<&BNode> {
    let mut kids: Vec<&BNode> = vec![&children[0], &children[1]];
    while kids.len() < width {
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
    kids
}

/// Writes the 4-wide node of `node` (and its subtree) and returns its child encoding.
fn collapse(node: &BNode, nodes: &mut Vec<Node4>) -> u32 {
    match node {
        BNode::Leaf { start, count, .. } => encode_leaf(*start, *count),
        BNode::Inner { children, .. } => {
            let index = nodes.len();
            nodes.push(Node4::empty());
            let kids = open_children(children, 4);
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

/// Writes the 8-wide node of `node` (and its subtree) and returns its child encoding.
fn collapse8(node: &BNode, nodes: &mut Vec<Node8>) -> u32 {
    match node {
        BNode::Leaf { start, count, .. } => encode_leaf(*start, *count),
        BNode::Inner { children, .. } => {
            let index = nodes.len();
            nodes.push(Node8::empty());
            let kids = open_children(children, 8);
            let mut out = Node8::empty();
            for (slot, kid) in kids.iter().enumerate() {
                let b = kid.bounds();
                for (plane, x) in [b.lo.x, b.hi.x, b.lo.y, b.hi.y, b.lo.z, b.hi.z]
                    .into_iter()
                    .enumerate()
                {
                    out.bounds[plane][slot] = x;
                }
                out.child[slot] = collapse8(kid, nodes);
            }
            nodes[index] = out;
            index as u32
        }
    }
}
