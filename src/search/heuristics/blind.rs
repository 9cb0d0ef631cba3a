//! The blind heuristic: 0 in goal states, the cheapest operator cost elsewhere.
//! Admissible, consistent, safe; no preferred operators.

use super::{CostType, Heuristic};
use crate::task::{OpId, Task};

/// The blind heuristic.
pub struct Blind<'t> {
    task: &'t Task,
    min_cost: u64,
}

impl<'t> Blind<'t> {
    /// For `task` under `cost_type`.
    pub fn new(task: &'t Task, cost_type: CostType) -> Self {
        let min_cost = task
            .operators()
            .iter()
            .map(|o| cost_type.adjust(o.cost))
            .min()
            .unwrap_or(0);
        Blind { task, min_cost }
    }
}

impl Heuristic for Blind<'_> {
    fn name(&self) -> &'static str {
        "blind"
    }
    fn evaluate(&mut self, state: &[u64], _preferred: Option<&mut Vec<OpId>>) -> Option<u64> {
        Some(if self.task.is_goal(state) {
            0
        } else {
            self.min_cost
        })
    }
}
