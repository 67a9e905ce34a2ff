//! Mesh files read ahead on other threads (`plugins::shapes::MeshPrefetch`) must not change
//! what a load gives: the same shapes (every float to the bit), BSDFs, warnings and details in
//! the same order, and, for a scene with bad meshes, the same first error (the one a
//! one-after-another load meets first). The sequential load is the same loader in a rayon pool
//! of one thread, which reads every mesh on the loading thread.

mod common;

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use common::{scene, temp_dir};
use scene::LoadOptions;

/// The load of `xml` (as `dir/scene.xml`) in a pool of `threads` threads, as text: the whole
/// description's `Debug` (floats printed to round-trip, so equal text is equal bits) or the
/// error.
fn load_with(dir: &Path, xml: &str, threads: usize) -> String {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("thread pool");
    pool.install(
        || match scene::load_str(xml, &dir.join("scene.xml"), &LoadOptions::default()) {
            Ok(d) => format!("{d:?}"),
            Err(e) => format!("error: {e}"),
        },
    )
}

/// Loads `xml` sequentially and with 2, 3 and 5 threads (three times each, so that different
/// interleavings occur) and checks every result equals the sequential one; returns that.
fn same_in_parallel(dir: &Path, xml: &str) -> String {
    let sequential = load_with(dir, xml, 1);
    for threads in [2, 3, 5] {
        for round in 0..3 {
            let parallel = load_with(dir, xml, threads);
            assert!(
                parallel == sequential,
                "{threads} threads, round {round}: the load differs from the sequential one\nsequential: {}\nparallel:   {}",
                &sequential[..sequential.len().min(2000)],
                &parallel[..parallel.len().min(2000)]
            );
        }
    }
    sequential
}

/// OBJ text for mesh `k`: a small strip of `2 + k % 7` quads with, depending on `k`, texture
/// coordinates, normals (all or some), a degenerate triangle, a face of two corners and
/// negative indices.
fn obj_text(k: usize) -> String {
    let n = 2 + k % 7;
    let mut s = String::new();
    for i in 0..=n {
        for j in 0..2 {
            let x = i as f64 * 0.37 + k as f64 * 0.011;
            let _ = writeln!(s, "v {x:.6} {j}.{k:03} {:.7}", (i * j + k) as f64 * 1.3e-3);
            if !k.is_multiple_of(3) {
                let _ = writeln!(s, "vt {:.5} {}", i as f64 / n as f64, j);
            }
            if k % 4 == 1 {
                let _ = writeln!(s, "vn 0.{k} 0 {}", 1 + i);
            }
        }
    }
    for i in 0..n {
        let (a, b, c, d) = (2 * i + 1, 2 * i + 3, 2 * i + 4, 2 * i + 2);
        let corner = |v: usize| match (!k.is_multiple_of(3), k % 4 == 1) {
            (true, true) => format!("{v}/{v}/{v}"),
            (true, false) => format!("{v}/{v}"),
            (false, true) => format!("{v}//{v}"),
            (false, false) => format!("{v}"),
        };
        if i % 2 == 0 {
            let _ = writeln!(
                s,
                "f {} {} {} {}",
                corner(a),
                corner(b),
                corner(c),
                corner(d)
            );
        } else {
            let _ = writeln!(s, "f {} {} {}", corner(a), corner(b), corner(c));
            let _ = writeln!(s, "f {} {} {}", corner(a), corner(c), corner(d));
        }
    }
    if k % 5 == 2 {
        s += "f 1 1 2\n";
    }
    if k % 6 == 3 {
        s += "f 1 2\n";
    }
    if k % 8 == 5 {
        // A face with corners without normals makes the reader warn and drop all normals.
        s += "v 9 9 9\nf -1 1 2\n";
    }
    s
}

fn write(dir: &Path, name: &str, text: impl AsRef<[u8]>) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).expect("write test file");
    p
}

/// The shape elements of mesh `k` (file `m{k}.obj`), with options varying with `k`.
fn obj_shape(k: usize) -> String {
    let mut s = format!(
        "<shape type=\"obj\" id=\"mesh{k}\">\n  <string name=\"filename\" value=\"m{k}.obj\"/>\n"
    );
    if k % 4 == 2 {
        let _ = writeln!(
            s,
            "  <transform name=\"to_world\"><rotate y=\"1\" angle=\"{}\"/><scale value=\"1.5 0.5 -2\"/><translate x=\"{k}\"/></transform>",
            k * 17
        );
    }
    if k % 5 == 1 {
        s += "  <boolean name=\"face_normals\" value=\"true\"/>\n";
    }
    if k % 6 == 4 {
        s += "  <boolean name=\"flip_tex_coords\" value=\"false\"/>\n";
    }
    if k % 7 == 3 {
        s += "  <boolean name=\"flip_normals\" value=\"true\"/>\n";
    }
    if k % 3 == 1 {
        s += "  <bsdf type=\"plastic\"/>\n";
    }
    s += "</shape>";
    s
}

