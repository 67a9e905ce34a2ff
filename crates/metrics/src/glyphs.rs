//! A tiny 3×5-pixel bitmap font (digits, `.`, `-`, `+`, `%`, space and the capitals that metric
//! names need), drawn by hand for the numeric scales of the error maps, and the number
//! formatting those scales use.

/// Glyph width and height in font pixels (one more column of spacing between glyphs).
pub const GLYPH_W: u32 = 3;
/// Glyph height in font pixels.
pub const GLYPH_H: u32 = 5;

/// The rows (top to bottom, `#` set) of a character's glyph; `None` if the font lacks it.
fn glyph(c: char) -> Option<[&'static str; 5]> {
    Some(match c.to_ascii_uppercase() {
        '0' => ["###", "#.#", "#.#", "#.#", "###"],
        '1' => [".#.", "##.", ".#.", ".#.", "###"],
        '2' => ["###", "..#", "###", "#..", "###"],
        '3' => ["###", "..#", ".##", "..#", "###"],
        '4' => ["#.#", "#.#", "###", "..#", "..#"],
        '5' => ["###", "#..", "###", "..#", "###"],
        '6' => ["###", "#..", "###", "#.#", "###"],
        '7' => ["###", "..#", "..#", ".#.", ".#."],
        '8' => ["###", "#.#", "###", "#.#", "###"],
        '9' => ["###", "#.#", "###", "..#", "###"],
        '.' => ["...", "...", "...", "...", ".#."],
        '-' => ["...", "...", "###", "...", "..."],
        '+' => ["...", ".#.", "###", ".#.", "..."],
        '%' => ["#.#", "..#", ".#.", "#..", "#.#"],
        ' ' => ["...", "...", "...", "...", "..."],
        'A' => [".#.", "#.#", "###", "#.#", "#.#"],
        'B' => ["##.", "#.#", "##.", "#.#", "##."],
        'E' => ["###", "#..", "##.", "#..", "###"],
        'F' => ["###", "#..", "##.", "#..", "#.."],
        'I' => ["###", ".#.", ".#.", ".#.", "###"],
        'L' => ["#..", "#..", "#..", "#..", "###"],
        'M' => ["#.#", "###", "###", "#.#", "#.#"],
        'N' => ["##.", "#.#", "#.#", "#.#", "#.#"],
        'P' => ["##.", "#.#", "##.", "#..", "#.."],
        'R' => ["##.", "#.#", "##.", "#.#", "#.#"],
        'S' => [".##", "#..", ".#.", "..#", "##."],
        'X' => ["#.#", "#.#", ".#.", "#.#", "#.#"],
        _ => return None,
    })
}

/// Width in output pixels of `text` drawn at integer `scale`.
pub fn text_width(text: &str, scale: u32) -> u32 {
    let n = text.chars().count() as u32;
    if n == 0 {
        0
    } else {
        (n * (GLYPH_W + 1) - 1) * scale
    }
}

/// Draws `text` into an 8-bit RGB buffer of `width × height` with its top-left at (`x`, `y`),
/// each font pixel a `scale × scale` square of `colour`; pixels outside the buffer are skipped,
/// characters the font lacks are drawn as a filled box.
pub fn draw_text(
    rgb: &mut [u8],
    width: u32,
    height: u32,
    (x, y): (i64, i64),
    text: &str,
    scale: u32,
    colour: [u8; 3],
) {
    let box_glyph = ["###", "###", "###", "###", "###"];
    for (k, c) in text.chars().enumerate() {
        let g = glyph(c).unwrap_or(box_glyph);
        let gx = x + (k as i64) * ((GLYPH_W + 1) * scale) as i64;
        for (row, bits) in g.iter().enumerate() {
            for (col, b) in bits.bytes().enumerate() {
                if b != b'#' {
                    continue;
                }
                for dy in 0..scale as i64 {
                    for dx in 0..scale as i64 {
                        let px = gx + col as i64 * scale as i64 + dx;
                        let py = y + row as i64 * scale as i64 + dy;
                        if px >= 0 && py >= 0 && (px as u32) < width && (py as u32) < height {
                            let i = 3 * (py as usize * width as usize + px as usize);
                            if let Some(dst) = rgb.get_mut(i..i + 3) {
                                dst.copy_from_slice(&colour);
                            }
                        }
                    }
                }
            }
        }
    }
}

/// A short label for a scale value: three significant digits (all integer digits above 1000),
/// trailing zeros dropped; plain for magnitudes in
/// [0.001, 10⁵), otherwise `mE±x` (capital E, as the font has it).
pub fn format_value(v: f64) -> String {
    if !v.is_finite() {
        return if v.is_nan() {
            "NAN".into()
        } else if v > 0.0 {
            "INF".into()
        } else {
            "-INF".into()
        };
    }
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if (1e-3..1e5).contains(&a) {
        let digits = (2 - a.log10().floor() as i32).max(0) as usize;
        let s = format!("{v:.digits$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        let e = a.log10().floor() as i32;
        let mut m = v / 10f64.powi(e);
        let mut e = e;
        if (m.abs() * 100.0).round() >= 1000.0 {
            m /= 10.0;
            e += 1;
        }
        let ms = format!("{m:.2}");
        let ms = ms.trim_end_matches('0').trim_end_matches('.');
        format!("{ms}E{e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_formatted_character_has_a_glyph() {
        for v in [
            0.0,
            1.0,
            0.25,
            0.125,
            1234.5,
            1e-7,
            -3.5e9,
            0.000999,
            99999.0,
            f64::INFINITY,
        ] {
            let s = format_value(v);
            assert!(s.chars().all(|c| glyph(c).is_some()), "{v}: {s}");
        }
        assert_eq!(format_value(0.25), "0.25");
        assert_eq!(format_value(0.125), "0.125");
        assert_eq!(format_value(1234.6), "1235");
        assert_eq!(format_value(1.5e-7), "1.5E-7");
        assert_eq!(format_value(1.0), "1");
    }

    #[test]
    fn draws_a_one_in_the_right_pixels() {
        let (w, h) = (8u32, 7u32);
        let mut buf = vec![0u8; (w * h * 3) as usize];
        draw_text(&mut buf, w, h, (1, 1), "1", 1, [255, 0, 0]);
        let set = |x: u32, y: u32| buf[(3 * (y * w + x)) as usize] == 255;
        // Column 2 (the stem) is set for all five rows; the bottom row is three wide.
        assert!((1..6).all(|y| set(2, y)));
        assert!(set(1, 5) && set(3, 5) && set(1, 2) && !set(3, 2));
        assert_eq!(text_width("10", 2), 14);
    }
}
