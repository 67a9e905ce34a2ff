//! Shape plugins: `obj`, `ply`, `serialized` (mesh files: [`crate::obj`], [`crate::ply`],
//! [`crate::serialized`]), `rectangle`, `cube`, `disk`, `cylinder` (meshes in world space) and
//! `sphere`
//! (analytic; Mitsuba folds `center`, `radius` and `to_world` into one transform, then reads the
//! centre and radius back from it, warning when it is not a similarity). All take `to_world`,
//! `flip_normals`, one nested or referenced BSDF (default: diffuse 0.5, black for an emitter, as
//! in Mitsuba) and an optional nested
//! `area` emitter. Meshes take `face_normals`; `obj` takes `flip_tex_coords` (default true),
//! `serialized` takes `shape_index` (default 0). Mesh files without normals get Mitsuba's
//! angle-weighted vertex normals, computed after the transform to world space; normals read
//! from a file are normalised after the transform, as Mitsuba does.
//!
//! Texture coordinates and tangents: a mesh's uvs are kept per vertex, and the renderer's
//! shading frame takes its first axis `s` from dp/du (`render::geometry::triangle`), which is
//! Mitsuba's convention: anisotropic BSDFs' `alpha_u` runs along dp/du.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, OnceLock};

use glam::{DMat4, DVec3};
use render::geometry::{ShapeGeometry, Sphere, TriangleMesh, primitives};
use render::scene::ShapeDesc;

use super::{Builder, emitters};
use crate::error::{LoadError, Location, Result, warning};
use crate::graph::{Graph, Kind, Object};
use crate::meshfile::{self, FilePos, MeshData, MeshFileError};
use crate::properties::Value;
use crate::{normals, obj, ply, serialized};

/// The shape plugins this module builds.
pub const PLUGINS: &[&str] = &[
    "obj",
    "ply",
    "serialized",
    "rectangle",
    "cube",
    "disk",
    "sphere",
    "cylinder",
];

/// The instancing plugins: a `shapegroup` holds shapes that render only through the
/// `instance`s that reference it ([`instance`]).
pub const INSTANCING: &[&str] = &["shapegroup", "instance"];

/// Whether `plugin` is a shape plugin this module builds.
pub fn is_supported(plugin: &str) -> bool {
    PLUGINS.contains(&plugin) || INSTANCING.contains(&plugin)
}

/// Builds shape object `i`, the `n`-th shape of the scene; `None` for a shape with nothing to
/// render (an empty mesh, or one of zero area: with a warning). Degenerate triangles are
/// dropped with a warning.
pub fn build(b: &mut Builder, i: usize, n: usize) -> Result<Option<ShapeDesc>> {
    build_placed(b, i, n, DMat4::IDENTITY, None)
}

