//! Loading Mitsuba 3 emitters: every supported plugin with its parameters and defaults, and
//! one-line errors (file and line) for unsupported plugins and invalid parameters.

mod common;

use common::*;
use render::emitter::Emitter;
use render::math::{Rgb, Vec3};

fn one(body: &str) -> Emitter {
    let d = load(&scene(body)).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(d.emitters.len(), 1);
    d.emitters[0].clone()
}

fn err_line(body: &str, line: u32, needle: &str) {
    let e = match load(&scene(body)) {
        Ok(_) => panic!("loaded without error:\n{body}"),
        Err(e) => e.to_string(),
    };
    assert!(!e.contains('\n'), "not one line: {e}");
    assert!(
        e.starts_with(&format!("test.xml:{line}:")),
        "expected line {line}: {e}"
    );
    assert!(e.contains(needle), "expected '{needle}' in: {e}");
}

fn close(a: Vec3, b: Vec3) -> bool {
    (a - b).length() < 1e-5
}

#[test]
fn point_light() {
    let Emitter::Point(p) = one(
        "<emitter type=\"point\"><point name=\"position\" value=\"1, 2, 3\"/><rgb name=\"intensity\" value=\"4, 5, 6\"/></emitter>",
    ) else {
        panic!("not a point light")
    };
    assert!(close(p.position, Vec3::new(1.0, 2.0, 3.0)));
    assert_eq!(p.intensity, Rgb::new(4.0, 5.0, 6.0));
    let Emitter::Point(p) = one(
        "<emitter type=\"point\"><transform name=\"to_world\"><translate x=\"-1\" y=\"0.5\" z=\"2\"/></transform></emitter>",
    ) else {
        panic!()
    };
    assert!(close(p.position, Vec3::new(-1.0, 0.5, 2.0)));
    assert_eq!(p.intensity, Rgb::ONE, "default intensity 1");
}

#[test]
fn spot_light_defaults_and_orientation() {
    let Emitter::Spot(s) = one(
        "<emitter type=\"spot\"><transform name=\"to_world\"><lookat origin=\"0, 2, 0\" target=\"0, 0, 0\" up=\"0, 0, 1\"/></transform><float name=\"intensity\" value=\"3\"/></emitter>",
    ) else {
        panic!()
    };
    assert!(
        (s.cutoff - 20f32.to_radians()).abs() < 1e-6,
        "default cutoff 20°"
    );
    assert!(
        (s.beam_width - 15f32.to_radians()).abs() < 1e-6,
        "default beam 3/4 cutoff"
    );
    assert!(close(s.position, Vec3::new(0.0, 2.0, 0.0)));
    assert!(
        close((s.to_world * Vec3::Z).normalize(), -Vec3::Y),
        "looks along local +z"
    );
    assert_eq!(s.intensity, Rgb::splat(3.0));
    let Emitter::Spot(s) = one(
        "<emitter type=\"spot\"><float name=\"cutoff_angle\" value=\"30\"/><float name=\"beam_width\" value=\"10\"/></emitter>",
    ) else {
        panic!()
    };
    assert!((s.cutoff - 30f32.to_radians()).abs() < 1e-6);
    assert!((s.beam_width - 10f32.to_radians()).abs() < 1e-6);
    err_line(
        "<emitter type=\"spot\">\n<float name=\"cutoff_angle\" value=\"10\"/>\n<float name=\"beam_width\" value=\"12\"/></emitter>",
        4,
        "beam_width",
    );
}

