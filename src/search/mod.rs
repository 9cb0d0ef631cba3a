//! Heuristic search over ground tasks, and the values every solver returns.
//!
//! Owns [`SolvedPlan`], [`Outcome`] and [`Stats`] (shared by the native search and the
//! Fast Downward adapter), the search engines, open lists and heuristics; re-exports the
//! [`Budget`] of [`crate::budget`].
//!
//! The entry point is [`solve`]: a ground [`Task`](crate::task::Task) (or a goal view of
//! one), a [`SearchConfig`] and a [`Budget`] give a [`SolveReport`].
//!
//! ```no_run
//! use roblm::search::{solve, Budget, SearchConfig};
//! # fn demo(task: &roblm::task::Task) -> Result<(), roblm::search::Error> {
//! let config = SearchConfig::parse("lazy_greedy([ff()], preferred=[ff()])").unwrap();
//! let report = solve(task, &config, &Budget::unlimited().with_time(std::time::Duration::from_secs(10)))?;
//! if let Some(plan) = report.outcome.plan() {
//!     println!("cost {}", plan.cost);
//! }
//! # Ok(()) }
//! ```

pub mod engine;
pub mod heuristics;
pub mod open_list;
pub mod portfolio;
pub mod registry;
pub mod spec;

pub use engine::{ConfigError, EngineKind, SearchConfig};
pub use heuristics::{CostType, Heuristic, HeuristicKind, HeuristicSpec};
pub use portfolio::{solve_portfolio, Portfolio, Stage};

/// The budgets live in [`crate::budget`]; they are re-exported here, beside the search.
pub use crate::budget::{Budget, CancelToken, Limit, Stop};

/// Why a search could not run: the task or the configuration, never "no plan" (that is
/// an [`Outcome`]). The solvers above the search turn it into their own error, variant
/// for variant.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The task is malformed for the search (a plan that does not replay...).
    #[error("invalid task: {0}")]
    InvalidTask(String),
    /// The configuration needs something the task lacks (a heuristic that cannot read
    /// conditional effects or action costs...).
    #[error("unsupported: {0}")]
    Unsupported(String),
}

use crate::pddl::ast::PlanStep;

/// A plan found by a solver, with its cost under the task's metric (unit cost when none).
#[derive(Debug, Clone, PartialEq)]
pub struct SolvedPlan {
    /// The ground actions in order.
    pub steps: Vec<PlanStep>,
    /// The plan's cost.
    pub cost: crate::task::Cost,
}

impl SolvedPlan {
    /// The plan as a PDDL plan AST (for the validator and the writer).
    pub fn to_plan(&self) -> crate::pddl::Plan {
        crate::pddl::Plan {
            steps: self.steps.clone(),
        }
    }
}

/// What a solver found out. "No plan" is an answer, not an error.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Outcome {
    /// A plan was found.
    Solved(SolvedPlan),
    /// The task was proven to have no plan.
    Unsolvable,
    /// The search ended without a plan and without a proof (an incomplete search).
    Incomplete,
    /// A budget ran out before an answer.
    BudgetExhausted(Limit),
    /// The caller cancelled the search.
    Cancelled,
}

impl From<Stop> for Outcome {
    /// A stage that stopped on its budget ends the solve with this outcome.
    fn from(stop: Stop) -> Outcome {
        match stop {
            Stop::Limit(limit) => Outcome::BudgetExhausted(limit),
            Stop::Cancelled => Outcome::Cancelled,
        }
    }
}

impl Outcome {
    /// The plan, when solved.
    pub fn plan(&self) -> Option<&SolvedPlan> {
        match self {
            Outcome::Solved(p) => Some(p),
            _ => None,
        }
    }

    /// What kind of outcome it is, without the plan.
    pub fn kind(&self) -> OutcomeKind {
        match self {
            Outcome::Solved(_) => OutcomeKind::Solved,
            Outcome::Unsolvable => OutcomeKind::Unsolvable,
            Outcome::Incomplete => OutcomeKind::Incomplete,
            Outcome::BudgetExhausted(Limit::Time) => OutcomeKind::TimeLimit,
            Outcome::BudgetExhausted(Limit::Memory) => OutcomeKind::MemoryLimit,
            Outcome::BudgetExhausted(Limit::Expansions) => OutcomeKind::ExpansionLimit,
            Outcome::Cancelled => OutcomeKind::Cancelled,
        }
    }

    /// A short stable name: `solved`, `unsolvable`, `incomplete`, `time-limit`,
    /// `memory-limit`, `expansion-limit`, `cancelled`.
    pub fn name(&self) -> &'static str {
        self.kind().name()
    }
}