/// Mitsuba 3's `instance` (object `i`, the `n`-th shape so far): the shapes of the one
/// `shapegroup` it references, each placed by the instance's `to_world` after its own. Mitsuba
/// intersects a shared hierarchy in the group's frame and maps the hit back, which is the same
/// surface; here each instance is expanded into world-space shapes (memory grows with the
/// instances, the image does not change). As in Mitsuba 3, a group may not hold another group,
/// an instance or an emitter, and an instance takes nothing but the group and `to_world`.
pub fn instance(b: &mut Builder, i: usize, n: usize) -> Result<Vec<ShapeDesc>> {
    let o = b.object(i)?;
    let to_world = o.props.transform("to_world")?.unwrap_or(DMat4::IDENTITY);
    let mut group = None;
    for (c, ci, co) in b.children(i)? {
        if co.kind == Kind::Shape && co.plugin == "shapegroup" && group.is_none() {
            group = Some(ci);
        } else if co.kind == Kind::Shape && co.plugin == "shapegroup" {
            let loc = c.loc(b.graph).unwrap_or(&co.loc);
            return Err(LoadError::new(loc, "an instance references one shapegroup"));
        } else {
            return Err(b.reject_child(o, c, co));
        }
    }
    let Some(g) = group else {
        return Err(LoadError::new(
            &o.loc,
            "an instance needs a shapegroup (<ref id=\"...\"/> to a <shape type=\"shapegroup\">)",
        ));
    };
    let name = o.id.clone().unwrap_or_else(|| format!("instance_{n}"));
    b.finish(i);
    b.finish(g);
    let mut out = Vec::new();
    for (c, ci, co) in b.children(g)? {
        let loc = c.loc(b.graph).unwrap_or(&co.loc);
        if co.kind != Kind::Shape {
            return Err(b.reject_child(b.object(g)?, c, co));
        }
        if INSTANCING.contains(&co.plugin.as_str()) {
            return Err(LoadError::new(
                loc,
                format!(
                    "a shapegroup cannot contain a {} (Mitsuba 3 permits no nested instancing)",
                    co.plugin
                ),
            ));
        }
        for (_, _, e) in b.children(ci)? {
            if e.kind == Kind::Emitter {
                return Err(LoadError::new(
                    &e.loc,
                    "a shape in a shapegroup cannot be an emitter (Mitsuba 3 does not instance emitters)",
                ));
            }
        }
        if let Some(shape) = build_placed(b, ci, n + out.len(), to_world, Some(&name))? {
            out.push(shape);
        }
    }
    Ok(out)
}

/// [`build`] with the shape's `to_world` preceded by `parent` (an instance's), and its name
/// qualified by the instance's.
fn build_placed(
    b: &mut Builder,
    i: usize,
    n: usize,
    parent: DMat4,
    instance: Option<&str>,
) -> Result<Option<ShapeDesc>> {
    let o = b.object(i)?;
    let p = &o.props;
    let own_to_world = p.transform("to_world")?.unwrap_or(DMat4::IDENTITY);
    let to_world = parent * own_to_world;
    let flip_normals = p.boolean("flip_normals", false)?;

    let mut bsdf = None;
    let mut area_radiance = None;
    for (c, ci, co) in b.children(i)? {
        let loc = c.loc(b.graph).unwrap_or(&co.loc);
        match co.kind {
            Kind::Bsdf if bsdf.is_none() => bsdf = Some(b.bsdf_index(ci)?),
            Kind::Emitter if area_radiance.is_none() => {
                area_radiance = Some(emitters::area_radiance(b, ci)?)
            }
            Kind::Bsdf | Kind::Emitter => {
                return Err(LoadError::new(
                    loc,
                    format!("a shape can have only one {}", co.kind.tag()),
                ));
            }
            _ => return Err(b.reject_child(o, c, co)),
        }
    }

    let geometry = match o.plugin.as_str() {
        // Mitsuba intersects an instanced sphere in the group's frame, so an instance that
        // scales unevenly makes it an ellipsoid, which this analytic sphere cannot be.
        "sphere" if !is_similarity(parent) => {
            return Err(LoadError::new(
                &o.loc,
                "a sphere in an instance that scales or shears unevenly (an ellipsoid) is not supported; use a mesh, or a uniform scale",
            ));
        }
        "sphere" => match sphere(b, o, to_world, flip_normals)? {
            Some(s) => ShapeGeometry::Sphere(s),
            None => {
                b.finish(i);
                return Ok(None);
            }
        },
        "rectangle" | "cube" | "disk" => {
            let mut mesh = match o.plugin.as_str() {
                "rectangle" => primitives::rectangle(),
                "cube" => primitives::cube(),
                _ => primitives::disk(),
            };
            if p.boolean("face_normals", false)? {
                mesh.normals.clear();
            }
            place(&mut mesh, to_world, flip_normals);
            // Mitsuba's rectangle and disk are analytic: their normal is the local +z mapped by
            // the inverse transpose of to_world. A mirroring transform (negative determinant)
            // reverses the triangles' winding, which would turn our tessellation's geometric
            // normal — and the emitting side — the other way; restore it. (Mitsuba's cube is a
            // mesh, whose normals follow the winding, so it stays as transformed.)
            if o.plugin != "cube" && to_world.determinant() < 0.0 {
                for t in &mut mesh.indices {
                    t.swap(1, 2);
                }
            }
            if !drop_degenerate_triangles(b, o, &mut mesh) {
                b.finish(i);
                return Ok(None);
            }
            ShapeGeometry::Mesh(mesh)
        }
        "cylinder" => match cylinder(b, o, parent, own_to_world, flip_normals)? {
            Some(mesh) => ShapeGeometry::Mesh(mesh),
            None => {
                b.finish(i);
                return Ok(None);
            }
        },
        "obj" | "ply" | "serialized" => match file_mesh(b, i, o, to_world, flip_normals)? {
            Some(mesh) => ShapeGeometry::Mesh(mesh),
            None => {
                b.finish(i);
                return Ok(None);
            }
        },
        "shapegroup" | "instance" => {
            return Err(LoadError::new(
                &o.loc,
                format!("a {} belongs at the top level of the scene", o.plugin),
            ));
        }
        other => {
            return Err(LoadError::new(
                &o.loc,
                format!("unsupported shape plugin '{other}'"),
            ));
        }
    };
    let bsdf = match bsdf {
        Some(k) => k,
        // Mitsuba (3 and 0.x alike) gives an emitter that names no BSDF an all-absorbing one.
        None if area_radiance.is_some() => b.absorbing_bsdf(),
        None => b.default_bsdf(),
    };
    b.finish(i);
    let own = o.id.clone().unwrap_or_else(|| format!("{}_{n}", o.plugin));
    Ok(Some(ShapeDesc {
        name: match instance {
            Some(inst) => format!("{inst}/{own}"),
            None => own,
        },
        geometry,
        bsdf,
        area_radiance,
    }))
}

