//! Mitsuba XML scenes, loaded as if from a folder holding files to include, reference and read
//! (see `fixtures/`): includes, include loops, references, meshes and textures.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    fuzzing::xml(data);
});
