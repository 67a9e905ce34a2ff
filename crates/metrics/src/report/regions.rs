//! The worst regions of an error map: non-overlapping square windows with the largest mean
//! error, found with a summed-area table, shown in the report as crops.

use super::Crop;

/// Up to `count` non-overlapping `size × size` windows with the largest mean of `error`
/// (row-major `width × height`), best first; candidates on a grid of stride ⌈size/4⌉.
pub fn worst_regions(error: &[f32], width: u32, height: u32, size: u32, count: usize) -> Vec<Crop> {
    let (w, h) = (width as usize, height as usize);
    let s = (size as usize).min(w).min(h).max(1);
    if error.len() != w * h || w == 0 || h == 0 {
        return Vec::new();
    }
    // Summed-area table with a zero border.
    let mut sat = vec![0.0f64; (w + 1) * (h + 1)];
    for y in 0..h {
        let mut row = 0.0;
        for x in 0..w {
            row += error[y * w + x] as f64;
            sat[(y + 1) * (w + 1) + x + 1] = sat[y * (w + 1) + x + 1] + row;
        }
    }
    let sum = |x: usize, y: usize| {
        sat[(y + s) * (w + 1) + x + s] - sat[y * (w + 1) + x + s] - sat[(y + s) * (w + 1) + x]
            + sat[y * (w + 1) + x]
    };
    let stride = s.div_ceil(4).max(1);
    let positions = |n: usize| {
        let mut v: Vec<usize> = (0..=n - s).step_by(stride).collect();
        if *v.last().unwrap_or(&0) != n - s {
            v.push(n - s);
        }
        v
    };
    let mut candidates: Vec<Crop> = Vec::new();
    for &y in &positions(h) {
        for &x in &positions(w) {
            candidates.push(Crop {
                x: x as u32,
                y: y as u32,
                size: s as u32,
                score: sum(x, y) / (s * s) as f64,
            });
        }
    }
    candidates.sort_by(|a, b| b.score.total_cmp(&a.score));
    let mut out: Vec<Crop> = Vec::new();
    for c in candidates {
        if out.len() >= count {
            break;
        }
        let overlaps = out.iter().any(|o| {
            c.x < o.x + o.size && o.x < c.x + c.size && c.y < o.y + o.size && o.y < c.y + c.size
        });
        if !overlaps {
            out.push(c);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn worst_regions_finds_the_hot_spots_without_overlap() {
        let (w, h) = (64u32, 48u32);
        let mut e = vec![0.0f32; (w * h) as usize];
        for (x, y, v) in [(10, 10, 1.0), (50, 30, 0.5)] {
            for dy in 0..4 {
                for dx in 0..4 {
                    e[((y + dy) * w + x + dx) as usize] = v;
                }
            }
        }
        let c = worst_regions(&e, w, h, 8, 3);
        assert_eq!(c.len(), 3);
        assert!(
            c[0].x <= 10 && c[0].x + 8 >= 14 && c[0].y <= 10 && c[0].y + 8 >= 14,
            "{c:?}"
        );
        assert!(
            c[1].x <= 50 && c[1].x + 8 >= 54 && c[1].y <= 30 && c[1].y + 8 >= 34,
            "{c:?}"
        );
        assert!((c[0].score - 16.0 / 64.0).abs() < 1e-9);
        for (i, a) in c.iter().enumerate() {
            for b in &c[i + 1..] {
                let overlap = a.x < b.x + b.size
                    && b.x < a.x + a.size
                    && a.y < b.y + b.size
                    && b.y < a.y + a.size;
                assert!(!overlap, "{a:?} {b:?}");
            }
        }
    }
}
