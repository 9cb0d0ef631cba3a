//! A priority queue on a two-part key, first in first out among equal keys.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Entries ordered by `(primary, secondary)` ascending, then by insertion.
#[derive(Debug, Default)]
pub struct TieBreaking {
    heap: BinaryHeap<Reverse<(u64, u64, u64, u64)>>,
    seq: u64,
}

impl TieBreaking {
    /// An empty queue.
    pub fn new() -> Self {
        Self::default()
    }
    /// Inserts `entry` under `key`.
    pub fn push(&mut self, key: (u64, u64), entry: u64) {
        self.heap.push(Reverse((key.0, key.1, self.seq, entry)));
        self.seq += 1;
    }
    /// Removes the entry with the smallest key.
    pub fn pop(&mut self) -> Option<u64> {
        self.heap.pop().map(|Reverse((_, _, _, e))| e)
    }
    /// Number of entries.
    pub fn len(&self) -> usize {
        self.heap.len()
    }
    /// True when empty.
    pub fn is_empty(&self) -> bool {
        self.heap.is_empty()
    }
    /// Bytes held.
    pub fn bytes(&self) -> usize {
        self.heap.capacity() * 32
    }
}
