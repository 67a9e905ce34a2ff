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
//! - **Rows for unseen lights**: lights whose reduced column is all zero after those rows get a
//!   second round of up to `unseen_rows` rows, at the film pixels their VPL projects to (a VSL
//!   lights the surface around itself, so the pixel that sees its position is where it is most
//!   likely to be seen). Lights still unseen are clustered by position
//!   ([`cluster::cluster_unseen`]) with a share of the columns proportional to their count, and
//!   their representatives are drawn by power: no light is left out of the estimate.
//! - **Slices** ([`slice`]): each block of the row grid refines the global clusters by the rows
//!   near it, as far as its predicted error asks (at most `slice_columns`), and draws its own
//!   representatives, so that occluded rooms are not served by one clustering decided elsewhere
//!   (LightSlice, Ou and Pellacini 2011).
//! - **Columns**: the representatives with their scales become a reduced light set (one per
//!   slice), which the ordinary render driver gathers at every pixel (in parallel over pixels;
//!   [`MrcsIntegrator`] picks the pixel's set). Emission and direct
//!   light are not matrix terms and are computed as without MRCS.
//!
//! The reduced matrix takes 12 bytes per light and row (f32 RGB); at 10⁵ lights and 256 rows,
//! 307 MB.

pub mod cluster;
pub mod slice;

use crate::vpl::VplSet;
use crate::vpl_integrator::{LightShape, SphereLights, VplIntegrator};
use cluster::{ReducedColumns, Representative, cluster_columns, pick_representatives};
use rayon::prelude::*;
use render::integrator::{Integrator, PixelSample, RayCounters, camera_sample};
use render::math::{Ray, Rgb, Vec3, luminance};
use render::sampling::Pcg32;
use render::sampling::rng::mix64;
use render::scene::Scene;
use slice::{
    FOOTPRINT_ROWS, LightPositions, Probes, RowMatrix, SliceColumns, SliceGrid,
    footprints_by_group, neighbour_rows, slice_representatives,
};
use std::collections::HashSet;
use std::time::Instant;

/// Most cone-integral samples per strategy at a slice's probes (a weighting of the lights, not
/// an estimate that is summed).
pub const PROBE_CONE_SAMPLES: u32 = 8;

/// Rows and columns of matrix row-column sampling.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MrcsConfig {
    /// Sampled rows (pixels); rounded to a grid of blocks over the image.
    pub rows: u32,
    /// Clusters, hence representative columns, per pass.
    pub columns: u32,
    /// Most second-round rows, placed at the film pixels of lights the first rows did not see.
    pub unseen_rows: u32,
    /// Unshadowed proxy rows appended to the reduced columns for clustering only (0: none).
    pub proxy_rows: u32,
    /// Defensive share δ of the representative probabilities: p_j = (1 − δ)‖ρ_j‖/Σ‖ρ‖ + δ/|C|
    /// (0: the paper's).
    pub defensive: f32,
    /// Most clusters per slice after the per-slice refinement ([`slice`]); 0: no slices, the
    /// global clustering serves every pixel.
    pub slice_columns: u32,
    /// Predicted relative error at which a slice's refinement stops before `slice_columns`:
    /// both the summed cluster cost over the slice's rows relative to the squared norm of their
    /// sums ([`cluster::refine_clusters`]) and the representatives' relative variance at the
    /// probes and held-out rows ([`slice::probe_error`]); 0: every slice refines to
    /// `slice_columns`.
    pub slice_tolerance: f32,
    /// Pixels per slice at which every light's contribution is evaluated without visibility
    /// (actual BSDFs and cone integral: one more weighting of the slice's representatives) and
    /// with it (the out-of-sample check of `slice_tolerance`); 0: none.
    pub slice_probes: u32,
    /// Rows nearest in first-hit position and normal that refine a slice's clustering, beside
    /// its own and those of the neighbouring blocks.
    pub slice_neighbours: u32,
    /// Hold the nearest rows that are not image neighbours out of a slice's refinement: they
    /// check the adaptive stop instead, as probes whose shadowed contributions the rows already
    /// computed (the stop over rows that chose the splits is in-sample, and at 10⁵ lights it
    /// stops too early). A slice left with nothing to check against (no such rows, no probes)
    /// refines to the cap.
    pub slice_held_out: bool,
    /// Salt of the generator that picks row pixels, centres, split lines and representatives (the
    /// rows' camera samples stay the render's): another stream is another MRCS draw of the same
    /// render, for measuring the spread of its error.
    pub stream: u64,
}

