//! The native solver on IPC tasks and ALFRED: every engine and heuristic solves small
//! tasks, each plan re-checked by the validator (and by replaying it on the ground task); A* with admissible
//! heuristics finds the optimal cost (blind A* is the oracle); unsolvable tasks are
//! proven so; grounding is deterministic; goal views and chained states work.

use crate::common;

use std::path::{Path, PathBuf};
use std::time::Duration;

use roblm::pddl::{parse_domain_file, parse_problem_file, Domain, Problem};
use roblm::search::{solve, Budget, Outcome, SearchConfig, SolveReport};
use roblm::task::Task;
use roblm::validate::Validator;

fn load(domain: &Path, problem: &Path) -> (Domain, Problem) {
    let d = parse_domain_file(domain).unwrap_or_else(|e| panic!("{e}"));
    let p = parse_problem_file(problem).unwrap_or_else(|e| panic!("{e}"));
    (d, p)
}

fn ipc(shared: &Path, domain: &str, problem: &str) -> (PathBuf, PathBuf) {
    let base = shared.join("benchmarks/ipc");
    (base.join(domain), base.join(problem))
}

/// Small tasks covering STRIPS, negative preconditions, ADL (forall, when, or, exists),
/// derived predicates and action costs.
const SMALL: &[(&str, &str)] = &[
    ("blocks/domain.pddl", "blocks/probBLOCKS-4-1.pddl"),
    ("gripper/domain.pddl", "gripper/prob01.pddl"),
    ("miconic/domain.pddl", "miconic/s1-0.pddl"),
    ("miconic-fulladl/domain.pddl", "miconic-fulladl/f1-0.pddl"),
    (
        "airport-adl/domain.pddl",
        "airport-adl/p01-airport1-p1.pddl",
    ),
    (
        "psr-small/p01-domain.pddl",
        "psr-small/p01-s2-n1-l2-f50.pddl",
    ),
    (
        "transport-sat08-strips/domain.pddl",
        "transport-sat08-strips/p01.pddl",
    ),
    (
        "woodworking-sat08-strips/domain.pddl",
        "woodworking-sat08-strips/p11.pddl",
    ),
    ("zenotravel/domain.pddl", "zenotravel/p01.pddl"),
];

/// Validates the plan against the PDDL task (validator: lifted semantics, metric cost)
/// and replays it on the ground task.
fn validate(domain: &Domain, problem: &Problem, task: &Task, report: &SolveReport) -> u64 {
    let cost = check_plan(task, report);
    let plan = report.outcome.plan().expect("solved").to_plan();
    let verdict = Validator::new(domain, problem)
        .expect("validator")
        .validate(&plan);
    assert!(verdict.is_valid(), "{}: {verdict}", problem.name);
    assert_eq!(verdict.cost(), Some(cost as f64), "{}: cost", problem.name);
    cost
}

/// Replays the plan from the task's initial state and checks the goal.
fn check_plan(task: &Task, report: &SolveReport) -> u64 {
    let plan = match &report.outcome {
        Outcome::Solved(p) => p,
        other => panic!("not solved: {other:?}"),
    };
    let end = task
        .simulate(&plan.steps)
        .unwrap_or_else(|i| panic!("step {i} ({}) does not apply", plan.steps[i]));
    assert!(
        task.is_goal(end.words()),
        "the plan does not reach the goal"
    );
    plan.cost
}

fn run(task: &Task, spec: &str) -> SolveReport {
    let config = SearchConfig::parse(spec).unwrap_or_else(|e| panic!("{spec}: {e}"));
    let budget = Budget::unlimited().with_time(Duration::from_secs(30));
    solve(task, &config, &budget).unwrap_or_else(|e| panic!("{spec}: {e}"))
}

#[test]
fn every_engine_and_heuristic_solves_small_tasks() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let specs = [
        "lazy_greedy([ff()], preferred=[ff()])",
        "lazy_greedy([ff(), add()], preferred=[ff()])",
        "eager_greedy([add()])",
        "eager_greedy([ff()], preferred=[ff()])",
        "lazy_wastar([ff()], w=5)",
        "eager_wastar([add()], w=3)",
        "eager_greedy([goalcount()])",
        "astar(hmax())",
        "lama-first",
    ];
    for (d, p) in SMALL {
        let (d, p) = ipc(&shared, d, p);
        let (domain, problem) = load(&d, &p);
        let task =
            Task::ground(&domain, &problem).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        for spec in specs {
            let report = run(&task, spec);
            validate(&domain, &problem, &task, &report);
        }
    }
}

