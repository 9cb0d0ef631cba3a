//! Compact state storage with duplicate detection.
//!
//! States live packed, back to back, in one arena of words; an open-addressing table of
//! state ids finds duplicates by hashing the words. A state costs its words plus about
//! 8 bytes of table, with no per-state allocation.

use crate::task::hash_words;

/// A state's dense id in a [`StateRegistry`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct StateId(pub u32);

const EMPTY: u32 = u32::MAX;

/// Interns packed states.
#[derive(Debug)]
pub struct StateRegistry {
    words: usize,
    data: Vec<u64>,
    table: Vec<u32>,
    len: usize,
}

impl StateRegistry {
    /// A registry for states of `words` words.
    pub fn new(words: usize) -> Self {
        StateRegistry {
            words: words.max(1),
            data: Vec::new(),
            table: vec![EMPTY; 1024],
            len: 0,
        }
    }

    /// Number of states.
    pub fn len(&self) -> usize {
        self.len
    }

    /// True when empty.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The words of a state.
    #[inline]
    pub fn get(&self, id: StateId) -> &[u64] {
        let s = id.0 as usize * self.words;
        &self.data[s..s + self.words]
    }

    /// Bytes held, and those the next growth of the table needs: it builds a table
    /// twice the size before it drops the old one, so for a moment the table takes three
    /// times its bytes. Counting them keeps a memory budget from being passed between
    /// two checks.
    pub fn bytes(&self) -> usize {
        self.data.capacity() * 8 + self.table.len() * 4 * 3
    }

    /// Interns `state` (exactly `words` long, zero-padded); returns its id and whether
    /// it is new.
    pub fn insert(&mut self, state: &[u64]) -> (StateId, bool) {
        let mut buf;
        let state = if state.len() == self.words {
            state
        } else {
            buf = state.to_vec();
            buf.resize(self.words, 0);
            &buf[..]
        };
        if (self.len + 1) * 2 > self.table.len() {
            self.grow();
        }
        let mask = self.table.len() - 1;
        let mut i = hash_words(state) as usize & mask;
        loop {
            let slot = self.table[i];
            if slot == EMPTY {
                let id = self.len as u32;
                self.table[i] = id;
                self.data.extend_from_slice(state);
                self.len += 1;
                return (StateId(id), true);
            }
            if self.get(StateId(slot)) == state {
                return (StateId(slot), false);
            }
            i = (i + 1) & mask;
        }
    }

    fn grow(&mut self) {
        let size = self.table.len() * 2;
        let mut table = vec![EMPTY; size];
        let mask = size - 1;
        for id in 0..self.len as u32 {
            let mut i = hash_words(self.get(StateId(id))) as usize & mask;
            while table[i] != EMPTY {
                i = (i + 1) & mask;
            }
            table[i] = id;
        }
        self.table = table;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn duplicates_are_found() {
        let mut r = StateRegistry::new(2);
        let (a, new_a) = r.insert(&[1, 2]);
        let (b, new_b) = r.insert(&[3, 4]);
        let (c, new_c) = r.insert(&[1, 2]);
        assert!(new_a && new_b && !new_c);
        assert_eq!(a, c);
        assert_ne!(a, b);
        for i in 0..5000u64 {
            r.insert(&[i, i * 7]);
        }
        assert_eq!(r.insert(&[3, 4]).0, b);
        assert_eq!(r.get(b), &[3, 4]);
    }
}
