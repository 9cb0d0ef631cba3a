//! Open lists: a tie-breaking priority queue, and an alternation of several with
//! boosting of the preferred-operator queues (as in LAMA).

pub mod alternation;
pub mod tiebreaking;

pub use alternation::Alternation;
pub use tiebreaking::TieBreaking;
