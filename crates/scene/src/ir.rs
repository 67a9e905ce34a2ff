//! The intermediate tree: XML elements with their attributes and source locations, before any
//! meaning is given to them. The passes (`$name` substitution, includes, version upgrade) rewrite
//! this tree; [`crate::graph`] then turns it into typed objects and properties.

use crate::error::Location;

/// One XML element.
#[derive(Clone, Debug)]
pub struct Element {
    /// Tag name (`shape`, `float`, `ref`, …).
    pub tag: String,
    /// Attributes in document order.
    pub attrs: Vec<Attr>,
    /// Child elements in document order (text, comments and processing instructions dropped).
    pub children: Vec<Element>,
    /// Where the element starts (its `<`).
    pub loc: Location,
}

/// One attribute of an element.
#[derive(Clone, Debug)]
pub struct Attr {
    /// Attribute name.
    pub name: String,
    /// Attribute value (entity references already expanded by the XML parser).
    pub value: String,
    /// Where the attribute starts.
    pub loc: Location,
}

impl Element {
    /// The attribute called `name`, if present.
    pub fn attr(&self, name: &str) -> Option<&Attr> {
        self.attrs.iter().find(|a| a.name == name)
    }

    /// The value of the attribute called `name`, if present.
    pub fn attr_value(&self, name: &str) -> Option<&str> {
        self.attr(name).map(|a| a.value.as_str())
    }

    /// The location of attribute `name` when present, else of the element.
    pub fn attr_loc(&self, name: &str) -> &Location {
        self.attr(name).map(|a| &a.loc).unwrap_or(&self.loc)
    }
}
