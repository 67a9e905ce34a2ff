//! Clustering and representatives of matrix row-column sampling on synthetic reduced matrices
//! (docs/algorithms.md §6.9 tests (i)–(iii) at the matrix level; the image-level tests are in
//! `mrcs_images.rs`).

use render::sampling::Pcg32;
use virtual_lights::mrcs::cluster::{
    ReducedColumns, cluster_columns, cluster_unseen, dot, pick_representatives, predicted_error,
    refine_clusters,
};
use virtual_lights::mrcs::slice::{Probes, RowMatrix, SliceColumns, slice_representatives};

/// `n` columns of length `dim` with entries from `entry(light, k)`.
fn columns(n: usize, dim: usize, mut entry: impl FnMut(usize, usize) -> f32) -> ReducedColumns {
    let mut c = ReducedColumns::zeros(dim, n);
    for j in 0..n {
        for (k, x) in c.column_mut(j).iter_mut().enumerate() {
            *x = entry(j, k);
        }
    }
    c
}

/// Random non-negative columns: a few "families" (shared direction) times a per-light factor,
/// plus noise — the structure MRCS relies on.
fn family_columns(n: usize, dim: usize, families: usize, seed: u64) -> ReducedColumns {
    let mut rng = Pcg32::new(seed, 1);
    let directions: Vec<Vec<f32>> = (0..families)
        .map(|_| (0..dim).map(|_| rng.next_f32()).collect())
        .collect();
    let picks: Vec<(usize, f32)> = (0..n)
        .map(|_| {
            let f = ((rng.next_f32() * families as f32) as usize).min(families - 1);
            (f, 0.1 + rng.next_f32())
        })
        .collect();
    let mut noise = Pcg32::new(seed, 2);
    columns(n, dim, |j, k| {
        let (f, s) = picks[j];
        s * directions[f][k] + 0.05 * noise.next_f32()
    })
}

/// Σ_j of all columns (f64).
fn total(c: &ReducedColumns, members: impl Iterator<Item = usize>) -> Vec<f64> {
    let mut t = vec![0.0f64; c.dim];
    for j in members {
        for (s, &x) in t.iter_mut().zip(c.column(j)) {
            *s += x as f64;
        }
    }
    t
}

#[test]
fn clusters_partition_the_seen_columns_into_the_requested_count() {
    // Columns 0, 7, 14, … are zero: unseen lights, left out of every cluster.
    let base = family_columns(300, 24, 5, 3);
    let c = columns(
        300,
        24,
        |j, k| {
            if j % 7 == 0 { 0.0 } else { base.column(j)[k] }
        },
    );
    let norm = c.norms();
    for target in [1, 2, 10, 50, 257] {
        let clusters = cluster_columns(&c, &norm, target, &mut Pcg32::new(9, target as u64));
        assert_eq!(clusters.len(), target, "asked for {target}");
        let mut all: Vec<u32> = clusters.concat();
        all.sort_unstable();
        let seen: Vec<u32> = (0..300).filter(|j| j % 7 != 0).collect();
        assert_eq!(
            all, seen,
            "every seen column exactly once ({target} clusters)"
        );
    }
    // As many clusters as seen columns (or more): singletons, each its own representative.
    let clusters = cluster_columns(&c, &norm, 300, &mut Pcg32::new(9, 0));
    assert!(clusters.iter().all(|m| m.len() == 1));
    let reps = pick_representatives(&norm, &clusters, 0.0, &mut Pcg32::new(1, 1));
    assert_eq!(reps.len(), 257);
    assert!(reps.iter().all(|r| r.scale == 1.0));
}

