//! Where the tests find `../shared` (scenes and references by other authors, kept beside the
//! repository rather than in it), and the build-script half that marks tests needing it as
//! ignored when it is absent.
//!
//! The lookup lives here alone. A crate whose tests need `../shared` has a `build.rs` that
//! includes this file (`#[path = "../testkit/src/shared_dir.rs"] mod shared_dir;`, since a build
//! script cannot use a dev-dependency) and calls [`emit_build_flags`]; its tests then carry
//! `#[cfg_attr(no_shared, ignore = "needs ../shared/scenes beside the repository")]` and find
//! the directory with [`crate::shared_dir!`].
//!
//! The environment variable `MANYLIGHT_SHARED` ([`OVERRIDE_VAR`]) replaces `../shared` with
//! another directory; pointing it at a path that does not exist shows which tests are ignored
//! without ../shared (`MANYLIGHT_SHARED=/nonexistent cargo test -p scene`).

use std::path::{Path, PathBuf};

/// The environment variable that, when set, names the directory to use instead of
/// `../shared` beside the repository.
pub const OVERRIDE_VAR: &str = "MANYLIGHT_SHARED";

/// The variable the build script sets for the crate's tests (`env!`): the directory it checked.
pub const DIR_VAR: &str = "MANYLIGHT_SHARED_DIR";

/// The shared directory for the crate at `manifest_dir` (`crates/NAME`): `$MANYLIGHT_SHARED`
/// when set, else `../shared` beside the repository root; canonical when it exists.
pub fn locate(manifest_dir: &Path) -> PathBuf {
    let dir = match std::env::var_os(OVERRIDE_VAR) {
        Some(dir) => PathBuf::from(dir),
        None => manifest_dir.join("../../../shared"),
    };
    dir.canonicalize().unwrap_or(dir)
}

/// Whether `dir` holds the scenes the tests read.
pub fn has_scenes(dir: &Path) -> bool {
    dir.join("scenes").is_dir()
}

/// For a `build.rs`: declares `cfg(no_shared)` and sets it when the shared directory has no
/// `scenes`, passes the directory to the crate as `MANYLIGHT_SHARED_DIR`, and reruns when
/// `MANYLIGHT_SHARED` changes or the scenes directory changes or goes away.
///
/// While the scenes are absent nothing is watched for them to appear: cargo treats a watched
/// path that does not exist as changed, which would rebuild the crate and all its tests on
/// every command. After adding `../shared`, touch the crate's `build.rs` (or
/// `cargo clean -p NAME`) for its tests to run.
pub fn emit_build_flags() {
    let manifest_dir = std::env::var_os("CARGO_MANIFEST_DIR").expect("run by cargo");
    let dir = locate(Path::new(&manifest_dir));
    println!("cargo::rustc-check-cfg=cfg(no_shared)");
    println!("cargo::rerun-if-env-changed={OVERRIDE_VAR}");
    println!("cargo::rerun-if-changed=build.rs");
    if has_scenes(&dir) {
        println!("cargo::rerun-if-changed={}", dir.join("scenes").display());
    } else {
        println!("cargo::rustc-cfg=no_shared");
    }
    println!("cargo::rustc-env={DIR_VAR}={}", dir.display());
}
