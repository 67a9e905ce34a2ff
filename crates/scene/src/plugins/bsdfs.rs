//! BSDF plugins with Mitsuba 3's parameter names and defaults: `diffuse`, `twosided` (one BSDF,
//! or a front and a back BSDF), `conductor`, `roughconductor`, `dielectric`, `thindielectric`,
//! `roughdielectric`, `plastic`, `roughplastic`, `principled`, `principledthin`, `mask`,
//! `blendbsdf`, `null` (light passes through unchanged), `bumpmap` and `normalmap` (a frame
//! perturbation, [`render::bsdf::perturb`]; at the top of a shape's BSDF or inside a one-BSDF
//! `twosided`), `ward` (Ward 1992; not a Mitsuba 3 plugin:
//! `alpha_u`, `alpha_v`, `diffuse_reflectance`, `specular_reflectance`) and Mitsuba 0.5's
//! `roughdiffuse` (mapped to `diffuse` with a warning: Mitsuba 3 has no Oren–Nayar model and the
//! references were rendered with `diffuse`).
//!
//! Colour parameters accept a nested or referenced `<texture>` named after the parameter, as
//! Mitsuba does ([`super::textures`]); giving both a value and a texture is an error. Any other
//! child is rejected with its location.

use glam::DVec3;
use render::bsdf::{
    Blend, Bsdf, BsdfModel, Conductor, Dielectric, Diffuse, Mask, MicrofacetDistribution,
    Perturbation, Perturbed, Plastic, Principled, PrincipledThin, RoughConductor, RoughDielectric,
    RoughPlastic, ThinDielectric, TwoSided, Ward,
};
use render::texture::Texture;

use super::Builder;
use super::materials;
use super::textures;
use crate::error::{LoadError, Result};
use crate::graph::{Kind, Object};
use crate::properties::{Props, Value};

/// The BSDF of shapes that name none: diffuse with reflectance 0.5.
pub fn default_bsdf() -> Bsdf {
    Bsdf::new(BsdfModel::Diffuse(Diffuse {
        reflectance: Texture::from(glam::Vec3::splat(0.5)),
    }))
}

/// The BSDF of emitters that name none: all-absorbing (Mitsuba 3's `shape.cpp` and 0.6's
/// `Shape::configure` both give them a black diffuse one; measured with the 3.9.1 wheel: an
/// area light of radiance 0.001 under a constant environment of 1 renders 0.001).
pub fn absorbing_bsdf() -> Bsdf {
    Bsdf::new(BsdfModel::Diffuse(Diffuse {
        reflectance: Texture::from(glam::Vec3::ZERO),
    }))
}

/// Which children object `i` may have besides the textures named in `textures`.
pub(super) struct Children {
    /// Nested BSDF object indices, in document order.
    bsdfs: Vec<usize>,
}

/// Checks the children of `i`: textures must be named after one of `texture_params`, BSDFs are
/// allowed only when `max_bsdfs > 0`; anything else is rejected at its location.
pub(super) fn children(
    b: &Builder,
    i: usize,
    texture_params: &[&str],
    max_bsdfs: usize,
) -> Result<Children> {
    let o = b.object(i)?;
    let mut bsdfs = Vec::new();
    for (c, ci, co) in b.children(i)? {
        let ok = match co.kind {
            Kind::Texture => c
                .name
                .as_deref()
                .is_some_and(|n| texture_params.contains(&n)),
            Kind::Bsdf => {
                bsdfs.push(ci);
                bsdfs.len() <= max_bsdfs
            }
            _ => false,
        };
        if !ok {
            return Err(b.reject_child(o, c, co));
        }
    }
    Ok(Children { bsdfs })
}

/// Parameter `name` of object `i` as a texture: the child texture of that name, else the
/// property (`<rgb>`, `<spectrum>` or `<float>`), else `default`.
pub(super) fn texture(b: &mut Builder, i: usize, name: &str, default: DVec3) -> Result<Texture> {
    let o = b.object(i)?;
    let child = b
        .children(i)?
        .into_iter()
        .find(|(c, _, co)| co.kind == Kind::Texture && c.name.as_deref() == Some(name));
    match child {
        Some((c, ci, _)) => {
            if let Some(q) = o.props.get(name) {
                let loc = c.loc(b.graph).unwrap_or(&q.loc).clone();
                return Err(LoadError::new(
                    &loc,
                    format!(
                        "'{name}' is given both as a value (at {}) and as a texture",
                        q.loc
                    ),
                ));
            }
            textures::build(b, ci)
        }
        None => Ok(Texture::from(o.props.rgb(name, default)?.as_vec3())),
    }
}

