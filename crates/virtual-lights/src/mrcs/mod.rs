//! Matrix row-column sampling (Hašan, Pellacini, Bala, SIGGRAPH 2007; docs/algorithms.md §6): the
//! many-light part of the image is the sum of the columns of a pixels × lights matrix; a few
//! sampled rows tell which lights look alike, the lights are clustered
//! ([`crate::mrcs::cluster`]), and one scaled representative per cluster is gathered at every
//! pixel.
//!
//! - **Rows**: the image is cut into a grid of about `rows` blocks and one random pixel of each
//!   block is a row. Its entry for light j is the contribution of j along the pixel's first
//!   camera sample of the render (same film position, same generator), computed by
//!   [`VplIntegrator::add_light_contributions`] — the same code as the brute-force gather,
//!   visibility included.
//! - **Columns**: the representatives with their scales become a reduced light set, which the
//!   ordinary render driver gathers at every pixel (in parallel over pixels). Emission and direct
//!   light are not matrix terms and are computed as without MRCS.
//!
//! The reduced matrix takes 12 bytes per light and row (f32 RGB); at 10⁵ lights and 256 rows,
//! 307 MB.

pub mod cluster;

use crate::vpl::VplSet;
use crate::vpl_integrator::{LightShape, SphereLights, VplIntegrator};
use cluster::{ReducedColumns, Representative, cluster_columns, pick_representatives};
use rayon::prelude::*;
use render::integrator::{RayCounters, camera_sample};
use render::math::Rgb;
use render::sampling::Pcg32;
use render::sampling::rng::mix64;
use render::scene::Scene;
use std::time::Instant;

/// Rows and columns of matrix row-column sampling.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MrcsConfig {
    /// Sampled rows (pixels); rounded to a grid of blocks over the image.
    pub rows: u32,
    /// Clusters, hence representative columns, per pass.
    pub columns: u32,
}

impl Default for MrcsConfig {
    /// 256 rows (a 16 × 16 grid on a square image) and 1024 columns: the 2007 paper's 300 / 900
    /// rounded to a square grid, with a few more columns because VSL columns of glossy receivers
    /// differ more than shadow-mapped point lights.
    fn default() -> Self {
        Self {
            rows: 256,
            columns: 1024,
        }
    }
}

/// What one or more MRCS passes did, and where the time went.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MrcsStats {
    pub passes: u32,
    /// Rows and representative columns of the last pass.
    pub rows: u32,
    pub columns: u32,
    /// Lights over all passes, and those of them no row saw (left out: MRCS's bias).
    pub lights: u64,
    pub unseen_lights: u64,
    pub rows_s: f64,
    pub cluster_s: f64,
    pub columns_s: f64,
    /// Size of the largest reduced matrix.
    pub matrix_bytes: u64,
    /// Rays cast for the rows.
    pub row_counters: RayCounters,
}

impl MrcsStats {
    pub fn add(&mut self, o: &MrcsStats) {
        self.passes += o.passes;
        self.rows = o.rows;
        self.columns = o.columns;
        self.lights += o.lights;
        self.unseen_lights += o.unseen_lights;
        self.rows_s += o.rows_s;
        self.cluster_s += o.cluster_s;
        self.columns_s += o.columns_s;
        self.matrix_bytes = self.matrix_bytes.max(o.matrix_bytes);
        self.row_counters.add(&o.row_counters);
    }
}

/// The row pixels: a `gx × gy` grid of blocks (gx·gy ≈ `rows`, blocks about square) and one
/// uniformly chosen pixel per block, in row-major block order.
pub fn row_pixels(width: u32, height: u32, rows: u32, rng: &mut Pcg32) -> Vec<(u32, u32)> {
    let rows = rows.max(1) as f64;
    let aspect = width as f64 / height as f64;
    let gx = ((rows * aspect).sqrt().round() as u32).clamp(1, width);
    let gy = ((rows / gx as f64).round() as u32).clamp(1, height);
    let mut out = Vec::with_capacity((gx * gy) as usize);
    for by in 0..gy {
        let (y0, y1) = (by * height / gy, (by + 1) * height / gy);
        for bx in 0..gx {
            let (x0, x1) = (bx * width / gx, (bx + 1) * width / gx);
            let x = x0 + ((rng.next_f32() * (x1 - x0) as f32) as u32).min(x1 - x0 - 1);
            let y = y0 + ((rng.next_f32() * (y1 - y0) as f32) as u32).min(y1 - y0 - 1);
            out.push((x, y));
        }
    }
    out
}

