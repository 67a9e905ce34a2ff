//! BSDF plugins: `diffuse`, `twosided`, `conductor`, `roughconductor`, `dielectric`, with
//! Mitsuba 3's parameter names and defaults.

use glam::DVec3;
use render::bsdf::{
    Bsdf, BsdfModel, Conductor, Dielectric, Diffuse, MicrofacetDistribution, RoughConductor,
};

use super::Builder;
use super::materials;
use crate::error::{LoadError, Result};
use crate::graph::{Kind, Object};
use crate::properties::{Props, Value};

/// The BSDF of shapes that name none: diffuse with reflectance 0.5.
pub fn default_bsdf() -> Bsdf {
    Bsdf::new(BsdfModel::Diffuse(Diffuse {
        reflectance: glam::Vec3::splat(0.5),
    }))
}

/// Builds BSDF object `i`.
pub fn build(b: &mut Builder, i: usize) -> Result<Bsdf> {
    let o = b.object(i)?;
    let p = &o.props;
    if o.plugin == "twosided" {
        return twosided(b, i);
    }
    if let Some((c, _, co)) = b.children(i)?.first() {
        return Err(b.reject_child(o, c, co));
    }
    let model = match o.plugin.as_str() {
        "diffuse" => BsdfModel::Diffuse(Diffuse {
            reflectance: p.rgb("reflectance", DVec3::splat(0.5))?.as_vec3(),
        }),
        "conductor" => {
            let (eta, k) = conductor_ior(o)?;
            BsdfModel::Conductor(Conductor {
                eta,
                k,
                specular_reflectance: p.rgb("specular_reflectance", DVec3::ONE)?.as_vec3(),
            })
        }
        "roughconductor" => {
            let (eta, k) = conductor_ior(o)?;
            let (alpha_u, alpha_v) = alphas(o)?;
            BsdfModel::RoughConductor(RoughConductor {
                distribution: distribution(p, o)?,
                alpha_u,
                alpha_v,
                eta,
                k,
                specular_reflectance: p.rgb("specular_reflectance", DVec3::ONE)?.as_vec3(),
                sample_visible: p.boolean("sample_visible", true)?,
            })
        }
        "dielectric" => {
            let int_ior = ior(p, "int_ior", "bk7")?;
            let ext_ior = ior(p, "ext_ior", "air")?;
            if !(int_ior > 0.0 && ext_ior > 0.0) {
                return Err(LoadError::new(
                    &o.loc,
                    "the interior and exterior indices of refraction must be positive",
                ));
            }
            BsdfModel::Dielectric(Dielectric {
                eta: (int_ior / ext_ior) as f32,
                specular_reflectance: p.rgb("specular_reflectance", DVec3::ONE)?.as_vec3(),
                specular_transmittance: p.rgb("specular_transmittance", DVec3::ONE)?.as_vec3(),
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

/// `twosided`: one nested BSDF used on both sides.
fn twosided(b: &mut Builder, i: usize) -> Result<Bsdf> {
    let o = b.object(i)?;
    let mut inner = Vec::new();
    for (c, ci, co) in b.children(i)? {
        if co.kind != Kind::Bsdf {
            return Err(b.reject_child(o, c, co));
        }
        inner.push((ci, co));
    }
    match inner.as_slice() {
        [(ci, _)] => {
            let mut bsdf = b.bsdf_model(*ci)?;
            bsdf.two_sided = true;
            Ok(bsdf)
        }
        [] => Err(LoadError::new(&o.loc, "twosided needs a nested BSDF")),
        [_, (_, second), ..] => Err(LoadError::new(
            &second.loc,
            "twosided with a different BSDF on each side is not supported",
        )),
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

/// `alpha`, or both `alpha_u` and `alpha_v` (default 0.1).
fn alphas(o: &Object) -> Result<(f32, f32)> {
    let p = &o.props;
    let (u, v) = if p.has("alpha_u") || p.has("alpha_v") {
        if p.has("alpha") {
            let loc = p.get("alpha").map(|q| &q.loc).unwrap_or(&o.loc);
            return Err(LoadError::new(
                loc,
                "specify either 'alpha' or 'alpha_u'/'alpha_v', not both",
            ));
        }
        if !(p.has("alpha_u") && p.has("alpha_v")) {
            return Err(LoadError::new(
                &o.loc,
                "both 'alpha_u' and 'alpha_v' must be specified",
            ));
        }
        (p.float("alpha_u", 0.1)?, p.float("alpha_v", 0.1)?)
    } else {
        let a = p.float("alpha", 0.1)?;
        (a, a)
    };
    if !(u >= 0.0 && v >= 0.0 && u.is_finite() && v.is_finite()) {
        return Err(LoadError::new(
            &o.loc,
            "roughness must be a finite value ≥ 0",
        ));
    }
    Ok((u as f32, v as f32))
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
