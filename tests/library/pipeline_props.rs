//! Property tests of the planner: for generated household scenes (a few locations,
//! receptacles and objects of the household domain, with or without a task goal) and
//! generated requests, whatever the proposer says (the rule proposer, random goal and
//! subgoal text, adversarial subgoals with unknown types, wrong arity or odd names),
//! every plan the planner returns is valid for the domain: re-checked by the validator
//! from the initial state against the goal it claims to reach (the goal read, or the
//! problem's own when a request requires it). A request not achieved has no plan.

use std::time::Duration;

use proptest::prelude::*;
use roblm::household::{vocabulary, HouseholdAction};
use roblm::pddl::ast::{Condition, PlanStep};
use roblm::pddl::{parse_problem, Plan};
use roblm::pipeline::rules::RuleProposer;
use roblm::pipeline::{GoalSource, PddlWorld, PlanBudget, PlanReport, PlanRequest, Planner, World};
use roblm::search::SearchConfig;
use roblm::solver::native::NativeSolver;
use roblm::subgoal::{parse_plan, FixedProposer, Subgoal};

/// Receptacle types: (type, openable).
const RECEPTACLES: [(&str, bool); 7] = [
    ("CounterTop", false),
    ("DiningTable", false),
    ("Fridge", true),
    ("Microwave", true),
    ("SinkBasin", false),
    ("Cabinet", true),
    ("GarbageCan", false),
];

/// Object types: (type, sliceable, receptacle object, toggleable).
const OBJECTS: [(&str, bool, bool, bool); 7] = [
    ("Apple", true, false, false),
    ("Mug", false, true, false),
    ("Knife", false, false, false),
    ("Bread", true, false, false),
    ("Tomato", true, false, false),
    ("Plate", false, true, false),
    ("DeskLamp", false, false, true),
];

/// A generated scene.
#[derive(Debug, Clone)]
struct SceneSpec {
    locations: usize,
    /// (receptacle type index, location).
    receptacles: Vec<(usize, usize)>,
    /// (object type index, receptacle index into `receptacles`).
    objects: Vec<(usize, usize)>,
    agent: usize,
    /// Upper triangle of the distance matrix.
    distances: Vec<u32>,
    /// 0 none, 1 object in receptacle, 2 clean and in, 3 hot and in, 4 lamp toggled.
    goal: u8,
    goal_object: usize,
    goal_receptacle: usize,
}

fn scene() -> impl Strategy<Value = SceneSpec> {
    (2usize..=4).prop_flat_map(|n| {
        (
            Just(n),
            prop::collection::vec((0..RECEPTACLES.len(), 0..n), 2..=4),
            prop::collection::vec((0..OBJECTS.len(), 0usize..8), 1..=4),
            0..n,
            prop::collection::vec(1u32..=6, n * (n - 1) / 2),
            0u8..=4,
            0usize..8,
            0usize..8,
        )
            .prop_map(|(n, mut recs, objects, agent, distances, goal, go, gr)| {
                recs.sort();
                recs.dedup_by_key(|r| r.0);
                let objects = objects
                    .into_iter()
                    .map(|(t, r)| (t, r % recs.len()))
                    .collect::<Vec<_>>();
                SceneSpec {
                    locations: n,
                    goal_object: go % objects.len(),
                    goal_receptacle: gr % recs.len(),
                    receptacles: recs,
                    objects,
                    agent,
                    distances,
                    goal,
                }
            })
    })
}

fn loc(i: usize) -> String {
    format!("loc_{i}")
}

