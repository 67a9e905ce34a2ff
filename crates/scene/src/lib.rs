//! Mitsuba 3 scene loading for manylight.
//!
//! The pipeline follows Mitsuba 3's: the XML text becomes an intermediate tree with source
//! locations ([`xml`], [`ir`]); per-file passes substitute `$name` parameters, upgrade old
//! versions and expand includes ([`passes`]); the tree becomes an object graph with typed
//! properties whose `<ref>`s are then resolved ([`graph`], [`passes::refs`]); finally each plugin
//! is instantiated into a [`render::scene::SceneDescription`] ([`plugins`]). Errors and warnings
//! are single lines starting with `FILE:LINE:COL:` ([`error`]); no input makes the loader panic.

#![warn(missing_docs)]

pub mod error;
pub mod graph;
pub mod ir;
pub mod meshfile;
pub mod normals;
pub mod numparse;
pub mod obj;
#[cfg(test)]
mod obj_reference;
pub mod passes;
pub mod plugins;
pub mod ply;
pub mod properties;
pub mod serialized;
pub mod transform;
pub mod xml;

use std::path::Path;
use std::sync::Arc;

use render::scene::SceneDescription;

pub use error::{LoadError, Location};

/// Options of a load.
#[derive(Clone, Debug, Default)]
pub struct LoadOptions {
    /// `-D name=value` definitions; they take precedence over the scene's `<default>`s.
    pub defines: Vec<(String, String)>,
}

/// Loads the scene file at `path`.
pub fn load_file(path: &Path, options: &LoadOptions) -> Result<SceneDescription, LoadError> {
    let file: Arc<Path> = Arc::from(path);
    let bytes = render::image_io::files::read_regular_file(path).map_err(|e| {
        LoadError::new(
            &Location::whole_file(&file),
            format!("cannot read scene file: {e}"),
        )
    })?;
    let text = String::from_utf8(bytes).map_err(|e| {
        LoadError::new(
            &Location::whole_file(&file),
            format!("the scene file is not UTF-8: {e}"),
        )
    })?;
    load_str(&text, path, options)
}

/// Loads a scene from `xml`, as if read from `virtual_path` (relative file names resolve
/// against its directory).
pub fn load_str(
    xml: &str,
    virtual_path: &Path,
    options: &LoadOptions,
) -> Result<SceneDescription, LoadError> {
    let file: Arc<Path> = Arc::from(virtual_path);
    let mut ctx = passes::Context {
        params: passes::Params::from_defines(&options.defines),
        ..Default::default()
    };
    ctx.include_stack
        .push(passes::include::file_key(virtual_path));
    let root = passes::load_document(xml, file, &mut ctx)?;
    let mut warnings = std::mem::take(&mut ctx.warnings);
    let mut g = graph::build(&root, &mut warnings)?;
    passes::refs::run(&mut g)?;
    let (mut desc, w) = plugins::instantiate(&g)?;
    warnings.extend(w);
    warnings.extend(ctx.params.unused_define_warnings(&root.loc));
    desc.warnings = warnings;
    Ok(desc)
}
