//! Emitter plugins: only `area`, nested in the shape it makes emissive, with its `radiance`
//! (rgb or float; Mitsuba's default 1).

use glam::DVec3;
use render::math::Rgb;

use super::Builder;
use crate::error::{LoadError, Result};

/// The radiance of `area` emitter object `i`.
pub fn area_radiance(b: &mut Builder, i: usize) -> Result<Rgb> {
    let o = b.object(i)?;
    if o.plugin != "area" {
        return Err(LoadError::new(
            &o.loc,
            format!("unsupported emitter plugin '{}'", o.plugin),
        ));
    }
    if let Some((c, _, co)) = b.children(i)?.first() {
        return Err(b.reject_child(o, c, co));
    }
    let radiance = o.props.rgb("radiance", DVec3::ONE)?;
    if !radiance.is_finite() || radiance.min_element() < 0.0 {
        let loc = o.props.get("radiance").map(|p| &p.loc).unwrap_or(&o.loc);
        return Err(LoadError::new(
            loc,
            "radiance must be finite and non-negative",
        ));
    }
    b.finish(i);
    Ok(radiance.as_vec3())
}
