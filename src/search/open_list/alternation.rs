//! Alternation between queues, choosing the least-used non-empty one; a boost (on
//! heuristic progress) makes the preferred queues win the next picks, as in LAMA.

use super::TieBreaking;

/// Several [`TieBreaking`] queues used in turn.
#[derive(Debug)]
pub struct Alternation {
    queues: Vec<TieBreaking>,
    priorities: Vec<i64>,
    preferred: Vec<bool>,
    boost: i64,
}

impl Alternation {
    /// `regular` plain queues and `preferred` queues for preferred successors, with the
    /// given boost amount.
    pub fn new(regular: usize, preferred: usize, boost: u64) -> Self {
        let n = regular + preferred;
        Alternation {
            queues: (0..n).map(|_| TieBreaking::new()).collect(),
            priorities: vec![0; n],
            preferred: (0..n).map(|i| i >= regular).collect(),
            boost: boost as i64,
        }
    }
    /// Inserts into queue `q`.
    pub fn push(&mut self, q: usize, key: (u64, u64), entry: u64) {
        self.queues[q].push(key, entry);
    }
    /// Pops from the least-used non-empty queue.
    pub fn pop(&mut self) -> Option<u64> {
        let best = (0..self.queues.len())
            .filter(|&i| !self.queues[i].is_empty())
            .min_by_key(|&i| (self.priorities[i], i))?;
        self.priorities[best] += 1;
        self.queues[best].pop()
    }
    /// Favours the preferred queues for the next `boost` picks.
    pub fn boost_preferred(&mut self) {
        for i in 0..self.queues.len() {
            if self.preferred[i] {
                self.priorities[i] -= self.boost;
            }
        }
    }
    /// True when every queue is empty.
    pub fn is_empty(&self) -> bool {
        self.queues.iter().all(|q| q.is_empty())
    }
    /// Bytes held.
    pub fn bytes(&self) -> usize {
        self.queues.iter().map(|q| q.bytes()).sum()
    }
}
