//! The `<integrator>` element: any plugin name is accepted (the CLI decides what it can run and
//! warns about the rest, e.g. 0.5's `volpath`, which is then read for its `max_depth` and
//! rendered by the path tracer). The properties every Mitsuba 3 Monte Carlo integrator has —
//! `max_depth` (default −1), `rr_depth` (5) and `hide_emitters` (false) — are read here; every
//! other property is passed on as written, with its location, for the integrator itself to read
//! and validate (`render::integrator::params`).
//!
//! Mitsuba 0.5's `strict_normals` (`strictNormals`: treat light leaks between shading and
//! geometric normals as absorption) is accepted; `true` gets a warning, because Mitsuba 3 has no
//! such option and manylight renders as Mitsuba 3 does.

use render::integrator::params::Param;
use render::scene::IntegratorDesc;

use super::Builder;
use crate::error::{LoadError, Result};

/// Builds integrator object `i`.
pub fn build(b: &mut Builder, i: usize) -> Result<IntegratorDesc> {
    let o = b.object(i)?;
    let p = &o.props;
    let max_depth = p.integer_in("max_depth", -1, (-1, i32::MAX as i64), &o.loc)? as i32;
    let rr_depth = p.integer_in("rr_depth", 5, (1, i32::MAX as i64), &o.loc)? as i32;
    let hide_emitters = p.boolean("hide_emitters", false)?;
    if p.boolean("strict_normals", false)? {
        let loc = p.get("strict_normals").map(|q| &q.loc).unwrap_or(&o.loc);
        b.warn(
            loc,
            "strict_normals = true is not supported (Mitsuba 3 has no such option); rendered as Mitsuba 3 does",
        );
    }
    if o.plugin.is_empty() {
        return Err(LoadError::new(&o.loc, "the integrator's type is empty"));
    }
    let base = ["max_depth", "rr_depth", "hide_emitters", "strict_normals"];
    let properties = p
        .iter()
        .filter(|q| !base.contains(&q.name.as_str()))
        .map(|q| Param {
            name: q.name.clone(),
            value: q.text.clone(),
            origin: q.loc.to_string(),
        })
        .collect();
    p.mark_all_used();
    for (c, ci, co) in b.children(i)? {
        let loc = c.loc(b.graph).unwrap_or(&co.loc).clone();
        b.warn(
            &loc,
            format!("{} inside the integrator is ignored", co.describe()),
        );
        b.finish(ci);
    }
    b.finish(i);
    Ok(IntegratorDesc {
        kind: o.plugin.clone(),
        location: o.loc.to_string(),
        max_depth,
        rr_depth,
        hide_emitters,
        properties,
    })
}
