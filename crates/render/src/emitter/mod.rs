//! Emitters, as a closed enum so the integrators' hot loops dispatch without virtual calls.
//!
//! Kinds (Mitsuba 3 plugin names): [`area`] lights on shapes, [`point`] and [`spot`] lights
//! (delta in position), [`directional`] lights (delta in direction) and the infinite
//! [`constant`], [`envmap`] and [`sunsky`] environments. Every emitter answers four questions:
//!
//! - **direct sampling** from a reference point ([`Emitter::sample_direct`], the next-event
//!   estimator's light sample) with its solid-angle density ([`Emitter::pdf_direct`]; delta
//!   lights report `pdf = 1` and `is_delta`, and are never combined by MIS);
//! - **evaluation** of radiance reaching a point along a ray that hit an area light
//!   ([`area::AreaEmitter::radiance`]) or escaped the scene ([`Emitter::eval_infinite`]);
//! - **emission sampling** for light tracing ([`Emitter::sample_emission`]): an origin and a
//!   direction with densities `pdf_pos` (area measure; 1 for a delta position) and `pdf_dir`
//!   (solid angle; 1 for a delta direction) and the weight `L_e·|cos θ| / (pdf_pos · pdf_dir)`,
//!   a power whose expectation is [`Emitter::power`]. Directional and environment lights start
//!   their rays on a disc of the scene's bounding-sphere radius, perpendicular to the ray and
//!   outside the scene, as Mitsuba's `sample_ray` does (Veach 1997, §8.3.2 — the flux through
//!   the disc is all the flux that can reach the scene);
//! - **power**, by which the finite emitters are chosen ([`EmitterSet::selection`],
//!   [`selection_weights`]; those at infinity get a uniform share).
//!
//! Infinite lights need the scene's bounding sphere; [`Emitter::set_scene_sphere`] gives it to
//! them when the scene is compiled (Mitsuba's `set_scene`).

pub mod area;
pub mod constant;
pub mod directional;
pub mod distribution2d;
pub mod envmap;
pub mod point;
pub mod spot;
pub mod sunsky;

pub use area::AreaEmitter;
pub use constant::ConstantEmitter;
pub use directional::DirectionalEmitter;
pub use envmap::EnvmapEmitter;
pub use point::PointEmitter;
pub use spot::SpotEmitter;
pub use sunsky::{SunskyEmitter, SunskyParams};

use crate::math::{Frame, Rgb, Vec2, Vec3, luminance};
use crate::sampling::alias::AliasTable;
use crate::sampling::warp::square_to_concentric_disk;
use crate::scene::ShapeDesc;

/// What lies at the end of a direct-light sample, which decides how its shadow ray is built.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DirectTarget {
    /// A point on a surface (`p`, normal `n`): the shadow segment is offset off both surfaces.
    Surface,
    /// A point in space (point and spot lights): the segment ends at `p`.
    Point,
    /// A direction (directional and environment lights): the shadow ray is unbounded.
    Infinite,
}

/// A light sample as seen from a reference point.
#[derive(Clone, Copy, Debug)]
pub struct DirectSample {
    /// Unit direction from the reference point towards the emitter.
    pub dir: Vec3,
    /// Distance to the sampled point; `f32::INFINITY` for infinite lights.
    pub dist: f32,
    /// The sampled point (unused for infinite lights).
    pub p: Vec3,
    /// Surface normal at `p` for area lights, zero otherwise.
    pub n: Vec3,
    /// Emitted radiance arriving along `-dir` divided by `pdf`: `L_e/pdf` for area and
    /// environment lights, `I·falloff/d²` for point and spot lights, `E` for directional lights.
    pub weight: Rgb,
    /// Solid-angle density of the sample at the reference point; 1 for delta lights.
    pub pdf: f32,
    /// Whether the emitter is a delta light (no MIS: BSDF sampling cannot reach it).
    pub is_delta: bool,
    /// How to trace the shadow ray.
    pub target: DirectTarget,
}

/// An emitted ray for light tracing.
#[derive(Clone, Copy, Debug)]
pub struct EmissionSample {
    /// Ray origin.
    pub origin: Vec3,
    /// Geometric normal when the origin lies on a surface (area lights), for the ray offset.
    pub surface_normal: Option<Vec3>,
    /// Unit direction the light travels in.
    pub dir: Vec3,
    /// `L_e · |cos θ| / (pdf_pos · pdf_dir)` (a power; its mean is [`Emitter::power`]).
    pub weight: Rgb,
    /// Area density of the origin (1 for a delta position).
    pub pdf_pos: f32,
    /// Solid-angle density of the direction (1 for a delta direction).
    pub pdf_dir: f32,
}

