//! Emitter plugins with Mitsuba 3's parameter names and defaults:
//!
//! - `area` (nested in the shape it makes emissive): `radiance` (rgb, float or a nested
//!   texture, default 1);
//! - `point`: `intensity` (default 1), `position` or `to_world` (not both);
//! - `spot`: `intensity` (default 1), `cutoff_angle` (degrees, default 20), `beam_width`
//!   (default `cutoff_angle`·3/4, at most `cutoff_angle`), `to_world` (looks down local +z);
//! - `directional`: `irradiance` (default 1), `direction` or `to_world` (local +z; not both);
//! - `constant`: `radiance` (default 1);
//! - `envmap`: `filename` (EXR or Radiance HDR, linear; PNG/JPEG decoded from sRGB), `scale`
//!   (default 1), `to_world`;
//! - `sunsky` (Mitsuba 3.6+): `turbidity` (in [1, 10], default 3), `albedo` (rgb or float in
//!   [0, 1], default 0.3), `sun_scale` and `sky_scale` (≥ 0, default 1), `sun_aperture`
//!   (degrees, in (0, 180), default 0.5358), `complex_sun` (default false), `to_world` (local
//!   +z up), and the sun either as `sun_direction` (world space) or from `latitude` (35.6894),
//!   `longitude` (139.6917), `timezone` (9), `year` (2010), `month` (7), `day` (10), `hour`
//!   (15), `minute` (0), `second` (0) — not both, as in Mitsuba. A sun below the horizon is a
//!   warning (the emitter is then dark, as Mitsuba's).
//!
//! Any other emitter plugin (`projector`, …) is rejected before instantiation with the
//! plugin's name, file and line ([`super::is_supported`]).

use glam::{DMat4, DVec3};
use render::emitter::{
    ConstantEmitter, DirectionalEmitter, Emitter, EnvmapEmitter, PointEmitter, SpotEmitter,
    SunskyEmitter, SunskyParams,
    sunsky::{DateTimePlace, sun_direction_from_time},
};
use render::math::{Mat4, Rgb, Vec3};
use render::texture::Texture;

use super::Builder;
use super::bsdfs;
use crate::error::{LoadError, Location, Result};
use crate::graph::Object;

/// The emitter plugins this loader builds.
pub const SUPPORTED: &[&str] = &[
    "area",
    "point",
    "spot",
    "directional",
    "constant",
    "envmap",
    "sunsky",
];

/// The radiance of `area` emitter object `i`: a colour or a nested `radiance` texture.
pub fn area_radiance(b: &mut Builder, i: usize) -> Result<Texture> {
    let o = b.object(i)?;
    if o.plugin != "area" {
        return Err(LoadError::new(
            &o.loc,
            format!(
                "a '{}' emitter cannot be attached to a shape; only 'area' emitters can",
                o.plugin
            ),
        ));
    }
    bsdfs::children(b, i, &["radiance"], 0)?;
    let radiance = bsdfs::texture(b, i, "radiance", DVec3::ONE)?;
    if let Some(c) = radiance.as_constant() {
        colour_check(o, "radiance", c)?;
    }
    b.finish(i);
    Ok(radiance)
}

