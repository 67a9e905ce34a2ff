//! Typed properties of a plugin (`<float>`, `<integer>`, `<boolean>`, `<string>`, `<rgb>`,
//! `<spectrum>`, `<point>`, `<vector>`, `<transform>`), parsed from their elements with
//! locations, and the accessor plugins read them through. Every read marks the property used;
//! what is left unread afterwards is reported (see `plugins::Builder::finish`), as Mitsuba
//! reports unreferenced parameters.

use std::cell::Cell;

use glam::{DMat4, DVec3};

use crate::error::{LoadError, Location, Result, warning};
use crate::ir::Element;
use crate::transform;

/// The tags that declare a property.
pub const PROPERTY_TAGS: &[&str] = &[
    "float",
    "integer",
    "boolean",
    "string",
    "rgb",
    "spectrum",
    "point",
    "vector",
    "transform",
];

/// A property value.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// `<float>`.
    Float(f64),
    /// `<integer>`.
    Integer(i64),
    /// `<boolean>`.
    Boolean(bool),
    /// `<string>`.
    String(String),
    /// `<rgb>`, or a `<spectrum>` with one value.
    Rgb(DVec3),
    /// `<point>` or `<vector>`.
    Vector(DVec3),
    /// `<transform>` (composed matrix, world from local).
    Transform(DMat4),
}

impl Value {
    /// The XML tag the value came from, for messages.
    pub fn type_name(&self) -> &'static str {
        match self {
            Value::Float(_) => "float",
            Value::Integer(_) => "integer",
            Value::Boolean(_) => "boolean",
            Value::String(_) => "string",
            Value::Rgb(_) => "rgb",
            Value::Vector(_) => "vector",
            Value::Transform(_) => "transform",
        }
    }
}

/// One named property with its source.
#[derive(Clone, Debug)]
pub struct Prop {
    /// Property name (`name` attribute).
    pub name: String,
    /// Parsed value.
    pub value: Value,
    /// The value as written (`value` attribute, or `x y z`; `transform` for transforms).
    pub text: String,
    /// Where the property element starts.
    pub loc: Location,
    used: Cell<bool>,
}

/// The properties of one object, with use tracking.
#[derive(Clone, Debug, Default)]
pub struct Props {
    entries: Vec<Prop>,
}

impl Props {
    /// Adds a property; a second property of the same name is an error (as in Mitsuba).
    pub fn insert(&mut self, prop: Prop) -> Result<()> {
        if let Some(first) = self.entries.iter().find(|p| p.name == prop.name) {
            return Err(LoadError::new(
                &prop.loc,
                format!(
                    "property '{}' is specified twice (first at {})",
                    prop.name, first.loc
                ),
            ));
        }
        self.entries.push(prop);
        Ok(())
    }

    /// All properties in document order (does not mark them used).
    pub fn iter(&self) -> impl Iterator<Item = &Prop> {
        self.entries.iter()
    }

    /// The property called `name`, marking it used.
    pub fn get(&self, name: &str) -> Option<&Prop> {
        let p = self.entries.iter().find(|p| p.name == name)?;
        p.used.set(true);
        Some(p)
    }

    /// Whether a property called `name` exists (does not mark it used).
    pub fn has(&self, name: &str) -> bool {
        self.entries.iter().any(|p| p.name == name)
    }

    /// Marks every property used (for plugins that pass all of them on).
    pub fn mark_all_used(&self) {
        for p in &self.entries {
            p.used.set(true);
        }
    }

    /// The properties nobody read, in document order.
    pub fn unused(&self) -> impl Iterator<Item = &Prop> {
        self.entries.iter().filter(|p| !p.used.get())
    }

    fn mismatch(p: &Prop, expected: &str) -> LoadError {
        LoadError::new(
            &p.loc,
            format!(
                "property '{}' is a {}, expected {expected}",
                p.name,
                p.value.type_name()
            ),
        )
    }

    /// A float (an integer is accepted too).
    pub fn float(&self, name: &str, default: f64) -> Result<f64> {
        match self.get(name) {
            None => Ok(default),
            Some(p) => match p.value {
                Value::Float(v) => Ok(v),
                Value::Integer(v) => Ok(v as f64),
                _ => Err(Self::mismatch(p, "a float")),
            },
        }
    }