/// Whether triangle (a, b, c) has no area worth the name: an edge of zero length, vertices
/// collinear to within f32 precision (|e₁ × e₂| ≤ 10⁻⁷ |e₁| |e₂|), or a non-finite cross product.
/// Such a triangle cannot be hit reliably, has no normal, and as part of an emitter cannot be
/// sampled by area.
fn is_degenerate(a: glam::Vec3, b: glam::Vec3, c: glam::Vec3) -> bool {
    let (e1, e2) = (b - a, c - a);
    let cross = e1.cross(e2).length();
    !cross.is_finite() || cross <= 1e-7 * e1.length() * e2.length()
}

/// Removes the mesh's degenerate triangles (in world space): (triangles before, dropped).
fn retain_nondegenerate(mesh: &mut TriangleMesh) -> (usize, usize) {
    let before = mesh.indices.len();
    let positions = &mesh.positions;
    mesh.indices.retain(|t| {
        !is_degenerate(
            positions[t[0] as usize],
            positions[t[1] as usize],
            positions[t[2] as usize],
        )
    });
    (before, before - mesh.indices.len())
}

/// Reports the `dropped` of `before` degenerate triangles of a mesh, counted for the one
/// summary warning and described in the details; `false`, with a warning that the shape is
/// skipped, when none is left (a zero-area shape or emitter).
fn report_degenerate(b: &mut Builder, o: &Object, before: usize, dropped: usize) -> bool {
    if dropped == before {
        b.warn(
            &o.loc,
            format!(
                "the {} has zero area in world space (all {before} triangles degenerate); shape skipped",
                o.plugin
            ),
        );
        return false;
    }
    if dropped > 0 {
        b.details.push(warning(
            &o.loc,
            format!("{dropped} of {before} triangles have zero area; skipped"),
        ));
        b.degenerate.0 += 1;
        b.degenerate.1 += dropped;
    }
    true
}

/// Removes the mesh's degenerate triangles (in world space), counted for the one summary warning
/// and described in the details; `false`, with a warning that the shape is skipped, when none
/// is left (a zero-area shape or emitter).
fn drop_degenerate_triangles(b: &mut Builder, o: &Object, mesh: &mut TriangleMesh) -> bool {
    let (before, dropped) = retain_nondegenerate(mesh);
    report_degenerate(b, o, before, dropped)
}