/// Builds BSDF object `i`.
pub fn build(b: &mut Builder, i: usize) -> Result<Bsdf> {
    let o = b.object(i)?;
    let p = &o.props;
    let model = match o.plugin.as_str() {
        "twosided" => return twosided(b, i),
        "mask" => {
            let ch = children(b, i, &["opacity"], 1)?;
            let [nested] = ch.bsdfs[..] else {
                return Err(LoadError::new(&o.loc, "mask needs a nested BSDF"));
            };
            let opacity = texture(b, i, "opacity", DVec3::splat(0.5))?;
            BsdfModel::Mask(Mask {
                opacity,
                nested: Box::new(unperturbed(b, i, nested)?),
            })
        }
        "blendbsdf" => {
            let ch = children(b, i, &["weight"], 2)?;
            let [first, second] = ch.bsdfs[..] else {
                return Err(LoadError::new(
                    &o.loc,
                    "blendbsdf needs exactly two nested BSDFs",
                ));
            };
            let weight = texture(b, i, "weight", DVec3::splat(0.5))?;
            BsdfModel::Blend(Blend {
                weight,
                a: Box::new(unperturbed(b, i, first)?),
                b: Box::new(unperturbed(b, i, second)?),
            })
        }
        "bumpmap" | "normalmap" => return perturbed(b, i),
        "null" => {
            children(b, i, &[], 0)?;
            BsdfModel::Null
        }
        "diffuse" | "roughdiffuse" => {
            children(b, i, &["reflectance"], 0)?;
            if o.plugin == "roughdiffuse" {
                for n in ["alpha", "use_fast_approx", "distribution"] {
                    let _ = p.get(n);
                }
                b.warn(&o.loc, "roughdiffuse (Oren–Nayar) is not supported; using diffuse, as Mitsuba 3 would need");
            }
            BsdfModel::Diffuse(Diffuse {
                reflectance: texture(b, i, "reflectance", DVec3::splat(0.5))?,
            })
        }
        "conductor" => {
            children(b, i, &["specular_reflectance"], 0)?;
            let (eta, k) = conductor_ior(o)?;
            BsdfModel::Conductor(Conductor {
                eta,
                k,
                specular_reflectance: texture(b, i, "specular_reflectance", DVec3::ONE)?,
            })
        }
        "roughconductor" => {
            children(
                b,
                i,
                &["specular_reflectance", "alpha", "alpha_u", "alpha_v"],
                0,
            )?;
            let (eta, k) = conductor_ior(o)?;
            let (alpha_u, alpha_v) = alpha_textures(b, i)?;
            BsdfModel::RoughConductor(RoughConductor {
                distribution: distribution(p, o)?,
                alpha_u,
                alpha_v,
                eta,
                k,
                specular_reflectance: texture(b, i, "specular_reflectance", DVec3::ONE)?,
                sample_visible: p.boolean("sample_visible", true)?,
            })
        }
        "dielectric" | "thindielectric" | "roughdielectric" => {
            let params: &[&str] = if o.plugin == "roughdielectric" {
                &[
                    "specular_reflectance",
                    "specular_transmittance",
                    "alpha",
                    "alpha_u",
                    "alpha_v",
                ]
            } else {
                &["specular_reflectance", "specular_transmittance"]
            };
            children(b, i, params, 0)?;
            let eta = ior_ratio(o, "bk7")?;
            let r = texture(b, i, "specular_reflectance", DVec3::ONE)?;
            let t = texture(b, i, "specular_transmittance", DVec3::ONE)?;
            match o.plugin.as_str() {
                "dielectric" => BsdfModel::Dielectric(Dielectric {
                    eta,
                    specular_reflectance: r,
                    specular_transmittance: t,
                }),
                "thindielectric" => BsdfModel::ThinDielectric(ThinDielectric {
                    eta,
                    specular_reflectance: r,
                    specular_transmittance: t,
                }),
                _ => {
                    let (au, av) = alpha_textures(b, i)?;
                    BsdfModel::RoughDielectric(RoughDielectric::new(
                        distribution(p, o)?,
                        au,
                        av,
                        p.boolean("sample_visible", true)?,
                        eta,
                        r,
                        t,
                    ))
                }
            }
        }
        "plastic" | "roughplastic" => {
            children(b, i, &["diffuse_reflectance", "specular_reflectance"], 0)?;
            let eta = ior_ratio(o, "polypropylene")?;
            if eta == 1.0 {
                return Err(LoadError::new(
                    &o.loc,
                    "the interior and exterior indices of refraction must differ",
                ));
            }
            let nonlinear = p.boolean("nonlinear", false)?;
            let d = texture(b, i, "diffuse_reflectance", DVec3::splat(0.5))?;
            let s = texture(b, i, "specular_reflectance", DVec3::ONE)?;
            if o.plugin == "plastic" {
                BsdfModel::Plastic(Plastic::new(eta, d, s, nonlinear))
            } else {
                let (au, av) = alphas(b, i)?;
                if au != av {
                    return Err(LoadError::new(
                        &o.loc,
                        "roughplastic does not support anisotropic roughness (as in Mitsuba 3)",
                    ));
                }
                BsdfModel::RoughPlastic(RoughPlastic::new(
                    distribution(p, o)?,
                    au,
                    p.boolean("sample_visible", true)?,
                    eta,
                    d,
                    s,
                    nonlinear,
                ))
            }
        }
        "principled" => principled(b, i)?,
        "principledthin" => principled_thin(b, i)?,
        "ward" => {
            children(b, i, &["diffuse_reflectance", "specular_reflectance"], 0)?;
            let (alpha_u, alpha_v) = alphas(b, i)?;
            BsdfModel::Ward(Ward {
                alpha_u,
                alpha_v,
                diffuse_reflectance: texture(b, i, "diffuse_reflectance", DVec3::splat(0.5))?,
                specular_reflectance: texture(b, i, "specular_reflectance", DVec3::splat(0.2))?,
            })
        }
        other => {
            return Err(LoadError::new(
                &o.loc,
                format!("unsupported bsdf plugin '{other}'"),
            ));
        }
    };
    Ok(Bsdf::new(model))
}

