//! The EXR seeds of the texture targets (`fuzz/corpus/texture/seed-exr-*`) were written by
//! OpenEXR 3.5.3, the reference implementation, through its Python bindings
//! (`fuzz/make_exr_seeds.py`), and not by the `exr` crate the renderer reads with. This test
//! reads each one with `render::image_io::decode_exr` and compares every pixel with what
//! OpenEXR wrote.
//!
//! For the lossless compressions, PXR24 and B44 on block-constant data the comparison is with
//! the values written, recomputed here from the script's formulas, and exact: the values are
//! multiples of 1/4 (or 1/64) with at most ten significant bits, which half, float, uint and
//! PXR24's 24-bit floats hold exactly, and the `pattern` images are constant on the 4 × 4
//! blocks B44 and B44A code, which those store exactly. The lossy seeds (DWAA, DWAB, B44 on
//! `noise`) are compared with OpenEXR's own decoding of them, which the script saved in
//! `tests/data/openexr_lossy_decoded.txt`. A Y-only image must come back grey (R = G = B = Y),
//! one with only layer-named channels must be refused saying so, and ZSTD and HTJ2K, which
//! `exr` does not read, must be refused with an error.

use render::image_io::decode_exr;
use std::collections::HashMap;
use std::path::Path;

/// Compressions `decode_exr` must read.
const SUPPORTED: [&str; 10] = [
    "none", "rle", "zips", "zip", "piz", "pxr24", "b44", "b44a", "dwaa", "dwab",
];

/// `pattern` of make_exr_seeds.py: channel `c` at column `i`, row `j` of the data window.
fn pattern(i: usize, j: usize, c: usize) -> f32 {
    ((3 * (i / 4) + 5 * (j / 4) + 7 * c) % 11) as f32 / 4.0 - 0.75
}

/// A Y-only image of `pattern`'s first channel, which the reader replicates to R, G and B.
fn grey(i: usize, j: usize, _: usize) -> f32 {
    pattern(i, j, 0)
}

/// `noise` of make_exr_seeds.py.
fn noise(i: usize, j: usize, c: usize) -> f32 {
    let key = ((i * 73 + j * 151 + c * 37) as u64 * 2_654_435_761) % (1 << 32);
    (key >> 22) as f32 / 64.0 - 4.0
}

/// What a channel of pixel type `kind` holds for `value` (uint channels store 4·v + 3).
fn stored(value: f32, kind: char) -> f32 {
    if kind == 'u' {
        value * 4.0 + 3.0
    } else {
        value
    }
}

/// Width, height, the values and the kinds ('h' half, 'f' float, 'u' uint) of R, G, B that a
/// variant was written with.
type Written = (usize, usize, fn(usize, usize, usize) -> f32, [char; 3]);

/// `None` for the seeds this test does not decode (layer-named channels, NaN and infinities).
fn written(variant: &str) -> Option<Written> {
    let half = ['h'; 3];
    Some(match variant {
        // Of the mipmaps and ripmaps, level 0 (the one read) alone was written.
        "half-rgb" | "window" | "tiled" | "mipmap-up" | "ripmap" => (13, 7, pattern, half),
        "float-rgb" | "mipmap-down" => (13, 7, pattern, ['f'; 3]),
        "uint-rgb" => (13, 7, pattern, ['u'; 3]),
        "mixed-rgba" => (13, 7, pattern, ['h', 'f', 'u']),
        "tall-decreasing" => (9, 37, pattern, half),
        "noise" => (13, 7, noise, half),
        "luminance" => (13, 7, grey, half),
        // The reader takes the first part with R, G and B: the second part of `z-then-rgb`
        // (half, PIZ), the first of `two-rgb` (float, PXR24).
        "z-then-rgb" => (13, 7, pattern, half),
        "two-rgb" => (13, 7, pattern, ['f'; 3]),
        // Headers with every standard attribute and custom ones of each type beside them.
        "attributes-latlong" | "attributes-cube" => (13, 7, pattern, half),
        _ => return None,
    })
}

