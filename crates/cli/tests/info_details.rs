//! `manylight info` lists the detail behind a summary warning — each mesh that lost zero-area
//! triangles — which a render reports as one line.

use std::process::Command;

#[test]
fn info_lists_each_mesh_behind_the_degenerate_triangle_summary() {
    let dir = std::env::temp_dir().join(format!("manylight-info-details-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // Two proper triangles and one with a repeated vertex.
    std::fs::write(
        dir.join("m.obj"),
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\nf 1 1 2\n",
    )
    .unwrap();
    let shapes: String = (0..3)
        .map(|_| "<shape type=\"obj\"><string name=\"filename\" value=\"m.obj\"/></shape>\n")
        .collect();
    let scene = dir.join("scene.xml");
    std::fs::write(
        &scene,
        format!("<scene version=\"3.0.0\">\n{shapes}</scene>\n"),
    )
    .unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_manylight"))
        .args(["info", scene.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    let summary: Vec<&str> = text
        .lines()
        .filter(|l| l.contains("with zero area skipped"))
        .collect();
    assert_eq!(summary.len(), 1, "{text}");
    assert!(
        summary[0].contains("3 triangles with zero area skipped in 3 meshes"),
        "{text}"
    );
    assert!(text.contains("details    3"), "{text}");
    for line in 2..5 {
        let needle = format!("scene.xml:{line}:");
        assert!(
            text.lines()
                .any(|l| l.contains(&needle) && l.contains("1 of 3 triangles have zero area")),
            "no detail for the mesh on line {line}:\n{text}"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}
