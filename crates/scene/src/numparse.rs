//! Fast number parsing for the text mesh readers, with exactly the results of the standard
//! library: [`parse_f32`] returns what `str::parse::<f32>` returns, [`parse_i64`] what
//! `str::parse::<i64>` returns (success or failure), on every input.
//!
//! The float fast path is Clinger's ("How to Read Floating Point Numbers Accurately", PLDI
//! 1990): a decimal `m · 10^e` with `m < 2^53` and `|e| ≤ 22` has `m` and `10^|e|` exact in
//! f64, so one IEEE multiplication or division gives `RN64(x)`, the f64 nearest the value `x`.
//! Rounding that to f32 gives `RN32(x)` unless `RN64(x)` is itself an f32 rounding boundary (a
//! midpoint between two f32s): every such midpoint is an f64, and rounding is monotonic, so a
//! value `x` off the midpoints lies strictly on the same side of each midpoint as `RN64(x)`.
//! Midpoints, f32 subnormals and overflow, more than 19 digits, `inf`/`nan`, and anything
//! that is not plain `[+-]digits[.digits][(e|E)[+-]digits]` go to the standard library.

/// Exact powers of ten representable in f64 (10^0 … 10^22).
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// `text.parse::<f32>()`, faster for ordinary decimals.
#[inline]
pub fn parse_f32(text: &str) -> Result<f32, std::num::ParseFloatError> {
    match fast_f32(text.as_bytes()) {
        Some(v) => Ok(v),
        None => text.parse::<f32>(),
    }
}

/// `text.parse::<i64>()`, faster for short decimals.
#[inline]
pub fn parse_i64(text: &str) -> Result<i64, std::num::ParseIntError> {
    match fast_i64(text.as_bytes()) {
        Some(v) => Ok(v),
        None => text.parse::<i64>(),
    }
}

/// Digits of `b` from `i` accumulated into `acc` (at most `max` digits in all, counted in
/// `n`); the index after them, or `None` past `max` digits.
#[inline]
fn digits(b: &[u8], mut i: usize, acc: &mut u64, n: &mut u32, max: u32) -> Option<usize> {
    while let Some(&c) = b.get(i) {
        let d = c.wrapping_sub(b'0');
        if d > 9 {
            break;
        }
        *n += 1;
        if *n > max {
            return None;
        }
        *acc = *acc * 10 + d as u64;
        i += 1;
    }
    Some(i)
}

/// The correctly rounded f32 of a plain decimal, or `None` where the standard parser decides.
#[inline]
fn fast_f32(b: &[u8]) -> Option<f32> {
    let (neg, mut i) = match b.first() {
        Some(b'-') => (true, 1),
        Some(b'+') => (false, 1),
        _ => (false, 0),
    };
    let mut mant = 0u64;
    let mut n = 0u32;
    let int_end = digits(b, i, &mut mant, &mut n, 19)?;
    let n_int = n;
    i = int_end;
    let mut n_frac = 0u32;
    if b.get(i) == Some(&b'.') {
        let frac_end = digits(b, i + 1, &mut mant, &mut n, 19)?;
        n_frac = n - n_int;
        i = frac_end;
    }
    if n == 0 {
        return None;
    }
    let mut exp = 0i64;
    if matches!(b.get(i), Some(b'e' | b'E')) {
        i += 1;
        let eneg = match b.get(i) {
            Some(b'-') => {
                i += 1;
                true
            }
            Some(b'+') => {
                i += 1;
                false
            }
            _ => false,
        };
        let mut e = 0u64;
        let mut ne = 0u32;
        i = digits(b, i, &mut e, &mut ne, 4)?;
        if ne == 0 {
            return None;
        }
        exp = if eneg { -(e as i64) } else { e as i64 };
    }
    if i != b.len() {
        return None;
    }
    let sign = if neg { -1.0f32 } else { 1.0 };
    if mant == 0 {
        return Some(sign * 0.0);
    }
    let e10 = exp - n_frac as i64;
    if mant > 1 << 53 || !(-22..=22).contains(&e10) {
        return None;
    }
    let m = mant as f64;
    let d = if e10 >= 0 {
        m * POW10[e10 as usize]
    } else {
        m / POW10[(-e10) as usize]
    };
    // Outside the normal f32 range the boundaries are spaced differently: leave it to std.
    if !(d >= f32::MIN_POSITIVE as f64 && d < f32::MAX as f64) {
        return None;
    }
    // An f32 midpoint has its 29 low f64 fraction bits equal to 1000…0.
    const LOW: u64 = (1 << 29) - 1;
    if d.to_bits() & LOW == 1 << 28 {
        return None;
    }
    Some(sign * d as f32)
}

