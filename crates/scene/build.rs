//! Sets `cfg(no_shared)` when `../shared/scenes` is absent beside the repository, so that the
//! tests needing it show as ignored with the reason; `MANYLIGHT_SHARED=DIR` checks DIR instead
//! (a path that does not exist shows the absent case). The logic is in
//! `crates/testkit/src/shared_dir.rs`, included here since a build script cannot use a
//! dev-dependency.

#[allow(dead_code)]
#[path = "../testkit/src/shared_dir.rs"]
mod shared_dir;

fn main() {
    shared_dir::emit_build_flags();
}
