//! Test helpers shared by manylight's crates.
