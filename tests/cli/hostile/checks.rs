//! Case 7: `solve` runs the checks `check` runs, with either solver, so nothing `check`
//! refuses is solved.

use crate::hostile::support::{data, real_fast_downward, secs, Sandbox};

#[test]
fn case_07_an_action_declared_twice_is_refused_by_solve() {
    let s = Sandbox::new();
    let (d, p) = (data("twice_action_domain.pddl"), data("twice_problem.pddl"));
    let want = [
        "twice_action_domain.pddl:4:2",
        "action `pickup` is declared twice",
    ];
    s.run(&["check", &d, &p], secs(30))
        .assert_code(2)
        .assert_stderr(&want);
    s.run(&["solve", &d, &p], secs(30))
        .assert_code(2)
        .assert_stderr(&want);
    // Fast Downward is never asked: the same refusal, with or without the planner.
    let s = s.env("FAST_DOWNWARD", "/nonexistent/fast-downward.py");
    s.run(&["solve", &d, &p, "--solver", "fast-downward"], secs(30))
        .assert_code(2)
        .assert_stderr(&want);
    s.assert_clean(&[]);
}

#[test]
fn case_07_a_predicate_declared_twice_is_refused_by_solve() {
    let s = Sandbox::new();
    let (d, p) = (
        data("twice_predicate_domain.pddl"),
        data("twice_problem.pddl"),
    );
    let check = s.run(&["check", &d, &p], secs(30));
    check
        .assert_code(2)
        .assert_stderr(&["twice_predicate_domain.pddl:"]);
    let solve = s.run(&["solve", &d, &p], secs(30));
    solve.assert_code(2);
    assert_eq!(solve.stderr, check.stderr);
    s.assert_clean(&[]);
}

#[test]
fn case_07_real_planner_gets_no_task_check_refuses() {
    let Some(fd) = real_fast_downward() else {
        return;
    };
    let s = Sandbox::new().env("FAST_DOWNWARD", fd);
    let (d, p) = (data("twice_action_domain.pddl"), data("twice_problem.pddl"));
    s.run(&["solve", &d, &p, "--solver", "fast-downward"], secs(60))
        .assert_code(2)
        .assert_stderr(&["declared twice"]);
    s.assert_clean(&[]);
}

#[test]
fn case_07_check_refuses_what_grounding_refuses_an_effect_on_a_derived_predicate() {
    let s = Sandbox::new();
    std::fs::write(
        s.path("derived.pddl"),
        "(define (domain der) (:requirements :derived-predicates)\n (:predicates (p) (q))\n (:derived (q) (p))\n (:action a :effect (q)))\n",
    )
    .unwrap();
    std::fs::write(
        s.path("derived_p.pddl"),
        "(define (problem der1) (:domain der) (:init (q)) (:goal (q)))\n",
    )
    .unwrap();
    let want = ["derived.pddl:4:21", "derived predicate `q` cannot be set"];
    for command in ["check", "solve"] {
        s.run(&[command, "derived.pddl", "derived_p.pddl"], secs(30))
            .assert_code(2)
            .assert_stderr(&want);
    }
    s.assert_clean(&["derived.pddl", "derived_p.pddl"]);
}