    /// An integer.
    pub fn integer(&self, name: &str, default: i64) -> Result<i64> {
        match self.get(name) {
            None => Ok(default),
            Some(p) => match p.value {
                Value::Integer(v) => Ok(v),
                // Mitsuba accepts a float property with an integral value where an integer is
                // expected.
                Value::Float(v) if v.fract() == 0.0 && v.abs() < 9.0e15 => Ok(v as i64),
                _ => Err(Self::mismatch(p, "an integer")),
            },
        }
    }

    /// An integer in `lo..=hi`; `owner` locates the error when the default itself is out of
    /// range (a programming error, reported rather than panicking).
    pub fn integer_in(
        &self,
        name: &str,
        default: i64,
        (lo, hi): (i64, i64),
        owner: &Location,
    ) -> Result<i64> {
        let v = self.integer(name, default)?;
        if (lo..=hi).contains(&v) {
            return Ok(v);
        }
        let loc = self.get(name).map(|p| &p.loc).unwrap_or(owner);
        Err(LoadError::new(
            loc,
            format!("property '{name}' = {v} is out of range [{lo}, {hi}]"),
        ))
    }

    /// A boolean.
    pub fn boolean(&self, name: &str, default: bool) -> Result<bool> {
        match self.get(name) {
            None => Ok(default),
            Some(p) => match p.value {
                Value::Boolean(v) => Ok(v),
                _ => Err(Self::mismatch(p, "a boolean")),
            },
        }
    }

    /// A string, if present.
    pub fn string(&self, name: &str) -> Result<Option<&str>> {
        match self.get(name) {
            None => Ok(None),
            Some(p) => match &p.value {
                Value::String(v) => Ok(Some(v.as_str())),
                _ => Err(Self::mismatch(p, "a string")),
            },
        }
    }

    /// A colour: `<rgb>`, a one-value `<spectrum>`, or a `<float>` (grey).
    pub fn rgb(&self, name: &str, default: DVec3) -> Result<DVec3> {
        match self.get(name) {
            None => Ok(default),
            Some(p) => match p.value {
                Value::Rgb(v) => Ok(v),
                Value::Float(v) => Ok(DVec3::splat(v)),
                Value::Integer(v) => Ok(DVec3::splat(v as f64)),
                _ => Err(Self::mismatch(p, "an rgb or float")),
            },
        }
    }

    /// A `<point>` or `<vector>`.
    pub fn vector(&self, name: &str, default: DVec3) -> Result<DVec3> {
        match self.get(name) {
            None => Ok(default),
            Some(p) => match p.value {
                Value::Vector(v) => Ok(v),
                _ => Err(Self::mismatch(p, "a point or vector")),
            },
        }
    }

    /// A `<transform>`, if present.
    pub fn transform(&self, name: &str) -> Result<Option<DMat4>> {
        match self.get(name) {
            None => Ok(None),
            Some(p) => match p.value {
                Value::Transform(m) => Ok(Some(m)),
                _ => Err(Self::mismatch(p, "a transform")),
            },
        }
    }
}

/// Parses a decimal or scientific floating-point number; `what` names it in the error.
pub fn parse_f64(text: &str, loc: &Location, what: &str) -> Result<f64> {
    let t = text.trim();
    let ok = !t.is_empty()
        && t.chars()
            .all(|c| c.is_ascii_digit() || matches!(c, '+' | '-' | '.' | 'e' | 'E'));
    match t.parse::<f64>() {
        Ok(v) if ok => Ok(v),
        _ => Err(LoadError::new(
            loc,
            format!("could not parse {what} '{text}' as a number"),
        )),
    }
}

/// Splits a list of numbers separated by commas and/or whitespace.
pub fn parse_list(text: &str, loc: &Location, what: &str) -> Result<Vec<f64>> {
    text.split(|c: char| c == ',' || c.is_whitespace())
        .filter(|s| !s.is_empty())
        .take(64)
        .map(|s| parse_f64(s, loc, what))
        .collect()
}

