//! The `thinlens` and `orthographic` sensors and the `mitchell` and `lanczos` filters: their
//! parameters, Mitsuba 3's defaults, and located errors for bad values.

mod common;

use common::{load, scene};
use glam::{Mat4, Vec3};
use render::camera::{Camera, FovAxis};
use render::film::ReconstructionFilter;
use scene::LoadError;

fn err(xml: &str) -> LoadError {
    match load(xml) {
        Ok(_) => panic!("loaded without error:\n{xml}"),
        Err(e) => e,
    }
}

/// Asserts the error is one line at `line` of test.xml and mentions `needle`.
fn check(e: &LoadError, line: u32, needle: &str) {
    let s = e.to_string();
    assert!(!s.contains('\n'), "not one line: {s}");
    assert!(
        s.starts_with(&format!("test.xml:{line}:")),
        "expected test.xml:{line}: …, got: {s}"
    );
    assert!(s.contains(needle), "expected '{needle}' in: {s}");
}

#[test]
fn thinlens_reads_the_perspective_parameters_and_its_lens() {
    let d = load(&scene(
        r#"<sensor type="thinlens">
  <float name="fov" value="30"/><string name="fov_axis" value="y"/>
  <float name="aperture_radius" value="0.2"/><float name="focus_distance" value="7.5"/>
  <float name="far_clip" value="500"/>
  <transform name="to_world"><lookat origin="0, 1, 5" target="0, 1, 0" up="0, 1, 0"/></transform>
</sensor>"#,
    ))
    .unwrap_or_else(|e| panic!("{e}"));
    let Camera::ThinLens(t) = &d.camera else {
        panic!("{:?}", d.camera)
    };
    assert_eq!(d.camera.plugin(), "thinlens");
    assert_eq!(
        (t.perspective.fov_deg, t.perspective.fov_axis),
        (30.0, FovAxis::Y)
    );
    assert_eq!((t.aperture_radius, t.focus_distance), (0.2, 7.5));
    assert_eq!(
        (t.perspective.near_clip, t.perspective.far_clip),
        (1e-2, 500.0)
    );
    let o = d.camera.world_from_camera().transform_point3(Vec3::ZERO);
    assert!((o - Vec3::new(0.0, 1.0, 5.0)).length() < 1e-6);
    assert!(d.warnings.is_empty(), "{:?}", d.warnings);
    // Mitsuba's defaults: focus at far_clip, the 50mm lens.
    let d = load(&scene(
        r#"<sensor type="thinlens"><float name="aperture_radius" value="0.1"/></sensor>"#,
    ))
    .unwrap();
    let Camera::ThinLens(t) = &d.camera else {
        panic!()
    };
    assert_eq!(t.focus_distance, 1e4);
    assert_eq!(t.perspective.fov_axis, FovAxis::Diagonal);
}

#[test]
fn thinlens_errors_are_located() {
    check(
        &err(&scene(
            "<sensor type=\"thinlens\">\n  <float name=\"fov\" value=\"30\"/>\n</sensor>",
        )),
        2,
        "needs an 'aperture_radius'",
    );
    check(
        &err(&scene(
            "<sensor type=\"thinlens\">\n  <float name=\"aperture_radius\" value=\"-1\"/>\n</sensor>",
        )),
        3,
        "'aperture_radius' must be zero or positive",
    );
    check(
        &err(&scene(
            "<sensor type=\"thinlens\"><float name=\"aperture_radius\" value=\"1\"/>\n  <float name=\"focus_distance\" value=\"0\"/>\n</sensor>",
        )),
        3,
        "'focus_distance' must be positive",
    );
    check(
        &err(&scene(
            "<sensor type=\"thinlens\"><float name=\"aperture_radius\" value=\"1\"/>\n  <transform name=\"to_world\"><scale value=\"2\"/></transform>\n</sensor>",
        )),
        3,
        "scale factors",
    );
    // A zero aperture is Mitsuba's ε, with a warning at the property.
    let d = load(&scene(
        "<sensor type=\"thinlens\">\n  <float name=\"aperture_radius\" value=\"0\"/>\n</sensor>",
    ))
    .unwrap();
    let Camera::ThinLens(t) = &d.camera else {
        panic!()
    };
    assert!(t.aperture_radius > 0.0 && t.aperture_radius < 1e-6);
    assert!(
        d.warnings.iter().any(|w| w.starts_with("test.xml:3:")),
        "{:?}",
        d.warnings
    );
    // Unknown to Mitsuba's thinlens.
    check(
        &err(&scene(
            "<sensor type=\"thinlens\"><float name=\"aperture_radius\" value=\"1\"/>\n  <float name=\"lens_radius\" value=\"1\"/>\n</sensor>",
        )),
        3,
        "lens_radius",
    );
}

