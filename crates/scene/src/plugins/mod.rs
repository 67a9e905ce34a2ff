//! Instantiation: the resolved object graph becomes a [`SceneDescription`]. The XML `type`
//! name is the plugin registry ([`is_supported`]); one file per plugin kind builds its objects.
//! Each object's unread properties are reported once it is built — an error when Mitsuba 3
//! would not reference them either ([`mitsuba_names`]), else a warning — and objects never used
//! are reported at the end.

pub mod bsdfs;
pub mod emitters;
pub mod integrator;
pub mod materials;
pub mod mitsuba_names;
pub mod sensor;
pub mod shapes;
pub mod textures;

use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};

use render::bsdf::Bsdf;
use render::scene::SceneDescription;

use crate::error::{LoadError, Location, Result, warning};
use crate::graph::{Child, Graph, Kind, Object};

/// Whether `plugin` is a supported plugin of `kind`. Integrators and samplers of any name are
/// accepted (the CLI decides about integrators; other samplers are rendered as `independent`).
pub fn is_supported(kind: Kind, plugin: &str) -> bool {
    match kind {
        Kind::Scene | Kind::Integrator | Kind::Sampler => true,
        Kind::Shape => shapes::is_supported(plugin),
        Kind::Bsdf => matches!(
            plugin,
            "diffuse"
                | "twosided"
                | "conductor"
                | "roughconductor"
                | "dielectric"
                | "thindielectric"
                | "roughdielectric"
                | "plastic"
                | "roughplastic"
                | "roughdiffuse"
                | "mask"
                | "blendbsdf"
                | "bumpmap"
                | "normalmap"
                | "ward"
                | "null"
                | "principled"
                | "principledthin"
        ),
        Kind::Sensor => sensor::SENSORS.contains(&plugin),
        Kind::Film => sensor::is_supported_film(plugin),
        Kind::Rfilter => matches!(plugin, "box" | "tent" | "gaussian" | "mitchell" | "lanczos"),
        Kind::Emitter => emitters::SUPPORTED.contains(&plugin),
        Kind::Texture => matches!(plugin, "bitmap" | "checkerboard"),
        Kind::Medium | Kind::Phase | Kind::Volume => false,
    }
}

/// Rejects the first object (in document order) whose plugin is not supported.
fn check_supported(g: &Graph) -> Result<()> {
    for o in &g.objects {
        if !is_supported(o.kind, &o.plugin) {
            return Err(LoadError::new(
                &o.loc,
                format!("unsupported {} plugin '{}'", o.kind.tag(), o.plugin),
            ));
        }
    }
    Ok(())
}

/// Instantiation state: the graph, warnings, and the BSDFs built so far.
pub struct Builder<'g> {
    /// The resolved graph.
    pub graph: &'g Graph,
    /// Warnings, formatted.
    pub warnings: Vec<String>,
    /// Per-item detail behind a summary warning, formatted as warnings.
    pub details: Vec<String>,
    /// Meshes that lost zero-area triangles, and how many triangles they lost in all.
    pub degenerate: (usize, usize),
    /// Each BSDF object's model, built once.
    bsdf_models: HashMap<usize, Bsdf>,
    /// Index in `bsdfs` of each BSDF object a shape uses.
    bsdf_index: HashMap<usize, usize>,
    /// The BSDF list of the description.
    pub bsdfs: Vec<Bsdf>,
    default_bsdf: Option<usize>,
    absorbing_bsdf: Option<usize>,
    finished: HashSet<usize>,
    /// The first property found that neither manylight nor Mitsuba 3 references.
    unreferenced: Option<LoadError>,
    /// Mesh files being read ahead on other threads.
    meshes: Option<&'g shapes::MeshPrefetch>,
}

impl<'g> Builder<'g> {
    fn new(graph: &'g Graph, meshes: Option<&'g shapes::MeshPrefetch>) -> Self {
        Self {
            meshes,
            graph,
            warnings: Vec::new(),
            details: Vec::new(),
            degenerate: (0, 0),
            bsdf_models: HashMap::new(),
            bsdf_index: HashMap::new(),
            bsdfs: Vec::new(),
            default_bsdf: None,
            absorbing_bsdf: None,
            finished: HashSet::new(),
            unreferenced: None,
        }
    }