/// The scene as a household-domain problem.
fn problem_text(s: &SceneSpec) -> String {
    let rec_name = |i: usize| format!("{}_{i}", RECEPTACLES[s.receptacles[i].0].0.to_lowercase());
    let obj_name = |i: usize| format!("{}_{i}", OBJECTS[s.objects[i].0].0.to_lowercase());
    let mut objects = vec!["agent1 - agent".to_string()];
    objects.extend((0..s.locations).map(|i| format!("{} - location", loc(i))));
    objects.extend((0..s.receptacles.len()).map(|i| format!("{} - receptacle", rec_name(i))));
    objects.extend((0..s.objects.len()).map(|i| format!("{} - object", obj_name(i))));
    let mut otypes: Vec<&str> = s.objects.iter().map(|o| OBJECTS[o.0].0).collect();
    otypes.sort();
    otypes.dedup();
    otypes.retain(|t| !matches!(*t, "Knife"));
    objects.extend(otypes.iter().map(|t| format!("{t}Type - otype")));
    let mut rtypes: Vec<&str> = s.receptacles.iter().map(|r| RECEPTACLES[r.0].0).collect();
    rtypes.retain(|t| !matches!(*t, "SinkBasin" | "Microwave" | "Fridge"));
    objects.extend(rtypes.iter().map(|t| format!("{t}Type - rtype")));

    let mut init = vec!["(= (totalCost) 0)".to_string()];
    init.push(format!("(atLocation agent1 {})", loc(s.agent)));
    let mut k = 0;
    for a in 0..s.locations {
        for b in 0..s.locations {
            let d = if a == b {
                0
            } else {
                let (x, y) = (a.min(b), a.max(b));
                // Index of (x, y) in the upper triangle.
                let idx = x * s.locations - x * (x + 1) / 2 + (y - x - 1);
                s.distances.get(idx).copied().unwrap_or(1)
            };
            init.push(format!("(= (distance {} {}) {d})", loc(a), loc(b)));
            k += 1;
        }
    }
    debug_assert_eq!(k, s.locations * s.locations);
    for (i, (t, l)) in s.receptacles.iter().enumerate() {
        let (name, openable) = RECEPTACLES[*t];
        init.push(format!("(receptacleType {} {name}Type)", rec_name(i)));
        init.push(format!(
            "(receptacleAtLocation {} {})",
            rec_name(i),
            loc(*l)
        ));
        if openable {
            init.push(format!("(openable {})", rec_name(i)));
        }
    }
    for (i, (t, r)) in s.objects.iter().enumerate() {
        let (name, sliceable, ro, toggle) = OBJECTS[*t];
        let o = obj_name(i);
        init.push(format!("(objectType {o} {name}Type)"));
        init.push(format!(
            "(objectAtLocation {o} {})",
            loc(s.receptacles[*r].1)
        ));
        if toggle {
            init.push(format!("(toggleable {o})"));
            continue;
        }
        init.push(format!("(inReceptacle {o} {})", rec_name(*r)));
        for p in ["cleanable", "heatable", "coolable"] {
            init.push(format!("({p} {o})"));
        }
        if sliceable {
            init.push(format!("(sliceable {o})"));
        }
        if ro {
            init.push(format!("(isReceptacleObject {o})"));
        }
    }
    let (o, r) = (obj_name(s.goal_object), rec_name(s.goal_receptacle));
    let closed = "(forall (?re - receptacle) (not (opened ?re)))";
    let goal = match s.goal {
        1 => format!("(and {closed} (inReceptacle {o} {r}))"),
        2 => format!("(and {closed} (inReceptacle {o} {r}) (isClean {o}))"),
        3 => format!("(and {closed} (inReceptacle {o} {r}) (isHot {o}))"),
        4 => format!("(isToggled {o})"),
        _ => "(and)".to_string(),
    };
    format!(
        "(define (problem generated) (:domain put_task)\n (:objects {})\n (:init {})\n (:goal {goal})\n (:metric minimize (totalCost)))\n",
        objects.join(" "),
        init.join(" ")
    )
}

fn world(s: &SceneSpec) -> PddlWorld {
    let domain = roblm::alfred::domain().expect("the shipped household domain loads");
    let text = problem_text(s);
    let problem = parse_problem(&text, "generated.pddl").unwrap_or_else(|e| panic!("{e}\n{text}"));
    PddlWorld::new(domain, problem, None).expect("a generated problem compiles")
}

