//! Goals refuted by mutex groups are unreachable, and the refutation finds what it should.
//!
//! Random small tasks over a few nullary facts, with negative preconditions, negative
//! goal literals and conditional effects: whenever
//! [`Task::goal_proven_unreachable`](roblm::task::Task::goal_proven_unreachable) says
//! so, a breadth-first search over the explicit state space must find no goal state
//! (soundness). Hand-written tasks check that it refutes the goals it is for (one hand
//! holding two things, a gripper carrying two balls, an object held while on a table)
//! and that the native solver then answers unsolvable without expanding a state.

use proptest::prelude::*;
use proptest::prop_assert;
use roblm::search::{Budget, Outcome, SearchConfig};
use roblm::solver::native::NativeSolver;
use roblm::task::Task;
use roblm::SymbolicSolver;

#[derive(Debug, Clone)]
struct Action {
    pre: u8,
    pre_not: u8,
    add: u8,
    del: u8,
    /// When fact `.0` holds before, fact `.1` is added (`.2`) or deleted.
    when: Option<(usize, usize, bool)>,
}

#[derive(Debug, Clone)]
struct Spec {
    facts: usize,
    init: u8,
    goal: u8,
    goal_not: u8,
    actions: Vec<Action>,
}

fn spec() -> impl Strategy<Value = Spec> {
    (2usize..=5).prop_flat_map(|facts| {
        let mask = (1u8 << facts) - 1;
        let when = proptest::option::of((0..facts, 0..facts, any::<bool>()));
        // Half the actions move a token: they delete what they require (the shape of
        // the facts mutex groups are made of).
        let action = (0..=mask, 0..=mask, 0..=mask, 0..=mask, when, any::<bool>()).prop_map(
            |(pre, pre_not, add, del, when, moves)| Action {
                pre,
                pre_not: pre_not & !pre,
                add,
                del: if moves { pre & !add } else { del & !add },
                when,
            },
        );
        (
            Just(facts),
            0..=mask,
            1..=mask,
            0..=mask,
            proptest::collection::vec(action, 1..=6),
        )
            .prop_map(|(facts, init, goal, goal_not, actions)| Spec {
                facts,
                init,
                goal,
                goal_not: goal_not & !goal,
                actions,
            })
    })
}

fn literals(mask: u8, facts: usize, negated: bool) -> String {
    (0..facts)
        .filter(|i| mask & (1 << i) != 0)
        .map(|i| {
            if negated {
                format!("(not (f{i})) ")
            } else {
                format!("(f{i}) ")
            }
        })
        .collect()
}

fn task(spec: &Spec) -> Task {
    let n = spec.facts;
    let preds: String = (0..n).map(|i| format!("(f{i}) ")).collect();
    let mut domain = format!(
        "(define (domain rnd) (:requirements :negative-preconditions :conditional-effects) (:predicates {preds})\n"
    );
    for (k, a) in spec.actions.iter().enumerate() {
        let when = match a.when {
            Some((c, f, true)) => format!("(when (f{c}) (f{f}))"),
            Some((c, f, false)) => format!("(when (f{c}) (not (f{f})))"),
            None => String::new(),
        };
        domain.push_str(&format!(
            " (:action a{k} :precondition (and {}{}) :effect (and {}{}{when}))\n",
            literals(a.pre, n, false),
            literals(a.pre_not, n, true),
            literals(a.add, n, false),
            literals(a.del, n, true),
        ));
    }
    domain.push(')');
    let problem = format!(
        "(define (problem rnd-1) (:domain rnd) (:init {}) (:goal (and {}{})))",
        literals(spec.init, n, false),
        literals(spec.goal, n, false),
        literals(spec.goal_not, n, true),
    );
    let d = roblm::pddl::parse_domain(&domain, "rnd.pddl").expect("the domain parses");
    let p = roblm::pddl::parse_problem(&problem, "rnd-1.pddl").expect("the problem parses");
    Task::ground(&d, &p).expect("the task grounds")
}

/// Whether a goal state is reachable, by breadth-first search over bit masks, with
/// PDDL's semantics: conditions read before the action, deletes before adds.
fn reachable(spec: &Spec) -> bool {
    let mut seen = vec![false; 1 << spec.facts];
    let mut queue = vec![spec.init];
    seen[spec.init as usize] = true;
    while let Some(s) = queue.pop() {
        if s & spec.goal == spec.goal && s & spec.goal_not == 0 {
            return true;
        }
        for a in &spec.actions {
            if s & a.pre != a.pre || s & a.pre_not != 0 {
                continue;
            }
            let (mut add, mut del) = (a.add, a.del);
            if let Some((c, f, adds)) = a.when {
                if s & (1 << c) != 0 {
                    if adds {
                        add |= 1 << f;
                    } else {
                        del |= 1 << f;
                    }
                }
            }
            let t = (s & !del) | add;
            if !seen[t as usize] {
                seen[t as usize] = true;
                queue.push(t);
            }
        }
    }
    false
}

/// Random tasks from a fixed seed, so the count of refutations is the same every run.
const CASES: u32 = 2000;

#[test]
fn a_refuted_goal_is_unreachable() {
    use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
    let config = Config {
        cases: CASES,
        ..Config::default()
    };
    let mut runner =
        TestRunner::new_with_rng(config, TestRng::deterministic_rng(RngAlgorithm::ChaCha));
    let refuted = std::cell::Cell::new(0u32);
    let result = runner.run(&spec(), |spec| {
        if task(&spec).goal_proven_unreachable() {
            refuted.set(refuted.get() + 1);
            prop_assert!(!reachable(&spec), "refuted, yet a goal state is reachable");
        }
        Ok(())
    });
    if let Err(e) = result {
        panic!("{e}");
    }
    // Not vacuous: a fair share of the random goals is refuted (every one checked above).
    assert!(
        refuted.get() >= CASES / 20,
        "only {} of {CASES} goals refuted",
        refuted.get()
    );
    eprintln!("{} of {CASES} random goals refuted", refuted.get());
}