/// The texture parameters of `principled`, with Mitsuba's defaults and the upper end of the
/// documented range (all start at 0).
const PRINCIPLED_PARAMS: &[(&str, f64, f64)] = &[
    ("base_color", 0.5, f64::INFINITY),
    ("roughness", 0.5, 1.0),
    ("anisotropic", 0.0, 1.0),
    ("metallic", 0.0, 1.0),
    ("spec_trans", 0.0, 1.0),
    ("spec_tint", 0.0, 1.0),
    ("sheen", 0.0, 1.0),
    ("sheen_tint", 0.0, 1.0),
    ("flatness", 0.0, 1.0),
    ("clearcoat", 0.0, 1.0),
    ("clearcoat_gloss", 0.0, 1.0),
];

/// The texture parameters of `principledthin` (`eta` is an unbounded texture there, checked
/// apart).
const PRINCIPLED_THIN_PARAMS: &[(&str, f64, f64)] = &[
    ("base_color", 0.5, f64::INFINITY),
    ("roughness", 0.5, 1.0),
    ("anisotropic", 0.0, 1.0),
    ("spec_trans", 0.0, 1.0),
    ("spec_tint", 0.0, 1.0),
    ("sheen", 0.0, 1.0),
    ("sheen_tint", 0.0, 1.0),
    ("flatness", 0.0, 1.0),
    ("diff_trans", 0.0, 2.0),
];

/// The textures of `params` of object `i`, a constant one checked to lie in [0, hi].
fn ranged_textures(b: &mut Builder, i: usize, params: &[(&str, f64, f64)]) -> Result<Vec<Texture>> {
    let mut out = Vec::with_capacity(params.len());
    for &(name, default, hi) in params {
        let t = texture(b, i, name, DVec3::splat(default))?;
        if let Some(c) = t.as_constant()
            && !(c.is_finite() && c.min_element() >= 0.0 && c.max_element() as f64 <= hi)
        {
            let o = b.object(i)?;
            let loc = o.props.get(name).map(|q| &q.loc).unwrap_or(&o.loc);
            let range = if hi.is_finite() {
                format!("in [0, {hi}]")
            } else {
                "finite and ≥ 0".to_string()
            };
            return Err(LoadError::new(
                loc,
                format!("'{name}' of {} must be {range}", o.plugin),
            ));
        }
        out.push(t);
    }
    Ok(out)
}