const WORDS: [&str; 24] = [
    "put",
    "the",
    "a",
    "washed",
    "heated",
    "apple",
    "mug",
    "on",
    "in",
    "table",
    "fridge",
    "sofa",
    "lamp",
    "look",
    "at",
    "two",
    "slice",
    "knife",
    "microwave",
    "cold",
    "bread",
    "counter",
    "plate",
    "sink",
];

fn request() -> impl Strategy<Value = String> {
    prop::collection::vec(prop::sample::select(&WORDS[..]), 1..8).prop_map(|w| w.join(" "))
}

/// Names a proposer may use: scene types, absent types, and odd strings.
const NAMES: [&str; 14] = [
    "apple",
    "mug",
    "knife",
    "bread",
    "plate",
    "desklamp",
    "countertop",
    "diningtable",
    "fridge",
    "microwave",
    "sinkbasin",
    "sofa",
    "",
    "Apple)",
];

/// Random subgoal text: grammar fragments with random actions, names and separators,
/// or arbitrary characters. Parsed like a model's output; unparseable text is empty.
fn subgoal_text() -> impl Strategy<Value = String> {
    let action = prop::sample::select(vec![
        "GotoLocation",
        "PickupObject",
        "PutObject",
        "CleanObject",
        "HeatObject",
        "CoolObject",
        "SliceObject",
        "ToggleObject",
        "NoOp",
        "Dance",
    ]);
    let step = (
        action,
        prop::collection::vec(prop::sample::select(&NAMES[..]), 0..3),
    )
        .prop_map(|(a, args)| format!("{a}({})", args.join(",")));
    prop_oneof![
        4 => prop::collection::vec(step, 0..7).prop_map(|s| s
            .iter()
            .enumerate()
            .map(|(i, x)| format!("{i}.{x}"))
            .collect::<Vec<_>>()
            .join(" ")),
        1 => "\\PC{0,40}",
    ]
}

/// Goal texts: household literals over scene and absent types, or arbitrary characters.
fn goal_text() -> impl Strategy<Value = String> {
    let predicate = prop::sample::select(vec![
        "inReceptacle",
        "isClean",
        "isHot",
        "isToggled",
        "holds",
        "!opened",
        "isFrozen",
    ]);
    let term = prop::sample::select(vec![
        "apple",
        "mug",
        "apple#2",
        "*receptacle",
        "agent",
        "countertop",
        "sofa",
        "@nobody",
    ]);
    let literal = (predicate, prop::collection::vec(term, 0..3))
        .prop_map(|(p, args)| format!("{p}({})", args.join(",")));
    prop_oneof![
        4 => prop::collection::vec(literal, 1..4).prop_map(|l| l.join(" ")),
        1 => "\\PC{0,30}",
    ]
}

/// Adversarial subgoals built directly (no parser): any household verb or one no world
/// knows, any arity, any name.
fn adversarial() -> impl Strategy<Value = Vec<Subgoal>> {
    prop::collection::vec(
        (
            prop::sample::select(
                HouseholdAction::ALL
                    .map(|a| a.as_str())
                    .into_iter()
                    .chain(["Fly"])
                    .collect::<Vec<_>>(),
            ),
            prop::collection::vec(prop::sample::select(&NAMES[..]), 0..3),
        )
            .prop_map(|(a, args)| Subgoal::new(a, &args)),
        0..7,
    )
}

fn budget() -> PlanBudget {
    PlanBudget::unlimited()
        .with_total(Duration::from_secs(10))
        .with_expansions_per_solve(20_000)
}

fn native() -> NativeSolver {
    NativeSolver::new(SearchConfig::default())
}