/// Transforms a local mesh to world space (skipped for the identity) and sets its flip flag.
fn place(mesh: &mut TriangleMesh, to_world: DMat4, flip_normals: bool) {
    if to_world != DMat4::IDENTITY {
        mesh.transform(to_world.as_mat4());
    }
    mesh.flip_normals = flip_normals;
}

/// Whether the linear part of `m` is a rotation (or mirror) times a uniform scale.
fn is_similarity(m: DMat4) -> bool {
    let c = [m.x_axis, m.y_axis, m.z_axis].map(|v| v.truncate());
    let r = c[0].length();
    let tol = 1e-5 * r.max(1e-30);
    (c[1].length() - r).abs() <= tol
        && (c[2].length() - r).abs() <= tol
        && c[0].dot(c[1]).abs() <= tol * r
        && c[0].dot(c[2]).abs() <= tol * r
        && c[1].dot(c[2]).abs() <= tol * r
}

/// The world-space sphere, or `None` (with a warning) for one of zero radius.
fn sphere(
    b: &mut Builder,
    o: &Object,
    to_world: DMat4,
    flip_normals: bool,
) -> Result<Option<Sphere>> {
    let p = &o.props;
    let center = p.vector("center", DVec3::ZERO)?;
    let radius = p.float("radius", 1.0)?;
    if radius == 0.0 {
        let loc = p.get("radius").map(|q| &q.loc).unwrap_or(&o.loc);
        b.warn(loc, "the sphere's radius is zero (no area); shape skipped");
        return Ok(None);
    }
    if !(radius > 0.0) {
        let loc = p.get("radius").map(|q| &q.loc).unwrap_or(&o.loc);
        return Err(LoadError::new(loc, "the sphere's radius must be positive"));
    }
    let m = to_world * DMat4::from_translation(center) * DMat4::from_scale(DVec3::splat(radius));
    let r = m.x_axis.truncate().length();
    if !is_similarity(m) {
        b.warn(
            &o.loc,
            "the sphere's to_world has non-uniform scaling or shear; only its x scale is used",
        );
    }
    let c = m.transform_point3(DVec3::ZERO);
    if r == 0.0 || (r as f32) == 0.0 {
        b.warn(
            &o.loc,
            "the sphere's to_world scales it to zero radius (no area); shape skipped",
        );
        return Ok(None);
    }
    if !(r > 0.0 && r.is_finite() && c.is_finite()) {
        return Err(LoadError::new(
            &o.loc,
            "the sphere's transform is degenerate",
        ));
    }
    Ok(Some(Sphere {
        center: c.as_vec3(),
        radius: r as f32,
        flip_normals,
    }))
}

