//! Optimal searches are optimal for the costs a task states, or refuse them.
//!
//! Random small tasks over a few propositions, each action with its own stated cost:
//! whole numbers (0 to 20), fractions (0.4, 2.5) and numbers beyond the largest action
//! cost (5e9). A* with LM-cut and A* with the blind heuristic must either both return a
//! plan whose cost is the optimum a brute-force search over the explicit state space
//! finds (with the stated costs, in floating point), or both refuse the task as
//! unsupported; an unsolvable task must be unsolvable for both.

use proptest::prelude::*;
use roblm::search::{Budget, Outcome, SearchConfig};
use roblm::solver::native::NativeSolver;
use roblm::SymbolicSolver;

#[derive(Debug, Clone)]
struct Action {
    pre: u8,
    add: u8,
    del: u8,
    cost: f64,
}

#[derive(Debug, Clone)]
struct Spec {
    facts: usize,
    init: u8,
    goal: u8,
    actions: Vec<Action>,
}

fn cost() -> impl Strategy<Value = f64> {
    prop_oneof![
        8 => (0u32..=20).prop_map(f64::from),
        1 => prop_oneof![Just(0.4), Just(2.5), Just(7.25)],
        1 => Just(5e9),
    ]
}

fn spec() -> impl Strategy<Value = Spec> {
    (2usize..=5).prop_flat_map(|facts| {
        let mask = (1u8 << facts) - 1;
        let action =
            (0..=mask, 0..=mask, 0..=mask, cost()).prop_map(|(pre, add, del, cost)| Action {
                pre,
                add,
                del: del & !add,
                cost,
            });
        (
            Just(facts),
            0..=mask,
            1..=mask,
            proptest::collection::vec(action, 1..=6),
        )
            .prop_map(|(facts, init, goal, actions)| Spec {
                facts,
                init,
                goal,
                actions,
            })
    })
}

fn atoms(mask: u8, facts: usize) -> String {
    (0..facts)
        .filter(|i| mask & (1 << i) != 0)
        .map(|i| format!("(f{i})"))
        .collect::<Vec<_>>()
        .join(" ")
}

fn pddl(spec: &Spec) -> (String, String) {
    let preds: String = (0..spec.facts).map(|i| format!("(f{i}) ")).collect();
    let mut domain = format!(
        "(define (domain rnd) (:requirements :action-costs) (:predicates {preds}) (:functions (total-cost) - number)\n"
    );
    for (k, a) in spec.actions.iter().enumerate() {
        let dels: String = (0..spec.facts)
            .filter(|i| a.del & (1 << i) != 0)
            .map(|i| format!("(not (f{i})) "))
            .collect();
        domain.push_str(&format!(
            " (:action a{k} :precondition (and {}) :effect (and {} {dels}(increase (total-cost) {})))\n",
            atoms(a.pre, spec.facts),
            atoms(a.add, spec.facts),
            a.cost
        ));
    }
    domain.push(')');
    let problem = format!(
        "(define (problem rnd-1) (:domain rnd) (:init {} (= (total-cost) 0)) (:goal (and {})) (:metric minimize (total-cost)))",
        atoms(spec.init, spec.facts),
        atoms(spec.goal, spec.facts)
    );
    (domain, problem)
}

/// Dijkstra over the explicit states (bit masks) with the stated costs.
fn brute_force(spec: &Spec) -> Option<f64> {
    let n = 1usize << spec.facts;
    let mut best = vec![f64::INFINITY; n];
    let mut done = vec![false; n];
    best[spec.init as usize] = 0.0;
    loop {
        let s = (0..n)
            .filter(|&s| !done[s] && best[s].is_finite())
            .min_by(|&a, &b| best[a].total_cmp(&best[b]))?;
        if s as u8 & spec.goal == spec.goal {
            return Some(best[s]);
        }
        done[s] = true;
        for a in &spec.actions {
            if s as u8 & a.pre == a.pre {
                let t = ((s as u8 & !a.del) | a.add) as usize;
                let c = best[s] + a.cost;
                if c < best[t] {
                    best[t] = c;
                }
            }
        }
    }
}

/// What a search answered: a plan's cost, unsolvable, or refused.
#[derive(Debug, Clone, PartialEq)]
enum Answer {
    Cost(u64),
    Unsolvable,
    Refused,
}

fn answer(spec: &Spec, search: &str) -> Answer {
    let (d, p) = pddl(spec);
    let domain = roblm::pddl::parse_domain(&d, "rnd.pddl").expect("the domain parses");
    let problem = roblm::pddl::parse_problem(&p, "rnd-1.pddl").expect("the problem parses");
    let solver = NativeSolver::new(SearchConfig::parse(search).expect("a search"));
    match solver.solve(&domain, &problem, &Budget::unlimited()) {
        Ok(r) => match r.outcome {
            Outcome::Solved(plan) => {
                let v = roblm::validate::validate(&domain, &problem, &plan.to_plan())
                    .expect("the validator reads the task");
                assert!(v.is_valid(), "{search}: {v}");
                assert_eq!(v.cost(), Some(plan.cost as f64), "{search}: reported cost");
                Answer::Cost(plan.cost)
            }
            Outcome::Unsolvable => Answer::Unsolvable,
            other => panic!("{search}: {other:?}"),
        },
        Err(roblm::solver::Error::Unsupported(m)) => {
            assert!(m.contains("action cost"), "{search}: {m}");
            Answer::Refused
        }
        Err(e) => panic!("{search}: {e}"),
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn astar_with_lmcut_and_blind_are_optimal_for_the_stated_costs_or_refuse(spec in spec()) {
        let lmcut = answer(&spec, "astar(lmcut())");
        let blind = answer(&spec, "astar(blind())");
        prop_assert_eq!(&lmcut, &blind);
        match lmcut {
            Answer::Cost(c) => prop_assert_eq!(Some(c as f64), brute_force(&spec)),
            Answer::Unsolvable => prop_assert_eq!(brute_force(&spec), None),
            // Only a stated cost no integer search can take is refused.
            Answer::Refused => prop_assert!(spec
                .actions
                .iter()
                .any(|a| a.cost.fract() != 0.0 || a.cost > u32::MAX as f64)),
        }
    }
}

/// Found by the property above: a task whose every fact is static (here the goal holds
/// and nothing can change) panicked in A* (`copy_from_slice` between a state of no
/// words and the registry's one-word states).
#[test]
fn a_task_without_fluent_facts_is_searched_without_panicking() {
    let spec = Spec {
        facts: 2,
        init: 1,
        goal: 1,
        actions: vec![Action {
            pre: 0,
            add: 0,
            del: 0,
            cost: 0.0,
        }],
    };
    for search in [
        "astar(lmcut())",
        "astar(blind())",
        "lama-first",
        "lazy_greedy([ff()])",
    ] {
        assert_eq!(answer(&spec, search), Answer::Cost(0), "{search}");
    }
}
