//! The external Fast Downward planner as a [`SymbolicSolver`].
//!
//! [`FastDownward`] writes the task in the dialect Fast Downward reads ([`dialect`]),
//! runs the planner in a fresh temporary folder per call (module `runner`), and reads back
//! the best plan ([`plan_file`]), the statistics of its log (module `output`) and the
//! meaning of its exit code ([`exit_code`]). "No plan" answers are
//! [`Outcome`]s; errors reported by Fast Downward, a missing planner or a crash are
//! [`FdError`]s inside [`solver::Error::FastDownward`](crate::solver::Error::FastDownward).
//!
//! Limits: a time limit (the [`Budget`]'s or [`FastDownward::time_limit`], the smaller;
//! [`DEFAULT_TIME_LIMIT`] when neither gives one) is passed to Fast Downward as
//! `--overall-time-limit` (it counts CPU seconds, rounded up) and enforced on wall-clock
//! time by our own watchdog, which kills the planner's whole process group when it
//! passes. A memory limit becomes `--overall-memory-limit`. Cancellation through the
//! budget's [`CancelToken`](crate::search::CancelToken) kills the planner within about
//! 10 ms. Fast Downward has no expansion limit; a budget's `expansions` is ignored. The
//! child processes and the temporary folder are removed in every case, also when our
//! side panics, and also when the whole process is interrupted ([`crate::cleanup`]).
//!
//! Before it runs, the task gets the same semantic checks as `roblm check`
//! ([`crate::pddl::check`]): Fast Downward reads a domain that declares an action twice
//! without a word. After it, every plan it wrote is run by the validator on the
//! original task; the cheapest valid one by the validator's cost is returned, and a
//! run whose plans are all invalid is an [`FdError::InvalidPlan`] naming the step.
//!
//! ```no_run
//! use std::time::Duration;
//! use roblm::search::Budget;
//! use roblm::solver::{FastDownward, SymbolicSolver};
//!
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let domain = roblm::pddl::parse_domain(&std::fs::read_to_string("domain.pddl")?, "domain.pddl")?;
//! let problem = roblm::pddl::parse_problem(&std::fs::read_to_string("p01.pddl")?, "p01.pddl")?;
//! let fd = FastDownward::discover()?
//!     .search("astar(lmcut())")
//!     .time_limit(Duration::from_secs(60));
//! let report = fd.solve(&domain, &problem, &Budget::unlimited())?;
//! if let Some(plan) = report.outcome.plan() {
//!     println!("cost {}", plan.cost);
//! }
//! # Ok(()) }
//! ```

pub mod dialect;
pub mod discovery;
pub mod exit_code;
pub mod output;
pub mod plan_file;
mod runner;

use std::ffi::OsString;
use std::fmt;
use std::path::{Path, PathBuf};
use std::str::FromStr;
use std::time::{Duration, Instant};

pub use discovery::{DiscoveryError, Planner};
pub use exit_code::{Component, ExitCode, Verdict};
pub use plan_file::PlanFileError;

use crate::pddl::{Domain, Problem};
use crate::search::{Budget, Limit, Outcome, SolveReport, SolvedPlan, Stats};
use crate::solver::{Error, SymbolicSolver};
use runner::Ended;

/// The search Fast Downward runs when none is configured.
pub const DEFAULT_ALIAS: &str = "lama-first";

/// The time limit of a run when neither the budget nor [`FastDownward::time_limit`]
/// gives one: 30 minutes, the limit of the International Planning Competition.
pub const DEFAULT_TIME_LIMIT: Duration = Duration::from_secs(30 * 60);

/// How many lines of the planner's output an error message carries.
const MESSAGE_LINES: usize = 20;

