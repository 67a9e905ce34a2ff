//! Random truncations and byte flips of a valid scene never make the loader panic.

mod common;

use std::path::Path;

/// A small deterministic generator (xorshift64*), so failures reproduce.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

const SCENE: &str = r#"<scene version="3.0.0">
  <default name="spp" value="16"/>
  <integrator type="path"><integer name="max_depth" value="4"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="40"/>
    <transform name="to_world"><lookat origin="0 0 5" target="0 0 0" up="0 1 0"/>
      <rotate y="1" angle="10"/><scale value="1 1 1"/></transform>
    <sampler type="independent"><integer name="sample_count" value="$spp"/></sampler>
    <film type="hdrfilm"><integer name="width" value="64"/><integer name="height" value="48"/>
      <rfilter type="box"/></film>
  </sensor>
  <bsdf type="twosided" id="white"><bsdf type="diffuse"><rgb name="reflectance" value="0.8, 0.8, 0.8"/></bsdf></bsdf>
  <bsdf type="roughconductor" id="metal"><string name="material" value="Cu"/><float name="alpha" value="0.2"/></bsdf>
  <shape type="sphere"><point name="center" value="0 1 0"/><float name="radius" value="0.5"/><ref id="white"/>
    <emitter type="area"><rgb name="radiance" value="5"/></emitter></shape>
  <shape type="sphere"><transform name="to_world"><matrix value="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1"/></transform><ref id="metal"/></shape>
  <shape type="sphere"><bsdf type="dielectric"><string name="int_ior" value="diamond"/></bsdf></shape>
</scene>
"#;

#[test]
fn the_seed_scene_loads() {
    let d = scene::load_str(SCENE, Path::new("fuzz.xml"), &Default::default())
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((d.shapes.len(), d.spp), (3, 16));
    assert!(d.warnings.is_empty(), "{:?}", d.warnings);
}

#[test]
fn mutations_never_panic() {
    let bytes = SCENE.as_bytes();
    let alphabet = b"<>/\"=$ 0123456789.-e,abcxyz\n&;";
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let mut errors = 0;
    for _ in 0..3000 {
        let mut m = bytes.to_vec();
        match rng.below(3) {
            0 => m.truncate(rng.below(bytes.len())),
            1 => {
                for _ in 0..1 + rng.below(4) {
                    let i = rng.below(m.len());
                    m[i] = alphabet[rng.below(alphabet.len())];
                }
            }
            _ => {
                let i = rng.below(m.len());
                let j = (i + rng.below(40)).min(m.len());
                m.drain(i..j);
            }
        }
        let text = String::from_utf8_lossy(&m);
        match scene::load_str(&text, Path::new("fuzz.xml"), &Default::default()) {
            Ok(_) => {}
            Err(e) => {
                errors += 1;
                let s = e.to_string();
                assert!(!s.contains('\n') && s.starts_with("fuzz.xml"), "{s}");
            }
        }
    }
    assert!(errors > 100, "mutations should mostly fail ({errors})");
}

#[test]
fn hostile_shapes_of_input_are_errors() {
    let deep = format!(
        "<scene version=\"3.0.0\">{}{}</scene>",
        "<shape type=\"sphere\">".repeat(20_000),
        "</shape>".repeat(20_000)
    );
    let e = scene::load_str(&deep, Path::new("deep.xml"), &Default::default()).unwrap_err();
    assert!(e.to_string().starts_with("deep.xml:1:"), "{e}");
    for bad in [
        "<scene version=\"x\"/>",
        "<scene version=\"3.0.0\"><sensor type=\"perspective\"><film type=\"hdrfilm\"><integer name=\"width\" value=\"99999999999\"/></film></sensor></scene>",
        "<scene version=\"3.0.0\"><shape type=\"sphere\"><transform name=\"to_world\"><lookat origin=\"0 0 0\" target=\"0 0 0\"/></transform></shape></scene>",
        "<scene version=\"3.0.0\"><shape type=\"sphere\"><transform name=\"to_world\"><scale value=\"1e300\"/><scale value=\"1e300\"/></transform></shape></scene>",
        "<scene version=\"3.0.0\"><integrator type=\"path\"><integer name=\"max_depth\" value=\"-7\"/></integrator></scene>",
        "<!DOCTYPE x [<!ENTITY a \"aaaa\">]><scene version=\"3.0.0\"/>",
    ] {
        let r = scene::load_str(bad, Path::new("bad.xml"), &Default::default());
        let e = r.expect_err(bad);
        assert!(e.to_string().starts_with("bad.xml:1:"), "{e}");
    }
}
