//! Replays every saved fuzz input (`fuzz/corpus/TARGET/*`: the minimised corpus, seeds and
//! every crash, hang or large allocation found, kept as regressions) through its target's body,
//! so the ordinary suite keeps them fixed. Each input must return within `LIMIT`.

use std::path::Path;
use std::time::{Duration, Instant};

const LIMIT: Duration = Duration::from_secs(10);

fn replay(target: &str, run: fn(&[u8])) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fuzz/corpus")
        .join(target);
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    assert!(!files.is_empty(), "{}: no inputs", dir.display());
    for f in &files {
        let bytes = std::fs::read(f).unwrap();
        let t0 = Instant::now();
        run(&bytes);
        let took = t0.elapsed();
        assert!(took < LIMIT, "{}: took {took:?}", f.display());
    }
    eprintln!("{target}: {} inputs replayed", files.len());
}

#[test]
fn xml_corpus() {
    replay("xml", fuzzing::xml);
}

#[test]
fn obj_corpus() {
    replay("obj", fuzzing::obj);
}

#[test]
fn ply_corpus() {
    replay("ply", fuzzing::ply);
}

#[test]
fn serialized_corpus() {
    replay("serialized", fuzzing::serialized);
}

#[test]
fn texture_corpus() {
    replay("texture", fuzzing::texture);
}
