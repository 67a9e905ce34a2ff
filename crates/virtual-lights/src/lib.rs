//! Many-light rendering on top of `render`.
//!
//! Light paths are traced from the emitters and every non-delta vertex becomes a virtual point
//! light (VPL) — Keller's instant radiosity (SIGGRAPH 1997). The `vpl` integrator gathers them at
//! the first non-delta camera vertex, with the classic baselines (diffuse-only emission,
//! clamping), Kollig–Keller bias compensation and progressive passes. The `vsl` integrator
//! gathers the same lights as virtual spherical lights (Hašan et al. 2009: [`vsl`], radii in
//! [`vsl::radius`]). Either sums every light at every pixel or, with matrix row-column sampling
//! ([`mrcs`]), one scaled representative per cluster of lights. Equations and tests:
//! `docs/algorithms.md` §3–§6.

pub mod gather;
pub mod light_tracer;
pub mod mis;
pub mod mrcs;
pub mod passes;
pub mod vpl;
pub mod vpl_integrator;
pub mod vsl;

pub use light_tracer::{LightTracer, trace_vpls};
pub use vpl::VplSet;
pub use vpl_integrator::{
    ClampMode, LightShape, PointLights, SphereLights, VplEmission, VplIntegrator,
};
