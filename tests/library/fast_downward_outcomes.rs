//! Every way a Fast Downward run can end: no plan (proven or not), errors it reports,
//! limits, cancellation, a missing or crashing planner. The child processes and the
//! temporary files are gone afterwards in every case.

use crate::common;
use crate::fast_downward_support;

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use fast_downward_support::{assert_valid, fast_downward, load, load_text};
use roblm::search::{Budget, CancelToken, Limit, Outcome};
use roblm::solver::fast_downward::{ExitCode, FdError};
use roblm::solver::{Error, FastDownward};
use roblm::SymbolicSolver;

fn switch(problem: &str) -> (roblm::pddl::Domain, roblm::pddl::Problem) {
    load(
        &common::data("fast_downward/switch_domain.pddl"),
        &common::data(&format!("fast_downward/{problem}")),
    )
}

/// A task blind search cannot finish in seconds: gripper with many balls.
fn hard_task() -> Option<(roblm::pddl::Domain, roblm::pddl::Problem)> {
    let gripper = common::shared_dir()?.join("benchmarks/ipc/gripper");
    Some(load(
        &gripper.join("domain.pddl"),
        &gripper.join("prob08.pddl"),
    ))
}

/// Processes whose working folder lies under `root` (the planner runs in its temp folder).
fn processes_under(root: &Path) -> Vec<String> {
    let mut found = Vec::new();
    let Ok(entries) = std::fs::read_dir("/proc") else {
        return found;
    };
    for e in entries.flatten() {
        if let Ok(cwd) = std::fs::read_link(e.path().join("cwd")) {
            if cwd.starts_with(root) {
                found.push(format!(
                    "{} in {}",
                    e.file_name().to_string_lossy(),
                    cwd.display()
                ));
            }
        }
    }
    found
}

/// Asserts that no file and no process of a run is left under `root`.
fn assert_clean(root: &Path) {
    let left: Vec<PathBuf> = std::fs::read_dir(root)
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .collect();
    assert!(left.is_empty(), "temporary files left: {left:?}");
    // Killed processes may take a moment to be reaped by init.
    let mut procs = processes_under(root);
    for _ in 0..100 {
        if procs.is_empty() {
            break;
        }
        std::thread::sleep(Duration::from_millis(20));
        procs = processes_under(root);
    }
    assert!(procs.is_empty(), "processes left: {procs:?}");
}

#[test]
fn search_proves_unsolvable() {
    let Some(fd) = fast_downward() else { return };
    let (d, p) = switch("switch_both.pddl");
    let run = fd.run(&d, &p, &Budget::unlimited()).unwrap();
    assert_eq!(run.report.outcome, Outcome::Unsolvable);
    assert_eq!(run.exit_code, Some(ExitCode::SearchUnsolvable));
}

#[test]
fn relaxed_unreachable_goal_is_unsolvable() {
    let Some(fd) = fast_downward() else { return };
    let (d, p) = switch("switch_unreachable.pddl");
    let report = fd.solve(&d, &p, &Budget::unlimited()).unwrap();
    assert_eq!(report.outcome, Outcome::Unsolvable);
}

#[test]
fn incomplete_search_ends_without_proof() {
    let Some(fd) = fast_downward() else { return };
    // Enforced hill-climbing gives up without exploring the whole space.
    let fd = fd.search("ehc(goalcount())");
    let (d, p) = switch("switch_both.pddl");
    let run = fd.run(&d, &p, &Budget::unlimited()).unwrap();
    assert_eq!(
        run.report.outcome,
        Outcome::Incomplete,
        "{:?}",
        run.exit_code
    );
    assert_eq!(run.exit_code, Some(ExitCode::SearchUnsolvedIncomplete));
}

#[test]
fn malformed_task_is_refused_before_the_planner_runs() {
    let Some(fd) = fast_downward() else { return };
    let root = tempfile::tempdir().unwrap();
    let fd = fd.temp_dir_in(root.path());
    // Parses, but the initial state uses a predicate the domain does not declare: the
    // checks of `roblm check` refuse it, as they do for the native solver.
    let (d, p) = load_text(
        &std::fs::read_to_string(common::data("fast_downward/switch_domain.pddl")).unwrap(),
        "(define (problem bad) (:domain switch) (:init (p) (undeclared_fact)) (:goal (q)))",
    );
    let e = fd.solve(&d, &p, &Budget::unlimited()).unwrap_err();
    match &e {
        Error::InvalidTask(message) => {
            assert!(message.contains("undeclared_fact"), "{message}");
            assert!(message.contains("<problem>:1:"), "{message}");
        }
        other => panic!("expected an invalid task, got {other}"),
    }
    assert_clean(root.path());
}

