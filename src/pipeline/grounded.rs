//! [`GroundedProblem`]: what every world read from a PDDL problem shares.
//!
//! The domain and problem, the validator's compiled world of them, and the problem
//! grounded once (with an empty goal, on first use) for goal views, with the map from
//! the validator's atoms to the grounding's facts; from these, the
//! problem of reaching a goal from a chain state, the goal view a native search takes,
//! goals read from requests compiled over the problem's instances, and plan checks.
//! [`PddlWorld`](super::PddlWorld) and [`DomainWorld`](super::DomainWorld) are built on it.

use std::collections::BTreeMap;
use std::sync::{Arc, OnceLock};

use crate::goal::{compile, CompileOptions, Goal, ProblemScope};
use crate::pddl::ast::{Condition, PlanStep};
use crate::pddl::{Domain, Plan, Problem};
use crate::task::{AtomMap, Task};
use crate::validate;

use super::world::Refusal;

/// A PDDL problem compiled for validation and grounded once.
#[derive(Debug, Clone)]
pub(crate) struct GroundedProblem {
    pub domain: Domain,
    pub problem: Problem,
    pub exec: validate::World,
    /// The problem grounded with an empty goal, on first use, and the map from the
    /// validator's atoms to its facts; `None` when it cannot be grounded (solvers then
    /// read problems).
    ground: Arc<OnceLock<Option<Arc<Grounding>>>>,
}

/// The problem grounded once, and how the validator's states read in it.
#[derive(Debug)]
struct Grounding {
    task: Task,
    atoms: AtomMap,
}

impl GroundedProblem {
    /// The problem in `domain`; a refusal when the validator cannot compile it.
    pub fn new(domain: Domain, problem: Problem) -> Result<Self, Refusal> {
        let exec =
            validate::World::new(&domain, &problem).map_err(|e| Refusal::new(e.to_string()))?;
        Ok(GroundedProblem {
            domain,
            problem,
            exec,
            ground: Arc::new(OnceLock::new()),
        })
    }

    /// The problem grounded with an empty goal, once.
    pub fn grounded(&self) -> Option<&Task> {
        self.grounding().map(|g| &g.task)
    }

    fn grounding(&self) -> Option<&Grounding> {
        self.ground
            .get_or_init(|| {
                let p = Problem {
                    goal: Condition::And(Vec::new()),
                    ..self.problem.clone()
                };
                match Task::ground(&self.domain, &p) {
                    Ok(task) => {
                        let exec = &self.exec;
                        let atoms = task.atom_map(
                            exec.predicates().map(|p| exec.predicate_name(p).as_str()),
                            exec.objects().map(|o| exec.object_name(o).as_str()),
                        );
                        Some(Arc::new(Grounding { task, atoms }))
                    }
                    Err(e) => {
                        log::debug!("no grounding of the problem ({e}); solvers read problems");
                        None
                    }
                }
            })
            .as_deref()
    }

    /// `goal` compiled over the problem's instances at `state`; `scene_types` maps
    /// lower-case scene types to their instances (empty: the domain's types only).
    pub fn compile_goal(
        &self,
        goal: &Goal,
        state: &validate::State,
        scene_types: BTreeMap<String, Vec<String>>,
    ) -> Result<Condition, Refusal> {
        let mut scope = ProblemScope::new(&self.domain, &self.exec, state, scene_types);
        if let Some(task) = self.grounded() {
            scope = scope.with_grounding(task);
        }
        compile(goal, &scope, &CompileOptions::default()).map_err(|e| Refusal::new(e.to_string()))
    }

    /// The problem of reaching `goal` from `state`.
    pub fn goal_problem(&self, state: &validate::State, goal: &Condition) -> Problem {
        Problem {
            init: self.exec.to_init(state),
            goal: goal.clone(),
            ..self.problem.clone()
        }
    }

    /// The ground task of reaching `goal` from `state`, a goal view over the one
    /// grounding, the state read by index; `None` when there is none.
    pub fn ground_view(&self, state: &validate::State, goal: &Condition) -> Option<Task> {
        let Grounding { task, atoms } = self.grounding()?;
        let view = task
            .state_from_mapped(atoms, state.facts().map(validate::Fact::key))
            .and_then(|s| task.with_initial_state(s).with_goal(goal));
        match view {
            Ok(v) => Some(v),
            Err(e) => {
                log::debug!("no goal view ({e}); the solver grounds the problem");
                None
            }
        }
    }

    /// The state after `plan` runs from `state`; a refusal naming the first step that
    /// does not apply.
    pub fn run(
        &self,
        state: &validate::State,
        plan: &[PlanStep],
    ) -> Result<validate::State, Refusal> {
        let plan = Plan {
            steps: plan.to_vec(),
        };
        self.exec
            .run(state, &plan)
            .map_err(|(i, e)| Refusal::new(format!("step {}: {e}", i + 1)))
    }

    /// Checks that `plan` applies from `state` and reaches `goal`, on the compiled form
    /// (the goal compiled, nothing else).
    pub fn check_from(
        &self,
        state: &validate::State,
        goal: &Condition,
        plan: &[PlanStep],
    ) -> Result<(), Refusal> {
        check_compiled(&self.exec, state, goal, plan)
    }

    /// Checks `plan` in `problem` (of this domain); its cost under the problem's metric.
    pub fn check_plan(&self, problem: &Problem, plan: &[PlanStep]) -> Result<u64, Refusal> {
        let plan = Plan {
            steps: plan.to_vec(),
        };
        let report = validate::validate(&self.domain, problem, &plan)
            .map_err(|e| Refusal::new(e.to_string()))?;
        match report.cost() {
            Some(c) => Ok(c.max(0.0).round() as u64),
            None => Err(Refusal::new(report.to_string())),
        }
    }
}

/// Checks that `plan` applies from `state` and reaches `goal` in a compiled world.
pub(super) fn check_compiled(
    exec: &validate::World,
    state: &validate::State,
    goal: &Condition,
    plan: &[PlanStep],
) -> Result<(), Refusal> {
    let goal = exec
        .compile_goal(goal)
        .map_err(|e| Refusal::new(e.to_string()))?;
    let plan = Plan {
        steps: plan.to_vec(),
    };
    let report = exec.validate_from(state, &plan, &goal);
    if report.is_valid() {
        Ok(())
    } else {
        Err(Refusal::new(report.to_string()))
    }
}
