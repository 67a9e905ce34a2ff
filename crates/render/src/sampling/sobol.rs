//! The first two dimensions of the Sobol' sequence — a (0, 2)-sequence in base 2 — with random
//! digit (XOR) scrambling, for stratified pixel sampling.
//!
//! Dimension 0 is the van der Corput radical inverse (bit reversal of the index); dimension 1 uses
//! the generator matrix whose columns follow v_{k+1} = v_k ⊕ (v_k >> 1) (Sobol' 1967; the pair is
//! the classic construction used by Kollig and Keller 2002, "Efficient Multidimensional
//! Sampling"). XOR-ing every point with the same random 32-bit vector keeps the (0, 2) property,
//! so every prefix of 2^m points has one point in each elementary interval of area 2^−m, while
//! each point on its own is uniformly distributed — the estimate stays unbiased.

use crate::math::Vec2;

/// Dimension 1 of Sobol' as a 32-bit fixed-point fraction.
#[inline]
pub fn sobol_dim1_bits(mut index: u32) -> u32 {
    let mut v = 1u32 << 31;
    let mut r = 0u32;
    while index != 0 {
        if index & 1 != 0 {
            r ^= v;
        }
        index >>= 1;
        v ^= v >> 1;
    }
    r
}

/// Point `index` of the scrambled 2D (0, 2)-sequence; `scramble` holds one 32-bit XOR mask per
/// dimension.
#[inline]
pub fn sobol_2d(index: u32, scramble: [u32; 2]) -> Vec2 {
    const TO_UNIT: f32 = 1.0 / 4_294_967_296.0;
    let x = index.reverse_bits() ^ scramble[0];
    let y = sobol_dim1_bits(index) ^ scramble[1];
    // Keep 24 bits so the float is strictly below 1.
    Vec2::new(
        (x >> 8 << 8) as f32 * TO_UNIT,
        (y >> 8 << 8) as f32 * TO_UNIT,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every elementary interval of area 1/16 (all shapes 1×16 … 16×1) holds exactly one of
    /// the first 16 points, for any scramble.
    #[test]
    fn first_sixteen_points_are_a_0_4_2_net() {
        for scramble in [[0u32, 0u32], [0xdead_beef, 0x1234_5678], [u32::MAX, 7]] {
            let pts: Vec<Vec2> = (0..16).map(|i| sobol_2d(i, scramble)).collect();
            for log_x in 0..=4u32 {
                let nx = 1u32 << log_x;
                let ny = 16 / nx;
                let mut count = vec![0; 16];
                for p in &pts {
                    let cx = (p.x * nx as f32) as u32;
                    let cy = (p.y * ny as f32) as u32;
                    count[(cy * nx + cx) as usize] += 1;
                }
                assert!(
                    count.iter().all(|&c| c == 1),
                    "{scramble:?} {nx}x{ny}: {count:?}"
                );
            }
        }
    }

    #[test]
    fn points_lie_in_unit_square() {
        for i in 0..1000 {
            let p = sobol_2d(i, [0xffff_ffff, 0xffff_ffff]);
            assert!((0.0..1.0).contains(&p.x) && (0.0..1.0).contains(&p.y));
        }
    }
}
