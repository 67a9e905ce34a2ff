//! An 8-wide BVH traversed with AVX2: the same scheme as [`super::bvh4`] (one ray against all
//! children's boxes at once, octant-chosen near planes, the far distance widened by `1 + 2γ₃`
//! after Ize 2013, near-to-far closest-hit traversal, first-hit occlusion) with eight children
//! per node, as in Embree's BVH8 for AVX machines (Wald et al., "Embree: A Kernel Framework for
//! Efficient CPU Ray Tracing", ACM TOG 33(4), 2014) and Fuetterling et al., "Efficient Ray
//! Tracing Kernels for Modern CPU Architectures", JCGT 4(5), 2015. A wider node halves the depth
//! and the number of nodes a ray visits.
//!
//! The box test is written with AVX intrinsics in functions compiled for `avx2,fma`
//! (`#[target_feature]`); [`super::bvh::Bvh`] uses this hierarchy only when
//! `is_x86_feature_detected!` finds both at run time, and the 4-wide one otherwise, so one
//! binary runs on every x86-64. The slab test uses separate subtractions and multiplications
//! (no fused multiply-add), the arithmetic whose rounding the far-distance widening bounds.

use super::bvh4::{EMPTY, LEAF_BIT, decode_leaf, encode_leaf};

/// Traversal stack size: a node pushes at most 7 children and the path from the root is at most
/// as long as the binary tree is deep (below `MAX_DEPTH` SAH levels plus at most 32 median
/// levels), with room to spare.
const STACK: usize = 640;

/// Eight child boxes (SoA: min x, max x, min y, max y, min z, max z) and child encodings.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(64))]
pub struct Node8 {
    pub bounds: [[f32; 8]; 6],
    /// Node index, leaf encoding, or [`EMPTY`].
    pub child: [u32; 8],
}

impl Node8 {
    /// A node whose eight slots are empty (boxes that no ray hits).
    pub fn empty() -> Self {
        let (inf, ninf) = ([f32::INFINITY; 8], [f32::NEG_INFINITY; 8]);
        Self {
            bounds: [inf, ninf, inf, ninf, inf, ninf],
            child: [EMPTY; 8],
        }
    }
}

/// An 8-wide BVH over primitive slots; what a slot holds is up to the owner.
#[derive(Clone, Debug)]
pub struct Bvh8 {
    pub nodes: Vec<Node8>,
    /// Root encoding: node 0, a single leaf, or [`EMPTY`].
    pub root: u32,
}

impl Bvh8 {
    /// Replaces every leaf `(start, count)` by `f(start, count)`, visiting leaves depth first in
    /// child order.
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
}

/// What closest-hit traversal does at a leaf: test slots `start..start + count` and lower `t`
/// on a hit. A trait rather than a closure so that its `#[inline(always)]` implementation is
/// inlined into the AVX2 traversal (a closure there stays an out-of-line call per leaf).
pub trait ClosestLeaf {
    fn leaf(&mut self, start: u32, count: u32, t: &mut f32);
}

/// What any-hit traversal does at a leaf: whether a slot is hit before the query's `t_max`.
pub trait AnyLeaf {
    fn leaf(&mut self, start: u32, count: u32) -> bool;
}

/// Per-ray data of the 8-wide box test, plain arrays so it can be built without AVX.
#[derive(Clone, Copy, Debug)]
pub struct BoxRay8 {
    org: [f32; 3],
    inv: [f32; 3],
    /// Index into `Node8::bounds` of the near plane per axis (the far plane is `near ^ 1`).
    near: [usize; 3],
}

impl BoxRay8 {
    /// As [`super::bvh4::BoxRay::new`]: zero direction components become tiny ones of the same
    /// sign so no 0·∞ arises.
    #[inline]
    pub fn new(origin: glam::Vec3, dir: glam::Vec3) -> Self {
        let inv = |d: f32| {
            let d = if d.abs() < 1e-30 {
                1e-30f32.copysign(d)
            } else {
                d
            };
            1.0 / d
        };
        Self {
            org: origin.to_array(),
            inv: [inv(dir.x), inv(dir.y), inv(dir.z)],
            near: [
                if dir.x.is_sign_negative() { 1 } else { 0 },
                if dir.y.is_sign_negative() { 3 } else { 2 },
                if dir.z.is_sign_negative() { 5 } else { 4 },
            ],
        }
    }
}

#[cfg(target_arch = "x86_64")]
mod avx {
    use super::*;
    use std::arch::x86_64::*;
    use std::mem::MaybeUninit;

    /// 1 + 2γ₃, as in the 4-wide test.
    const FAR_SCALE: f32 =
        1.0 + 2.0 * (3.0 * f32::EPSILON * 0.5) / (1.0 - 3.0 * f32::EPSILON * 0.5);

    struct Lanes {
        org: [__m256; 3],
        inv: [__m256; 3],
        near: [usize; 3],
    }

    #[inline(always)]
    fn lanes(r: &BoxRay8) -> Lanes {
        // SAFETY (of the intrinsics): only called from functions compiled with AVX enabled.
        unsafe {
            Lanes {
                org: r.org.map(|o| _mm256_set1_ps(o)),
                inv: r.inv.map(|i| _mm256_set1_ps(i)),
                near: r.near,
            }
        }
    }