/// The property: a returned plan is valid from the initial state for the goal it claims
/// to reach (the goal read, the problem's own when it was given, nothing but validity
/// when unchecked), and is the concatenation of the returned sub-plans; no plan unless
/// achieved.
fn check(world: &PddlWorld, report: &PlanReport) -> Result<(), TestCaseError> {
    if !report.achieved() {
        prop_assert!(report.steps.is_empty());
        return Ok(());
    }
    let goal = match report.goal_source {
        GoalSource::Given => world.problem_goal().clone(),
        GoalSource::Read => {
            let read = report
                .read_goal
                .as_ref()
                .ok_or_else(|| TestCaseError::fail("no goal read"))?;
            world
                .compile_goal(read)
                .map_err(|e| TestCaseError::fail(format!("{read}: {e}")))?
        }
        GoalSource::Unchecked => Condition::And(Vec::new()),
        GoalSource::None => return Err(TestCaseError::fail("achieved without a goal source")),
    };
    let problem = world.goal_problem(&world.initial_state(), &goal);
    let plan = Plan {
        steps: report.steps.clone(),
    };
    let verdict = roblm::validate::validate(world.domain(), &problem, &plan)
        .map_err(|e| TestCaseError::fail(e.to_string()))?;
    prop_assert!(verdict.is_valid(), "{verdict}");
    let chained: Vec<PlanStep> = report
        .sub_plans
        .iter()
        .flat_map(|p| p.steps.iter().cloned())
        .collect();
    prop_assert_eq!(&chained, &report.steps);
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    #[test]
    fn rule_proposals_give_valid_plans(s in scene(), goal in request()) {
        let w = world(&s);
        let planner = Planner::new(RuleProposer::new(), native());
        let r = planner
            .plan(&w, &PlanRequest::new(goal).budget(budget()))
            .map_err(|e| TestCaseError::fail(e.to_string()))?;
        check(&w, &r)?;
    }

    #[test]
    fn random_subgoal_text_gives_valid_plans(
        s in scene(),
        texts in prop::collection::vec(subgoal_text(), 1..4),
    ) {
        let w = world(&s);
        let candidates = texts.iter().map(|t| parse_plan(t, &vocabulary()).unwrap_or_default()).collect();
        let planner = Planner::new(FixedProposer::new(candidates), native());
        let request = PlanRequest::new("anything").budget(budget());
        let r = planner
            .plan(&w, &request.clone().require_goal(w.problem_goal().clone()))
            .map_err(|e| TestCaseError::fail(e.to_string()))?;
        check(&w, &r)?;
        let r = planner.plan(&w, &request).map_err(|e| TestCaseError::fail(e.to_string()))?;
        check(&w, &r)?;
    }

    #[test]
    fn random_goals_give_valid_plans(
        s in scene(),
        goals in prop::collection::vec(goal_text(), 1..4),
        texts in prop::collection::vec(subgoal_text(), 1..4),
    ) {
        let w = world(&s);
        let candidates = goals
            .iter()
            .zip(texts.iter().cycle())
            .map(|(g, t)| (g.parse().ok(), parse_plan(t, &vocabulary()).unwrap_or_default()))
            .collect();
        let planner = Planner::new(FixedProposer::with_goals(candidates), native());
        let r = planner
            .plan(&w, &PlanRequest::new("anything").budget(budget()))
            .map_err(|e| TestCaseError::fail(e.to_string()))?;
        check(&w, &r)?;
    }

    #[test]
    fn adversarial_subgoals_give_valid_plans(
        s in scene(),
        candidates in prop::collection::vec(adversarial(), 1..4),
    ) {
        let w = world(&s);
        let planner = Planner::new(FixedProposer::new(candidates), native());
        let request = PlanRequest::new("anything")
            .budget(budget())
            .require_goal(w.problem_goal().clone());
        let r = planner
            .plan(&w, &request)
            .map_err(|e| TestCaseError::fail(e.to_string()))?;
        check(&w, &r)?;
    }
}

#[test]
fn a_generated_scene_is_a_valid_problem() {
    let s = SceneSpec {
        locations: 2,
        receptacles: vec![(0, 0), (4, 1)],
        objects: vec![(0, 0)],
        agent: 1,
        distances: vec![3],
        goal: 2,
        goal_object: 0,
        goal_receptacle: 0,
    };
    let w = world(&s);
    let planner = Planner::new(RuleProposer::new(), native());
    let r = planner
        .plan(
            &w,
            &PlanRequest::new("wash the apple and put it on the counter"),
        )
        .unwrap();
    assert!(r.achieved(), "{:?}", r.failure_reason());
    check(&w, &r).unwrap();
}
