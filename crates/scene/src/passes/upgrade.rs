//! Version handling: reads the `version` attribute of a file's `<scene>` and upgrades files
//! written for Mitsuba before 2.0 (0.5, 0.6, …) to the 3.x vocabulary, as Mitsuba 3's
//! `upgrade_tree` (`src/core/xml.cpp`) does:
//!
//! - every `name` attribute (except on `<default>`) goes from camelCase to snake_case by
//!   Mitsuba's exact rule ([`snake_case`]): `toWorld` → `to_world`, `intIOR` → `int_ior`,
//!   `sampleCount` → `sample_count`, `maxDepth` → `max_depth`, `faceNormals` → `face_normals`;
//! - `<lookAt>` becomes `<lookat>`;
//! - an `id` starting with `_` (reserved in 3.x) becomes `ID…__UPGR`, with a warning;
//! - `diffuse_reflectance` directly inside a `diffuse` BSDF becomes `reflectance`;
//! - `uoffset`, `voffset`, `uscale`, `vscale` floats become a `to_uv` transform (a translation
//!   by the offsets, then a scale), appended to the element that held them.
//!
//! And one Mitsuba 3 does not make: a `<rotate>` axis is normalised, as Mitsuba 0.x's
//! `Transform::rotate` normalised it, where Mitsuba 3 uses the axis as written (so
//! `x="1" y="1"` rotates and scales); the files' authors saw 0.x's rigid rotation.
//!
//! One upgrade of our own, where 0.5 files say something Mitsuba 3 cannot express: a
//! conductor's `extEta` (0.5 divided `eta` and `k` by it; Mitsuba 3 has no such parameter and
//! renders as if it were 1) is dropped, silently when it is 1, else with a warning.
//!
//! Plugins of 0.5 that 3.x lacks are accepted where they are built (`ldrfilm` and the `sobol`
//! sampler in [`crate::plugins::sensor`]; `strict_normals` in
//! [`crate::plugins::integrator`]); media are dropped by [`super::media`].

use crate::error::{LoadError, Location, Result, warning};
use crate::ir::{Attr, Element};
use crate::properties::parse_f64;

/// A `major.minor.patch` scene version.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct Version(pub u32, pub u32, pub u32);

/// Parses the root's `version` attribute (required, as in Mitsuba).
pub fn version(root: &Element) -> Result<Version> {
    let a = root.attr("version").ok_or_else(|| {
        LoadError::new(
            &root.loc,
            format!("<{}> is missing its 'version' attribute", root.tag),
        )
    })?;
    let parts: Vec<&str> = a.value.trim().split('.').collect();
    let num = |i: usize| -> Option<u32> {
        match parts.get(i) {
            None => Some(0),
            Some(s) => s.parse().ok(),
        }
    };
    match (parts.len(), num(0), num(1), num(2)) {
        (1..=3, Some(a), Some(b), Some(c)) => Ok(Version(a, b, c)),
        _ => Err(LoadError::new(
            &a.loc,
            format!("invalid version number '{}'", a.value),
        )),
    }
}

/// Mitsuba 3's camelCase → snake_case rule, reproduced exactly: at each ASCII lower-case letter
/// followed by an upper-case one, an underscore is inserted and the run of upper-case letters
/// that follows is lowered; scanning then resumes one character after that run (so `aBcD`
/// becomes `a_bcD`, as in Mitsuba). Digits count as neither case (`rgb2Spec` is unchanged).
pub fn snake_case(name: &str) -> String {
    let mut c: Vec<char> = name.chars().collect();
    let mut i = 0;
    while i + 1 < c.len() {
        if c[i].is_ascii_lowercase() && c[i + 1].is_ascii_uppercase() {
            c.insert(i + 1, '_');
            i += 2;
            while i < c.len() && c[i].is_ascii_uppercase() {
                c[i] = c[i].to_ascii_lowercase();
                i += 1;
            }
        }
        i += 1;
    }
    c.into_iter().collect()
}

/// Upgrades a tree written for `version` in place; warnings go to `warnings`.
pub fn run(root: &mut Element, version: Version, warnings: &mut Vec<String>) -> Result<()> {
    if version < Version(2, 0, 0) {
        upgrade_0x(root, warnings)?;
    }
    Ok(())
}

fn upgrade_0x(e: &mut Element, warnings: &mut Vec<String>) -> Result<()> {
    if e.tag != "default" {
        for a in &mut e.attrs {
            if a.name == "name" {
                a.value = snake_case(&a.value);
            }
        }
    }
    if e.tag == "lookAt" {
        e.tag = "lookat".to_string();
    }
    if e.tag == "rotate" {
        normalise_axis(e)?;
    }
    if let Some(a) = e.attrs.iter_mut().find(|a| a.name == "id")
        && a.value.starts_with('_')
    {
        let new = format!("ID{}__UPGR", a.value);
        warnings.push(warning(
            &a.loc,
            format!("changing identifier '{}' to '{new}' (leading underscores are reserved in Mitsuba 3)", a.value),
        ));
        a.value = new;
    }
    for c in &mut e.children {
        upgrade_0x(c, warnings)?;
    }
    // Renames that look at the (already upgraded) children.
    if e.tag == "bsdf" && e.attr_value("type") == Some("diffuse") {
        for c in &mut e.children {
            if let Some(a) = c.attrs.iter_mut().find(|a| a.name == "name")
                && a.value == "diffuse_reflectance"
            {
                a.value = "reflectance".to_string();
            }
        }
    }
    if e.tag == "bsdf" && matches!(e.attr_value("type"), Some("conductor" | "roughconductor")) {
        drop_ext_eta(e, warnings)?;
    }
    uv_transform(e)
}