#[test]
fn astar_costs_are_optimal() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    // (task, known optimum from blind A*); LM-cut only where there are no conditional effects.
    let cases = [
        ("blocks/domain.pddl", "blocks/probBLOCKS-4-1.pddl", true),
        ("gripper/domain.pddl", "gripper/prob01.pddl", true),
        ("miconic/domain.pddl", "miconic/s1-0.pddl", true),
        (
            "transport-sat08-strips/domain.pddl",
            "transport-sat08-strips/p01.pddl",
            true,
        ),
        (
            "woodworking-sat08-strips/domain.pddl",
            "woodworking-sat08-strips/p11.pddl",
            true,
        ),
        (
            "psr-small/p01-domain.pddl",
            "psr-small/p01-s2-n1-l2-f50.pddl",
            false,
        ),
        (
            "miconic-fulladl/domain.pddl",
            "miconic-fulladl/f1-0.pddl",
            false,
        ),
    ];
    for (d, p, lmcut) in cases {
        let (d, p) = ipc(&shared, d, p);
        let (domain, problem) = load(&d, &p);
        let task = Task::ground(&domain, &problem).expect("grounds");
        let oracle = validate(&domain, &problem, &task, &run(&task, "astar(blind())"));
        let hmax = validate(&domain, &problem, &task, &run(&task, "astar(hmax())"));
        assert_eq!(
            hmax,
            oracle,
            "{}: astar(hmax()) is not optimal",
            p.display()
        );
        if lmcut {
            let report = run(&task, "astar(lmcut())");
            assert_eq!(
                validate(&domain, &problem, &task, &report),
                oracle,
                "{}",
                p.display()
            );
            let blind = run(&task, "astar(blind())");
            assert!(report.stats.expanded <= blind.stats.expanded);
        }
    }
}

#[test]
fn lmcut_refuses_conditional_effects() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let (d, p) = ipc(
        &shared,
        "miconic-fulladl/domain.pddl",
        "miconic-fulladl/f1-0.pddl",
    );
    let (domain, problem) = load(&d, &p);
    let task = Task::ground(&domain, &problem).expect("grounds");
    let config = SearchConfig::parse("astar(lmcut())").expect("parses");
    assert!(matches!(
        solve(&task, &config, &Budget::unlimited()),
        Err(roblm::search::Error::Unsupported(_))
    ));
}

#[test]
fn unsolvable_tasks_are_proven_unsolvable() {
    for name in ["unsolvable", "deadend"] {
        let d = common::data(&format!("solver/{name}-domain.pddl"));
        let p = common::data(&format!("solver/{name}-problem.pddl"));
        let (domain, problem) = load(&d, &p);
        let task = Task::ground(&domain, &problem).expect("grounds");
        for spec in [
            "lama-first",
            "astar(lmcut())",
            "eager_greedy([add()])",
            "astar(blind())",
        ] {
            let report = run(&task, spec);
            assert_eq!(report.outcome, Outcome::Unsolvable, "{name} with {spec}");
        }
    }
}

#[test]
fn budgets_stop_the_search() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let (d, p) = ipc(&shared, "gripper/domain.pddl", "gripper/prob03.pddl");
    let (domain, problem) = load(&d, &p);
    let task = Task::ground(&domain, &problem).expect("grounds");
    let config = SearchConfig::parse("astar(blind())").expect("parses");
    let r = solve(&task, &config, &Budget::unlimited().with_expansions(10)).expect("runs");
    assert_eq!(
        r.outcome,
        Outcome::BudgetExhausted(roblm::search::Limit::Expansions)
    );
    let token = roblm::search::CancelToken::new();
    token.cancel();
    let r = solve(
        &task,
        &config,
        &Budget::unlimited().with_cancel(token.clone()),
    )
    .expect("runs");
    assert_eq!(r.outcome, Outcome::Cancelled);
    // Landmark generation, before the first expansion, reads the budget too.
    let lama = SearchConfig::parse("lama-first").expect("parses");
    let r = solve(&task, &lama, &Budget::unlimited().with_cancel(token)).expect("runs");
    assert_eq!(r.outcome, Outcome::Cancelled);
    let r = solve(&task, &config, &Budget::unlimited().with_memory_bytes(1)).expect("runs");
    assert_eq!(
        r.outcome,
        Outcome::BudgetExhausted(roblm::search::Limit::Memory)
    );
}

