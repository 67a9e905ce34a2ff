//! Texture readers: the first byte picks EXR or PNG/JPEG, the rest is the file.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    fuzzing::texture(data);
});
