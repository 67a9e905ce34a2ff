//! The `perspective`, `thinlens` and `orthographic` sensors with their nested `film`
//! (`hdrfilm`), reconstruction filter (`box`, `tent`, `gaussian`, `mitchell`, `lanczos`) and
//! `sampler` (its `sample_count` is the spp), with Mitsuba 3's parameters and defaults: `fov`
//! along `fov_axis` (or a 35 mm `focal_length`, default 50mm, along the diagonal), `near_clip`
//! 1e-2, `far_clip` 1e4; film 768×576; box radius 0.5, tent radius 1, gaussian σ 0.5 cut at 4σ,
//! mitchell B = C = 1/3 (radius 2), lanczos `lobes` 3 (radius = lobes); 4 samples per pixel.
//!
//! `thinlens` (Mitsuba 3 `src/sensors/thinlens.cpp`) reads the perspective's parameters plus
//! `aperture_radius` (required; 0 becomes 1e-7 with a warning, as Mitsuba does with ε) and
//! `focus_distance` (default `far_clip`), and refuses a to_world with scale, as Mitsuba does.
//! `orthographic` reads `to_world` (whose scale sets the film's extent, [−1, 1] in camera x)
//! and the clip planes; a singular to_world is refused.
//!
//! Mitsuba 0.5's `ldrfilm` is read like an `hdrfilm` (`width`, `height`, `rfilter`; the same
//! defaults in 0.5): its tone-mapping options (`gamma`, `exposure`, `tonemap_method`, `key`,
//! `burn`, `file_format`, `pixel_format`) are accepted and ignored with one warning, since the
//! output is linear EXR or sRGB PNG as the output name says. The 0.5 film options `banner` and
//! `attach_log` are accepted on both films (they do not change the rendered pixels);
//! `high_quality_edges = true` is accepted with a warning (Mitsuba 3 has no such option).
//! Samplers other than `independent` (0.5's `sobol`, `ldsampler`, …) are read for their
//! `sample_count` with a warning: manylight uses its own sample sequence for every sampler.

/// The film plugins [`build`] reads.
pub const FILMS: &[&str] = &["hdrfilm", "ldrfilm"];

/// Whether `plugin` is a film plugin [`build`] reads.
pub fn is_supported_film(plugin: &str) -> bool {
    FILMS.contains(&plugin)
}

use render::camera::{Camera, FovAxis, OrthographicCamera, PerspectiveCamera, ThinLensCamera};
use render::film::{FilmDesc, ReconstructionFilter};
use render::math::Mat4;

use super::Builder;
use crate::error::{LoadError, Result};
use crate::graph::Kind;

/// Samples per pixel when no sampler says otherwise (Mitsuba's `sample_count` default).
pub const DEFAULT_SAMPLE_COUNT: u32 = 4;

/// Largest film side accepted.
const MAX_FILM_SIDE: i64 = 1 << 15;

/// What a sensor describes.
pub struct SensorDesc {
    /// The camera.
    pub camera: Camera,
    /// Film size and filter.
    pub film: FilmDesc,
    /// Samples per pixel.
    pub spp: u32,
}

/// The sensor plugins [`build`] reads.
pub const SENSORS: &[&str] = &["perspective", "thinlens", "orthographic"];

