//! The `texture` target restricted to PNG, JPEG and HDR inputs (first byte odd) of at most
//! `fuzzing::LDR_TARGET_MAX_PIXELS` pixels, the counterpart of `texture_exr`; the pixel bound
//! keeps it fast (round 8 of fuzz/README). Its inputs are `texture` inputs as they are, and
//! merge into that corpus.
#![no_main]
use fuzzing::alloc_cap::CappedAllocator;
use libfuzzer_sys::fuzz_target;

#[global_allocator]
static ALLOC: CappedAllocator = CappedAllocator::new(fuzzing::FUZZ_HEAP_LIMIT);

fuzz_target!(|data: &[u8]| {
    fuzzing::texture_ldr(data);
});
