//! Test helpers shared by manylight's crates.
//!
//! This crate deliberately knows nothing about `render` (which uses it as a dev-dependency) nor
//! about glam: directions are plain `[f64; 3]` unit vectors and everything model-specific comes in
//! through closures.
//!
//! * [`quadrature`]: adaptive Gauss–Legendre integration over the sphere in (θ, φ).
//! * [`chi2`]: Pearson χ² goodness-of-fit of a direction sampler against its solid-angle density.
//! * [`stats`]: small estimators (mean and standard error).
//! * [`shared_dir`]: where tests find `../shared`, and ignoring them when it is absent.

pub mod chi2;
pub mod quadrature;
pub mod shared_dir;
pub mod stats;

/// The shared directory (`../shared` beside the repository, or `$MANYLIGHT_SHARED`) as the
/// calling crate's build script found it ([`shared_dir::emit_build_flags`]), as a `&Path`.
/// Tests that read it carry `#[cfg_attr(no_shared, ignore = "...")]`, so they run only when it
/// holds `scenes`.
#[macro_export]
macro_rules! shared_dir {
    () => {
        ::std::path::Path::new(env!("MANYLIGHT_SHARED_DIR"))
    };
}