/// Builds sensor object `i`.
pub fn build(b: &mut Builder, i: usize) -> Result<SensorDesc> {
    let o = b.object(i)?;
    let p = &o.props;
    let near_clip = p.float("near_clip", 1e-2)?;
    let far_clip = p.float("far_clip", 1e4)?;
    if !(near_clip > 0.0) {
        return Err(LoadError::new(
            &o.loc,
            "near_clip must be greater than zero",
        ));
    }
    if !(near_clip < far_clip) {
        return Err(LoadError::new(
            &o.loc,
            "near_clip must be smaller than far_clip",
        ));
    }
    let world_from_camera = p.transform("to_world")?.unwrap_or_default().as_mat4();
    let camera = match o.plugin.as_str() {
        "orthographic" => {
            if !(world_from_camera.determinant().abs() > 1e-12) || !world_from_camera.is_finite() {
                let loc = p.get("to_world").map(|q| &q.loc).unwrap_or(&o.loc);
                return Err(LoadError::new(
                    loc,
                    "the orthographic camera's to_world must be invertible (its scale sets the view extent)",
                ));
            }
            Camera::Orthographic(OrthographicCamera {
                world_from_camera,
                near_clip: near_clip as f32,
                far_clip: far_clip as f32,
            })
        }
        plugin => {
            let (fov_deg, fov_axis) = field_of_view(o)?;
            let perspective = PerspectiveCamera {
                world_from_camera,
                fov_deg: fov_deg as f32,
                fov_axis,
                near_clip: near_clip as f32,
                far_clip: far_clip as f32,
            };
            if plugin == "thinlens" {
                Camera::ThinLens(thin_lens(b, o, perspective, far_clip)?)
            } else {
                Camera::Perspective(perspective)
            }
        }
    };

    let mut film = None;
    let mut spp = None;
    for (c, ci, co) in b.children(i)? {
        match co.kind {
            Kind::Film if film.is_none() => film = Some(build_film(b, ci)?),
            Kind::Sampler if spp.is_none() => spp = Some(build_sampler(b, ci)?),
            Kind::Film | Kind::Sampler => {
                return Err(LoadError::new(
                    c.loc(b.graph).unwrap_or(&co.loc),
                    format!("a sensor can have only one {}", co.kind.tag()),
                ));
            }
            _ => return Err(b.reject_child(o, c, co)),
        }
    }
    b.finish(i);
    Ok(SensorDesc {
        camera,
        film: film.unwrap_or_default(),
        spp: spp.unwrap_or(DEFAULT_SAMPLE_COUNT),
    })
}

/// `fov` along `fov_axis`, or `focal_length` (35 mm film diagonal), of a perspective or
/// thin-lens sensor: the angle in degrees and its axis.
fn field_of_view(o: &crate::graph::Object) -> Result<(f64, FovAxis)> {
    let p = &o.props;
    let (fov_deg, fov_axis) = if p.has("fov") {
        if p.has("focal_length") {
            return Err(LoadError::new(
                &o.loc,
                "specify either a focal length ('focal_length') or a field of view ('fov')",
            ));
        }
        let axis = match p
            .string("fov_axis")?
            .map(str::to_ascii_lowercase)
            .as_deref()
        {
            None | Some("x") => FovAxis::X,
            Some("y") => FovAxis::Y,
            Some("diagonal") => FovAxis::Diagonal,
            Some("smaller") => FovAxis::Smaller,
            Some("larger") => FovAxis::Larger,
            Some(other) => {
                let loc = p.get("fov_axis").map(|q| &q.loc).unwrap_or(&o.loc);
                return Err(LoadError::new(
                    loc,
                    format!("fov_axis '{other}' must be one of x, y, diagonal, smaller, larger"),
                ));
            }
        };
        (p.float("fov", 0.0)?, axis)
    } else {
        let text = p.string("focal_length")?.unwrap_or("50mm");
        let loc = p.get("focal_length").map(|q| &q.loc).unwrap_or(&o.loc);
        let mm = crate::properties::parse_f64(
            text.strip_suffix("mm").unwrap_or(text),
            loc,
            "focal length",
        )?;
        if !(mm > 0.0) {
            return Err(LoadError::new(loc, "the focal length must be positive"));
        }
        let fov = 2.0 * (36.0f64.hypot(24.0) / (2.0 * mm)).atan().to_degrees();
        (fov, FovAxis::Diagonal)
    };
    if !(fov_deg > 0.0 && fov_deg < 180.0) {
        let loc = p.get("fov").map(|q| &q.loc).unwrap_or(&o.loc);
        return Err(LoadError::new(
            loc,
            "the field of view must lie in (0, 180) degrees",
        ));
    }
    Ok((fov_deg, fov_axis))
}

