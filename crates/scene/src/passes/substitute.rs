//! `$name` substitution: every attribute of every element (the `type` attribute included) may
//! refer to parameters, which come from `-D name=value` and, for names not given there, from the
//! scene's `<default name=".." value=".."/>` elements. An undefined `$name` is an error naming it.
//!
//! A name is the longest run of ASCII letters, digits and `_` after the `$`, which matches
//! Mitsuba's longest-key-first replacement for every name that is defined.

use crate::error::{LoadError, Location, Result, warning};
use crate::ir::Element;

/// One parameter.
#[derive(Clone, Debug)]
struct Param {
    name: String,
    value: String,
    /// Set by `-D` (reported when unused) rather than by a `<default>`.
    from_define: bool,
    used: bool,
}

/// The parameter table shared by a scene file and the files it includes.
#[derive(Clone, Debug, Default)]
pub struct Params {
    params: Vec<Param>,
}

impl Params {
    /// A table holding the command-line definitions.
    pub fn from_defines(defines: &[(String, String)]) -> Self {
        let mut p = Params::default();
        for (name, value) in defines {
            // A later -D of the same name wins.
            p.params.retain(|q| &q.name != name);
            p.params.push(Param {
                name: name.clone(),
                value: value.clone(),
                from_define: true,
                used: false,
            });
        }
        p
    }

    /// Sets `name` unless it is already defined (what `<default>` does).
    pub fn set_default(&mut self, name: &str, value: &str) {
        if !self.params.iter().any(|p| p.name == name) {
            self.params.push(Param {
                name: name.to_string(),
                value: value.to_string(),
                from_define: false,
                used: false,
            });
        }
    }

    fn lookup(&mut self, name: &str) -> Option<&str> {
        let p = self.params.iter_mut().find(|p| p.name == name)?;
        p.used = true;
        Some(&p.value)
    }

    /// Replaces every `$name` in `text`.
    pub fn substitute(&mut self, text: &str, loc: &Location) -> Result<String> {
        if !text.contains('$') {
            return Ok(text.to_string());
        }
        let mut out = String::with_capacity(text.len());
        let mut rest = text;
        while let Some(i) = rest.find('$') {
            out.push_str(&rest[..i]);
            let after = &rest[i + 1..];
            let len = after
                .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
                .unwrap_or(after.len());
            let name = &after[..len];
            if name.is_empty() {
                return Err(LoadError::new(
                    loc,
                    format!("'$' without a parameter name in \"{text}\""),
                ));
            }
            match self.lookup(name) {
                Some(v) => out.push_str(v),
                None => {
                    return Err(LoadError::new(
                        loc,
                        format!(
                            "undefined parameter '${name}' (define it with -D {name}=... or a <default>)"
                        ),
                    ));
                }
            }
            rest = &after[len..];
        }
        out.push_str(rest);
        Ok(out)
    }

    /// Warnings for `-D` definitions the scene never used.
    pub fn unused_define_warnings(&self, loc: &Location) -> Vec<String> {
        self.params
            .iter()
            .filter(|p| p.from_define && !p.used)
            .map(|p| {
                warning(
                    loc,
                    format!("unused parameter '{}' = '{}'", p.name, p.value),
                )
            })
            .collect()
    }
}

/// Takes the `<default>` elements off the top level of `root` into `params` (their attributes
/// substituted first), then substitutes every attribute left in the tree.
pub fn run(root: &mut Element, params: &mut Params) -> Result<()> {
    let mut kept = Vec::with_capacity(root.children.len());
    let mut defaults = Vec::new();
    for c in std::mem::take(&mut root.children) {
        if c.tag == "default" {
            defaults.push(c);
        } else {
            kept.push(c);
        }
    }
    root.children = kept;
    for mut d in defaults {
        substitute_attrs(&mut d, params)?;
        let (Some(name), Some(value)) = (d.attr_value("name"), d.attr_value("value")) else {
            return Err(LoadError::new(
                &d.loc,
                "<default> needs 'name' and 'value' attributes",
            ));
        };
        params.set_default(name, value);
    }
    substitute_tree(root, params)
}

fn substitute_attrs(e: &mut Element, params: &mut Params) -> Result<()> {
    for a in &mut e.attrs {
        a.value = params.substitute(&a.value, &a.loc)?;
    }
    Ok(())
}

fn substitute_tree(e: &mut Element, params: &mut Params) -> Result<()> {
    substitute_attrs(e, params)?;
    for c in &mut e.children {
        substitute_tree(c, params)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;
    use std::sync::Arc;

    #[test]
    fn defines_override_defaults_and_longest_name_wins() {
        let loc = Location::new(&Arc::from(Path::new("s.xml")), 1, 1);
        let mut p = Params::from_defines(&[("spp".into(), "16".into())]);
        p.set_default("spp", "512");
        p.set_default("s", "X");
        assert_eq!(p.substitute("$spp-$s!", &loc).unwrap(), "16-X!");
        let err = p.substitute("a$nope", &loc).unwrap_err();
        assert!(err.message.contains("'$nope'"), "{err}");
    }
}
