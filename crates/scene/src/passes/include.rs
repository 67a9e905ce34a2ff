//! `<include filename="..."/>`: the named file (relative to the including file's directory) is
//! read through the same pipeline and its `<scene>`'s children take the include's place. A file
//! that includes itself, directly or through others, is an error that shows the chain.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use super::Context;
use crate::error::{LoadError, Result};
use crate::ir::Element;

/// Deepest include chain accepted.
const MAX_INCLUDE_DEPTH: usize = 32;

/// A stable identity for a file (its canonical path when it exists).
pub fn file_key(path: &Path) -> PathBuf {
    std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf())
}

/// Expands every `<include>` below `e`, which was read from `file`.
pub fn run(e: &mut Element, file: &Arc<Path>, ctx: &mut Context) -> Result<()> {
    if !e.children.iter().any(|c| c.tag == "include") {
        for c in &mut e.children {
            run(c, file, ctx)?;
        }
        return Ok(());
    }
    let mut out = Vec::with_capacity(e.children.len());
    for mut c in std::mem::take(&mut e.children) {
        if c.tag != "include" {
            run(&mut c, file, ctx)?;
            out.push(c);
            continue;
        }
        let a = c.attr("filename").ok_or_else(|| {
            LoadError::new(&c.loc, "<include> is missing its 'filename' attribute")
        })?;
        let dir = file.parent().unwrap_or(Path::new(""));
        let path = dir.join(&a.value);
        let key = file_key(&path);
        if let Some(i) = ctx.include_stack.iter().position(|k| *k == key) {
            let chain: Vec<String> = ctx.include_stack[i..]
                .iter()
                .chain(std::iter::once(&key))
                .map(|p| p.display().to_string())
                .collect();
            return Err(LoadError::new(
                &c.loc,
                format!("include cycle: {}", chain.join(" -> ")),
            ));
        }
        if ctx.include_stack.len() >= MAX_INCLUDE_DEPTH {
            return Err(LoadError::new(
                &c.loc,
                format!("includes nested more than {MAX_INCLUDE_DEPTH} deep"),
            ));
        }
        let text = render::image_io::files::read_regular_text(&path).map_err(|err| {
            LoadError::new(
                &a.loc,
                format!("cannot read included file '{}': {err}", path.display()),
            )
        })?;
        ctx.include_stack.push(key);
        let included = super::load_document(&text, Arc::from(path.as_path()), ctx);
        ctx.include_stack.pop();
        out.extend(included?.children);
    }
    e.children = out;
    Ok(())
}
