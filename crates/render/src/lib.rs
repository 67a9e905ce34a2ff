//! manylight's rendering core.
//!
//! Everything a render needs once a scene has been read: math with named frames, pure sampling
//! routines, shapes and the ray-tracing acceleration structure, BSDFs, emitters, the camera, the
//! film, the compiled [`scene::Scene`] and the integrators that share it. Scene files are read by
//! the `scene` crate; the command line lives in `cli`. Nothing here prints or depends on a UI
//! crate: progress is reported through callbacks.

pub mod accel;
pub mod bsdf;
pub mod camera;
pub mod emitter;
pub mod film;
pub mod geometry;
pub mod image_io;
pub mod integrator;
pub mod math;
pub mod sampling;
pub mod scene;
pub mod texture;
