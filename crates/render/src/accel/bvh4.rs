//! A 4-wide BVH with SIMD box tests and ordered traversal.
//!
//! Each node stores the boxes of its four children in structure-of-arrays form, so one ray is
//! tested against all four with 4-lane SIMD (the "single ray, wide node" scheme of Wald, Benthin
//! and Boulos, "Getting Rid of Packets", IRT 2008, and Ernst and Greiner, "Multi Bounding Volume
//! Hierarchies", IRT 2008). The slab test uses the per-ray octant to pick near and far planes
//! without per-lane min/max (Williams et al., "An Efficient and Robust Ray–Box Intersection
//! Algorithm", JGT 2005) and widens the far distance by `1 + 2γ₃` (Ize, "Robust BVH Ray
//! Traversal", JCGT 2(2), 2013) so rounding never culls a box the ray passes through.
//! Closest-hit traversal visits hit children near to far and skips stacked nodes whose entry
//! distance lies beyond the closest hit so far; occlusion stops at the first hit.

use glam::{Vec3, Vec4};
use std::mem::MaybeUninit;

/// Child slot that holds nothing.
pub const EMPTY: u32 = u32::MAX;
pub(crate) const LEAF_BIT: u32 = 1 << 31;
const COUNT_SHIFT: u32 = 27;
const START_MASK: u32 = (1 << COUNT_SHIFT) - 1;
/// Traversal stack size: at most 3 entries per level and depth is bounded by the builder.
const STACK: usize = 256;
/// 1 + 2γ₃ with γₙ = nε/(1 − nε), ε = 2⁻²⁴ (Ize 2013).
const FAR_SCALE: f32 = 1.0 + 2.0 * (3.0 * f32::EPSILON * 0.5) / (1.0 - 3.0 * f32::EPSILON * 0.5);

/// Child encoding of a leaf holding primitive slots `start..start + count` (count 1..=15).
#[inline]
pub fn encode_leaf(start: u32, count: u32) -> u32 {
    debug_assert!(count > 0 && count < 16 && start <= START_MASK);
    LEAF_BIT | (count << COUNT_SHIFT) | start
}

#[inline(always)]
pub(crate) fn decode_leaf(c: u32) -> (u32, u32) {
    (c & START_MASK, (c >> COUNT_SHIFT) & 15)
}

/// Four child boxes (SoA: min x, max x, min y, max y, min z, max z) and child encodings.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(64))]
pub struct Node4 {
    pub bounds: [Vec4; 6],
    /// Node index, [`encode_leaf`] value, or [`EMPTY`].
    pub child: [u32; 4],
}

impl Node4 {
    /// A node whose four slots are empty (boxes that no ray hits).
    pub fn empty() -> Self {
        let inf = Vec4::splat(f32::INFINITY);
        Self {
            bounds: [inf, -inf, inf, -inf, inf, -inf],
            child: [EMPTY; 4],
        }
    }
}

/// A 4-wide BVH over primitive slots; what a slot holds is up to the owner.
#[derive(Clone, Debug)]
pub struct Bvh4 {
    pub nodes: Vec<Node4>,
    /// Root encoding: node 0, a single leaf, or [`EMPTY`].
    pub root: u32,
}

/// Per-ray data of the box test.
#[derive(Clone, Copy, Debug)]
pub struct BoxRay {
    org: [Vec4; 3],
    inv: [Vec4; 3],
    /// Index into `Node4::bounds` of the near plane per axis (the far plane is `near ^ 1`).
    near: [usize; 3],
}

impl BoxRay {
    /// Precomputes the box-test data; zero direction components are replaced by tiny ones of the
    /// same sign so no 0·∞ arises.
    #[inline]
    pub fn new(origin: Vec3, dir: Vec3) -> Self {
        let inv = |d: f32| {
            let d = if d.abs() < 1e-30 {
                1e-30f32.copysign(d)
            } else {
                d
            };
            1.0 / d
        };
        Self {
            org: [
                Vec4::splat(origin.x),
                Vec4::splat(origin.y),
                Vec4::splat(origin.z),
            ],
            inv: [
                Vec4::splat(inv(dir.x)),
                Vec4::splat(inv(dir.y)),
                Vec4::splat(inv(dir.z)),
            ],
            near: [
                if dir.x.is_sign_negative() { 1 } else { 0 },
                if dir.y.is_sign_negative() { 3 } else { 2 },
                if dir.z.is_sign_negative() { 5 } else { 4 },
            ],
        }
    }

    /// Entry distances of the four boxes and the mask of those entered before `t_max`.
    #[inline(always)]
    fn test(&self, n: &Node4, t_max: f32) -> (Vec4, u32) {
        let b = &n.bounds;
        let tx0 = (b[self.near[0]] - self.org[0]) * self.inv[0];
        let tx1 = (b[self.near[0] ^ 1] - self.org[0]) * self.inv[0];
        let ty0 = (b[self.near[1]] - self.org[1]) * self.inv[1];
        let ty1 = (b[self.near[1] ^ 1] - self.org[1]) * self.inv[1];
        let tz0 = (b[self.near[2]] - self.org[2]) * self.inv[2];
        let tz1 = (b[self.near[2] ^ 1] - self.org[2]) * self.inv[2];
        let t_near = tx0.max(ty0).max(tz0).max(Vec4::ZERO);
        let t_far = (tx1.min(ty1).min(tz1) * FAR_SCALE).min(Vec4::splat(t_max));
        (t_near, t_near.cmple(t_far).bitmask())
    }
}

