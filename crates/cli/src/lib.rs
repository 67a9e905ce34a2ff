//! The library side of `manylight`: the integrator table and one render as `manylight render`
//! does it, shared by the command line and the Python package (`python/`).

pub mod info;
pub mod integrators;
pub mod session;
