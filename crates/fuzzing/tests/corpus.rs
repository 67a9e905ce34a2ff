//! Replays every saved fuzz input (`fuzz/corpus/TARGET/*`: the minimised corpus, seeds and
//! every crash, hang or large allocation found, kept as regressions) through its target's body,
//! so the ordinary suite keeps them fixed. Each input must return within `LIMIT` and with at most
//! `PEAK_LIMIT` bytes of heap live at once (measured by the capped allocator the fuzz targets run
//! under; the inputs are at most a few kilobytes).

use fuzzing::alloc_cap::CappedAllocator;
use std::path::Path;
use std::sync::Mutex;
use std::time::{Duration, Instant};

#[global_allocator]
static ALLOC: CappedAllocator = CappedAllocator::new(fuzzing::FUZZ_HEAP_LIMIT);

const LIMIT: Duration = Duration::from_secs(10);
const PEAK_LIMIT: usize = 256 << 20;

/// The heap peak is process-wide: one replay at a time.
static ONE_AT_A_TIME: Mutex<()> = Mutex::new(());

fn replay(target: &str, run: fn(&[u8])) {
    let _turn = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fuzz/corpus")
        .join(target);
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    assert!(!files.is_empty(), "{}: no inputs", dir.display());
    let mut largest = (0, None);
    for f in &files {
        let bytes = std::fs::read(f).unwrap();
        let t0 = Instant::now();
        ALLOC.reset_peak();
        let before = ALLOC.live();
        run(&bytes);
        let peak = ALLOC.peak() - before;
        let took = t0.elapsed();
        assert!(took < LIMIT, "{}: took {took:?}", f.display());
        assert!(
            peak <= PEAK_LIMIT,
            "{}: {peak} bytes of heap live at once",
            f.display()
        );
        if peak > largest.0 {
            largest = (peak, Some(f));
        }
    }
    eprintln!(
        "{target}: {} inputs replayed; largest heap peak {:.1} MB ({})",
        files.len(),
        largest.0 as f64 / 1e6,
        largest.1.map_or(String::new(), |f| f.display().to_string())
    );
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