/// Mitsuba's ε for a zero aperture radius (`dr::Epsilon<float>`, 2⁻²⁴ ≈ 6e-8), rounded up.
const MIN_APERTURE_RADIUS: f32 = 1e-7;

/// The thin lens around `perspective`: `aperture_radius` (required), `focus_distance` (default
/// `far_clip`), and a rigid to_world.
fn thin_lens(
    b: &mut Builder,
    o: &crate::graph::Object,
    perspective: PerspectiveCamera,
    far_clip: f64,
) -> Result<ThinLensCamera> {
    let p = &o.props;
    let Some(radius_prop) = p.get("aperture_radius") else {
        return Err(LoadError::new(
            &o.loc,
            "a thinlens sensor needs an 'aperture_radius'",
        ));
    };
    let radius_loc = radius_prop.loc.clone();
    let mut aperture_radius = p.float("aperture_radius", 0.0)?;
    if !(aperture_radius >= 0.0 && aperture_radius.is_finite()) {
        return Err(LoadError::new(
            &radius_loc,
            "'aperture_radius' must be zero or positive",
        ));
    }
    if aperture_radius == 0.0 {
        b.warn(
            &radius_loc,
            "a zero aperture radius is set to 1e-7 (as Mitsuba does): a pinhole; use 'perspective' for that",
        );
        aperture_radius = MIN_APERTURE_RADIUS as f64;
    }
    let focus_distance = p.float("focus_distance", far_clip)?;
    if !(focus_distance > 0.0 && focus_distance.is_finite()) {
        let loc = p.get("focus_distance").map(|q| &q.loc).unwrap_or(&o.loc);
        return Err(LoadError::new(loc, "'focus_distance' must be positive"));
    }
    if has_scale(&perspective.world_from_camera) {
        let loc = p.get("to_world").map(|q| &q.loc).unwrap_or(&o.loc);
        return Err(LoadError::new(
            loc,
            "scale factors in a thinlens camera's to_world are not allowed (as in Mitsuba)",
        ));
    }
    Ok(ThinLensCamera {
        perspective,
        aperture_radius: aperture_radius as f32,
        focus_distance: focus_distance as f32,
    })
}

/// Mitsuba's `Transform::has_scale`: the rows of the linear part are not orthonormal to 1e-3.
fn has_scale(m: &Mat4) -> bool {
    let l = glam::Mat3::from_mat4(*m).transpose();
    let rows = [l.x_axis, l.y_axis, l.z_axis];
    (0..3).any(|i| {
        (i..3).any(|j| {
            let want = if i == j { 1.0 } else { 0.0 };
            (rows[i].dot(rows[j]) - want).abs() > 1e-3
        })
    })
}

fn build_film(b: &mut Builder, i: usize) -> Result<FilmDesc> {
    let o = b.object(i)?;
    if !is_supported_film(&o.plugin) {
        return Err(LoadError::new(
            &o.loc,
            format!("unsupported film plugin '{}'", o.plugin),
        ));
    }
    let p = &o.props;
    let width = p.integer_in("width", 768, (1, MAX_FILM_SIDE), &o.loc)? as u32;
    let height = p.integer_in("height", 576, (1, MAX_FILM_SIDE), &o.loc)? as u32;
    // Output options the renderer's writer decides on; accepted as Mitsuba's are.
    for name in ["file_format", "pixel_format", "component_format"] {
        p.string(name)?;
    }
    // Mitsuba 0.5 film options that do not change the pixels.
    p.boolean("banner", false)?;
    p.boolean("attach_log", false)?;
    if p.boolean("high_quality_edges", false)? {
        let loc = p
            .get("high_quality_edges")
            .map(|q| &q.loc)
            .unwrap_or(&o.loc);
        b.warn(
            loc,
            "high_quality_edges is not supported (Mitsuba 3 has no such option); ignored",
        );
    }
    if o.plugin == "ldrfilm" {
        p.string("tonemap_method")?;
        for name in ["gamma", "exposure", "key", "burn"] {
            p.float(name, 0.0)?;
        }
        b.warn(
            &o.loc,
            "ldrfilm is read as an hdrfilm (size and filter); its tone mapping (gamma, exposure, tonemap_method) is ignored: the output is linear EXR or sRGB PNG, as its file name says",
        );
    }
    let mut filter = None;
    for (c, ci, co) in b.children(i)? {
        match co.kind {
            Kind::Rfilter if filter.is_none() => filter = Some(build_rfilter(b, ci)?),
            _ => return Err(b.reject_child(o, c, co)),
        }
    }
    b.finish(i);
    Ok(FilmDesc {
        width,
        height,
        filter: filter.unwrap_or_default(),
    })
}