/// The kind of an [`Outcome`], without its plan: what reports keep of each solve.
/// Serialised (and displayed) as its [`name`](Self::name).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
#[non_exhaustive]
pub enum OutcomeKind {
    /// A plan was found.
    Solved,
    /// Proven to have no plan.
    Unsolvable,
    /// Ended without a plan and without a proof.
    Incomplete,
    /// The time budget ran out.
    TimeLimit,
    /// The memory budget ran out.
    MemoryLimit,
    /// The expansion budget ran out.
    ExpansionLimit,
    /// The caller cancelled.
    Cancelled,
}

impl OutcomeKind {
    /// `solved`, `unsolvable`, `incomplete`, `time-limit`, `memory-limit`,
    /// `expansion-limit` or `cancelled`.
    pub fn name(self) -> &'static str {
        match self {
            OutcomeKind::Solved => "solved",
            OutcomeKind::Unsolvable => "unsolvable",
            OutcomeKind::Incomplete => "incomplete",
            OutcomeKind::TimeLimit => "time-limit",
            OutcomeKind::MemoryLimit => "memory-limit",
            OutcomeKind::ExpansionLimit => "expansion-limit",
            OutcomeKind::Cancelled => "cancelled",
        }
    }

    /// Whether a budget ran out or the caller cancelled (the solve was stopped, not
    /// finished).
    pub fn is_stopped(self) -> bool {
        matches!(
            self,
            OutcomeKind::TimeLimit
                | OutcomeKind::MemoryLimit
                | OutcomeKind::ExpansionLimit
                | OutcomeKind::Cancelled
        )
    }
}

impl std::fmt::Display for OutcomeKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Search statistics and stage timings of one solve.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Stats {
    /// Expanded states.
    pub expanded: u64,
    /// Generated successor states.
    pub generated: u64,
    /// Heuristic evaluations.
    pub evaluated: u64,
    /// Ground facts (state variables) of the task.
    pub facts: u64,
    /// Ground actions of the task.
    pub ground_actions: u64,
    /// Seconds spent parsing (0 when the caller parsed).
    pub parse_s: f64,
    /// Seconds spent normalising and grounding (for Fast Downward: translating).
    pub ground_s: f64,
    /// Seconds spent searching.
    pub search_s: f64,
    /// Total seconds of the solve.
    pub total_s: f64,
}

/// The result of a solve: the outcome and how it was reached.
#[derive(Debug, Clone, PartialEq)]
pub struct SolveReport {
    /// What was found.
    pub outcome: Outcome,
    /// Statistics and timings.
    pub stats: Stats,
}

/// The refutation every search starts with
/// ([`crate::task::Task::goal_proven_unreachable_within`], on `budget`): `Err` with the
/// answer when it settles the task (unsolvable, or the budget ran out in it), else
/// what is left of `budget` for the search.
pub(crate) fn refute_first(
    task: &crate::task::Task,
    budget: &Budget,
) -> Result<Budget, SolveReport> {
    let meter = crate::budget::Meter::new(budget);
    let outcome = match task.goal_proven_unreachable_within(&meter) {
        Ok(false) => return Ok(budget.after(&meter)),
        Ok(true) => Outcome::Unsolvable,
        Err(stop) => Outcome::from(stop),
    };
    Err(SolveReport {
        outcome,
        stats: Stats {
            facts: task.num_facts() as u64,
            ground_actions: task.operators().len() as u64,
            search_s: meter.elapsed().as_secs_f64(),
            total_s: meter.elapsed().as_secs_f64(),
            ..Stats::default()
        },
    })
}

/// Searches `task` (any view: goal and initial state as set on it) with `config` within
/// `budget`. The report's stats carry the task size and the search time; parse and
/// ground times are left for the caller to fill. A goal proven unreachable
/// ([`crate::task::Task::goal_proven_unreachable`]) is answered unsolvable without a
/// search; the proof runs on `budget` too.
pub fn solve(
    task: &crate::task::Task,
    config: &SearchConfig,
    budget: &Budget,
) -> Result<SolveReport, Error> {
    let budget = match refute_first(task, budget) {
        Ok(rest) => rest,
        Err(answer) => return Ok(answer),
    };
    let (outcome, mut stats) = engine::run(task, config, &budget)?;
    stats.facts = task.num_facts() as u64;
    stats.ground_actions = task.operators().len() as u64;
    stats.total_s = stats.search_s;
    Ok(SolveReport { outcome, stats })
}
