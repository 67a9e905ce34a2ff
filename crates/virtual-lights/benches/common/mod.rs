//! What the many-light benchmarks share: medians and the light-path count for a VPL target.

use render::scene::Scene;
use virtual_lights::{LightTracer, trace_vpls};

pub fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Mean VPLs per light path of `scene` (from 10 000 calibration paths): VPLs per path depend on
/// the scene's albedo, so a target VPL count needs this many paths per VPL.
pub fn vpls_per_path(scene: &Scene, max_bounce: u32) -> f64 {
    let calibration = trace_vpls(
        scene,
        &LightTracer {
            n_paths: 10_000,
            max_bounce,
        },
        1,
        1,
    );
    (calibration.len() as f64 / 10_000.0).max(1e-3)
}