/// A sampling rate: a finite float ≥ 0 (default 1).
fn sampling_rate(o: &Object, name: &str) -> Result<f32> {
    let v = o.props.float(name, 1.0)?;
    if !(v >= 0.0 && v.is_finite()) {
        let loc = o.props.get(name).map(|q| &q.loc).unwrap_or(&o.loc);
        return Err(LoadError::new(
            loc,
            format!("'{name}' must be a finite value ≥ 0"),
        ));
    }
    Ok(v as f32)
}

/// `principled`: Mitsuba 3's parameters and defaults. `eta` and `specular` are alternatives
/// (η = 2/(1 − √(0.08·specular)) − 1, default specular 0.5); with a transmissive lobe Mitsuba
/// moves η = 1 to 1.001 and specular = 0 to 10⁻³, and so does this.
fn principled(b: &mut Builder, i: usize) -> Result<BsdfModel> {
    let names: Vec<&str> = PRINCIPLED_PARAMS.iter().map(|p| p.0).collect();
    children(b, i, &names, 0)?;
    let t = ranged_textures(b, i, PRINCIPLED_PARAMS)?;
    let [
        base_color,
        roughness,
        anisotropic,
        metallic,
        spec_trans,
        spec_tint,
        sheen,
        sheen_tint,
        flatness,
        clearcoat,
        clearcoat_gloss,
    ] = <[Texture; 11]>::try_from(t).expect("one texture per parameter");
    let o = b.object(i)?;
    let p = &o.props;
    let has_spec_trans = spec_trans.as_constant() != Some(glam::Vec3::ZERO);
    let eta = match (p.get("eta"), p.get("specular")) {
        (Some(e), Some(_)) => {
            return Err(LoadError::new(
                &e.loc,
                "principled takes either 'eta' or 'specular', not both",
            ));
        }
        (Some(e), None) => {
            let eta = p.float("eta", 1.5)? as f32;
            if !(eta > 0.0 && eta.is_finite()) {
                return Err(LoadError::new(&e.loc, "'eta' must be a finite value > 0"));
            }
            if has_spec_trans && eta == 1.0 {
                1.001
            } else {
                eta
            }
        }
        (None, q) => {
            let mut specular = p.float("specular", 0.5)? as f32;
            // η is finite and ≥ 1 for specular in [0, 12.5).
            if !(0.0..12.5).contains(&specular) {
                let loc = q.map(|q| &q.loc).unwrap_or(&o.loc);
                return Err(LoadError::new(loc, "'specular' must be in [0, 12.5)"));
            }
            if has_spec_trans && specular == 0.0 {
                specular = 1e-3;
            }
            render::bsdf::principled::eta_from_specular(specular)
        }
    };
    Ok(BsdfModel::Principled(Box::new(Principled {
        base_color,
        roughness,
        anisotropic,
        metallic,
        spec_trans,
        spec_tint,
        sheen,
        sheen_tint,
        flatness,
        clearcoat,
        clearcoat_gloss,
        eta,
        main_specular_sampling_rate: sampling_rate(o, "main_specular_sampling_rate")?,
        clearcoat_sampling_rate: sampling_rate(o, "clearcoat_sampling_rate")?,
        diffuse_reflectance_sampling_rate: sampling_rate(o, "diffuse_reflectance_sampling_rate")?,
    })))
}

