//! The planner on PDDL problems: a real ALFRED problem (`problem_0_0.pddl`, an egg to
//! put in the microwave) through the household PDDL world (goals read from requests
//! compile over the problem's instances, chained plans validate against the problem's
//! own goal, wrong proposals fall back, `roblm plan --problem` reports as documented),
//! a robot's own scene JSON through the scene world (`roblm plan --scene`, bad scenes
//! refused by field), and the warehouse domain through a domain world in its own verbs.

use crate::common;

use std::path::PathBuf;
use std::process::Command;

use roblm::household::HouseholdAction;
use roblm::pddl::{parse_domain_file, parse_problem_file, Plan};
use roblm::pipeline::rules::RuleProposer;
use roblm::pipeline::{
    DomainWorld, GoalSource, PddlWorld, PlanPath, PlanRequest, Planner, SceneWorld, World,
};
use roblm::search::SearchConfig;
use roblm::solver::native::NativeSolver;
use roblm::subgoal::{FixedProposer, Subgoal, SubgoalVocabulary};

/// Runs `roblm` with `args`: exit code, stdout, stderr.
fn roblm(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_roblm"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn files() -> Option<(PathBuf, PathBuf)> {
    let dir = common::shared_dir()?.join("benchmarks/alfred");
    Some((
        dir.join("PutTask_domain.pddl"),
        dir.join("problem_0_0.pddl"),
    ))
}

fn world() -> Option<PddlWorld> {
    let (d, p) = files()?;
    let domain = parse_domain_file(&d).unwrap();
    let problem = parse_problem_file(&p).unwrap();
    Some(PddlWorld::new(domain, problem, None).unwrap())
}

/// `steps` reach the problem's own goal.
fn assert_valid(world: &PddlWorld, steps: &[roblm::pddl::ast::PlanStep]) {
    let problem = world.goal_problem(&world.initial_state(), world.problem_goal());
    let plan = Plan {
        steps: steps.to_vec(),
    };
    let verdict = roblm::validate::validate(world.domain(), &problem, &plan).unwrap();
    assert!(verdict.is_valid(), "{verdict}");
}

#[test]
fn expert_subgoals_chain_into_a_valid_plan() {
    let Some(world) = world() else {
        return;
    };
    let expert = vec![
        Subgoal::new(HouseholdAction::GotoLocation, &["egg"]),
        Subgoal::new(HouseholdAction::PickupObject, &["egg"]),
        Subgoal::new(HouseholdAction::GotoLocation, &["microwave"]),
        Subgoal::new(HouseholdAction::PutObject, &["egg", "microwave"]),
    ];
    let planner = Planner::new(
        FixedProposer::new(vec![expert]),
        NativeSolver::new(SearchConfig::default()),
    );
    let report = planner
        .plan(&world, &PlanRequest::new("put an egg in the microwave"))
        .unwrap();
    assert!(
        report.achieved_without_fallback(),
        "{:?}",
        report.failure_reason()
    );
    assert_eq!(report.sub_plans.len(), 4);
    assert_valid(&world, &report.steps);
}

#[test]
fn an_absent_type_falls_back_to_the_goal_read() {
    let Some(world) = world() else {
        return;
    };
    let wrong = FixedProposer::from_texts(
        &["inReceptacle(egg,microwave) !opened(*receptacle) ; \
         0.GotoLocation(egg) 1.PickupObject(egg) 2.PutObject(egg,sofa)"],
        &roblm::household::vocabulary(),
    )
    .unwrap();
    let planner = Planner::new(wrong, NativeSolver::new(SearchConfig::default()));
    let report = planner.plan(&world, &PlanRequest::new("x")).unwrap();
    assert_eq!(report.goal_source, GoalSource::Read);
    assert!(report.achieved());
    assert_eq!(
        report.path,
        PlanPath::Fallback {
            from: Some(0),
            kept: 2
        }
    );
    assert!(report.attempts[0]
        .failure
        .as_ref()
        .unwrap()
        .describe(&report.attempts[0].proposal.subgoals)
        .contains("no sofa in this scene"));
    assert_valid(&world, &report.steps);
}

