//! `roblm solve`: parse, ground and search a PDDL task; print the plan in IPC format
//! (then `; cost = N`) or one JSON object; exit 0 solved, 10 proven unsolvable,
//! 11 incomplete search, 12 budget exhausted, 2 bad input, 3 unsupported, 4 external
//! failure.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use roblm::pddl::check::check_problem_in;
use roblm::pddl::{parse_domain, parse_problem};
use roblm::search::{Budget, Outcome, Portfolio, SolveReport};
use roblm::solver::fast_downward::FdSearch;
use roblm::solver::native::NativeSolver;
use roblm::solver::FastDownward;
use roblm::SymbolicSolver;

use crate::exit;

/// Which solver `solve` runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum SolverChoice {
    /// The native grounding and heuristic search.
    Native,
    /// The external Fast Downward planner.
    FastDownward,
}

/// Solve a PDDL task.
#[derive(Debug, clap::Args)]
pub struct SolveArgs {
    /// The domain file.
    pub domain: PathBuf,
    /// The problem file.
    pub problem: PathBuf,
    /// Which solver runs.
    #[arg(long, value_enum, default_value = "native")]
    pub solver: SolverChoice,
    /// The search, as an FD-style string, e.g. `lazy_greedy([ff()], preferred=[ff()])`,
    /// `astar(lmcut())`, `lazy_wastar([ff()], w=5)`, `lama-first`, or `portfolio`, the
    /// default: three lazy greedy searches one after another, each within its share of
    /// the time (h^FF, h^add and the landmark count together; h^FF alone; the landmark
    /// count alone). With `--solver fast-downward` the spec goes to
    /// Fast Downward as is: an alias (default `lama-first`) or a search string.
    #[arg(long)]
    pub search: Option<String>,
    /// Wall-clock limit in seconds (parse, ground and search).
    #[arg(long, value_name = "SECS", value_parser = crate::args::seconds)]
    pub time_limit: Option<Duration>,
    /// Memory limit in MB (the estimate of grounding and search together).
    #[arg(long, value_name = "MB", value_parser = crate::args::megabytes)]
    pub memory_limit: Option<u64>,
    /// Also write the plan (IPC format) to this file. An earlier file there is removed
    /// when the solve starts, so it is only there when this solve found a plan.
    #[arg(long, value_name = "F")]
    pub plan_file: Option<PathBuf>,
    /// Print one JSON object instead of the plan.
    #[arg(long)]
    pub json: bool,
}

/// The Fast Downward solver for `solve --solver fast-downward`.
/// `--search` is passed to Fast Downward as is: an alias (`lama-first`, the default) or a
/// search string (`astar(lmcut())`). The time and memory limits come with the budget.
fn fast_downward_solver(args: &SolveArgs) -> Result<Box<dyn SymbolicSolver>, (u8, String)> {
    let fd = FastDownward::discover().map_err(|e| (exit::EXTERNAL, e.to_string()))?;
    let fd = match &args.search {
        Some(spec) => fd.config(
            spec.parse::<FdSearch>()
                .map_err(|e| (exit::BAD_INPUT, format!("--search: {e}")))?,
        ),
        None => fd,
    };
    Ok(Box::new(fd))
}

fn read(path: &Path) -> Result<String, String> {
    roblm::input::read_text(path, roblm::input::MAX_INPUT_BYTES)
        .map_err(|e| format!("{}: cannot read: {e}", path.display()))
}

fn exit_code(outcome: &Outcome) -> u8 {
    match outcome {
        Outcome::Solved(_) => exit::SUCCESS,
        Outcome::Unsolvable => exit::UNSOLVABLE,
        Outcome::Incomplete => exit::INCOMPLETE,
        _ => exit::BUDGET,
    }
}

fn plan_text(report: &SolveReport) -> String {
    let mut s = String::new();
    if let Some(p) = report.outcome.plan() {
        for step in &p.steps {
            s.push_str(&step.to_string());
            s.push('\n');
        }
        s.push_str(&format!("; cost = {}\n", p.cost));
    }
    s
}