/// Rewrites a `<rotate>`'s axis (`x`/`y`/`z` or `value`) as the unit vector along it; a zero
/// axis is left for the transform parser to report.
fn normalise_axis(e: &mut Element) -> Result<()> {
    let axis = crate::properties::parse_xyz(e, 0.0)?;
    let Some(unit) = axis.try_normalize() else {
        return Ok(());
    };
    let Some(loc) = e
        .attrs
        .iter()
        .find(|a| matches!(a.name.as_str(), "x" | "y" | "z" | "value"))
        .map(|a| a.loc.clone())
    else {
        return Ok(());
    };
    e.attrs
        .retain(|a| !matches!(a.name.as_str(), "x" | "y" | "z" | "value"));
    for (name, v) in [("x", unit.x), ("y", unit.y), ("z", unit.z)] {
        e.attrs.push(Attr {
            name: name.to_string(),
            value: format!("{v:?}"),
            loc: loc.clone(),
        });
    }
    Ok(())
}

fn float_child(e: &Element, name: &str) -> Option<usize> {
    e.children
        .iter()
        .position(|c| c.tag == "float" && c.attr_value("name") == Some(name))
}

fn float_value(c: &Element) -> Result<f64> {
    let a = c
        .attr("value")
        .ok_or_else(|| LoadError::new(&c.loc, "<float> is missing its 'value' attribute"))?;
    parse_f64(&a.value, &a.loc, "float value")
}

fn drop_ext_eta(e: &mut Element, warnings: &mut Vec<String>) -> Result<()> {
    let Some(i) = float_child(e, "ext_eta") else {
        return Ok(());
    };
    let c = e.children.remove(i);
    let v = float_value(&c)?;
    if v != 1.0 {
        warnings.push(warning(
            &c.loc,
            format!(
                "ext_eta = {v} is ignored: Mitsuba 3's conductors have no exterior index (Mitsuba 0.5 divided eta and k by it)"
            ),
        ));
    }
    Ok(())
}

/// Folds `uoffset`/`voffset`/`uscale`/`vscale` into a `to_uv` transform, as Mitsuba does.
fn uv_transform(e: &mut Element) -> Result<()> {
    let names = ["uoffset", "voffset", "uscale", "vscale"];
    if !names.iter().any(|n| float_child(e, n).is_some()) {
        return Ok(());
    }
    let mut values = [0.0, 0.0, 1.0, 1.0];
    let mut loc: Option<Location> = None;
    for (k, n) in names.iter().enumerate() {
        if let Some(i) = float_child(e, n) {
            let c = e.children.remove(i);
            values[k] = float_value(&c)?;
            loc.get_or_insert(c.loc);
        }
    }
    let loc = loc.unwrap_or_else(|| e.loc.clone());
    let attr = |name: &str, value: String| Attr {
        name: name.to_string(),
        value,
        loc: loc.clone(),
    };
    let op = |tag: &str, x: f64, y: f64| Element {
        tag: tag.to_string(),
        attrs: vec![attr("x", x.to_string()), attr("y", y.to_string())],
        children: Vec::new(),
        loc: loc.clone(),
    };
    let mut ops = Vec::new();
    if values[0] != 0.0 || values[1] != 0.0 {
        ops.push(op("translate", values[0], values[1]));
    }
    if values[2] != 1.0 || values[3] != 1.0 {
        ops.push(op("scale", values[2], values[3]));
    }
    e.children.push(Element {
        tag: "transform".to_string(),
        attrs: vec![attr("name", "to_uv".to_string())],
        children: ops,
        loc: loc.clone(),
    });
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn camel_to_snake_as_mitsuba() {
        assert_eq!(snake_case("toWorld"), "to_world");
        assert_eq!(snake_case("intIOR"), "int_ior");
        assert_eq!(snake_case("sampleCount"), "sample_count");
        assert_eq!(snake_case("max_depth"), "max_depth");
        assert_eq!(snake_case("diffuseReflectance"), "diffuse_reflectance");
        assert_eq!(snake_case("sigmaS"), "sigma_s");
        assert_eq!(snake_case("uvScaleXY"), "uv_scale_xy");
        // Mitsuba's quirks: no lowering without a boundary, digits are no case, and the
        // character after an upper-case run is not examined.
        assert_eq!(snake_case("Kd"), "Kd");
        assert_eq!(snake_case("rgb2Spec"), "rgb2Spec");
        assert_eq!(snake_case("aBcD"), "a_bcD");
        assert_eq!(snake_case(""), "");
    }
}
