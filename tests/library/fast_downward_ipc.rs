//! Fast Downward solves IPC tasks through the adapter (STRIPS, ADL, derived predicates,
//! action costs), and every plan passes our validator with the cost Fast Downward gave;
//! on the project's warehouse domain its optimal costs are those of the shipped plans.

use crate::common;
use crate::fast_downward_support;

use std::path::PathBuf;

use fast_downward_support::{assert_valid, fast_downward, load, solved};
use roblm::search::Budget;
use roblm::SymbolicSolver;

/// The first (smallest) task of `domain` in `tasks.tsv`.
fn first_task(domain: &str) -> Option<(PathBuf, PathBuf)> {
    let ipc = common::shared_dir()?.join("benchmarks/ipc");
    let tsv = std::fs::read_to_string(ipc.join("tasks.tsv")).expect("tasks.tsv");
    let line = tsv
        .lines()
        .skip(1)
        .find(|l| l.split('\t').next() == Some(domain))
        .unwrap_or_else(|| panic!("no task of {domain} in tasks.tsv"));
    let cols: Vec<&str> = line.split('\t').collect();
    Some((ipc.join(cols[1]), ipc.join(cols[2])))
}

fn solve_and_validate(domain_name: &str) {
    let Some((domain_file, problem_file)) = first_task(domain_name) else {
        return;
    };
    let Some(fd) = fast_downward() else {
        return;
    };
    let (domain, problem) = load(&domain_file, &problem_file);
    let report = fd
        .solve(&domain, &problem, &Budget::unlimited())
        .unwrap_or_else(|e| panic!("{domain_name}: {e}"));
    let plan = solved(&report, domain_name);
    assert!(!plan.steps.is_empty(), "{domain_name}: empty plan");
    assert_valid(&domain, &problem, plan, domain_name);
    let stats = &report.stats;
    assert!(stats.ground_actions > 0, "{domain_name}: {stats:?}");
    assert!(stats.facts > 0, "{domain_name}: {stats:?}");
    assert!(
        stats.expanded > 0 && stats.generated >= stats.expanded,
        "{domain_name}: {stats:?}"
    );
    assert!(stats.total_s >= stats.ground_s, "{domain_name}: {stats:?}");
}

#[test]
fn strips_blocks() {
    solve_and_validate("blocks");
}

#[test]
fn strips_logistics() {
    solve_and_validate("logistics00");
}

#[test]
fn strips_gripper() {
    solve_and_validate("gripper");
}

#[test]
fn action_costs_elevators() {
    solve_and_validate("elevators-sat08-strips");
}

#[test]
fn action_costs_woodworking() {
    solve_and_validate("woodworking-sat08-strips");
}

#[test]
fn adl_airport() {
    solve_and_validate("airport-adl");
}

#[test]
fn adl_miconic_fulladl() {
    solve_and_validate("miconic-fulladl");
}

#[test]
fn adl_with_costs_openstacks() {
    solve_and_validate("openstacks-sat08-adl");
}

#[test]
fn derived_predicates_psr() {
    solve_and_validate("psr-small");
}

#[test]
fn derived_predicates_philosophers() {
    solve_and_validate("philosophers");
}

/// An optimal configuration returns the known optimal cost: the smallest blocks task
/// has an optimal plan of 10 steps.
#[test]
fn optimal_search_string_matches_known_optimum() {
    let Some((domain_file, problem_file)) = first_task("blocks") else {
        return;
    };
    let Some(fd) = fast_downward() else {
        return;
    };
    let (domain, problem) = load(&domain_file, &problem_file);
    let fd = fd.search("astar(lmcut())");
    let report = fd.solve(&domain, &problem, &Budget::unlimited()).unwrap();
    let plan = solved(&report, "blocks astar");
    assert_valid(&domain, &problem, plan, "blocks astar");
    assert_eq!(plan.cost, 10);
}

/// The shipped warehouse plans are optimal: Fast Downward's A* with LM-cut finds plans
/// of the same costs, and they validate.
#[test]
fn warehouse_plans_cost_what_fast_downward_finds_optimal() {
    let Some(fd) = fast_downward() else {
        return;
    };
    let fd = fd.search("astar(lmcut())");
    let dir = common::domain_file("warehouse");
    for (name, cost) in [("p01", 10), ("p02", 23), ("p03", 20)] {
        let (domain, problem) = load(&dir.join("domain.pddl"), &dir.join(format!("{name}.pddl")));
        let report = fd
            .solve(&domain, &problem, &Budget::unlimited())
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let plan = solved(&report, name);
        assert_eq!(plan.cost, cost, "{name}");
        assert_valid(&domain, &problem, plan, name);
    }
}
