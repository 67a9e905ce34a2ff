//! The integrator flags of `render`: each is an override of the integrator property of the same
//! name with underscores (`--radius-fraction 0.1` is `radius_fraction = 0.1`), so flags and
//! scene-file properties are read and checked by the same code, and a flag the integrator does
//! not take is an error naming the ones it does.

use clap::Args;
pub use manylight::session::flag;
use render::integrator::params::Param;

/// Options of the integrators (also readable from `<integrator>` properties of the same names
/// with underscores).
#[derive(Args, Clone, Default)]
pub struct IntegratorFlags {
    /// Light paths traced per pass (default 1024).
    #[arg(long, help_heading = "vpl and vsl")]
    vpls: Option<String>,
    /// Fraction of each pixel's camera samples that gather the virtual lights, evenly spread
    /// and weighted by its inverse (unbiased); direct light is computed at every sample, so more
    /// --spp at a lower fraction buys anti-aliasing and direct light cheaply (default 1).
    #[arg(long, help_heading = "vpl and vsl")]
    gather_fraction: Option<String>,
    /// How lights are summed at each pixel, `brute` (every light) or `mrcs` (matrix row-column
    /// sampling: one scaled representative per cluster of lights) (default brute).
    #[arg(long, help_heading = "vpl and vsl")]
    gather: Option<String>,
    /// mrcs: sampled rows (pixels) per pass, rounded to a grid over the image (default 256).
    #[arg(long, help_heading = "vpl and vsl")]
    rows: Option<String>,
    /// mrcs: global clusters of the lights, which each slice refines (default 1024).
    #[arg(long, help_heading = "vpl and vsl")]
    columns: Option<String>,
    /// mrcs: most second-round rows, at the pixels of lights the first rows did not see
    /// (default 0: no second round).
    #[arg(long, help_heading = "vpl and vsl")]
    unseen_rows: Option<String>,
    /// mrcs: clusters per slice (one block of the row grid) after refining the global
    /// clustering by the rows near the slice; each pixel gathers its slice's representatives
    /// (default 0: no slices, every pixel gathers the global clusters; slices are more accurate
    /// per pass, but at equal time no better: docs/results/mrcs.md).
    #[arg(long, help_heading = "vpl and vsl")]
    slice_columns: Option<String>,
    /// mrcs: a slice refines only until the predicted relative error of its representatives,
    /// over its rows and at its probes, is at most this; --slice-columns is the cap (default
    /// 0.0005; 0: always to the cap).
    #[arg(long, help_heading = "vpl and vsl")]
    slice_tolerance: Option<String>,
    /// mrcs: probe pixels per slice, whose unshadowed contributions weigh the slice's
    /// representatives and whose shadowed ones check its error (default 2).
    #[arg(long, help_heading = "vpl and vsl")]
    slice_probes: Option<String>,
    /// mrcs: hold a slice's nearest rows that are not image neighbours out of its refinement;
    /// they check --slice-tolerance instead (a slice with nothing to check refines to the cap).
    #[arg(long, help_heading = "vpl and vsl")]
    slice_held_out: bool,
    /// vpl: relax the clamp per pass, B_t = B_0 · t^β; vsl: shrink the radii per pass.
    #[arg(long, help_heading = "vpl and vsl")]
    progressive: bool,
    /// VPL emission, `full` BSDF or `diffuse` part only (default full).
    #[arg(long, help_heading = "vpl")]
    emission: Option<String>,
    /// Clamping, `none`, `geometry` or `contribution` (default none).
    #[arg(long, help_heading = "vpl")]
    clamp: Option<String>,
    /// Clamp bound B (default derived from the scene size, see README).
    #[arg(long, help_heading = "vpl")]
    clamp_value: Option<String>,
    /// β of --progressive (default 2/3).
    #[arg(long, help_heading = "vpl")]
    clamp_growth: Option<String>,
    /// Recover the energy the geometry clamp removes (Kollig–Keller bias compensation).
    #[arg(long, help_heading = "vpl")]
    compensate: bool,
    /// Radius rule, `knn` (scale × distance to the k-th nearest VPL) or `global` (fraction ×
    /// scene radius) (default knn).
    #[arg(long, help_heading = "vsl")]
    radius: Option<String>,
    /// k of --radius knn (default 10).
    #[arg(long, help_heading = "vsl")]
    knn: Option<String>,
    /// Scale s of --radius knn (default 1).
    #[arg(long, help_heading = "vsl")]
    radius_scale: Option<String>,
    /// Fraction p of the scene's bounding radius for --radius global (default 0.05).
    #[arg(long, help_heading = "vsl")]
    radius_fraction: Option<String>,
    /// Most cone-integral samples per strategy and light (default 64).
    #[arg(long, help_heading = "vsl")]
    vsl_samples: Option<String>,
    /// Light-cache vertices connected to each camera vertex, 0 for path tracing only (default:
    /// chosen by a pilot, with --light-paths).
    #[arg(long, help_heading = "mis")]
    connections: Option<String>,
    /// Light paths per camera sample of a pass, for --connections (default 1).
    #[arg(long, help_heading = "mis")]
    light_paths: Option<String>,
    /// Merge the connection pairs as virtual spherical lights: off, on (beside the other
    /// strategies, by MIS) or only (vsl's estimator); with --connections (default off).
    #[arg(long, help_heading = "mis")]
    merge: Option<String>,
    /// Radius of the merges' spheres in the first pass, as a fraction of the scene's bounding
    /// radius; they shrink over passes (default 0.05).
    #[arg(long, help_heading = "mis")]
    merge_radius: Option<String>,
}

