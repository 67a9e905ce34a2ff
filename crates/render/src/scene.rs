//! The scene: what a loader describes ([`SceneDescription`]) and what integrators render
//! ([`Scene`], compiled once: acceleration structure, emitters and their sampling distribution).

use crate::accel::{self, Accel};
use crate::bsdf::Bsdf;
use crate::camera::Camera;
use crate::emitter::{AreaEmitter, Emitter, EmitterSet};
use crate::film::FilmDesc;
use crate::geometry::{Hit, ShapeGeometry, Sphere, SurfacePoint};
use crate::texture::Texture;

/// One shape as described: geometry, the index of its BSDF, and its area emission if any.
#[derive(Clone, Debug)]
pub struct ShapeDesc {
    /// The shape's `id` in the scene file, or a generated name.
    pub name: String,
    pub geometry: ShapeGeometry,
    /// Index into [`SceneDescription::bsdfs`].
    pub bsdf: usize,
    /// Emitted radiance of an `area` emitter attached to the shape (front side only; a
    /// constant or a texture looked up by surface uv).
    pub area_radiance: Option<Texture>,
}

/// The integrator element of a scene file.
#[derive(Clone, Debug)]
pub struct IntegratorDesc {
    /// Plugin name (`path`, `vpl`, …) as written in the file.
    pub kind: String,
    /// Where the element starts (`file:line:col`; empty when there is no element).
    pub location: String,
    /// Mitsuba's meaning: −1 unbounded, 1 = emitters seen directly, 2 = direct light, …
    pub max_depth: i32,
    /// Depth from which Russian roulette starts (Mitsuba's `rr_depth`, default 5).
    pub rr_depth: i32,
    /// Hide directly visible emitters (Mitsuba's `hide_emitters`).
    pub hide_emitters: bool,
    /// The other properties, as written and located: the integrator named `kind` reads and
    /// validates them ([`crate::integrator::params`]).
    pub properties: Vec<crate::integrator::params::Param>,
}

impl Default for IntegratorDesc {
    fn default() -> Self {
        Self {
            kind: "path".into(),
            location: String::new(),
            max_depth: -1,
            rr_depth: 5,
            hide_emitters: false,
            properties: Vec::new(),
        }
    }
}

/// Everything a loader produces: plain data, no acceleration structures.
#[derive(Clone, Debug, Default)]
pub struct SceneDescription {
    pub shapes: Vec<ShapeDesc>,
    pub bsdfs: Vec<Bsdf>,
    pub camera: Camera,
    pub film: FilmDesc,
    /// The sampler's `sample_count` (samples per pixel).
    pub spp: u32,
    pub integrator: IntegratorDesc,
    /// Emitters that are not attached to shapes (point, spot, directional, constant, envmap),
    /// in file order. Infinite ones get the scene's bounding sphere in [`Scene::build`].
    pub emitters: Vec<Emitter>,
    /// Warnings collected while loading (already formatted with file and line).
    pub warnings: Vec<String>,
    /// What a summary warning stands for, item by item (each mesh's zero-area triangles),
    /// formatted as warnings are: for `manylight info`, not printed with every render.
    pub details: Vec<String>,
}

/// A compiled scene, shared read-only by all render threads.
pub struct Scene {
    pub shapes: Vec<ShapeDesc>,
    pub bsdfs: Vec<Bsdf>,
    pub camera: Camera,
    pub film: FilmDesc,
    pub spp: u32,
    pub integrator: IntegratorDesc,
    pub accel: Box<dyn Accel>,
    pub emitters: EmitterSet,
    /// For each shape, the index of its emitter in `emitters.emitters`, if it emits.
    pub shape_emitter: Vec<Option<u32>>,
    /// Centre and radius of a sphere bounding all geometry.
    pub bounding_sphere: (crate::math::Vec3, f32),
}

impl Scene {
    /// Compiles a description: builds the acceleration structure and the emitter sampling
    /// structures.
    pub fn build(mut desc: SceneDescription) -> Scene {
        // The accelerator takes the geometry as one slice: it is moved out of the shapes for
        // the build and back afterwards, not copied (a scene's meshes can take gigabytes).
        let placeholder = || {
            ShapeGeometry::Sphere(Sphere {
                center: crate::math::Vec3::ZERO,
                radius: 0.0,
                flip_normals: false,
            })
        };
        let geometry: Vec<ShapeGeometry> = desc
            .shapes
            .iter_mut()
            .map(|s| std::mem::replace(&mut s.geometry, placeholder()))
            .collect();
        let accel = accel::build(&geometry);
        let bounding_sphere = bounding_sphere(&geometry);
        for (s, g) in desc.shapes.iter_mut().zip(geometry) {
            s.geometry = g;
        }
        let mut all = Vec::new();
        let mut shape_emitter = vec![None; desc.shapes.len()];
        for (i, s) in desc.shapes.iter().enumerate() {
            if let Some(radiance) = &s.area_radiance {
                shape_emitter[i] = Some(all.len() as u32);
                all.push(Emitter::Area(AreaEmitter::new(
                    i as u32,
                    &s.geometry,
                    radiance.clone(),
                )));
            }
        }
        for mut e in desc.emitters {
            e.set_scene_sphere(bounding_sphere.0, bounding_sphere.1);
            all.push(e);
        }
        Scene {
            emitters: EmitterSet::new(all),
            shape_emitter,
            accel,
            shapes: desc.shapes,
            bsdfs: desc.bsdfs,
            camera: desc.camera,
            film: desc.film,
            spp: desc.spp,
            integrator: desc.integrator,
            bounding_sphere,
        }
    }

    /// Surface point of a hit, its shading frame perturbed when the shape's BSDF is a
    /// `bumpmap` or `normalmap` ([`crate::bsdf::perturb`]): the one place every integrator's
    /// hits pass through, so all of them see the same perturbed frame.
    #[inline]
    pub fn surface_point(&self, hit: &Hit) -> SurfacePoint {
        let shape = &self.shapes[hit.shape as usize];
        let mut sp = shape.geometry.surface_point(hit);
        if let Some(p) = self.bsdfs[shape.bsdf].perturbation() {
            let (dpdu, dpdv) = shape.geometry.uv_derivatives(hit);
            p.apply(&mut sp, dpdu, dpdv);
        }
        sp
    }

    /// The BSDF of shape `shape`.
    #[inline]
    pub fn bsdf_of(&self, shape: u32) -> &Bsdf {
        &self.bsdfs[self.shapes[shape as usize].bsdf]
    }
}

fn bounding_sphere(shapes: &[ShapeGeometry]) -> (crate::math::Vec3, f32) {
    use crate::math::Vec3;
    let mut lo = Vec3::splat(f32::INFINITY);
    let mut hi = Vec3::splat(f32::NEG_INFINITY);
    for s in shapes {
        let (a, b) = s.bounds();
        lo = lo.min(a);
        hi = hi.max(b);
    }
    if !(lo.x <= hi.x) {
        return (Vec3::ZERO, 1.0);
    }
    let c = (lo + hi) * 0.5;
    (c, (hi - c).length().max(1e-6))
}
