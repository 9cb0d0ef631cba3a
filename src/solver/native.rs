//! [`NativeSolver`]: grounding plus heuristic search in process, behind
//! [`SymbolicSolver`].
//!
//! ```no_run
//! use roblm::solver::native::NativeSolver;
//! use roblm::search::{Budget, SearchConfig};
//! use roblm::SymbolicSolver;
//! # fn demo(domain: &roblm::pddl::Domain, problem: &roblm::pddl::Problem) -> Result<(), roblm::solver::Error> {
//! let solver = NativeSolver::new(SearchConfig::parse("astar(lmcut())").unwrap());
//! let report = solver.solve(domain, problem, &Budget::unlimited())?;
//! println!("{}", report.outcome.name());
//! # Ok(()) }
//! ```
//!
//! [`NativeSolver::with_portfolio`] runs a [`Portfolio`] of searches instead (`roblm
//! solve`'s default is [`Portfolio::satisficing`]).

use std::time::Instant;

use super::{Error, SymbolicSolver};
use crate::budget::Meter;
use crate::pddl::{Domain, Problem};
use crate::search::{self, Budget, Limit, Outcome, Portfolio, SearchConfig, SolveReport, Stats};
use crate::task::Task;

/// The native solver: [`Task::ground`] then [`search::solve_portfolio`] with a
/// [`Portfolio`] of one [`SearchConfig`] or several (default: one stage, lazy greedy
/// search with h^FF and preferred operators).
#[derive(Debug, Clone)]
pub struct NativeSolver {
    portfolio: Portfolio,
}

impl Default for NativeSolver {
    fn default() -> Self {
        NativeSolver::new(SearchConfig::default())
    }
}

impl NativeSolver {
    /// A solver running `config`.
    pub fn new(config: SearchConfig) -> Self {
        NativeSolver::with_portfolio(Portfolio::single(config))
    }

    /// A solver running the stages of `portfolio` one after another.
    pub fn with_portfolio(portfolio: Portfolio) -> Self {
        NativeSolver { portfolio }
    }

    /// The search configurations it runs, in order.
    pub fn portfolio(&self) -> &Portfolio {
        &self.portfolio
    }
}

impl From<crate::task::Error> for Error {
    fn from(e: crate::task::Error) -> Self {
        match e {
            crate::task::Error::Unsupported(m) => Error::Unsupported(m),
            // Its message without the task error's own "invalid task: " prefix.
            crate::task::Error::InvalidTask(m) => Error::InvalidTask(m),
            other => Error::InvalidTask(other.to_string()),
        }
    }
}

impl SymbolicSolver for NativeSolver {
    fn name(&self) -> &str {
        "native"
    }

    fn solve(
        &self,
        domain: &Domain,
        problem: &Problem,
        budget: &Budget,
    ) -> Result<SolveReport, Error> {
        let start = Instant::now();
        // The checks of `roblm check`: grounding alone would read a second declaration
        // of an action or predicate without a word.
        crate::pddl::check::check_problem(domain, problem)
            .map_err(|e| Error::InvalidTask(e.to_string()))?;
        // Grounding reads the same budget as the search: its time, memory estimate and
        // cancellation token.
        let meter = Meter::new(budget);
        let task = match Task::ground_within(domain, problem, &meter) {
            Ok(task) => task,
            Err(crate::task::Error::Stopped(stop)) => {
                let ground_s = start.elapsed().as_secs_f64();
                return Ok(SolveReport {
                    outcome: Outcome::from(stop),
                    stats: Stats {
                        ground_s,
                        total_s: ground_s,
                        ..Stats::default()
                    },
                });
            }
            Err(e) => return Err(e.into()),
        };
        let ground_s = start.elapsed().as_secs_f64();
        let mut rest = budget.after(&meter);
        if rest.time.is_some_and(|t| t.is_zero()) {
            return Ok(SolveReport {
                outcome: Outcome::BudgetExhausted(Limit::Time),
                stats: Stats {
                    facts: task.num_facts() as u64,
                    ground_actions: task.operators().len() as u64,
                    ground_s,
                    total_s: ground_s,
                    ..Stats::default()
                },
            });
        }
        // The search's estimate counts its own data; the task it searches stays.
        rest.memory_bytes = Some(budget.memory_limit().saturating_sub(task.memory_bytes()));
        let mut report = self.solve_task(&task, &rest)?;
        report.stats.ground_s = ground_s;
        report.stats.total_s = start.elapsed().as_secs_f64();
        Ok(report)
    }

    fn accepts_ground_tasks(&self) -> bool {
        true
    }

    fn solve_task(&self, task: &Task, budget: &Budget) -> Result<SolveReport, Error> {
        Ok(search::solve_portfolio(task, &self.portfolio, budget)?)
    }
}