fn json(report: &SolveReport) -> serde_json::Value {
    let plan = report.outcome.plan();
    let st = &report.stats;
    serde_json::json!({
        "solved": plan.is_some(),
        "outcome": report.outcome.name(),
        "plan": plan.map(|p| p.steps.iter().map(|s| s.to_string()).collect::<Vec<_>>()).unwrap_or_default(),
        "cost": plan.map(|p| p.cost),
        "expanded": st.expanded,
        "generated": st.generated,
        "facts": st.facts,
        "ground_actions": st.ground_actions,
        "time_s": {
            "parse": st.parse_s,
            "ground": st.ground_s,
            "search": st.search_s,
            "total": st.total_s,
        },
    })
}

/// Runs `solve`.
pub fn run(args: SolveArgs) -> u8 {
    match run_inner(&args) {
        Ok(code) => code,
        Err((code, message)) => {
            eprintln!("error: {message}");
            code
        }
    }
}

fn run_inner(args: &SolveArgs) -> Result<u8, (u8, String)> {
    let start = Instant::now();
    let bad = |m: String| (exit::BAD_INPUT, m);
    if let Some(f) = &args.plan_file {
        roblm::output::discard(f).map_err(|e| bad(format!("--plan-file {}: {e}", f.display())))?;
    }
    let mut budget = Budget::unlimited();
    if let Some(t) = args.time_limit {
        budget = budget.with_time(t);
    }
    if let Some(bytes) = args.memory_limit {
        budget = budget.with_memory_bytes(bytes);
    }
    let domain_file = args.domain.display().to_string();
    let problem_file = args.problem.display().to_string();
    let domain = parse_domain(&read(&args.domain).map_err(bad)?, &domain_file)
        .map_err(exit::pddl_failure)?;
    let problem = parse_problem(&read(&args.problem).map_err(bad)?, &problem_file)
        .map_err(exit::pddl_failure)?;
    // The checks of `roblm check`, so that no solver gets what it refuses.
    let warnings = check_problem_in(&domain, &domain_file, &problem, &problem_file)
        .map_err(exit::pddl_failure)?;
    for w in &warnings {
        eprintln!("warning: {w}");
    }
    // After the checks: what they refuse is refused whether a planner is installed or not.
    let solver: Box<dyn SymbolicSolver> = match args.solver {
        SolverChoice::Native => {
            let portfolio = match &args.search {
                Some(s) => Portfolio::parse(s).map_err(|e| bad(format!("--search: {e}")))?,
                None => Portfolio::satisficing(),
            };
            Box::new(NativeSolver::with_portfolio(portfolio))
        }
        SolverChoice::FastDownward => fast_downward_solver(args)?,
    };
    let parse_s = start.elapsed().as_secs_f64();
    if let Some(t) = budget.time {
        budget.time = Some(t.saturating_sub(start.elapsed()));
    }
    let mut report = solver.solve(&domain, &problem, &budget).map_err(|e| {
        // Grounding names no file: the task is the domain and problem together.
        let message = match &e {
            roblm::solver::Error::InvalidTask(_) | roblm::solver::Error::Unsupported(_) => {
                format!("{domain_file}, {problem_file}: {e}")
            }
            _ => e.to_string(),
        };
        (exit::of_solver_error(&e), message)
    })?;
    report.stats.parse_s = parse_s;
    report.stats.total_s = start.elapsed().as_secs_f64();
    let text = plan_text(&report);
    if let Some(f) = &args.plan_file {
        if report.outcome.plan().is_some() {
            roblm::output::write(f, text.as_bytes())
                .map_err(|e| (exit::BAD_INPUT, format!("--plan-file {}: {e}", f.display())))?;
        }
    }
    if args.json {
        println!("{}", json(&report));
    } else if report.outcome.plan().is_some() {
        print!("{text}");
    } else {
        eprintln!("no plan: {}", report.outcome.name());
    }
    Ok(exit_code(&report.outcome))
}