#[test]
fn the_rule_based_proposer_plans_the_request() {
    let Some(world) = world() else {
        return;
    };
    let planner = Planner::new(
        RuleProposer::new(),
        NativeSolver::new(SearchConfig::default()),
    );
    let report = planner
        .plan(&world, &PlanRequest::new("Put an egg in the microwave."))
        .unwrap();
    assert!(report.achieved(), "{:?}", report.failure_reason());
    assert_eq!(
        report.read_goal.unwrap().to_string(),
        "inReceptacle(egg,microwave) !opened(*receptacle)"
    );
    assert_valid(&world, &report.steps);
}

#[test]
fn a_goal_over_what_the_problem_lacks_is_refused() {
    let Some(world) = world() else {
        return;
    };
    for (goal, why) in [
        ("inReceptacle(egg,sofa)", "no sofa in this scene"),
        ("isFrozen(egg)", "the domain has no predicate `isFrozen`"),
        ("inReceptacle(egg)", "inReceptacle takes 2 argument(s)"),
    ] {
        let e = world.compile_goal(&goal.parse().unwrap()).unwrap_err();
        assert!(e.reason.contains(why), "{goal}: {e}");
    }
}

#[test]
fn plan_cli_on_a_problem() {
    let Some((d, p)) = files() else {
        return;
    };
    let run = |extra: &[&str]| {
        let mut args = vec![
            "plan",
            "--model",
            "rules",
            "--domain",
            d.to_str().unwrap(),
            "--problem",
            p.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        roblm(&args)
    };
    let (code, out, err) = run(&["--goal", "put an egg in the microwave"]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(out.contains("plan (validated"), "{out}");
    let (code, out, _) = run(&["--goal", "put an egg in the microwave", "--json"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["achieved"], true);
    let go = v["actions"]
        .as_array()
        .unwrap()
        .iter()
        .find(|a| a["pddl"].as_str().unwrap().starts_with("(GotoLocation"))
        .unwrap();
    assert!(go["pose"]["x"].is_number(), "{go}");
    assert_eq!(
        v["read_goal"],
        "inReceptacle(egg,microwave) !opened(*receptacle)"
    );
    // The problem's own goal, given (oracle).
    let (code, out, _) = run(&[
        "--goal",
        "put an egg in the microwave",
        "--task-goal",
        "--json",
    ]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["goal_source"], "given");
    let (code, _, _) = run(&["--goal", "x", "--context", "everything"]);
    assert_eq!(code, 2);
    let (code, _, _) = run(&["--goal", "x", "--model", "no/such/dir"]);
    assert_eq!(code, 2);
}

/// The warehouse problem `name` planned in the warehouse's own verbs.
fn warehouse(name: &str) -> DomainWorld {
    let dir = common::domain_file("warehouse");
    let verbs = SubgoalVocabulary::from_file(dir.join("verbs.txt")).unwrap();
    let domain = parse_domain_file(dir.join("domain.pddl")).unwrap();
    let problem = parse_problem_file(dir.join(format!("{name}.pddl"))).unwrap();
    DomainWorld::new(domain, problem, std::sync::Arc::new(verbs)).unwrap()
}

/// `steps` run from the initial state and reach `goal` (checked by the validator).
fn assert_reaches(
    world: &DomainWorld,
    goal: &roblm::pddl::ast::Condition,
    steps: &[roblm::pddl::ast::PlanStep],
) -> f64 {
    let problem = world.goal_problem(&world.initial_state(), goal);
    let plan = Plan {
        steps: steps.to_vec(),
    };
    let verdict = roblm::validate::validate(world.domain(), &problem, &plan).unwrap();
    assert!(verdict.is_valid(), "{verdict}");
    verdict.cost().unwrap()
}

#[test]
fn a_warehouse_plans_in_its_own_verbs() {
    let native = || NativeSolver::new(SearchConfig::default());
    let verbs = warehouse("p01").vocabulary();
    for (name, texts, cost) in [
        (
            "p01",
            vec!["at(@crate1,dock) ; 0.Fetch(crate) 1.Deliver(crate,dock)"],
            10.0,
        ),
        (
            "p02",
            vec![
                // Forgets the scans: its chain misses the goal it read.
                "at(@crate1,@dock1) scanned(@crate1) at(@crate2,@dock1) scanned(@crate2) ; \
                 0.Fetch(crate1) 1.Deliver(crate1,dock1) 2.Fetch(crate2) 3.Deliver(crate2,dock1)",
                "at(@crate1,@dock1) scanned(@crate1) at(@crate2,@dock1) scanned(@crate2) ; \
                 0.Fetch(crate2) 1.Scan(crate2) 2.Deliver(crate2,dock1) 3.Fetch(crate1) \
                 4.Scan(crate1) 5.Deliver(crate1,dock1)",
            ],
            23.0,
        ),
        (
            "p03",
            vec![
                "wrapped(@pallet1) at(@pallet1,@dock1) ; 0.GoTo(shelf1) 1.Fetch(pallet1) \
                 2.Scan(pallet1) 3.Wrap(pallet1) 4.Deliver(pallet1,dock1)",
            ],
            20.0,
        ),
    ] {
        let world = warehouse(name);
        let proposer = FixedProposer::from_texts(&texts, &verbs).unwrap();
        let report = Planner::new(proposer, native())
            .plan(&world, &PlanRequest::new("a request"))
            .unwrap();
        assert!(
            report.achieved_without_fallback(),
            "{name}: {:?}",
            report.failure_reason()
        );
        assert_eq!(report.path, PlanPath::Proposal(texts.len() - 1), "{name}");
        let goal = world
            .compile_goal(report.read_goal.as_ref().unwrap())
            .unwrap();
        assert_eq!(assert_reaches(&world, &goal, &report.steps), cost, "{name}");
        assert_eq!(report.cost as f64, cost, "{name}");
    }
    // The problem's own goal, required: planned for even by a candidate that misses it
    // (crate1 is left in the gripper), through the fallback.
    let world = warehouse("p03");
    let proposer =
        FixedProposer::from_texts(&["0.Fetch(pallet1) 1.Wrap(pallet1)"], &verbs).unwrap();
    let report = Planner::new(proposer, native())
        .plan(
            &world,
            &PlanRequest::new("x").require_goal(world.problem_goal().clone()),
        )
        .unwrap();
    assert!(report.achieved() && !report.achieved_without_fallback());
    assert_eq!(report.goal_source, GoalSource::Given);
    assert_reaches(&world, world.problem_goal(), &report.steps);
}

#[test]
fn a_warehouse_refuses_what_its_verbs_do_not_say() {
    let world = warehouse("p02");
    let state = world.initial_state();
    for (subgoal, says) in [
        (
            Subgoal::new("PickupObject", &["crate1"]),
            "PickupObject(crate1): `PickupObject` is not a verb here (one of GoTo, Fetch, Deliver, Scan, Wrap)",
        ),
        (
            Subgoal::new("Deliver", &["crate1"]),
            "Deliver(crate1): Deliver takes 2 argument(s)",
        ),
        (Subgoal::new("Fetch", &["forklift"]), "Fetch(forklift): "),
    ] {
        let refusal = world.compile(&state, &subgoal, None).unwrap_err();
        assert!(refusal.reason.starts_with(says), "{}", refusal.reason);
    }
    // A type means any of its instances, an object itself.
    let any_crate = world
        .compile(&state, &Subgoal::new("Scan", &["crate"]), None)
        .unwrap();
    let text = format!("{any_crate:?}");
    assert!(text.contains("crate1") && text.contains("crate2"), "{text}");
    let one = world
        .compile(&state, &Subgoal::new("Scan", &["crate2"]), None)
        .unwrap();
    let text = format!("{one:?}");
    assert!(
        !text.contains("crate1") && text.contains("crate2"),
        "{text}"
    );
    // A vocabulary with a verb of no meaning is no domain world's.
    let dir = common::domain_file("warehouse");
    let bare: SubgoalVocabulary = "GoTo(place)".parse().unwrap();
    let e = DomainWorld::new(
        parse_domain_file(dir.join("domain.pddl")).unwrap(),
        parse_problem_file(dir.join("p01.pddl")).unwrap(),
        std::sync::Arc::new(bare),
    )
    .unwrap_err();
    assert!(e.reason.contains("`GoTo` has no meaning"), "{e}");
}

/// Plans `request` in a scene world with the rule proposer; the plan is re-checked by
/// the validator against the goal read, and its steps returned in the scene's names.
fn plan_in_scene(world: &SceneWorld, request: &str) -> Vec<serde_json::Value> {
    let planner = Planner::new(
        RuleProposer::new(),
        NativeSolver::new(SearchConfig::default()),
    );
    let report = planner.plan(world, &PlanRequest::new(request)).unwrap();
    assert!(
        report.achieved_without_fallback(),
        "{request}: {:?}",
        report.failure_reason()
    );
    let goal = world
        .compile_goal(report.read_goal.as_ref().unwrap())
        .unwrap();
    let problem = world.goal_problem(&world.initial_state(), &goal);
    let plan = Plan {
        steps: report.steps.clone(),
    };
    let verdict = roblm::validate::validate(world.domain(), &problem, &plan).unwrap();
    assert!(verdict.is_valid(), "{request}: {verdict}");
    world.scene_steps(&report.steps)
}

fn args_of(steps: &[serde_json::Value]) -> Vec<String> {
    steps
        .iter()
        .map(|s| {
            let args: Vec<&str> = s["args"]
                .as_array()
                .unwrap()
                .iter()
                .map(|a| a.as_str().unwrap())
                .collect();
            format!("{} {}", s["action"].as_str().unwrap(), args.join(", "))
        })
        .collect()
}

#[test]
fn a_scene_world_plans_in_a_hand_written_scene_with_a_navigation_graph() {
    let world = SceneWorld::from_json_file(common::data("scene/living_room.json")).unwrap();
    // The keys are in the drawer of the side table, reached from its place.
    let keys = args_of(&plan_in_scene(&world, "Put the keys on the coffee table."));
    assert_eq!(
        keys,
        [
            "GotoLocation agent, hall, by the side table",
            "PickupObjectInReceptacle1 agent, by the side table, keys, drawer",
            "GotoLocation agent, by the side table, by the sofa",
            "PutObjectInReceptacle1 agent, by the sofa, KeyChainType, keys, coffee table",
        ]
    );
    // Two pillows: both of them, each carried once (costs are the graph's shortest paths).
    let pillows = args_of(&plan_in_scene(&world, "Put both pillows on the armchair."));
    assert_eq!(pillows.len(), 8, "{pillows:?}");
    assert!(
        pillows.iter().any(|s| s.contains("red pillow"))
            && pillows.iter().any(|s| s.contains("blue pillow"))
    );
    // The lamp is switched on where it stands, with the book in hand.
    let look = args_of(&plan_in_scene(
        &world,
        "Examine the book by the light of the floor lamp.",
    ));
    assert!(
        look.iter().any(|s| s.starts_with("ToggleObject")),
        "{look:?}"
    );
    assert!(look.iter().any(|s| s.contains("novel")), "{look:?}");
}

#[test]
fn a_scene_world_plans_in_the_shipped_kitchen() {
    let world =
        SceneWorld::from_json_file(common::domain_file("household/scenes/kitchen.json")).unwrap();
    let wash = args_of(&plan_in_scene(&world, "Put a washed apple on the table."));
    assert!(
        wash.iter()
            .any(|s| s.starts_with("CleanObject agent, near sinkbasin_1, sinkbasin_1, apple_1")),
        "{wash:?}"
    );
    // On the table itself, not in the bowl that stands there.
    assert_eq!(
        wash.last().map(String::as_str),
        Some("PutObjectInReceptacle1 agent, near diningtable_1, AppleType, apple_1, diningtable_1"),
        "{wash:?}"
    );
    let heat = args_of(&plan_in_scene(
        &world,
        "Heat the egg and put it on the counter.",
    ));
    assert!(
        heat.iter()
            .any(|s| s
                .starts_with("PickupObjectInReceptacle1 agent, near fridge_1, egg_1, fridge_1")),
        "{heat:?}"
    );
    // The mug is in the closed cabinet and dirty: washed on its way to the counter.
    let mug = args_of(&plan_in_scene(&world, "Put a clean mug on the counter."));
    assert!(
        mug.iter()
            .any(|s| s.starts_with("CleanObject agent, near sinkbasin_1, sinkbasin_1, mug_1")),
        "{mug:?}"
    );
    // A request for what the scene lacks is refused, not planned.
    let planner = Planner::new(
        RuleProposer::new(),
        NativeSolver::new(SearchConfig::default()),
    );
    let r = planner
        .plan(
            &world,
            &PlanRequest::new("Put a mug in the coffee machine."),
        )
        .unwrap();
    assert!(!r.achieved());
    assert_eq!(
        r.failure_reason().unwrap(),
        "goal refused: no coffeemachine in this scene"
    );
}

#[test]
fn bad_scenes_are_refused_by_field() {
    let text = std::fs::read_to_string(common::data("scene/living_room.json")).unwrap();
    let base: serde_json::Value = serde_json::from_str(&text).unwrap();
    let domain = roblm::household::domain().unwrap();
    type Mutation = Box<dyn Fn(&mut serde_json::Value)>;
    let cases: Vec<(&str, Mutation)> = vec![
        (
            "nodes[3].type: unknown type `Spaceship`",
            Box::new(|v| v["nodes"][3]["type"] = "Spaceship".into()),
        ),
        (
            "nodes[0].on: `Sofa` is not something that switches on and off",
            Box::new(|v| v["nodes"][0]["on"] = true.into()),
        ),
        (
            "nodes[10].sliced: `Book` is not something that can be sliced",
            Box::new(|v| v["nodes"][10]["sliced"] = true.into()),
        ),
        (
            "nodes[2].open: `ArmChair` is not something that opens",
            Box::new(|v| v["nodes"][2]["open"] = true.into()),
        ),
        (
            "nodes[3].parent: the parents form a cycle of 2 nodes",
            Box::new(|v| v["nodes"][3]["parent"] = "drawer".into()),
        ),
        (
            "nodes[7].parent: a Pillow cannot be in or on a Book (`novel`)",
            Box::new(|v| v["nodes"][7]["parent"] = "novel".into()),
        ),
        (
            "navigation.paths[1].to: `porch` is not the name of a place",
            Box::new(|v| v["navigation"]["paths"][1]["to"] = "porch".into()),
        ),
        (
            "navigation.places[2].reaches[0]: `tv` is not the name of a node",
            Box::new(|v| v["navigation"]["places"][2]["reaches"][0] = "tv".into()),
        ),
        (
            "navigation.paths[0].cost: must be a whole number",
            Box::new(|v| v["navigation"]["paths"][0]["cost"] = 2.5.into()),
        ),
        (
            "agent.place: `attic` is not the name of a place",
            Box::new(|v| v["agent"]["place"] = "attic".into()),
        ),
        (
            "navigation.places[3]: `by the side table` cannot be reached from",
            Box::new(|v| {
                let paths = v["navigation"]["paths"].as_array_mut().unwrap();
                paths
                    .retain(|p| p["to"] != "by the side table" && p["from"] != "by the side table");
            }),
        ),
        (
            "navigation.places[1]: `by the sofa` cannot reach the agent's place",
            Box::new(|v| {
                v["navigation"]["paths"][0]["one_way"] = true.into();
                v["navigation"]["paths"][2]["one_way"] = true.into();
                v["navigation"]["paths"][3]["one_way"] = true.into();
            }),
        ),
    ];
    for (says, mutate) in cases {
        let mut v = base.clone();
        mutate(&mut v);
        let e = roblm::scene::Scene::from_json_str(&v.to_string(), "s.json")
            .map_err(|e| e.to_string())
            .and_then(|scene| {
                SceneWorld::new(domain.clone(), scene, "s.json")
                    .map(|_| ())
                    .map_err(|e| e.to_string())
            })
            .unwrap_err();
        assert!(e.starts_with(&format!("s.json: {says}")), "{says}\n{e}");
    }
    // A scene too big to write every distance of is refused before anything is built.
    let mut v = base.clone();
    v.as_object_mut().unwrap().remove("navigation");
    v["agent"].as_object_mut().unwrap().remove("place");
    let nodes = v["nodes"].as_array_mut().unwrap();
    for i in 0..2000 {
        nodes.push(serde_json::json!({"name": format!("box {i}"), "type": "Box", "position": [0, 0, i % 7]}));
    }
    let scene = roblm::scene::Scene::from_json_str(&v.to_string(), "s.json").unwrap();
    let e = SceneWorld::new(domain.clone(), scene, "s.json")
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("s.json: nodes: 2007 locations"), "{e}");
    // Numbers JSON cannot hold are a parse error with line and column.
    let huge = text.replacen("[0.0, 0.4, 0.5]", "[1e999, 0.4, 0.5]", 1);
    let e = roblm::scene::Scene::from_json_str(&huge, "s.json")
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("s.json: ") && e.contains("line"), "{e}");
}

#[test]
fn roblm_plan_scene_names_the_steps_as_the_scene_does() {
    let run = |scene: &std::path::Path, goal: &str, json: bool| {
        let mut args = vec![
            "plan",
            "--model",
            "rules",
            "--scene",
            scene.to_str().unwrap(),
            "--goal",
            goal,
        ];
        if json {
            args.push("--json");
        }
        roblm(&args)
    };
    let scene = common::data("scene/living_room.json");
    let (code, out, err) = run(&scene, "Put the keys on the coffee table.", true);
    assert_eq!(code, 0, "{out}{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["achieved"], true);
    let last = v["actions"].as_array().unwrap().last().unwrap().clone();
    assert_eq!(
        last["args"],
        serde_json::json!([
            "agent",
            "by the sofa",
            "KeyChainType",
            "keys",
            "coffee table"
        ])
    );
    let (code, out, _) = run(&scene, "Put the keys on the coffee table.", false);
    assert_eq!(code, 0);
    assert!(
        out.contains("plan (validated against the goal read"),
        "{out}"
    );
    // Not achievable: exit 1 with the reason; a bad scene: exit 2 naming the field.
    let (code, _, err) = run(&scene, "Put the keys in the fridge.", false);
    assert_eq!(code, 1);
    assert!(err.contains("no fridge in this scene"), "{err}");
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.json");
    let text = std::fs::read_to_string(&scene)
        .unwrap()
        .replacen("\"Sofa\"", "\"Spaceship\"", 1);
    std::fs::write(&bad, text).unwrap();
    let (code, out, err) = run(&bad, "Put the keys on the sofa.", false);
    assert_eq!(code, 2, "{out}{err}");
    assert!(
        err.contains("nodes[0].type: unknown type `Spaceship`"),
        "{err}"
    );
    assert!(out.is_empty(), "{out}");
}

/// A sub-plan's check on the world's compiled form agrees with a full validation of the
/// written-out problem: the reference plan passes both, a plan one step short, a plan
/// with a step that does not apply and a plan from another state fail both.
#[test]
fn sub_plan_checks_on_the_compiled_world_agree_with_full_validation() {
    let world = warehouse("p01");
    let dir = common::domain_file("warehouse");
    let plan = roblm::pddl::parse_plan_file(dir.join("p01.plan"))
        .unwrap()
        .steps;
    let start = world.initial_state();
    let goal = world.problem_goal().clone();
    let verdicts = |state: &_, steps: &[roblm::pddl::ast::PlanStep]| {
        let compiled = world.check_sub_plan(state, &goal, steps);
        let full = world.check_plan(&world.goal_problem(state, &goal), steps);
        assert_eq!(
            compiled.is_ok(),
            full.is_ok(),
            "{compiled:?} against {full:?}"
        );
        compiled
    };
    assert!(verdicts(&start, &plan).is_ok());
    let short = verdicts(&start, &plan[..plan.len() - 1]).unwrap_err();
    assert!(short.reason.contains("goal"), "{}", short.reason);
    let mut swapped = plan.clone();
    swapped.swap(0, plan.len() - 1);
    assert!(verdicts(&start, &swapped).is_err());
    // From the state after the first step, the whole plan no longer applies.
    let after = world.advance(&start, None, &plan[..1]).unwrap();
    assert!(verdicts(&after, &plan).is_err());
    assert!(verdicts(&after, &plan[1..]).is_ok());
}