    /// Object `i` of the graph.
    pub fn object(&self, i: usize) -> Result<&'g Object> {
        let g: &'g Graph = self.graph;
        g.objects.get(i).ok_or_else(|| {
            let loc = g.objects.first().map(|o| o.loc.clone());
            match loc {
                Some(loc) => LoadError::new(&loc, format!("internal error: no object {i}")),
                None => LoadError::new(
                    &crate::error::Location::whole_file(&std::sync::Arc::from(
                        std::path::Path::new("<scene>"),
                    )),
                    "internal error: empty graph",
                ),
            }
        })
    }

    /// Marks object `i` built and reports its unread properties (once): a property Mitsuba 3
    /// would not reference either is an error (kept until the end of instantiation, so that the
    /// first in build order is reported), one it knows and manylight ignores a warning.
    pub fn finish(&mut self, i: usize) {
        if !self.finished.insert(i) {
            return;
        }
        let Some(o) = self.graph.objects.get(i) else {
            return;
        };
        let known = mitsuba_names::referenced(o.kind, &o.plugin);
        for p in o.props.unused() {
            match known {
                Some(names) if !names.contains(&p.name.as_str()) => {
                    if self.unreferenced.is_none() {
                        self.unreferenced = Some(LoadError::new(
                            &p.loc,
                            format!(
                                "unreferenced property '{}' in {}: neither manylight nor Mitsuba 3 knows it (Mitsuba's names: {})",
                                p.name,
                                o.describe(),
                                names.join(", ")
                            ),
                        ));
                    }
                }
                _ => self.warnings.push(warning(
                    &p.loc,
                    format!("unused property '{}' in {}", p.name, o.describe()),
                )),
            }
        }
    }

    /// Marks object `i` and the objects nested in it used without reporting their properties:
    /// for what is ignored as a whole under a warning of its own (a bump map's height map).
    pub fn ignore(&mut self, i: usize) {
        if !self.finished.insert(i) {
            return;
        }
        let g: &'g Graph = self.graph;
        let Some(o) = g.objects.get(i) else {
            return;
        };
        for c in &o.children {
            self.ignore(c.object);
        }
    }

    /// The children of object `i` with the objects they link to.
    pub fn children(&self, i: usize) -> Result<Vec<(&'g Child, usize, &'g Object)>> {
        let o = self.object(i)?;
        o.children
            .iter()
            .map(|c| Ok((c, c.object, self.object(c.object)?)))
            .collect()
    }

    /// The error for a child of a kind `parent` does not accept.
    pub fn reject_child(&self, parent: &Object, child: &Child, obj: &Object) -> LoadError {
        let what = format!("a {} ({})", obj.kind.tag(), obj.describe());
        match &child.via_ref {
            Some((id, loc)) => LoadError::new(
                loc,
                format!(
                    "reference '{id}' names {what} defined at {}, which {} cannot contain",
                    obj.loc,
                    parent.describe()
                ),
            ),
            None => LoadError::new(
                &obj.loc,
                format!("{} cannot contain {what}", parent.describe()),
            ),
        }
    }

    /// The file that `name` (a property's value, given at `named_in`) refers to: relative to
    /// the file that names it (an included file, say), else to the main scene file. When
    /// neither exists, the first, so that a read error names where it was looked for first.
    pub fn resolve_file(&self, name: &str, named_in: &Location) -> Result<PathBuf> {
        Ok(resolve_path(&self.object(0)?.loc, name, named_in))
    }

    /// Pushes a warning at the location of object `i`.
    pub fn warn(&mut self, loc: &crate::error::Location, message: impl std::fmt::Display) {
        self.warnings.push(warning(loc, message));
    }

    /// The description index of BSDF object `i` (built on first use).
    pub fn bsdf_index(&mut self, i: usize) -> Result<usize> {
        if let Some(&k) = self.bsdf_index.get(&i) {
            return Ok(k);
        }
        let model = self.bsdf_model(i)?;
        self.bsdfs.push(model);
        let k = self.bsdfs.len() - 1;
        self.bsdf_index.insert(i, k);
        Ok(k)
    }

    /// The BSDF of object `i` (built once).
    pub fn bsdf_model(&mut self, i: usize) -> Result<Bsdf> {
        if let Some(b) = self.bsdf_models.get(&i) {
            return Ok(b.clone());
        }
        let b = bsdfs::build(self, i)?;
        self.finish(i);
        self.bsdf_models.insert(i, b.clone());
        Ok(b)
    }

    /// The index of the default BSDF (diffuse, reflectance 0.5), added on first use.
    pub fn default_bsdf(&mut self) -> usize {
        let mut slot = self.default_bsdf;
        let k = self.shared_bsdf(&mut slot, bsdfs::default_bsdf);
        self.default_bsdf = slot;
        k
    }

    /// The index of the BSDF of emitters that name none (diffuse, reflectance 0), added on
    /// first use.
    pub fn absorbing_bsdf(&mut self) -> usize {
        let mut slot = self.absorbing_bsdf;
        let k = self.shared_bsdf(&mut slot, bsdfs::absorbing_bsdf);
        self.absorbing_bsdf = slot;
        k
    }

    /// The index held in `slot`, or a BSDF made by `make` added once and remembered there.
    fn shared_bsdf(&mut self, slot: &mut Option<usize>, make: fn() -> Bsdf) -> usize {
        *slot.get_or_insert_with(|| {
            self.bsdfs.push(make());
            self.bsdfs.len() - 1
        })
    }
}