    /// Entry distances of the eight boxes and the mask of those entered before `t_max`.
    #[inline(always)]
    fn test(r: &Lanes, n: &Node8, t_max: __m256) -> (__m256, u32) {
        // SAFETY: AVX is enabled in every caller (see `closest`, `any`); the loads read the
        // node's 32-byte rows, which `repr(align(64))` aligns.
        unsafe {
            let b = &n.bounds;
            let slab = |axis: usize, plane: usize| {
                _mm256_mul_ps(
                    _mm256_sub_ps(_mm256_load_ps(b[plane].as_ptr()), r.org[axis]),
                    r.inv[axis],
                )
            };
            let tx0 = slab(0, r.near[0]);
            let tx1 = slab(0, r.near[0] ^ 1);
            let ty0 = slab(1, r.near[1]);
            let ty1 = slab(1, r.near[1] ^ 1);
            let tz0 = slab(2, r.near[2]);
            let tz1 = slab(2, r.near[2] ^ 1);
            let t_near = _mm256_max_ps(
                _mm256_max_ps(_mm256_max_ps(tx0, ty0), tz0),
                _mm256_setzero_ps(),
            );
            let t_far = _mm256_min_ps(
                _mm256_mul_ps(
                    _mm256_min_ps(_mm256_min_ps(tx1, ty1), tz1),
                    _mm256_set1_ps(FAR_SCALE),
                ),
                t_max,
            );
            let hit = _mm256_cmp_ps::<_CMP_LE_OQ>(t_near, t_far);
            (t_near, _mm256_movemask_ps(hit) as u32)
        }
    }

    /// Closest-hit traversal: `leaf(start, count, &mut t)` tests slots and lowers `t` on a hit.
    ///
    /// # Safety
    /// The CPU must support AVX2 and FMA.
    #[target_feature(enable = "avx2,fma")]
    pub unsafe fn closest(bvh: &Bvh8, ray: &BoxRay8, t: &mut f32, leaf: &mut impl ClosestLeaf) {
        if bvh.root == EMPTY {
            return;
        }
        let r = lanes(ray);
        let mut stack_node = [MaybeUninit::<u32>::uninit(); STACK];
        let mut stack_t = [MaybeUninit::<f32>::uninit(); STACK];
        let mut sp = 0usize;
        let mut cur = bvh.root;
        loop {
            if cur & LEAF_BIT == 0 {
                let node = &bvh.nodes[cur as usize];
                let (t_near, mask) = test(&r, node, _mm256_set1_ps(*t));
                if mask != 0 {
                    if mask & (mask - 1) == 0 {
                        cur = node.child[mask.trailing_zeros() as usize];
                        continue;
                    }
                    let mut tn = [0.0f32; 8];
                    // SAFETY: `tn` has room for eight floats (unaligned store).
                    unsafe { _mm256_storeu_ps(tn.as_mut_ptr(), t_near) };
                    // Sort hit children by entry distance (non-negative floats order like their
                    // bits; the low three bits carry the slot), by insertion: at most eight.
                    let mut keys = [0u32; 8];
                    let mut k = 0;
                    let mut m = mask;
                    while m != 0 {
                        let i = m.trailing_zeros();
                        let key = (tn[i as usize].to_bits() & !7) | i;
                        let mut j = k;
                        while j > 0 && keys[j - 1] > key {
                            keys[j] = keys[j - 1];
                            j -= 1;
                        }
                        keys[j] = key;
                        k += 1;
                        m &= m - 1;
                    }
                    for &key in keys[1..k].iter().rev() {
                        let i = (key & 7) as usize;
                        stack_node[sp] = MaybeUninit::new(node.child[i]);
                        stack_t[sp] = MaybeUninit::new(tn[i]);
                        sp += 1;
                    }
                    cur = node.child[(keys[0] & 7) as usize];
                    continue;
                }
            } else if cur != EMPTY {
                let (start, count) = decode_leaf(cur);
                leaf.leaf(start, count, t);
            }
            loop {
                if sp == 0 {
                    return;
                }
                sp -= 1;
                // SAFETY: entries 0..sp were all written by the push above before `sp` passed
                // them.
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
    ///
    /// # Safety
    /// The CPU must support AVX2 and FMA.
    #[target_feature(enable = "avx2,fma")]
    pub unsafe fn any(bvh: &Bvh8, ray: &BoxRay8, t_max: f32, leaf: &mut impl AnyLeaf) -> bool {
        if bvh.root == EMPTY {
            return false;
        }
        let r = lanes(ray);
        let t_max8 = _mm256_set1_ps(t_max);
        let mut stack = [MaybeUninit::<u32>::uninit(); STACK];
        let mut sp = 0usize;
        let mut cur = bvh.root;
        loop {
            if cur & LEAF_BIT == 0 {
                let node = &bvh.nodes[cur as usize];
                let (t_near, mut mask) = test(&r, node, t_max8);
                if mask != 0 {
                    // Descend into the nearest child first (unsorted pushes for the rest).
                    let mut first = mask.trailing_zeros() as usize;
                    if mask & (mask - 1) != 0 {
                        let mut tn = [0.0f32; 8];
                        // SAFETY: `tn` has room for eight floats (unaligned store).
                        unsafe { _mm256_storeu_ps(tn.as_mut_ptr(), t_near) };
                        let mut m = mask & (mask - 1);
                        while m != 0 {
                            let i = m.trailing_zeros() as usize;
                            if tn[i] < tn[first] {
                                first = i;
                            }
                            m &= m - 1;
                        }
                        mask &= !(1 << first);
                        while mask != 0 {
                            stack[sp] =
                                MaybeUninit::new(node.child[mask.trailing_zeros() as usize]);
                            sp += 1;
                            mask &= mask - 1;
                        }
                    }
                    cur = node.child[first];
                    continue;
                }
            } else if cur != EMPTY && leaf.leaf(decode_leaf(cur).0, decode_leaf(cur).1) {
                return true;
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

#[cfg(target_arch = "x86_64")]
pub use avx::{any, closest};

/// Whether this CPU runs the 8-wide traversal (AVX2 and FMA).
#[inline]
pub fn supported() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}
