//! End-to-end tests of `manylight report`: the page is written for small images with times, bad
//! arguments are one-line errors, and — where Debian's `chromium` is installed — a real headless
//! browser loads the page without script errors (the page's script sets `#status` to `report-ok`
//! once everything is drawn) and a screenshot shows the images. Without Chromium the browser test
//! prints that it skipped.

use render::film::Image;
use render::math::Rgb;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_manylight"))
}

fn tmp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("manylight-report-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A small scene-like image: sky gradient, a coloured disc, a bright light; `noise` adds
/// deterministic per-pixel noise, `gain` scales everything (a biased method).
fn scene(w: u32, h: u32, noise: f32, gain: f32) -> Image {
    let mut img = Image::new(w, h);
    for y in 0..h {
        for x in 0..w {
            let (u, v) = (x as f32 / w as f32, y as f32 / h as f32);
            let mut c = Rgb::new(0.2 + 0.5 * v, 0.3 + 0.3 * v, 0.8 - 0.4 * v);
            if (u - 0.3).powi(2) + (v - 0.6).powi(2) < 0.04 {
                c = Rgb::new(0.9, 0.3, 0.1);
            }
            if u > 0.55 && u < 0.9 && v > 0.5 && v < 0.85 {
                c = Rgb::new(0.1, 0.6, 0.2);
            }
            c += Rgb::splat(8.0 * (-((u - 0.75).powi(2) + (v - 0.2).powi(2)) / 0.003).exp());
            let k = (x.wrapping_mul(7919) ^ y.wrapping_mul(104729)).wrapping_mul(2654435761) >> 8;
            let n = (k % 1000) as f32 / 1000.0 - 0.5;
            img.pixels[(y * w + x) as usize] = (c * gain * (1.0 + noise * n)).max(Rgb::ZERO);
        }
    }
    img
}

/// Writes a reference and two test images and the report; returns (report path, dir).
fn write_report(tag: &str, w: u32, h: u32) -> (PathBuf, PathBuf) {
    let dir = tmp_dir(tag);
    let files = [
        ("reference.exr", scene(w, h, 0.0, 1.0)),
        ("noisy.exr", scene(w, h, 0.8, 1.0)),
        ("dark.exr", scene(w, h, 0.1, 0.85)),
    ];
    for (name, img) in &files {
        render::image_io::write_image(&dir.join(name), img).unwrap();
    }
    let out = dir.join("report.html");
    let o = bin()
        .args(["report", "--reference", s(&dir.join("reference.exr"))])
        .arg(format!("{}:path tracer", dir.join("noisy.exr").display()))
        .arg(format!("{}:biased", dir.join("dark.exr").display()))
        .args([
            "-o",
            s(&out),
            "--times",
            "path tracer=2.5,biased=1.25",
            "--title",
            "browser test",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    (out, dir)
}

#[test]
fn report_is_written_with_metrics_and_times() {
    let (out, _) = write_report("cli", 40, 30);
    let html = std::fs::read_to_string(&out).unwrap();
    assert!(
        html.contains("path tracer") && html.contains("biased") && html.contains("<td>2.5000</td>")
    );
    assert!(html.contains("HDR-FLIP") && html.contains("relMSE"));
    assert!(!html.contains("src=\"http") && !html.contains("<link"));
}

#[test]
fn report_argument_errors_are_one_line() {
    let (_, dir) = write_report("args", 24, 16);
    let r = dir.join("reference.exr");
    let check = |o: Output, want: &str| {
        let e = String::from_utf8_lossy(&o.stderr).into_owned();
        assert_eq!(o.status.code(), Some(1));
        assert_eq!(e.trim_end().lines().count(), 1, "{e}");
        assert!(e.contains(want), "{e}");
    };
    let out = dir.join("r.html");
    check(
        bin()
            .args([
                "report",
                "--reference",
                s(&r),
                s(&r),
                "-o",
                s(&out),
                "--times",
                "nobody=1",
            ])
            .output()
            .unwrap(),
        "no image is labelled 'nobody'",
    );
    check(
        bin()
            .args([
                "report",
                "--reference",
                s(&r),
                s(&r),
                "-o",
                s(&out),
                "--times",
                "reference=x",
            ])
            .output()
            .unwrap(),
        "not a non-negative number",
    );
    check(
        bin()
            .args([
                "report",
                "--reference",
                s(&r),
                "/nonexistent.exr:x",
                "-o",
                s(&out),
            ])
            .output()
            .unwrap(),
        "cannot read test ('x') image",
    );
    check(
        bin()
            .args([
                "report",
                "--reference",
                s(&r),
                s(&r),
                "-o",
                s(&dir.join("r.txt")),
            ])
            .output()
            .unwrap(),
        "use a .html name",
    );
}

/// Runs a command with a time limit, killing it when exceeded. Output goes through files, not
/// pipes: the dumped DOM (with the embedded images) is larger than a pipe buffer.
fn run_with_timeout(mut cmd: Command, limit: Duration, dir: &Path) -> Output {
    let (out_path, err_path) = (dir.join("chromium.out"), dir.join("chromium.err"));
    let mut child = cmd
        .stdout(std::fs::File::create(&out_path).unwrap())
        .stderr(std::fs::File::create(&err_path).unwrap())
        .spawn()
        .unwrap();
    let start = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            panic!(
                "chromium did not finish in {limit:?}; stderr: {}",
                std::fs::read_to_string(&err_path).unwrap_or_default()
            );
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    Output {
        status,
        stdout: std::fs::read(&out_path).unwrap(),
        stderr: std::fs::read(&err_path).unwrap(),
    }
}

fn chromium_available() -> bool {
    Command::new("chromium")
        .arg("--version")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

fn chromium(extra: &[&str], page: &Path, profile: &Path) -> Output {
    let mut cmd = Command::new("chromium");
    cmd.args([
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--enable-logging=stderr",
        "--v=0",
        "--virtual-time-budget=5000",
    ])
    .arg(format!("--user-data-dir={}", profile.display()))
    .args(extra)
    .arg(format!("file://{}", page.display()));
    run_with_timeout(cmd, Duration::from_secs(120), profile.parent().unwrap())
}

#[test]
fn report_opens_in_headless_chromium() {
    if !chromium_available() {
        println!(
            "SKIPPED: `chromium` not found (Debian: apt-get install -y chromium); the report was not opened in a browser"
        );
        return;
    }
    let (page, dir) = write_report("browser", 160, 100);
    let profile = dir.join("profile");
    // 1. The DOM after the page script ran: the success marker, no error marker, no console errors.
    // `#selftest` makes the page also drive its controls once (flip, exposure, wheel zoom, crop zoom).
    let o = chromium(
        &["--dump-dom"],
        &page.with_file_name("report.html#selftest"),
        &profile,
    );
    let dom = String::from_utf8_lossy(&o.stdout);
    let log = String::from_utf8_lossy(&o.stderr);
    let status = dom
        .find("id=\"status\"")
        .map(|i| &dom[i..(i + 200).min(dom.len())])
        .and_then(|t| t.split("</span>").next())
        .unwrap_or("<no #status element>");
    println!("#status after load: {status}");
    assert!(
        !status.contains("report-error"),
        "script error in the page: {status}"
    );
    assert!(
        status.ends_with("class=\"ok\">report-ok selftest"),
        "success marker missing: {status}"
    );
    let console: Vec<&str> = log.lines().filter(|l| l.contains("CONSOLE")).collect();
    assert!(
        console
            .iter()
            .all(|l| !l.contains("Uncaught") && !l.contains("Error")),
        "console: {console:?}"
    );
    // 2. A screenshot shows the images: many distinct colours, much of it not page background.
    let shot = dir.join("screenshot.png");
    let profile2 = dir.join("profile2");
    let o = chromium(
        &[
            &format!("--screenshot={}", shot.display()),
            "--window-size=1300,1500",
            "--hide-scrollbars",
        ],
        &page,
        &profile2,
    );
    assert!(
        shot.exists(),
        "no screenshot; stderr: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let img = render::image_io::read_image(&shot).unwrap();
    let bg = render::image_io::srgb_to_linear(0xf4 as f32 / 255.0);
    let quant = |v: f32| (render::image_io::linear_to_srgb(v) * 31.0).round() as u32;
    let mut colours = std::collections::HashSet::new();
    let mut non_bg = 0usize;
    for p in &img.pixels {
        colours.insert((quant(p.x), quant(p.y), quant(p.z)));
        if (p.x - bg).abs() + (p.y - bg).abs() + (p.z - bg).abs() > 0.05 {
            non_bg += 1;
        }
    }
    let frac = non_bg as f64 / img.pixels.len() as f64;
    println!(
        "screenshot {} ({}×{}): {} distinct colours (5 bits), {:.0}% not background",
        shot.display(),
        img.width,
        img.height,
        colours.len(),
        100.0 * frac
    );
    assert!(
        colours.len() > 300,
        "screenshot looks blank: {} colours",
        colours.len()
    );
    assert!(frac > 0.15, "screenshot mostly background: {frac}");
    // The images' top rows (sky colour of the reference, sRGB ≈ (124, 149, 231) at v = 0) appear.
    let target = [0.2f32, 0.3, 0.8].map(render::image_io::linear_to_srgb);
    let sky_pixels = img
        .pixels
        .iter()
        .filter(|p| {
            let c = [p.x, p.y, p.z].map(render::image_io::linear_to_srgb);
            (0..3).all(|k| (c[k] - target[k]).abs() < 0.04)
        })
        .count();
    assert!(
        sky_pixels > 500,
        "reference sky colour not on screen ({sky_pixels} pixels)"
    );
}

/// `manylight experiment`: each method renders for the same budget, the report carries every
/// method's image, its time and the error-against-time plot (one line per method); with
/// Chromium, the page loads without script errors. Bad method lists are one-line errors.
#[test]
fn experiment_renders_each_method_for_equal_time_and_plots_the_error() {
    let dir = tmp_dir("experiment");
    let cornell = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/cornell-box/scene.xml");
    let reference = dir.join("ref.exr");
    let o = bin()
        .args([
            "render",
            s(&cornell),
            "-o",
            s(&reference),
            "-D",
            "integrator=path",
        ])
        .args(["--width", "32", "--height", "24", "--spp", "128", "--quiet"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let page = dir.join("experiment.html");
    let images = dir.join("images");
    let methods = "path,vpl:vpls=64,emission=diffuse,clamp=geometry";
    let o = bin()
        .args(["experiment", s(&cornell), "--reference", s(&reference)])
        .args(["--methods", methods, "--time", "1", "-o", s(&page)])
        .args(["-D", "integrator=path", "--images", s(&images)])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(stdout.lines().any(|l| l.starts_with("path ")), "{stdout}");
    assert!(
        stdout
            .lines()
            .any(|l| l.starts_with("vpl:vpls=64,emission=diffuse,clamp=geometry")),
        "{stdout}"
    );
    let html = std::fs::read_to_string(&page).unwrap();
    assert!(html.contains("<svg") && html.matches("<polyline").count() >= 2);
    assert!(html.contains("vpl:vpls=64,emission=diffuse,clamp=geometry"));
    assert_eq!(std::fs::read_dir(&images).unwrap().count(), 2);
    for (bad, needle) in [
        ("pt", "unknown method"),
        (
            "vpl:colour=red",
            "property 'colour': not a parameter of this integrator",
        ),
    ] {
        let o = bin()
            .args(["experiment", s(&cornell), "--reference", s(&reference)])
            .args([
                "--methods",
                bad,
                "--time",
                "1",
                "-o",
                s(&dir.join("bad.html")),
            ])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{bad}: {err}");
        assert!(
            err.contains(needle) && err.trim().lines().count() == 1,
            "{bad}: {err}"
        );
    }
    if !chromium_available() {
        println!("SKIPPED (browser part): `chromium` not found");
        return;
    }
    // A page that has not finished drawing when the DOM is dumped (a starved machine) gets one
    // more try; a script error fails at once.
    for attempt in 1..=2 {
        let o = chromium(
            &["--dump-dom"],
            &page,
            &dir.join(format!("profile{attempt}")),
        );
        let dom = String::from_utf8_lossy(&o.stdout);
        let status = dom
            .find("id=\"status\"")
            .map(|i| &dom[i..(i + 120).min(dom.len())])
            .unwrap_or("<no #status element>")
            .to_string();
        assert!(!status.contains("report-error"), "script error: {status}");
        if status.contains("report-ok") {
            return;
        }
        assert!(
            attempt < 2,
            "page not drawn: {status}; stderr: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
}