/// The world-space `cylinder` (tessellated: [`primitives::cylinder`]), or `None` (with a warning)
/// for one of zero length or radius. As Mitsuba 3, the centre line from `p0` to `p1` and the
/// `radius` become the transform `to_world · translate(p0) · to_frame(d/|d|) · scale(r, r, |d|)`
/// of the unit cylinder, with the frame around the axis built as Mitsuba's `coordinate_system`
/// builds it (which fixes where u = 0 lies); Mitsuba warns about shear and about unequal scales
/// across the axis in the cylinder's own `to_world` and then uses the x scale, where this mesh
/// takes the transform whole. An instance's transform (`parent`) applies to the surface whole in
/// Mitsuba too.
fn cylinder(
    b: &mut Builder,
    o: &Object,
    parent: DMat4,
    to_world: DMat4,
    flip_normals: bool,
) -> Result<Option<TriangleMesh>> {
    let p = &o.props;
    let p0 = p.vector("p0", DVec3::ZERO)?;
    let p1 = p.vector("p1", DVec3::Z)?;
    let radius = p.float("radius", 1.0)?;
    let loc_of = |name: &str| p.get(name).map(|q| &q.loc).unwrap_or(&o.loc).clone();
    if !radius.is_finite() || radius < 0.0 {
        return Err(LoadError::new(
            &loc_of("radius"),
            "the cylinder's radius must be a finite non-negative number",
        ));
    }
    let axis = p1 - p0;
    let length = axis.length();
    if !length.is_finite() {
        return Err(LoadError::new(
            &o.loc,
            "the cylinder's p0 and p1 must be finite",
        ));
    }
    if radius == 0.0 || length == 0.0 {
        b.warn(
            &o.loc,
            "the cylinder has zero radius or p0 = p1 (no area); shape skipped",
        );
        return Ok(None);
    }
    let frame = render::math::Frame::from_normal((axis / length).as_vec3());
    let to_frame = DMat4::from_cols(
        frame.s.as_dvec3().extend(0.0),
        frame.t.as_dvec3().extend(0.0),
        frame.n.as_dvec3().extend(0.0),
        glam::DVec4::W,
    );
    let m = to_world
        * DMat4::from_translation(p0)
        * to_frame
        * DMat4::from_scale(DVec3::new(radius, radius, length));
    let (sx, sy) = (m.x_axis.truncate(), m.y_axis.truncate());
    if (sx.length() - sy.length()).abs() > 1e-6 * sx.length().max(sy.length())
        || sx.dot(sy).abs() > 1e-6 * sx.length() * sy.length()
    {
        b.warn(
            &o.loc,
            "the cylinder's to_world scales or shears it unevenly across its axis; Mitsuba 3 uses its x scale as the radius, this renders the transformed (elliptic) cylinder",
        );
    }
    let mut mesh = primitives::cylinder();
    place(&mut mesh, parent * m, flip_normals);
    if !drop_degenerate_triangles(b, o, &mut mesh) {
        return Ok(None);
    }
    Ok(Some(mesh))
}

/// The format of a mesh file and its reading options.
#[derive(Clone, Copy, Debug, PartialEq)]
enum MeshFormat {
    Obj { flip_tex_coords: bool },
    Ply,
    Serialized { shape_index: u32 },
}

/// Everything reading one mesh file and placing it in world space depends on, as plain data:
/// the work that [`MeshPrefetch`] hands to other threads (the graph, whose properties track
/// their reads, stays on the loading thread). Equal jobs give equal [`MeshOutcome`]s.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshJob {
    format: MeshFormat,
    path: PathBuf,
    to_world: DMat4,
    flip_normals: bool,
    face_normals: bool,
}

/// What a [`MeshJob`] found, for [`file_mesh`] to report in the order the sequential reader
/// reported it: the first error, else the mesh with the warnings and counts on the way.
#[derive(Debug)]
pub enum MeshOutcome {
    /// The file could not be read (the I/O error's text).
    Unreadable(String),
    /// An OBJ error at a line and column.
    Obj(obj::ObjIssue),
    /// A PLY or serialized error, or a failed [`meshfile::validate`].
    File(MeshFileError),
    /// The mesh read.
    Read(Box<ReadMesh>),
}

/// A mesh read and placed in world space, with what its reporting needs.
#[derive(Debug)]
pub struct ReadMesh {
    obj_warnings: Vec<obj::ObjIssue>,
    file_warnings: Vec<String>,
    /// The file has no faces (the mesh is empty).
    no_faces: bool,
    mesh: TriangleMesh,
    /// The first vertex that `to_world` maps to a non-finite position (the mesh is not
    /// processed further).
    non_finite: Option<usize>,
    /// Triangles before dropping the degenerate ones, and how many were dropped.
    degenerate: (usize, usize),
    /// Vertices left without a computed normal.
    normals_invalid: usize,
}

