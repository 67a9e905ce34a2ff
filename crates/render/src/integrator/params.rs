//! An integrator's parameters as written (scene-file properties and command-line overrides),
//! read and validated by the integrator that owns them — the role of pbrt-v4's
//! `ParameterDictionary` with `ReportUnused`, or of a Mitsuba 3 plugin's constructor.
//!
//! Each entry keeps its text and where it came from (`file.xml:7:5`, or `--vpls` for a flag), so
//! that a bad value and a property no integrator reads are errors that point at their origin.
//! The names an integrator asks for are remembered, so the error for an unknown one lists what is
//! accepted.

use std::cell::{Cell, RefCell};
use std::fmt;
use std::str::FromStr;

/// The parameters of every Mitsuba 3 Monte Carlo integrator, read with the scene
/// (`render::scene::IntegratorDesc`) rather than through [`Params`].
pub const MONTE_CARLO: [&str; 3] = ["max_depth", "rr_depth", "hide_emitters"];

/// One parameter: name, value as written, origin.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Param {
    pub name: String,
    pub value: String,
    /// `file:line:col` of the property element, or the command-line flag (`--vpls`).
    pub origin: String,
}

/// A located parameter error (one line: origin, integrator, what is wrong, what is accepted).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ParamError(pub String);

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for ParamError {}

/// The parameters of one integrator, with use tracking.
#[derive(Debug)]
pub struct Params {
    integrator: String,
    entries: Vec<Param>,
    used: Vec<Cell<bool>>,
    /// Names asked for so far, in order (for "accepted: …").
    known: RefCell<Vec<&'static str>>,
}

impl Params {
    /// Parameters of integrator `integrator`. A later entry of the same name overrides an earlier
    /// one (flags come after the file's properties).
    pub fn new(integrator: &str, entries: Vec<Param>) -> Self {
        let used = entries.iter().map(|_| Cell::new(false)).collect();
        Self {
            integrator: integrator.to_string(),
            entries,
            used,
            known: RefCell::new(Vec::new()),
        }
    }

    /// The integrator these parameters are for.
    pub fn integrator(&self) -> &str {
        &self.integrator
    }

    /// Adds (or overrides with) an entry.
    pub fn push(&mut self, param: Param) {
        self.entries.push(param);
        self.used.push(Cell::new(false));
    }

    /// The last entry named `name`, marking every entry of that name read.
    fn lookup(&self, name: &'static str) -> Option<&Param> {
        {
            let mut known = self.known.borrow_mut();
            if !known.contains(&name) {
                known.push(name);
            }
        }
        let mut found = None;
        for (e, used) in self.entries.iter().zip(&self.used) {
            if e.name == name {
                used.set(true);
                found = Some(e);
            }
        }
        found
    }

    /// Whether `name` was given at all (reading it: it is one the integrator takes).
    pub fn contains(&self, name: &'static str) -> bool {
        self.lookup(name).is_some()
    }

    /// Whether `name` was given, without reading it: for refusing, with a reason, a parameter
    /// the integrator does not take.
    pub fn is_given(&self, name: &str) -> bool {
        self.entries.iter().any(|e| e.name == name)
    }

    /// The value of `name` parsed as `T` (`what` describes the expected form), or `None`.
    pub fn get<T: FromStr>(&self, name: &'static str, what: &str) -> Result<Option<T>, ParamError> {
        match self.lookup(name) {
            None => Ok(None),
            Some(p) => p
                .value
                .trim()
                .parse::<T>()
                .map(Some)
                .map_err(|_| self.error(p, &format!("cannot read '{}' as {what}", p.value))),
        }
    }

    /// A boolean (`true`/`false`; a flag given without value is `true`).
    pub fn boolean(&self, name: &'static str, default: bool) -> Result<bool, ParamError> {
        Ok(self
            .get::<bool>(name, "a boolean (true or false)")?
            .unwrap_or(default))
    }

    /// An integer of at least `min`.
    pub fn integer(&self, name: &'static str, default: u32, min: u32) -> Result<u32, ParamError> {
        let what = format!("an integer ≥ {min}");
        match self.get::<u32>(name, &what)? {
            None => Ok(default),
            Some(v) if v >= min => Ok(v),
            Some(v) => Err(self.error_at(name, &format!("{v} is out of range (expected {what})"))),
        }
    }

    /// A finite number in the interval (lo, hi] (`lo_open`) or [lo, hi], or `None`.
    pub fn number_in(
        &self,
        name: &'static str,
        (lo, hi): (f32, f32),
        lo_open: bool,
    ) -> Result<Option<f32>, ParamError> {
        let bracket = if lo_open { '(' } else { '[' };
        let what = if hi.is_finite() {
            format!("a number in {bracket}{lo}, {hi}]")
        } else if lo_open {
            format!("a number > {lo}")
        } else {
            format!("a number ≥ {lo}")
        };
        match self.get::<f32>(name, &what)? {
            None => Ok(None),
            Some(v) if v.is_finite() && (v > lo || (!lo_open && v == lo)) && v <= hi => Ok(Some(v)),
            Some(v) => Err(self.error_at(name, &format!("{v} is out of range (expected {what})"))),
        }
    }

