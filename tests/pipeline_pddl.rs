//! The planner on PDDL problems: a real ALFRED problem (`problem_0_0.pddl`, an egg to
//! put in the microwave) through the household PDDL world (goals read from requests
//! compile over the problem's instances, chained plans validate against the problem's
//! own goal, wrong proposals fall back, `roblm plan --problem` reports as documented),
//! and the warehouse domain through a domain world in its own verbs.

mod common;

use std::path::PathBuf;
use std::process::Command;

use roblm::household::HouseholdAction;
use roblm::pddl::{parse_domain_file, parse_problem_file, Plan};
use roblm::pipeline::rules::RuleProposer;
use roblm::pipeline::{DomainWorld, GoalSource, PddlWorld, PlanPath, PlanRequest, Planner, World};
use roblm::search::SearchConfig;
use roblm::solver::native::NativeSolver;
use roblm::subgoal::{FixedProposer, Subgoal, SubgoalVocabulary};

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
        let out = Command::new(env!("CARGO_BIN_EXE_roblm"))
            .args(&args)
            .output()
            .unwrap();
        (
            out.status.code().unwrap_or(-1),
            String::from_utf8_lossy(&out.stdout).into_owned(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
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
    let (any_crate, _) = world
        .compile(&state, &Subgoal::new("Scan", &["crate"]), None)
        .unwrap();
    let text = format!("{any_crate:?}");
    assert!(text.contains("crate1") && text.contains("crate2"), "{text}");
    let (one, _) = world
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