/// A decimal integer of at most 18 digits with an optional sign, or `None`.
#[inline]
fn fast_i64(b: &[u8]) -> Option<i64> {
    let (neg, i) = match b.first() {
        Some(b'-') => (true, 1),
        Some(b'+') => (false, 1),
        _ => (false, 0),
    };
    let mut v = 0u64;
    let mut n = 0u32;
    let end = digits(b, i, &mut v, &mut n, 18)?;
    if n == 0 || end != b.len() {
        return None;
    }
    Some(if neg { -(v as i64) } else { v as i64 })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// SplitMix64 (Steele, Lea and Flood 2014): deterministic test inputs.
    struct Mix(u64);
    impl Mix {
        fn next(&mut self) -> u64 {
            self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            z ^ (z >> 31)
        }
        fn below(&mut self, n: u64) -> u64 {
            self.next() % n
        }
    }

    fn same_f32(text: &str) {
        let want = text.parse::<f32>();
        let got = parse_f32(text);
        match (&want, &got) {
            (Ok(a), Ok(b)) => assert!(
                a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()),
                "{text:?}: std {a:e} ({:#x}), fast {b:e} ({:#x})",
                a.to_bits(),
                b.to_bits()
            ),
            (Err(_), Err(_)) => {}
            _ => panic!("{text:?}: std {want:?}, fast {got:?}"),
        }
    }

    #[test]
    fn fixed_cases_match_std() {
        for t in [
            "0",
            "-0",
            "+0",
            "0.0",
            "-0.0",
            "1",
            "-1",
            "1.",
            ".5",
            "-.5",
            "+.5",
            ".",
            "-",
            "+",
            "",
            "e5",
            "1e",
            "1e+",
            "1e-",
            "1e5",
            "1E5",
            "1e+5",
            "1e-5",
            "2.792702",
            "-4.37114e-008",
            "16777216",
            "16777217",
            "16777218",
            "16777219",
            "33554435",
            "0.1",
            "0.2",
            "0.3",
            "3.4028235e38",
            "3.4028236e38",
            "3.5e38",
            "1e39",
            "1e-38",
            "1.1754944e-38",
            "1e-45",
            "1e-46",
            "7e-46",
            "inf",
            "-inf",
            "Infinity",
            "nan",
            "NaN",
            "1.5 ",
            " 1.5",
            "1,5",
            "0x10",
            "1_000",
            "00000000000000000000001",
            "1234567890123456789",
            "12345678901234567890",
            "0.00000000000000000000000000000000000000000001",
            "9007199254740993",
            "1.00000005960464477539062500",
            "1.000000059604644775390625",
            "1.0000000596046448",
            "1.0000000596046447",
            "--1",
            "1..2",
            "1e1.5",
            "１",
        ] {
            same_f32(t);
        }
    }

    /// Every f32 rounding boundary case the fast path could get wrong is a midpoint between
    /// neighbours; these are written out exactly (ties go to std, which breaks them to even)
    /// and perturbed by one unit in the last written digit on each side.
    #[test]
    fn midpoints_and_neighbours_match_std() {
        let mut rng = Mix(7);
        for _ in 0..20_000 {
            let bits = (rng.below(0xfe) as u32 + 1) << 23 | (rng.next() as u32 & 0x7f_ffff);
            let a = f32::from_bits(bits) as f64;
            let b = f32::from_bits(bits + 1) as f64;
            let mid = (a + b) / 2.0;
            for digits in [6usize, 8, 9, 12, 16, 17] {
                same_f32(&format!("{mid:.digits$e}"));
                same_f32(&format!("{a:.digits$e}"));
            }
            same_f32(&format!("{mid}"));
        }
    }

    /// Random decimals of the shapes mesh files contain (1–19 significant digits, fixed and
    /// scientific, signs, leading zeros, exponents ±60) and random f32 bit patterns printed
    /// with `{}`/`{:e}`: 600 000 strings, each compared bit for bit with `str::parse::<f32>`.
    #[test]
    fn random_decimals_match_std() {
        let mut rng = Mix(2024);
        for _ in 0..300_000 {
            let ndig = 1 + rng.below(19) as usize;
            let mut s = String::new();
            match rng.below(4) {
                0 => s.push('-'),
                1 if rng.below(4) == 0 => s.push('+'),
                _ => {}
            }
            let digits: String = (0..ndig)
                .map(|_| char::from(b'0' + rng.below(10) as u8))
                .collect();
            let point = rng.below(ndig as u64 + 2) as usize;
            if point <= ndig {
                s.push_str(&digits[..point]);
                s.push('.');
                s.push_str(&digits[point..]);
            } else {
                s.push_str(&digits);
            }
            if rng.below(3) == 0 {
                s.push(if rng.below(2) == 0 { 'e' } else { 'E' });
                match rng.below(3) {
                    0 => s.push('-'),
                    1 => s.push('+'),
                    _ => {}
                }
                s.push_str(&format!(
                    "{:0w$}",
                    rng.below(61),
                    w = 1 + rng.below(3) as usize
                ));
            }
            same_f32(&s);
        }
        for _ in 0..150_000 {
            let v = f32::from_bits(rng.next() as u32);
            same_f32(&format!("{v}"));
            same_f32(&format!("{v:e}"));
        }
    }

    #[test]
    fn integers_match_std() {
        let mut rng = Mix(11);
        let fixed = [
            "0",
            "-0",
            "+0",
            "1",
            "-1",
            "+1",
            "",
            "-",
            "+",
            "--1",
            "1.0",
            " 1",
            "1 ",
            "a",
            "999999999999999999",
            "9223372036854775807",
            "9223372036854775808",
            "-9223372036854775808",
            "-9223372036854775809",
            "00000000000000000000000007",
        ];
        let random = (0..50_000).map(|_| {
            let n = 1 + rng.below(21) as usize;
            let sign = ["", "-", "+"][rng.below(3) as usize];
            let d: String = (0..n)
                .map(|_| char::from(b'0' + rng.below(10) as u8))
                .collect();
            format!("{sign}{d}")
        });
        for t in fixed.iter().map(|s| s.to_string()).chain(random) {
            assert_eq!(parse_i64(&t).ok(), t.parse::<i64>().ok(), "{t:?}");
            assert_eq!(parse_i64(&t).is_err(), t.parse::<i64>().is_err(), "{t:?}");
        }
    }
}
