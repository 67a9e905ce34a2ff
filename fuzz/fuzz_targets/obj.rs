//! OBJ text: parsing never panics, and what it returns passes or fails mesh validation cleanly.
#![no_main]
use fuzzing::alloc_cap::CappedAllocator;
use libfuzzer_sys::fuzz_target;

#[global_allocator]
static ALLOC: CappedAllocator = CappedAllocator::new(fuzzing::FUZZ_HEAP_LIMIT);

fuzz_target!(|data: &[u8]| {
    fuzzing::obj(data);
});