#[test]
fn bad_search_string_and_alias_are_reported_errors() {
    let Some(fd) = fast_downward() else { return };
    let (d, p) = switch("switch_both.pddl");
    let cases = [
        (
            fd.clone().search("astar(no_such_heuristic())"),
            ExitCode::SearchInputError,
        ),
        (
            fd.clone().alias("no-such-alias"),
            ExitCode::DriverInputError,
        ),
    ];
    for (fd, expected) in cases {
        match fd.solve(&d, &p, &Budget::unlimited()) {
            Err(Error::FastDownward(FdError::Reported { code, message })) => {
                assert_eq!(code, expected, "{message}");
                assert!(!message.is_empty());
            }
            other => panic!(
                "{:?}: expected {expected}, got {other:?}",
                fd.search_config()
            ),
        }
    }
}

#[test]
fn unsupported_heuristic_is_reported() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let Some(fd) = fast_downward() else { return };
    // LM-cut does not support the conditional effects of ALFRED's domain.
    let alfred = shared.join("benchmarks/alfred");
    let (d, p) = load(
        &alfred.join("PutTask_domain.pddl"),
        &alfred.join("problem_0_0.pddl"),
    );
    match fd
        .search("astar(lmcut())")
        .solve(&d, &p, &Budget::unlimited())
    {
        Err(Error::FastDownward(FdError::Reported { code, .. })) => {
            assert_eq!(code, ExitCode::SearchUnsupported);
            assert!(code.is_unsupported());
        }
        other => panic!("expected an unsupported error, got {other:?}"),
    }
}

#[test]
fn time_limit_stops_a_hard_task() {
    let Some((d, p)) = hard_task() else { return };
    let Some(fd) = fast_downward() else { return };
    let root = tempfile::tempdir().unwrap();
    let fd = fd.search("astar(blind())").temp_dir_in(root.path());
    let start = Instant::now();
    let budget = Budget::unlimited().with_time(Duration::from_secs(1));
    let report = fd.solve(&d, &p, &budget).unwrap();
    assert_eq!(report.outcome, Outcome::BudgetExhausted(Limit::Time));
    // Generous: the point is that it stops, not how fast.
    assert!(
        start.elapsed() < Duration::from_secs(20),
        "{:?}",
        start.elapsed()
    );
    assert_clean(root.path());
}

#[test]
fn builder_time_limit_applies_without_a_budget() {
    let Some((d, p)) = hard_task() else { return };
    let Some(fd) = fast_downward() else { return };
    let fd = fd
        .search("astar(blind())")
        .time_limit(Duration::from_millis(700));
    let report = fd.solve(&d, &p, &Budget::unlimited()).unwrap();
    assert_eq!(report.outcome, Outcome::BudgetExhausted(Limit::Time));
}

#[test]
fn memory_limit_is_a_budget_not_an_error() {
    let Some((d, p)) = hard_task() else { return };
    let Some(fd) = fast_downward() else { return };
    let root = tempfile::tempdir().unwrap();
    let fd = fd.search("astar(blind())").temp_dir_in(root.path());
    let budget = Budget::unlimited()
        .with_memory_bytes(30 << 20)
        .with_time(Duration::from_secs(60));
    let run = fd.run(&d, &p, &budget).unwrap();
    assert_eq!(
        run.report.outcome,
        Outcome::BudgetExhausted(Limit::Memory),
        "{:?}",
        run.exit_code
    );
    assert!(run.exhausted.is_some());
    assert_clean(root.path());
}

#[test]
fn cancellation_kills_the_planner() {
    let Some((d, p)) = hard_task() else { return };
    let Some(fd) = fast_downward() else { return };
    let root = tempfile::tempdir().unwrap();
    let fd = fd.search("astar(blind())").temp_dir_in(root.path());
    let token = CancelToken::new();
    let budget = Budget::unlimited().with_cancel(token.clone());
    let canceller = std::thread::spawn(move || {
        std::thread::sleep(Duration::from_millis(300));
        token.cancel();
    });
    let start = Instant::now();
    let report = fd.solve(&d, &p, &budget).unwrap();
    canceller.join().unwrap();
    assert_eq!(report.outcome, Outcome::Cancelled);
    assert!(
        start.elapsed() < Duration::from_secs(20),
        "{:?}",
        start.elapsed()
    );
    assert_clean(root.path());
}

#[test]
fn a_cancelled_budget_never_starts_the_planner() {
    let (d, p) = switch("switch_both.pddl");
    let token = CancelToken::new();
    token.cancel();
    // A planner that would fail loudly if it ran.
    let dir = tempfile::tempdir().unwrap();
    let fake = fake_planner(dir.path(), "exit 35");
    let report = FastDownward::new(fake)
        .solve(&d, &p, &Budget::unlimited().with_cancel(token))
        .unwrap();
    assert_eq!(report.outcome, Outcome::Cancelled);
}

