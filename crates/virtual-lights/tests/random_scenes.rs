//! Property test: small random scenes (random transforms, degenerate ones included; every BSDF
//! family with roughness down to zero; area, point, spot, directional and constant lights)
//! rendered with every integrator — `path`, `vpl` with each emission and clamp, bias
//! compensation, progressive passes, `vsl` with both radius rules, and MRCS gathers — must give
//! finite images with no sample dropped as non-finite, and the same image for 1 and 3 threads
//! and for a second run.
//!
//! Seeds 0..12 of the scene generator below (`RANDOM_SCENES=N` for more, to hunt); 10 × 8
//! pixels, 2 camera samples, 24 light paths, so the whole matrix takes about a second.

use std::sync::atomic::AtomicBool;

use render::film::Image;
use render::integrator::{self, PathTracer, RenderSettings};
use render::sampling::Pcg32;
use render::scene::Scene;
use virtual_lights::VplEmission;
use virtual_lights::light_tracer::LightTracer;
use virtual_lights::mrcs::MrcsConfig;
use virtual_lights::passes::{
    Clamp, Gather, LightModel, PointOptions, SphereOptions, VplRenderConfig, max_bounce_for_depth,
    render_passes,
};
use virtual_lights::vsl::radius::RadiusRule;

fn scene_count() -> u64 {
    std::env::var("RANDOM_SCENES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(12)
}

/// A small deterministic generator of scene text.
struct Gen(Pcg32);

impl Gen {
    fn f(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.0.next_f32()
    }
    fn pick<'a>(&mut self, items: &[&'a str]) -> &'a str {
        items[(self.0.next_u32() as usize) % items.len()]
    }
    fn chance(&mut self, p: f32) -> bool {
        self.0.next_f32() < p
    }
    fn rgb(&mut self, hi: f32) -> String {
        format!(
            "{}, {}, {}",
            self.f(0.0, hi),
            self.f(0.0, hi),
            self.f(0.0, hi)
        )
    }
    /// A roughness: exactly zero a quarter of the time, else from 10⁻⁴ to 0.8.
    fn alpha(&mut self) -> f32 {
        if self.chance(0.25) {
            0.0
        } else {
            10f32.powf(self.f(-4.0, -0.1))
        }
    }
    fn transform(&mut self) -> String {
        // One axis scaled to zero now and then: a flat or zero-area shape.
        let mut s = [self.f(0.2, 1.5), self.f(0.2, 1.5), self.f(0.2, 1.5)];
        if self.chance(0.1) {
            s[(self.0.next_u32() % 3) as usize] = 0.0;
        }
        format!(
            "<transform name=\"to_world\"><scale x=\"{}\" y=\"{}\" z=\"{}\"/><rotate x=\"{}\" y=\"{}\" z=\"{}\" angle=\"{}\"/><translate x=\"{}\" y=\"{}\" z=\"{}\"/></transform>",
            s[0],
            s[1],
            s[2],
            self.f(-1.0, 1.0),
            self.f(-1.0, 1.0),
            self.f(0.1, 1.0),
            self.f(0.0, 360.0),
            self.f(-1.5, 1.5),
            self.f(-1.5, 1.5),
            self.f(-1.5, 1.5)
        )
    }
    fn bsdf(&mut self) -> String {
        let alpha = self.alpha();
        let distribution = self.pick(&["ggx", "beckmann"]);
        let body = match self.pick(&[
            "diffuse",
            "conductor",
            "roughconductor",
            "anisotropic",
            "plastic",
            "roughplastic",
            "dielectric",
            "roughdielectric",
            "thindielectric",
        ]) {
            "diffuse" => format!(
                "<bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"{}\"/></bsdf>",
                self.rgb(1.0)
            ),
            "conductor" => format!(
                "<bsdf type=\"conductor\"><string name=\"material\" value=\"{}\"/></bsdf>",
                self.pick(&["Au", "Cu", "Al", "none"])
            ),
            "roughconductor" => format!(
                "<bsdf type=\"roughconductor\"><string name=\"distribution\" value=\"{distribution}\"/><float name=\"alpha\" value=\"{alpha}\"/></bsdf>"
            ),
            "anisotropic" => format!(
                "<bsdf type=\"roughconductor\"><float name=\"alpha_u\" value=\"{alpha}\"/><float name=\"alpha_v\" value=\"{}\"/></bsdf>",
                self.alpha()
            ),
            "plastic" => format!(
                "<bsdf type=\"plastic\"><rgb name=\"diffuse_reflectance\" value=\"{}\"/></bsdf>",
                self.rgb(1.0)
            ),
            "roughplastic" => format!(
                "<bsdf type=\"roughplastic\"><string name=\"distribution\" value=\"{distribution}\"/><float name=\"alpha\" value=\"{alpha}\"/></bsdf>"
            ),
            "dielectric" => "<bsdf type=\"dielectric\"/>".to_string(),
            "roughdielectric" => format!(
                "<bsdf type=\"roughdielectric\"><string name=\"distribution\" value=\"{distribution}\"/><float name=\"alpha\" value=\"{alpha}\"/></bsdf>"
            ),
            _ => "<bsdf type=\"thindielectric\"/>".to_string(),
        };
        if self.chance(0.3) {
            format!("<bsdf type=\"twosided\">{body}</bsdf>")
        } else {
            body
        }
    }
    fn shape(&mut self) -> String {
        let plugin = self.pick(&["sphere", "rectangle", "cube", "disk"]);
        let mut inner = self.transform() + &self.bsdf();
        if plugin == "sphere" && self.chance(0.15) {
            inner += "<float name=\"radius\" value=\"0\"/>";
        }
        if self.chance(0.35) {
            inner += &format!(
                "<emitter type=\"area\"><rgb name=\"radiance\" value=\"{}\"/></emitter>",
                self.rgb(4.0)
            );
        }
        format!("<shape type=\"{plugin}\">{inner}</shape>\n")
    }
    fn emitter(&mut self) -> String {
        let p = format!(
            "{}, {}, {}",
            self.f(-2.0, 2.0),
            self.f(0.5, 3.0),
            self.f(-2.0, 2.0)
        );
        match self.pick(&["point", "spot", "directional", "constant"]) {
            "point" => format!(
                "<emitter type=\"point\"><point name=\"position\" value=\"{p}\"/><rgb name=\"intensity\" value=\"{}\"/></emitter>\n",
                self.rgb(10.0)
            ),
            "spot" => {
                let cutoff = self.f(0.5, 90.0);
                format!(
                    "<emitter type=\"spot\"><transform name=\"to_world\"><lookat origin=\"{p}\" target=\"0, 0, 0\" up=\"0, 0, 1\"/></transform><float name=\"cutoff_angle\" value=\"{cutoff}\"/><float name=\"beam_width\" value=\"{}\"/><rgb name=\"intensity\" value=\"{}\"/></emitter>\n",
                    self.f(0.0, cutoff),
                    self.rgb(20.0)
                )
            }
            "directional" => format!(
                "<emitter type=\"directional\"><vector name=\"direction\" value=\"{}, -1, {}\"/><rgb name=\"irradiance\" value=\"{}\"/></emitter>\n",
                self.f(-1.0, 1.0),
                self.f(-1.0, 1.0),
                self.rgb(3.0)
            ),
            _ => format!(
                "<emitter type=\"constant\"><rgb name=\"radiance\" value=\"{}\"/></emitter>\n",
                self.rgb(0.5)
            ),
        }
    }
}