impl Bvh4 {
    /// Replaces every leaf `(start, count)` by `f(start, count)`, visiting leaves in node order
    /// (depth first, as the builder numbers nodes), e.g. to renumber slots into groups.
    pub fn map_leaves(&mut self, mut f: impl FnMut(u32, u32) -> (u32, u32)) {
        let mut remap = |c: &mut u32| {
            if *c & LEAF_BIT != 0 && *c != EMPTY {
                let (start, count) = decode_leaf(*c);
                let (s, n) = f(start, count);
                *c = encode_leaf(s, n);
            }
        };
        if self.nodes.is_empty() {
            remap(&mut self.root);
            return;
        }
        // Nodes are written parent before children, so walking them by index with an explicit
        // stack in child order gives the traversal's depth-first order.
        let mut stack = vec![0u32];
        while let Some(i) = stack.pop() {
            let mut node = self.nodes[i as usize];
            for c in node.child.iter_mut() {
                remap(c);
            }
            self.nodes[i as usize] = node;
            for &c in node.child.iter().rev() {
                if c & LEAF_BIT == 0 {
                    stack.push(c);
                }
            }
        }
    }

    /// Closest-hit traversal: `leaf(start, count, &mut t)` tests slots and lowers `t` on a hit.
    #[inline(always)]
    pub fn closest(&self, ray: &BoxRay, t: &mut f32, mut leaf: impl FnMut(u32, u32, &mut f32)) {
        if self.root == EMPTY {
            return;
        }
        // Uninitialised: zeroing 2 KB per query cost about 6% of a path-traced render (a memset
        // in every closest-hit query), and only entries below `sp` are ever read.
        let mut stack_node = [MaybeUninit::<u32>::uninit(); STACK];
        let mut stack_t = [MaybeUninit::<f32>::uninit(); STACK];
        let mut sp = 0usize;
        let mut cur = self.root;
        loop {
            if cur & LEAF_BIT == 0 {
                let node = &self.nodes[cur as usize];
                let (t_near, mask) = ray.test(node, *t);
                if mask != 0 {
                    let tn = t_near.to_array();
                    if mask.count_ones() == 1 {
                        cur = node.child[mask.trailing_zeros() as usize];
                        continue;
                    }
                    // Sort hit children by entry distance: non-negative floats order like their
                    // bits, and the low two bits carry the slot.
                    let mut keys = [u32::MAX; 4];
                    let mut k = 0;
                    let mut m = mask;
                    while m != 0 {
                        let i = m.trailing_zeros();
                        keys[k] = (tn[i as usize].to_bits() & !3) | i;
                        k += 1;
                        m &= m - 1;
                    }
                    let keys = &mut keys[..k];
                    keys.sort_unstable();
                    for &key in keys[1..].iter().rev() {
                        let i = (key & 3) as usize;
                        stack_node[sp] = MaybeUninit::new(node.child[i]);
                        stack_t[sp] = MaybeUninit::new(tn[i]);
                        sp += 1;
                    }
                    cur = node.child[(keys[0] & 3) as usize];
                    continue;
                }
            } else if cur != EMPTY {
                let (start, count) = decode_leaf(cur);
                leaf(start, count, t);
            }
            loop {
                if sp == 0 {
                    return;
                }
                sp -= 1;
                // SAFETY: entries 0..sp were all written by the push above before `sp` passed them.
                let (t_entry, node) =
                    unsafe { (stack_t[sp].assume_init(), stack_node[sp].assume_init()) };
                if t_entry <= *t {
                    cur = node;
                    break;
                }
            }
        }
    }

    /// Any-hit traversal: `leaf(start, count)` returns true when a slot is hit before `t_max`.
    #[inline(always)]
    pub fn any(&self, ray: &BoxRay, t_max: f32, mut leaf: impl FnMut(u32, u32) -> bool) -> bool {
        if self.root == EMPTY {
            return false;
        }
        let mut stack = [MaybeUninit::<u32>::uninit(); STACK];
        let mut sp = 0usize;
        let mut cur = self.root;
        loop {
            if cur & LEAF_BIT == 0 {
                let node = &self.nodes[cur as usize];
                let (_, mut mask) = ray.test(node, t_max);
                if mask != 0 {
                    let first = mask.trailing_zeros() as usize;
                    mask &= mask - 1;
                    while mask != 0 {
                        stack[sp] = MaybeUninit::new(node.child[mask.trailing_zeros() as usize]);
                        sp += 1;
                        mask &= mask - 1;
                    }
                    cur = node.child[first];
                    continue;
                }
            } else if cur != EMPTY {
                let (start, count) = decode_leaf(cur);
                if leaf(start, count) {
                    return true;
                }
            }
            if sp == 0 {
                return false;
            }
            sp -= 1;
            // SAFETY: entries 0..sp were all written by the push above before `sp` passed them.
            cur = unsafe { stack[sp].assume_init() };
        }
    }
}