/// One emitter of any kind.
#[derive(Clone, Debug)]
pub enum Emitter {
    /// Diffuse area light on a shape.
    Area(AreaEmitter),
    /// Isotropic point light.
    Point(PointEmitter),
    /// Spot light with Mitsuba's linear angular falloff.
    Spot(SpotEmitter),
    /// Distant light arriving from one direction.
    Directional(DirectionalEmitter),
    /// Uniform environment.
    Constant(ConstantEmitter),
    /// Image-based (latitude–longitude) environment.
    Envmap(EnvmapEmitter),
    /// Hošek–Wilkie sky with a sun disc.
    Sunsky(Box<SunskyEmitter>),
}

impl Emitter {
    /// Mitsuba's plugin name of the emitter.
    pub fn plugin(&self) -> &'static str {
        match self {
            Emitter::Area(_) => "area",
            Emitter::Point(_) => "point",
            Emitter::Spot(_) => "spot",
            Emitter::Directional(_) => "directional",
            Emitter::Constant(_) => "constant",
            Emitter::Envmap(_) => "envmap",
            Emitter::Sunsky(_) => "sunsky",
        }
    }

    /// Whether the emitter lies at infinity (seen by rays that escape the scene, or a
    /// directional light).
    pub fn is_infinite(&self) -> bool {
        matches!(
            self,
            Emitter::Directional(_)
                | Emitter::Constant(_)
                | Emitter::Envmap(_)
                | Emitter::Sunsky(_)
        )
    }

    /// Whether the emitter is a delta light (point, spot, directional).
    pub fn is_delta(&self) -> bool {
        matches!(
            self,
            Emitter::Point(_) | Emitter::Spot(_) | Emitter::Directional(_)
        )
    }

    /// Gives infinite emitters the scene's bounding sphere (centre, radius); others ignore it.
    pub fn set_scene_sphere(&mut self, center: Vec3, radius: f32) {
        let sphere = SceneSphere::new(center, radius);
        match self {
            Emitter::Directional(e) => e.sphere = sphere,
            Emitter::Constant(e) => e.sphere = sphere,
            Emitter::Envmap(e) => e.sphere = sphere,
            Emitter::Sunsky(e) => e.sphere = sphere,
            _ => {}
        }
    }

    /// Samples the emitter as seen from `ref_p`. `u` and `u_prim` are uniform numbers (`u_prim`
    /// picks a triangle of an area light). `None` when the sample carries no light (back side of
    /// an area light, outside a spot's cone, degenerate geometry).
    pub fn sample_direct(
        &self,
        shapes: &[ShapeDesc],
        ref_p: Vec3,
        u: Vec2,
        u_prim: f32,
    ) -> Option<DirectSample> {
        match self {
            Emitter::Area(e) => e.sample_direct(geometry_of(shapes, e.shape)?, ref_p, u, u_prim),
            Emitter::Point(e) => e.sample_direct(ref_p),
            Emitter::Spot(e) => e.sample_direct(ref_p),
            Emitter::Directional(e) => e.sample_direct(),
            Emitter::Constant(e) => e.sample_direct(u),
            Emitter::Envmap(e) => e.sample_direct(u),
            Emitter::Sunsky(e) => e.sample_direct(u),
        }
    }

    /// Starts loading the memory [`Self::sample_direct`] will read for the numbers `u`, where
    /// that is a random access into a large table (an environment map's); nothing for the
    /// others. A hint only: it changes no result.
    #[inline]
    pub fn prefetch_direct(&self, u: Vec2) {
        if let Emitter::Envmap(e) = self {
            e.prefetch_direct(u);
        }
    }

    /// Solid-angle density at `ref_p` with which [`Self::sample_direct`] produces direction `dir`
    /// that reaches the emitter at surface point `p` with normal `n` (`p`, `n` are used by area
    /// lights only). 0 for delta lights.
    pub fn pdf_direct(
        &self,
        shapes: &[ShapeDesc],
        ref_p: Vec3,
        dir: Vec3,
        p: Vec3,
        n: Vec3,
    ) -> f32 {
        match self {
            Emitter::Area(e) => geometry_of(shapes, e.shape)
                .map_or(0.0, |g| e.sampler.pdf_direction(g, ref_p, p, n)),
            Emitter::Point(_) | Emitter::Spot(_) | Emitter::Directional(_) => 0.0,
            Emitter::Constant(_) => ConstantEmitter::pdf_direct(),
            Emitter::Envmap(e) => e.pdf_direct(dir),
            Emitter::Sunsky(e) => e.pdf_direct(dir),
        }
    }

    /// Radiance arriving from direction `dir` (unit, pointing away from the receiver towards the
    /// light) along a ray that escaped the scene; zero for emitters that are not environments.
    pub fn eval_infinite(&self, dir: Vec3) -> Rgb {
        match self {
            Emitter::Constant(e) => e.radiance,
            Emitter::Envmap(e) => e.eval(dir),
            Emitter::Sunsky(e) => e.eval(dir),
            _ => Rgb::ZERO,
        }
    }

    /// Samples an emitted ray for light tracing. `u_pos` (and `u_prim` for the triangle of an
    /// area light) choose the origin, `u_dir` the direction.
    pub fn sample_emission(
        &self,
        shapes: &[ShapeDesc],
        u_pos: Vec2,
        u_prim: f32,
        u_dir: Vec2,
    ) -> Option<EmissionSample> {
        match self {
            Emitter::Area(e) => {
                e.sample_emission(geometry_of(shapes, e.shape)?, u_pos, u_prim, u_dir)
            }
            Emitter::Point(e) => e.sample_emission(u_dir),
            Emitter::Spot(e) => e.sample_emission(u_dir),
            Emitter::Directional(e) => e.sample_emission(u_pos),
            Emitter::Constant(e) => e.sample_emission(u_pos, u_dir),
            Emitter::Envmap(e) => e.sample_emission(u_pos, u_dir),
            Emitter::Sunsky(e) => e.sample_emission(u_pos, u_dir),
        }
    }

    /// Total emitted power (for infinite lights: the power entering the bounding sphere's disc).
    pub fn power(&self) -> Rgb {
        match self {
            Emitter::Area(e) => e.power(),
            Emitter::Point(e) => e.power(),
            Emitter::Spot(e) => e.power(),
            Emitter::Directional(e) => e.power(),
            Emitter::Constant(e) => e.power(),
            Emitter::Envmap(e) => e.power(),
            Emitter::Sunsky(e) => e.power(),
        }
    }
}