fn ground(domain: &str, problem: &str) -> (roblm::pddl::Domain, roblm::pddl::Problem, Task) {
    let d = roblm::pddl::parse_domain(domain, "d.pddl").expect("the domain parses");
    let p = roblm::pddl::parse_problem(problem, "p.pddl").expect("the problem parses");
    let t = Task::ground(&d, &p).expect("the task grounds");
    (d, p, t)
}

/// The text of a domain shipped in `domains/`.
fn shipped_domain(name: &str) -> String {
    let path = format!("{}/domains/{name}/domain.pddl", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// The solver's answer and expansions.
fn solved(d: &roblm::pddl::Domain, p: &roblm::pddl::Problem) -> (Outcome, u64) {
    let solver = NativeSolver::new(SearchConfig::parse("lazy_greedy([ff()])").expect("a search"));
    let r = solver
        .solve(d, p, &Budget::unlimited().with_expansions(100_000))
        .expect("the solver runs");
    (r.outcome, r.stats.expanded)
}

/// Each goal of `refuted` is refuted and answered unsolvable without an expansion; each
/// of `solvable` is not refuted and is solved.
fn assert_answers(
    domain: &str,
    problem: impl Fn(&str) -> String,
    refuted: &[&str],
    solvable: &[&str],
) {
    for goal in refuted {
        let (d, p, t) = ground(domain, &problem(goal));
        assert!(t.goal_proven_unreachable(), "{goal}");
        assert_eq!(solved(&d, &p), (Outcome::Unsolvable, 0), "{goal}");
    }
    for goal in solvable {
        let (d, p, t) = ground(domain, &problem(goal));
        assert!(!t.goal_proven_unreachable(), "{goal}");
        assert!(matches!(solved(&d, &p).0, Outcome::Solved(_)), "{goal}");
    }
}

/// A gripper problem: two rooms, two balls in the first, two free hands.
fn gripper_problem(goal: &str) -> String {
    format!(
        "(define (problem g) (:domain gripper)
           (:objects rooma roomb - room ball1 ball2 - ball left right - gripper)
           (:init (at-robot rooma) (at ball1 rooma) (at ball2 rooma)
                  (free left) (free right))
           (:goal {goal}))"
    )
}

#[test]
fn a_gripper_carrying_two_balls_in_one_hand_is_refuted_before_any_search() {
    let domain = shipped_domain("gripper");
    assert_answers(
        &domain,
        gripper_problem,
        &[
            "(and (carry ball1 left) (carry ball2 left))",
            // The robot is in one room; a ball is in a room or carried.
            "(and (at-robot rooma) (at-robot roomb))",
            "(and (carry ball1 left) (at ball1 roomb))",
        ],
        &[
            "(and (carry ball1 left) (carry ball2 right))",
            "(and (at ball1 roomb) (at ball2 roomb))",
        ],
    );
}

#[test]
fn an_object_held_while_in_a_receptacle_is_refuted_in_the_household_domain() {
    let domain = shipped_domain("household");
    let problem = |goal: &str| {
        format!(
            "(define (problem h) (:domain put_task)
               (:objects robot - agent here there - location bowl pen mug - object
                         table shelf - receptacle BowlType PenType MugType - otype)
               (:init (atLocation robot here) (receptacleAtLocation table here)
                      (receptacleAtLocation shelf there)
                      (objectAtLocation bowl here) (inReceptacle bowl table)
                      (objectAtLocation pen here) (inReceptacle pen table)
                      (objectAtLocation mug there) (inReceptacle mug shelf)
                      (objectType bowl BowlType) (objectType pen PenType)
                      (objectType mug MugType)
                      (= (distance here there) 1) (= (distance there here) 1)
                      (= (distance here here) 0) (= (distance there there) 0)
                      (= (totalCost) 0))
               (:goal {goal}))"
        )
    };
    assert_answers(
        &domain,
        problem,
        &[
            "(and (holds robot bowl) (inReceptacle bowl table))",
            "(and (holds robot bowl) (inReceptacle bowl shelf))",
            "(and (holds robot pen) (holds robot mug))",
        ],
        &[
            "(holds robot mug)",
            "(and (inReceptacle bowl shelf) (inReceptacle pen shelf))",
        ],
    );
}

/// The refutation reads the solve's budget: its index is charged to the memory the
/// first time it is built (a budget too small for it stops the proof), never twice.
#[test]
fn the_refutation_is_charged_to_the_budget() {
    let domain = shipped_domain("gripper");
    let problem = gripper_problem("(and (carry ball1 left) (carry ball2 left))");
    let (_, _, t) = ground(&domain, &problem);
    let tiny = Budget::unlimited().with_memory_bytes(8);
    let meter = roblm::budget::Meter::new(&tiny);
    assert_eq!(
        t.goal_proven_unreachable_within(&meter),
        Err(roblm::search::Stop::Limit(roblm::search::Limit::Memory))
    );
    // Once built, the index costs the next proof nothing.
    assert!(t.goal_proven_unreachable());
    let meter = roblm::budget::Meter::new(&tiny);
    assert_eq!(t.goal_proven_unreachable_within(&meter), Ok(true));
    assert_eq!(meter.used_bytes(), 0);
}
