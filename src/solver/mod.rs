//! The [`SymbolicSolver`] trait and its implementations: the native search and the
//! Fast Downward adapter (feature `fast-downward`, on by default); [`relevance`] cuts
//! the problems given to solvers that ground them themselves down to what matters to
//! their goal.

#[cfg(feature = "fast-downward")]
pub mod fast_downward;
pub mod native;
pub mod relevance;

#[cfg(feature = "fast-downward")]
pub use fast_downward::FastDownward;
pub use native::NativeSolver;

use crate::pddl::{Domain, Problem};
use crate::search::{Budget, SolveReport};
use crate::task::Task;

/// Errors of a solver: bad input, an unsupported feature, or a broken external program.
/// "No plan" is never an error: see [`crate::search::Outcome`].
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The task is malformed (undeclared names, wrong arity...).
    #[error("invalid task: {0}")]
    InvalidTask(String),
    /// The task uses a feature this solver does not support.
    #[error("unsupported: {0}")]
    Unsupported(String),
    /// An external program is missing, crashed or misbehaved.
    #[error("external planner failed: {0}")]
    External(String),
    /// The Fast Downward adapter: the planner is missing, reported an error or crashed.
    #[cfg(feature = "fast-downward")]
    #[error(transparent)]
    FastDownward(fast_downward::FdError),
}

impl From<crate::search::Error> for Error {
    fn from(e: crate::search::Error) -> Self {
        match e {
            crate::search::Error::InvalidTask(m) => Error::InvalidTask(m),
            crate::search::Error::Unsupported(m) => Error::Unsupported(m),
        }
    }
}

/// A planner that solves a PDDL task within a budget.
///
/// Object-safe and `Send + Sync`, so callers can hold `Box<dyn SymbolicSolver>` and run
/// solves on threads.
pub trait SymbolicSolver: Send + Sync {
    /// A short name for reports (`native`, `fast-downward`).
    fn name(&self) -> &str;

    /// Solves `problem` in `domain` within `budget`.
    fn solve(
        &self,
        domain: &Domain,
        problem: &Problem,
        budget: &Budget,
    ) -> Result<SolveReport, Error>;

    /// Whether [`solve_task`](Self::solve_task) takes ground tasks. Callers that can
    /// hand over a ground task (a goal view over one grounding) ask this first; solvers
    /// that read PDDL text (an external planner) answer `false`, the default.
    fn accepts_ground_tasks(&self) -> bool {
        false
    }

    /// Solves an already ground task (or a goal view of one: see
    /// [`Task::with_goal`] and [`Task::with_initial_atoms`]) without grounding again.
    ///
    /// Solvers that need the PDDL text (an external planner) return
    /// [`Error::Unsupported`], the default.
    fn solve_task(&self, task: &Task, budget: &Budget) -> Result<SolveReport, Error> {
        let _ = (task, budget);
        Err(Error::Unsupported(format!(
            "the {} solver cannot solve an already ground task",
            self.name()
        )))
    }
}

/// Forwards every method, the defaults included, to the solver behind a pointer.
macro_rules! forward_solver {
    () => {
        fn name(&self) -> &str {
            (**self).name()
        }

        fn solve(
            &self,
            domain: &Domain,
            problem: &Problem,
            budget: &Budget,
        ) -> Result<SolveReport, Error> {
            (**self).solve(domain, problem, budget)
        }

        fn accepts_ground_tasks(&self) -> bool {
            (**self).accepts_ground_tasks()
        }

        fn solve_task(&self, task: &Task, budget: &Budget) -> Result<SolveReport, Error> {
            (**self).solve_task(task, budget)
        }
    };
}

/// A boxed solver solves as the solver in it does.
impl<T: SymbolicSolver + ?Sized> SymbolicSolver for Box<T> {
    forward_solver!();
}

/// A borrowed solver solves as the solver it borrows does, so one solver (one Fast
/// Downward installation, one search configuration) can serve several planners.
impl<T: SymbolicSolver + ?Sized> SymbolicSolver for &T {
    forward_solver!();
}