/// Errors of the Fast Downward adapter: the planner is missing, failed, crashed or
/// could not be stopped.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum FdError {
    /// The planner was not found.
    #[error(transparent)]
    Discovery(#[from] DiscoveryError),
    /// The adapter is configured wrongly.
    #[error("Fast Downward configuration: {0}")]
    Config(String),
    /// A file or folder of the run could not be made or read.
    #[error("Fast Downward run: {what}: {source}")]
    Io {
        /// What was being done.
        what: String,
        /// The cause.
        source: std::io::Error,
    },
    /// The planner could not be started.
    #[error("cannot start Fast Downward ({program}): {source}")]
    Spawn {
        /// The program.
        program: String,
        /// The cause.
        source: std::io::Error,
    },
    /// Fast Downward exited with one of its error codes (30–37).
    #[error("Fast Downward failed with exit code {code}:\n{message}")]
    Reported {
        /// Its exit code.
        code: ExitCode,
        /// What it printed about the failure.
        message: String,
    },
    /// The planner, or one of its components, was killed by a signal.
    #[error("Fast Downward crashed ({what} killed by signal {signal}):\n{message}")]
    Crashed {
        /// `driver`, or the component.
        what: String,
        /// The signal.
        signal: i32,
        /// What it printed.
        message: String,
    },
    /// The planner exited with a status Fast Downward does not define.
    #[error("Fast Downward exited with undefined status {status}:\n{message}")]
    UnexpectedExit {
        /// The exit status.
        status: i32,
        /// What it printed.
        message: String,
    },
    /// The exit code says a plan was found, but no complete plan file exists.
    #[error("Fast Downward exited with {code} but wrote no complete plan file")]
    MissingPlan {
        /// The exit code.
        code: ExitCode,
    },
    /// Every plan Fast Downward wrote fails the validator on the original task.
    #[error("Fast Downward's plan {file} is invalid: step {step}: {reason}")]
    InvalidPlan {
        /// The plan file (`sas_plan`, `sas_plan.2`).
        file: String,
        /// The 1-based step that fails (one past the last step when the goal is not
        /// reached).
        step: usize,
        /// Why, as the validator says it.
        reason: String,
    },
    /// A plan file does not read as a plan.
    #[error("Fast Downward plan file {0}")]
    PlanFile(#[from] PlanFileError),
    /// The planner's process did not exit after `SIGKILL`.
    #[error("Fast Downward process {pid} did not exit after being killed")]
    Unkillable {
        /// Its process id.
        pid: u32,
    },
}

impl From<FdError> for Error {
    fn from(e: FdError) -> Self {
        Error::FastDownward(e)
    }
}

/// What Fast Downward should search with.
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub enum FdSearch {
    /// A named configuration of the driver (`--alias lama-first`, `seq-opt-lmcut`...).
    Alias(String),
    /// A search string (`--search "astar(lmcut())"`).
    Search(String),
}

impl Default for FdSearch {
    fn default() -> Self {
        FdSearch::Alias(DEFAULT_ALIAS.into())
    }
}

impl FromStr for FdSearch {
    type Err = FdError;

    /// A spec with parentheses is a search string; a bare name is an alias.
    fn from_str(spec: &str) -> Result<Self, FdError> {
        let spec = spec.trim();
        if spec.is_empty() {
            return Err(FdError::Config("empty search spec".into()));
        }
        Ok(if spec.contains('(') {
            FdSearch::Search(spec.into())
        } else {
            FdSearch::Alias(spec.into())
        })
    }
}

impl fmt::Display for FdSearch {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FdSearch::Alias(a) => write!(f, "--alias {a}"),
            FdSearch::Search(s) => write!(f, "--search {s}"),
        }
    }
}

#[derive(Debug, Clone)]
enum Location {
    Path(PathBuf),
    Found(Planner),
}

/// The Fast Downward planner as a [`SymbolicSolver`]. Cheap to clone; `Send + Sync`.
#[derive(Debug, Clone)]
pub struct FastDownward {
    location: Location,
    search: FdSearch,
    time_limit: Option<Duration>,
    memory_limit: Option<u64>,
    temp_root: Option<PathBuf>,
}

/// Everything one run produced: the report, and how Fast Downward ended.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub struct FdRun {
    /// The outcome and statistics, as [`SymbolicSolver::solve`] returns them.
    pub report: SolveReport,
    /// Fast Downward's exit code; `None` when our watchdog or a cancellation stopped it.
    pub exit_code: Option<ExitCode>,
    /// For a budget that ran out: the component that ran out (`None` when our
    /// watchdog stopped the run, or no budget ran out).
    pub exhausted: Option<Component>,
    /// How many complete plans it wrote (anytime configurations write several).
    pub plans_found: usize,
    /// What the dialect conversion changed in the task.
    pub dialect_changes: Vec<String>,
    /// The planner's standard output.
    pub log: String,
}

