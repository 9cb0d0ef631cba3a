//! Helpers for the Fast Downward adapter's tests: finding the planner, loading tasks and
//! checking every plan with the validator.
#![allow(dead_code)]

use std::path::Path;

use roblm::pddl::{self, Domain, Problem};
use roblm::search::{Outcome, SolveReport, SolvedPlan};
use roblm::solver::FastDownward;

/// The planner, found as a user would (`scripts/setup_fast_downward.sh` installs it in
/// `.venv`). `None` (with a message) when it is absent; under CI a missing planner fails.
pub fn fast_downward() -> Option<FastDownward> {
    match FastDownward::discover() {
        Ok(fd) => Some(fd),
        Err(e) if std::env::var_os("CI").is_some() => {
            panic!("Fast Downward is required under CI: {e}")
        }
        Err(e) => {
            eprintln!("skipped: {e}");
            None
        }
    }
}

/// Parses a domain and a problem file.
pub fn load(domain: &Path, problem: &Path) -> (Domain, Problem) {
    let d = pddl::parse_domain_file(domain).unwrap_or_else(|e| panic!("{e}"));
    let p = pddl::parse_problem_file(problem).unwrap_or_else(|e| panic!("{e}"));
    (d, p)
}

/// Parses a domain and a problem given as text.
pub fn load_text(domain: &str, problem: &str) -> (Domain, Problem) {
    let d = pddl::parse_domain(domain, "domain.pddl").unwrap_or_else(|e| panic!("{e}"));
    let p = pddl::parse_problem(problem, "problem.pddl").unwrap_or_else(|e| panic!("{e}"));
    (d, p)
}

/// The plan of a solved report; panics with the outcome otherwise.
pub fn solved<'a>(report: &'a SolveReport, what: &str) -> &'a SolvedPlan {
    match &report.outcome {
        Outcome::Solved(plan) => plan,
        other => panic!("{what}: expected a plan, got {other:?}"),
    }
}

/// Checks a plan with our validator on the original task: it must be valid, and its cost
/// under the task's metric must be the cost Fast Downward reported.
pub fn assert_valid(domain: &Domain, problem: &Problem, plan: &SolvedPlan, what: &str) {
    let report = roblm::validate::validate(domain, problem, &plan.to_plan())
        .unwrap_or_else(|e| panic!("{what}: validator rejected the task: {e}"));
    assert!(report.is_valid(), "{what}: {report}");
    assert_eq!(
        report.cost(),
        Some(plan.cost as f64),
        "{what}: validator cost differs from Fast Downward's"
    );
}