#[test]
fn grounding_twice_gives_identical_output() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let alfred = shared.join("benchmarks/alfred");
    let mut pairs: Vec<(PathBuf, PathBuf)> =
        SMALL.iter().map(|(d, p)| ipc(&shared, d, p)).collect();
    pairs.push((
        alfred.join("PutTask_domain.pddl"),
        alfred.join("problem_0_0.pddl"),
    ));
    for (d, p) in pairs {
        let (domain, problem) = load(&d, &p);
        let a = Task::ground(&domain, &problem).expect("grounds");
        let b = Task::ground(&domain, &problem).expect("grounds");
        assert_eq!(a.operators(), b.operators(), "{}", p.display());
        assert_eq!(a.facts().collect::<Vec<_>>(), b.facts().collect::<Vec<_>>());
        assert_eq!(
            a.axioms().collect::<Vec<_>>(),
            b.axioms().collect::<Vec<_>>()
        );
        assert_eq!(a.initial_state(), b.initial_state());
        assert_eq!(a.goal(), b.goal());
    }
}

#[test]
fn alfred_problem_is_solved_and_goal_views_reuse_the_grounding() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let alfred = shared.join("benchmarks/alfred");
    let (domain, problem) = load(
        &alfred.join("PutTask_domain.pddl"),
        &alfred.join("problem_0_0.pddl"),
    );
    let task = Task::ground(&domain, &problem).expect("grounds");
    let report = run(&task, "lama-first");
    let cost = validate(&domain, &problem, &task, &report);
    assert!(cost > 0);
    let optimal = validate(&domain, &problem, &task, &run(&task, "astar(hmax())"));
    assert!(optimal <= cost);

    // A subgoal: hold some egg (existential), over the same grounding.
    let goal = roblm::pddl::ast::Condition::Exists(
        vec![roblm::pddl::ast::TypedName {
            name: "o".into(),
            ty: roblm::pddl::ast::Type::Named("object".into()),
            span: Default::default(),
        }],
        Box::new(roblm::pddl::ast::Condition::And(vec![
            atom("holds", &[var("a"), var("o")]),
            atom("objectType", &[var("o"), konst("EggType")]),
        ])),
    );
    let goal = roblm::pddl::ast::Condition::Exists(
        vec![roblm::pddl::ast::TypedName {
            name: "a".into(),
            ty: roblm::pddl::ast::Type::Named("agent".into()),
            span: Default::default(),
        }],
        Box::new(goal),
    );
    let view = task.with_goal(&goal).expect("goal view");
    assert_eq!(view.operators().len(), task.operators().len());
    let sub = run(&view, "lama-first");
    let sub_plan = sub.outcome.plan().expect("solved").to_plan();
    let end = view.simulate(&sub_plan.steps).expect("applies");
    assert!(view.is_goal(end.words()));
    let world = roblm::validate::World::new(&domain, &problem).expect("world");
    let sub_goal = world.compile_goal(&goal).expect("goal");
    let verdict = world.validate_from(world.initial_state(), &sub_plan, &sub_goal);
    assert!(verdict.is_valid(), "subgoal plan: {verdict}");

    // Chain: start the original goal from the subgoal's end state, given as atoms.
    let atoms = view.atoms_of(&end);
    let chained = task
        .state_from_atoms(
            atoms
                .iter()
                .map(|(p, a)| (p.as_str(), a.iter().map(|s| s.as_str()).collect())),
        )
        .expect("state");
    let next = task.with_initial_state(chained);
    let rest = run(&next, "lama-first");
    check_plan(&next, &rest);
    let mid = world.run(world.initial_state(), &sub_plan).expect("runs");
    let rest_plan = rest.outcome.plan().expect("solved").to_plan();
    let verdict = world.validate_from(&mid, &rest_plan, world.goal());
    assert!(verdict.is_valid(), "chained plan: {verdict}");
}

fn var(n: &str) -> roblm::pddl::ast::Term {
    roblm::pddl::ast::Term::Var(n.into())
}
fn konst(n: &str) -> roblm::pddl::ast::Term {
    roblm::pddl::ast::Term::Const(n.into())
}
fn atom(p: &str, args: &[roblm::pddl::ast::Term]) -> roblm::pddl::ast::Condition {
    roblm::pddl::ast::Condition::Atom(roblm::pddl::ast::Atom {
        predicate: p.into(),
        args: args.to_vec(),
        span: Default::default(),
    })
}