fn build_rfilter(b: &mut Builder, i: usize) -> Result<ReconstructionFilter> {
    let o = b.object(i)?;
    let p = &o.props;
    let positive = |v: f64, name: &str| -> Result<f32> {
        if v > 0.0 && v.is_finite() {
            Ok(v as f32)
        } else {
            let loc = p.get(name).map(|q| &q.loc).unwrap_or(&o.loc);
            Err(LoadError::new(loc, format!("'{name}' must be positive")))
        }
    };
    let f = match o.plugin.as_str() {
        "box" => ReconstructionFilter::Box {
            radius: positive(p.float("radius", 0.5)?, "radius")?,
        },
        "tent" => ReconstructionFilter::Tent {
            radius: positive(p.float("radius", 1.0)?, "radius")?,
        },
        "gaussian" => {
            let stddev = positive(p.float("stddev", 0.5)?, "stddev")?;
            ReconstructionFilter::Gaussian {
                stddev,
                radius: 4.0 * stddev,
            }
        }
        "mitchell" => {
            let finite = |name: &str| -> Result<f32> {
                let v = p.float(name, 1.0 / 3.0)?;
                if v.is_finite() {
                    Ok(v as f32)
                } else {
                    let loc = p.get(name).map(|q| &q.loc).unwrap_or(&o.loc);
                    Err(LoadError::new(loc, format!("'{name}' must be finite")))
                }
            };
            let (b_, c) = (finite("B")?, finite("C")?);
            let f = ReconstructionFilter::Mitchell { b: b_, c };
            // Every pixel must have a positive filter integral for the weighted mean; with
            // extreme (B, C) the cubic's centre lobe can be negative.
            if !(f.eval_1d(0.0) > 0.0) {
                return Err(LoadError::new(
                    &o.loc,
                    format!(
                        "mitchell B = {b_}, C = {c}: the filter must be positive at its centre (6 − 2B > 0)"
                    ),
                ));
            }
            f
        }
        "lanczos" => {
            let lobes = p.integer_in("lobes", 3, (1, 64), &o.loc)?;
            ReconstructionFilter::Lanczos {
                lobes: lobes as u32,
            }
        }
        other => {
            return Err(LoadError::new(
                &o.loc,
                format!("unsupported rfilter plugin '{other}'"),
            ));
        }
    };
    if let Some((c, _, co)) = b.children(i)?.first() {
        return Err(b.reject_child(o, c, co));
    }
    b.finish(i);
    Ok(f)
}

fn build_sampler(b: &mut Builder, i: usize) -> Result<u32> {
    let o = b.object(i)?;
    let p = &o.props;
    let spp = p.integer_in(
        "sample_count",
        DEFAULT_SAMPLE_COUNT as i64,
        (1, u32::MAX as i64),
        &o.loc,
    )?;
    p.integer("seed", 0)?;
    if o.plugin != "independent" {
        b.warn(
            &o.loc,
            format!(
                "sampler '{}' is read for its sample_count only; manylight uses its own sample sequence",
                o.plugin
            ),
        );
        p.mark_all_used();
    }
    if let Some((c, _, co)) = b.children(i)?.first() {
        return Err(b.reject_child(o, c, co));
    }
    b.finish(i);
    Ok(spp as u32)
}