#[test]
fn missing_planner_is_a_clear_error() {
    let (d, p) = switch("switch_both.pddl");
    let e = FastDownward::new("/no/such/dir/fast-downward.py")
        .solve(&d, &p, &Budget::unlimited())
        .unwrap_err();
    assert!(
        matches!(&e, Error::FastDownward(FdError::Discovery(_))),
        "{e}"
    );
    assert!(
        e.to_string().contains("/no/such/dir/fast-downward.py"),
        "{e}"
    );
}

/// An executable stand-in for the planner running `script` (POSIX shell).
fn fake_planner(dir: &Path, script: &str) -> PathBuf {
    use std::os::unix::fs::PermissionsExt;
    let path = dir.join("fake-fast-downward");
    std::fs::write(&path, format!("#!/bin/sh\n{script}\n")).unwrap();
    std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o755)).unwrap();
    path
}

#[test]
fn a_crashing_planner_is_a_clear_error() {
    let (d, p) = switch("switch_both.pddl");
    let dir = tempfile::tempdir().unwrap();
    let root = tempfile::tempdir().unwrap();
    let fd = FastDownward::new(fake_planner(
        dir.path(),
        "echo about to crash; kill -SEGV $$",
    ))
    .temp_dir_in(root.path());
    match fd.solve(&d, &p, &Budget::unlimited()) {
        Err(Error::FastDownward(FdError::Crashed {
            signal, message, ..
        })) => {
            assert_eq!(signal, 11);
            assert!(message.contains("about to crash"), "{message}");
        }
        other => panic!("expected a crash, got {other:?}"),
    }
    // A search component killed under the driver: the driver exits with 256 - signal.
    let fd = FastDownward::new(fake_planner(dir.path(), "exit 245"));
    assert!(matches!(
        fd.solve(&d, &p, &Budget::unlimited()),
        Err(Error::FastDownward(FdError::Crashed { signal: 11, .. }))
    ));
    assert_clean(root.path());
}

#[test]
fn a_hanging_planner_is_killed_at_the_time_limit() {
    let (d, p) = switch("switch_both.pddl");
    let dir = tempfile::tempdir().unwrap();
    let root = tempfile::tempdir().unwrap();
    // Ignores FD's own time limit and leaves a child behind, as a stuck search would.
    let fd =
        FastDownward::new(fake_planner(dir.path(), "sleep 60 & sleep 60")).temp_dir_in(root.path());
    let start = Instant::now();
    let budget = Budget::unlimited().with_time(Duration::from_millis(300));
    let report = fd.solve(&d, &p, &budget).unwrap();
    assert_eq!(report.outcome, Outcome::BudgetExhausted(Limit::Time));
    assert!(start.elapsed() < Duration::from_secs(10));
    assert_clean(root.path());
}

#[test]
fn success_without_a_plan_file_is_an_error() {
    let (d, p) = switch("switch_both.pddl");
    let dir = tempfile::tempdir().unwrap();
    let fd = FastDownward::new(fake_planner(dir.path(), "exit 0"));
    assert!(matches!(
        fd.solve(&d, &p, &Budget::unlimited()),
        Err(Error::FastDownward(FdError::MissingPlan { .. }))
    ));
    let fd = FastDownward::new(fake_planner(dir.path(), "exit 77"));
    assert!(matches!(
        fd.solve(&d, &p, &Budget::unlimited()),
        Err(Error::FastDownward(FdError::UnexpectedExit {
            status: 77,
            ..
        }))
    ));
}

/// An anytime planner that wrote two plans before running out of time: still solved,
/// with the cheaper plan.
#[test]
fn plan_then_limit_keeps_the_best_plan() {
    let (d, p) = load_text(
        "(define (domain line) (:predicates (at ?x) (link ?x ?y))
           (:action go :parameters (?x ?y) :precondition (and (at ?x) (link ?x ?y))
              :effect (and (at ?y) (not (at ?x)))))",
        "(define (problem l) (:domain line) (:objects A B C)
           (:init (at A) (link A B) (link B C) (link A C)) (:goal (at C)))",
    );
    let dir = tempfile::tempdir().unwrap();
    let script = "cat > sas_plan.1 <<'EOF'\n(go a b)\n(go b c)\n; cost = 2 (unit cost)\nEOF\n\
                  cat > sas_plan.2 <<'EOF'\n(go a c)\n; cost = 1 (unit cost)\nEOF\nexit 23";
    let fd = FastDownward::new(fake_planner(dir.path(), script));
    let run = fd.run(&d, &p, &Budget::unlimited()).unwrap();
    let plan = run.report.outcome.plan().expect("solved");
    assert_eq!(plan.cost, 1);
    assert_eq!(plan.steps[0].to_string(), "(go A C)");
    assert_valid(&d, &p, plan, "best anytime plan");
    assert_eq!(run.plans_found, 2);
    assert_eq!(run.exit_code, Some(ExitCode::SearchOutOfTime));
}