/// `principledthin`: Mitsuba 3's parameters and defaults; `eta` (default 1.5) is a texture.
fn principled_thin(b: &mut Builder, i: usize) -> Result<BsdfModel> {
    let mut names: Vec<&str> = PRINCIPLED_THIN_PARAMS.iter().map(|p| p.0).collect();
    names.push("eta");
    children(b, i, &names, 0)?;
    let t = ranged_textures(b, i, PRINCIPLED_THIN_PARAMS)?;
    let [
        base_color,
        roughness,
        anisotropic,
        spec_trans,
        spec_tint,
        sheen,
        sheen_tint,
        flatness,
        diff_trans,
    ] = <[Texture; 9]>::try_from(t).expect("one texture per parameter");
    let eta = texture(b, i, "eta", DVec3::splat(1.5))?;
    let o = b.object(i)?;
    if let Some(c) = eta.as_constant()
        && !(c.is_finite() && c.min_element() > 0.0)
    {
        let loc = o.props.get("eta").map(|q| &q.loc).unwrap_or(&o.loc);
        return Err(LoadError::new(loc, "'eta' must be a finite value > 0"));
    }
    Ok(BsdfModel::PrincipledThin(Box::new(PrincipledThin {
        base_color,
        roughness,
        anisotropic,
        spec_trans,
        spec_tint,
        sheen,
        sheen_tint,
        flatness,
        diff_trans,
        eta,
        specular_reflectance_sampling_rate: sampling_rate(o, "specular_reflectance_sampling_rate")?,
        specular_transmittance_sampling_rate: sampling_rate(
            o,
            "specular_transmittance_sampling_rate",
        )?,
        diffuse_reflectance_sampling_rate: sampling_rate(o, "diffuse_reflectance_sampling_rate")?,
        diffuse_transmittance_sampling_rate: sampling_rate(
            o,
            "diffuse_transmittance_sampling_rate",
        )?,
    })))
}

/// Whether a `bumpmap` or `normalmap` sits anywhere in `bsdf`.
fn has_perturbation(bsdf: &Bsdf) -> bool {
    match &bsdf.model {
        BsdfModel::Perturbed(_) => true,
        BsdfModel::Mask(m) => has_perturbation(&m.nested),
        BsdfModel::Blend(bl) => has_perturbation(&bl.a) || has_perturbation(&bl.b),
        BsdfModel::TwoSided(t) => has_perturbation(&t.front) || has_perturbation(&t.back),
        _ => false,
    }
}

/// Nested BSDF `ci` of object `i`, which must not contain a frame perturbation: the perturbed
/// frame belongs to the surface point ([`render::bsdf::perturb`]), so one BSDF of a mixture or of
/// a two-BSDF `twosided` cannot have its own.
fn unperturbed(b: &mut Builder, i: usize, ci: usize) -> Result<Bsdf> {
    let bsdf = b.bsdf_model(ci)?;
    if has_perturbation(&bsdf) {
        let (o, c) = (b.object(i)?, b.object(ci)?);
        return Err(LoadError::new(
            &c.loc,
            format!(
                "{} inside {} is not supported: a bumpmap or normalmap must be the shape's BSDF \
                 or the one BSDF of a twosided",
                c.describe(),
                o.describe()
            ),
        ));
    }
    Ok(bsdf)
}

/// `bumpmap` (one nested texture of any name, Mitsuba's "arbitrary", and `scale`, default 1) and
/// `normalmap` (the texture `normalmap`), each with one nested BSDF and Mitsuba 3's
/// `flip_invalid_normals` and `use_shadowing_function` (both default true).
fn perturbed(b: &mut Builder, i: usize) -> Result<Bsdf> {
    let o = b.object(i)?;
    let bump = o.plugin == "bumpmap";
    let mut nested = None;
    let mut tex = None;
    for (c, ci, co) in b.children(i)? {
        match co.kind {
            Kind::Bsdf if nested.is_none() => nested = Some(ci),
            Kind::Bsdf => {
                return Err(LoadError::new(
                    &co.loc,
                    format!("{} takes one nested BSDF; this is a second", o.plugin),
                ));
            }
            Kind::Texture if bump && tex.is_none() => tex = Some(ci),
            Kind::Texture if bump => {
                return Err(LoadError::new(
                    &co.loc,
                    "bumpmap takes one height texture; this is a second",
                ));
            }
            Kind::Texture if c.name.as_deref() == Some("normalmap") => {}
            _ => return Err(b.reject_child(o, c, co)),
        }
    }
    let Some(nested) = nested else {
        return Err(LoadError::new(
            &o.loc,
            format!("{} needs a nested BSDF", o.plugin),
        ));
    };
    let p = &o.props;
    let flip_invalid_normals = p.boolean("flip_invalid_normals", true)?;
    let use_shadowing_function = p.boolean("use_shadowing_function", true)?;
    let perturbation = if bump {
        let scale = p.float("scale", 1.0)?;
        if !scale.is_finite() {
            let loc = p.get("scale").map_or(&o.loc, |q| &q.loc);
            return Err(LoadError::new(loc, "bumpmap: scale must be finite"));
        }
        let Some(ti) = tex else {
            return Err(LoadError::new(
                &o.loc,
                "bumpmap needs a nested height texture",
            ));
        };
        Perturbation::Bump {
            height: textures::build(b, ti)?,
            scale: scale as f32,
        }
    } else {
        if !p.has("normalmap")
            && !b.children(i)?.iter().any(|(c, _, co)| {
                co.kind == Kind::Texture && c.name.as_deref() == Some("normalmap")
            })
        {
            return Err(LoadError::new(
                &o.loc,
                "normalmap needs a texture named 'normalmap'",
            ));
        }
        let normals = texture(b, i, "normalmap", DVec3::new(0.5, 0.5, 1.0))?;
        if let Texture::Bitmap(bm) = &normals
            && bm.image.channels() != 3
        {
            // Mitsuba's `eval_3` refuses a monochrome bitmap too.
            return Err(LoadError::new(
                &o.loc,
                "normalmap: the 'normalmap' texture must be an RGB image (this one has one channel)",
            ));
        }
        Perturbation::NormalMap { normals }
    };
    let nested_bsdf = b.bsdf_model(nested)?;
    if has_perturbation(&nested_bsdf) {
        let c = b.object(nested)?;
        return Err(LoadError::new(
            &c.loc,
            format!(
                "{} inside {} is not supported: one bumpmap or normalmap per surface",
                c.describe(),
                o.describe()
            ),
        ));
    }
    Ok(Bsdf::new(BsdfModel::Perturbed(Perturbed {
        perturbation,
        flip_invalid_normals,
        use_shadowing_function,
        two_sided: false,
        nested: Box::new(nested_bsdf),
    })))
}