/// OpenEXR's decoding of the lossy seeds: name → (width, height, R G B of each pixel).
fn openexr_decoded() -> HashMap<String, (usize, usize, Vec<f32>)> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/openexr_lossy_decoded.txt");
    let text = std::fs::read_to_string(&path).unwrap();
    let mut out = HashMap::new();
    for line in text.lines().filter(|l| !l.starts_with('#')) {
        let mut words = line.split(' ');
        let name = words.next().unwrap().to_string();
        let mut number = || words.next().unwrap();
        let (w, h) = (number().parse().unwrap(), number().parse().unwrap());
        let values: Vec<f32> = words.map(|v| v.parse().unwrap()).collect();
        assert_eq!(values.len(), 3 * w * h, "{}: {name}", path.display());
        out.insert(name, (w, h, values));
    }
    out
}

#[test]
fn openexr_written_seeds_decode_to_what_openexr_wrote() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/corpus/texture");
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| n.starts_with("seed-exr-"))
        .collect();
    names.sort();
    let lossy = openexr_decoded();
    let (mut exact, mut against_openexr, mut refused, mut wrong) = (0, 0, 0, Vec::new());
    for name in &names {
        let (compression, variant) = name["seed-exr-".len()..].split_once('-').unwrap();
        if variant == "layer" && SUPPORTED.contains(&compression) {
            let bytes = std::fs::read(dir.join(name)).unwrap();
            match decode_exr(&bytes[1..]) {
                Err(e) if e.contains("no layer with R, G and B channels or a Y channel") => {}
                other => wrong.push(format!("{name}: {:?}", other.map(|_| ()))),
            }
            continue;
        }
        let Some((w, h, values, kinds)) = written(variant) else {
            continue;
        };
        if compression.starts_with("dwa")
            && matches!(variant, "mipmap-down" | "mipmap-up" | "ripmap")
        {
            // Lossy, and OpenEXR's Python bindings refuse to read back these mipmaps (written
            // as level 0 alone), so there is no reference decoding to compare with.
            continue;
        }
        let bytes = std::fs::read(dir.join(name)).unwrap();
        // The first byte is the fuzz targets' reader pick; the file follows.
        let decoded = decode_exr(&bytes[1..]);
        if compression != "multipart" && !SUPPORTED.contains(&compression) {
            match decoded {
                Err(e) => {
                    assert!(e.contains("compression"), "{name}: {e}");
                    refused += 1;
                }
                Ok(_) => wrong.push(format!("{name}: decoded, but exr does not read it")),
            }
            continue;
        }
        let image = match decoded {
            Ok(image) => image,
            Err(e) => {
                wrong.push(format!("{name}: {e}"));
                continue;
            }
        };
        let want: Vec<f32> = match lossy.get(name) {
            Some((lw, lh, decoded)) => {
                assert_eq!((*lw, *lh), (w, h), "{name}");
                against_openexr += 1;
                decoded.clone()
            }
            None => {
                exact += 1;
                (0..h)
                    .flat_map(|j| (0..w).flat_map(move |i| (0..3).map(move |c| (i, j, c))))
                    .map(|(i, j, c)| stored(values(i, j, c), kinds[c]))
                    .collect()
            }
        };
        if (image.width as usize, image.height as usize) != (w, h) {
            wrong.push(format!(
                "{name}: {}×{}, written {w}×{h}",
                image.width, image.height
            ));
            continue;
        }
        let got = image.pixels.iter().flat_map(|p| [p.x, p.y, p.z]);
        if let Some((k, (g, e))) = got.zip(&want).enumerate().find(|(_, (g, e))| g != *e) {
            let (pixel, c) = (k / 3, k % 3);
            wrong.push(format!(
                "{name}: pixel ({}, {}) channel {c} is {g}, should be {e}",
                pixel % w,
                pixel / w
            ));
        }
    }
    println!(
        "{exact} seeds equal the values written, {against_openexr} OpenEXR's decoding, {refused} refused"
    );
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
    // 12 variants of each of the 10 compressions read, less DWAA's and DWAB's 3 mipmaps, 2
    // multi-part files, 2 with every attribute; 12 of each of the 2 compressions not read.
    assert_eq!(
        (exact + against_openexr, refused),
        (118, 24),
        "seeds missing"
    );
}
