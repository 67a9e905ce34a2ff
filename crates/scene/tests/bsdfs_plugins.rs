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