fn geometry_of(shapes: &[ShapeDesc], shape: u32) -> Option<&crate::geometry::ShapeGeometry> {
    shapes.get(shape as usize).map(|s| &s.geometry)
}

/// The scene's bounding sphere as infinite lights use it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SceneSphere {
    /// Centre.
    pub center: Vec3,
    /// Radius, slightly enlarged (Mitsuba: `r·(1 + ε)`) so rays start outside all geometry.
    pub radius: f32,
}

impl Default for SceneSphere {
    fn default() -> Self {
        Self {
            center: Vec3::ZERO,
            radius: 1.0,
        }
    }
}

impl SceneSphere {
    /// The sphere of centre `center` and radius `radius` (at least 10⁻⁴), enlarged by 10⁻³.
    pub fn new(center: Vec3, radius: f32) -> Self {
        let radius = if radius.is_finite() {
            radius.max(1e-4) * (1.0 + 1e-3)
        } else {
            1.0
        };
        let center = if center.is_finite() {
            center
        } else {
            Vec3::ZERO
        };
        Self { center, radius }
    }

    /// Area of the disc of the sphere's radius, π R².
    pub fn disc_area(&self) -> f32 {
        std::f32::consts::PI * self.radius * self.radius
    }

    /// The origin of a ray travelling in unit direction `d` that enters the scene: a uniform
    /// point (from `u`) on the disc of radius R perpendicular to `d`, centred at `c − R·d`.
    /// Its area density is `1 / disc_area()`.
    pub fn disc_origin(&self, d: Vec3, u: Vec2) -> Vec3 {
        let q = square_to_concentric_disk(u);
        let offset = Frame::from_normal(d).to_world(Vec3::new(q.x, q.y, 0.0));
        self.center + (offset - d) * self.radius
    }

    /// The emitted ray of an infinite emitter whose radiance `radiance` arrives from unit
    /// direction `towards_light`, drawn with solid-angle density `pdf_dir`: it travels along
    /// `−towards_light` from a point of the disc ([`disc_origin`](Self::disc_origin) with `u_pos`),
    /// weight `L·πR²/pdf_dir`.
    pub fn emission(
        &self,
        towards_light: Vec3,
        radiance: Rgb,
        pdf_dir: f32,
        u_pos: Vec2,
    ) -> EmissionSample {
        let d = -towards_light;
        let area = self.disc_area();
        EmissionSample {
            origin: self.disc_origin(d, u_pos),
            surface_normal: None,
            dir: d,
            weight: radiance * (area / pdf_dir),
            pdf_pos: 1.0 / area,
            pdf_dir,
        }
    }
}

impl DirectSample {
    /// The sample of an infinite emitter: radiance `radiance` from unit direction `dir`, drawn
    /// with solid-angle density `pdf`; weight `L/pdf`.
    pub fn infinite(dir: Vec3, radiance: Rgb, pdf: f32) -> Self {
        Self {
            dir,
            dist: f32::INFINITY,
            p: Vec3::ZERO,
            n: Vec3::ZERO,
            weight: radiance / pdf,
            pdf,
            is_delta: false,
            target: DirectTarget::Infinite,
        }
    }
}