/// `twosided`: one nested BSDF used on both sides, or a front and a back BSDF.
fn twosided(b: &mut Builder, i: usize) -> Result<Bsdf> {
    let o = b.object(i)?;
    let ch = children(b, i, &[], 2)?;
    match ch.bsdfs[..] {
        [ci] => {
            let mut bsdf = b.bsdf_model(ci)?;
            if let BsdfModel::Perturbed(p) = &mut bsdf.model {
                // Mirrored in the unperturbed frame, before the perturbation (Mitsuba's order).
                if p.two_sided {
                    b.warn(&o.loc, "twosided of a twosided BSDF");
                }
                p.two_sided = true;
                return Ok(bsdf);
            }
            if bsdf.two_sided {
                b.warn(&o.loc, "twosided of a twosided BSDF");
            }
            bsdf.two_sided = true;
            Ok(bsdf)
        }
        [front, back] => Ok(Bsdf::new(BsdfModel::TwoSided(TwoSided {
            front: Box::new(unperturbed(b, i, front)?),
            back: Box::new(unperturbed(b, i, back)?),
        }))),
        _ => Err(LoadError::new(&o.loc, "twosided needs a nested BSDF")),
    }
}

/// `material`, or `eta` and `k` (Mitsuba: giving both is an error; the default `none` is a
/// perfect mirror, eta 0 and k 1).
fn conductor_ior(o: &Object) -> Result<(glam::Vec3, glam::Vec3)> {
    let p = &o.props;
    let material = p.string("material")?;
    let has_eta = p.has("eta") || p.has("k");
    let (eta, k) = match material {
        Some(m) if m != "none" => {
            if has_eta {
                let loc = p
                    .get("eta")
                    .or_else(|| p.get("k"))
                    .map(|q| &q.loc)
                    .unwrap_or(&o.loc);
                return Err(LoadError::new(
                    loc,
                    "specify either 'eta' and 'k' or 'material', not both",
                ));
            }
            materials::lookup_conductor(m).ok_or_else(|| {
                let loc = p.get("material").map(|q| &q.loc).unwrap_or(&o.loc);
                LoadError::new(
                    loc,
                    format!(
                        "unknown conductor material '{m}' (known: {})",
                        materials::conductor_names()
                    ),
                )
            })?
        }
        _ => (p.rgb("eta", DVec3::ZERO)?, p.rgb("k", DVec3::ONE)?),
    };
    Ok((eta.as_vec3(), k.as_vec3()))
}

