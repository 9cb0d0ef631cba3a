//! Case 2: costs an integer search cannot represent exactly are refused (exit 3),
//! never rounded, saturated or wrapped into a wrong answer.

use crate::hostile::support::{data, real_fast_downward, secs, Sandbox};

const SEARCHES: [&str; 6] = [
    "lazy_greedy([ff()], preferred=[ff()])",
    "astar(lmcut())",
    "astar(hmax())",
    "eager_greedy([add()])",
    "astar(blind())",
    "lama-first",
];

fn each_search(problem: &str, expect_in_stderr: &str) {
    let s = Sandbox::new();
    let (d, p) = (data("roads_domain.pddl"), data(problem));
    for search in SEARCHES {
        s.run(&["solve", &d, &p, "--search", search], secs(60))
            .assert_code(3)
            .assert_stderr(&["roads_domain.pddl", problem, expect_in_stderr]);
    }
    s.assert_clean(&[]);
}

#[test]
fn case_02_a_cost_beyond_the_integer_range_is_refused_not_unsolvable() {
    // Was "proven unsolvable" (exit 10) for most searches and `cost = 0` for blind.
    each_search(
        "roads_huge.pddl",
        "action cost of `(drive m g)`: 100000000000000000000 is larger",
    );
}

#[test]
fn case_02_costs_whose_sum_overflows_are_refused_not_wrapped() {
    // Was `cost = 1553255926290448384`.
    each_search("roads_wrap.pddl", "is larger than the largest supported");
}

#[test]
fn case_02_fractional_costs_are_refused_not_rounded() {
    // astar(lmcut()) returned the 1.2 plan as `cost = 0`.
    each_search("roads_fraction.pddl", "0.4 is not a whole number");
}

#[test]
fn case_02_the_validator_still_reads_large_costs_exactly() {
    let s = Sandbox::new();
    let (d, p) = (data("roads_domain.pddl"), data("roads_huge.pddl"));
    let run = s.run(&["validate", &d, &p, &data("roads_huge.plan")], secs(30));
    run.assert_code(0);
    assert_eq!(run.stdout, "valid, cost 100000000000000000000\n");
    s.assert_clean(&[]);
}

#[test]
fn case_02_fast_downward_refuses_the_same_costs() {
    let Some(fd) = real_fast_downward() else {
        return;
    };
    let s = Sandbox::new().env("FAST_DOWNWARD", fd);
    let d = data("roads_domain.pddl");
    for p in ["roads_huge.pddl", "roads_wrap.pddl", "roads_fraction.pddl"] {
        s.run(
            &["solve", &d, &data(p), "--solver", "fast-downward"],
            secs(60),
        )
        .assert_code(3)
        .assert_stderr(&[p, "cost (len"]);
    }
    let run = s.run(
        &[
            "solve",
            &d,
            &data("roads_ok.pddl"),
            "--solver",
            "fast-downward",
            "--search",
            "astar(lmcut())",
        ],
        secs(60),
    );
    run.assert_code(0);
    assert!(run.stdout.ends_with("; cost = 5\n"), "{}", run.stdout);
    s.assert_clean(&[]);
}