impl MeshJob {
    /// Reads, validates and places the mesh: the same steps, in the same order, as reading on
    /// the loading thread, so the outcome does not depend on the thread.
    pub fn run(&self) -> MeshOutcome {
        let bytes = match render::image_io::files::read_regular_file(&self.path) {
            Ok(b) => b,
            Err(e) => return MeshOutcome::Unreadable(e.to_string()),
        };
        let mut obj_warnings = Vec::new();
        let mut file_warnings = Vec::new();
        let parsed = match self.format {
            MeshFormat::Obj { flip_tex_coords } => {
                obj::parse_bytes(&bytes, flip_tex_coords).map(|out| {
                    obj_warnings = out.warnings;
                    let m = out.mesh;
                    MeshData {
                        positions: m.positions,
                        normals: m.normals,
                        uvs: m.uvs,
                        indices: m.indices,
                    }
                })
            }
            MeshFormat::Ply => match ply::parse(&bytes) {
                Ok(out) => {
                    file_warnings = out.warnings;
                    Ok(out.mesh)
                }
                Err(e) => return MeshOutcome::File(e),
            },
            MeshFormat::Serialized { shape_index } => {
                match serialized::parse(&bytes, shape_index) {
                    Ok(out) => {
                        file_warnings = out.warnings;
                        Ok(out.mesh)
                    }
                    Err(e) => return MeshOutcome::File(e),
                }
            }
        };
        drop(bytes);
        let data = match parsed {
            Ok(d) => d,
            Err(e) => return MeshOutcome::Obj(e),
        };
        if let Err(e) = meshfile::validate(&data, |_| FilePos::File, |_| FilePos::File) {
            return MeshOutcome::File(e);
        }
        let mut read = ReadMesh {
            obj_warnings,
            file_warnings,
            mesh: TriangleMesh {
                positions: Vec::new(),
                normals: Vec::new(),
                uvs: Vec::new(),
                indices: Vec::new(),
                flip_normals: false,
            },
            no_faces: data.indices.is_empty(),
            non_finite: None,
            degenerate: (0, 0),
            normals_invalid: 0,
        };
        if read.no_faces {
            return MeshOutcome::Read(Box::new(read));
        }
        let mut mesh = TriangleMesh {
            positions: data.positions,
            normals: if self.face_normals {
                Vec::new()
            } else {
                // Mitsuba normalises the normals it reads (after the transform, which does it
                // too).
                let mut n = data.normals;
                for v in &mut n {
                    *v = v.normalize_or_zero();
                }
                n
            },
            uvs: data.uvs,
            indices: data.indices,
            flip_normals: false,
        };
        place(&mut mesh, self.to_world, self.flip_normals);
        if let Some(i) = mesh.positions.iter().position(|q| !q.is_finite()) {
            read.non_finite = Some(i);
            read.mesh = mesh;
            return MeshOutcome::Read(Box::new(read));
        }
        read.degenerate = retain_nondegenerate(&mut mesh);
        if !mesh.indices.is_empty() && mesh.normals.is_empty() && !self.face_normals {
            let (n, invalid) = normals::vertex_normals(&mesh.positions, &mesh.indices);
            read.normals_invalid = invalid;
            mesh.normals = n;
        }
        read.mesh = mesh;
        MeshOutcome::Read(Box::new(read))
    }
}

/// The value of property `name` without marking it read (for planning only).
fn peek<'a>(o: &'a Object, name: &str) -> Option<&'a Value> {
    o.props.iter().find(|q| q.name == name).map(|q| &q.value)
}