impl FastDownward {
    /// The planner at `path`: `fast-downward.py`, an executable wrapper, or the folder
    /// holding `fast-downward.py`. The path is checked when solving (or by
    /// [`check`](Self::check)).
    pub fn new(path: impl Into<PathBuf>) -> Self {
        Self::with_location(Location::Path(path.into()))
    }

    /// Finds the planner: `FAST_DOWNWARD`, `PATH`, or the `up_fast_downward` Python
    /// package (see [`discovery`]).
    pub fn discover() -> Result<Self, FdError> {
        Ok(Self::with_location(Location::Found(Planner::discover()?)))
    }

    fn with_location(location: Location) -> Self {
        FastDownward {
            location,
            search: FdSearch::default(),
            time_limit: None,
            memory_limit: None,
            temp_root: None,
        }
    }

    /// Searches with a driver alias (`lama-first`, the default; `seq-opt-lmcut`, ...).
    pub fn alias(mut self, name: impl Into<String>) -> Self {
        self.search = FdSearch::Alias(name.into());
        self
    }

    /// Searches with a search string, passed as is (`astar(lmcut())`).
    pub fn search(mut self, search: impl Into<String>) -> Self {
        self.search = FdSearch::Search(search.into());
        self
    }

    /// Searches with a parsed configuration.
    pub fn config(mut self, config: FdSearch) -> Self {
        self.search = config;
        self
    }

    /// A wall-clock limit for every solve; a budget's smaller limit wins.
    pub fn time_limit(mut self, limit: Duration) -> Self {
        self.time_limit = Some(limit);
        self
    }

    /// A memory limit in bytes for every solve; a budget's smaller limit wins.
    pub fn memory_limit(mut self, bytes: u64) -> Self {
        self.memory_limit = Some(bytes);
        self
    }

    /// Makes the per-call temporary folders inside `dir` rather than the system's
    /// temporary folder.
    pub fn temp_dir_in(mut self, dir: impl Into<PathBuf>) -> Self {
        self.temp_root = Some(dir.into());
        self
    }

    /// The configured search.
    pub fn search_config(&self) -> &FdSearch {
        &self.search
    }

    /// Resolves the planner now: an error names what is missing.
    pub fn check(&self) -> Result<Planner, FdError> {
        match &self.location {
            Location::Found(p) => Ok(p.clone()),
            Location::Path(path) => Ok(Planner::at(path)?),
        }
    }