#[test]
fn orthographic_keeps_the_scale_of_its_to_world() {
    let d = load(&scene(
        r#"<sensor type="orthographic">
  <float name="near_clip" value="0.5"/><float name="far_clip" value="50"/>
  <transform name="to_world"><scale x="3" y="3"/><translate x="1"/></transform>
</sensor>"#,
    ))
    .unwrap_or_else(|e| panic!("{e}"));
    let Camera::Orthographic(o) = &d.camera else {
        panic!("{:?}", d.camera)
    };
    assert_eq!((o.near_clip, o.far_clip), (0.5, 50.0));
    let want = Mat4::from_translation(Vec3::X) * Mat4::from_scale(Vec3::new(3.0, 3.0, 1.0));
    assert!(
        o.world_from_camera.abs_diff_eq(want, 1e-6),
        "{}",
        o.world_from_camera
    );
    assert!(d.camera.perspective().is_none());
    // No field of view in Mitsuba's orthographic camera: an unknown property.
    check(
        &err(&scene(
            "<sensor type=\"orthographic\">\n  <float name=\"fov\" value=\"30\"/>\n</sensor>",
        )),
        3,
        "fov",
    );
    check(
        &err(&scene(
            "<sensor type=\"orthographic\">\n  <transform name=\"to_world\"><scale x=\"0\"/></transform>\n</sensor>",
        )),
        3,
        "must be invertible",
    );
    check(
        &err(&scene(
            "<sensor type=\"orthographic\">\n  <float name=\"near_clip\" value=\"5\"/><float name=\"far_clip\" value=\"1\"/>\n</sensor>",
        )),
        2,
        "near_clip must be smaller",
    );
}

fn filter_of(rfilter: &str) -> Result<ReconstructionFilter, LoadError> {
    load(&scene(&format!(
        "<sensor type=\"perspective\"><film type=\"hdrfilm\">\n  {rfilter}\n</film></sensor>"
    )))
    .map(|d| d.film.filter)
}

#[test]
fn mitchell_and_lanczos_parameters_and_defaults() {
    let third = 1.0f32 / 3.0;
    assert_eq!(
        filter_of("<rfilter type=\"mitchell\"/>").unwrap(),
        ReconstructionFilter::Mitchell { b: third, c: third }
    );
    assert_eq!(
        filter_of(
            "<rfilter type=\"mitchell\"><float name=\"B\" value=\"0\"/><float name=\"C\" value=\"0.5\"/></rfilter>"
        )
        .unwrap(),
        ReconstructionFilter::Mitchell { b: 0.0, c: 0.5 }
    );
    let f = filter_of("<rfilter type=\"lanczos\"/>").unwrap();
    assert_eq!(f, ReconstructionFilter::Lanczos { lobes: 3 });
    assert_eq!(f.radius(), 3.0);
    assert_eq!(
        filter_of("<rfilter type=\"lanczos\"><integer name=\"lobes\" value=\"2\"/></rfilter>")
            .unwrap(),
        ReconstructionFilter::Lanczos { lobes: 2 }
    );
    check(
        &filter_of("<rfilter type=\"lanczos\"><integer name=\"lobes\" value=\"0\"/></rfilter>")
            .unwrap_err(),
        3,
        "lobes",
    );
    check(
        &filter_of("<rfilter type=\"mitchell\"><float name=\"B\" value=\"4\"/></rfilter>")
            .unwrap_err(),
        3,
        "positive at its centre",
    );
    // Mitsuba's mitchell has a fixed radius: `radius` is not one of its properties.
    check(
        &filter_of("<rfilter type=\"mitchell\"><float name=\"radius\" value=\"3\"/></rfilter>")
            .unwrap_err(),
        3,
        "radius",
    );
}
