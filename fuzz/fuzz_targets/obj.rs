//! OBJ text: parsing never panics, and what it returns passes or fails mesh validation cleanly.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    fuzzing::obj(data);
});
