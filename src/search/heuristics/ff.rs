//! h^FF: the cost of a relaxed plan extracted from h^add best supporters (Hoffmann and
//! Nebel 2001, in the h^add-supporter variant of Keyder and Geffner 2008).
//! Not admissible; safe; preferred operators ("helpful actions"): the relaxed plan's
//! first steps, its operators whose precondition and used effect's condition hold in
//! the state.

use super::relaxed::{Combine, Relaxed};
use super::{CostType, Heuristic};
use crate::task::{OpId, Task};

/// The FF heuristic.
pub struct Ff<'t> {
    relaxed: Relaxed<'t>,
    in_plan: Vec<bool>,
    plan: Vec<u32>,
    starts: Vec<u32>,
}

impl<'t> Ff<'t> {
    /// For `task` under `cost_type`.
    pub fn new(task: &'t Task, cost_type: CostType) -> Self {
        Ff {
            relaxed: Relaxed::new(task, cost_type),
            in_plan: Vec::new(),
            plan: Vec::new(),
            starts: Vec::new(),
        }
    }
}

/// Appends the first steps of a relaxed plan (see [`Relaxed::relaxed_plan`]) that are
/// applicable in `state` to `out`.
pub(crate) fn applicable_of(task: &Task, state: &[u64], starts: &[u32], out: &mut Vec<OpId>) {
    for &o in starts {
        if task.is_applicable(state, OpId(o)) {
            out.push(OpId(o));
        }
    }
}

impl Heuristic for Ff<'_> {
    fn name(&self) -> &'static str {
        "ff"
    }
    fn evaluate(&mut self, state: &[u64], preferred: Option<&mut Vec<OpId>>) -> Option<u64> {
        self.relaxed.explore(state, Combine::Sum)?;
        let h = self
            .relaxed
            .relaxed_plan(&mut self.in_plan, &mut self.plan, &mut self.starts);
        if let Some(out) = preferred {
            applicable_of(self.relaxed.task, state, &self.starts, out);
        }
        Some(h)
    }
    fn has_preferred(&self) -> bool {
        true
    }
}
