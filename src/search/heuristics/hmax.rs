//! h^max: the largest relaxed cost among the goal literals (Bonet and Geffner 2001).
//! Admissible, consistent, safe; no preferred operators.

use super::relaxed::{Combine, Relaxed};
use super::{CostType, Heuristic};
use crate::task::{OpId, Task};

/// The max heuristic.
pub struct HMax<'t> {
    relaxed: Relaxed<'t>,
}

impl<'t> HMax<'t> {
    /// For `task` under `cost_type`.
    pub fn new(task: &'t Task, cost_type: CostType) -> Self {
        HMax {
            relaxed: Relaxed::new(task, cost_type),
        }
    }
}

impl Heuristic for HMax<'_> {
    fn name(&self) -> &'static str {
        "hmax"
    }
    fn evaluate(&mut self, state: &[u64], _preferred: Option<&mut Vec<OpId>>) -> Option<u64> {
        self.relaxed.explore(state, Combine::Max)
    }
}
