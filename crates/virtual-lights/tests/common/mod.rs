//! Scene loading shared by the image-level tests.

use render::scene::Scene;
use std::path::Path;

/// Bundled scene `name` (scenes/NAME/scene.xml) at `size`², with the `path` integrator's
/// settings.
pub fn load(name: &str, size: u32) -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenes")
        .join(name)
        .join("scene.xml");
    let s = size.to_string();
    let options = scene::LoadOptions {
        defines: vec![
            ("integrator".into(), "path".into()),
            ("resx".into(), s.clone()),
            ("resy".into(), s),
        ],
    };
    Scene::build(scene::load_file(&path, &options).unwrap_or_else(|e| panic!("{e}")))
}