/// `alpha`, or both `alpha_u` and `alpha_v` (default 0.1), each a float or a nested texture.
/// Constant roughness must be finite and ≥ 0; a texture is looked up as a scalar.
fn alpha_textures(b: &mut Builder, i: usize) -> Result<(Texture, Texture)> {
    let o = b.object(i)?;
    let named = |n: &str| -> Result<bool> {
        Ok(o.props.has(n)
            || b.children(i)?
                .iter()
                .any(|(c, _, co)| co.kind == Kind::Texture && c.name.as_deref() == Some(n)))
    };
    let (has_a, has_u, has_v) = (named("alpha")?, named("alpha_u")?, named("alpha_v")?);
    let (u, v) = if has_u || has_v {
        if has_a {
            let loc = o.props.get("alpha").map(|q| &q.loc).unwrap_or(&o.loc);
            return Err(LoadError::new(
                loc,
                "specify either 'alpha' or 'alpha_u'/'alpha_v', not both",
            ));
        }
        if !(has_u && has_v) {
            return Err(LoadError::new(
                &o.loc,
                "both 'alpha_u' and 'alpha_v' must be specified",
            ));
        }
        let u = texture(b, i, "alpha_u", DVec3::splat(0.1))?;
        let v = texture(b, i, "alpha_v", DVec3::splat(0.1))?;
        (u, v)
    } else {
        let a = texture(b, i, "alpha", DVec3::splat(0.1))?;
        (a.clone(), a)
    };
    let o = b.object(i)?;
    for t in [&u, &v] {
        if let Some(c) = t.as_constant()
            && !(c.min_element() >= 0.0 && c.is_finite())
        {
            let loc = ["alpha", "alpha_u", "alpha_v"]
                .iter()
                .find_map(|n| o.props.get(n))
                .map(|q| &q.loc)
                .unwrap_or(&o.loc);
            return Err(LoadError::new(loc, "roughness must be a finite value ≥ 0"));
        }
    }
    Ok((u, v))
}

/// The constant roughnesses of object `i` (for models whose roughness Mitsuba 3 keeps scalar).
fn alphas(b: &mut Builder, i: usize) -> Result<(f32, f32)> {
    let (u, v) = alpha_textures(b, i)?;
    match (u.as_constant(), v.as_constant()) {
        (Some(u), Some(v)) => Ok((u.x, v.x)),
        _ => {
            let o = b.object(i)?;
            Err(LoadError::new(
                &o.loc,
                format!(
                    "'{}' does not accept a texture for its roughness (as in Mitsuba 3)",
                    o.plugin
                ),
            ))
        }
    }
}

fn distribution(p: &Props, o: &Object) -> Result<MicrofacetDistribution> {
    match p.string("distribution")? {
        None | Some("beckmann") => Ok(MicrofacetDistribution::Beckmann),
        Some("ggx") => Ok(MicrofacetDistribution::Ggx),
        Some(other) => {
            let loc = p.get("distribution").map(|q| &q.loc).unwrap_or(&o.loc);
            Err(LoadError::new(
                loc,
                format!("unknown microfacet distribution '{other}' (expected beckmann or ggx)"),
            ))
        }
    }
}

/// int_ior / ext_ior (defaults: `int_default` and air), both positive.
fn ior_ratio(o: &Object, int_default: &str) -> Result<f32> {
    let p = &o.props;
    let int_ior = ior(p, "int_ior", int_default)?;
    let ext_ior = ior(p, "ext_ior", "air")?;
    if !(int_ior > 0.0 && ext_ior > 0.0 && int_ior.is_finite() && ext_ior.is_finite()) {
        let loc = p
            .get("int_ior")
            .or_else(|| p.get("ext_ior"))
            .map(|q| &q.loc)
            .unwrap_or(&o.loc);
        return Err(LoadError::new(
            loc,
            "the interior and exterior indices of refraction must be positive",
        ));
    }
    Ok((int_ior / ext_ior) as f32)
}

/// An IOR given as a number or a material name.
fn ior(p: &Props, name: &str, default: &str) -> Result<f64> {
    let Some(q) = p.get(name) else {
        return Ok(materials::lookup_ior(default).unwrap_or(1.0));
    };
    match &q.value {
        Value::String(s) => materials::lookup_ior(s).ok_or_else(|| {
            LoadError::new(
                &q.loc,
                format!(
                    "unknown IOR material '{s}' (known: {})",
                    materials::ior_names()
                ),
            )
        }),
        _ => p.float(name, 1.0),
    }
}
