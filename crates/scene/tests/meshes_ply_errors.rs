//! `ply` shapes read from broken files: clear one-line errors naming the file, the element and
//! the position, and no panic on arbitrary bytes.

mod common;

use std::path::Path;

use common::ply_writer::{Fmt, Ply, XYZ, load_ply, write};
use common::temp_dir;

/// The error, which must be one line naming the mesh file and the scene element.
fn ply_error(dir: &Path, bytes: &[u8]) -> String {
    write(dir, "bad.ply", bytes);
    let e = load_ply(dir, "bad.ply", "")
        .expect_err("loaded a broken file")
        .to_string();
    assert!(!e.contains('\n'), "{e}");
    assert!(e.contains("bad.ply"), "{e}");
    assert!(e.contains("named by the element at"), "{e}");
    e
}

#[test]
fn broken_files_give_clear_errors() {
    let dir = temp_dir("ply-errors");
    let verts: [&[f64]; 3] = [&[0.0, 0.0, 0.0], &[1.0, 0.0, 0.0], &[0.0, 1.0, 0.0]];
    let good = Ply::new(Fmt::Le, &XYZ, &verts, &[&[0, 1, 2]]).bytes();
    let data_start = good.len() - 3 * 12 - 13;

    // Truncated in the middle of the face data.
    let e = ply_error(&dir, &good[..good.len() - 5]);
    assert!(e.contains("unexpected end of file"), "{e}");
    assert!(
        e.contains(&format!("byte offset {}", good.len() - 8)),
        "{e}"
    );
    assert!(e.contains("'face' element 0 of 1"), "{e}");

    // A header that claims 10^15 faces fails at once with the count, without allocating.
    let mut absurd = Ply::new(Fmt::Le, &XYZ, &verts, &[&[0, 1, 2]]);
    absurd.claimed_faces = Some(1_000_000_000_000_000);
    let absurd_bytes = absurd.bytes();
    let e = ply_error(&dir, &absurd_bytes);
    assert!(e.contains("1000000000000000 'face' elements"), "{e}");
    assert!(
        e.contains(&format!("byte offset {}", absurd_bytes.len() - 13)),
        "{e}"
    );
    // In ASCII the data simply runs out.
    absurd.fmt = Fmt::Ascii;
    let e = ply_error(&dir, &absurd.bytes());
    assert!(
        e.contains("'face' element 1 of 1000000000000000: unexpected end of file"),
        "{e}"
    );

    // Index out of range, with the face and the offset of the index.
    let e = ply_error(
        &dir,
        &Ply::new(Fmt::Le, &XYZ, &verts, &[&[0, 1, 3]]).bytes(),
    );
    assert!(
        e.contains("face 0: vertex index 3 is out of range (the file has 3 vertices)"),
        "{e}"
    );
    assert!(
        e.contains(&format!("byte offset {}", data_start + 36 + 9)),
        "{e}"
    );
    let mut neg = Ply::new(Fmt::Be, &XYZ, &verts, &[&[0, 1, 2]]);
    neg.faces[0][1] = -1.0;
    let e = ply_error(&dir, &neg.bytes());
    assert!(e.contains("vertex index -1 is out of range"), "{e}");

    // NaN and infinite positions.
    let nan: [&[f64]; 3] = [&[0.0, 0.0, 0.0], &[f64::NAN, 0.0, 0.0], &[0.0, 1.0, 0.0]];
    let e = ply_error(&dir, &Ply::new(Fmt::Le, &XYZ, &nan, &[&[0, 1, 2]]).bytes());
    assert!(e.contains("vertex 1 has a non-finite position"), "{e}");
    assert!(
        e.contains(&format!("byte offset {}", data_start + 12)),
        "{e}"
    );
    let inf: [&[f64]; 3] = [
        &[0.0, 0.0, 0.0],
        &[1.0, 0.0, 0.0],
        &[0.0, f64::INFINITY, 0.0],
    ];
    let e = ply_error(
        &dir,
        &Ply::new(Fmt::Ascii, &XYZ, &inf, &[&[0, 1, 2]]).bytes(),
    );
    assert!(e.contains("vertex 2 has a non-finite position"), "{e}");
    // ASCII errors are located by line and column of the PLY file.
    assert!(e.contains("bad.ply:13:1:"), "{e}");

    // Trailing content, a foreign file, a bad header, a missing face list.
    let mut trailing = good.clone();
    trailing.extend([0u8; 3]);
    let e = ply_error(&dir, &trailing);
    assert!(e.contains("3 bytes of trailing content"), "{e}");
    let e = ply_error(&dir, b"solid cube\nfacet normal 0 0 1\n");
    assert!(e.contains("not a PLY file"), "{e}");
    assert!(e.contains("bad.ply:1:1:"), "{e}");
    let e = ply_error(&dir, b"ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float128 x\nend_header\n");
    assert!(
        e.contains("bad.ply:4:1: unknown PLY property type 'float128'"),
        "{e}"
    );
    let e = ply_error(
        &dir,
        b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n",
    );
    assert!(e.contains("no 'end_header'"), "{e}");
    let e = ply_error(&dir, b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int corners\nend_header\n0 0 0\n3 0 0 0\n");
    assert!(
        e.contains("no 'vertex_index' or 'vertex_indices' list"),
        "{e}"
    );
    let e = ply_error(
        &dir,
        b"ply\nformat ascii 1.0\nelement vertex 99999999999999999999\nend_header\n",
    );
    assert!(e.contains("not a non-negative integer"), "{e}");

    // A file without faces is skipped with a warning, not an error.
    write(
        &dir,
        "empty.ply",
        &Ply::new(Fmt::Le, &XYZ, &verts, &[]).bytes(),
    );
    let d = load_ply(&dir, "empty.ply", "").unwrap();
    assert!(d.shapes.is_empty());
    assert!(
        d.warnings.join("\n").contains("has no faces"),
        "{:?}",
        d.warnings
    );
}

#[test]
fn arbitrary_bytes_never_panic() {
    // Every prefix and a few corruptions of a valid file load or fail cleanly.
    let dir = temp_dir("ply-fuzz");
    let verts: [&[f64]; 3] = [&[0.0, 0.0, 0.0], &[1.0, 0.0, 0.0], &[0.0, 1.0, 0.0]];
    for fmt in [Fmt::Ascii, Fmt::Le, Fmt::Be] {
        let good = Ply::new(fmt, &XYZ, &verts, &[&[0, 1, 2]]).bytes();
        for cut in 0..good.len() {
            let _ = scene::ply::parse(&good[..cut]);
        }
        for i in 0..good.len() {
            for x in [0u8, 0xff, b'9', b' '] {
                let mut b = good.clone();
                b[i] = x;
                let _ = scene::ply::parse(&b);
            }
        }
    }
    let _ = dir;
}