/// [`Builder::resolve_file`] for the scene element at `scene`.
fn resolve_path(scene: &Location, name: &str, named_in: &Location) -> PathBuf {
    let in_named = named_in.file.parent().unwrap_or(Path::new("")).join(name);
    if in_named.exists() {
        return in_named;
    }
    let in_scene = scene.file.parent().unwrap_or(Path::new("")).join(name);
    if in_scene.exists() {
        in_scene
    } else {
        in_named
    }
}

/// Builds the description of a resolved graph (object 0 is the `<scene>`). The top-level
/// mesh files are read ahead on rayon's other threads ([`shapes::MeshPrefetch`]) while this
/// thread builds the objects in order; results, warnings and errors are those of reading them
/// one after another here (see [`instantiate_with`]).
pub fn instantiate(g: &Graph) -> Result<(SceneDescription, Vec<String>)> {
    instantiate_with(g, rayon::current_num_threads().saturating_sub(1))
}

/// [`instantiate`] with `workers` threads reading mesh files ahead (0: all on this thread).
pub fn instantiate_with(g: &Graph, workers: usize) -> Result<(SceneDescription, Vec<String>)> {
    check_supported(g)?;
    let prefetch = shapes::MeshPrefetch::plan(g);
    if workers == 0 || prefetch.is_empty() {
        return build_all(Builder::new(g, None));
    }
    rayon::in_place_scope(|s| {
        for _ in 0..workers {
            s.spawn(|_| prefetch.work());
        }
        let result = build_all(Builder::new(g, Some(&prefetch)));
        prefetch.stop();
        result
    })
}

/// Builds every object reachable from the scene, in document order.
fn build_all(mut b: Builder) -> Result<(SceneDescription, Vec<String>)> {
    let g = b.graph;
    let mut desc = SceneDescription {
        spp: sensor::DEFAULT_SAMPLE_COUNT,
        ..Default::default()
    };
    let root = b.object(0)?;
    let mut have_sensor = false;
    let mut have_integrator = false;
    for (child, ci, o) in b.children(0)? {
        match o.kind {
            // A group renders only through its instances (never used: reported at the end).
            Kind::Shape if o.plugin == "shapegroup" => {}
            Kind::Shape if o.plugin == "instance" => {
                let placed = shapes::instance(&mut b, ci, desc.shapes.len())?;
                desc.shapes.extend(placed);
            }
            Kind::Shape => {
                if let Some(shape) = shapes::build(&mut b, ci, desc.shapes.len())? {
                    desc.shapes.push(shape);
                }
            }
            Kind::Bsdf => {
                b.bsdf_model(ci)?;
            }
            Kind::Sensor if !have_sensor => {
                have_sensor = true;
                let s = sensor::build(&mut b, ci)?;
                desc.camera = s.camera;
                desc.film = s.film;
                desc.spp = s.spp;
            }
            Kind::Sensor => {
                b.warn(&o.loc, "only the first sensor is used; this one is ignored");
                b.finished.insert(ci);
            }
            Kind::Integrator if !have_integrator => {
                have_integrator = true;
                desc.integrator = integrator::build(&mut b, ci)?;
            }
            Kind::Integrator => {
                b.warn(
                    &o.loc,
                    "only the first integrator is used; this one is ignored",
                );
                b.finished.insert(ci);
            }
            Kind::Emitter => desc.emitters.push(emitters::build(&mut b, ci)?),
            // Definitions (films, samplers, filters, textures) used through references elsewhere.
            Kind::Film | Kind::Rfilter | Kind::Sampler | Kind::Texture => {}
            _ => return Err(b.reject_child(root, child, o)),
        }
    }
    b.finish(0);
    let (meshes, triangles) = b.degenerate;
    if meshes > 0 {
        let meshes = match meshes {
            1 => "1 mesh".to_string(),
            n => format!("{n} meshes"),
        };
        b.warn(
            &root.loc,
            format!(
                "{triangles} triangles with zero area skipped in {meshes} (see `manylight info` for each mesh)"
            ),
        );
    }
    if !have_sensor {
        b.warn(
            &root.loc,
            "the scene has no sensor; using a default perspective camera",
        );
    }
    for (i, o) in g.objects.iter().enumerate() {
        if !b.finished.contains(&i) {
            b.warn(&o.loc, format!("{} is never used", o.describe()));
        }
    }
    if let Some(e) = b.unreferenced.take() {
        return Err(e);
    }
    desc.bsdfs = std::mem::take(&mut b.bsdfs);
    desc.details = std::mem::take(&mut b.details);
    Ok((desc, b.warnings))
}
