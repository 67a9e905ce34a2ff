//! Bad input through the binary, as a user meets it (issue "Robust under bad input"): each case
//! must end with exit status 1 (never a panic's 101 or an abort), one line on stderr naming the
//! file and line (or byte offset) and the problem, and no output file — under a 2 GB address-space
//! limit, so that a reader that believed a header's absurd count would fail the test. Malformed
//! XML, unsupported plugins, bad numbers and missing files are in `cli.rs`.

#![cfg(unix)]

use std::path::{Path, PathBuf};
use std::process::Command;

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("manylight-bad-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

const SENSOR: &str = r#"<sensor type="perspective"><transform name="to_world"><lookat origin="0 0 5" target="0 0 0" up="0 1 0"/></transform><film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film></sensor>"#;

fn scene_with(body: &str) -> String {
    format!("<scene version=\"3.0.0\">\n{SENSOR}\n{body}\n</scene>\n")
}

/// Renders `dir/scene.xml` with `extra` flags under `ulimit -v 2000000` (KiB); returns
/// (status, stderr).
fn render(dir: &Path, extra: &[&str]) -> (Option<i32>, String) {
    let bin = env!("CARGO_BIN_EXE_manylight");
    let mut cmd = format!("ulimit -v 2000000; exec '{bin}' render scene.xml -o out.exr --quiet");
    for e in extra {
        cmd.push_str(&format!(" '{e}'"));
    }
    let o = Command::new("sh")
        .arg("-c")
        .arg(&cmd)
        .current_dir(dir)
        .output()
        .unwrap();
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

struct Case {
    name: &'static str,
    xml: String,
    /// Extra files: (name, bytes).
    files: Vec<(&'static str, Vec<u8>)>,
    flags: Vec<&'static str>,
    /// Every needle must be in the error line.
    needles: Vec<&'static str>,
}

fn cases() -> Vec<Case> {
    let cube = std::fs::read(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../scene/tests/data/mitsuba_cube.ply"),
    )
    .unwrap();
    let serialized = std::fs::read(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../scene/tests/data/two_meshes_v4.serialized"),
    )
    .unwrap();
    let mesh = |plugin: &str, file: &str| {
        scene_with(&format!(
            r#"<shape type="{plugin}"><string name="filename" value="{file}"/></shape>"#
        ))
    };
    vec![
        Case {
            name: "wrong type",
            xml: scene_with(r#"<shape type="sphere"><string name="radius" value="big"/></shape>"#),
            files: vec![],
            flags: vec![],
            needles: vec!["scene.xml:3:", "'radius' is a string, expected a float"],
        },
        Case {
            name: "unknown parameter",
            xml: scene_with(r#"<shape type="sphere"><float name="radious" value="2"/></shape>"#),
            files: vec![],
            flags: vec![],
            needles: vec!["scene.xml:3:", "unreferenced property 'radious'"],
        },
        Case {
            name: "cyclic reference",
            xml: scene_with(
                r#"<bsdf type="twosided" id="a"><ref id="b"/></bsdf><bsdf type="twosided" id="b"><ref id="a"/></bsdf><shape type="sphere"><ref id="a"/></shape>"#,
            ),
            files: vec![],
            flags: vec![],
            needles: vec!["scene.xml:3:", "cycle"],
        },
        Case {
            name: "dangling reference",
            xml: scene_with(r#"<shape type="sphere"><ref id="nowhere"/></shape>"#),
            files: vec![],
            flags: vec![],
            needles: vec!["scene.xml:3:", "'nowhere'"],
        },
        Case {
            name: "include loop",
            xml: scene_with(r#"<include filename="a.xml"/>"#),
            files: vec![
                ("a.xml", br#"<scene version="3.0.0"><include filename="b.xml"/></scene>"#.to_vec()),
                ("b.xml", br#"<scene version="3.0.0"><include filename="a.xml"/></scene>"#.to_vec()),
            ],
            flags: vec![],
            needles: vec![".xml:1:", "include cycle"],
        },
        Case {
            name: "unreadable file (a directory)",
            xml: mesh("ply", "folder"),
            files: vec![("folder/keep", vec![])],
            flags: vec![],
            needles: vec!["scene.xml:3:", "not a regular file"],
        },
        Case {
            name: "device file that never ends",
            xml: mesh("obj", "/dev/zero"),
            files: vec![],
            flags: vec![],
            needles: vec!["scene.xml:3:", "not a regular file"],
        },
        Case {
            name: "mesh index out of range",
            xml: mesh("obj", "m.obj"),
            files: vec![("m.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n".to_vec())],
            flags: vec![],
            needles: vec!["m.obj:4:", "out of range", "scene.xml:3:"],
        },
        Case {
            name: "NaN vertex",
            xml: mesh("obj", "m.obj"),
            files: vec![("m.obj", b"v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n".to_vec())],
            flags: vec![],
            needles: vec!["m.obj:2:", "not finite"],
        },
        Case {
            name: "infinite vertex in a PLY",
            xml: mesh("ply", "m.ply"),
            files: vec![(
                "m.ply",
                b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\ninf 0 0\n0 1 0\n3 0 1 2\n".to_vec(),
            )],
            flags: vec![],
            needles: vec!["m.ply", "non-finite"],
        },
        Case {
            name: "truncated binary PLY",
            xml: mesh("ply", "m.ply"),
            files: vec![("m.ply", cube[..600].to_vec())],
            flags: vec![],
            needles: vec!["m.ply", "byte offset", "truncated"],
        },
        Case {
            name: "truncated serialized",
            xml: mesh("serialized", "m.serialized"),
            files: vec![("m.serialized", serialized[..20].to_vec())],
            flags: vec![],
            needles: vec!["m.serialized"],
        },
        Case {
            name: "PLY header claiming 10^15 faces",
            xml: mesh("ply", "m.ply"),
            files: vec![(
                "m.ply",
                b"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1000000000000000\nproperty list uchar int vertex_indices\nend_header\n\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0"
                    .to_vec(),
            )],
            flags: vec![],
            needles: vec!["m.ply", "1000000000000000"],
        },
        Case {
            name: "10^6 × 10^6 film in the file",
            xml: r#"<scene version="3.0.0"><sensor type="perspective"><film type="hdrfilm"><integer name="width" value="1000000"/><integer name="height" value="1000000"/></film></sensor><shape type="sphere"/></scene>"#.into(),
            files: vec![],
            flags: vec![],
            needles: vec!["scene.xml:1:", "'width' = 1000000 is out of range"],
        },
        Case {
            name: "10^6 × 10^6 film on the command line",
            xml: scene_with(r#"<shape type="sphere"/>"#),
            files: vec![],
            flags: vec!["--width", "1000000", "--height", "1000000"],
            needles: vec!["film size", "out of range"],
        },
        Case {
            name: "mis merging without connections",
            xml: scene_with(r#"<shape type="sphere"/>"#),
            files: vec![],
            flags: vec!["--integrator", "mis", "--merge", "on"],
            needles: vec!["--merge", "needs connections"],
        },
        Case {
            name: "mis merging with no light paths",
            xml: scene_with(r#"<shape type="sphere"/>"#),
            files: vec![],
            flags: vec!["--integrator", "mis", "--connections", "0", "--merge", "only"],
            needles: vec!["--merge", "connections ≥ 1 and light_paths > 0"],
        },
        Case {
            name: "10^12 spp in the file",
            xml: r#"<scene version="3.0.0"><sensor type="perspective"><sampler type="independent"><integer name="sample_count" value="1000000000000"/></sampler></sensor><shape type="sphere"/></scene>"#.into(),
            files: vec![],
            flags: vec![],
            needles: vec!["scene.xml:1:", "'sample_count' = 1000000000000 is out of range"],
        },
    ]
}

#[test]
fn every_class_of_bad_input_is_one_located_line_and_exit_status_1() {
    for case in cases() {
        let dir = temp_dir(&case.name.replace(|c: char| !c.is_alphanumeric(), "_"));
        std::fs::write(dir.join("scene.xml"), &case.xml).unwrap();
        for (name, bytes) in &case.files {
            let path = dir.join(name);
            std::fs::create_dir_all(path.parent().unwrap()).unwrap();
            std::fs::write(path, bytes).unwrap();
        }
        let (status, stderr) = render(&dir, &case.flags);
        assert_eq!(
            status,
            Some(1),
            "{}: status {status:?}, stderr: {stderr}",
            case.name
        );
        let lines: Vec<&str> = stderr.lines().filter(|l| !l.trim().is_empty()).collect();
        assert_eq!(
            lines.len(),
            1,
            "{}: expected one line, got: {stderr}",
            case.name
        );
        for n in &case.needles {
            assert!(
                lines[0].contains(n),
                "{}: '{}' lacks '{n}'",
                case.name,
                lines[0]
            );
        }
        assert!(
            !dir.join("out.exr").exists(),
            "{}: an output was written",
            case.name
        );
        std::fs::remove_dir_all(&dir).ok();
    }
}

/// A command-line value out of range is an input error too: status 1, not clap's 2.
#[test]
fn absurd_spp_flag_is_refused_with_status_1() {
    let dir = temp_dir("spp-flag");
    std::fs::write(
        dir.join("scene.xml"),
        scene_with(r#"<shape type="sphere"/>"#),
    )
    .unwrap();
    let (status, stderr) = render(&dir, &["--spp", "1000000000000"]);
    assert_eq!(status, Some(1), "{stderr}");
    assert!(stderr.contains("--spp"), "{stderr}");
    assert!(!dir.join("out.exr").exists());
    std::fs::remove_dir_all(&dir).ok();
}
