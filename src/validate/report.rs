//! What validating a plan tells: [`Report`], and why a step fails ([`StepFailure`]).

use std::fmt;

/// Why one step of a plan cannot be applied. Errors of the plan, not of the input files.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum StepFailure {
    /// The domain has no action of this name.
    #[error("unknown action `{action}`")]
    UnknownAction {
        /// The name in the plan.
        action: String,
    },
    /// The step has the wrong number of arguments.
    #[error("`{action}` takes {expected} arguments, got {found}")]
    WrongArity {
        /// The action.
        action: String,
        /// Its number of parameters.
        expected: usize,
        /// The number of arguments in the step.
        found: usize,
    },
    /// An argument names no object of the domain or problem.
    #[error("unknown object `{object}`")]
    UnknownObject {
        /// The name in the plan.
        object: String,
    },
    /// An argument is not of its parameter's type.
    #[error("`{object}` is not of type {expected} (parameter ?{parameter})")]
    WrongType {
        /// The parameter, without `?`.
        parameter: String,
        /// The object given.
        object: String,
        /// The parameter's type.
        expected: String,
    },
    /// The precondition is false; `condition` is the false part, ground.
    #[error("precondition {condition} is false")]
    PreconditionFalse {
        /// The false part of the precondition, such as `(clear a)`.
        condition: String,
    },
    /// An effect reads or changes a fluent that has no value.
    #[error("fluent {fluent} has no value")]
    UndefinedFluent {
        /// The ground fluent, such as `(distance l1 l2)`.
        fluent: String,
    },
}

/// The verdict on a plan.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Report {
    /// Every step applies and the goal holds at the end.
    Valid {
        /// The metric's value in the final state; the number of steps without a metric.
        cost: f64,
        /// The number of steps.
        length: usize,
    },
    /// A step cannot be applied.
    Invalid {
        /// 1-based index of the failing step.
        step: usize,
        /// The step as written in the plan.
        action: String,
        /// Why it fails.
        reason: StepFailure,
    },
    /// Every step applies but the goal is false at the end.
    GoalNotReached {
        /// The false part of the goal, ground.
        unmet: String,
    },
    /// The plan reaches the goal, but the metric cannot be evaluated at the end.
    MetricUndefined {
        /// Which fluent lacks a value.
        reason: String,
    },
}

impl Report {
    /// True for [`Report::Valid`].
    pub fn is_valid(&self) -> bool {
        matches!(self, Report::Valid { .. })
    }

    /// The cost of a valid plan.
    pub fn cost(&self) -> Option<f64> {
        match self {
            Report::Valid { cost, .. } => Some(*cost),
            _ => None,
        }
    }
}

impl fmt::Display for Report {
    /// `valid, cost N`, or the reason the plan is invalid.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Report::Valid { cost, .. } => write!(f, "valid, cost {}", format_cost(*cost)),
            Report::Invalid {
                step,
                action,
                reason,
            } => write!(f, "invalid: step {step} {action}: {reason}"),
            Report::GoalNotReached { unmet } => {
                write!(f, "invalid: goal not reached: {unmet} is false")
            }
            Report::MetricUndefined { reason } => {
                write!(f, "invalid: the metric is undefined: {reason}")
            }
        }
    }
}

/// A cost as text: integers without a decimal point (`12`), others as written (`2.5`).
pub fn format_cost(cost: f64) -> String {
    if cost.fract() == 0.0 && cost.abs() < 1e15 {
        format!("{}", cost as i64)
    } else {
        format!("{cost}")
    }
}