/// Columns that are exact multiples of a few directions cluster with zero cost: with as many
/// clusters as directions, one scaled representative per cluster reproduces the total exactly
/// (to f32 rounding) for every draw.
#[test]
fn parallel_columns_are_reproduced_by_one_representative() {
    let dirs = [
        [1.0f32, 0.0, 2.0, 0.5],
        [0.0, 3.0, 0.1, 0.0],
        [0.2, 0.2, 0.0, 1.0],
    ];
    let c = columns(90, 4, |j, k| {
        dirs[j % 3][k] * (1.0 + (j as f32 * 0.37).sin().abs())
    });
    let norm = c.norms();
    let clusters = cluster_columns(&c, &norm, 3, &mut Pcg32::new(4, 4));
    let exact = total(&c, 0..90);
    for draw in 0..20 {
        let reps = pick_representatives(&norm, &clusters, 0.0, &mut Pcg32::new(draw, 7));
        let mut estimate = [0.0f64; 4];
        for r in &reps {
            for (e, &x) in estimate.iter_mut().zip(c.column(r.light as usize)) {
                *e += r.scale as f64 * x as f64;
            }
        }
        for k in 0..4 {
            assert!(
                (estimate[k] - exact[k]).abs() <= 1e-4 * exact[k].abs().max(1.0),
                "draw {draw}, entry {k}: {} vs {}",
                estimate[k],
                exact[k]
            );
        }
    }
}

/// For a fixed clustering, the mean of the scaled representatives over independent draws
/// converges to the sum of all columns: 4000 draws (seeds 0…3999), every entry within 4
/// standard errors of the draws' mean (the SE from the draws' own spread).
#[test]
fn representative_draws_are_unbiased_for_a_fixed_clustering() {
    let c = family_columns(400, 12, 6, 11);
    let norm = c.norms();
    let clusters = cluster_columns(&c, &norm, 20, &mut Pcg32::new(2, 2));
    let exact = total(&c, 0..400);
    let draws = 4000u64;
    let mut sum = vec![0.0f64; c.dim];
    let mut sum_sq = vec![0.0f64; c.dim];
    for d in 0..draws {
        let reps = pick_representatives(&norm, &clusters, 0.0, &mut Pcg32::new(d, 3));
        let mut est = vec![0.0f64; c.dim];
        for r in &reps {
            for (e, &x) in est.iter_mut().zip(c.column(r.light as usize)) {
                *e += r.scale as f64 * x as f64;
            }
        }
        for k in 0..c.dim {
            sum[k] += est[k];
            sum_sq[k] += est[k] * est[k];
        }
    }
    let n = draws as f64;
    for k in 0..c.dim {
        let mean = sum[k] / n;
        let se = ((sum_sq[k] / n - mean * mean).max(0.0) / (n - 1.0)).sqrt();
        assert!(
            se > 0.0,
            "entry {k}: draws do not vary, the test would be empty"
        );
        let z = (mean - exact[k]) / se;
        assert!(
            z.abs() < 4.0,
            "entry {k}: mean {mean}, exact {}, z = {z}",
            exact[k]
        );
    }
}

/// Error of one draw against the exact total, as the clusters grow: the squared error averaged
/// over 200 draws falls at each 4× step, and clustering beats putting the same number of
/// clusters of consecutive lights (no similarity used) at 64 clusters.
#[test]
fn error_falls_as_clusters_grow_and_clustering_beats_arbitrary_groups() {
    let c = family_columns(2000, 16, 12, 5);
    let norm = c.norms();
    let exact = total(&c, 0..2000);
    let exact_sq: f64 = exact.iter().map(|x| x * x).sum();
    let mean_sq_error = |clusters: &[Vec<u32>]| {
        let mut acc = 0.0;
        for d in 0..200u64 {
            let reps = pick_representatives(&norm, clusters, 0.0, &mut Pcg32::new(d, 5));
            let mut est = vec![0.0f64; c.dim];
            for r in &reps {
                for (e, &x) in est.iter_mut().zip(c.column(r.light as usize)) {
                    *e += r.scale as f64 * x as f64;
                }
            }
            acc += est
                .iter()
                .zip(&exact)
                .map(|(a, b)| (a - b) * (a - b))
                .sum::<f64>()
                / exact_sq;
        }
        acc / 200.0
    };
    let errors: Vec<f64> = [4usize, 16, 64, 256]
        .iter()
        .map(|&k| mean_sq_error(&cluster_columns(&c, &norm, k, &mut Pcg32::new(8, k as u64))))
        .collect();
    for w in errors.windows(2) {
        assert!(
            w[1] < w[0],
            "relative squared error does not fall: {errors:?}"
        );
    }
    let arbitrary: Vec<Vec<u32>> = (0..64u32)
        .map(|g| (g * 2000 / 64..(g + 1) * 2000 / 64).collect())
        .collect();
    let arbitrary_error = mean_sq_error(&arbitrary);
    assert!(
        errors[2] < 0.5 * arbitrary_error,
        "64 clusters: {} clustered vs {arbitrary_error} arbitrary",
        errors[2]
    );
}

