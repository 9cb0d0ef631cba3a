//! The validator on IPC tasks and ALFRED's PDDL from `../shared/benchmarks`: every task
//! compiles; Fast Downward's plans (saved in `tests/data/validate/fd/`) are valid with the
//! cost Fast Downward reported; hand-written plans and broken ones get the right verdict.

use crate::common;

use std::path::Path;

use roblm::pddl::{parse_domain_file, parse_plan, parse_plan_file, parse_problem_file, Plan};
use roblm::validate::{Report, Validator};

fn validator(dir: &Path, domain: &str, problem: &str) -> Validator {
    let d = parse_domain_file(dir.join(domain)).unwrap();
    let p = parse_problem_file(dir.join(problem)).unwrap();
    Validator::new(&d, &p).unwrap_or_else(|e| panic!("{problem}: {e}"))
}

fn ipc(domain: &str, problem: &str) -> Option<Validator> {
    let dir = common::shared_dir()?.join("benchmarks/ipc");
    Some(validator(&dir, domain, problem))
}

fn plan(text: &str) -> Plan {
    parse_plan(text, "plan").unwrap()
}

#[test]
fn every_task_compiles() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let dir = shared.join("benchmarks/ipc");
    let tasks = std::fs::read_to_string(dir.join("tasks.tsv")).unwrap();
    let mut n = 0;
    for line in tasks.lines().skip(1) {
        let cols: Vec<&str> = line.split('\t').collect();
        let v = validator(&dir, cols[1], cols[2]);
        // The goal is not already true in the initial state of any of them.
        let world = v.world();
        assert!(
            world.unmet(world.initial_state(), world.goal()).is_some(),
            "{}",
            cols[2]
        );
        n += 1;
    }
    assert_eq!(n, 208);
    let alfred = shared.join("benchmarks/alfred");
    validator(&alfred, "PutTask_domain.pddl", "problem_0_0.pddl");
}

#[test]
fn fast_downward_plans_are_valid_with_its_costs() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let dir = shared.join("benchmarks/ipc");
    let fd = common::data("validate/fd");
    let rows = std::fs::read_to_string(fd.join("plans.tsv")).unwrap();
    let mut n = 0;
    for line in rows.lines().skip(1) {
        let cols: Vec<&str> = line.split('\t').collect();
        let (file, domain, problem) = (cols[0], cols[1], cols[2]);
        let cost: f64 = cols[3].parse().unwrap();
        let v = validator(&dir, domain, problem);
        let mut plan = parse_plan_file(fd.join(file)).unwrap();
        let report = v.validate(&plan);
        assert_eq!(report.cost(), Some(cost), "{file}: {report}");
        // Without its last step the plan misses the goal.
        plan.steps.pop();
        let report = v.validate(&plan);
        assert!(
            matches!(report, Report::GoalNotReached { .. }),
            "{file} truncated: {report}"
        );
        n += 1;
    }
    assert_eq!(n, 26, "one plan per IPC domain");
}

#[test]
fn blocks_by_hand() {
    let Some(v) = ipc("blocks/domain.pddl", "blocks/probBLOCKS-4-1.pddl") else {
        return;
    };
    // B on C on A on D; goal D on C on A on B.
    let good = "(unstack b c)\n(put-down b)\n(unstack c a)\n(put-down c)\n(unstack a d)\n\
                (stack a b)\n(pick-up c)\n(stack c a)\n(pick-up d)\n(stack d c)\n";
    assert_eq!(v.validate(&plan(good)).to_string(), "valid, cost 10");
    let bad = "(unstack b c)\n(unstack c a)\n";
    assert_eq!(
        v.validate(&plan(bad)).to_string(),
        "invalid: step 2 (unstack c a): precondition (handempty) is false"
    );
    let bad = "(unstack b c)\n(put-down b)\n(unstack c a)\n(stack c b)\n";
    assert_eq!(
        v.validate(&plan(bad)).to_string(),
        "invalid: goal not reached: (on D C) is false"
    );
}

#[test]
fn gripper_by_hand() {
    let Some(v) = ipc("gripper/domain.pddl", "gripper/prob01.pddl") else {
        return;
    };
    let mut good = String::new();
    for (a, b) in [("ball1", "ball2"), ("ball3", "ball4")] {
        good += &format!(
            "(pick {a} rooma left)\n(pick {b} rooma right)\n(move rooma roomb)\n\
             (drop {a} roomb left)\n(drop {b} roomb right)\n(move roomb rooma)\n"
        );
    }
    // Eleven steps suffice; the last move back is one too many but harmless.
    assert_eq!(v.validate(&plan(&good)).to_string(), "valid, cost 12");
    // Untyped STRIPS: the type is a precondition.
    assert_eq!(
        v.validate(&plan("(move rooma ball1)\n")).to_string(),
        "invalid: step 1 (move rooma ball1): precondition (room ball1) is false"
    );
}