    /// A positive finite number, or `None`.
    pub fn positive(&self, name: &'static str) -> Result<Option<f32>, ParamError> {
        self.number_in(name, (0.0, f32::INFINITY), true)
    }

    /// One of `choices`, or `default`.
    pub fn choice(
        &self,
        name: &'static str,
        choices: &[&'static str],
        default: &'static str,
    ) -> Result<&'static str, ParamError> {
        match self.lookup(name) {
            None => Ok(default),
            Some(p) => choices
                .iter()
                .find(|c| **c == p.value.trim())
                .copied()
                .ok_or_else(|| {
                    self.error(
                        p,
                        &format!(
                            "unknown value '{}' (expected {})",
                            p.value,
                            choices.join(", ")
                        ),
                    )
                }),
        }
    }

    /// An error about parameter `name` (at its last entry's origin) that the integrator's own
    /// checks found, e.g. a combination of options that does not go together.
    pub fn error_at(&self, name: &str, message: &str) -> ParamError {
        match self.entries.iter().rev().find(|e| e.name == name) {
            Some(p) => self.error(p, message),
            None => ParamError(format!("integrator '{}': {message}", self.integrator)),
        }
    }

    fn error(&self, p: &Param, message: &str) -> ParamError {
        if p.origin == format!("--{}", p.name.replace('_', "-")) {
            // The origin is the parameter's own flag, which names it already.
            ParamError(format!(
                "{}: integrator '{}': {message}",
                p.origin, self.integrator
            ))
        } else {
            ParamError(format!(
                "{}: integrator '{}', property '{}': {message}",
                p.origin, self.integrator, p.name
            ))
        }
    }

    /// The entries no read asked for.
    pub fn unused(&self) -> Vec<&Param> {
        self.entries
            .iter()
            .zip(&self.used)
            .filter(|(_, u)| !u.get())
            .map(|(e, _)| e)
            .collect()
    }

    /// The names asked for so far: what this integrator accepts, once it has read everything.
    pub fn accepted(&self) -> Vec<&'static str> {
        self.known.borrow().clone()
    }

    /// Fails on the first entry that was never read, naming what the integrator accepts
    /// (besides [`MONTE_CARLO`], which the scene loader reads for every integrator).
    pub fn finish(&self) -> Result<(), ParamError> {
        match self.unused().first() {
            None => Ok(()),
            Some(p) => {
                let accepted: Vec<&str> =
                    MONTE_CARLO.iter().copied().chain(self.accepted()).collect();
                Err(self.error(
                    p,
                    &format!(
                        "not a parameter of this integrator (it takes {})",
                        accepted.join(", ")
                    ),
                ))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params(entries: &[(&str, &str, &str)]) -> Params {
        Params::new(
            "vsl",
            entries
                .iter()
                .map(|(n, v, o)| Param {
                    name: n.to_string(),
                    value: v.to_string(),
                    origin: o.to_string(),
                })
                .collect(),
        )
    }

    #[test]
    fn values_are_parsed_and_overridden_in_order() {
        let p = params(&[("vpls", "100", "a.xml:3:5"), ("vpls", "200", "--vpls")]);
        assert_eq!(p.integer("vpls", 1024, 1).unwrap(), 200);
        assert_eq!(p.integer("knn", 10, 1).unwrap(), 10);
        assert!(p.finish().is_ok());
    }

    #[test]
    fn unknown_names_point_at_their_origin_and_list_what_is_accepted() {
        let p = params(&[("vplz", "100", "a.xml:3:5")]);
        p.integer("vpls", 1024, 1).unwrap();
        p.boolean("progressive", false).unwrap();
        let e = p.finish().unwrap_err().to_string();
        assert_eq!(
            e,
            "a.xml:3:5: integrator 'vsl', property 'vplz': not a parameter of this integrator (it takes max_depth, rr_depth, hide_emitters, vpls, progressive)"
        );
    }

    #[test]
    fn ill_typed_and_out_of_range_values_are_located_errors() {
        let p = params(&[
            ("vpls", "many", "a.xml:3:5"),
            ("knn", "0", "a.xml:4:5"),
            ("radius_fraction", "-1", "--radius-fraction"),
            ("radius", "cube", "a.xml:6:5"),
            ("progressive", "yes", "a.xml:7:5"),
        ]);
        let e = p.integer("vpls", 1, 1).unwrap_err().to_string();
        assert!(
            e.starts_with("a.xml:3:5: integrator 'vsl', property 'vpls': cannot read 'many'"),
            "{e}"
        );
        let e = p.integer("knn", 10, 1).unwrap_err().to_string();
        assert!(
            e.starts_with("a.xml:4:5:") && e.contains("0 is out of range"),
            "{e}"
        );
        let e = p.positive("radius_fraction").unwrap_err().to_string();
        assert!(
            e.starts_with("--radius-fraction: integrator 'vsl': -1 is out of range"),
            "{e}"
        );
        let e = p
            .choice("radius", &["knn", "global"], "knn")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("unknown value 'cube' (expected knn, global)"),
            "{e}"
        );
        assert!(p.boolean("progressive", false).is_err());
        assert!(p.number_in("radius_fraction", (0.0, 1.0), true).is_err());
    }
}
