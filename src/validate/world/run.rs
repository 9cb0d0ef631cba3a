//! The step semantics: plan steps grounded against a [`World`], applied (effects
//! gathered in the pre-state, deletes before adds, derived atoms closed), whole plans
//! run and validated, the metric evaluated.

use std::collections::HashSet;

use super::{Goal, GroundAction, Schema, World};
use crate::pddl::ast::{MetricDirection, Plan, PlanStep};
use crate::validate::effect::{Changes, Fluents, Undefined};
use crate::validate::report::{format_cost, Report, StepFailure};
use crate::validate::state::State;

impl World {
    /// Resolves a plan step: the action by name, the objects by name, arity and types.
    pub fn ground(&self, step: &PlanStep) -> Result<GroundAction, StepFailure> {
        let &action = self.action_index.get(step.action.as_str()).ok_or_else(|| {
            StepFailure::UnknownAction {
                action: step.action.to_string(),
            }
        })?;
        let schema = &self.actions[action];
        if schema.params.len() != step.args.len() {
            return Err(StepFailure::WrongArity {
                action: schema.name.to_string(),
                expected: schema.params.len(),
                found: step.args.len(),
            });
        }
        let mut args = Vec::with_capacity(step.args.len());
        for (p, a) in schema.params.iter().zip(&step.args) {
            let &o =
                self.object_index
                    .get(a.as_str())
                    .ok_or_else(|| StepFailure::UnknownObject {
                        object: a.to_string(),
                    })?;
            if p.domain.binary_search(&o).is_err() {
                return Err(StepFailure::WrongType {
                    parameter: p.name.to_string(),
                    object: a.to_string(),
                    expected: if p.ty.is_empty() {
                        "object".into()
                    } else {
                        p.ty.clone()
                    },
                });
            }
            args.push(o);
        }
        Ok(GroundAction { action, args })
    }

    /// Applies a plan step to `state`: grounds it, checks its precondition and returns
    /// the successor state, or why the step cannot be applied.
    pub fn apply(&self, state: &State, step: &PlanStep) -> Result<State, StepFailure> {
        let ground = self.ground(step)?;
        self.apply_ground(state, &ground)
    }

    /// Whether a ground action's precondition holds in `state`.
    pub fn applicable(&self, state: &State, action: &GroundAction) -> bool {
        let schema = &self.actions[action.action];
        let mut env = self.env_for(schema, action);
        schema.precondition.holds(state, &mut env)
    }

    fn env_for(&self, schema: &Schema, action: &GroundAction) -> Vec<u32> {
        let mut env = vec![0u32; schema.slots.max(action.args.len())];
        env[..action.args.len()].copy_from_slice(&action.args);
        env
    }

    /// Applies a ground action (see [`World::apply`]).
    pub fn apply_ground(&self, state: &State, action: &GroundAction) -> Result<State, StepFailure> {
        let schema = &self.actions[action.action];
        let mut env = self.env_for(schema, action);
        let bound = action.args.len();
        if let Some(why) = schema
            .precondition
            .explain(state, &mut env, bound, &self.syms)
        {
            return Err(StepFailure::PreconditionFalse { condition: why });
        }
        let mut changes = Changes::default();
        self.fluents()
            .collect_effects(&schema.effect, state, &mut env, &mut changes)
            .map_err(|Undefined(fluent)| StepFailure::UndefinedFluent { fluent })?;
        let mut next = State {
            basic: state.basic.clone(),
            derived: Default::default(),
            fluents: state.fluents.clone(),
        };
        for d in &changes.deletes {
            next.basic.remove(d);
        }
        next.basic.extend(changes.adds);
        for (key, delta) in changes.numeric {
            let before = self.fluent_value(&next, key.key()).unwrap_or(0.0);
            next.fluents.insert(key, before + delta);
        }
        if self.axioms.is_empty() {
            next.derived = HashSet::new();
        } else {
            self.axioms.close(&mut next);
        }
        Ok(next)
    }

    /// What evaluating effects and expressions reads from this world.
    pub(crate) fn fluents(&self) -> Fluents<'_> {
        Fluents {
            dynamic: &self.dynamic,
            statics: &self.static_fluents,
            syms: &self.syms,
        }
    }

    /// The value of the ground fluent `key` in `state` (see [`Fluents::value`]).
    pub(crate) fn fluent_value(&self, state: &State, key: &[u32]) -> Option<f64> {
        self.fluents().value(state, key)
    }

    /// The metric's value in `state`, when the problem has a metric.
    pub fn metric_value(&self, state: &State) -> Option<Result<f64, StepFailure>> {
        let (_, expr) = self.metric.as_ref()?;
        Some(
            self.fluents()
                .eval_expr(expr, state, &[])
                .map_err(|Undefined(fluent)| StepFailure::UndefinedFluent { fluent }),
        )
    }

    /// The metric's direction, when the problem has a metric.
    pub fn metric_direction(&self) -> Option<MetricDirection> {
        self.metric.as_ref().map(|(d, _)| *d)
    }

    /// Runs `plan` from `start` and checks `goal` at the end.
    ///
    /// The cost is the metric's value in the final state when the problem has a metric
    /// (from an intermediate `start`, this includes the cost already accumulated in
    /// it); without a metric every step costs 1 and the cost is the plan's length.
    pub fn validate_from(&self, start: &State, plan: &Plan, goal: &Goal) -> Report {
        match self.run(start, plan) {
            Err((index, failure)) => Report::Invalid {
                step: index + 1,
                action: plan.steps[index].to_string(),
                reason: failure,
            },
            Ok(end) => {
                if let Some(unmet) = self.unmet(&end, goal) {
                    return Report::GoalNotReached { unmet };
                }
                let cost = match self.metric_value(&end) {
                    None => plan.steps.len() as f64,
                    Some(Ok(v)) => v,
                    Some(Err(reason)) => {
                        return Report::MetricUndefined {
                            reason: reason.to_string(),
                        }
                    }
                };
                log::debug!(
                    "valid plan of {} steps, cost {}",
                    plan.steps.len(),
                    format_cost(cost)
                );
                Report::Valid {
                    cost,
                    length: plan.steps.len(),
                }
            }
        }
    }

    /// Applies every step of `plan` from `start`; the final state, or the 0-based index
    /// of the first step that fails and why.
    pub fn run(&self, start: &State, plan: &Plan) -> Result<State, (usize, StepFailure)> {
        let mut state = start.clone();
        for (i, step) in plan.steps.iter().enumerate() {
            state = self.apply(&state, step).map_err(|f| (i, f))?;
        }
        Ok(state)
    }
}