#[test]
fn psr_by_hand() {
    let Some(v) = ipc(
        "psr-small/p01-domain.pddl",
        "psr-small/p01-s2-n1-l2-f50.pddl",
    ) else {
        return;
    };
    let good = "(wait_cb1)\n(wait_cb1-condeff0-yes)\n(wait_cb1-endof-condeffs)\n(open-sd1)\n\
                (close_cb1)\n(wait_cb1)\n(wait_cb1-condeff0-no-0)\n(wait_cb1-endof-condeffs)\n";
    assert_eq!(v.validate(&plan(good)).to_string(), "valid, cost 8");
    // Without opening SD1 the breaker's second wait takes the other branch.
    let bad = "(wait_cb1)\n(wait_cb1-condeff0-yes)\n(wait_cb1-endof-condeffs)\n\
               (close_cb1)\n(wait_cb1)\n(wait_cb1-condeff0-no-0)\n";
    assert_eq!(
        v.validate(&plan(bad)).to_string(),
        "invalid: step 6 (wait_cb1-condeff0-no-0): precondition (NOT-CLOSED-SD1) is false"
    );
}

#[test]
fn miconic_fulladl_by_hand() {
    let Some(v) = ipc("miconic-fulladl/domain.pddl", "miconic-fulladl/f1-0.pddl") else {
        return;
    };
    // The passenger boards at f1 and is served at f0: both by conditional effects.
    let good = "(up f0 f1)\n(stop f1)\n(down f1 f0)\n(stop f0)\n";
    assert_eq!(v.validate(&plan(good)).to_string(), "valid, cost 4");
    // Stopping at f0 first serves nobody: the goal's `forall` names who is not served.
    assert_eq!(
        v.validate(&plan("(stop f0)\n(up f0 f1)\n")).to_string(),
        "invalid: goal not reached: (served p0) is false"
    );
    // At f1 the passenger is only boarded in that step, not yet served.
    let world = v.world();
    let s = world
        .run(world.initial_state(), &plan("(up f0 f1)\n(stop f1)\n"))
        .unwrap();
    let boarded = roblm::pddl::parse_problem(
        "(define (problem q) (:domain miconic) (:goal (and (boarded p0) (not (served p0)))))",
        "q",
    )
    .unwrap()
    .goal;
    assert!(world.check(&s, &boarded).unwrap());
    assert_eq!(
        v.validate(&plan("(down f0 f1)\n")).to_string(),
        "invalid: step 1 (down f0 f1): precondition (above f1 f0) is false"
    );
}

#[test]
fn transport_costs_by_hand() {
    let Some(v) = ipc(
        "transport-sat08-strips/domain.pddl",
        "transport-sat08-strips/p01.pddl",
    ) else {
        return;
    };
    let good = "(pick-up truck-1 city-loc-4 package-1 capacity-1 capacity-2)\n\
                (pick-up truck-1 city-loc-4 package-2 capacity-0 capacity-1)\n\
                (drive truck-1 city-loc-4 city-loc-5)\n\
                (drop truck-1 city-loc-5 package-1 capacity-0 capacity-1)\n\
                (drive truck-1 city-loc-5 city-loc-2)\n\
                (drop truck-1 city-loc-2 package-2 capacity-1 capacity-2)\n";
    // 1 + 1 + 32 + 1 + 18 + 1.
    assert_eq!(v.validate(&plan(good)).to_string(), "valid, cost 54");
    let bad = "(drive truck-1 city-loc-4 city-loc-2)\n";
    assert_eq!(
        v.validate(&plan(bad)).to_string(),
        "invalid: step 1 (drive truck-1 city-loc-4 city-loc-2): \
         precondition (road city-loc-4 city-loc-2) is false"
    );
}

#[test]
fn alfred_put_task_by_hand() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let v = validator(
        &shared.join("benchmarks/alfred"),
        "PutTask_domain.pddl",
        "problem_0_0.pddl",
    );
    let good = parse_plan_file(common::data("validate/alfred_put_egg.plan")).unwrap();
    // Two walks of distance 22, four unit-cost actions.
    assert_eq!(v.validate(&good).to_string(), "valid, cost 48");

    // Leaving the microwave open breaks the goal's `forall`.
    let mut open = good.clone();
    open.steps.pop();
    let report = v.validate(&open).to_string();
    assert!(
        report.starts_with("invalid: goal not reached: (not (opened Microwave__minus_0_dot_94"),
        "{report}"
    );
    // Putting the egg in without opening: the `or` of the precondition is false.
    let mut closed = good.clone();
    closed.steps.remove(3);
    let Report::Invalid { step, reason, .. } = v.validate(&closed) else {
        panic!("accepted a closed microwave");
    };
    assert_eq!(step, 4);
    assert!(
        reason
            .to_string()
            .starts_with("precondition (or (not (openable Microwave"),
        "{reason}"
    );
    // Opening a second receptacle while one is open.
    let mut two = good.clone();
    two.steps.insert(4, two.steps[3].clone());
    let Report::Invalid { step, reason, .. } = v.validate(&two) else {
        panic!("opened twice");
    };
    assert_eq!(step, 5);
    assert!(
        reason
            .to_string()
            .starts_with("precondition (not (opened Microwave"),
        "{reason}"
    );
}