    /// Solves and returns everything the run produced (see [`FdRun`]).
    pub fn run(&self, domain: &Domain, problem: &Problem, budget: &Budget) -> Result<FdRun, Error> {
        let start = Instant::now();
        // What `roblm check` refuses, Fast Downward must not be asked to solve.
        crate::pddl::check::check_problem(domain, problem)
            .map_err(|e| Error::InvalidTask(e.to_string()))?;
        let planner = self.check()?;
        let search_args = self.search_args()?;
        let converted = dialect::to_fast_downward(domain, problem)?;
        for change in &converted.changes {
            log::debug!("dialect: {change}");
        }
        if budget.expansions.is_some() {
            log::warn!("Fast Downward has no expansion limit; the budget's is ignored");
        }
        let time = min_opt(budget.time, self.time_limit).unwrap_or(DEFAULT_TIME_LIMIT);
        let memory = min_opt(budget.memory_bytes, self.memory_limit);
        // A limit too far away to represent is no deadline of ours (FD still gets it).
        let deadline = start.checked_add(time);

        let mut builder = tempfile::Builder::new();
        builder.prefix("roblm-fd-");
        let dir = match &self.temp_root {
            Some(root) => builder.tempdir_in(root),
            None => builder.tempdir(),
        }
        .map_err(|source| FdError::Io {
            what: "creating a temporary folder".into(),
            source,
        })?;
        let not_started = |outcome: Outcome| FdRun {
            report: SolveReport {
                outcome,
                stats: Stats {
                    total_s: start.elapsed().as_secs_f64(),
                    ..Stats::default()
                },
            },
            exit_code: None,
            exhausted: None,
            plans_found: 0,
            dialect_changes: converted.changes.clone(),
            log: String::new(),
        };
        // Removed by `dir` on every ordinary path, by the registry on an interruption.
        let Ok(_registration) = crate::cleanup::temp_path(dir.path().to_path_buf()) else {
            return Ok(not_started(Outcome::Cancelled));
        };
        let domain_path = dir.path().join("domain.pddl");
        let problem_path = dir.path().join("problem.pddl");
        write(&domain_path, &crate::pddl::write_domain(&converted.domain))?;
        write(
            &problem_path,
            &crate::pddl::write_problem(&converted.problem),
        )?;

        let mut args: Vec<OsString> = Vec::new();
        // FD takes whole seconds; round up so that our watchdog, not a rounding, decides
        // when the budget is over.
        let secs = time.as_secs() + u64::from(time.subsec_nanos() > 0);
        args.push("--overall-time-limit".into());
        args.push(format!("{}s", secs.max(1)).into());
        if let Some(bytes) = memory {
            args.push("--overall-memory-limit".into());
            args.push(format!("{}k", bytes.div_ceil(1024).max(1)).into());
        }
        args.push("--plan-file".into());
        args.push(dir.path().join(plan_file::PLAN_FILE_NAME).into_os_string());
        if let FdSearch::Alias(a) = &self.search {
            args.push("--alias".into());
            args.push(a.into());
        }
        args.push(domain_path.into_os_string());
        args.push(problem_path.into_os_string());
        args.extend(search_args);

        let cancel = budget.cancel.as_ref();
        if cancel.is_some_and(|c| c.is_cancelled()) {
            return Ok(not_started(Outcome::Cancelled));
        }
        if deadline.is_some_and(|d| Instant::now() >= d) {
            return Ok(not_started(Outcome::BudgetExhausted(Limit::Time)));
        }

        let finished = runner::run(&planner, &args, dir.path(), deadline, cancel)?;
        let mut stats = Stats::default();
        output::read_stats(&finished.stdout, &mut stats);
        let message = || output::error_message(&finished.stdout, &finished.stderr, MESSAGE_LINES);
        let plans = plan_file::read_plans(dir.path()).map_err(FdError::from)?;
        let mut fd_run = not_started(Outcome::Cancelled);
        fd_run.plans_found = plans.len();
        // Only a plan the validator accepts is an answer; the cheapest by its cost.
        let best = if plans.is_empty() || finished.ended == Ended::Cancelled {
            None
        } else {
            best_valid_plan(domain, problem, plans)?
        };
        let solved = |p: SolvedPlan| Outcome::Solved(p);
        let outcome = match finished.ended {
            Ended::Cancelled => Outcome::Cancelled,
            Ended::DeadlinePassed => {
                log::info!("Fast Downward stopped at the time limit");
                best.map_or(Outcome::BudgetExhausted(Limit::Time), solved)
            }
            Ended::Signalled(signal) => {
                return Err(FdError::Crashed {
                    what: "driver".into(),
                    signal,
                    message: message(),
                }
                .into())
            }
            Ended::Exited(status) => match ExitCode::from_code(status) {
                None if is_time_kill(status) => {
                    // The hard CPU limit FD sets on its components (SIGKILL, or SIGXCPU
                    // not handled in time).
                    best.map_or(Outcome::BudgetExhausted(Limit::Time), solved)
                }
                None => return Err(undefined_status(status, message()).into()),
                Some(code) => {
                    fd_run.exit_code = Some(code);
                    match code.verdict() {
                        Verdict::Plan { then } => {
                            if let Some(limit) = then {
                                log::info!(
                                    "Fast Downward found a plan, then hit its {limit:?} limit"
                                );
                            }
                            match best {
                                Some(p) => solved(p),
                                None => return Err(FdError::MissingPlan { code }.into()),
                            }
                        }
                        Verdict::Unsolvable => Outcome::Unsolvable,
                        Verdict::Incomplete => Outcome::Incomplete,
                        Verdict::OutOfResources { limit, component } => {
                            log::info!("Fast Downward: {component} out of {limit:?}");
                            fd_run.exhausted = Some(component);
                            // Anytime searches report the limit after their last plan.
                            best.map_or(Outcome::BudgetExhausted(limit), solved)
                        }
                        // The translator's out-of-memory handling can itself fail
                        // under a tight limit and end as a critical error.
                        Verdict::Error
                            if code == ExitCode::TranslateCriticalError
                                && memory.is_some()
                                && (finished.stderr.contains("MemoryError")
                                    || finished.stdout.contains("MemoryError")) =>
                        {
                            log::info!("Fast Downward: translator out of memory");
                            fd_run.exhausted = Some(Component::Translator);
                            Outcome::BudgetExhausted(Limit::Memory)
                        }
                        _ => {
                            return Err(FdError::Reported {
                                code,
                                message: message(),
                            }
                            .into())
                        }
                    }
                }
            },
        };
        fd_run.report = SolveReport {
            outcome,
            stats: Stats {
                total_s: start.elapsed().as_secs_f64(),
                ..stats
            },
        };
        fd_run.log = finished.stdout;
        Ok(fd_run)
    }

