//! PLY (ASCII and binary): parsing never panics nor allocates beyond what the bytes hold.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    fuzzing::ply(data);
});