/// Random scene `seed`: a camera looking at the origin from a random side, a diffuse floor,
/// 2–5 random shapes, 1–2 lights besides any area lights.
fn random_scene(seed: u64) -> String {
    let mut g = Gen(Pcg32::new(seed, 0x5ce4e));
    let phi = g.f(0.0, std::f32::consts::TAU);
    let r = g.f(3.0, 6.0);
    let mut xml = format!(
        "<scene version=\"3.0.0\">\n<sensor type=\"perspective\"><float name=\"fov\" value=\"{}\"/><transform name=\"to_world\"><lookat origin=\"{}, {}, {}\" target=\"0, 0, 0\" up=\"0, 1, 0\"/></transform><film type=\"hdrfilm\"><integer name=\"width\" value=\"10\"/><integer name=\"height\" value=\"8\"/><rfilter type=\"{}\"/></film></sensor>\n",
        g.f(20.0, 90.0),
        r * phi.cos(),
        g.f(-1.0, 3.0),
        r * phi.sin(),
        g.pick(&["box", "tent", "gaussian"])
    );
    // A diffuse floor under everything, so that most images show something.
    xml += &format!(
        "<shape type=\"rectangle\"><transform name=\"to_world\"><rotate x=\"1\" angle=\"-90\"/><scale value=\"4\"/><translate y=\"-1.6\"/></transform><bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"{}\"/></bsdf></shape>\n",
        g.rgb(0.9)
    );
    for _ in 0..2 + g.0.next_u32() % 4 {
        xml += &g.shape();
    }
    for _ in 0..1 + g.0.next_u32() % 2 {
        xml += &g.emitter();
    }
    xml + "</scene>\n"
}

fn settings() -> RenderSettings {
    RenderSettings {
        width: 10,
        height: 8,
        spp: 2,
        seed: 5,
        spp_per_pass: 2,
    }
}