impl IntegratorFlags {
    /// The flags given, as property overrides whose origin is the flag.
    pub fn overrides(&self) -> Vec<Param> {
        let text = [
            ("vpls", &self.vpls),
            ("gather_fraction", &self.gather_fraction),
            ("gather", &self.gather),
            ("rows", &self.rows),
            ("columns", &self.columns),
            ("unseen_rows", &self.unseen_rows),
            ("slice_columns", &self.slice_columns),
            ("slice_tolerance", &self.slice_tolerance),
            ("slice_probes", &self.slice_probes),
            ("emission", &self.emission),
            ("clamp", &self.clamp),
            ("clamp_value", &self.clamp_value),
            ("clamp_growth", &self.clamp_growth),
            ("radius", &self.radius),
            ("knn", &self.knn),
            ("radius_scale", &self.radius_scale),
            ("radius_fraction", &self.radius_fraction),
            ("vsl_samples", &self.vsl_samples),
            ("connections", &self.connections),
            ("light_paths", &self.light_paths),
            ("merge", &self.merge),
            ("merge_radius", &self.merge_radius),
        ];
        let switches = [
            ("progressive", self.progressive),
            ("compensate", self.compensate),
            ("slice_held_out", self.slice_held_out),
        ];
        text.into_iter()
            .filter_map(|(name, v)| v.as_ref().map(|v| flag(name, v)))
            .chain(
                switches
                    .into_iter()
                    .filter(|(_, on)| *on)
                    .map(|(name, _)| flag(name, "true")),
            )
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::{ArgAction, Command};

    /// The Python package takes the integrator options from `session::INTEGRATOR_OPTIONS`: it
    /// must list exactly these flags, switches as switches, or one side would accept what the
    /// other refuses.
    #[test]
    fn session_lists_every_integrator_flag() {
        let cmd = IntegratorFlags::augment_args(Command::new("render"));
        let mut flags: Vec<(String, bool)> = cmd
            .get_arguments()
            .map(|a| {
                let switch = matches!(a.get_action(), ArgAction::SetTrue);
                (a.get_id().as_str().to_string(), switch)
            })
            .collect();
        let mut listed: Vec<(String, bool)> = manylight::session::INTEGRATOR_OPTIONS
            .iter()
            .map(|(n, s)| (n.to_string(), *s))
            .collect();
        flags.sort();
        listed.sort();
        assert_eq!(flags, listed);
    }
}
