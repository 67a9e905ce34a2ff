//! Reading XML text into the intermediate tree ([`crate::ir`]), keeping the line and column of
//! every element and attribute (roxmltree byte ranges mapped through a line table).

use std::path::Path;
use std::sync::Arc;

use crate::error::{LoadError, Location, Result};
use crate::ir::{Attr, Element};

/// Deepest element nesting accepted (guards the recursive conversion against hostile input).
const MAX_DEPTH: usize = 256;

/// Maps byte offsets to 1-based line and column (in characters).
struct LineIndex<'a> {
    text: &'a str,
    line_starts: Vec<usize>,
}

impl<'a> LineIndex<'a> {
    fn new(text: &'a str) -> Self {
        let mut line_starts = vec![0];
        line_starts.extend(text.match_indices('\n').map(|(i, _)| i + 1));
        Self { text, line_starts }
    }

    fn location(&self, file: &Arc<Path>, offset: usize) -> Location {
        let offset = offset.min(self.text.len());
        let line = self.line_starts.partition_point(|&s| s <= offset).max(1);
        let start = self.line_starts.get(line - 1).copied().unwrap_or(0);
        let col = self
            .text
            .get(start..offset)
            .map(|s| s.chars().count())
            .unwrap_or(offset - start);
        Location::new(file, line as u32, col as u32 + 1)
    }
}

/// Parses `text` (the contents of `file`) into its root element.
pub fn parse(text: &str, file: &Arc<Path>) -> Result<Element> {
    let doc = roxmltree::Document::parse(text).map_err(|e| {
        let pos = e.pos();
        let loc = Location::new(file, pos.row, pos.col);
        LoadError::new(&loc, format!("malformed XML: {}", describe(&e)))
    })?;
    let index = LineIndex::new(text);
    convert(doc.root_element(), &index, file, 0)
}

/// roxmltree's message without its trailing "at LINE:COL" (the location is printed in front).
fn describe(e: &roxmltree::Error) -> String {
    let s = e.to_string();
    match s.rfind(" at ") {
        Some(i) if s[i + 4..].chars().all(|c| c.is_ascii_digit() || c == ':') => s[..i].to_string(),
        _ => s,
    }
}

fn convert(
    node: roxmltree::Node<'_, '_>,
    index: &LineIndex<'_>,
    file: &Arc<Path>,
    depth: usize,
) -> Result<Element> {
    let loc = index.location(file, node.range().start);
    if depth > MAX_DEPTH {
        return Err(LoadError::new(
            &loc,
            format!("elements nested more than {MAX_DEPTH} deep"),
        ));
    }
    let attrs = node
        .attributes()
        .map(|a| Attr {
            name: a.name().to_string(),
            value: a.value().to_string(),
            loc: index.location(file, a.range().start),
        })
        .collect();
    let mut children = Vec::new();
    for child in node.children().filter(|c| c.is_element()) {
        children.push(convert(child, index, file, depth + 1)?);
    }
    Ok(Element {
        tag: node.tag_name().name().to_string(),
        attrs,
        children,
        loc,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn locations_are_line_and_column() {
        let file: Arc<Path> = Arc::from(Path::new("a.xml"));
        let root = parse(
            "<scene version=\"3.0.0\">\n  <shape type=\"sphere\"/>\n</scene>",
            &file,
        )
        .unwrap();
        assert_eq!(root.children[0].loc.to_string(), "a.xml:2:3");
        assert_eq!(root.children[0].attrs[0].loc.to_string(), "a.xml:2:10");
    }

    #[test]
    fn malformed_xml_reports_its_position() {
        let file: Arc<Path> = Arc::from(Path::new("b.xml"));
        let err = parse("<scene version=\"3.0.0\">\n  <shape>\n</scene>", &file).unwrap_err();
        assert_eq!(err.location.line, 3, "{err}");
        assert!(err.to_string().starts_with("b.xml:3:"), "{err}");
    }
}
