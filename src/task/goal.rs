//! Goal views: a new goal over an existing grounding.
//!
//! [`Task::with_goal`] grounds a condition (quantifiers, disjunctions and all) against
//! the task's grounding: static atoms are evaluated, atoms no reachable state contains
//! are false, and whatever is not a plain conjunction of literals becomes one derived
//! helper fact, computed by axioms in a layer after the task's own. The operators are
//! shared, not copied: a subgoal costs a few microseconds, not a grounding.

use super::condition::{Evaluator, GFormula, Lowering, Oracle, Status, UNBOUND};
use super::ground::{Core, FactKind, Task};
use super::normalize::{PredKind, Scope};
use super::Error;
use crate::budget::Meter;
use crate::pddl::ast::Condition;

impl Oracle for Core {
    fn status(&self, key: &[u32]) -> Status {
        match self.symbols.predicates[key[0] as usize].kind {
            PredKind::Static => {
                if self.static_atoms.contains(key) {
                    Status::StaticTrue
                } else {
                    Status::StaticFalse
                }
            }
            _ => match self.fact_index.get(key) {
                Some(f) => Status::Reached(f.0),
                None => Status::Unreached,
            },
        }
    }
}

impl Task {
    /// A view of this task with another goal: any PDDL condition over the task's
    /// predicates and objects (`and`, `or`, `not`, `imply`, `exists`, `forall`, `=`).
    ///
    /// The initial state is kept. Existential and disjunctive goals become derived goal
    /// facts; nothing is grounded again.
    ///
    /// ```no_run
    /// # fn demo(task: &roblm::task::Task, goal: &roblm::pddl::ast::Condition) -> Result<(), roblm::task::Error> {
    /// let subgoal = task.with_goal(goal)?;
    /// assert_eq!(subgoal.operators().len(), task.operators().len());
    /// # Ok(()) }
    /// ```
    pub fn with_goal(&self, goal: &Condition) -> Result<Task, Error> {
        self.with_goal_within(goal, &Meter::unlimited())
    }

    /// [`Task::with_goal`], charging the quantifier expansion to `meter`
    /// ([`Error::Stopped`] when it runs out).
    pub fn with_goal_within(&self, goal: &Condition, meter: &Meter) -> Result<Task, Error> {
        let core = &*self.core;
        let mut scope = Scope::new(&core.symbols);
        let f = scope.formula(goal, false)?;
        let mut binding = vec![UNBOUND; scope.vars.domains.len()];
        let g = Evaluator::new(core, &scope.vars, meter).build(&f, &mut binding);
        meter.result()?;
        let next_aux = core
            .facts
            .iter()
            .filter(|f| matches!(f.kind, FactKind::Auxiliary(_)))
            .count() as u32;
        let mut lowering = Lowering::new(self.core_facts() as u32, next_aux);
        let literals = match &g {
            GFormula::And(_) | GFormula::Lit(_) | GFormula::True => {
                let conj = lowering.conjunction(&g, 0);
                let mut c = conj;
                c.sort_unstable();
                c.dedup();
                c
            }
            _ => lowering.conjunction(&g, 0),
        };
        let axioms = lowering.axioms.into_iter().map(|(_, a)| a).collect();
        Ok(self.with_goal_parts(literals, lowering.facts, axioms))
    }
}
