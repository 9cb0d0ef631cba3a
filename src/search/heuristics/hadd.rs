//! h^add: the sum of the relaxed costs of the goal literals (Bonet and Geffner 2001).
//! Not admissible; safe; preferred operators: the first steps of the relaxed plan of
//! best supporters (as h^FF's).

use super::relaxed::{Combine, Relaxed};
use super::{CostType, Heuristic};
use crate::task::{OpId, Task};

/// The additive heuristic.
pub struct HAdd<'t> {
    relaxed: Relaxed<'t>,
    in_plan: Vec<bool>,
    plan: Vec<u32>,
    starts: Vec<u32>,
}

impl<'t> HAdd<'t> {
    /// For `task` under `cost_type`.
    pub fn new(task: &'t Task, cost_type: CostType) -> Self {
        HAdd {
            relaxed: Relaxed::new(task, cost_type),
            in_plan: Vec::new(),
            plan: Vec::new(),
            starts: Vec::new(),
        }
    }
}

impl Heuristic for HAdd<'_> {
    fn name(&self) -> &'static str {
        "add"
    }
    fn evaluate(&mut self, state: &[u64], preferred: Option<&mut Vec<OpId>>) -> Option<u64> {
        let h = self.relaxed.explore(state, Combine::Sum)?;
        if let Some(out) = preferred {
            self.relaxed
                .relaxed_plan(&mut self.in_plan, &mut self.plan, &mut self.starts);
            super::ff::applicable_of(self.relaxed.task, state, &self.starts, out);
        }
        Some(h)
    }
    fn has_preferred(&self) -> bool {
        true
    }
}
