//! The `texture` target restricted to EXR inputs (first byte even), so that the EXR reader's
//! coverage can be fuzzed on a core of its own and its plateau read apart from the other
//! formats'. Its inputs are `texture` inputs as they are, and merge into that corpus.
#![no_main]
use fuzzing::alloc_cap::CappedAllocator;
use libfuzzer_sys::fuzz_target;

#[global_allocator]
static ALLOC: CappedAllocator = CappedAllocator::new(fuzzing::FUZZ_HEAP_LIMIT);

fuzz_target!(|data: &[u8]| {
    if data.first().is_some_and(|pick| pick % 2 == 0) {
        fuzzing::texture(data);
    }
});