    /// The arguments after the task files: `--search S` for a search string.
    fn search_args(&self) -> Result<Vec<OsString>, FdError> {
        match &self.search {
            FdSearch::Alias(a) if a.trim().is_empty() => Err(FdError::Config("empty alias".into())),
            FdSearch::Search(s) if s.trim().is_empty() => {
                Err(FdError::Config("empty search string".into()))
            }
            FdSearch::Alias(_) => Ok(Vec::new()),
            FdSearch::Search(s) => Ok(vec!["--search".into(), s.into()]),
        }
    }
}

impl SymbolicSolver for FastDownward {
    fn name(&self) -> &str {
        "fast-downward"
    }

    fn solve(
        &self,
        domain: &Domain,
        problem: &Problem,
        budget: &Budget,
    ) -> Result<SolveReport, Error> {
        self.run(domain, problem, budget).map(|r| r.report)
    }
}

/// The cheapest of `plans` (in the order written) that the validator accepts on the
/// original task, by the validator's cost (ties: the last written), respelled as the
/// task spells its names. `Ok(None)` for no plans; an error when every plan is invalid
/// (the first one's failure is named) or the task cannot be validated.
fn best_valid_plan(
    domain: &Domain,
    problem: &Problem,
    plans: Vec<plan_file::PlanFile>,
) -> Result<Option<SolvedPlan>, Error> {
    let world = crate::validate::World::new(domain, problem).map_err(|e| {
        Error::Unsupported(format!("Fast Downward's plan cannot be validated: {e}"))
    })?;
    let spelling = plan_file::Spelling::new(domain, problem);
    let mut best: Option<SolvedPlan> = None;
    let mut first_invalid: Option<FdError> = None;
    for p in plans {
        let steps: Vec<_> = p.steps.iter().map(|s| spelling.respell(s)).collect();
        let plan = crate::pddl::Plan {
            steps: steps.clone(),
        };
        let report = world.validate_from(world.initial_state(), &plan, world.goal());
        let Some(cost) = report.cost() else {
            if first_invalid.is_none() {
                let step = match &report {
                    crate::validate::Report::Invalid { step, .. } => *step,
                    _ => steps.len() + 1,
                };
                let text = report.to_string();
                let reason = text.strip_prefix("invalid: ").unwrap_or(&text).to_string();
                log::warn!("Fast Downward's plan {} is invalid: {reason}", p.file);
                first_invalid = Some(FdError::InvalidPlan {
                    file: p.file.clone(),
                    step,
                    reason,
                });
            }
            continue;
        };
        if p.cost.is_some_and(|c| c as f64 != cost) {
            log::debug!(
                "Fast Downward's plan {} claims cost {:?}, the validator finds {cost}",
                p.file,
                p.cost
            );
        }
        let Some(cost) = crate::task::cost::whole(cost) else {
            return Err(Error::Unsupported(format!(
                "Fast Downward's plan {} has cost {cost}, not a whole number that fits",
                p.file
            )));
        };
        if best.as_ref().is_none_or(|b| cost <= b.cost) {
            best = Some(SolvedPlan { steps, cost });
        }
    }
    match (best, first_invalid) {
        (Some(b), _) => Ok(Some(b)),
        (None, Some(e)) => Err(e.into()),
        (None, None) => Ok(None),
    }
}

fn min_opt<T: Ord>(a: Option<T>, b: Option<T>) -> Option<T> {
    match (a, b) {
        (Some(a), Some(b)) => Some(a.min(b)),
        (a, b) => a.or(b),
    }
}