/// Builds a top-level (non-area) emitter object `i`.
pub fn build(b: &mut Builder, i: usize) -> Result<Emitter> {
    let o = b.object(i)?;
    no_children(b, i)?;
    let p = &o.props;
    let e = match o.plugin.as_str() {
        "area" => {
            return Err(LoadError::new(
                &o.loc,
                "an area emitter must be nested inside the <shape> it is attached to",
            ));
        }
        "point" => {
            let intensity = colour(o, "intensity")?;
            let position = match (p.has("position"), p.transform("to_world")?) {
                (true, Some(_)) => return Err(both(o, "position")),
                (_, Some(m)) => m.transform_point3(DVec3::ZERO),
                (_, None) => p.vector("position", DVec3::ZERO)?,
            };
            Emitter::Point(PointEmitter {
                position: finite_vec(o, "position", position)?,
                intensity,
            })
        }
        "spot" => {
            let intensity = colour(o, "intensity")?;
            let cutoff = p.float("cutoff_angle", 20.0)?;
            let beam = p.float("beam_width", cutoff * 0.75)?;
            if !(cutoff.is_finite() && cutoff > 0.0 && cutoff <= 180.0) {
                return Err(bad(o, "cutoff_angle", "must be in (0, 180] degrees"));
            }
            if !(beam.is_finite() && beam >= 0.0 && beam <= cutoff) {
                return Err(bad(
                    o,
                    "beam_width",
                    "must be between 0 and 'cutoff_angle' degrees",
                ));
            }
            if p.has("texture") {
                return Err(bad(o, "texture", "spot light textures are not supported"));
            }
            let m = to_world(o)?;
            Emitter::Spot(SpotEmitter::new(m, intensity, cutoff as f32, beam as f32))
        }
        "directional" => {
            let irradiance = colour(o, "irradiance")?;
            let d = match (p.has("direction"), p.transform("to_world")?) {
                (true, Some(_)) => return Err(both(o, "direction")),
                (_, Some(m)) => m.transform_vector3(DVec3::Z),
                (_, None) => p.vector("direction", DVec3::Z)?,
            };
            let d = finite_vec(o, "direction", d)?;
            if !(d.length() > 0.0) {
                return Err(bad(o, "direction", "must not be zero"));
            }
            Emitter::Directional(DirectionalEmitter::new(d, irradiance))
        }
        "constant" => Emitter::Constant(ConstantEmitter::new(colour(o, "radiance")?)),
        "envmap" => envmap(b, o)?,
        "sunsky" => sunsky(b, o)?,
        other => {
            return Err(LoadError::new(
                &o.loc,
                format!("unsupported emitter plugin '{other}'"),
            ));
        }
    };
    b.finish(i);
    Ok(e)
}

fn no_children(b: &Builder, i: usize) -> Result<()> {
    let o = b.object(i)?;
    if let Some((c, _, co)) = b.children(i)?.first() {
        return Err(b.reject_child(o, c, co));
    }
    Ok(())
}

fn prop_loc<'a>(o: &'a Object, name: &str) -> &'a Location {
    o.props.get(name).map(|p| &p.loc).unwrap_or(&o.loc)
}

fn bad(o: &Object, name: &str, why: &str) -> LoadError {
    LoadError::new(prop_loc(o, name), format!("'{name}' {why}"))
}

fn both(o: &Object, name: &str) -> LoadError {
    LoadError::new(
        prop_loc(o, name),
        format!("specify either '{name}' or 'to_world', not both"),
    )
}

/// A finite, non-negative colour property (default 1).
fn colour(o: &Object, name: &str) -> Result<Rgb> {
    let c = o.props.rgb(name, DVec3::ONE)?.as_vec3();
    colour_check(o, name, c)
}

fn colour_check(o: &Object, name: &str, c: Rgb) -> Result<Rgb> {
    if !c.is_finite() || c.min_element() < 0.0 {
        return Err(bad(o, name, "must be finite and non-negative"));
    }
    Ok(c)
}

fn finite_vec(o: &Object, name: &str, v: DVec3) -> Result<Vec3> {
    if v.is_finite() {
        Ok(v.as_vec3())
    } else {
        Err(bad(o, name, "must be finite"))
    }
}

fn to_world(o: &Object) -> Result<Mat4> {
    let m = o.props.transform("to_world")?.unwrap_or(DMat4::IDENTITY);
    if !m.is_finite() {
        return Err(bad(o, "to_world", "must be finite"));
    }
    Ok(m.as_mat4())
}

fn envmap(b: &Builder, o: &Object) -> Result<Emitter> {
    let p = &o.props;
    let Some(name) = p.string("filename")? else {
        return Err(LoadError::new(
            &o.loc,
            "an envmap emitter needs a 'filename'",
        ));
    };
    let name_loc = prop_loc(o, "filename").clone();
    let path = b.resolve_file(name, &name_loc)?;
    // EXR and Radiance HDR as stored, 8-bit formats decoded from sRGB.
    let image = render::image_io::read_image(&path)
        .map_err(|e| LoadError::new(&name_loc, format!("cannot read environment map: {e}")))?;
    let (w, h) = (image.width as usize, image.height as usize);
    let scale = p.float("scale", 1.0)?;
    let m = to_world(o)?;
    let e = EnvmapEmitter::new(w, h, image.pixels, scale as f32, m)
        .map_err(|e| LoadError::new(&name_loc, e))?;
    Ok(Emitter::Envmap(e))
}

