//! Uniform spectra on emitters, read as Mitsuba 3's RGB variants read them.
//!
//! In a 3.x file, `<spectrum name="radiance" value="10"/>` directly inside an `<emitter>` is a
//! flat (equal-energy) spectrum of value 10. Mitsuba 3's RGB variants turn it into the linear
//! sRGB colour of that spectrum, which is not grey: 10 × (1.204795, 0.948291, 0.908916),
//! measured with the `mitsuba` 3.9.1 wheel (`scalar_rgb`) on area, constant, point, spot and
//! directional emitters. A `<float>` there, an `<rgb>`, and a spectrum inside a texture stay
//! as written, as in Mitsuba 3; so do all spectra of files written for Mitsuba before 2.0
//! (whose renderer read a single value as grey, which is what those files meant). This pass
//! rewrites such spectra into the `<rgb>` Mitsuba 3 uses.

use super::upgrade::Version;
use crate::ir::Element;

/// The linear sRGB colour of the equal-energy spectrum of value 1 in Mitsuba 3's RGB variants.
pub const EQUAL_ENERGY_SRGB: [f64; 3] = [1.204795, 0.948291, 0.908916];

/// Rewrites the single-valued `<spectrum>` children of every `<emitter>` of a file written for
/// `version` (2.0 or later) into `<rgb>`; values that do not parse are left for the property
/// reader to report.
pub fn run(root: &mut Element, version: Version) {
    if version >= Version(2, 0, 0) {
        rewrite(root);
    }
}

fn rewrite(e: &mut Element) {
    let is_emitter = e.tag == "emitter";
    for c in &mut e.children {
        if is_emitter && c.tag == "spectrum" {
            to_rgb(c);
        }
        rewrite(c);
    }
}

fn to_rgb(c: &mut Element) {
    let Some(a) = c.attrs.iter_mut().find(|a| a.name == "value") else {
        return;
    };
    let Ok(v) = a.value.trim().parse::<f64>() else {
        return; // a list or wavelength:value pairs
    };
    if !v.is_finite() {
        return;
    }
    let [r, g, b] = EQUAL_ENERGY_SRGB.map(|k| k * v);
    a.value = format!("{r}, {g}, {b}");
    c.tag = "rgb".to_string();
}
