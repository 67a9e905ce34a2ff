//! The `manylight` binary as a user runs it: bad scenes give one clear line naming file and line,
//! exit status 1 and no output file; `--width/--height` agree with `-D resx/resy`; `--stats`
//! writes the documented fields; `info` summarises a scene.

use std::path::{Path, PathBuf};
use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_manylight"))
}

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("manylight-cli-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn cornell() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/cornell-box/scene.xml")
}

/// Runs `render` on `xml` written to a file and checks the failure contract.
fn expect_scene_error(name: &str, xml: &str, expected: &[&str]) {
    let dir = temp_dir(name);
    let scene = dir.join("scene.xml");
    std::fs::write(&scene, xml).unwrap();
    let out = dir.join("out.exr");
    let o = bin()
        .args([
            "render",
            scene.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--quiet",
        ])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(
        o.status.code(),
        Some(1),
        "{name}: status {:?}, stderr: {stderr}",
        o.status
    );
    let lines: Vec<&str> = stderr.lines().filter(|l| !l.trim().is_empty()).collect();
    assert_eq!(lines.len(), 1, "{name}: expected one line, got: {stderr}");
    for e in expected {
        assert!(lines[0].contains(e), "{name}: '{}' lacks '{e}'", lines[0]);
    }
    assert!(!out.exists(), "{name}: an output file was written");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn malformed_xml_is_one_line_with_file_and_line() {
    expect_scene_error(
        "malformed",
        "<scene version=\"3.0.0\">\n  <shape type=\"sphere\">\n    <float name=\"radius\" value=\"1\">\n  </shape>\n</scene>\n",
        &["scene.xml:", ":4:"],
    );
}

#[test]
fn missing_mesh_file_names_the_file_and_line() {
    expect_scene_error(
        "missing",
        "<scene version=\"3.0.0\">\n  <shape type=\"obj\">\n    <string name=\"filename\" value=\"nowhere.obj\"/>\n  </shape>\n</scene>\n",
        &["scene.xml:3:", "nowhere.obj"],
    );
}

#[test]
fn unsupported_plugin_is_named_with_its_line() {
    expect_scene_error(
        "plugin",
        "<scene version=\"3.0.0\">\n\n  <emitter type=\"projector\"/>\n</scene>\n",
        &["scene.xml:3:", "projector"],
    );
}

#[test]
fn bad_number_is_reported_with_its_line() {
    expect_scene_error(
        "number",
        "<scene version=\"3.0.0\">\n  <shape type=\"sphere\">\n    <float name=\"radius\" value=\"1.5x\"/>\n  </shape>\n</scene>\n",
        &["scene.xml:3:", "1.5x"],
    );
}

#[test]
fn width_and_height_agree_with_resx_resy_defines() {
    let dir = temp_dir("size");
    let a = dir.join("a.exr");
    let b = dir.join("b.exr");
    let stats = dir.join("stats.json");
    let run = |args: &[&str]| {
        let o = bin().args(args).output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    };
    let scene = cornell();
    let s = scene.to_str().unwrap();
    run(&[
        "render",
        s,
        "-o",
        a.to_str().unwrap(),
        "--width",
        "24",
        "--height",
        "16",
        "--spp",
        "2",
        "--quiet",
        "--stats",
        stats.to_str().unwrap(),
    ]);
    run(&[
        "render",
        s,
        "-o",
        b.to_str().unwrap(),
        "-D",
        "resx=24",
        "-D",
        "resy=16",
        "--spp",
        "2",
        "--quiet",
        "--threads",
        "1",
    ]);
    let ia = render::image_io::read_exr(&a).unwrap();
    let ib = render::image_io::read_exr(&b).unwrap();
    assert_eq!((ia.width, ia.height), (24, 16));
    assert_eq!(
        ia.pixels, ib.pixels,
        "same image for --width/--height and -D resx/resy, any thread count"
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&stats).unwrap()).unwrap();
    for key in [
        "load_s", "build_s", "render_s", "width", "height", "spp", "rays",
    ] {
        assert!(json.get(key).is_some(), "stats lack {key}: {json}");
    }
    assert_eq!(json["spp"], 2);
    assert!(json["rays"].as_u64().unwrap() >= 24 * 16 * 2);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn info_lists_what_was_loaded() {
    let o = bin()
        .args(["info", cornell().to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success());
    let text = String::from_utf8_lossy(&o.stdout);
    for needle in [
        "shapes     8",
        "triangles",
        "twosided diffuse",
        "emitters   1",
        "camera     perspective fov 19.5",
        "warnings",
    ] {
        assert!(
            text.contains(needle),
            "info output lacks '{needle}':\n{text}"
        );
    }
}

/// The many-light integrators from the command line and from `<integrator>` properties: they
/// render finite images, the same for 1 and 2 threads, and contradictory options are one-line
/// errors with no output.
#[test]
fn vpl_and_vsl_integrators_run_and_reject_bad_options() {
    let dir = temp_dir("manylights");
    let scene = cornell();
    let s = scene.to_str().unwrap();
    let render = |out: &Path, extra: &[&str]| {
        let mut args = vec![
            "render",
            s,
            "-o",
            out.to_str().unwrap(),
            "--width",
            "16",
            "--height",
            "16",
            "--quiet",
            "-D",
            "integrator=path",
        ];
        args.extend_from_slice(extra);
        bin().args(&args).output().unwrap()
    };
    let mut images = Vec::new();
    for (name, extra) in [
        (
            "vpl",
            &["--integrator", "vpl", "--vpls", "40", "--passes", "2"][..],
        ),
        (
            "vsl",
            &["--integrator", "vsl", "--vpls", "40", "--radius", "global"][..],
        ),
        (
            "vsl-1",
            &[
                "--integrator",
                "vsl",
                "--vpls",
                "40",
                "--radius",
                "global",
                "--threads",
                "1",
            ][..],
        ),
    ] {
        let out = dir.join(format!("{name}.exr"));
        let o = render(&out, extra);
        assert!(
            o.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let img = render::image_io::read_exr(&out).unwrap();
        assert!(img.pixels.iter().all(|p| p.is_finite()) && img.mean() > 0.0);
        images.push(img);
    }
    assert_eq!(images[1].pixels, images[2].pixels, "vsl: 1 vs 2 threads");
    for (extra, needle) in [
        (
            &["--integrator", "vsl", "--clamp", "geometry"][..],
            "never clamped",
        ),
        (&["--integrator", "vsl", "--radius", "wide"][..], "--radius"),
        (
            &["--integrator", "vsl", "--radius-scale", "0"][..],
            "radius-scale",
        ),
        (
            &["--integrator", "vpl", "--emission", "half"][..],
            "--emission",
        ),
    ] {
        let out = dir.join("bad.exr");
        let o = render(&out, extra);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{extra:?}: {err}");
        assert!(err.contains(needle), "{extra:?}: {err}");
        assert!(!out.exists(), "{extra:?} wrote an image");
    }
    // The same options as scene-file properties.
    let xml = std::fs::read_to_string(&scene).unwrap().replace(
        "<integrator type=\"$integrator\">",
        "<integrator type=\"vsl\"><integer name=\"vpls\" value=\"30\"/><string name=\"radius\" value=\"global\"/><float name=\"radius_fraction\" value=\"0.02\"/>",
    );
    let file = dir.join("vsl-props.xml"); // the Cornell box has no external files
    std::fs::write(&file, xml).unwrap();
    let out = dir.join("props.exr");
    let o = bin()
        .args([
            "render",
            file.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
        ])
        .args(["--width", "16", "--height", "16", "--quiet"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    std::fs::remove_dir_all(&dir).ok();
}

/// `--gather mrcs`: runs for vpl and vsl, gives the same image for 1 and 2 threads, reports its
/// rows, columns, unseen lights and phase times in `--stats`, and refuses bad options.
#[test]
fn mrcs_gather_runs_reports_and_rejects_bad_options() {
    let dir = temp_dir("mrcs");
    let scene = cornell();
    let render = |out: &Path, extra: &[&str]| {
        let mut args = vec![
            "render",
            scene.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--width",
            "16",
            "--height",
            "16",
            "--quiet",
            "-D",
            "integrator=path",
            "--vpls",
            "60",
        ];
        args.extend_from_slice(extra);
        bin().args(&args).output().unwrap()
    };
    let mrcs = [
        "--gather",
        "mrcs",
        "--rows",
        "16",
        "--columns",
        "8",
        "--slice-columns",
        "12",
    ];
    let mut images = Vec::new();
    for (name, integrator, threads) in [
        ("vpl", "vpl", "2"),
        ("vsl-2", "vsl", "2"),
        ("vsl-1", "vsl", "1"),
    ] {
        let out = dir.join(format!("{name}.exr"));
        let stats = dir.join(format!("{name}.json"));
        let mut extra = vec!["--integrator", integrator, "--threads", threads];
        extra.extend_from_slice(&mrcs);
        extra.extend_from_slice(&["--stats", stats.to_str().unwrap()]);
        let o = render(&out, &extra);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.success(), "{name}: {err}");
        assert!(
            err.contains("mrcs: 16 rows and 8 columns per pass, ")
                && err.contains(" per slice, 1 pass(es)"),
            "{name}: {err}"
        );
        let json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&stats).unwrap()).unwrap();
        let m = &json["mrcs"];
        assert_eq!(m["rows"], 16, "{name}: {json}");
        assert_eq!(m["columns"], 8, "{name}: {json}");
        // Slices refine the 8 global clusters, to at most 12.
        let per_slice = m["slice_columns"].as_u64().unwrap();
        assert!((8..=12).contains(&per_slice), "{name}: {json}");
        assert!(m["lights"].as_u64().unwrap() > 8, "{name}: {json}");
        assert!(m["unseen_lights"].as_u64().unwrap() < m["lights"].as_u64().unwrap());
        for key in ["rows_s", "cluster_s", "columns_s"] {
            assert!(m[key].as_f64().unwrap() >= 0.0, "{name}: {key} in {json}");
        }
        let img = render::image_io::read_exr(&out).unwrap();
        assert!(img.pixels.iter().all(|p| p.is_finite()) && img.mean() > 0.0);
        images.push(img);
    }
    assert_eq!(
        images[1].pixels, images[2].pixels,
        "vsl mrcs: 1 vs 2 threads"
    );
    for (extra, needle) in [
        (&["--integrator", "vsl", "--gather", "fast"][..], "--gather"),
        (
            &["--integrator", "vsl", "--gather", "mrcs", "--rows", "0"][..],
            "--rows",
        ),
        (
            &["--integrator", "vpl", "--columns", "8"][..],
            "--columns: integrator 'vpl': rows, columns, unseen_rows and slice_* are options of gather = mrcs",
        ),
        (
            &["--integrator", "vsl", "--gather-fraction", "0"][..],
            "--gather-fraction",
        ),
        (
            &["--integrator", "vpl", "--gather-fraction", "1.5"][..],
            "--gather-fraction",
        ),
        (
            &[
                "--integrator",
                "vpl",
                "--gather",
                "mrcs",
                "--clamp",
                "geometry",
                "--compensate",
            ][..],
            "--compensate",
        ),
    ] {
        let out = dir.join("bad.exr");
        let o = render(&out, extra);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{extra:?}: {err}");
        assert!(err.contains(needle), "{extra:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{extra:?}: {err}");
        assert!(!out.exists(), "{extra:?} wrote an image");
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// Starts a Cornell-box render of 32² pixels writing `out`, path-traced at 10⁷ spp (hours)
/// unless `extra` names another integrator and sample count.
#[cfg(unix)]
fn spawn_endless_render(out: &Path, stats: &Path, extra: &[&str]) -> std::process::Child {
    let spp: &[&str] = if extra.contains(&"--spp") {
        &[]
    } else {
        &["--spp", "10000000"]
    };
    bin()
        .args([
            "render",
            cornell().to_str().unwrap(),
            "-D",
            "integrator=path",
        ])
        .args(["--width", "32", "--height", "32", "--quiet"])
        .args(spp)
        .args([
            "-o",
            out.to_str().unwrap(),
            "--stats",
            stats.to_str().unwrap(),
        ])
        .args(extra)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap()
}

/// Waits for `child` to exit; a render that ignored its signal would run for hours, so after a
/// minute it is killed and the test fails.
#[cfg(unix)]
fn wait_exit(mut child: std::process::Child, what: &str) -> std::process::Output {
    let start = std::time::Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > std::time::Duration::from_secs(60) {
            let _ = child.kill();
            panic!("the render did not stop within 60 s of {what}");
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    child.wait_with_output().unwrap()
}

/// The `manylight.*` metadata of an EXR the renderer wrote, as a map.
fn exr_metadata(path: &Path) -> std::collections::HashMap<String, String> {
    render::image_io::read_exr_text_attributes(path)
        .unwrap()
        .into_iter()
        .collect()
}

/// Ctrl-C (SIGINT) or SIGTERM during a long render: the process finishes the samples under way,
/// writes a valid, finite image of what it had with the completed passes in its metadata, says
/// so, and exits successfully.
#[cfg(unix)]
#[test]
fn interrupted_render_writes_what_it_had() {
    let dir = temp_dir("sigint");
    for (signal, name) in [(libc::SIGINT, "SIGINT"), (libc::SIGTERM, "SIGTERM")] {
        let out = dir.join(format!("partial-{name}.exr"));
        let stats = dir.join(format!("stats-{name}.json"));
        let child = spawn_endless_render(&out, &stats, &[]);
        // Loading and building the Cornell box take milliseconds; 10⁷ spp take hours.
        std::thread::sleep(std::time::Duration::from_millis(1500));
        // SAFETY: sending a signal to our own child process, by its id.
        let sent = unsafe { libc::kill(child.id() as i32, signal) };
        assert_eq!(sent, 0, "could not signal the render");
        let o = wait_exit(child, name);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.success(), "{name}: {err}");
        assert!(err.contains("interrupted"), "{name}: {err}");
        let img = render::image_io::read_exr(&out).unwrap();
        assert_eq!((img.width, img.height), (32, 32));
        assert!(img.pixels.iter().all(|p| p.is_finite()) && img.mean() > 0.0);
        let json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&stats).unwrap()).unwrap();
        let spp = json["spp"].as_u64().unwrap();
        assert!((1..10_000_000).contains(&spp), "{name}: spp {spp}");
        // Passes of 16 samples per pixel; the metadata counts the ones the image holds.
        let meta = exr_metadata(&out);
        assert_eq!(meta["manylight.spp"], spp.to_string(), "{name}: {meta:?}");
        assert_eq!(meta["manylight.passes"], (spp / 16).to_string(), "{name}");
        assert_eq!(meta["manylight.passesRequested"], "625000", "{name}");
        assert_eq!(meta["manylight.interrupted"], "true", "{name}");
        assert_eq!(meta["manylight.integrator"], "path", "{name}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// `--checkpoint K` writes the image every K passes: a render killed outright (SIGKILL, no
/// chance to write anything more) still leaves a valid image of the passes checkpointed, for
/// `path` and for `vpl`.
#[cfg(unix)]
#[test]
fn checkpoints_survive_a_kill() {
    let dir = temp_dir("checkpoint");
    for (integrator, extra, spp_per_pass) in [
        ("path", &["--checkpoint", "2"][..], 16),
        (
            "vpl",
            &[
                "--integrator",
                "vpl",
                "--vpls",
                "64",
                "--spp",
                "200000000",
                "--passes",
                "100000000",
                "--checkpoint",
                "3",
            ][..],
            2,
        ),
    ] {
        let out = dir.join(format!("checkpoint-{integrator}.exr"));
        let stats = dir.join(format!("stats-{integrator}.json"));
        let mut child = spawn_endless_render(&out, &stats, extra);
        let start = std::time::Instant::now();
        while !out.exists() {
            if let Some(status) = child.try_wait().unwrap() {
                let o = child.wait_with_output().unwrap();
                panic!(
                    "{integrator}: exited ({status}) before a checkpoint: {}",
                    String::from_utf8_lossy(&o.stderr)
                );
            }
            if start.elapsed() > std::time::Duration::from_secs(60) {
                let _ = child.kill();
                panic!("{integrator}: no checkpoint within 60 s");
            }
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
        child.kill().unwrap();
        let o = child.wait_with_output().unwrap();
        assert!(
            !o.status.success(),
            "{integrator}: the render was not killed"
        );
        // Written atomically: the file under the target's name is always complete.
        let img = render::image_io::read_exr(&out).unwrap();
        assert_eq!((img.width, img.height), (32, 32));
        assert!(img.pixels.iter().all(|p| p.is_finite()) && img.mean() > 0.0);
        let meta = exr_metadata(&out);
        let passes: u32 = meta["manylight.passes"].parse().unwrap();
        let every: u32 = extra[extra.len() - 1].parse().unwrap();
        assert!(
            passes > 0 && passes.is_multiple_of(every),
            "{integrator}: {meta:?}"
        );
        assert_eq!(meta["manylight.spp"], (passes * spp_per_pass).to_string());
        assert_eq!(meta["manylight.interrupted"], "false", "{integrator}");
        assert!(
            !stats.exists(),
            "{integrator}: stats are written only at the end"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// A second signal exits at once, without writing: status 130 and no image, while the first
/// alone would have waited for a pass that takes minutes (300 000 light paths gathered at every
/// pixel).
#[cfg(unix)]
#[test]
fn second_signal_exits_at_once_without_writing() {
    let dir = temp_dir("second-signal");
    let out = dir.join("never.exr");
    let stats = dir.join("stats.json");
    let child = spawn_endless_render(
        &out,
        &stats,
        &["--integrator", "vpl", "--vpls", "300000", "--spp", "1"],
    );
    std::thread::sleep(std::time::Duration::from_millis(1500));
    for _ in 0..2 {
        // SAFETY: sending a signal to our own child process, by its id.
        assert_eq!(unsafe { libc::kill(child.id() as i32, libc::SIGINT) }, 0);
        std::thread::sleep(std::time::Duration::from_millis(300));
    }
    let start = std::time::Instant::now();
    let o = wait_exit(child, "two SIGINTs");
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(130), "{err}");
    assert!(err.contains("second interrupt"), "{err}");
    assert!(start.elapsed() < std::time::Duration::from_secs(10));
    assert!(!out.exists() && !stats.exists());
    std::fs::remove_dir_all(&dir).ok();
}
