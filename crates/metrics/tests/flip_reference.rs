//! FLIP against NVIDIA's flip-evaluator: the values in `tests/data/flip_reference.json` were
//! computed by `scripts/flip_reference.py` with the flip-evaluator 1.7 wheel on the committed
//! images (see `tests/data/README.md`). Tolerance: 1e-3 on the mean and on every pixel.

use metrics::hdrflip::ToneMapper;
use metrics::{CompareOptions, FlipMode};
use std::path::{Path, PathBuf};

fn data() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data")
}

#[test]
fn flip_matches_flip_evaluator() {
    let text = std::fs::read_to_string(data().join("flip_reference.json")).unwrap();
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    let cases = json["cases"].as_object().unwrap();
    assert!(cases.len() >= 6, "expected six reference cases");
    for (name, case) in cases {
        let reference =
            render::image_io::read_image(&data().join(case["reference"].as_str().unwrap()))
                .unwrap();
        let test =
            render::image_io::read_image(&data().join(case["test"].as_str().unwrap())).unwrap();
        let hdr = case["dynamic_range"] == "HDR";
        let options = CompareOptions {
            flip_mode: if hdr { FlipMode::Hdr } else { FlipMode::Ldr },
            pixels_per_degree: case["ppd"].as_f64().unwrap() as f32,
            tone_mapper: case
                .get("tonemapper")
                .and_then(|t| ToneMapper::parse(t.as_str().unwrap()))
                .unwrap_or_default(),
            ..Default::default()
        };
        let c = metrics::compare(&test, &reference, &options).unwrap();
        let want = case["mean"].as_f64().unwrap();
        assert!(
            (c.metrics.flip - want).abs() < 1e-3,
            "{name}: mean FLIP {} vs flip-evaluator {want}",
            c.metrics.flip
        );
        let map: Vec<f64> = case["map"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        assert_eq!(map.len(), c.flip_map.len(), "{name}: map size");
        let (worst, at) = map
            .iter()
            .zip(&c.flip_map)
            .enumerate()
            .map(|(i, (a, b))| ((a - *b as f64).abs(), i))
            .fold((0.0, 0), |acc, v| if v.0 > acc.0 { v } else { acc });
        assert!(
            worst < 1e-3,
            "{name}: per-pixel FLIP differs by {worst} at index {at}"
        );
        if hdr {
            let e = c.metrics.flip_exposures.unwrap();
            assert!(
                (e.start - case["start_exposure"].as_f64().unwrap()).abs() < 1e-4,
                "{name}: start {e:?}"
            );
            assert!(
                (e.stop - case["stop_exposure"].as_f64().unwrap()).abs() < 1e-4,
                "{name}: stop {e:?}"
            );
            assert_eq!(
                e.count as i64,
                case["num_exposures"].as_i64().unwrap(),
                "{name}: count"
            );
        }
        println!(
            "{name}: ours {:.6}, flip-evaluator {want:.6}, worst pixel difference {worst:.2e}",
            c.metrics.flip
        );
    }
}
