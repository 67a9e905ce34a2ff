//! Helpers shared by the integration tests.
#![allow(dead_code)]

pub mod ply_writer;

use std::path::{Path, PathBuf};

use render::scene::SceneDescription;
use scene::{LoadError, LoadOptions};

/// Loads `xml` as if it were `dir/name`.
pub fn load_in(dir: &Path, name: &str, xml: &str) -> Result<SceneDescription, LoadError> {
    scene::load_str(xml, &dir.join(name), &LoadOptions::default())
}

/// Loads `xml` as `test.xml` in the current directory.
pub fn load(xml: &str) -> Result<SceneDescription, LoadError> {
    scene::load_str(xml, Path::new("test.xml"), &LoadOptions::default())
}

/// A fresh temporary directory for files a test writes.
pub fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("manylight-scene-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("create temp dir");
    d
}

/// Wraps body elements in a 3.0 scene.
pub fn scene(body: &str) -> String {
    format!("<scene version=\"3.0.0\">\n{body}\n</scene>\n")
}

/// The warnings of a scene other than the one about a missing sensor (for scenes that hold
/// only what a test is about).
pub fn own_warnings(d: &SceneDescription) -> Vec<&String> {
    d.warnings
        .iter()
        .filter(|w| !w.contains("the scene has no sensor"))
        .collect()
}
