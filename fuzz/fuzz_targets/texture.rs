//! Texture readers: the first byte picks EXR or PNG/JPEG, the rest is the file.
#![no_main]
use fuzzing::alloc_cap::CappedAllocator;
use libfuzzer_sys::fuzz_target;

#[global_allocator]
static ALLOC: CappedAllocator = CappedAllocator::new(fuzzing::FUZZ_HEAP_LIMIT);

fuzz_target!(|data: &[u8]| {
    fuzzing::texture(data);
});