impl Default for MrcsConfig {
    /// 256 rows (a 16 × 16 grid on a square image) and 1024 columns: the 2007 paper's 300 / 900
    /// rounded to a square grid, with a few more columns because VSL columns of glossy receivers
    /// differ more than shadow-mapped point lights.
    /// No second round of rows (it finds few unseen lights for its cost: docs/results/mrcs.md),
    /// 256 proxy rows and δ = 0.2 (both measured there). No slices: they are more accurate per
    /// pass (at 10⁴ lights, a cap of 1 024 per slice gives relMSE against brute force below 0.01
    /// on every scene) and at equal time against `path` a render with them is no better
    /// (staircase2 relMSE 0.2012 against 0.2015 without, veach-bidir 0.0344 against 0.0343:
    /// docs/results/mrcs.md); 8 nearest rows besides the image neighbours when they are asked for,
    /// and refinement up to the cap only while the predicted error exceeds 5·10⁻⁴, with 2 probes
    /// per slice (at 10⁴ lights, from 256 global clusters, relMSE below 0.01 on every scene with
    /// 260–700 of a cap of 1 024 per slice: docs/results/mrcs.md). No held-out rows: at 10⁴
    /// lights they are worse than the probes; at 10⁵ lights (τ = 2.5·10⁻⁴, no probes, a cap of
    /// 4 096) they give relMSE below 0.01 at ≥ 5× the speed of brute force on every scene.
    fn default() -> Self {
        Self {
            rows: 256,
            columns: 1024,
            unseen_rows: 0,
            proxy_rows: 256,
            defensive: 0.2,
            slice_columns: 0,
            slice_tolerance: 5e-4,
            slice_probes: 2,
            slice_neighbours: 8,
            slice_held_out: false,
            stream: 0,
        }
    }
}

