//! Case 1: grounding and quantifier expansion hold the solve's time and memory budget.

use crate::hostile::support::{data, real_fast_downward, secs, Sandbox};

fn solve(s: &Sandbox, domain: &str, problem: &str, extra: &[&str]) -> crate::hostile::support::Run {
    let mut args = vec!["solve", domain, problem];
    args.extend_from_slice(extra);
    s.run(&args, secs(120))
}

#[test]
fn case_01_wide_action_grounding_stops_at_the_time_limit() {
    let s = Sandbox::new();
    let (d, p) = (data("wide_domain.pddl"), data("wide_problem.pddl"));
    solve(&s, &d, &p, &["--time-limit", "2"])
        .assert_code(12)
        .assert_stderr(&["time-limit"])
        .assert_within(secs(2));
    s.assert_clean(&[]);
}

#[test]
fn case_01_wide_action_grounding_stops_at_the_memory_limit() {
    let s = Sandbox::new();
    let (d, p) = (data("wide_domain.pddl"), data("wide_problem.pddl"));
    let run = solve(&s, &d, &p, &["--memory-limit", "200"]);
    run.assert_code(12).assert_stderr(&["memory-limit"]);
    // The estimate stops grounding before what the process holds reaches the stated
    // memory (above the binary's own footprint: with feature `lm`, libtorch's).
    assert!(
        run.grown_bytes() <= 200 << 20,
        "peak {} MB over the 200 MB limit",
        run.grown_bytes() >> 20
    );
    s.assert_clean(&[]);
}

#[test]
fn case_01_joined_parameters_grounding_stops_at_the_time_limit() {
    let s = Sandbox::new();
    let (d, p) = (data("five_domain.pddl"), data("five_problem.pddl"));
    solve(&s, &d, &p, &["--time-limit", "2"])
        .assert_code(12)
        .assert_within(secs(2));
    s.assert_clean(&[]);
}

#[test]
fn case_01_nested_quantifiers_stop_at_the_time_limit() {
    let s = Sandbox::new();
    let (d, p) = (data("nested_domain.pddl"), data("nested_problem.pddl"));
    solve(&s, &d, &p, &["--time-limit", "2"])
        .assert_code(12)
        .assert_within(secs(2));
    solve(&s, &d, &p, &["--time-limit", "2", "--memory-limit", "100"])
        .assert_code(12)
        .assert_within(secs(2));
    s.assert_clean(&[]);
}

#[test]
fn case_01_nested_quantifiers_are_refused_by_the_validator() {
    let s = Sandbox::new();
    let (d, p) = (data("nested_domain.pddl"), data("nested_problem.pddl"));
    let run = s.run(&["validate", &d, &p, &data("nested.plan")], secs(60));
    run.assert_code(3)
        .assert_stderr(&["nested_domain.pddl:4:966", "cases"]);
    assert!(
        run.grown_bytes() < 100 << 20,
        "{} MB",
        run.grown_bytes() >> 20
    );
    s.assert_clean(&[]);
}

#[test]
fn case_01_fast_downward_holds_the_time_limit_on_the_wide_action() {
    let Some(fd) = real_fast_downward() else {
        return;
    };
    let s = Sandbox::new().env("FAST_DOWNWARD", fd);
    let (d, p) = (data("wide_domain.pddl"), data("wide_problem.pddl"));
    solve(
        &s,
        &d,
        &p,
        &["--solver", "fast-downward", "--time-limit", "3"],
    )
    .assert_code(12)
    .assert_within(secs(3));
    s.assert_clean(&[]);
}

#[test]
fn case_01_a_solvable_task_still_solves_within_its_budget() {
    let s = Sandbox::new();
    let (d, p) = (data("roads_domain.pddl"), data("roads_ok.pddl"));
    let run = solve(
        &s,
        &d,
        &p,
        &[
            "--search",
            "astar(lmcut())",
            "--time-limit",
            "5",
            "--memory-limit",
            "50",
        ],
    );
    run.assert_code(0);
    assert!(run.stdout.ends_with("; cost = 5\n"), "{}", run.stdout);
    s.assert_clean(&[]);
}
