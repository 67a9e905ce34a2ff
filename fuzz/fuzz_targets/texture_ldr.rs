//! The `texture` target restricted to PNG, JPEG and HDR inputs (first byte odd), the
//! counterpart of `texture_exr`. Its inputs are `texture` inputs as they are, and merge into
//! that corpus.
#![no_main]
use fuzzing::alloc_cap::CappedAllocator;
use libfuzzer_sys::fuzz_target;

#[global_allocator]
static ALLOC: CappedAllocator = CappedAllocator::new(fuzzing::FUZZ_HEAP_LIMIT);

fuzz_target!(|data: &[u8]| {
    if data.first().is_some_and(|pick| pick % 2 == 1) {
        fuzzing::texture(data);
    }
});
