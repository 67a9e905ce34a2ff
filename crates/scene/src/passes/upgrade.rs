//! Version handling: reads the `version` attribute of a file's `<scene>` and upgrades files
//! written for older Mitsuba versions to the 3.x vocabulary. Like Mitsuba 3, files older than
//! 2.0 have their camelCase property names (`toWorld`, `intIOR`, `sampleCount`) rewritten to
//! snake_case (`to_world`, `int_ior`, `sample_count`). Plugin renames of 0.5 files (`ldrfilm`,
//! `sobol`, …) belong here too when they are supported.

use crate::error::{LoadError, Result};
use crate::ir::Element;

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

/// Mitsuba's camelCase → snake_case rule: an underscore at each lower-to-upper boundary, then
/// lower case (`intIOR` → `int_ior`).
pub fn snake_case(name: &str) -> String {
    let mut out = String::with_capacity(name.len() + 4);
    let mut prev_lower = false;
    for c in name.chars() {
        if c.is_ascii_uppercase() && prev_lower {
            out.push('_');
        }
        prev_lower = c.is_ascii_lowercase() || c.is_ascii_digit();
        out.push(c.to_ascii_lowercase());
    }
    out
}

/// Upgrades a tree written for `version` in place.
pub fn run(root: &mut Element, version: Version) {
    if version < Version(2, 0, 0) {
        rename_properties(root);
    }
}

fn rename_properties(e: &mut Element) {
    for a in &mut e.attrs {
        if a.name == "name" {
            a.value = snake_case(&a.value);
        }
    }
    for c in &mut e.children {
        rename_properties(c);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn camel_to_snake() {
        assert_eq!(snake_case("toWorld"), "to_world");
        assert_eq!(snake_case("intIOR"), "int_ior");
        assert_eq!(snake_case("sampleCount"), "sample_count");
        assert_eq!(snake_case("max_depth"), "max_depth");
    }
}
