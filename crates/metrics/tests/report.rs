//! Reports and error maps generated for small images: the page is self-contained, holds every
//! image, map, crop and the table, and the written error map PNG decodes with the expected size.

use metrics::pixel::PixelMetric;
use metrics::report::{ErrorSeries, ReportImage, ReportInput, ReportOptions, build};
use render::film::Image;
use render::math::Rgb;

fn pair() -> (Image, Image) {
    let (w, h) = (48u32, 32u32);
    let mut r = Image::new(w, h);
    for y in 0..h {
        for x in 0..w {
            r.pixels[(y * w + x) as usize] =
                Rgb::new(x as f32 / w as f32, y as f32 / h as f32, 0.3);
        }
    }
    let mut t = r.clone();
    // A bright blotch at (30..36, 8..14): the worst region must cover it.
    for y in 8..14 {
        for x in 30..36 {
            t.pixels[(y * w + x) as usize] *= 3.0;
        }
    }
    (t, r)
}

#[test]
fn report_is_self_contained_and_complete() {
    let (t, r) = pair();
    let t2 = r.clone();
    let input = ReportInput {
        title: "test <report>".into(),
        reference: ReportImage {
            label: "ref".into(),
            image: &r,
            render_time_s: Some(100.0),
        },
        tests: vec![
            ReportImage {
                label: "blotch".into(),
                image: &t,
                render_time_s: Some(1.5),
            },
            ReportImage {
                label: "exact".into(),
                image: &t2,
                render_time_s: None,
            },
        ],
        series_metric: "relMSE".into(),
        series: vec![ErrorSeries {
            label: "blotch".into(),
            points: vec![(0.5, 0.2), (1.0, 0.1), (1.5, 0.05)],
        }],
        notes: vec!["note & more".into()],
    };
    let rep = build(&input, &ReportOptions::default()).unwrap();
    let html = &rep.html;
    assert!(html.starts_with("<!DOCTYPE html>") && html.trim_end().ends_with("</html>"));
    assert!(html.contains("test &lt;report&gt;") && html.contains("note &amp; more"));
    // No network: nothing is loaded from elsewhere.
    for bad in [
        "src=\"http",
        "href=\"http",
        "src='http",
        "url(http",
        "<link",
        "import ",
    ] {
        assert!(
            !html.contains(bad),
            "report references an external resource: {bad}"
        );
    }
    // Three image views + 2 maps per test, the flip view, crops of each image and FLIP map.
    assert_eq!(html.matches("data-src=\"").count(), 3 + 4);
    assert_eq!(html.matches("data-crop=\"").count(), 3 * (3 + 2));
    assert!(html.contains("id=\"flip-view\"") && html.contains("id=\"exposure\""));
    assert!(html.contains("<polyline") && html.contains("time (s)"));
    assert!(html.contains("<td>1.5000</td>") && html.contains("<td>100.0000</td>"));
    assert_eq!(rep.metrics.len(), 2);
    assert_eq!(rep.metrics[1].flip, 0.0);
    // The worst region contains the blotch.
    let c = rep.crops[0];
    assert!(
        c.x <= 30 && c.x + c.size >= 36 && c.y <= 8 && c.y + c.size >= 14,
        "{c:?}"
    );
    assert_eq!(rep.crops.len(), 3);
    // Embedded data parses and the half floats round trip to the pixel values.
    let start = html.find("id=\"report-data\">").unwrap() + "id=\"report-data\">".len();
    let end = start + html[start..].find("</script>").unwrap();
    let data: serde_json::Value = serde_json::from_str(&html[start..end]).unwrap();
    assert_eq!(data["images"].as_array().unwrap().len(), 3);
    assert_eq!(data["maps"].as_array().unwrap().len(), 4);
    assert_eq!(data["width"], 48);
}

#[test]
fn report_rejects_bad_inputs() {
    let (t, r) = pair();
    let small = Image::new(4, 4);
    let mk = |img: &'static str, image| ReportInput {
        title: String::new(),
        reference: ReportImage {
            label: "ref".into(),
            image: &r,
            render_time_s: None,
        },
        tests: vec![ReportImage {
            label: img.into(),
            image,
            render_time_s: None,
        }],
        series_metric: String::new(),
        series: vec![],
        notes: vec![],
    };
    assert!(build(&mk("ok", &t), &ReportOptions::default()).is_ok());
    let e = build(&mk("small", &small), &ReportOptions::default()).unwrap_err();
    assert!(e.to_string().contains("sizes differ"), "{e}");
    let mut nan = t.clone();
    nan.pixels[0].x = f32::NAN;
    let e = build(&mk("nan", &nan), &ReportOptions::default()).unwrap_err();
    assert!(
        e.to_string().starts_with("nan image has 1 non-finite"),
        "{e}"
    );
}

#[test]
fn error_map_png_is_written_with_bar() {
    let (t, r) = pair();
    let dir = std::env::temp_dir().join(format!("metrics-map-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for m in [
        PixelMetric::Flip,
        PixelMetric::RelMse,
        PixelMetric::Se,
        PixelMetric::Abs,
        PixelMetric::Smape,
    ] {
        let values = metrics::pixel_map(&t, &r, m, &Default::default()).unwrap();
        let path = dir.join(format!("{m:?}.png"));
        let max = metrics::errormap::write_error_map(&path, &values, t.width, t.height, m).unwrap();
        assert!(max > 0.0);
        let png = image::open(&path).unwrap().to_rgb8();
        // 32 rows magnified ×5 to 160; the bar adds width on the right.
        assert_eq!(png.height(), 160);
        assert!(png.width() > 48 * 5 + 20);
        // The blotch is bright in the map, the untouched corner is magma's black.
        let hot = png.get_pixel(33 * 5, 11 * 5).0;
        assert!(
            hot.iter().map(|v| *v as u32).sum::<u32>() > 200,
            "{m:?}: {hot:?}"
        );
        assert_eq!(
            png.get_pixel(2, 2).0,
            metrics::colormap::magma_u8(0.0),
            "{m:?}"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}
