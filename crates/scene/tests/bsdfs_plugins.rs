//! Loading of the BSDF and texture plugins added with textures: each plugin's parameters reach
//! the model, textures on parameters, image sharing, old-format mappings with warnings, and
//! errors with file and line.

use render::bsdf::{BsdfModel, MicrofacetDistribution};
use render::film::Image;
use render::math::Rgb;
use render::texture::{FilterType, Texture, WrapMode};
use scene::{LoadOptions, load_str};
use std::path::{Path, PathBuf};

fn dir(test: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("manylight-bsdfs-{test}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let mut img = Image::new(2, 2);
    img.pixels = vec![Rgb::splat(0.2159), Rgb::ONE, Rgb::ZERO, Rgb::splat(0.5)];
    render::image_io::write_image(&d.join("t.png"), &img).unwrap();
    d
}

fn scene(body: &str) -> String {
    format!("<scene version=\"3.0.0\">\n{body}\n</scene>\n")
}

fn shape(bsdf: &str) -> String {
    format!("<shape type=\"sphere\">\n{bsdf}\n</shape>")
}

fn load(d: &Path, xml: &str) -> Result<render::scene::SceneDescription, scene::LoadError> {
    load_str(xml, &d.join("scene.xml"), &LoadOptions::default())
}

fn model(d: &Path, bsdf: &str) -> (BsdfModel, bool, Vec<String>) {
    let desc = load(d, &scene(&shape(bsdf))).unwrap_or_else(|e| panic!("{e}"));
    let b = &desc.bsdfs[desc.shapes[0].bsdf];
    (b.model.clone(), b.two_sided, desc.warnings.clone())
}

#[test]
fn plastic_and_roughplastic_parameters() {
    let d = dir("plastic");
    let (m, _, _) = model(
        &d,
        r#"<bsdf type="plastic"><float name="int_ior" value="1.6"/><boolean name="nonlinear" value="true"/><rgb name="diffuse_reflectance" value="0.1 0.2 0.3"/></bsdf>"#,
    );
    let BsdfModel::Plastic(p) = m else {
        panic!("{m:?}")
    };
    assert!((p.eta - 1.6 / 1.000277).abs() < 1e-5 && p.nonlinear);
    assert_eq!(
        p.diffuse_reflectance.as_constant(),
        Some(Rgb::new(0.1, 0.2, 0.3))
    );
    let (m, two, w) = model(
        &d,
        r#"<bsdf type="twosided"><bsdf type="roughplastic"><float name="alpha" value="0.2"/><string name="distribution" value="ggx"/><texture name="diffuse_reflectance" type="bitmap"><string name="filename" value="t.png"/><string name="filter_type" value="trilinear"/></texture></bsdf></bsdf>"#,
    );
    let BsdfModel::RoughPlastic(r) = m else {
        panic!("{m:?}")
    };
    assert!(two);
    assert_eq!(r.microfacet.distribution, MicrofacetDistribution::Ggx);
    assert_eq!(r.microfacet.alpha_u, 0.2);
    assert!(
        (r.eta - 1.49 / 1.000277).abs() < 1e-5,
        "polypropylene default"
    );
    let Texture::Bitmap(t) = &r.diffuse_reflectance else {
        panic!()
    };
    assert_eq!((t.filter, t.wrap), (FilterType::Bilinear, WrapMode::Repeat));
    assert!(
        (t.image.texel(0, 0).x - 0.2159).abs() < 2e-3,
        "sRGB decoded"
    );
    assert!(w.iter().any(|w| w.contains("trilinear")), "{w:?}");
}

#[test]
fn dielectrics_ward_mask_blend_twosided_pairs() {
    let d = dir("dielectrics");
    let (m, _, _) = model(
        &d,
        r#"<bsdf type="thindielectric"><float name="int_ior" value="1.33"/></bsdf>"#,
    );
    assert!(
        matches!(m, BsdfModel::ThinDielectric(ref t) if (t.eta - 1.33 / 1.000277).abs() < 1e-5)
    );
    let (m, _, _) = model(
        &d,
        r#"<bsdf type="roughdielectric"><float name="alpha_u" value="0.1"/><float name="alpha_v" value="0.3"/><string name="distribution" value="ggx"/></bsdf>"#,
    );
    let BsdfModel::RoughDielectric(r) = m else {
        panic!()
    };
    assert_eq!(
        (
            r.microfacet(Default::default()).alpha_u,
            r.microfacet(Default::default()).alpha_v
        ),
        (0.1, 0.3)
    );
    let (m, _, _) = model(
        &d,
        r#"<bsdf type="ward"><float name="alpha_u" value="0.1"/><float name="alpha_v" value="0.3"/><rgb name="specular_reflectance" value="0.5"/></bsdf>"#,
    );
    let BsdfModel::Ward(wd) = m else { panic!() };
    assert_eq!(wd.specular_reflectance.as_constant(), Some(Rgb::splat(0.5)));
    assert_eq!(wd.diffuse_reflectance.as_constant(), Some(Rgb::splat(0.5)));
    let (m, _, _) = model(
        &d,
        r#"<bsdf type="mask"><texture name="opacity" type="bitmap"><string name="filename" value="t.png"/></texture><bsdf type="twosided"><bsdf type="roughplastic"/></bsdf></bsdf>"#,
    );
    let BsdfModel::Mask(mk) = m else { panic!() };
    assert!(mk.nested.two_sided && matches!(mk.nested.model, BsdfModel::RoughPlastic(_)));
    let (m, _, _) = model(
        &d,
        r#"<bsdf type="blendbsdf"><float name="weight" value="0.3"/><bsdf type="diffuse"/><bsdf type="twosided"><bsdf type="conductor"><string name="material" value="Au"/></bsdf></bsdf></bsdf>"#,
    );
    let BsdfModel::Blend(bl) = m else { panic!() };
    assert_eq!(bl.weight.as_constant(), Some(Rgb::splat(0.3)));
    assert!(matches!(bl.a.model, BsdfModel::Diffuse(_)) && bl.b.two_sided);
    let (m, two, _) = model(
        &d,
        r#"<bsdf type="twosided"><bsdf type="diffuse"/><bsdf type="plastic"/></bsdf>"#,
    );
    assert!(
        !two && matches!(m, BsdfModel::TwoSided(ref t) if matches!(t.back.model, BsdfModel::Plastic(_)))
    );
    let (m, _, w) = model(
        &d,
        r#"<bsdf type="roughdiffuse"><rgb name="reflectance" value="0.1"/><float name="alpha" value="1"/></bsdf>"#,
    );
    assert!(matches!(m, BsdfModel::Diffuse(_)));
    assert!(
        w.iter().any(|w| w.contains("roughdiffuse")) && !w.iter().any(|w| w.contains("unused")),
        "{w:?}"
    );
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn textures_on_parameters_and_shared_images() {
    let d = dir("textures");
    let xml = scene(&format!(
        "<texture type=\"bitmap\" id=\"img\"><string name=\"filename\" value=\"t.png\"/><string name=\"wrap_mode\" value=\"mirror\"/><string name=\"filter_type\" value=\"nearest\"/><transform name=\"to_uv\"><scale x=\"2\" y=\"3\"/><translate x=\"0.5\"/></transform></texture>\n{}\n{}",
        shape(r#"<bsdf type="diffuse"><ref name="reflectance" id="img"/></bsdf>"#),
        shape(
            r#"<bsdf type="roughconductor"><texture name="specular_reflectance" type="bitmap"><string name="filename" value="t.png"/></texture></bsdf>"#
        ),
    ));
    let desc = load(&d, &xml).unwrap_or_else(|e| panic!("{e}"));
    let BsdfModel::Diffuse(a) = &desc.bsdfs[desc.shapes[0].bsdf].model else {
        panic!()
    };
    let BsdfModel::RoughConductor(b) = &desc.bsdfs[desc.shapes[1].bsdf].model else {
        panic!()
    };
    let (Texture::Bitmap(ta), Texture::Bitmap(tb)) = (&a.reflectance, &b.specular_reflectance)
    else {
        panic!()
    };
    assert!(
        std::sync::Arc::ptr_eq(&ta.image, &tb.image),
        "one decoded image"
    );
    assert_eq!(
        (ta.filter, ta.wrap),
        (FilterType::Nearest, WrapMode::Mirror)
    );
    let uv = ta.to_uv.apply(glam::Vec2::new(1.0, 1.0));
    assert!((uv - glam::Vec2::new(2.5, 3.0)).length() < 1e-6, "{uv}");
    let xml = scene(&shape(
        r#"<bsdf type="diffuse"><texture name="reflectance" type="checkerboard"><rgb name="color0" value="1 0 0"/></texture></bsdf>"#,
    ));
    let desc = load(&d, &xml).unwrap();
    let BsdfModel::Diffuse(c) = &desc.bsdfs[0].model else {
        panic!()
    };
    assert!(matches!(&c.reflectance, Texture::Checkerboard(k) if k.color1 == Rgb::splat(0.2)));
    std::fs::remove_dir_all(&d).ok();
}

fn error(d: &Path, bsdf: &str) -> String {
    match load(d, &scene(&shape(bsdf))) {
        Ok(_) => panic!("expected an error for {bsdf}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn bad_parameters_are_errors_with_file_and_line() {
    let d = dir("errors");
    let file = d.join("scene.xml").display().to_string();
    let e = error(
        &d,
        "<bsdf type=\"roughplastic\">\n<float name=\"alpha\" value=\"-1\"/></bsdf>",
    );
    assert!(
        e.starts_with(&format!("{file}:4:")) && e.contains("roughness"),
        "{e}"
    );
    let e = error(
        &d,
        "<bsdf type=\"plastic\">\n<float name=\"int_ior\" value=\"1.000277\"/></bsdf>",
    );
    assert!(
        e.starts_with(&format!("{file}:3:")) && e.contains("differ"),
        "{e}"
    );
    let e = error(
        &d,
        "<bsdf type=\"diffuse\">\n<texture name=\"reflectance\" type=\"bitmap\">\n<string name=\"filename\" value=\"missing.png\"/></texture></bsdf>",
    );
    assert!(
        e.starts_with(&format!("{file}:5:")) && e.contains("cannot read texture image"),
        "{e}"
    );
    let e = error(
        &d,
        "<bsdf type=\"diffuse\">\n<texture name=\"reflectance\" type=\"bitmap\">\n<string name=\"filename\" value=\"t.png\"/>\n<string name=\"wrap_mode\" value=\"wobble\"/></texture></bsdf>",
    );
    assert!(
        e.starts_with(&format!("{file}:6:")) && e.contains("wrap_mode"),
        "{e}"
    );
    let e = error(
        &d,
        "<bsdf type=\"diffuse\">\n<texture name=\"albedo\" type=\"checkerboard\"/></bsdf>",
    );
    assert!(e.starts_with(&format!("{file}:4:")), "{e}");
    let e = error(
        &d,
        "<bsdf type=\"mask\">\n<float name=\"opacity\" value=\"0.5\"/></bsdf>",
    );
    assert!(e.contains("nested BSDF"), "{e}");
    let e = error(
        &d,
        "<bsdf type=\"diffuse\">\n<rgb name=\"reflectance\" value=\"0.5\"/>\n<texture name=\"reflectance\" type=\"checkerboard\"/></bsdf>",
    );
    assert!(e.contains("both"), "{e}");
    let e = error(
        &d,
        "<bsdf type=\"roughplastic\">\n<float name=\"alpha_u\" value=\"0.1\"/><float name=\"alpha_v\" value=\"0.2\"/></bsdf>",
    );
    assert!(e.contains("anisotropic"), "{e}");
    let e = error(
        &d,
        "<bsdf type=\"diffuse\">\n<texture name=\"reflectance\" type=\"noise\"/></bsdf>",
    );
    assert!(
        e.starts_with(&format!("{file}:4:")) && e.contains("noise"),
        "{e}"
    );
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn textured_roughness_and_area_radiance() {
    let d = dir("textured-roughness");
    let checker = r#"<texture type="checkerboard" name="NAME"><rgb name="color0" value="0.05"/><rgb name="color1" value="0.3"/></texture>"#;
    let (m, _, _) = model(
        &d,
        &format!(
            r#"<bsdf type="roughconductor">{}{}</bsdf>"#,
            checker.replace("NAME", "alpha_u"),
            r#"<float name="alpha_v" value="0.2"/>"#
        ),
    );
    let BsdfModel::RoughConductor(r) = m else {
        panic!("{m:?}")
    };
    assert!(matches!(r.alpha_u, Texture::Checkerboard(_)));
    assert_eq!(r.alpha_v.as_constant(), Some(Rgb::splat(0.2)));
    let (m, _, _) = model(
        &d,
        &format!(
            r#"<bsdf type="roughdielectric">{}</bsdf>"#,
            checker.replace("NAME", "alpha")
        ),
    );
    let BsdfModel::RoughDielectric(r) = m else {
        panic!("{m:?}")
    };
    assert!(matches!(r.alpha_u, Texture::Checkerboard(_)));
    assert!(matches!(r.alpha_v, Texture::Checkerboard(_)));
    // roughplastic keeps a scalar roughness, as in Mitsuba 3.
    let e = load(
        &d,
        &scene(&shape(&format!(
            r#"<bsdf type="roughplastic">{}</bsdf>"#,
            checker.replace("NAME", "alpha")
        ))),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("scene.xml:3:"), "{e}");
    // A value and a texture for the same roughness is an error.
    let e = load(
        &d,
        &scene(&shape(&format!(
            r#"<bsdf type="roughconductor"><float name="alpha" value="0.1"/>{}</bsdf>"#,
            checker.replace("NAME", "alpha")
        ))),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("given both"), "{e}");
    // Area radiance from a bitmap.
    let desc = load(
        &d,
        &scene(r#"<shape type="rectangle"><emitter type="area"><texture type="bitmap" name="radiance"><string name="filename" value="t.png"/></texture></emitter></shape>"#),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    assert!(matches!(
        desc.shapes[0].area_radiance,
        Some(Texture::Bitmap(_))
    ));
    // A negative constant radiance is still refused.
    let e = load(
        &d,
        &scene(r#"<shape type="rectangle"><emitter type="area"><rgb name="radiance" value="-1"/></emitter></shape>"#),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("non-negative"), "{e}");
}

/// No warning but the scene's missing sensor (the test scenes have none).
fn only_no_sensor(w: &[String]) -> bool {
    w.iter().all(|w| w.contains("no sensor"))
}

/// `principled` and `principledthin`: Mitsuba 3's parameter names and defaults reach the model,
/// textures on parameters, `specular` mapped to η, Mitsuba's fix-ups for transmission.
#[test]
fn principled_parameters_and_defaults() {
    let d = dir("principled");
    let (m, _, w) = model(&d, r#"<bsdf type="principled"/>"#);
    assert!(only_no_sensor(&w), "{w:?}");
    let BsdfModel::Principled(p) = m else {
        panic!("{m:?}")
    };
    assert_eq!(p.base_color.as_constant(), Some(Rgb::splat(0.5)));
    assert_eq!(p.roughness.as_constant(), Some(Rgb::splat(0.5)));
    for t in [
        &p.anisotropic,
        &p.metallic,
        &p.spec_trans,
        &p.spec_tint,
        &p.sheen,
        &p.sheen_tint,
        &p.flatness,
        &p.clearcoat,
        &p.clearcoat_gloss,
    ] {
        assert_eq!(t.as_constant(), Some(Rgb::ZERO));
    }
    // specular 0.5: η = 2/(1 − √0.04) − 1 = 1.5.
    assert!((p.eta - 1.5).abs() < 1e-6, "{}", p.eta);
    assert_eq!(
        (
            p.main_specular_sampling_rate,
            p.clearcoat_sampling_rate,
            p.diffuse_reflectance_sampling_rate
        ),
        (1.0, 1.0, 1.0)
    );

    let (m, two, w) = model(
        &d,
        r#"<bsdf type="twosided"><bsdf type="principled">
            <rgb name="base_color" value="0.1 0.2 0.3"/>
            <texture name="metallic" type="checkerboard"/>
            <float name="roughness" value="0.2"/> <float name="anisotropic" value="0.3"/>
            <float name="spec_tint" value="0.4"/> <float name="sheen" value="0.5"/>
            <float name="sheen_tint" value="0.6"/> <float name="flatness" value="0.7"/>
            <float name="clearcoat" value="0.8"/> <float name="clearcoat_gloss" value="0.9"/>
            <float name="specular" value="0.25"/>
            <float name="main_specular_sampling_rate" value="2"/>
            <float name="clearcoat_sampling_rate" value="0.5"/>
            <float name="diffuse_reflectance_sampling_rate" value="3"/>
        </bsdf></bsdf>"#,
    );
    assert!(two && only_no_sensor(&w), "{w:?}");
    let BsdfModel::Principled(p) = m else {
        panic!("{m:?}")
    };
    assert_eq!(p.base_color.as_constant(), Some(Rgb::new(0.1, 0.2, 0.3)));
    assert!(matches!(p.metallic, Texture::Checkerboard(_)));
    let got = [
        &p.roughness,
        &p.anisotropic,
        &p.spec_tint,
        &p.sheen,
        &p.sheen_tint,
        &p.flatness,
        &p.clearcoat,
        &p.clearcoat_gloss,
    ]
    .map(|t| t.as_constant().unwrap().x);
    assert_eq!(got, [0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9]);
    let want = 2.0 / (1.0 - (0.08f32 * 0.25).sqrt()) - 1.0;
    assert!((p.eta - want).abs() < 1e-6, "{} vs {want}", p.eta);
    assert_eq!(
        (
            p.main_specular_sampling_rate,
            p.clearcoat_sampling_rate,
            p.diffuse_reflectance_sampling_rate
        ),
        (2.0, 0.5, 3.0)
    );

    // With a transmissive lobe Mitsuba moves η = 1 to 1.001 and specular 0 to 10⁻³.
    let (m, _, _) = model(
        &d,
        r#"<bsdf type="principled"><float name="eta" value="1"/><float name="spec_trans" value="0.5"/></bsdf>"#,
    );
    let BsdfModel::Principled(p) = m else {
        panic!()
    };
    assert_eq!(p.eta, 1.001);
    let (m, _, _) = model(
        &d,
        r#"<bsdf type="principled"><float name="eta" value="1"/></bsdf>"#,
    );
    let BsdfModel::Principled(p) = m else {
        panic!()
    };
    assert_eq!(p.eta, 1.0, "no fix-up without transmission");
    let (m, _, _) = model(
        &d,
        r#"<bsdf type="principled"><float name="specular" value="0"/><float name="spec_trans" value="1"/></bsdf>"#,
    );
    let BsdfModel::Principled(p) = m else {
        panic!()
    };
    let want = 2.0 / (1.0 - (0.08f32 * 1e-3).sqrt()) - 1.0;
    assert!((p.eta - want).abs() < 1e-7 && p.eta > 1.0, "{}", p.eta);

    let (m, _, w) = model(&d, r#"<bsdf type="principledthin"/>"#);
    assert!(only_no_sensor(&w), "{w:?}");
    let BsdfModel::PrincipledThin(t) = m else {
        panic!("{m:?}")
    };
    assert_eq!(t.eta.as_constant(), Some(Rgb::splat(1.5)));
    assert_eq!(t.base_color.as_constant(), Some(Rgb::splat(0.5)));
    assert_eq!(t.roughness.as_constant(), Some(Rgb::splat(0.5)));
    assert_eq!(t.diff_trans.as_constant(), Some(Rgb::ZERO));
    let (m, _, w) = model(
        &d,
        r#"<bsdf type="principledthin">
            <texture name="eta" type="checkerboard"><rgb name="color0" value="1.2"/><rgb name="color1" value="1.6"/></texture>
            <float name="diff_trans" value="1.5"/> <float name="spec_trans" value="0.3"/>
            <float name="flatness" value="0.2"/>
            <float name="specular_reflectance_sampling_rate" value="2"/>
            <float name="specular_transmittance_sampling_rate" value="3"/>
            <float name="diffuse_reflectance_sampling_rate" value="4"/>
            <float name="diffuse_transmittance_sampling_rate" value="5"/>
        </bsdf>"#,
    );
    assert!(only_no_sensor(&w), "{w:?}");
    let BsdfModel::PrincipledThin(t) = m else {
        panic!("{m:?}")
    };
    assert!(matches!(t.eta, Texture::Checkerboard(_)));
    assert_eq!(t.diff_trans.as_constant(), Some(Rgb::splat(1.5)));
    assert_eq!(t.spec_trans.as_constant(), Some(Rgb::splat(0.3)));
    assert_eq!(t.flatness.as_constant(), Some(Rgb::splat(0.2)));
    assert_eq!(
        (
            t.specular_reflectance_sampling_rate,
            t.specular_transmittance_sampling_rate,
            t.diffuse_reflectance_sampling_rate,
            t.diffuse_transmittance_sampling_rate
        ),
        (2.0, 3.0, 4.0, 5.0)
    );
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn bad_principled_parameters_are_errors_with_file_and_line() {
    let d = dir("principled-errors");
    let file = d.join("scene.xml").display().to_string();
    let cases: &[(&str, &str, &str)] = &[
        (
            "<bsdf type=\"principled\">\n<float name=\"specular\" value=\"0.5\"/>\n<float name=\"eta\" value=\"1.4\"/></bsdf>",
            ":5:",
            "either 'eta' or 'specular'",
        ),
        (
            "<bsdf type=\"principled\">\n<float name=\"metallic\" value=\"1.5\"/></bsdf>",
            ":4:",
            "'metallic' of principled must be in [0, 1]",
        ),
        (
            "<bsdf type=\"principled\">\n<rgb name=\"base_color\" value=\"0.5, -0.1, 0.2\"/></bsdf>",
            ":4:",
            "'base_color'",
        ),
        (
            "<bsdf type=\"principled\">\n<float name=\"eta\" value=\"-1\"/></bsdf>",
            ":4:",
            "'eta' must be",
        ),
        (
            "<bsdf type=\"principled\">\n<float name=\"specular\" value=\"20\"/></bsdf>",
            ":4:",
            "'specular' must be",
        ),
        (
            "<bsdf type=\"principled\">\n<float name=\"clearcoat_sampling_rate\" value=\"-1\"/></bsdf>",
            ":4:",
            "clearcoat_sampling_rate",
        ),
        (
            "<bsdf type=\"principled\">\n<texture name=\"eta\" type=\"checkerboard\"/></bsdf>",
            ":4:",
            "cannot contain a texture",
        ),
        (
            "<bsdf type=\"principled\">\n<float name=\"alpha\" value=\"0.1\"/></bsdf>",
            ":4:",
            "alpha",
        ),
        (
            "<bsdf type=\"principledthin\">\n<float name=\"diff_trans\" value=\"2.5\"/></bsdf>",
            ":4:",
            "'diff_trans' of principledthin must be in [0, 2]",
        ),
        (
            "<bsdf type=\"principledthin\">\n<float name=\"eta\" value=\"0\"/></bsdf>",
            ":4:",
            "'eta' must be",
        ),
        (
            "<bsdf type=\"principledthin\">\n<float name=\"clearcoat\" value=\"0.5\"/></bsdf>",
            ":4:",
            "clearcoat",
        ),
    ];
    for (bsdf, line, what) in cases {
        let e = error(&d, bsdf);
        assert!(
            e.starts_with(&format!("{file}{line}")) && e.contains(what),
            "{bsdf}: {e}"
        );
    }
    std::fs::remove_dir_all(&d).ok();
}