#[test]
fn dot_matches_a_plain_sum() {
    let a: Vec<f32> = (0..37).map(|i| (i as f32 * 0.3).sin()).collect();
    let b: Vec<f32> = (0..37).map(|i| (i as f32 * 0.7).cos()).collect();
    let plain: f64 = a.iter().zip(&b).map(|(x, y)| *x as f64 * *y as f64).sum();
    assert!((dot(&a, &b) as f64 - plain).abs() < 1e-5);
}

/// Lights no row sees are kept: 300 lights whose full columns have 12 entries, of which the rows
/// see the first 8; lights 240–299 are zero there and light only the 4 hidden entries (pixels no
/// row sampled). The seen lights are clustered by their reduced columns (20 clusters), the unseen
/// ones by position (6 clusters of a k-d split) and drawn by a power proxy; together the clusters
/// partition all 300 lights, and the mean of the scaled representatives' *full* columns over
/// 4000 draws (seeds 0…3999) matches the sum of all full columns in every entry, hidden ones
/// included, within 4 standard errors (12 entries: a false alarm has probability < 10⁻³). Left
/// out, as before, the unseen lights would make the hidden entries' mean 0.
#[test]
fn unseen_lights_are_clustered_by_position_and_the_estimate_stays_unbiased() {
    let (n, seen_dim, dim) = (300usize, 8usize, 12usize);
    let family = family_columns(n, dim, 5, 17);
    let full = columns(n, dim, |j, k| {
        let x = family.column(j)[k];
        match (j >= 240, k >= seen_dim) {
            (false, false) => x,
            (false, true) => 0.3 * x,
            (true, false) => 0.0,
            (true, true) => x,
        }
    });
    let seen_part = columns(n, seen_dim, |j, k| full.column(j)[k]);
    let norm = seen_part.norms();
    let unseen: Vec<u32> = (0..n as u32)
        .filter(|&j| !(norm[j as usize] > 0.0))
        .collect();
    assert_eq!(unseen, (240..300).collect::<Vec<u32>>());
    // Unseen lights along a line, in a shuffled order of index; power proxy from the hidden rows.
    let position: Vec<[f32; 3]> = (0..n)
        .map(|j| [((j * 37) % 61) as f32, 0.5 * (j % 3) as f32, 0.0])
        .collect();
    let mut clusters = cluster_columns(&seen_part, &norm, 20, &mut Pcg32::new(2, 2));
    let unseen_clusters = cluster_unseen(&position, &unseen, 6);
    assert_eq!(unseen_clusters.len(), 6);
    for c in &unseen_clusters {
        assert!((9..=11).contains(&c.len()), "unbalanced k-d split: {c:?}");
    }
    clusters.extend(unseen_clusters);
    let mut all: Vec<u32> = clusters.iter().flatten().copied().collect();
    all.sort_unstable();
    assert_eq!(all, (0..n as u32).collect::<Vec<u32>>(), "not a partition");
    let mut weight = norm.clone();
    for &j in &unseen {
        weight[j as usize] = full.column(j as usize)[seen_dim..].iter().sum::<f32>();
    }
    let exact = total(&full, 0..n);
    let draws = 4000u64;
    let mut sum = vec![0.0f64; dim];
    let mut sum_sq = vec![0.0f64; dim];
    for d in 0..draws {
        let reps = pick_representatives(&weight, &clusters, 0.2, &mut Pcg32::new(d, 3));
        assert_eq!(reps.len(), clusters.len());
        let mut est = vec![0.0f64; dim];
        for r in &reps {
            for (e, &x) in est.iter_mut().zip(full.column(r.light as usize)) {
                *e += r.scale as f64 * x as f64;
            }
        }
        for k in 0..dim {
            sum[k] += est[k];
            sum_sq[k] += est[k] * est[k];
        }
    }
    let m = draws as f64;
    for k in 0..dim {
        let mean = sum[k] / m;
        let se = ((sum_sq[k] / m - mean * mean).max(0.0) / (m - 1.0)).sqrt();
        assert!(
            se > 0.0,
            "entry {k}: draws do not vary, the test would be empty"
        );
        let z = (mean - exact[k]) / se;
        eprintln!(
            "entry {k}: mean {mean:.4}, exact {:.4}, z = {z:.2}",
            exact[k]
        );
        assert!(
            z.abs() < 4.0,
            "entry {k}: mean {mean}, exact {}, z = {z}",
            exact[k]
        );
    }
}