/// Parses `<x value="..."/>` or `x=".." y=".." z=".."` into a vector; `default` fills missing
/// components, one value is replicated (Mitsuba's expansion of `value`).
pub fn parse_xyz(e: &Element, default: f64) -> Result<DVec3> {
    if let Some(a) = e.attr("value") {
        if e.attr("x").is_some() || e.attr("y").is_some() || e.attr("z").is_some() {
            return Err(LoadError::new(
                &a.loc,
                "cannot mix 'value' with 'x'/'y'/'z' attributes",
            ));
        }
        let v = parse_list(&a.value, &a.loc, "value")?;
        return match v.as_slice() {
            [s] => Ok(DVec3::splat(*s)),
            [x, y, z] => Ok(DVec3::new(*x, *y, *z)),
            _ => Err(LoadError::new(
                &a.loc,
                format!("expected 1 or 3 values, found {}", v.len()),
            )),
        };
    }
    let mut out = DVec3::splat(default);
    for (i, axis) in ["x", "y", "z"].iter().enumerate() {
        if let Some(a) = e.attr(axis) {
            out[i] = parse_f64(&a.value, &a.loc, axis)?;
        }
    }
    Ok(out)
}

fn required<'e>(e: &'e Element, name: &str) -> Result<&'e crate::ir::Attr> {
    e.attr(name).ok_or_else(|| {
        LoadError::new(
            &e.loc,
            format!("<{}> is missing its '{name}' attribute", e.tag),
        )
    })
}

/// Warns about attributes other than `allowed` on a property element.
fn check_attributes(e: &Element, allowed: &[&str], warnings: &mut Vec<String>) {
    for a in &e.attrs {
        if !allowed.contains(&a.name.as_str()) {
            warnings.push(warning(
                &a.loc,
                format!("unexpected attribute '{}' on <{}> ignored", a.name, e.tag),
            ));
        }
    }
}

/// Parses a property element (`e.tag` is one of [`PROPERTY_TAGS`]).
pub fn parse_property(e: &Element, warnings: &mut Vec<String>) -> Result<Prop> {
    let name = required(e, "name")?.value.clone();
    let (value, text) = match e.tag.as_str() {
        "transform" => {
            check_attributes(e, &["name"], warnings);
            (
                Value::Transform(transform::parse_transform(e)?),
                "transform".to_string(),
            )
        }
        "point" | "vector" => {
            check_attributes(e, &["name", "value", "x", "y", "z"], warnings);
            let v = parse_xyz(e, 0.0)?;
            (Value::Vector(v), format!("{} {} {}", v.x, v.y, v.z))
        }
        tag => {
            check_attributes(e, &["name", "value"], warnings);
            let a = required(e, "value")?;
            let (text, loc) = (&a.value, &a.loc);
            let value = match tag {
                "float" => Value::Float(parse_f64(text, loc, "float value")?),
                "integer" => Value::Integer(text.trim().parse::<i64>().map_err(|_| {
                    LoadError::new(loc, format!("could not parse integer value '{text}'"))
                })?),
                "boolean" => match text.trim().to_ascii_lowercase().as_str() {
                    "true" => Value::Boolean(true),
                    "false" => Value::Boolean(false),
                    _ => {
                        return Err(LoadError::new(
                            loc,
                            format!("boolean value '{text}' must be 'true' or 'false'"),
                        ));
                    }
                },
                "string" => Value::String(text.clone()),
                "rgb" | "spectrum" => {
                    if tag == "spectrum" && text.contains(':') {
                        return Err(LoadError::new(
                            loc,
                            "spectra given as wavelength:value pairs are not supported",
                        ));
                    }
                    let v = parse_list(text, loc, &format!("{tag} value"))?;
                    match v.as_slice() {
                        [s] => Value::Rgb(DVec3::splat(*s)),
                        [r, g, b] if tag == "rgb" => Value::Rgb(DVec3::new(*r, *g, *b)),
                        _ => {
                            return Err(LoadError::new(
                                loc,
                                format!("<{tag}> needs 1 or 3 values, found {}", v.len()),
                            ));
                        }
                    }
                }
                _ => {
                    return Err(LoadError::new(&e.loc, format!("<{tag}> is not a property")));
                }
            };
            (value, text.clone())
        }
    };
    Ok(Prop {
        name,
        value,
        text,
        loc: e.loc.clone(),
        used: Cell::new(false),
    })
}
