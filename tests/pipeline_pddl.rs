//! The planner on a real ALFRED PDDL problem (`problem_0_0.pddl`, an egg to put in the
//! microwave) through the household PDDL world: goals read from requests compile over the
//! problem's instances, chained plans validate against the problem's own goal, wrong
//! proposals fall back, and `roblm plan --problem` reports as documented.

mod common;

use std::path::PathBuf;
use std::process::Command;

use roblm::pddl::{parse_domain_file, parse_problem_file, Plan};
use roblm::pipeline::rules::RuleProposer;
use roblm::pipeline::{GoalSource, PddlWorld, PlanPath, PlanRequest, Planner, World};
use roblm::search::SearchConfig;
use roblm::solver::native::NativeSolver;
use roblm::subgoal::{FixedProposer, Subgoal, SubgoalAction};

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
        Subgoal::new(SubgoalAction::GotoLocation, &["egg"]),
        Subgoal::new(SubgoalAction::PickupObject, &["egg"]),
        Subgoal::new(SubgoalAction::GotoLocation, &["microwave"]),
        Subgoal::new(SubgoalAction::PutObject, &["egg", "microwave"]),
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
    let wrong = FixedProposer::from_texts(&["inReceptacle(egg,microwave) !opened(*receptacle) ; \
         0.GotoLocation(egg) 1.PickupObject(egg) 2.PutObject(egg,sofa)"])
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