/// A cluster whose selection weights are all zero (unseen lights of zero power proxy) is drawn
/// uniformly rather than dropped: one representative, scale = its size.
#[test]
fn zero_weight_clusters_are_drawn_uniformly() {
    let clusters = vec![vec![3u32, 5, 8, 9]];
    let reps = pick_representatives(&[0.0; 10], &clusters, 0.2, &mut Pcg32::new(1, 1));
    assert_eq!(reps.len(), 1);
    assert!(clusters[0].contains(&reps[0].light));
    assert!(
        (reps[0].scale - 4.0).abs() < 1e-5,
        "scale {}",
        reps[0].scale
    );
}

/// A slice's representatives (global clusters refined by three local rows and two footprint
/// rows, drawn by local norms, footprints and, in the adaptive case, probes; defensive share 0.2) estimate the sum of all
/// columns without bias at every row — the rows the slice saw and the five it did not (the
/// slice's other pixels) — whether the refinement runs to its cap of 40 (tolerance 0) or stops
/// where the predicted errors fall to the tolerance (checked to stop between 20 and 40). 4 000
/// draws per case, each with its own refinement; |z| < 4 per entry over 24 entries (a false
/// alarm has probability < 2·10⁻³ per case).
#[test]
fn slice_representatives_are_unbiased_at_every_row() {
    let c = family_columns(400, 24, 6, 13);
    let norm = c.norms();
    let global = cluster_columns(&c, &norm, 20, &mut Pcg32::new(4, 4));
    let matrix = RowMatrix::new(&c, 8);
    // Footprints on half of the lights only, unrelated to the columns.
    let mut f = Pcg32::new(9, 9);
    let footprints = [(0..400)
        .map(|j| if j % 2 == 0 { f.next_f32() } else { 0.0 })
        .collect::<Vec<f32>>()];
    // Probes at two hidden rows (6 and 7): unshadowed, a light's row entries plus a random
    // amount; shadowed, the row entries' sum.
    let probes = Probes {
        unshadowed: (6..8)
            .map(|r| {
                (0..400)
                    .map(|j| c.column(j)[3 * r..3 * r + 3].iter().sum::<f32>() + f.next_f32())
                    .collect()
            })
            .collect(),
        shadowed: (6..8)
            .map(|r| {
                (0..400)
                    .map(|j| c.column(j)[3 * r..3 * r + 3].iter().sum::<f32>())
                    .collect()
            })
            .collect(),
    };
    // Footprint rows for the refinement: two runs, each on a random third of the lights.
    let footprint_rows: Vec<Vec<f32>> = (0..2)
        .map(|_| {
            (0..400)
                .map(|_| {
                    let u = f.next_f32();
                    if u < 1.0 / 3.0 { 3.0 * u } else { 0.0 }
                })
                .collect()
        })
        .collect();
    let local = SliceColumns::new(&matrix, &[0, 3, 5], &footprint_rows);
    let exact = total(&c, 0..400);
    let draws = 4000u64;
    for (tolerance, probes, name) in [
        (0.0, Probes::default(), "to the cap"),
        (ADAPTIVE_TOLERANCE, probes, "adaptive"),
    ] {
        let (mut sum, mut sum_sq) = (vec![0.0f64; c.dim], vec![0.0f64; c.dim]);
        let mut sizes = 0usize;
        for d in 0..draws {
            let reps = slice_representatives(
                &global,
                &local,
                &probes,
                &footprints,
                &norm,
                40,
                tolerance,
                0.2,
                &mut Pcg32::new(d, 5),
            );
            sizes += reps.len();
            let mut est = vec![0.0f64; c.dim];
            for r in &reps {
                for (e, &x) in est.iter_mut().zip(c.column(r.light as usize)) {
                    *e += r.scale as f64 * x as f64;
                }
            }
            for k in 0..c.dim {
                sum[k] += est[k];
                sum_sq[k] += est[k] * est[k];
            }
        }
        let mean_size = sizes as f64 / draws as f64;
        eprintln!("{name}: {mean_size} representatives per draw");
        assert!(
            mean_size > 20.0,
            "{name}: the local rows refined nothing: {mean_size} representatives per draw"
        );
        if tolerance > 0.0 {
            assert!(
                mean_size < 39.0,
                "{name}: the tolerance never stopped the refinement ({mean_size} per draw)"
            );
        }
        let n = draws as f64;
        for k in 0..c.dim {
            let mean = sum[k] / n;
            let se = ((sum_sq[k] / n - mean * mean).max(0.0) / (n - 1.0)).sqrt();
            assert!(se > 0.0, "{name}, entry {k}: draws do not vary");
            let z = (mean - exact[k]) / se;
            assert!(
                z.abs() < 4.0,
                "{name}, entry {k}: mean {mean}, exact {}, z = {z}",
                exact[k]
            );
        }
    }
}