/// The job [`file_mesh`] will make for top-level shape `o`, read without marking properties
/// used; `None` where a property has a type the reader would reject (the loading thread then
/// reports it). A wrong guess costs time, never a result: [`MeshPrefetch::take`] hands an
/// outcome over only for an equal job.
fn planned_job(g: &Graph, o: &Object) -> Option<MeshJob> {
    let boolean = |name: &str, default: bool| match peek(o, name) {
        None => Some(default),
        Some(Value::Boolean(v)) => Some(*v),
        Some(_) => None,
    };
    let format = match o.plugin.as_str() {
        "obj" => MeshFormat::Obj {
            flip_tex_coords: boolean("flip_tex_coords", true)?,
        },
        "ply" => MeshFormat::Ply,
        "serialized" => {
            let index = match peek(o, "shape_index") {
                None => 0,
                Some(Value::Integer(v)) => *v,
                _ => return None,
            };
            MeshFormat::Serialized {
                shape_index: u32::try_from(index).ok().filter(|&i| i < u32::MAX)?,
            }
        }
        _ => return None,
    };
    let own = match peek(o, "to_world") {
        None => DMat4::IDENTITY,
        Some(Value::Transform(m)) => *m,
        Some(_) => return None,
    };
    let filename = o.props.iter().find(|q| q.name == "filename")?;
    let Value::String(name) = &filename.value else {
        return None;
    };
    let scene = &g.objects.first()?.loc;
    Some(MeshJob {
        format,
        path: super::resolve_path(scene, name, &filename.loc),
        // As `build_placed` composes it for a top-level shape.
        to_world: DMat4::IDENTITY * own,
        flip_normals: boolean("flip_normals", false)?,
        face_normals: boolean("face_normals", false)?,
    })
}

/// The scene's top-level mesh files read ahead on rayon's threads while the loading thread
/// builds objects in document order: files are claimed in that order from one counter, by
/// the workers and by the loading thread itself whenever the mesh it needs is not ready, so no
/// thread waits while there is a file left to read. Each outcome is handed over once, to the
/// shape it was planned for; the loading thread reports it exactly as if it had read the file
/// then (the parallel load equals the sequential one: `plugins::tests`).
pub struct MeshPrefetch {
    jobs: Vec<(usize, MeshJob)>,
    by_object: HashMap<usize, usize>,
    slots: Vec<OnceLock<Mutex<Option<MeshOutcome>>>>,
    next: AtomicUsize,
    stop: AtomicBool,
}

impl MeshPrefetch {
    /// The jobs of the mesh-file shapes among the scene's children (object 0's), in order.
    pub fn plan(g: &Graph) -> Self {
        let mut jobs = Vec::new();
        let mut by_object = HashMap::new();
        if let Some(root) = g.objects.first() {
            for c in &root.children {
                let Some(o) = g.objects.get(c.object) else {
                    continue;
                };
                if o.kind != Kind::Shape || by_object.contains_key(&c.object) {
                    continue;
                }
                if let Some(job) = planned_job(g, o) {
                    by_object.insert(c.object, jobs.len());
                    jobs.push((c.object, job));
                }
            }
        }
        let slots = jobs.iter().map(|_| OnceLock::new()).collect();
        Self {
            jobs,
            by_object,
            slots,
            next: AtomicUsize::new(0),
            stop: AtomicBool::new(false),
        }
    }

    /// No planned jobs (nothing to run ahead).
    pub fn is_empty(&self) -> bool {
        self.jobs.is_empty()
    }

    fn slot(&self, k: usize) -> &Mutex<Option<MeshOutcome>> {
        self.slots[k].get_or_init(|| Mutex::new(Some(self.jobs[k].1.run())))
    }

    /// Claims and runs the next unclaimed job; `false` when none is left or loading stopped.
    fn run_next(&self) -> bool {
        if self.stop.load(Ordering::Relaxed) {
            return false;
        }
        let k = self.next.fetch_add(1, Ordering::Relaxed);
        if k >= self.jobs.len() {
            return false;
        }
        self.slot(k);
        true
    }

    /// A worker's loop: run jobs until none is left.
    pub fn work(&self) {
        while self.run_next() {}
    }

    /// Stops the workers after the jobs they are running (loading failed or finished).
    pub fn stop(&self) {
        self.stop.store(true, Ordering::Relaxed);
    }

    /// The outcome planned for object `object`, if its job equals `job` and it was not taken
    /// yet; the calling thread runs jobs (the next unclaimed ones first) until it is ready.
    fn take(&self, object: usize, job: &MeshJob) -> Option<MeshOutcome> {
        let &k = self.by_object.get(&object)?;
        if self.jobs[k].1 != *job {
            return None;
        }
        while self.slots[k].get().is_none() && self.run_next() {}
        let mut slot = self.slot(k).lock().ok()?;
        slot.take()
    }
}