fn write(path: &Path, text: &str) -> Result<(), FdError> {
    std::fs::write(path, text).map_err(|source| FdError::Io {
        what: format!("writing {}", path.display()),
        source,
    })
}

/// The signal behind an exit status above 128. The driver exits with `-N` (the status
/// `256 - N`) when a component died of signal `N`; a shell between us and a process
/// killed by `N` exits with `128 + N`. Signals are at most 64, so the two never meet:
/// 139 and 245 both mean signal 11 (`SIGSEGV`).
fn component_signal(status: i32) -> Option<i32> {
    match status {
        129..=192 => Some(status - 128),
        193..=255 => Some(256 - status),
        _ => None,
    }
}

/// A status that says a component was killed by its CPU limit (`SIGKILL`, `SIGXCPU`).
#[cfg(unix)]
fn is_time_kill(status: i32) -> bool {
    component_signal(status).is_some_and(|s| s == libc::SIGKILL || s == libc::SIGXCPU)
}

#[cfg(not(unix))]
fn is_time_kill(_status: i32) -> bool {
    false
}

fn undefined_status(status: i32, message: String) -> FdError {
    match component_signal(status) {
        Some(signal) => FdError::Crashed {
            what: "a component".into(),
            signal,
            message,
        },
        None => FdError::UnexpectedExit { status, message },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn specs_with_parentheses_are_search_strings() {
        assert_eq!(
            "lama-first".parse::<FdSearch>().unwrap(),
            FdSearch::Alias("lama-first".into())
        );
        assert_eq!(
            " astar(lmcut()) ".parse::<FdSearch>().unwrap(),
            FdSearch::Search("astar(lmcut())".into())
        );
        assert!("  ".parse::<FdSearch>().is_err());
    }

    #[test]
    fn the_builder_keeps_the_last_search_and_the_limits() {
        let fd = FastDownward::new("/nowhere/fast-downward.py")
            .alias("seq-opt-lmcut")
            .search("astar(blind())")
            .time_limit(Duration::from_secs(3))
            .memory_limit(1 << 30);
        assert_eq!(
            fd.search_config(),
            &FdSearch::Search("astar(blind())".into())
        );
        assert_eq!(fd.time_limit, Some(Duration::from_secs(3)));
        assert_eq!(fd.memory_limit, Some(1 << 30));
        assert_eq!(FastDownward::new("x").search_config(), &FdSearch::default());
    }

    #[test]
    fn a_missing_planner_is_a_clear_error_when_solving() {
        let fd = FastDownward::new("/nowhere/fast-downward.py");
        let e = fd
            .solve(
                &Domain::default(),
                &Problem::default(),
                &Budget::unlimited(),
            )
            .unwrap_err();
        assert!(
            matches!(&e, Error::FastDownward(FdError::Discovery(_))),
            "{e}"
        );
        assert!(e.to_string().contains("/nowhere/fast-downward.py"), "{e}");
    }

    #[test]
    fn empty_configurations_are_rejected() {
        assert!(matches!(
            FastDownward::new("x").search(" ").search_args(),
            Err(FdError::Config(_))
        ));
        assert!(matches!(
            FastDownward::new("x").alias("").search_args(),
            Err(FdError::Config(_))
        ));
    }

    #[test]
    fn component_signals_are_decoded() {
        assert_eq!(component_signal(245), Some(11));
        assert_eq!(component_signal(139), Some(11), "a shell's 128 + N");
        assert_eq!(component_signal(137), Some(9));
        assert_eq!(component_signal(247), Some(9));
        assert_eq!(component_signal(37), None);
        assert!(matches!(
            undefined_status(245, String::new()),
            FdError::Crashed { signal: 11, .. }
        ));
        assert!(matches!(
            undefined_status(99, String::new()),
            FdError::UnexpectedExit { status: 99, .. }
        ));
    }

    #[test]
    fn min_of_optional_limits() {
        assert_eq!(min_opt(Some(3), Some(2)), Some(2));
        assert_eq!(min_opt(None, Some(2)), Some(2));
        assert_eq!(min_opt(Some(3), None), Some(3));
        assert_eq!(min_opt::<u8>(None, None), None);
    }
}