/// Tolerance of the adaptive case above.
const ADAPTIVE_TOLERANCE: f64 = 1e-2;

/// The adaptive refinement stops where its predicted error falls to the tolerance: columns in
/// four exactly parallel families with 1% noise (the rows see four kinds of light) stay at
/// their 4 global clusters, against 200 (the cap) with tolerance 0; columns that each light one
/// or two of 24 rows (no two alike) refine to the cap. The predicted error of what it returns
/// is at most the tolerance, or it hit the cap.
#[test]
fn adaptive_refinement_stops_early_on_an_easy_matrix_and_refines_a_hard_one() {
    let mut rng = Pcg32::new(21, 1);
    let directions: Vec<Vec<f32>> = (0..4)
        .map(|_| (0..24).map(|_| rng.next_f32()).collect())
        .collect();
    let easy = columns(400, 24, |j, k| {
        directions[j % 4][k]
            * (1.0 + (j as f32 * 0.37).sin().abs())
            * (1.0 + 0.01 * (2.0 * rng.next_f32() - 1.0))
    });
    let hard = columns(400, 24, |j, k| {
        let (a, b) = ((j * 7) % 24, (j * 13 + j / 24) % 24);
        if k == a {
            1.0 + (j as f32).cos().abs()
        } else if k == b {
            0.5
        } else {
            0.0
        }
    });
    let (cap, tolerance) = (200, 1e-3);
    let refine = |c: &ReducedColumns, tol: f64| {
        let norm = c.norms();
        let global = cluster_columns(c, &norm, 4, &mut Pcg32::new(3, 3));
        let refined = refine_clusters(c, &norm, global, cap, tol, &mut Pcg32::new(5, 5));
        let error = predicted_error(c, &norm, &refined);
        (refined.len(), error)
    };
    let (easy_count, easy_error) = refine(&easy, tolerance);
    let (easy_full, _) = refine(&easy, 0.0);
    let (hard_count, hard_error) = refine(&hard, tolerance);
    eprintln!(
        "easy: {easy_count} clusters (error {easy_error:.2e}), {easy_full} with tolerance 0; hard: {hard_count} (error {hard_error:.2e})"
    );
    assert!(easy_count <= 8, "easy matrix refined to {easy_count}");
    assert!(easy_error <= tolerance, "easy: error {easy_error}");
    assert_eq!(easy_full, cap, "tolerance 0 refines to the cap");
    assert_eq!(hard_count, cap, "hard matrix stopped at {hard_count}");
    assert!(
        hard_error > tolerance,
        "hard: error {hard_error} at the cap"
    );
}
