//! Test helpers shared by manylight's crates.
//!
//! This crate deliberately knows nothing about `render` (which uses it as a dev-dependency) nor
//! about glam: directions are plain `[f64; 3]` unit vectors and everything model-specific comes in
//! through closures.
//!
//! * [`quadrature`]: adaptive Gauss–Legendre integration over the sphere in (θ, φ).
//! * [`chi2`]: Pearson χ² goodness-of-fit of a direction sampler against its solid-angle density.
//! * [`stats`]: small estimators (mean and standard error).

pub mod chi2;
pub mod quadrature;
pub mod stats;