/// The date, time and place properties of `sunsky`, which exclude `sun_direction`.
const SUNSKY_TIME: &[&str] = &[
    "latitude",
    "longitude",
    "timezone",
    "year",
    "month",
    "day",
    "hour",
    "minute",
    "second",
];

fn sunsky(b: &mut Builder, o: &Object) -> Result<Emitter> {
    let p = &o.props;
    let m = to_world(o)?;
    let float_prop = |name: &str, default: f64| -> Result<f32> {
        let v = p.float(name, default)?;
        if !v.is_finite() {
            return Err(bad(o, name, "must be finite"));
        }
        Ok(v as f32)
    };
    let sun_direction = if p.has("sun_direction") {
        if let Some(t) = SUNSKY_TIME.iter().find(|n| p.has(n)) {
            return Err(LoadError::new(
                prop_loc(o, t),
                format!(
                    "specify either 'sun_direction' or the date, time and place ('{t}'), not both"
                ),
            ));
        }
        let d = finite_vec(o, "sun_direction", p.vector("sun_direction", DVec3::Z)?)?;
        if !(d.length() > 0.0) {
            return Err(bad(o, "sun_direction", "must not be zero"));
        }
        d.normalize()
    } else {
        let defaults = DateTimePlace::default();
        let int_prop = |name: &str, default: i32, lo: i64, hi: i64| -> Result<i32> {
            Ok(p.integer_in(name, default as i64, (lo, hi), &o.loc)? as i32)
        };
        let t = DateTimePlace {
            latitude: float_prop("latitude", defaults.latitude as f64)?,
            longitude: float_prop("longitude", defaults.longitude as f64)?,
            timezone: float_prop("timezone", defaults.timezone as f64)?,
            year: int_prop("year", defaults.year, -100_000, 100_000)?,
            month: int_prop("month", defaults.month, 1, 12)?,
            day: int_prop("day", defaults.day, 1, 31)?,
            hour: float_prop("hour", defaults.hour as f64)?,
            minute: float_prop("minute", defaults.minute as f64)?,
            second: float_prop("second", defaults.second as f64)?,
        };
        m.transform_vector3(sun_direction_from_time(&t))
            .normalize_or_zero()
    };
    let albedo = p.rgb("albedo", DVec3::splat(0.3))?.as_vec3();
    if !(albedo.is_finite() && albedo.min_element() >= 0.0 && albedo.max_element() <= 1.0) {
        return Err(bad(o, "albedo", "must be in [0, 1] in every channel"));
    }
    let params = SunskyParams {
        sun_direction,
        turbidity: float_prop("turbidity", 3.0)?,
        albedo,
        sun_scale: float_prop("sun_scale", 1.0)?,
        sky_scale: float_prop("sky_scale", 1.0)?,
        sun_aperture: float_prop("sun_aperture", 0.5358)?,
        complex_sun: p.boolean("complex_sun", false)?,
        to_world: m,
    };
    // Range errors are located at the property they name.
    let e = SunskyEmitter::new(&params).map_err(|why| {
        let name = [
            "turbidity",
            "albedo",
            "sun_scale",
            "sky_scale",
            "sun_aperture",
            "sun_direction",
        ]
        .into_iter()
        .find(|n| why.starts_with(&format!("'{n}'")))
        .unwrap_or("sun_direction");
        LoadError::new(prop_loc(o, name), why)
    })?;
    if e.sun_direction_local().z < 0.0 {
        b.warn(
            &o.loc,
            "the sun is below the horizon: the sunsky emitter emits nothing",
        );
    }
    Ok(Emitter::Sunsky(Box::new(e)))
}