/// All emitters of a scene, with the distribution used to pick one ([`selection_weights`]).
#[derive(Clone, Debug, Default)]
pub struct EmitterSet {
    /// Area emitters first (in shape order), then the scene's other emitters in file order.
    pub emitters: Vec<Emitter>,
    /// Selection distribution over `emitters`; `None` when the scene emits nothing.
    pub selection: Option<AliasTable>,
    /// Indices (into `emitters`) of the environment emitters, which rays that escape see.
    pub environments: Vec<u32>,
}

impl EmitterSet {
    /// Builds the set and its selection distribution.
    pub fn new(emitters: Vec<Emitter>) -> Self {
        let selection = AliasTable::new(&selection_weights(&emitters));
        let environments = emitters
            .iter()
            .enumerate()
            .filter(|(_, e)| {
                matches!(
                    e,
                    Emitter::Constant(_) | Emitter::Envmap(_) | Emitter::Sunsky(_)
                )
            })
            .map(|(i, _)| i as u32)
            .collect();
        Self {
            emitters,
            selection,
            environments,
        }
    }

    /// Whether nothing emits.
    pub fn is_empty(&self) -> bool {
        self.selection.is_none()
    }

    /// Probability that [`Self::selection`] picks emitter `i` (0 when out of range or empty);
    /// agrees with the pmf returned by sampling.
    pub fn pmf(&self, i: usize) -> f32 {
        match &self.selection {
            Some(d) if i < d.len() => d.pmf(i),
            _ => 0.0,
        }
    }

    /// Total emitted power of all emitters.
    pub fn total_power(&self) -> Rgb {
        self.emitters.iter().map(|e| e.power()).sum()
    }
}

/// Weights of the emitter selection: of the N emitters that emit at all, each emitter at
/// infinity (environments, directional lights) is picked with probability 1/N, as Mitsuba 3
/// picks every emitter (uniformly, its default `sampling_weight` of 1), and the finite ones
/// share the remaining N_finite/N in proportion to the luminance of their power.
///
/// Why not power for all: an environment's power is its radiance times the area of a disc as
/// large as the scene, whatever reaches the inside, so in an interior lit by a few lamps and a
/// constant sky it took 98.6% of the light samples (kitchen-1m: two 0.25 m² lamps against a sky
/// of radiance 1.25), and the lamps' light was left to 1.4%.
pub fn selection_weights(emitters: &[Emitter]) -> Vec<f32> {
    let power = |e: &Emitter| {
        let p = luminance(e.power()) as f64;
        if p.is_finite() && p > 0.0 { p } else { 0.0 }
    };
    let lit = emitters.iter().filter(|e| power(e) > 0.0).count();
    let finite: Vec<&Emitter> = emitters
        .iter()
        .filter(|e| !e.is_infinite() && power(e) > 0.0)
        .collect();
    let finite_power: f64 = finite.iter().map(|e| power(e)).sum();
    let finite_share = finite.len() as f64 / lit.max(1) as f64;
    emitters
        .iter()
        .map(|e| {
            let p = power(e);
            let w = if p == 0.0 {
                0.0
            } else if e.is_infinite() {
                1.0 / lit as f64
            } else {
                finite_share * p / finite_power
            };
            w as f32
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{ShapeGeometry, primitives};

    #[test]
    fn environments_get_a_uniform_share_and_finite_lights_split_the_rest_by_power() {
        // Two rectangles of area 4 with radiance 1 and 3 (luminance powers 4π and 12π), a
        // constant sky, and a black point light that must never be picked.
        let rect = ShapeGeometry::Mesh(primitives::rectangle());
        let emitters = vec![
            Emitter::Area(AreaEmitter::new(0, &rect, Rgb::ONE)),
            Emitter::Area(AreaEmitter::new(1, &rect, Rgb::splat(3.0))),
            Emitter::Constant(ConstantEmitter::new(Rgb::splat(0.5))),
            Emitter::Point(PointEmitter {
                position: Vec3::ZERO,
                intensity: Rgb::ZERO,
            }),
        ];
        let set = EmitterSet::new(emitters);
        let want = [2.0 / 3.0 * 0.25, 2.0 / 3.0 * 0.75, 1.0 / 3.0, 0.0];
        for (i, w) in want.iter().enumerate() {
            assert!(
                (set.pmf(i) - w).abs() < 1e-6,
                "emitter {i}: {} vs {w}",
                set.pmf(i)
            );
        }
        // A sky alone is picked always; lamps alone by power.
        let sky = EmitterSet::new(vec![Emitter::Constant(ConstantEmitter::new(Rgb::ONE))]);
        assert_eq!(sky.pmf(0), 1.0);
    }
}
