//! What the planner is asked: a request sentence, a budget, and optionally the user's
//! first step instruction and a goal the plan must reach. Which context the proposer
//! reads is the world's business (its `ContextSource`), not the request's.

use std::time::Duration;

use crate::pddl::ast::Condition;
use crate::search::CancelToken;

/// Limits on one request. The default is unlimited.
#[derive(Debug, Clone, Default)]
pub struct PlanBudget {
    /// Wall-clock limit for the whole request (context, proposals, every solve).
    pub total: Option<Duration>,
    /// Wall-clock limit for each solve (a subgoal or the fallback).
    pub per_solve: Option<Duration>,
    /// Node-expansion limit for each solve.
    pub expansions_per_solve: Option<u64>,
    /// Cooperative cancellation, passed to every solve.
    pub cancel: Option<CancelToken>,
}

impl PlanBudget {
    /// No limits.
    pub fn unlimited() -> Self {
        Self::default()
    }
    /// With a limit for the whole request.
    pub fn with_total(mut self, limit: Duration) -> Self {
        self.total = Some(limit);
        self
    }
    /// With a limit for each solve.
    pub fn with_per_solve(mut self, limit: Duration) -> Self {
        self.per_solve = Some(limit);
        self
    }
    /// With an expansion limit for each solve.
    pub fn with_expansions_per_solve(mut self, n: u64) -> Self {
        self.expansions_per_solve = Some(n);
        self
    }
    /// With a cancellation token.
    pub fn with_cancel(mut self, token: CancelToken) -> Self {
        self.cancel = Some(token);
        self
    }
}

/// One request: the sentence a robot is told and the budget.
///
/// The planner reads the goal from the sentence itself (through its proposer). A goal
/// given with [`require_goal`](Self::require_goal) replaces what was read: every
/// candidate must reach it and the fallback solves it. That is how a known answer (a
/// dataset's task goal, a PDDL problem's own goal) is planned for, and results obtained
/// so are labelled oracle.
#[derive(Debug, Clone, Default)]
pub struct PlanRequest {
    /// The request sentence ("put a washed apple on the table").
    pub sentence: String,
    /// Limits.
    pub budget: PlanBudget,
    /// A goal over the world's instances the plan must reach, given with the request.
    pub required_goal: Option<Condition>,
    /// The user's first step instruction ("walk to the fridge"), when they said one: it
    /// refines the context (see [`World::refined_context`](super::World::refined_context)).
    pub instruction: Option<String>,
}

impl PlanRequest {
    /// A request with no limits.
    pub fn new(sentence: impl Into<String>) -> Self {
        PlanRequest {
            sentence: sentence.into(),
            ..Default::default()
        }
    }
    /// With a budget.
    pub fn budget(mut self, budget: PlanBudget) -> Self {
        self.budget = budget;
        self
    }
    /// With a goal the plan must reach instead of the goal read from the sentence.
    pub fn require_goal(mut self, goal: Condition) -> Self {
        self.required_goal = Some(goal);
        self
    }
    /// With the user's first step instruction, which refines the context.
    pub fn instruction(mut self, text: impl Into<String>) -> Self {
        self.instruction = Some(text.into());
        self
    }
}
