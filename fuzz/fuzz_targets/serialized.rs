//! Mitsuba `.serialized` meshes (zlib-compressed): never panics, allocation bounded.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    fuzzing::serialized(data);
});
