//! Loading of `bumpmap` and `normalmap` (Mitsuba 3's names and defaults): the perturbation and
//! its nested BSDF reach the model, `twosided` goes around or inside, and bad input is a located
//! error.

use render::bsdf::{BsdfModel, Perturbation, Perturbed};
use render::texture::Texture;
use scene::{LoadOptions, load_str};
use std::path::{Path, PathBuf};

fn dir(test: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("manylight-perturb-{test}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    // An 8-bit RGB PNG of (n + 1)/2 codes.
    image::RgbImage::from_raw(
        2,
        2,
        [128, 128, 255, 178, 128, 230, 0, 0, 0, 128, 128, 128].into(),
    )
    .unwrap()
    .save(d.join("n.png"))
    .unwrap();
    // A one-channel (grey) PNG.
    image::GrayImage::from_raw(2, 2, vec![0, 64, 128, 255])
        .unwrap()
        .save(d.join("h.png"))
        .unwrap();
    d
}

fn xml(bsdf: &str) -> String {
    format!("<scene version=\"3.0.0\">\n<shape type=\"rectangle\">\n{bsdf}\n</shape>\n</scene>\n")
}

fn load(d: &Path, bsdf: &str) -> Result<render::scene::SceneDescription, scene::LoadError> {
    load_str(&xml(bsdf), &d.join("scene.xml"), &LoadOptions::default())
}

fn perturbed(d: &Path, bsdf: &str) -> (Perturbed, bool) {
    let desc = load(d, bsdf).unwrap_or_else(|e| panic!("{e}"));
    let w: Vec<&String> = desc
        .warnings
        .iter()
        .filter(|w| !w.contains("no sensor"))
        .collect();
    assert!(w.is_empty(), "{w:#?}");
    let b = &desc.bsdfs[desc.shapes[0].bsdf];
    let BsdfModel::Perturbed(p) = &b.model else {
        panic!("{:?}", b.model)
    };
    (p.clone(), b.two_sided)
}

/// The error of loading `bsdf`, which must start with the file, line and column given.
fn error(d: &Path, bsdf: &str, line_col: &str) -> String {
    let e = load(d, bsdf).expect_err("must fail").to_string();
    let want = format!("{}:{line_col}:", d.join("scene.xml").display());
    assert!(e.starts_with(&want), "{e} (wanted {want})");
    e
}

#[test]
fn bumpmap_reads_its_texture_scale_and_flags() {
    let d = dir("bump");
    let (p, two) = perturbed(
        &d,
        r#"<bsdf type="bumpmap">
<texture name="arbitrary" type="bitmap"><boolean name="raw" value="true"/><string name="filename" value="h.png"/></texture>
<float name="scale" value="0.5"/>
<bsdf type="roughplastic"/>
</bsdf>"#,
    );
    let Perturbation::Bump { height, scale } = &p.perturbation else {
        panic!("{p:?}")
    };
    assert_eq!(*scale, 0.5);
    let Texture::Bitmap(bm) = height else {
        panic!("{height:?}")
    };
    // raw: the grey value 64 is read as 64/255, one channel.
    assert_eq!(bm.image.channels(), 1);
    assert!((bm.image.texel(1, 0).x - 64.0 / 255.0).abs() < 1e-6);
    assert!(p.flip_invalid_normals && p.use_shadowing_function && !p.two_sided && !two);
    assert!(matches!(p.nested.model, BsdfModel::RoughPlastic(_)));
    // Defaults: scale 1; any name (or none) for the texture, as Mitsuba takes the one texture.
    let (p, _) = perturbed(
        &d,
        r#"<bsdf type="bumpmap"><texture type="checkerboard"/><boolean name="flip_invalid_normals" value="false"/><boolean name="use_shadowing_function" value="false"/><bsdf type="twosided"><bsdf type="diffuse"/></bsdf></bsdf>"#,
    );
    assert!(matches!(
        p.perturbation,
        Perturbation::Bump { scale: 1.0, .. }
    ));
    assert!(!p.flip_invalid_normals && !p.use_shadowing_function);
    assert!(p.nested.two_sided && !p.two_sided, "twosided inside");
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn normalmap_reads_its_rgb_texture_and_twosided_goes_around() {
    let d = dir("normal");
    let (p, two) = perturbed(
        &d,
        r#"<bsdf type="twosided"><bsdf type="normalmap">
<texture name="normalmap" type="bitmap"><boolean name="raw" value="true"/><string name="filename" value="n.png"/></texture>
<bsdf type="roughconductor"/>
</bsdf></bsdf>"#,
    );
    let Perturbation::NormalMap { normals } = &p.perturbation else {
        panic!("{p:?}")
    };
    let Texture::Bitmap(bm) = normals else {
        panic!("{normals:?}")
    };
    assert_eq!(bm.image.channels(), 3);
    // raw: 8-bit 128 (written for 0.5) reads 128/255, not its sRGB decoding (≈ 0.216).
    assert!((bm.image.texel(0, 0).x - 128.0 / 255.0).abs() < 1e-6);
    assert!(p.two_sided && !two, "the mirror belongs to the adapter");
    assert!(matches!(p.nested.model, BsdfModel::RoughConductor(_)));
    // Without raw the bitmap is sRGB-decoded, as Mitsuba's bitmap default does.
    let (p, _) = perturbed(
        &d,
        r#"<bsdf type="normalmap"><texture name="normalmap" type="bitmap"><string name="filename" value="n.png"/></texture><bsdf type="diffuse"/></bsdf>"#,
    );
    let Perturbation::NormalMap {
        normals: Texture::Bitmap(bm),
    } = &p.perturbation
    else {
        panic!()
    };
    assert!(
        (bm.image.texel(0, 0).x - 0.2158605).abs() < 1e-4,
        "{:?}",
        bm.image.texel(0, 0)
    );
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn bad_perturbations_are_located_errors() {
    let d = dir("errors");
    let e = error(
        &d,
        r#"<bsdf type="bumpmap"><texture type="checkerboard"/></bsdf>"#,
        "3:1",
    );
    assert!(e.contains("needs a nested BSDF"), "{e}");
    let e = error(
        &d,
        r#"<bsdf type="bumpmap"><bsdf type="diffuse"/></bsdf>"#,
        "3:1",
    );
    assert!(e.contains("height texture"), "{e}");
    let e = error(
        &d,
        "<bsdf type=\"bumpmap\"><texture type=\"checkerboard\"/>\n<texture type=\"checkerboard\"/><bsdf type=\"diffuse\"/></bsdf>",
        "4:1",
    );
    assert!(e.contains("second"), "{e}");
    let e = error(
        &d,
        "<bsdf type=\"bumpmap\"><texture type=\"checkerboard\"/><bsdf type=\"diffuse\"/>\n  <bsdf type=\"diffuse\"/></bsdf>",
        "4:3",
    );
    assert!(e.contains("one nested BSDF"), "{e}");
    let e = error(
        &d,
        r#"<bsdf type="bumpmap"><texture type="checkerboard"/><float name="scale" value="big"/><bsdf type="diffuse"/></bsdf>"#,
        "3:72",
    );
    assert!(e.contains("scale") || e.contains("big"), "{e}");
    let e = error(
        &d,
        r#"<bsdf type="normalmap"><bsdf type="diffuse"/></bsdf>"#,
        "3:1",
    );
    assert!(e.contains("'normalmap'"), "{e}");
    let e = error(
        &d,
        r#"<bsdf type="normalmap"><texture name="normalmap" type="bitmap"><boolean name="raw" value="true"/><string name="filename" value="h.png"/></texture><bsdf type="diffuse"/></bsdf>"#,
        "3:1",
    );
    assert!(e.contains("RGB"), "{e}");
    let e = error(
        &d,
        r#"<bsdf type="normalmap"><texture name="bump" type="checkerboard"/><bsdf type="diffuse"/></bsdf>"#,
        "3:24",
    );
    assert!(e.contains("checkerboard"), "{e}");
    // A perturbation inside a mixture, or inside another, is refused where it is written.
    let e = error(
        &d,
        "<bsdf type=\"mask\">\n<bsdf type=\"bumpmap\"><texture type=\"checkerboard\"/><bsdf type=\"diffuse\"/></bsdf></bsdf>",
        "4:1",
    );
    assert!(e.contains("not supported"), "{e}");
    let e = error(
        &d,
        "<bsdf type=\"bumpmap\"><texture type=\"checkerboard\"/>\n<bsdf type=\"normalmap\"><rgb name=\"normalmap\" value=\"0.5 0.5 1\"/><bsdf type=\"diffuse\"/></bsdf></bsdf>",
        "4:1",
    );
    assert!(e.contains("one bumpmap or normalmap per surface"), "{e}");
    std::fs::remove_dir_all(&d).ok();
}
