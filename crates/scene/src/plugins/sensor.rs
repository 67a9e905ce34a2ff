//! The `perspective` sensor with its nested `film` (`hdrfilm`), reconstruction filter
//! (`box`, `tent`, `gaussian`) and `sampler` (its `sample_count` is the spp), with Mitsuba 3's
//! parameters and defaults: `fov` along `fov_axis` (or a 35 mm `focal_length`, default 50mm,
//! along the diagonal), `near_clip` 1e-2, `far_clip` 1e4; film 768×576; box radius 0.5, tent
//! radius 1, gaussian σ 0.5 cut at 4σ; 4 samples per pixel.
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

use render::camera::{FovAxis, PerspectiveCamera};
use render::film::{FilmDesc, ReconstructionFilter};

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
    pub camera: PerspectiveCamera,
    /// Film size and filter.
    pub film: FilmDesc,
    /// Samples per pixel.
    pub spp: u32,
}

/// Builds sensor object `i`.
pub fn build(b: &mut Builder, i: usize) -> Result<SensorDesc> {
    let o = b.object(i)?;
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
        camera: PerspectiveCamera {
            world_from_camera,
            fov_deg: fov_deg as f32,
            fov_axis,
            near_clip: near_clip as f32,
            far_clip: far_clip as f32,
        },
        film: film.unwrap_or_default(),
        spp: spp.unwrap_or(DEFAULT_SAMPLE_COUNT),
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
