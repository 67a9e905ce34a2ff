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

/// Dimension 1 of Sobol' as a 32-bit fixed-point fraction, without a loop over the index's
/// bits. The k-th column of the matrix holds, from the top bit down, row k of Pascal's triangle
/// mod 2, and C(k, j) is odd exactly when the bits of j are a subset of those of k (Lucas): so
/// fraction bit j (from the top) is the XOR of the index bits k ⊇ j, the superset transform over
/// the five bits of a bit position — one shift, mask and XOR per position bit — and the result
/// is read from the top.
#[inline]
pub fn sobol_dim1_bits(index: u32) -> u32 {
    let mut y = index;
    y ^= (y >> 1) & 0x5555_5555;
    y ^= (y >> 2) & 0x3333_3333;
    y ^= (y >> 4) & 0x0f0f_0f0f;
    y ^= (y >> 8) & 0x00ff_00ff;
    y ^= (y >> 16) & 0x0000_ffff;
    y.reverse_bits()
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

    /// The matrix applied column by column (v_{k+1} = v_k ⊕ (v_k >> 1), the recurrence that
    /// defines it): the reference for the transform.
    fn dim1_by_columns(mut index: u32) -> u32 {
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

    /// Bit for bit the columns' result for the first 2²⁰ indices and 10⁵ random ones (Pcg32
    /// seed (11, 12)), the top bits and every single bit included.
    #[test]
    fn dim1_transform_is_the_matrix() {
        let mut rng = crate::sampling::Pcg32::new(11, 12);
        let random = (0..100_000).map(|_| rng.next_u32());
        let single = (0..32).map(|b| 1u32 << b);
        for i in (0..1u32 << 20)
            .chain(random)
            .chain(single)
            .chain([u32::MAX])
        {
            assert_eq!(sobol_dim1_bits(i), dim1_by_columns(i), "index {i:#x}");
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
