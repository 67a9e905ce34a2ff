//! Participating media are not supported: every `<medium>` element (nested in a shape as its
//! `interior`/`exterior`, in a sensor, or defined at the top level) is removed with one warning
//! each, and so is every `<ref>` to a removed medium, so the scene renders as if the media were
//! vacuum — what the reference renders of the shared 0.5 scenes did. The ids of removed media
//! are remembered across the files of a load, so a reference in one file to a medium defined in
//! another is dropped too.

use super::Context;
use crate::error::warning;
use crate::ir::Element;

/// Removes the media below `e` and the references to them.
pub fn run(e: &mut Element, ctx: &mut Context) {
    remove_media(e, ctx);
    remove_refs(e, ctx);
}

fn remove_media(e: &mut Element, ctx: &mut Context) {
    if e.children.iter().any(|c| c.tag == "medium") {
        let mut kept = Vec::with_capacity(e.children.len());
        for c in std::mem::take(&mut e.children) {
            if c.tag != "medium" {
                kept.push(c);
                continue;
            }
            let kind = c.attr_value("type").unwrap_or("?");
            let slot = match c.attr_value("name") {
                Some(n) => format!(" ('{n}' of <{}>)", e.tag),
                None => String::new(),
            };
            ctx.warnings.push(warning(
                &c.loc,
                format!(
                    "<medium type=\"{kind}\">{slot} is ignored: participating media are not supported (rendered as vacuum)"
                ),
            ));
            if let Some(id) = c.attr_value("id") {
                ctx.removed_media.push(id.to_string());
            }
        }
        e.children = kept;
    }
    for c in &mut e.children {
        remove_media(c, ctx);
    }
}

fn remove_refs(e: &mut Element, ctx: &mut Context) {
    if ctx.removed_media.is_empty() {
        return;
    }
    let is_medium_ref = |c: &Element, ctx: &Context| {
        c.tag == "ref"
            && c.attr_value("id")
                .is_some_and(|id| ctx.removed_media.iter().any(|m| m == id))
    };
    if e.children.iter().any(|c| is_medium_ref(c, ctx)) {
        let mut kept = Vec::with_capacity(e.children.len());
        for c in std::mem::take(&mut e.children) {
            if is_medium_ref(&c, ctx) {
                ctx.warnings.push(warning(
                    &c.loc,
                    format!(
                        "reference to medium '{}' is ignored: participating media are not supported",
                        c.attr_value("id").unwrap_or("")
                    ),
                ));
            } else {
                kept.push(c);
            }
        }
        e.children = kept;
    }
    for c in &mut e.children {
        remove_refs(c, ctx);
    }
}