fn many_light(
    emission: VplEmission,
    clamp: Clamp,
    compensate: bool,
    spheres: Option<RadiusRule>,
    gather: Gather,
    passes: u32,
) -> (VplRenderConfig, u32) {
    // Several passes come with progressive clamping (points) or radii (spheres).
    let model = match spheres {
        Some(radius) => LightModel::Spheres(SphereOptions {
            radius,
            max_samples: 8,
            progressive: passes > 1,
        }),
        None => LightModel::Points(PointOptions {
            emission,
            clamp,
            compensate,
            clamp_growth: (passes > 1).then_some(2.0 / 3.0),
        }),
    };
    let config = VplRenderConfig {
        tracer: LightTracer {
            n_paths: 24,
            max_bounce: max_bounce_for_depth(6),
        },
        model,
        max_depth: 6,
        hide_emitters: false,
        gather,
        gather_fraction: 1.0,
    };
    (config, passes)
}

/// The integrators under test, by name.
fn configs() -> Vec<(&'static str, Option<(VplRenderConfig, u32)>)> {
    let mrcs = Gather::Mrcs(MrcsConfig {
        rows: 16,
        columns: 12,
        ..MrcsConfig::default()
    });
    let knn = Some(RadiusRule::default());
    let global = Some(RadiusRule::Global { fraction: 0.05 });
    let (full, diffuse) = (VplEmission::Full, VplEmission::DiffuseOnly);
    let (unclamped, geometry) = (Clamp::None, Clamp::Geometry(Some(4.0)));
    let brute = Gather::Brute;
    vec![
        ("path", None),
        (
            "vpl full",
            Some(many_light(full, unclamped, false, None, brute, 1)),
        ),
        (
            "vpl diffuse geometry-clamp",
            Some(many_light(diffuse, geometry, false, None, brute, 1)),
        ),
        (
            "vpl full contribution-clamp, progressive",
            Some(many_light(
                full,
                Clamp::Contribution(Some(0.5)),
                false,
                None,
                brute,
                2,
            )),
        ),
        (
            "vpl compensated",
            Some(many_light(full, geometry, true, None, brute, 1)),
        ),
        (
            "vpl mrcs",
            Some(many_light(full, unclamped, false, None, mrcs, 1)),
        ),
        (
            "vsl knn",
            Some(many_light(full, unclamped, false, knn, brute, 1)),
        ),
        (
            "vsl global, progressive",
            Some(many_light(full, unclamped, false, global, brute, 2)),
        ),
        (
            "vsl mrcs",
            Some(many_light(full, unclamped, false, knn, mrcs, 1)),
        ),
        (
            "vsl mrcs, gathering at half the samples",
            Some({
                let (config, passes) = many_light(full, unclamped, false, knn, mrcs, 1);
                let config = VplRenderConfig {
                    gather_fraction: 0.5,
                    ..config
                };
                (config, passes)
            }),
        ),
    ]
}

/// Renders with `threads` worker threads: the image and the count of dropped samples.
fn render_with(
    scene: &Scene,
    config: &Option<(VplRenderConfig, u32)>,
    threads: usize,
) -> (Image, u64) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("thread pool");
    let cancel = AtomicBool::new(false);
    let out = pool.install(|| match config {
        None => {
            let tracer = PathTracer {
                max_depth: 6,
                rr_depth: 3,
                hide_emitters: false,
            };
            integrator::render(scene, &tracer, &settings(), &|_, _| {}, &cancel)
        }
        Some((c, passes)) => render_passes(scene, c, &settings(), *passes, &mut |_, _| {}).output,
    });
    (out.image, out.counters.dropped_nonfinite)
}

/// Loads and builds scene text (`what` names it in a failure).
fn build(xml: &str, what: &str) -> Scene {
    let desc = scene::load_str(
        xml,
        std::path::Path::new("generated.xml"),
        &scene::LoadOptions::default(),
    )
    .unwrap_or_else(|e| panic!("{what} does not load: {e}\n{xml}"));
    Scene::build(desc)
}

#[test]
fn random_scenes_render_finite_and_deterministic() {
    let mut lit = 0;
    for seed in 0..scene_count() {
        let xml = random_scene(seed);
        let scene = build(&xml, &format!("scene {seed}"));
        for (name, config) in configs() {
            let (a, dropped) = render_with(&scene, &config, 1);
            let (b, _) = render_with(&scene, &config, 3);
            let (c, _) = render_with(&scene, &config, 1);
            let bad = a.pixels.iter().filter(|p| !p.is_finite()).count();
            assert_eq!(
                bad, 0,
                "scene {seed}, {name}: {bad} non-finite pixels\n{xml}"
            );
            assert!(
                a.pixels.iter().all(|p| p.min_element() >= 0.0),
                "scene {seed}, {name}: negative radiance\n{xml}"
            );
            assert_eq!(
                dropped, 0,
                "scene {seed}, {name}: {dropped} non-finite samples\n{xml}"
            );
            assert!(
                a.pixels == b.pixels,
                "scene {seed}, {name}: 1 and 3 threads differ\n{xml}"
            );
            assert!(
                a.pixels == c.pixels,
                "scene {seed}, {name}: two runs differ\n{xml}"
            );
            lit += (a.mean() > 0.0) as u32;
        }
    }
    // Most images must show something, or the properties above hold vacuously.
    let total = scene_count() as u32 * configs().len() as u32;
    assert!(
        lit * 3 >= total * 2,
        "only {lit} of {total} images are not black"
    );
}