/// The reduced matrix: for each light, its contributions (RGB) at each row pixel, along the
/// pixel's first camera sample of the render with `seed` — the very entries of the matrix whose
/// columns the render sums. Rows are computed in parallel.
pub fn reduced_matrix(
    scene: &Scene,
    integrator: &VplIntegrator,
    (width, height): (u32, u32),
    pixels: &[(u32, u32)],
    seed: u64,
) -> (ReducedColumns, RayCounters) {
    let n = integrator.vpls.len();
    let camera = scene.camera.prepare(width, height);
    let mut columns = ReducedColumns::zeros(3 * pixels.len(), n);
    let mut counters = RayCounters::default();
    // A few rows per thread at a time, so that only these rows are held twice.
    let chunk = 2 * rayon::current_num_threads().max(1);
    for (c, chunk_pixels) in pixels.chunks(chunk).enumerate() {
        let rows: Vec<(Vec<Rgb>, RayCounters)> = chunk_pixels
            .par_iter()
            .map(|&(x, y)| {
                // The row's shading point only: the filter weight does not enter the columns.
                let cs = camera_sample(scene, &camera, (x, y, width, height), seed, 0);
                let (ray, t_max, mut rng) = (cs.ray, cs.t_max, cs.rng);
                let mut row = vec![Rgb::ZERO; n];
                let mut local = RayCounters::default();
                integrator
                    .add_light_contributions(scene, &ray, t_max, &mut rng, &mut local, &mut row);
                for v in row.iter_mut() {
                    if !v.is_finite() {
                        *v = Rgb::ZERO;
                    }
                }
                (row, local)
            })
            .collect();
        for (k, (row, local)) in rows.into_iter().enumerate() {
            counters.add(&local);
            let offset = 3 * (c * chunk + k);
            for (j, v) in row.iter().enumerate() {
                let col = columns.column_mut(j);
                col[offset] = v[0];
                col[offset + 1] = v[1];
                col[offset + 2] = v[2];
            }
        }
    }
    (columns, counters)
}

/// The reduced light set of one pass: representatives with their radii and scales.
pub struct ReducedLights {
    pub vpls: VplSet,
    /// VSL radii of the representatives (empty for point lights).
    pub radius: Vec<f32>,
    pub scale: Vec<f32>,
    pub stats: MrcsStats,
}

impl ReducedLights {
    /// The integrator that gathers only the representatives, scaled: `full` (the integrator the
    /// lights were reduced for) with this light set, its radii and scales.
    pub fn integrator<'a>(&'a self, full: &VplIntegrator<'a>) -> VplIntegrator<'a> {
        let lights = match full.lights {
            LightShape::Spheres(s) => LightShape::Spheres(SphereLights {
                radius: &self.radius,
                ..s
            }),
            points => points,
        };
        VplIntegrator {
            vpls: &self.vpls,
            lights,
            light_scale: Some(&self.scale),
            ..*full
        }
    }
}

/// Rows, clustering and representatives for the lights of `integrator` (whose `light_scale`
/// must be `None`), for the render of `(width, height)` with seed `render_seed`: the rows are
/// that render's first camera samples, and the seed also fixes row pixels, clustering and
/// representatives.
pub fn reduce_lights(
    scene: &Scene,
    integrator: &VplIntegrator,
    radius: &[f32],
    config: &MrcsConfig,
    (width, height): (u32, u32),
    render_seed: u64,
) -> ReducedLights {
    let t0 = Instant::now();
    let mut rng = Pcg32::new(mix64(render_seed ^ 0x6d72_6373), 0x00c0_1a55);
    let pixels = row_pixels(width, height, config.rows, &mut rng);
    let (columns, row_counters) =
        reduced_matrix(scene, integrator, (width, height), &pixels, render_seed);
    let norm = columns.norms();
    let rows_s = t0.elapsed().as_secs_f64();

    let t1 = Instant::now();
    let clusters = cluster_columns(&columns, &norm, config.columns as usize, &mut rng);
    let matrix_bytes = (columns.data.len() * std::mem::size_of::<f32>()) as u64;
    drop(columns);
    let representatives: Vec<Representative> = pick_representatives(&norm, &clusters, &mut rng);
    let cluster_s = t1.elapsed().as_secs_f64();

    let chosen: Vec<u32> = representatives.iter().map(|r| r.light).collect();
    let unseen = norm.iter().filter(|&&x| !(x > 0.0)).count() as u64;
    ReducedLights {
        vpls: integrator.vpls.subset(&chosen),
        radius: if radius.is_empty() {
            Vec::new()
        } else {
            chosen.iter().map(|&j| radius[j as usize]).collect()
        },
        scale: representatives.iter().map(|r| r.scale).collect(),
        stats: MrcsStats {
            passes: 1,
            rows: pixels.len() as u32,
            columns: representatives.len() as u32,
            lights: integrator.vpls.len() as u64,
            unseen_lights: unseen,
            rows_s,
            cluster_s,
            columns_s: 0.0,
            matrix_bytes,
            row_counters,
        },
    }
}
