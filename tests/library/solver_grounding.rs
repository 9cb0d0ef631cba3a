//! Grounding on small tasks written here: quantifiers, conditional effects, stratified
//! derived predicates with negation, disjunctive and existential goals, static pruning,
//! chained states.

use roblm::pddl::{parse_domain, parse_problem};
use roblm::search::{solve, Budget, Outcome, SearchConfig};
use roblm::task::{Error, Task};

const LAMPS: &str = "
(define (domain lamps)
  (:requirements :adl :derived-predicates)
  (:types lamp room)
  (:predicates (on ?l - lamp) (in ?l - lamp ?r - room) (lit ?r - room) (dark ?r - room)
               (wired ?l - lamp) (broken ?l - lamp))
  (:derived (lit ?r - room) (exists (?l - lamp) (and (in ?l ?r) (on ?l))))
  (:derived (dark ?r - room) (not (lit ?r)))
  (:action toggle
    :parameters (?l - lamp)
    :precondition (and (wired ?l) (not (broken ?l)))
    :effect (and (when (on ?l) (not (on ?l))) (when (not (on ?l)) (on ?l))))
  (:action switch-room-off
    :parameters (?r - room)
    :precondition (lit ?r)
    :effect (forall (?l - lamp) (when (in ?l ?r) (not (on ?l))))))";

fn problem(goal: &str) -> String {
    format!(
        "(define (problem p) (:domain lamps)
           (:objects a b c - lamp kitchen hall - room)
           (:init (in a kitchen) (in b kitchen) (in c hall) (wired a) (wired b) (broken c) (on c))
           (:goal {goal}))"
    )
}

fn ground(goal: &str) -> Task {
    let d = parse_domain(LAMPS, "lamps.pddl").expect("domain");
    let p = parse_problem(&problem(goal), "p.pddl").expect("problem");
    Task::ground(&d, &p).expect("grounds")
}

fn plan_len(task: &Task, spec: &str) -> Option<usize> {
    let config = SearchConfig::parse(spec).expect("spec");
    let r = solve(task, &config, &Budget::unlimited()).expect("solves");
    match r.outcome {
        Outcome::Solved(p) => {
            let end = task.simulate(&p.steps).expect("applies");
            assert!(task.is_goal(end.words()));
            Some(p.steps.len())
        }
        Outcome::Unsolvable => None,
        other => panic!("{other:?}"),
    }
}

#[test]
fn static_preconditions_prune_operators() {
    let task = ground("(lit kitchen)");
    // toggle a, toggle b (c is broken: pruned statically), switch-room-off for each room
    // that can be lit.
    let names: Vec<String> = (0..task.operators().len())
        .map(|i| task.op_name(roblm::task::OpId(i as u32)))
        .collect();
    assert!(names.contains(&"(toggle a)".to_string()), "{names:?}");
    assert!(!names.iter().any(|n| n == "(toggle c)"), "{names:?}");
    assert!(task.has_axioms());
    assert!(task.has_conditional_effects());
}

#[test]
fn derived_goals_with_negation_are_solved() {
    assert_eq!(plan_len(&ground("(lit kitchen)"), "lama-first"), Some(1));
    // The hall lamp is on and broken: the hall is lit until the room switch is used.
    assert_eq!(plan_len(&ground("(dark hall)"), "astar(blind())"), Some(1));
    assert_eq!(
        plan_len(&ground("(and (lit kitchen) (dark hall))"), "astar(hmax())"),
        Some(2)
    );
}

#[test]
fn disjunctive_and_existential_goals_become_helper_facts() {
    let t = ground("(exists (?l - lamp) (and (on ?l) (in ?l kitchen)))");
    assert_eq!(t.goal().len(), 1);
    assert_eq!(plan_len(&t, "eager_greedy([add()])"), Some(1));
    let t = ground("(or (on a) (forall (?l - lamp) (not (on ?l))))");
    assert_eq!(plan_len(&t, "astar(blind())"), Some(1));
    // Both kitchen lamps on, the hall lamp off.
    let t = ground("(and (on a) (on b) (not (on c)))");
    assert_eq!(plan_len(&t, "astar(hmax())"), Some(3));
}

#[test]
fn impossible_goals_are_unsolvable() {
    // c is broken and can be switched off, but never on again once off.
    let t = ground("(and (not (on c)) (on c))");
    assert_eq!(plan_len(&t, "lama-first"), None);
    let t = ground("(wired c)");
    assert_eq!(plan_len(&t, "lama-first"), None);
}

#[test]
fn goal_views_and_chained_states() {
    let task = ground("(lit kitchen)");
    let d = parse_domain(LAMPS, "lamps.pddl").expect("domain");
    let p = parse_problem(&problem("(and (on a) (on b))"), "p.pddl").expect("problem");
    let view = task.with_goal(&p.goal).expect("view");
    assert_eq!(view.operators().len(), task.operators().len());
    assert_eq!(plan_len(&view, "astar(hmax())"), Some(2));

    // Start from "a on, c off" given as atoms (static atoms may be included).
    let start = task
        .state_from_atoms([("on", vec!["a"]), ("in", vec!["a", "kitchen"])])
        .expect("state");
    let from = view.with_initial_state(start);
    assert_eq!(plan_len(&from, "astar(hmax())"), Some(1));

    assert!(matches!(
        task.state_from_atoms([("in", vec!["c", "kitchen"])]),
        Err(Error::StaticMismatch(_))
    ));
    assert!(matches!(
        task.state_from_atoms([("nope", vec!["a"])]),
        Err(Error::InvalidTask(_))
    ));
    let _ = d;
}

#[test]
fn unreachable_atoms_are_reported() {
    // `on c` is deleted only: a state with it is fine; `wired c` is static.
    let d = parse_domain(LAMPS, "lamps.pddl").expect("domain");
    let p =
        parse_problem(&problem("(lit kitchen)").replace("(on c)", ""), "p.pddl").expect("problem");
    let task = Task::ground(&d, &p).expect("grounds");
    assert!(matches!(
        task.state_from_atoms([("on", vec!["c"])]),
        Err(Error::UnreachableAtom(_))
    ));
}