/// Scenes built to provoke NaN and Inf: a camera and a light grazing a perfectly smooth rough
/// conductor (alpha 0) and a smooth plastic; a spot of 0.05° whose light paths all start their
/// VPLs at one point (coincident VPLs: zero k-nearest distances, receivers at distance ~0 from
/// the lights); an area emitter of zero area next to a real one. Every integrator must give a
/// finite image, not black, and drop no sample.
#[test]
fn provoking_scenes_render_finite() {
    let sensor = |origin: &str, target: &str| {
        format!(
            "<sensor type=\"perspective\"><float name=\"fov\" value=\"40\"/><transform name=\"to_world\"><lookat origin=\"{origin}\" target=\"{target}\" up=\"0, 1, 0\"/></transform><film type=\"hdrfilm\"><integer name=\"width\" value=\"10\"/><integer name=\"height\" value=\"8\"/></film></sensor>"
        )
    };
    let floor = |bsdf: &str| {
        format!(
            "<shape type=\"rectangle\"><transform name=\"to_world\"><rotate x=\"1\" angle=\"-90\"/><scale value=\"3\"/></transform>{bsdf}</shape>"
        )
    };
    let scenes = [
        (
            "grazing, alpha 0",
            true,
            sensor("0, 0.002, 3", "0, 0, -3")
                + &floor(
                    "<bsdf type=\"roughconductor\"><float name=\"alpha\" value=\"0\"/></bsdf>",
                )
                + "<shape type=\"sphere\"><point name=\"center\" value=\"0, 0.3, -1\"/><float name=\"radius\" value=\"0.3\"/><bsdf type=\"roughplastic\"><float name=\"alpha\" value=\"0\"/></bsdf></shape>"
                + "<emitter type=\"point\"><point name=\"position\" value=\"0.5, 0.001, 2.5\"/><rgb name=\"intensity\" value=\"10\"/></emitter>",
        ),
        (
            // The path tracer's camera samples miss the 2 mm spot: its image may be black.
            "coincident VPLs",
            false,
            sensor("0, 1, 2", "0, 0, 0")
                + &floor("<bsdf type=\"diffuse\"/>")
                + "<shape type=\"sphere\"><point name=\"center\" value=\"0.5, 0.3, 0\"/><float name=\"radius\" value=\"0.3\"/><bsdf type=\"plastic\"/></shape>"
                + "<emitter type=\"spot\"><transform name=\"to_world\"><lookat origin=\"0, 2, 0\" target=\"0, 0, 0\" up=\"0, 0, 1\"/></transform><float name=\"cutoff_angle\" value=\"0.05\"/><rgb name=\"intensity\" value=\"1000\"/></emitter>",
        ),
        (
            "zero-area emitter",
            true,
            sensor("0, 1, 3", "0, 0, 0")
                + &floor(
                    "<bsdf type=\"roughplastic\"><float name=\"alpha\" value=\"0.001\"/></bsdf>",
                )
                + "<shape type=\"sphere\"><float name=\"radius\" value=\"0\"/><emitter type=\"area\"><rgb name=\"radiance\" value=\"5\"/></emitter></shape>"
                + "<shape type=\"disk\"><transform name=\"to_world\"><scale x=\"0.3\" y=\"0.3\" z=\"0\"/><rotate x=\"1\" angle=\"90\"/><translate y=\"1\"/></transform><emitter type=\"area\"><rgb name=\"radiance\" value=\"5\"/></emitter></shape>",
        ),
    ];
    for (what, path_sees_it, body) in scenes {
        let scene = build(
            &format!("<scene version=\"3.0.0\">\n{body}\n</scene>\n"),
            what,
        );
        for (name, config) in configs() {
            let (image, dropped) = render_with(&scene, &config, 2);
            let bad = image.pixels.iter().filter(|p| !p.is_finite()).count();
            assert_eq!(bad, 0, "{what}, {name}: {bad} non-finite pixels");
            assert_eq!(dropped, 0, "{what}, {name}: {dropped} non-finite samples");
            // MRCS leaves out lights no row sees (here: all but a few pixels are floor, which
            // the floor's coincident VPLs cannot light), so its image may be black too.
            let may_be_black = (name == "path" && !path_sees_it) || name.contains("mrcs");
            if !may_be_black {
                assert!(image.mean() > 0.0, "{what}, {name}: black");
            }
        }
    }
}
