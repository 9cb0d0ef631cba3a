//! The goal-count heuristic: the number of goal literals that do not hold.
//! Not admissible; safe; no preferred operators.

use super::Heuristic;
use crate::task::{Literal, OpId, Task};

/// The goal-count heuristic.
pub struct GoalCount {
    goal: Vec<Literal>,
}

impl GoalCount {
    /// For `task`.
    pub fn new(task: &Task) -> Self {
        GoalCount {
            goal: task.goal().to_vec(),
        }
    }
}

impl Heuristic for GoalCount {
    fn name(&self) -> &'static str {
        "goalcount"
    }
    fn evaluate(&mut self, state: &[u64], _preferred: Option<&mut Vec<OpId>>) -> Option<u64> {
        Some(
            self.goal
                .iter()
                .filter(|&&l| !crate::task::State::holds_in(state, l))
                .count() as u64,
        )
    }
}
