//! Mitsuba scene loading (placeholder until the loader lands).
use std::path::Path;
pub struct LoadOptions {
    pub defines: Vec<(String, String)>,
}
pub fn load_file(
    path: &Path,
    options: &LoadOptions,
) -> Result<render::scene::SceneDescription, std::io::Error> {
    let _ = (path, options);
    todo!()
}
