//! The passes that run over the intermediate tree of each file, in Mitsuba's order: parse,
//! read the version, substitute `$name` parameters, upgrade old vocabulary, give uniform
//! emitter spectra of 3.x files Mitsuba 3's colour ([`emitter_spectra`]), expand includes;
//! then participating media are dropped ([`media`]). Reference resolution runs afterwards on
//! the object graph ([`refs`]).

pub mod emitter_spectra;
pub mod include;
pub mod media;
pub mod refs;
pub mod substitute;
pub mod upgrade;

use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::error::{LoadError, Result};
use crate::ir::Element;
use crate::xml;

pub use substitute::Params;

/// State shared by the files of one load.
#[derive(Debug, Default)]
pub struct Context {
    /// Parameters from `-D` and `<default>`.
    pub params: Params,
    /// Warnings collected so far.
    pub warnings: Vec<String>,
    /// Files being read, outermost first (for include cycles).
    pub include_stack: Vec<PathBuf>,
    /// Ids of the `<medium>` elements removed so far (references to them are dropped too).
    pub removed_media: Vec<String>,
}

/// Reads one scene file's text through all tree passes; returns its `<scene>` element with
/// includes expanded.
pub fn load_document(text: &str, file: Arc<Path>, ctx: &mut Context) -> Result<Element> {
    let mut root = xml::parse(text, &file)?;
    if root.tag != "scene" {
        return Err(LoadError::new(
            &root.loc,
            format!("the root element must be <scene>, found <{}>", root.tag),
        ));
    }
    let version = upgrade::version(&root)?;
    substitute::run(&mut root, &mut ctx.params)?;
    upgrade::run(&mut root, version, &mut ctx.warnings)?;
    // Before includes are expanded: each file's spectra are read by its own version.
    emitter_spectra::run(&mut root, version);
    include::run(&mut root, &file, ctx)?;
    media::run(&mut root, ctx);
    Ok(root)
}
