//! Third-party image decoders run under a guard that turns a panic inside them into an error.
//!
//! Why: a decoder bug must not crash the renderer on a bad file (exit 101 and a backtrace where
//! the user needs a one-line error naming the file). Fuzzing found one in `zune-jpeg` 0.5.15,
//! the newest release, which the `image` crate uses for JPEG: an 805-byte progressive JPEG fails
//! an assertion in its AVX2 upsampler (`upsample_hv_avx2`). The guard is kept around the
//! decoder calls alone, so that a panic in this project's own code still surfaces as a bug.
//!
//! A panic inside the guard is caught with `catch_unwind`; the process-wide panic hook, wrapped
//! once, stays silent for it (the message goes into the error instead) and forwards every
//! other panic to the hook that was installed before.

use std::cell::{Cell, RefCell};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::Once;

thread_local! {
    /// Whether this thread is inside [`guarded`].
    static GUARDED: Cell<bool> = const { Cell::new(false) };
    /// Where the last guarded panic happened ("file:line"), recorded by the hook.
    static LOCATION: RefCell<Option<String>> = const { RefCell::new(None) };
}

static WRAP_HOOK: Once = Once::new();

/// Runs the decoder call `decode`; a panic inside it becomes
/// `Err("internal error in the {decoder}: {message} ({location})")`.
pub fn guarded<T>(decoder: &str, decode: impl FnOnce() -> Result<T, String>) -> Result<T, String> {
    WRAP_HOOK.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if GUARDED.with(Cell::get) {
                let location = info
                    .location()
                    .map(|l| format!("{}:{}", short_path(l.file()), l.line()));
                LOCATION.with(|slot| *slot.borrow_mut() = location);
            } else {
                previous(info);
            }
        }));
    });
    let outer = GUARDED.with(|g| g.replace(true));
    let result = catch_unwind(AssertUnwindSafe(decode));
    GUARDED.with(|g| g.set(outer));
    result.unwrap_or_else(|payload| {
        let message = payload
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "panic".to_string());
        let location = LOCATION.with(|slot| slot.borrow_mut().take());
        let at = location.map(|l| format!(" ({l})")).unwrap_or_default();
        Err(format!("internal error in the {decoder}: {message}{at}"))
    })
}

/// A dependency's source path from its crate directory on (`zune-jpeg-0.5.15/src/…`), without
/// the registry prefix.
fn short_path(file: &str) -> &str {
    match file.find("index.crates.io") {
        Some(at) => file[at..].split_once('/').map_or(file, |(_, rest)| rest),
        None => file,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_panic_in_the_decoder_is_an_error_and_results_pass_through() {
        assert_eq!(guarded("test decoder", || Ok(3)), Ok(3));
        assert_eq!(
            guarded::<()>("test decoder", || Err("bad".into())),
            Err("bad".to_string())
        );
        let e =
            guarded::<()>("test decoder", || panic!("slice index {} out of range", 9)).unwrap_err();
        assert!(
            e.starts_with("internal error in the test decoder: slice index 9 out of range (")
                && e.contains("decoder_guard.rs:"),
            "{e}"
        );
        // Nested guards restore the outer state; a later unguarded panic is not swallowed.
        let inner = guarded("outer", || guarded::<()>("inner", || panic!("inner")));
        assert!(inner.unwrap_err().contains("in the inner"));
        assert!(!GUARDED.with(Cell::get));
        assert_eq!(
            short_path(
                "/root/.cargo/registry/src/index.crates.io-1949cf8c6b5b557f/zune-jpeg-0.5.15/src/x.rs"
            ),
            "zune-jpeg-0.5.15/src/x.rs"
        );
    }
}
