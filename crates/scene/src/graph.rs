//! The object graph: the intermediate tree given meaning. Each plugin element (`<shape>`,
//! `<bsdf>`, …) becomes an [`Object`] with typed [`Props`] and links to its child objects, nested
//! or named by `<ref id=".."/>` (those links are filled in by [`crate::passes::refs`]).

use crate::error::{LoadError, Location, Result, warning};
use crate::ir::Element;
use crate::properties::{PROPERTY_TAGS, Props, parse_property};

/// The kind of a plugin object: its XML tag.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Kind {
    /// `<scene>`.
    Scene,
    /// `<shape>`.
    Shape,
    /// `<bsdf>`.
    Bsdf,
    /// `<sensor>`.
    Sensor,
    /// `<film>`.
    Film,
    /// `<rfilter>`.
    Rfilter,
    /// `<sampler>`.
    Sampler,
    /// `<emitter>`.
    Emitter,
    /// `<integrator>`.
    Integrator,
    /// `<texture>`.
    Texture,
    /// `<medium>`.
    Medium,
    /// `<phase>`.
    Phase,
    /// `<volume>`.
    Volume,
}

impl Kind {
    /// The kind an element tag declares, if it declares an object.
    pub fn from_tag(tag: &str) -> Option<Kind> {
        Some(match tag {
            "scene" => Kind::Scene,
            "shape" => Kind::Shape,
            "bsdf" => Kind::Bsdf,
            "sensor" => Kind::Sensor,
            "film" => Kind::Film,
            "rfilter" => Kind::Rfilter,
            "sampler" => Kind::Sampler,
            "emitter" => Kind::Emitter,
            "integrator" => Kind::Integrator,
            "texture" => Kind::Texture,
            "medium" => Kind::Medium,
            "phase" => Kind::Phase,
            "volume" => Kind::Volume,
            _ => return None,
        })
    }

    /// The element tag of this kind.
    pub fn tag(self) -> &'static str {
        match self {
            Kind::Scene => "scene",
            Kind::Shape => "shape",
            Kind::Bsdf => "bsdf",
            Kind::Sensor => "sensor",
            Kind::Film => "film",
            Kind::Rfilter => "rfilter",
            Kind::Sampler => "sampler",
            Kind::Emitter => "emitter",
            Kind::Integrator => "integrator",
            Kind::Texture => "texture",
            Kind::Medium => "medium",
            Kind::Phase => "phase",
            Kind::Volume => "volume",
        }
    }
}

/// A link from an object to a child object.
#[derive(Clone, Debug)]
pub struct Child {
    /// The child's `name` attribute (which slot it fills, e.g. a texture's property name).
    pub name: Option<String>,
    /// Index of the child in [`Graph::objects`] (valid once references are resolved).
    pub object: usize,
    /// For `<ref>` links: the referenced id and the `<ref>` element's location.
    pub via_ref: Option<(String, Location)>,
}

impl Child {
    /// Where the link is written: the `<ref>` element, or the nested object itself.
    pub fn loc<'g>(&'g self, graph: &'g Graph) -> Option<&'g Location> {
        match &self.via_ref {
            Some((_, loc)) => Some(loc),
            None => graph.objects.get(self.object).map(|o| &o.loc),
        }
    }
}

/// One plugin instance as written in the scene.
#[derive(Clone, Debug)]
pub struct Object {
    /// What kind of plugin (the element tag).
    pub kind: Kind,
    /// Plugin name (`type` attribute; `scene` for the root).
    pub plugin: String,
    /// The `id` attribute.
    pub id: Option<String>,
    /// Its properties.
    pub props: Props,
    /// Its nested and referenced child objects, in document order.
    pub children: Vec<Child>,
    /// Where the element starts.
    pub loc: Location,
}

impl Object {
    /// `<kind type="plugin">`, for messages.
    pub fn describe(&self) -> String {
        format!("<{} type=\"{}\">", self.kind.tag(), self.plugin)
    }
}

/// All objects of a scene; the root `<scene>` is object 0.
#[derive(Clone, Debug, Default)]
pub struct Graph {
    /// Objects in document order (parents before their children).
    pub objects: Vec<Object>,
}

/// Placeholder child index of a `<ref>` not yet resolved.
pub const UNRESOLVED: usize = usize::MAX;

/// Builds the graph of a `<scene>` tree whose passes have run; warnings go to `warnings`.
pub fn build(root: &Element, warnings: &mut Vec<String>) -> Result<Graph> {
    let mut g = Graph::default();
    add_object(&mut g, root, Kind::Scene, warnings)?;
    Ok(g)
}

fn add_object(g: &mut Graph, e: &Element, kind: Kind, warnings: &mut Vec<String>) -> Result<usize> {
    let plugin = match kind {
        Kind::Scene => "scene".to_string(),
        _ => e
            .attr_value("type")
            .ok_or_else(|| {
                LoadError::new(
                    &e.loc,
                    format!("<{}> is missing its 'type' attribute", e.tag),
                )
            })?
            .to_string(),
    };
    let allowed: &[&str] = if kind == Kind::Scene {
        &["version", "id", "type"]
    } else {
        &["type", "id", "name"]
    };
    for a in &e.attrs {
        if !allowed.contains(&a.name.as_str()) {
            warnings.push(warning(
                &a.loc,
                format!("unexpected attribute '{}' on <{}> ignored", a.name, e.tag),
            ));
        }
    }
    let index = g.objects.len();
    g.objects.push(Object {
        kind,
        plugin,
        id: e.attr_value("id").map(str::to_string),
        props: Props::default(),
        children: Vec::new(),
        loc: e.loc.clone(),
    });
    for c in &e.children {
        let tag = c.tag.as_str();
        if let Some(k) = Kind::from_tag(tag).filter(|k| *k != Kind::Scene) {
            let child = add_object(g, c, k, warnings)?;
            let link = Child {
                name: c.attr_value("name").map(str::to_string),
                object: child,
                via_ref: None,
            };
            push_child(g, index, link);
        } else if PROPERTY_TAGS.contains(&tag) {
            let prop = parse_property(c, warnings)?;
            match g.objects.get_mut(index) {
                Some(o) => o.props.insert(prop)?,
                None => return Err(LoadError::new(&c.loc, "internal error: lost object")),
            }
        } else if tag == "ref" {
            let id = c
                .attr_value("id")
                .ok_or_else(|| LoadError::new(&c.loc, "<ref> is missing its 'id' attribute"))?;
            let link = Child {
                name: c.attr_value("name").map(str::to_string),
                object: UNRESOLVED,
                via_ref: Some((id.to_string(), c.loc.clone())),
            };
            push_child(g, index, link);
        } else if tag == "default" {
            return Err(LoadError::new(
                &c.loc,
                "<default> may only appear directly inside <scene>",
            ));
        } else {
            return Err(LoadError::new(
                &c.loc,
                format!("unexpected element <{tag}> inside <{}>", e.tag),
            ));
        }
    }
    Ok(index)
}

fn push_child(g: &mut Graph, parent: usize, link: Child) {
    if let Some(o) = g.objects.get_mut(parent) {
        o.children.push(link);
    }
}
