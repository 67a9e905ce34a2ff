//! Per-thread reusable vectors, so that the camera paths' per-sample buffers are allocated once
//! per thread rather than once per sample or strategy.

use std::cell::Cell;
use std::thread::LocalKey;

/// A vector borrowed from a per-thread slot and handed back when dropped: the per-sample
/// buffers (camera path, densities of a full path) are allocated once per thread, not once per
/// sample or strategy.
pub struct Scratch<T: 'static> {
    slot: &'static LocalKey<Cell<Vec<T>>>,
    items: Vec<T>,
}

impl<T> Scratch<T> {
    pub fn take(slot: &'static LocalKey<Cell<Vec<T>>>) -> Self {
        let mut items = slot.with(Cell::take);
        items.clear();
        Self { slot, items }
    }
}

impl<T> Drop for Scratch<T> {
    fn drop(&mut self) {
        let items = std::mem::take(&mut self.items);
        self.slot.with(|c| c.set(items));
    }
}

impl<T> std::ops::Deref for Scratch<T> {
    type Target = Vec<T>;
    fn deref(&self) -> &Vec<T> {
        &self.items
    }
}

impl<T> std::ops::DerefMut for Scratch<T> {
    fn deref_mut(&mut self) -> &mut Vec<T> {
        &mut self.items
    }
}
