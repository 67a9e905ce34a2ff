//! Mitsuba XML scenes, loaded as if from a folder holding files to include, reference and read
//! (see `fixtures/`): includes, include loops, references, meshes and textures.
#![no_main]
use fuzzing::alloc_cap::CappedAllocator;
use libfuzzer_sys::fuzz_target;

#[global_allocator]
static ALLOC: CappedAllocator = CappedAllocator::new(fuzzing::FUZZ_HEAP_LIMIT);

fuzz_target!(|data: &[u8]| {
    fuzzing::xml(data);
});
