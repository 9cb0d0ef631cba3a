//! Per-call cost of the Fast Downward adapter against the native solver, measured in
//! the same run on the same small tasks.
//!
//! For each task: the median wall time of one `solve` through [`FastDownward`]
//! (`lama-first`) and through [`NativeSolver`] (its default lazy greedy h^FF search),
//! their ratio, and where Fast Downward's time goes: its translator, its search, and the
//! rest (starting Python and the driver, writing the task, reading the plan).
//!
//! Run: `cargo bench --bench fast_downward_overhead` (set `FD_BENCH_RUNS` to change the
//! number of timed runs, 15 by default). Needs Fast Downward (`bash
//! scripts/setup_fast_downward.sh`) and `../shared` for the IPC tasks.

use std::path::{Path, PathBuf};
use std::time::Instant;

use roblm::pddl::{parse_domain_file, parse_problem_file, Domain, Problem};
use roblm::search::{Budget, SolveReport, Stats};
use roblm::solver::native::NativeSolver;
use roblm::solver::FastDownward;
use roblm::SymbolicSolver;

struct Task {
    name: &'static str,
    domain: Domain,
    problem: Problem,
}

fn load(name: &'static str, domain: &Path, problem: &Path) -> Option<Task> {
    let domain = parse_domain_file(domain).ok()?;
    let problem = parse_problem_file(problem).ok()?;
    Some(Task {
        name,
        domain,
        problem,
    })
}

fn tasks() -> Vec<Task> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let shared = std::env::var_os("ROBLM_SHARED")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("../shared"));
    let ipc = shared.join("benchmarks/ipc");
    let data = root.join("tests/data/fast_downward");
    let mut out = Vec::new();
    let candidates: [(&'static str, PathBuf, PathBuf); 4] = [
        (
            "blocks-4-1",
            ipc.join("blocks/domain.pddl"),
            ipc.join("blocks/probBLOCKS-4-1.pddl"),
        ),
        (
            "gripper-01",
            ipc.join("gripper/domain.pddl"),
            ipc.join("gripper/prob01.pddl"),
        ),
        (
            "logistics-4-0",
            ipc.join("logistics00/domain.pddl"),
            ipc.join("logistics00/probLOGISTICS-4-0.pddl"),
        ),
        (
            "nav-alfred",
            data.join("nav_alfred_domain.pddl"),
            data.join("nav_alfred_problem.pddl"),
        ),
    ];
    for (name, d, p) in candidates {
        match load(name, &d, &p) {
            Some(t) => out.push(t),
            None => eprintln!(
                "skipping {name}: cannot read {} / {}",
                d.display(),
                p.display()
            ),
        }
    }
    out
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        (v[n / 2 - 1] + v[n / 2]) / 2.0
    }
}

/// Median wall seconds of `runs` solves (after one warm-up), and the last report.
fn time(solver: &dyn SymbolicSolver, task: &Task, runs: usize) -> Option<(f64, SolveReport)> {
    let budget = Budget::unlimited();
    let mut last = solver.solve(&task.domain, &task.problem, &budget).ok()?;
    let mut times = Vec::with_capacity(runs);
    let mut fd_parts = Vec::with_capacity(runs);
    for _ in 0..runs {
        let start = Instant::now();
        last = solver.solve(&task.domain, &task.problem, &budget).ok()?;
        times.push(start.elapsed().as_secs_f64());
        fd_parts.push(last.stats.clone());
    }
    let parts = |f: fn(&Stats) -> f64| median(fd_parts.iter().map(f).collect());
    last.stats.ground_s = parts(|s| s.ground_s);
    last.stats.search_s = parts(|s| s.search_s);
    Some((median(times), last))
}

fn main() {
    // `cargo bench` passes `--bench`; a filter argument is not used.
    let runs: usize = std::env::var("FD_BENCH_RUNS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(15);
    let fd = match FastDownward::discover() {
        Ok(fd) => fd,
        Err(e) => {
            eprintln!("skipped: {e}");
            return;
        }
    };
    let native = NativeSolver::default();
    println!("Fast Downward adapter vs native solver, median of {runs} solves each");
    println!(
        "{:<14} {:>10} {:>10} {:>7} {:>12} {:>10} {:>10} {:>6} {:>6}",
        "task",
        "fd ms",
        "native ms",
        "ratio",
        "fd transl ms",
        "fd srch ms",
        "fd rest ms",
        "fd c",
        "nat c"
    );
    for task in tasks() {
        let Some((fd_s, fd_report)) = time(&fd, &task, runs) else {
            eprintln!("{}: Fast Downward failed", task.name);
            continue;
        };
        let Some((native_s, native_report)) = time(&native, &task, runs) else {
            eprintln!("{}: native solver failed", task.name);
            continue;
        };
        let cost = |r: &SolveReport| {
            r.outcome
                .plan()
                .map_or("-".to_string(), |p| p.cost.to_string())
        };
        let fd_stats = &fd_report.stats;
        let rest = fd_s - fd_stats.ground_s - fd_stats.search_s;
        println!(
            "{:<14} {:>10.1} {:>10.2} {:>6.0}x {:>12.1} {:>10.1} {:>10.1} {:>6} {:>6}",
            task.name,
            fd_s * 1e3,
            native_s * 1e3,
            fd_s / native_s,
            fd_stats.ground_s * 1e3,
            fd_stats.search_s * 1e3,
            rest * 1e3,
            cost(&fd_report),
            cost(&native_report),
        );
    }
}
