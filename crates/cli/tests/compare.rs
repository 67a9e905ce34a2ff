//! End-to-end tests of `manylight compare`: output forms, the error map, clear one-line errors,
//! FLIP against flip-evaluator's values (committed in crates/metrics/tests/data), and MSE/relMSE
//! against an independent numpy computation (scripts/check_metrics.py; skipped with a message
//! where python3 with numpy and flip-evaluator is absent).

use render::film::Image;
use render::math::Rgb;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_manylight"))
}

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .unwrap()
}

fn data(name: &str) -> PathBuf {
    repo().join("crates/metrics/tests/data").join(name)
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("manylight-compare-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

fn run(args: &[&str]) -> Output {
    bin().arg("compare").args(args).output().unwrap()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn table_json_and_single_metric() {
    let (t, r) = (data("hdr_test.exr"), data("hdr_reference.exr"));
    let o = run(&[s(&t), s(&r)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let table = stdout(&o);
    for row in [
        "MSE",
        "RMSE",
        "relMSE",
        "SMAPE",
        "PSNR (dB)",
        "FLIP",
        "HDR-FLIP",
        "bias, 8×8 block",
        "bias, mean",
    ] {
        assert!(table.contains(row), "table lacks {row}:\n{table}");
    }
    let o = run(&[s(&t), s(&r), "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let j: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(j["flip_mode"], "hdr");
    assert_eq!(j["width"], 37);
    let o = run(&[s(&t), s(&r), "--metric", "relmse"]);
    let alone: f64 = stdout(&o).trim().parse().unwrap();
    assert_eq!(alone, j["relmse"].as_f64().unwrap());
    // The 99.9th percentile of relative error, which `--metric` advertises, prints alone too.
    let o = run(&[s(&t), s(&r), "--metric", "relerr-p999"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let p999: f64 = stdout(&o).trim().parse().unwrap();
    assert_eq!(p999, j["rel_error_p999"].as_f64().unwrap());
    let o = run(&[s(&t), s(&r), "--metric", "psnr"]);
    assert!(
        (stdout(&o).trim().parse::<f64>().unwrap() - j["psnr"].as_f64().unwrap()).abs() < 1e-12
    );
}

#[test]
fn flip_agrees_with_flip_evaluator_values() {
    let refs: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(data("flip_reference.json")).unwrap())
            .unwrap();
    for (case, t, r) in [
        ("hdr_aces", "hdr_test.exr", "hdr_reference.exr"),
        ("ldr", "ldr_test.png", "ldr_reference.png"),
    ] {
        let o = run(&[s(&data(t)), s(&data(r)), "--metric", "flip"]);
        assert!(o.status.success(), "{}", stderr(&o));
        let ours: f64 = stdout(&o).trim().parse().unwrap();
        let want = refs["cases"][case]["mean"].as_f64().unwrap();
        assert!(
            (ours - want).abs() < 1e-3,
            "{case}: {ours} vs flip-evaluator {want}"
        );
    }
    // Hable through the flag.
    let o = run(&[
        s(&data("hdr_test.exr")),
        s(&data("hdr_reference.exr")),
        "--metric",
        "flip",
        "--tone-mapper",
        "hable",
    ]);
    let ours: f64 = stdout(&o).trim().parse().unwrap();
    assert!((ours - refs["cases"]["hdr_hable"]["mean"].as_f64().unwrap()).abs() < 1e-3);
}

/// `manylight compare a.exr b.exr --json` against numpy (scripts/check_metrics.py), 1e-6 relative.
#[test]
fn mse_and_relmse_agree_with_numpy() {
    let probe = Command::new("python3")
        .args(["-c", "import numpy, flip_evaluator"])
        .output();
    if !probe.map(|o| o.status.success()).unwrap_or(false) {
        println!(
            "SKIPPED: python3 with numpy and flip-evaluator not found (pip install numpy flip-evaluator)"
        );
        return;
    }
    // A fresh pair with a wide dynamic range, besides the committed one.
    let (w, h) = (31u32, 17u32);
    let mut a = Image::new(w, h);
    let mut b = Image::new(w, h);
    for i in 0..(w * h) as usize {
        let f = i as f32;
        a.pixels[i] = Rgb::new(
            (f * 0.37).sin().abs() * 5.0,
            (f * 0.011).exp() * 0.01,
            0.001 * (i % 7) as f32,
        );
        b.pixels[i] = Rgb::new(
            (f * 0.37 + 0.1).sin().abs() * 5.0,
            (f * 0.0105).exp() * 0.01,
            0.0,
        );
    }
    let (pa, pb) = (tmp("np_a.exr"), tmp("np_b.exr"));
    render::image_io::write_image(&pa, &a).unwrap();
    render::image_io::write_image(&pb, &b).unwrap();
    let pairs = [(pa, pb), (data("hdr_test.exr"), data("hdr_reference.exr"))];
    for (t, r) in &pairs {
        let o = run(&[s(t), s(r), "--json"]);
        assert!(o.status.success(), "{}", stderr(&o));
        let ours: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
        let np = Command::new("python3")
            .arg(repo().join("scripts/check_metrics.py"))
            .args([t, r])
            .output()
            .unwrap();
        assert!(np.status.success(), "{}", stderr(&np));
        let theirs: serde_json::Value = serde_json::from_str(&stdout(&np)).unwrap();
        for key in ["mse", "relmse"] {
            let (x, y) = (ours[key].as_f64().unwrap(), theirs[key].as_f64().unwrap());
            assert!(
                (x - y).abs() <= 1e-6 * y.abs(),
                "{key}: manylight {x}, numpy {y}"
            );
            println!("{}: {key} manylight {x:.10e}, numpy {y:.10e}", t.display());
        }
    }
}

#[test]
fn error_map_is_written() {
    let out = tmp("map.png");
    let o = run(&[
        s(&data("ldr_test.png")),
        s(&data("ldr_reference.png")),
        "--error-map",
        s(&out),
        "--error-metric",
        "relmse",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let img = render::image_io::read_image(&out).unwrap();
    assert!(
        img.height >= 160 && img.width > 37 * 6,
        "{}×{}",
        img.width,
        img.height
    );
    let o = run(&[
        s(&data("ldr_test.png")),
        s(&data("ldr_reference.png")),
        "--error-map",
        s(&tmp("map.jpg")),
    ]);
    assert!(!o.status.success());
}

fn assert_one_line_error(o: &Output, contains: &str) {
    assert_eq!(o.status.code(), Some(1), "stdout: {}", stdout(o));
    let e = stderr(o);
    assert_eq!(e.trim_end().lines().count(), 1, "not one line: {e}");
    assert!(e.starts_with("error: ") && e.contains(contains), "{e}");
}

#[test]
fn bad_inputs_give_one_line_errors() {
    let r = data("hdr_reference.exr");
    // Different sizes.
    assert_one_line_error(
        &run(&[s(&data("hdr_even_test.exr")), s(&r)]),
        "image sizes differ: test is 36×28, reference is 37×29",
    );
    // NaN and Inf (written with the raw EXR writer, which does not refuse them).
    let mut px = vec![Rgb::splat(0.5); 37 * 29];
    px[40] = Rgb::new(f32::NAN, 0.0, 0.0);
    px[41] = Rgb::new(f32::INFINITY, 0.0, 0.0);
    let bad = tmp("nan.exr");
    render::image_io::write_exr_rgb(&bad, 37, 29, &px).unwrap();
    assert_one_line_error(
        &run(&[s(&bad), s(&r)]),
        "test image has 2 non-finite (NaN or Inf) pixel values, the first at pixel (3, 1)",
    );
    assert_one_line_error(&run(&[s(&r), s(&bad)]), "reference image has 2 non-finite");
    // Unreadable files.
    assert_one_line_error(
        &run(&["/nonexistent/x.exr", s(&r)]),
        "cannot read test image",
    );
    let junk = tmp("junk.exr");
    std::fs::write(&junk, b"not an exr").unwrap();
    assert_one_line_error(&run(&[s(&r), s(&junk)]), "cannot read reference image");
    // Unknown names.
    assert_one_line_error(
        &run(&[s(&r), s(&r), "--metric", "nope"]),
        "unknown metric 'nope'",
    );
    assert_one_line_error(
        &run(&[
            s(&r),
            s(&r),
            "--error-map",
            s(&tmp("m.png")),
            "--error-metric",
            "nope",
        ]),
        "unknown --error-metric",
    );
}