/// What one or more MRCS passes did, and where the time went.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MrcsStats {
    pub passes: u32,
    /// Rows and global clusters of the last pass.
    pub rows: u32,
    pub columns: u32,
    /// Representatives per slice in the last pass, averaged over its slices (0 without slices).
    pub slice_columns: u32,
    /// Second-round rows of the last pass (at the pixels of lights the first rows missed).
    pub unseen_rows: u32,
    /// Lights over all passes; those the first rows did not see; those no row saw (clustered by
    /// position and drawn by power).
    pub lights: u64,
    pub first_round_unseen: u64,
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
        self.slice_columns = o.slice_columns;
        self.unseen_rows = o.unseen_rows;
        self.lights += o.lights;
        self.first_round_unseen += o.first_round_unseen;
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
    let SliceGrid { gx, gy, .. } = SliceGrid::new(width, height, rows);
    let mut out = Vec::with_capacity((gx * gy) as usize);
    for by in 0..gy {
        let (y0, y1) = SliceGrid::block_range(by, gy, height);
        for bx in 0..gx {
            let (x0, x1) = SliceGrid::block_range(bx, gx, width);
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

/// Up to `max` film pixels, not already rows, that lights with zero `norm` project to (their VPL
/// positions through the pinhole camera), taken in a random order of those lights so that the
/// rows spread over them. Empty for cameras without a projection.
fn unseen_light_pixels(
    scene: &Scene,
    integrator: &VplIntegrator,
    norm: &[f32],
    (width, height): (u32, u32),
    rows: &[(u32, u32)],
    max: usize,
    rng: &mut Pcg32,
) -> Vec<(u32, u32)> {
    let camera = scene.camera.prepare(width, height);
    let mut unseen: Vec<u32> = (0..norm.len() as u32)
        .filter(|&j| !(norm[j as usize] > 0.0))
        .collect();
    // Fisher–Yates.
    for i in (1..unseen.len()).rev() {
        let k = ((rng.next_f32() * (i + 1) as f32) as usize).min(i);
        unseen.swap(i, k);
    }
    let mut taken: HashSet<(u32, u32)> = rows.iter().copied().collect();
    let mut out = Vec::new();
    for j in unseen {
        if out.len() >= max {
            break;
        }
        let Some(p) = camera.project(integrator.vpls.position[j as usize]) else {
            continue;
        };
        let (x, y) = (p.film_px.x.floor(), p.film_px.y.floor());
        if !(x >= 0.0 && y >= 0.0 && x < width as f32 && y < height as f32) {
            continue;
        }
        let pixel = (x as u32, y as u32);
        if taken.insert(pixel) {
            out.push(pixel);
        }
    }
    out
}

/// The surface point (position, geometric normal facing the camera) seen along the first
/// camera sample of each of `pixels` in the render with `seed`; `None` where the ray leaves the
/// scene.
fn first_hits(
    scene: &Scene,
    (width, height): (u32, u32),
    pixels: &[(u32, u32)],
    seed: u64,
) -> Vec<Option<(Vec3, Vec3)>> {
    let camera = scene.camera.prepare(width, height);
    pixels
        .par_iter()
        .map(|&(x, y)| {
            let cs = camera_sample(scene, &camera, (x, y, width, height), seed, 0);
            let hit = scene.accel.closest_hit(&cs.ray, cs.t_max)?;
            let sp = scene.surface_point(&hit);
            let n = if sp.ng.dot(cs.ray.dir) > 0.0 {
                -sp.ng
            } else {
                sp.ng
            };
            Some((sp.p, n))
        })
        .collect()
}

/// The first hits of about `count` pixels, one per block of a grid as the rows.
fn proxy_points(
    scene: &Scene,
    (width, height): (u32, u32),
    count: u32,
    seed: u64,
    rng: &mut Pcg32,
) -> Vec<(Vec3, Vec3)> {
    let pixels = row_pixels(width, height, count, rng);
    first_hits(scene, (width, height), &pixels, seed)
        .into_iter()
        .flatten()
        .collect()
}

/// |cos θ_light| · max(cos θ_point, 0) / max(d², r²): the unshadowed, BSDF-free transfer from a
/// light at `p` (normal `nl`, radius² `r2`) to a surface point `q` whose normal `nq` faces the
/// camera; 0 where the two coincide.
#[inline]
pub(crate) fn unshadowed_transfer(p: Vec3, nl: Vec3, r2: f32, q: Vec3, nq: Vec3) -> f32 {
    let d = q - p;
    let d2 = d.length_squared();
    if !(d2 > 0.0) {
        return 0.0;
    }
    let w = d / d2.sqrt();
    nl.dot(w).abs() * nq.dot(-w).max(0.0) / d2.max(r2).max(1e-12)
}

/// For each light, the unshadowed, BSDF-free transfer to `points` — cos θ_light · cos θ_point /
/// max(d², r²) with r the light's radius (0 for points) — scaled to the norm `norm` of its
/// reduced column, so that where lights light the same rows alike the proxy rows still tell
/// apart those whose footprints lie in different places (occluded interiors), and weigh as much
/// as the true rows. Zero for lights of zero norm. One scalar per point.
fn proxy_columns(
    integrator: &VplIntegrator,
    radius: &[f32],
    points: &[(Vec3, Vec3)],
    norm: &[f32],
) -> ReducedColumns {
    let n = integrator.vpls.len();
    let dim = points.len();
    let mut out = ReducedColumns::zeros(dim, n);
    out.data
        .par_chunks_mut(dim.max(1))
        .enumerate()
        .for_each(|(j, col)| {
            if !(norm[j] > 0.0) || dim == 0 {
                return;
            }
            let p = integrator.vpls.position[j];
            let nl = integrator.vpls.normal_shading[j];
            let r2 = radius.get(j).map_or(0.0, |r| r * r);
            let mut sq = 0.0f32;
            for (v, &(q, nq)) in col.iter_mut().zip(points) {
                let g = unshadowed_transfer(p, nl, r2, q, nq);
                *v = g;
                sq += g * g;
            }
            if sq > 0.0 && sq.is_finite() {
                let s = norm[j] / sq.sqrt();
                col.iter_mut().for_each(|v| *v *= s);
            } else {
                col.fill(0.0);
            }
        });
    out
}

/// Representatives with their radii and scales: the lights one pixel gathers.
pub struct LightSubset {
    pub vpls: VplSet,
    /// VSL radii of the representatives (empty for point lights).
    pub radius: Vec<f32>,
    pub scale: Vec<f32>,
}

impl LightSubset {
    fn of(integrator: &VplIntegrator, radius: &[f32], representatives: &[Representative]) -> Self {
        let chosen: Vec<u32> = representatives.iter().map(|r| r.light).collect();
        Self {
            vpls: integrator.vpls.subset(&chosen),
            radius: if radius.is_empty() {
                Vec::new()
            } else {
                chosen.iter().map(|&j| radius[j as usize]).collect()
            },
            scale: representatives.iter().map(|r| r.scale).collect(),
        }
    }

    /// `full` (the integrator the lights were reduced for) with this light set, its radii and
    /// scales.
    fn integrator<'a>(&'a self, full: &VplIntegrator<'a>) -> VplIntegrator<'a> {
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

/// The reduced light sets of one pass: the global clustering's representatives and, with
/// slices, each slice's own.
pub struct ReducedLights {
    pub global: LightSubset,
    /// One set per slice of `grid` (empty without slices).
    pub slices: Vec<LightSubset>,
    pub grid: SliceGrid,
    pub stats: MrcsStats,
}

impl ReducedLights {
    /// The integrator that gathers, at each pixel, only its slice's representatives, scaled.
    pub fn integrator<'a>(&'a self, full: &VplIntegrator<'a>) -> MrcsIntegrator<'a> {
        MrcsIntegrator {
            global: self.global.integrator(full),
            slices: self.slices.iter().map(|s| s.integrator(full)).collect(),
            grid: self.grid,
        }
    }
}

/// The columns of a pass: each pixel's samples gather its slice's representatives; a radiance
/// query without a pixel gathers the global clustering's.
pub struct MrcsIntegrator<'a> {
    pub global: VplIntegrator<'a>,
    pub slices: Vec<VplIntegrator<'a>>,
    pub grid: SliceGrid,
}

impl Integrator for MrcsIntegrator<'_> {
    fn radiance(
        &self,
        scene: &Scene,
        ray: &Ray,
        t_max: f32,
        rng: &mut Pcg32,
        counters: &mut RayCounters,
    ) -> Rgb {
        self.global.radiance(scene, ray, t_max, rng, counters)
    }

    fn sample_radiance(
        &self,
        scene: &Scene,
        ray: &Ray,
        t_max: f32,
        sample: PixelSample,
        rng: &mut Pcg32,
        counters: &mut RayCounters,
    ) -> Rgb {
        let gather = self
            .slices
            .get(self.grid.slice_of(sample.pixel))
            .unwrap_or(&self.global);
        gather.sample_radiance(scene, ray, t_max, sample, rng, counters)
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
    let mut rng = Pcg32::new(
        mix64(render_seed ^ 0x6d72_6373 ^ mix64(config.stream)),
        0x00c0_1a55,
    );
    let n = integrator.vpls.len();
    let mut pixels = row_pixels(width, height, config.rows, &mut rng);
    let first_rows = pixels.len();
    let (mut columns, mut row_counters) =
        reduced_matrix(scene, integrator, (width, height), &pixels, render_seed);
    let mut norm = columns.norms();
    let first_round_unseen = norm.iter().filter(|&&x| !(x > 0.0)).count() as u64;
    if first_round_unseen > 0 && config.unseen_rows > 0 {
        let extra = unseen_light_pixels(
            scene,
            integrator,
            &norm,
            (width, height),
            &pixels,
            config.unseen_rows as usize,
            &mut rng,
        );
        if !extra.is_empty() {
            let (more, counters) =
                reduced_matrix(scene, integrator, (width, height), &extra, render_seed);
            row_counters.add(&counters);
            columns = columns.stacked(&more);
            pixels.extend(extra);
            norm = columns.norms();
        }
    }
    let rows_s = t0.elapsed().as_secs_f64();

    let t1 = Instant::now();
    // Clustering sees the rows and, if asked, unshadowed proxy rows; representatives are drawn
    // by the rows' norm alone.
    let row_columns = columns;
    let stacked = if config.proxy_rows > 0 {
        let points = proxy_points(
            scene,
            (width, height),
            config.proxy_rows,
            render_seed,
            &mut rng,
        );
        let proxy = proxy_columns(integrator, radius, &points, &norm);
        Some(row_columns.stacked(&proxy))
    } else {
        None
    };
    let columns = stacked.as_ref().unwrap_or(&row_columns);
    let cluster_norm = match &stacked {
        Some(c) => c.norms(),
        None => norm.clone(),
    };
    let unseen: Vec<u32> = (0..n as u32)
        .filter(|&j| !(norm[j as usize] > 0.0))
        .collect();
    // Unseen lights get columns in proportion to their count (at least one, so that none is
    // left out), the seen ones the rest.
    let target = config.columns.max(1) as usize;
    let unseen_columns = if unseen.is_empty() {
        0
    } else {
        ((target as f64 * unseen.len() as f64 / n as f64).round() as usize)
            .clamp(1, unseen.len())
            .min(target.saturating_sub(1).max(1))
    };
    let mut clusters = cluster_columns(
        columns,
        &cluster_norm,
        target.saturating_sub(unseen_columns).max(1),
        &mut rng,
    );
    let matrix_bytes = (columns.data.len() * std::mem::size_of::<f32>()) as u64;
    drop(stacked);
    let position: Vec<[f32; 3]> = integrator
        .vpls
        .position
        .iter()
        .map(|p| p.to_array())
        .collect();
    clusters.extend(cluster::cluster_unseen(&position, &unseen, unseen_columns));
    // Selection weight: the reduced-column norm where a row saw the light (the paper), its
    // power's luminance where none did.
    let mut weight = norm;
    for &j in &unseen {
        weight[j as usize] = luminance(integrator.vpls.power[j as usize]);
    }
    let representatives: Vec<Representative> =
        pick_representatives(&weight, &clusters, config.defensive, &mut rng);
    let global = LightSubset::of(integrator, radius, &representatives);

    // Slices: the first-round rows' blocks, each refining the global clusters by its nearby rows
    // — unless no row saw any light (then no local row could refine anything, and the global
    // clustering by position serves every pixel).
    let grid = SliceGrid::new(width, height, config.rows);
    let slices: Vec<LightSubset> = if config.slice_columns > 0
        && grid.len() == first_rows
        && unseen.len() < n
    {
        let hits = first_hits(scene, (width, height), &pixels[..first_rows], render_seed);
        // A length of a tenth of the scene's radius weighs as much as a right angle of normals.
        let neighbours = neighbour_rows(
            &grid,
            &hits,
            0.1 * scene.bounding_sphere.1,
            config.slice_neighbours as usize,
        );
        // Every pixel's first hit, by slice, for the footprints.
        let mut slice_points: Vec<Vec<(Vec3, Vec3)>> = vec![Vec::new(); grid.len()];
        let all: Vec<(u32, u32)> = (0..height)
            .flat_map(|y| (0..width).map(move |x| (x, y)))
            .collect();
        for (&px, hit) in all
            .iter()
            .zip(first_hits(scene, (width, height), &all, render_seed))
        {
            if let Some(h) = hit {
                slice_points[grid.slice_of(px)].push(h);
            }
        }
        // The slices see the lights in the global clusters' order — position p is light
        // order[p], each global cluster a run of positions — so that while a cluster is split
        // its columns lie together in memory (in light order they are scattered over tens of
        // MB, and every split waited on the cache misses).
        let order: Vec<u32> = clusters.concat();
        debug_assert_eq!(order.len(), n, "the global clusters partition the lights");
        let mut start = 0u32;
        let clusters_at: Vec<Vec<u32>> = clusters
            .iter()
            .map(|c| {
                start += c.len() as u32;
                (start - c.len() as u32..start).collect()
            })
            .collect();
        let in_order = |v: &[f32]| -> Vec<f32> { order.iter().map(|&j| v[j as usize]).collect() };
        let power: Vec<f32> = order
            .iter()
            .map(|&j| luminance(integrator.vpls.power[j as usize]))
            .collect();
        let at = |v: &[Vec3]| -> Vec<Vec3> { order.iter().map(|&j| v[j as usize]).collect() };
        let lights = LightPositions::new(
            &at(&integrator.vpls.position),
            &at(&integrator.vpls.normal_shading),
            &power,
            &if radius.is_empty() {
                Vec::new()
            } else {
                in_order(radius)
            },
        );
        let fallback = in_order(&weight);
        let salt = (u64::from(rng.next_u32()) << 32) | u64::from(rng.next_u32());
        let by_row = RowMatrix::in_order(&row_columns, first_rows, &order);
        drop(row_columns);
        let camera = scene.camera.prepare(width, height);
        // The probes' cone integrals with fewer samples: they weigh lights, they are not summed.
        let probe_integrator = VplIntegrator {
            lights: match integrator.lights {
                LightShape::Spheres(s) => LightShape::Spheres(SphereLights {
                    max_samples: s.max_samples.min(PROBE_CONE_SAMPLES),
                    ..s
                }),
                points => points,
            },
            ..*integrator
        };
        neighbours
            .par_iter()
            .enumerate()
            // Each worker's slices share one SliceColumns' storage.
            .map_init(SliceColumns::default, |local, (s, rows)| {
                let mut rng = Pcg32::new(mix64(salt ^ mix64(s as u64)), 0x5_11ce);
                let (footprints, footprint_rows) =
                    footprints_by_group(&lights, &slice_points[s], FOOTPRINT_ROWS);
                let (fit, held_out): (Vec<usize>, Vec<usize>) = if config.slice_held_out {
                    rows.iter().partition(|&&t| grid.adjacent(s, t))
                } else {
                    (rows.clone(), Vec::new())
                };
                local.rebuild(&by_row, &fit, &footprint_rows);
                let mut probes = Probes {
                    unshadowed: Vec::new(),
                    shadowed: held_out.iter().map(|&t| by_row.row_luminance(t)).collect(),
                };
                if config.slice_probes > 0 {
                    // Every light's contribution, without and with visibility, at a few random
                    // pixels of the slice, along their first camera samples of the render (as
                    // the rows).
                    let (bx, by) = ((s as u32) % grid.gx, (s as u32) / grid.gx);
                    let (x0, x1) = SliceGrid::block_range(bx, grid.gx, width);
                    let (y0, y1) = SliceGrid::block_range(by, grid.gy, height);
                    let mut counters = RayCounters::default();
                    for _ in 0..config.slice_probes {
                        let (mut unshadowed, mut shadowed) = (vec![0.0f32; n], vec![0.0f32; n]);
                        let x = x0 + ((rng.next_f32() * (x1 - x0) as f32) as u32).min(x1 - x0 - 1);
                        let y = y0 + ((rng.next_f32() * (y1 - y0) as f32) as u32).min(y1 - y0 - 1);
                        let cs =
                            camera_sample(scene, &camera, (x, y, width, height), render_seed, 0);
                        let mut cs_rng = cs.rng;
                        probe_integrator.add_probe_luminance(
                            scene,
                            &cs.ray,
                            cs.t_max,
                            &mut cs_rng,
                            &mut counters,
                            (&mut unshadowed, &mut shadowed),
                        );
                        probes.unshadowed.push(in_order(&unshadowed));
                        probes.shadowed.push(in_order(&shadowed));
                    }
                }
                let mut reps = slice_representatives(
                    &clusters_at,
                    local,
                    &probes,
                    &footprints,
                    &fallback,
                    config.slice_columns as usize,
                    if config.slice_held_out && probes.shadowed.is_empty() {
                        0.0
                    } else {
                        config.slice_tolerance as f64
                    },
                    config.defensive,
                    &mut rng,
                );
                for r in reps.iter_mut() {
                    r.light = order[r.light as usize];
                }
                reps.sort_unstable_by_key(|r| r.light);
                LightSubset::of(integrator, radius, &reps)
            })
            .collect()
    } else {
        Vec::new()
    };
    let cluster_s = t1.elapsed().as_secs_f64();

    let slice_columns = if slices.is_empty() {
        0
    } else {
        let total: usize = slices.iter().map(|s| s.scale.len()).sum();
        (total as f64 / slices.len() as f64).round() as u32
    };
    ReducedLights {
        global,
        slices,
        grid,
        stats: MrcsStats {
            passes: 1,
            rows: first_rows as u32,
            columns: representatives.len() as u32,
            slice_columns,
            unseen_rows: (pixels.len() - first_rows) as u32,
            lights: n as u64,
            first_round_unseen,
            unseen_lights: unseen.len() as u64,
            rows_s,
            cluster_s,
            columns_s: 0.0,
            matrix_bytes,
            row_counters,
        },
    }
}