/// A scene of 60 OBJ meshes, a PLY, two meshes of a `.serialized` file, a mesh used twice,
/// a mesh without faces, one all degenerate, an instanced mesh, an area light and a sensor.
fn big_scene(dir: &Path) -> String {
    let mut body = String::new();
    body += "<sensor type=\"perspective\"><float name=\"fov\" value=\"45\"/></sensor>\n";
    body += "<bsdf type=\"diffuse\" id=\"grey\"/>\n";
    for k in 0..60 {
        write(dir, &format!("m{k}.obj"), obj_text(k));
        body += &obj_shape(k);
        body += "\n";
        if k == 10 {
            body += "<shape type=\"obj\"><string name=\"filename\" value=\"m3.obj\"/><ref id=\"grey\"/></shape>\n";
            body += "<shape type=\"rectangle\"><emitter type=\"area\"><rgb name=\"radiance\" value=\"2\"/></emitter></shape>\n";
        }
        if k == 20 {
            write(dir, "empty.obj", "v 0 0 0\n# no faces\n");
            body += "<shape type=\"obj\"><string name=\"filename\" value=\"empty.obj\"/></shape>\n";
            write(dir, "flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n");
            body += "<shape type=\"obj\"><string name=\"filename\" value=\"flat.obj\"/></shape>\n";
        }
        if k == 30 {
            write(
                dir,
                "tri.ply",
                "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n1 1 0.5\n0 1 0\n3 0 1 2\n4 0 1 2 3\n",
            );
            body += "<shape type=\"ply\"><string name=\"filename\" value=\"tri.ply\"/></shape>\n";
            let fixture =
                Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/two_meshes_v3.serialized");
            std::fs::copy(&fixture, dir.join("two.serialized")).expect("copy fixture");
            for index in [1, 0] {
                let _ = writeln!(
                    body,
                    "<shape type=\"serialized\"><string name=\"filename\" value=\"two.serialized\"/><integer name=\"shape_index\" value=\"{index}\"/></shape>"
                );
            }
        }
    }
    body += "<shape type=\"shapegroup\" id=\"group\"><shape type=\"obj\"><string name=\"filename\" value=\"m7.obj\"/></shape></shape>\n";
    body += "<shape type=\"instance\"><ref id=\"group\"/><transform name=\"to_world\"><translate y=\"3\"/></transform></shape>\n";
    scene(&body)
}

#[test]
fn a_scene_of_many_meshes_loads_the_same_in_parallel() {
    let dir = temp_dir("parallel-load");
    let xml = big_scene(&dir);
    let text = same_in_parallel(&dir, &xml);
    // What the comparison covered: every mesh, its warnings and details.
    assert!(
        !text.starts_with("error"),
        "{}",
        &text[..text.len().min(600)]
    );
    let d = scene::load_str(&xml, &dir.join("scene.xml"), &LoadOptions::default()).unwrap();
    assert_eq!(
        d.shapes.len(),
        60 + 1 + 1 + 1 + 2 + 1,
        "meshes, reuse, light, ply, serialized, instance"
    );
    let warned = |what: &str| {
        d.warnings
            .iter()
            .chain(&d.details)
            .any(|w| w.contains(what))
    };
    for what in [
        "fewer than 3 corners",
        "have no normal",
        "triangles have zero area",
        "has no faces",
        "zero area in world space",
    ] {
        assert!(warned(what), "no warning '{what}' in {:#?}", d.warnings);
    }
}

/// Bad meshes at several places: whichever thread reads them, the error is the first one in
/// document order, exactly as located as a sequential load gives it.
#[test]
fn the_first_error_in_document_order_is_reported() {
    let dir = temp_dir("parallel-load-errors");
    let xml = big_scene(&dir);
    write(
        &dir,
        "bad-number.obj",
        "v 0 0 0\nv 1 0 0\nv 0 one 0\nf 1 2 3\n",
    );
    write(
        &dir,
        "bad-index.obj",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n",
    );
    write(
        &dir,
        "bad.ply",
        "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n",
    );
    let bad_obj = |file: &str| {
        format!("<shape type=\"obj\"><string name=\"filename\" value=\"{file}\"/></shape>")
    };
    let cases = [
        // (insert after mesh k, element, what the error says)
        (45, bad_obj("bad-number.obj"), "could not parse number 'one'"),
        (5, bad_obj("bad-index.obj"), "vertex index 9"),
        (25, bad_obj("missing.obj"), "cannot read mesh file"),
        (50, "<shape type=\"ply\"><string name=\"filename\" value=\"bad.ply\"/></shape>".to_string(), "bad.ply"),
        (
            15,
            "<shape type=\"obj\"><string name=\"filename\" value=\"m1.obj\"/><integer name=\"flip_tex_coords\" value=\"1\"/></shape>".to_string(),
            "flip_tex_coords",
        ),
        (
            35,
            "<shape type=\"obj\"><string name=\"filename\" value=\"m1.obj\"/><transform name=\"to_world\"><scale value=\"1e39\"/></transform></shape>".to_string(),
            "non-finite",
        ),
    ];
    // Insert them all, then remove the earliest one at a time: each time the error is the
    // earliest bad element's left.
    let mut present: Vec<usize> = (0..cases.len()).collect();
    present.sort_by_key(|&c| cases[c].0);
    while let Some(&first) = present.first() {
        let mut text = xml.clone();
        let mut by_pos: Vec<usize> = present.clone();
        by_pos.sort_by_key(|&c| std::cmp::Reverse(cases[c].0));
        for c in by_pos {
            let (k, element, _) = &cases[c];
            let anchor = format!("<string name=\"filename\" value=\"m{k}.obj\"/>");
            let at = text.find(&anchor).expect("anchor");
            let at = at + text[at..].find("</shape>").unwrap() + "</shape>".len();
            text.insert_str(at, &format!("\n{element}"));
        }
        let result = same_in_parallel(&dir, &text);
        assert!(
            result.starts_with("error") && result.contains(cases[first].2),
            "expected the error of case {first} ({}), got {}",
            cases[first].2,
            &result[..result.len().min(400)]
        );
        present.remove(0);
    }
}
