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

/// Checks a plan against the original task: every step names an action of the domain
/// with the right number of arguments, each an object or constant of the task.
pub fn assert_valid(domain: &Domain, problem: &Problem, plan: &SolvedPlan, what: &str) {
    for step in &plan.steps {
        let action = domain
            .actions
            .iter()
            .find(|a| a.name == step.action)
            .unwrap_or_else(|| panic!("{what}: unknown action in {step}"));
        assert_eq!(
            action.params.len(),
            step.args.len(),
            "{what}: arity of {step}"
        );
        for arg in &step.args {
            assert!(
                problem
                    .objects
                    .iter()
                    .chain(&domain.constants)
                    .any(|o| &o.name == arg),
                "{what}: unknown object {arg} in {step}"
            );
        }
    }
}
