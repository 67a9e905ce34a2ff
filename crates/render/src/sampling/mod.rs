//! Sampling: the random number generator, warps from the unit square to measures with their
//! densities, and discrete distributions.
//!
//! Sampling routines are pure: they take uniform numbers in [0, 1) and never an RNG, so each can
//! be tested by inversion and by χ² against its density. Densities say their measure in the name.

pub mod alias;
pub mod distribution;
pub mod huge;
pub mod rng;
pub mod sobol;
pub mod warp;

pub use alias::AliasTable;
pub use distribution::Distribution1D;
pub use rng::Pcg32;