/// Reads the mesh file of an `obj`, `ply` or `serialized` shape and places it in world space;
/// `None` (with a warning) for a mesh without faces or without area. The reading itself is a
/// [`MeshJob`], done ahead by [`MeshPrefetch`] for top-level shapes.
fn file_mesh(
    b: &mut Builder,
    i: usize,
    o: &Object,
    to_world: DMat4,
    flip_normals: bool,
) -> Result<Option<TriangleMesh>> {
    let p = &o.props;
    let face_normals = p.boolean("face_normals", false)?;
    let Some(name) = p.string("filename")? else {
        return Err(LoadError::new(
            &o.loc,
            format!("a {} shape needs a 'filename'", o.plugin),
        ));
    };
    let name_loc = p
        .get("filename")
        .map(|q| q.loc.clone())
        .unwrap_or(o.loc.clone());
    let path = b.resolve_file(name, &name_loc)?;
    let file: Arc<Path> = Arc::from(path.as_path());
    let format = match o.plugin.as_str() {
        "obj" => MeshFormat::Obj {
            flip_tex_coords: p.boolean("flip_tex_coords", true)?,
        },
        "ply" => MeshFormat::Ply,
        "serialized" => MeshFormat::Serialized {
            shape_index: p.integer_in("shape_index", 0, (0, u32::MAX as i64 - 1), &o.loc)? as u32,
        },
        other => {
            return Err(LoadError::new(
                &o.loc,
                format!("internal error: '{other}' is not a mesh file shape"),
            ));
        }
    };
    let job = MeshJob {
        format,
        path,
        to_world,
        flip_normals,
        face_normals,
    };
    let outcome = match b.meshes.and_then(|m| m.take(i, &job)) {
        Some(outcome) => outcome,
        None => job.run(),
    };
    let path = &job.path;
    let file_error = |e: MeshFileError| -> LoadError {
        let loc = match e.pos {
            FilePos::Text { line, col } => Location::new(&file, line, col),
            _ => Location::whole_file(&file),
        };
        LoadError::new(&loc, e.message_with_offset()).with_context(&o.loc)
    };
    let read = match outcome {
        MeshOutcome::Unreadable(e) => {
            return Err(LoadError::new(
                &name_loc,
                format!("cannot read mesh file '{}': {e}", path.display()),
            ));
        }
        MeshOutcome::Obj(e) => {
            return Err(
                LoadError::new(&Location::new(&file, e.line, e.col), e.message)
                    .with_context(&o.loc),
            );
        }
        MeshOutcome::File(e) => return Err(file_error(e)),
        MeshOutcome::Read(read) => read,
    };
    for w in &read.obj_warnings {
        let loc = Location::new(&file, w.line, w.col);
        b.warnings.push(warning(
            &loc,
            format!("{} (named by the element at {})", w.message, o.loc),
        ));
    }
    for w in &read.file_warnings {
        b.warnings.push(warning(
            &Location::whole_file(&file),
            format!("{w} (named by the element at {})", o.loc),
        ));
    }
    let ReadMesh {
        no_faces,
        mesh,
        non_finite,
        degenerate: (before, dropped),
        normals_invalid,
        ..
    } = *read;
    if no_faces {
        b.warn(
            &name_loc,
            format!("mesh '{}' has no faces; shape skipped", path.display()),
        );
        return Ok(None);
    }
    if let Some(i) = non_finite {
        return Err(LoadError::new(
            &o.loc,
            format!(
                "to_world maps vertex {i} of '{}' to a non-finite position",
                path.display()
            ),
        ));
    }
    if !report_degenerate(b, o, before, dropped) {
        return Ok(None);
    }
    if normals_invalid > 0 {
        b.warn(
            &name_loc,
            format!("computed vertex normals ({normals_invalid} invalid vertices)"),
        );
    }
    Ok(Some(mesh))
}