#[test]
fn directional_light() {
    let Emitter::Directional(d) = one(
        "<emitter type=\"directional\"><vector name=\"direction\" value=\"0, -2, 0\"/><rgb name=\"irradiance\" value=\"1, 2, 3\"/></emitter>",
    ) else {
        panic!()
    };
    assert!(close(d.direction, -Vec3::Y));
    assert_eq!(d.irradiance, Rgb::new(1.0, 2.0, 3.0));
    let Emitter::Directional(d) = one(
        "<emitter type=\"directional\"><transform name=\"to_world\"><rotate x=\"1\" angle=\"90\"/></transform></emitter>",
    ) else {
        panic!()
    };
    assert!(
        close(d.direction, -Vec3::Y),
        "local +z rotated: {:?}",
        d.direction
    );
    err_line(
        "<emitter type=\"directional\">\n<vector name=\"direction\" value=\"0, -1, 0\"/>\n<transform name=\"to_world\"><scale value=\"2\"/></transform></emitter>",
        3,
        "not both",
    );
}

#[test]
fn constant_and_envmap() {
    let Emitter::Constant(c) =
        one("<emitter type=\"constant\"><rgb name=\"radiance\" value=\"0.5, 1, 2\"/></emitter>")
    else {
        panic!()
    };
    assert_eq!(c.radiance, Rgb::new(0.5, 1.0, 2.0));

    let dir = temp_dir("envmap");
    let mut img = render::film::Image::new(4, 3);
    for (k, p) in img.pixels.iter_mut().enumerate() {
        *p = Rgb::splat(k as f32 + 1.0);
    }
    render::image_io::write_image(&dir.join("sky.exr"), &img).unwrap();
    let d = load_in(
        &dir,
        "scene.xml",
        &scene("<emitter type=\"envmap\"><string name=\"filename\" value=\"sky.exr\"/><float name=\"scale\" value=\"2\"/></emitter>"),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let Emitter::Envmap(e) = &d.emitters[0] else {
        panic!()
    };
    assert_eq!(e.size(), (4, 3));
    // Straight up is the top row's bilinear blend; scale 2.
    let up = e.eval(Vec3::Y);
    assert!(
        up.x >= 2.0 * 1.0 - 1e-4 && up.x <= 2.0 * 4.0 + 1e-4,
        "{up:?}"
    );
    err_line(
        "<emitter type=\"envmap\">\n<string name=\"filename\" value=\"missing.exr\"/></emitter>",
        3,
        "cannot read environment map",
    );
}

#[test]
fn unsupported_and_misplaced_emitters() {
    err_line(
        "<emitter type=\"sun\"/>",
        2,
        "unsupported emitter plugin 'sun'",
    );
    err_line(
        "\n\n<emitter type=\"projector\"/>",
        4,
        "unsupported emitter plugin 'projector'",
    );
    err_line("<emitter type=\"area\"/>", 2, "nested inside the <shape>");
    err_line(
        "<shape type=\"sphere\">\n<emitter type=\"point\"/>\n</shape>",
        3,
        "only 'area' emitters",
    );
    err_line(
        "<emitter type=\"point\">\n<rgb name=\"intensity\" value=\"-1, 0, 0\"/></emitter>",
        3,
        "non-negative",
    );
}

/// A uniform `<spectrum>` on an emitter of a 3.x file has Mitsuba 3's colour (its RGB variants'
/// sRGB of the equal-energy spectrum, measured with the 3.9.1 wheel: 1.204795, 0.948291,
/// 0.908916 per unit); `<float>`, `<rgb>` and spectra inside textures stay grey, and a 0.x file
/// keeps its single value grey.
#[test]
fn uniform_emitter_spectra_read_as_mitsuba_3_reads_them() {
    let mitsuba_3 = Rgb::new(12.04795, 9.48291, 9.08916);
    let close_rgb = |a: Rgb, b: Rgb| (a - b).abs().max_element() <= 1e-4 * b.max_element();
    let Emitter::Point(p) =
        one("<emitter type=\"point\"><spectrum name=\"intensity\" value=\"10\"/></emitter>")
    else {
        panic!()
    };
    assert!(close_rgb(p.intensity, mitsuba_3), "{:?}", p.intensity);
    let Emitter::Constant(c) =
        one("<emitter type=\"constant\"><spectrum name=\"radiance\" value=\"10\"/></emitter>")
    else {
        panic!()
    };
    let l = c.radiance;
    assert!(close_rgb(l, mitsuba_3), "{l:?}");
    for grey in [
        "<emitter type=\"point\"><float name=\"intensity\" value=\"10\"/></emitter>",
        "<emitter type=\"point\"><rgb name=\"intensity\" value=\"10\"/></emitter>",
    ] {
        let Emitter::Point(p) = one(grey) else {
            panic!()
        };
        assert_eq!(p.intensity, Rgb::splat(10.0), "{grey}");
    }
    // Mitsuba 0.6 read a single value as grey.
    let old = "<scene version=\"0.6.0\">\n<emitter type=\"point\"><spectrum name=\"intensity\" value=\"10\"/></emitter>\n</scene>\n";
    let d = load(old).unwrap_or_else(|e| panic!("{e}"));
    let Emitter::Point(p) = &d.emitters[0] else {
        panic!()
    };
    assert_eq!(p.intensity, Rgb::splat(10.0));
}

/// An emitter that names no BSDF absorbs everything (as in Mitsuba 3 and 0.6); a shape without
/// an emitter keeps the diffuse 0.5.
#[test]
fn an_emitter_without_a_bsdf_is_black() {
    let d = load(&scene(
        "<shape type=\"rectangle\"><emitter type=\"area\"/></shape>\n<shape type=\"rectangle\"/>",
    ))
    .unwrap_or_else(|e| panic!("{e}"));
    let reflectance = |k: usize| match &d.bsdfs[d.shapes[k].bsdf].model {
        render::bsdf::BsdfModel::Diffuse(b) => b.reflectance.eval(Default::default()),
        other => panic!("{other:?}"),
    };
    assert_eq!(reflectance(0), Rgb::ZERO);
    assert_eq!(reflectance(1), Rgb::splat(0.5));
}

fn sunsky(body: &str) -> render::emitter::SunskyEmitter {
    let Emitter::Sunsky(e) = one(body) else {
        panic!("not a sunsky emitter")
    };
    *e
}

/// `sunsky` with Mitsuba 3's names: the defaults put the sun where Mitsuba 3.9.1 puts it
/// (Tokyo, 10 July 2010, 15:00: its `sun_direction` after loading, printed by
/// scripts/sunsky_mitsuba_values.py), and turbidity, albedo, both scales and the aperture are
/// read (the sky at the zenith and the disc's radiance are Mitsuba's values for those
/// parameters, from the same script).
#[test]
fn sunsky_parameters_and_defaults() {
    let d = sunsky("<emitter type=\"sunsky\"/>");
    let mitsuba = Vec3::new(0.051_385_45, 0.691_747_96, 0.720_308_5);
    assert!((d.sun_direction_local() - mitsuba).length() < 2e-4);

    // The date and place are read: Paris, 21 March 2024, 09:12:30 UTC+1.
    let paris = sunsky(
        "<emitter type=\"sunsky\"><float name=\"latitude\" value=\"48.8566\"/><float name=\"longitude\" value=\"2.3522\"/><float name=\"timezone\" value=\"1\"/><integer name=\"year\" value=\"2024\"/><integer name=\"month\" value=\"3\"/><integer name=\"day\" value=\"21\"/><float name=\"hour\" value=\"9.5\"/><float name=\"minute\" value=\"12\"/><float name=\"second\" value=\"30\"/></emitter>",
    );
    let mitsuba = Vec3::new(0.490_957_6, -0.752_370_5, 0.439_203_05);
    assert!((paris.sun_direction_local() - mitsuba).length() < 2e-4);

    let e = sunsky(
        "<emitter type=\"sunsky\"><vector name=\"sun_direction\" value=\"0.334546183, -0.919158082, 0.207911691\"/><float name=\"turbidity\" value=\"6.5\"/><rgb name=\"albedo\" value=\"0.1, 0.5, 0.9\"/><float name=\"sky_scale\" value=\"2\"/><float name=\"sun_scale\" value=\"0.5\"/><float name=\"sun_aperture\" value=\"2\"/></emitter>",
    );
    let rel = |a: Rgb, b: Rgb| ((a - b) / b).abs().max_element();
    let zenith = e.eval(Vec3::Z);
    assert!(
        rel(
            zenith,
            Rgb::new(2.925_815_4e-2, 4.855_951_7e-2, 7.964_295e-2)
        ) < 1e-4,
        "{zenith}"
    );
    let s = Vec3::new(0.334_546_18, -0.919_158_1, 0.207_911_69);
    assert!(rel(e.eval(s), Rgb::new(370.822_36, 230.286_06, 98.288_32)) < 1e-4);

    // `to_world` turns the local frame; `sun_direction` stays a world direction.
    let r = sunsky(
        "<emitter type=\"sunsky\"><vector name=\"sun_direction\" value=\"0, 1, 0\"/><transform name=\"to_world\"><rotate x=\"1\" angle=\"-90\"/></transform></emitter>",
    );
    assert!((r.sun_direction_local() - Vec3::Z).length() < 1e-5);
    assert!(r.eval(Vec3::Y).max_element() > 1000.0); // the sun, straight up in the world
    assert!(r.eval(Vec3::Z).is_finite() && r.eval(Vec3::Z).min_element() > 0.0); // the sky
    assert_eq!(r.eval(-Vec3::Y), Rgb::ZERO); // below the horizon
}

#[test]
fn sunsky_errors_are_located() {
    err_line(
        "<emitter type=\"sunsky\">\n<float name=\"turbidity\" value=\"11\"/></emitter>",
        3,
        "'turbidity' must be in [1, 10]",
    );
    err_line(
        "<emitter type=\"sunsky\">\n<rgb name=\"albedo\" value=\"0.2, 1.5, 0.2\"/></emitter>",
        3,
        "'albedo' must be in [0, 1]",
    );
    err_line(
        "<emitter type=\"sunsky\">\n<float name=\"sun_aperture\" value=\"0\"/></emitter>",
        3,
        "'sun_aperture' must be in (0, 180)",
    );
    err_line(
        "<emitter type=\"sunsky\">\n<float name=\"sky_scale\" value=\"-1\"/></emitter>",
        3,
        "'sky_scale' must be finite and non-negative",
    );
    err_line(
        "<emitter type=\"sunsky\"><vector name=\"sun_direction\" value=\"0, 0, 1\"/>\n<float name=\"hour\" value=\"12\"/></emitter>",
        3,
        "either 'sun_direction' or the date",
    );
    err_line(
        "<emitter type=\"sunsky\">\n<vector name=\"sun_direction\" value=\"0, 0, 0\"/></emitter>",
        3,
        "'sun_direction' must not be zero",
    );
    err_line(
        "<emitter type=\"sunsky\">\n<integer name=\"month\" value=\"13\"/></emitter>",
        3,
        "'month' = 13 is out of range",
    );
    // A misspelt name is Mitsuba's "unreferenced property" error (mitsuba_names.rs).
    err_line(
        "<emitter type=\"sunsky\">\n<float name=\"turbidty\" value=\"4\"/></emitter>",
        3,
        "unreferenced property 'turbidty'",
    );
    // A sun below the horizon loads, with a warning, and emits nothing.
    let d = load(&scene(
        "<emitter type=\"sunsky\"><vector name=\"sun_direction\" value=\"1, 0, -0.1\"/></emitter>",
    ))
    .unwrap();
    assert!(
        own_warnings(&d)
            .iter()
            .any(|w| w.contains("below the horizon")),
        "{:?}",
        d.warnings
    );
    assert_eq!(d.emitters[0].power(), Rgb::ZERO);
}
