//! The planner on rebuilt ALFRED trajectories: the shipped demo kitchen (always) and a few
//! `valid_seen` and test-split trajectories (with `../shared`). The planner reads each
//! request's goal itself; every plan is re-checked by the validator against the
//! trajectory's task problem afterwards; `roblm plan --traj` reports as documented.

use crate::common;

use std::path::{Path, PathBuf};
use std::process::Command;

use roblm::alfred::{Library, Trajectory};
use roblm::pddl::ast::{Condition, PlanStep};
use roblm::pddl::Plan;
use roblm::pipeline::rules::RuleProposer;
use roblm::pipeline::{AlfredWorld, ContextMode, GoalSource, PlanRequest, Planner, World};
use roblm::search::SearchConfig;
use roblm::solver::native::NativeSolver;
use roblm::subgoal::FixedProposer;

const DEMO: &str = "domains/household/scenes/demo/pick_clean_then_place_in_recep-Apple-None-DiningTable-90/trial_demo_kitchen/traj_data.json";
const DEMO_LAYOUTS: &str = "domains/household/scenes/layouts";

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn world(traj: &Path, layouts: &Path) -> AlfredWorld {
    let w = Library::new(layouts).world(traj).unwrap();
    AlfredWorld::new(w).unwrap()
}

/// The trajectory's task goal over its world (the dataset's answer, for scoring).
fn task_goal(world: &AlfredWorld) -> Condition {
    world.dataset_goal().unwrap().unwrap().1
}

/// `steps` reach the trajectory's task goal from the initial state.
fn assert_valid(world: &AlfredWorld, steps: &[PlanStep]) {
    let problem = world.goal_problem(&world.initial_state(), &task_goal(world));
    let plan = Plan {
        steps: steps.to_vec(),
    };
    let verdict = roblm::validate::validate(world.domain(), &problem, &plan).unwrap();
    assert!(verdict.is_valid(), "{verdict}");
}

/// The report's plan reaches the goal it read, from the initial state (checked by the
/// validator, apart from the planner's own check).
fn assert_serves_read_goal(world: &AlfredWorld, r: &roblm::pipeline::PlanReport) {
    let read = r.read_goal.as_ref().expect("a goal was read");
    let goal = world.compile_goal(read).unwrap();
    let problem = world.goal_problem(&world.initial_state(), &goal);
    let plan = Plan {
        steps: r.steps.clone(),
    };
    let verdict = roblm::validate::validate(world.domain(), &problem, &plan).unwrap();
    assert!(verdict.is_valid(), "{read}: {verdict}");
}

fn native() -> NativeSolver {
    NativeSolver::new(SearchConfig::default())
}

/// Every `step`-th `valid_seen` trajectory with its rebuilt world (no task goal
/// required); `None` without `../shared`.
fn valid_seen_worlds(
    step: usize,
) -> Option<impl Iterator<Item = (PathBuf, Trajectory, AlfredWorld)>> {
    let shared = common::shared_dir()?;
    let split = shared.join("alfred/json_2.1.0/valid_seen");
    let files = roblm::alfred::dataset::trajectory_files(&split, None).unwrap();
    let mut library = Library::new(&shared.join("alfred/layouts"));
    Some(files.into_iter().step_by(step).map(move |file| {
        let trajectory = Trajectory::load(&file).unwrap();
        let world = AlfredWorld::new(library.world_of(&file, &trajectory).unwrap()).unwrap();
        (file, trajectory, world)
    }))
}

#[test]
fn the_demo_kitchen_request_is_planned_and_validated() {
    let w = world(&root().join(DEMO), &root().join(DEMO_LAYOUTS))
        .with_context(roblm::pipeline::ContextSource::default().with_mode(ContextMode::Graph));
    let planner = Planner::new(RuleProposer::new(), native());
    let request = PlanRequest::new("Put a washed apple on the table.");
    let r = planner.plan(&w, &request).unwrap();
    assert!(r.achieved_without_fallback(), "{:?}", r.failure_reason());
    assert_eq!(r.goal_source, GoalSource::Read);
    // The goal read is the kitchen's own task goal.
    let (dataset, _) = w.dataset_goal().unwrap().unwrap();
    assert!(r.read_goal.as_ref().unwrap().equivalent(&dataset));
    assert_eq!(r.subgoals.len(), 6);
    assert!(!r.context.is_empty());
    assert_valid(&w, &r.steps);
    // The robot's view: ALFRED actions with AI2-THOR ids and poses.
    let actions = w.robot_json(&r.steps);
    let actions = actions.as_array().unwrap();
    assert_eq!(actions.len(), r.steps.len());
    let pickup = actions
        .iter()
        .find(|a| a["action"] == "PickupObject")
        .unwrap();
    assert!(pickup["object_id"].as_str().unwrap().starts_with("Apple|"));
    assert!(pickup["pose"]["x"].is_number() && pickup["pose"]["horizon"].is_number());
    assert!(w.locations_json(&r.steps).as_object().unwrap().len() >= 2);
}

#[test]
fn an_absent_type_is_refused_with_the_reason() {
    let w = world(&root().join(DEMO), &root().join(DEMO_LAYOUTS));
    let planner = Planner::new(RuleProposer::new(), native());
    let r = planner
        .plan(&w, &PlanRequest::new("put the apple on the sofa"))
        .unwrap();
    assert!(!r.achieved());
    assert!(r.steps.is_empty());
    let reason = r.failure_reason().unwrap();
    assert!(reason.ends_with("no sofa in this scene"), "{reason}");
}

#[test]
fn a_proposal_that_misses_its_goal_falls_back_to_it() {
    let w = world(&root().join(DEMO), &root().join(DEMO_LAYOUTS));
    // The goal read is right, the subgoals forget to wash the apple.
    let wrong = FixedProposer::from_texts(&[
        "inReceptacle(apple,diningtable) isClean(apple) !opened(*receptacle) ; \
         0.GotoLocation(apple) 1.PickupObject(apple) 2.GotoLocation(diningtable) 3.PutObject(apple,diningtable)",
    ], &roblm::household::vocabulary())
    .unwrap();
    let planner = Planner::new(wrong, native());
    let r = planner.plan(&w, &PlanRequest::new("x")).unwrap();
    // Placed but not washed: the chained plan misses its goal, the fallback reaches it.
    assert!(r.achieved());
    assert!(!r.achieved_without_fallback());
    assert_eq!(r.goal_source, GoalSource::Read);
    assert_valid(&w, &r.steps);

    // The same subgoals without a goal are accepted unchecked; given the dataset's goal
    // (an oracle), the planner falls back to that instead.
    let plain = roblm::subgoal::parse_plan(
        "0.GotoLocation(apple) 1.PickupObject(apple) 2.GotoLocation(diningtable) 3.PutObject(apple,diningtable)",
        &roblm::household::vocabulary(),
    )
    .unwrap();
    let planner = Planner::new(FixedProposer::single(plain), native());
    let r = planner.plan(&w, &PlanRequest::new("x")).unwrap();
    assert!(r.achieved_without_fallback());
    assert_eq!(r.goal_source, GoalSource::Unchecked);
    let r = planner
        .plan(&w, &PlanRequest::new("x").require_goal(task_goal(&w)))
        .unwrap();
    assert!(r.achieved() && !r.achieved_without_fallback());
    assert_eq!(r.goal_source, GoalSource::Given);
    assert_valid(&w, &r.steps);
}

#[test]
fn plan_cli_on_the_demo_trajectory() {
    let bin = env!("CARGO_BIN_EXE_roblm");
    let out = Command::new(bin)
        .current_dir(root())
        .args([
            "plan",
            "--model",
            "rules",
            "--traj",
            DEMO,
            "--layouts",
            DEMO_LAYOUTS,
        ])
        .args(["--goal", "Put a washed apple on the table.", "--json"])
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["achieved"], true);
    assert_eq!(
        v["read_goal"],
        "inReceptacle(apple,diningtable) isClean(apple) !opened(*receptacle)"
    );
    assert_eq!(v["goal_source"], "read");
    // The rule proposer's subgoals go where the apple is: no detour.
    assert_eq!(v["detour"], 0);
    assert!(v["actions"]
        .as_array()
        .unwrap()
        .iter()
        .any(|a| a["action"] == "CleanObject"
            && a["receptacle_id"]
                .as_str()
                .is_some_and(|r| r.contains("Sink"))));
    assert!(v["locations"]
        .as_object()
        .unwrap()
        .values()
        .all(|p| p["rotation"].is_number()));

    let out = Command::new(bin)
        .current_dir(root())
        .args([
            "plan",
            "--model",
            "rules",
            "--traj",
            DEMO,
            "--layouts",
            DEMO_LAYOUTS,
        ])
        .args(["--goal", "put the apple on the sofa"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no sofa in this scene"));

    let out = Command::new(bin)
        .current_dir(root())
        .args([
            "plan",
            "--model",
            "rules",
            "--traj",
            "nonexistent.json",
            "--layouts",
            DEMO_LAYOUTS,
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn expert_chains_on_valid_seen_reach_the_task_goal() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let split = shared.join("alfred/json_2.1.0/valid_seen");
    let layouts = shared.join("alfred/layouts");
    let files = roblm::alfred::dataset::trajectory_files(&split, None).unwrap();
    let mut lib = Library::new(&layouts);
    let mut achieved = 0;
    let picked: Vec<&PathBuf> = files.iter().step_by(files.len() / 4).take(4).collect();
    for file in &picked {
        let t = Trajectory::load(file).unwrap();
        let Ok(expert) = t.expert_subgoals(file) else {
            continue;
        };
        let w = lib.world_of(file, &t).unwrap();
        let w = AlfredWorld::new(w).unwrap();
        let planner = Planner::new(FixedProposer::single(expert), native());
        let request = PlanRequest::new("expert").require_goal(task_goal(&w));
        let r = planner.plan(&w, &request).unwrap();
        if r.achieved() {
            assert_valid(&w, &r.steps);
        }
        achieved += usize::from(r.achieved_without_fallback());
    }
    assert!(
        achieved + 1 >= picked.len(),
        "{achieved} of {}",
        picked.len()
    );
}

/// The detours the planner's selection counts are the proposal's own mistakes: ALFRED's
/// expert plans, replayed in the rebuilt worlds of every 10th `valid_seen` trajectory,
/// reach their subgoals where and how they say (no move before a pickup, no object
/// swapped), but for the few whose objects the rebuilt scene places elsewhere.
#[test]
fn expert_plans_take_no_detours() {
    let Some(worlds) = valid_seen_worlds(10) else {
        return;
    };
    let (mut chained, mut straight) = (0, 0);
    for (file, t, w) in worlds {
        let Ok(expert) = t.expert_subgoals(&file) else {
            continue;
        };
        let planner = Planner::new(FixedProposer::single(expert), native());
        let request = PlanRequest::new("expert").require_goal(task_goal(&w));
        let r = planner.plan(&w, &request).unwrap();
        if !r.achieved_without_fallback() {
            continue;
        }
        assert_valid(&w, &r.steps);
        chained += 1;
        if r.detour == 0 {
            straight += 1;
        } else {
            eprintln!("{}: {} detour steps", file.display(), r.detour);
        }
    }
    eprintln!("{straight} of {chained} expert chains without detour");
    assert!(chained >= 20, "{chained}");
    assert!(straight * 10 >= chained * 9, "{straight} of {chained}");
}

/// The typed plan grammar (each argument kept to the scene types that afford it) must
/// not rule out what ALFRED's experts do: every expert plan of every 4th `valid_seen`
/// trajectory that the untyped grammar over its scene's types accepts, the typed one
/// accepts too. (A few experts go to a receptacle the rebuilt scene lacks, such as a
/// garbage can holding the object; both grammars refuse those.)
#[test]
fn the_typed_grammar_accepts_every_expert_plan() {
    use roblm::scene::knowledge::Knowledge;
    use roblm::subgoal::{PlanGrammar, PrefixState};
    let Some(worlds) = valid_seen_worlds(4) else {
        return;
    };
    let (mut checked, mut untyped_refused) = (0, 0);
    for (file, trajectory, world) in worlds {
        let Ok(samples) = trajectory.samples(&file) else {
            continue; // a data error in the expert plan (counted by `alfred check`)
        };
        let types = world.context(&samples[0].goal).unwrap().scene_types;
        let text = roblm::subgoal::format_plan(&samples[0].subgoals);
        if PlanGrammar::new(roblm::household::vocabulary(), &types).check(&text)
            != PrefixState::Complete
        {
            untyped_refused += 1;
            continue;
        }
        let typed =
            PlanGrammar::typed(roblm::household::vocabulary(), &types, Knowledge::builtin());
        assert_eq!(
            typed.check(&text),
            PrefixState::Complete,
            "{}: {text}",
            file.display()
        );
        checked += 1;
    }
    assert!(
        checked >= 50 && untyped_refused <= 10,
        "{checked}, {untyped_refused}"
    );
}

/// Constrained decoding writes goals under the household vocabulary of the scene: every
/// `valid_seen` trajectory's task goal must be one of them, and compile in its world.
#[test]
fn task_goals_are_stated_by_the_scene_s_vocabulary() {
    use roblm::goal::GoalGrammar;
    use roblm::subgoal::PrefixState;
    let Some(worlds) = valid_seen_worlds(1) else {
        return;
    };
    let (mut checked, mut unstated) = (0, Vec::new());
    for (file, trajectory, world) in worlds {
        let context = world.context("").unwrap();
        let task = trajectory.dataset_task().unwrap();
        let goal = roblm::alfred::goal::dataset_goal(&task).unwrap();
        let grammar = GoalGrammar::new(context.goal_vocabulary.unwrap());
        assert_eq!(
            grammar.check(&goal.to_string()),
            PrefixState::Complete,
            "{}: {goal}",
            file.display()
        );
        if world.compile_goal(&goal).is_err() {
            unstated.push(file.display().to_string());
        }
        checked += 1;
    }
    assert_eq!(checked, 251);
    // A few task goals name what the rebuilt scene lacks (a receptacle no plan of its
    // floor plan used): no plan can reach them.
    assert!(unstated.len() <= 3, "{unstated:?}");
}

/// ALFRED's test splits carry no answer: a trajectory of `tests_seen` loads, its world
/// is rebuilt from the layouts and the labelled trajectories of its floor plan, and its
/// first request is planned for with the goal the rule proposer reads.
#[test]
fn an_unlabelled_trajectory_is_planned_for() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let split = shared.join("alfred/json_2.1.0/tests_seen");
    let files = roblm::alfred::dataset::trajectory_files(&split, None).unwrap();
    assert!(files.len() >= 400, "{}", files.len());
    let mut library = Library::new(&shared.join("alfred/layouts"));
    let planner = Planner::new(RuleProposer::new(), native());
    let mut planned = 0;
    for file in files.iter().take(10) {
        let t = Trajectory::load(file).unwrap();
        assert!(t.dataset_task().is_none() && t.expert_steps().is_empty());
        let world = AlfredWorld::new(library.world_of(file, &t).unwrap()).unwrap();
        assert!(world.dataset_goal().is_none());
        let sentence = &t.goal_sentences()[0];
        let r = planner
            .plan(&world, &PlanRequest::new(sentence.clone()))
            .unwrap();
        if r.achieved() {
            planned += 1;
            assert_eq!(r.goal_source, GoalSource::Read);
            let unchecked = world.goal_problem(&world.initial_state(), &Condition::And(Vec::new()));
            world.check_plan(&unchecked, &r.steps).unwrap();
        }
    }
    assert!(planned >= 5, "{planned} of 10");
}

/// Floor plans no labelled trajectory covers: the lamps their layouts list stand by a
/// receptacle in the rebuilt world, so a request to look at something under one is
/// read as toggling it and planned, and the plan is checked against the goal read.
#[test]
fn a_lamp_of_an_unlabelled_floor_plan_is_planned_for() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let split = shared.join("alfred/json_2.1.0/tests_unseen");
    let mut library = Library::new(&shared.join("alfred/layouts"));
    let planner = Planner::new(RuleProposer::new(), native());
    for (trial, sentence, lamp) in [
        // FloorPlan315 (a bedroom) lists a desk lamp, FloorPlan215 (a living room) a
        // floor lamp too; neither has a labelled trajectory.
        (
            "trial_T20190909_074353_686606",
            "Examine the pen under the light of the lamp",
            "desklamp",
        ),
        (
            "trial_T20190908_075703_979386",
            "Examine a credit card by the light of a floor lamp.",
            "floorlamp",
        ),
    ] {
        let file = split.join(trial).join("traj_data.json");
        let t = Trajectory::load(&file).unwrap();
        assert!(t.dataset_task().is_none());
        let world = AlfredWorld::new(library.world_of(&file, &t).unwrap()).unwrap();
        let r = planner.plan(&world, &PlanRequest::new(sentence)).unwrap();
        assert!(
            r.achieved_without_fallback(),
            "{trial}: {:?}",
            r.failure_reason()
        );
        let read = r.read_goal.as_ref().unwrap().to_string();
        assert!(
            read.contains(&format!("isToggled({lamp})")),
            "{trial}: {read}"
        );
        assert_serves_read_goal(&world, &r);
    }
}

/// FloorPlan425's layout lists a sink basin that `-openable.json` leaves out: the
/// rebuilt world assumes one on the countertop, so a request to clean the soap is
/// planned (it was refused: `isClean(soapbar)` cannot hold here), the soap cleaned there.
#[test]
fn a_sink_basin_the_layout_omits_is_assumed_for_cleaning() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let file =
        shared.join("alfred/json_2.1.0/tests_unseen/trial_T20190908_225459_907405/traj_data.json");
    let mut library = Library::new(&shared.join("alfred/layouts"));
    let t = Trajectory::load(&file).unwrap();
    let rebuilt = library.world_of(&file, &t).unwrap();
    assert_eq!(rebuilt.floor_plan, "FloorPlan425");
    let basin = rebuilt
        .receptacles
        .iter()
        .position(|r| r.type_name == "SinkBasin")
        .expect("a sink basin is assumed");
    assert!(
        rebuilt
            .placements
            .iter()
            .all(|p| p.receptacle != Some(basin)),
        "an assumed basin holds nothing"
    );
    let basin_name = rebuilt.receptacles[basin].name.clone();
    let world = AlfredWorld::new(rebuilt).unwrap();
    let planner = Planner::new(RuleProposer::new(), native());
    let r = planner
        .plan(
            &world,
            &PlanRequest::new("Put a clean bar of soap on the counter."),
        )
        .unwrap();
    assert!(r.achieved_without_fallback(), "{:?}", r.failure_reason());
    let clean = r
        .steps
        .iter()
        .find(|s| s.action.as_str().eq_ignore_ascii_case("cleanobject"))
        .expect("the soap is cleaned");
    assert!(
        clean.args.iter().any(|a| a.as_str() == basin_name),
        "{clean:?}"
    );
    assert_serves_read_goal(&world, &r);
}

/// The native solver made to read PDDL problems, as an external solver does, so the
/// planner gives it pruned subgoal problems.
struct ProblemReader(NativeSolver);

impl roblm::solver::SymbolicSolver for ProblemReader {
    fn name(&self) -> &str {
        "native-problems"
    }

    fn solve(
        &self,
        domain: &roblm::pddl::Domain,
        problem: &roblm::pddl::Problem,
        budget: &roblm::search::Budget,
    ) -> Result<roblm::search::SolveReport, roblm::solver::Error> {
        self.0.solve(domain, problem, budget)
    }
}

/// Expert subgoals replayed on rebuilt scenes, `valid_seen` and held-out `train`,
/// with a solver that reads problems: the pruned sub-problems keep a small share of the
/// scene, their plans hold in the full problems (the planner checks that; the final
/// plan is validated here against the task goal once more), and the plans reached are
/// the ones the full sub-problems give.
#[test]
fn pruned_sub_problems_give_plans_valid_in_the_whole_scene() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let root = shared.join("alfred/json_2.1.0");
    let mut files: Vec<PathBuf> =
        roblm::alfred::dataset::trajectory_files(&root.join("valid_seen"), None)
            .unwrap()
            .into_iter()
            .step_by(40)
            .collect();
    files.extend(
        roblm::alfred::dataset::trajectory_files(&root.join("train"), None)
            .unwrap()
            .into_iter()
            .filter(|f| roblm::alfred::dataset::is_held_out(f))
            .step_by(60)
            .take(5),
    );
    let mut library = Library::new(&shared.join("alfred/layouts"));
    let (mut sub_plans, mut pruned, mut kept, mut total, mut requests) = (0, 0, 0, 0, 0);
    let (mut fewest, mut most) = (usize::MAX, 0);
    for file in &files {
        let trajectory = Trajectory::load(file).unwrap();
        let Ok(world) = library.world_of(file, &trajectory) else {
            continue;
        };
        let world = AlfredWorld::new(world).unwrap();
        let Ok(subgoals) = trajectory.expert_subgoals(file) else {
            continue;
        };
        let goal = task_goal(&world);
        let request = PlanRequest::new("expert replay").require_goal(goal);
        let plan = |prune: bool| {
            Planner::new(
                FixedProposer::single(subgoals.clone()),
                ProblemReader(native()),
            )
            .with_options(roblm::pipeline::PlannerOptions::default().with_pruning(prune))
            .plan(&world, &request)
            .unwrap()
        };
        let with = plan(true);
        let without = plan(false);
        assert_eq!(
            with.achieved_without_fallback(),
            without.achieved_without_fallback(),
            "{}",
            file.display()
        );
        if !with.achieved_without_fallback() {
            continue;
        }
        requests += 1;
        assert_valid(&world, &with.steps);
        assert!(without.sub_plans.iter().all(|p| p.pruned.is_none()));
        for p in &with.sub_plans {
            sub_plans += 1;
            if let Some(size) = p.pruned {
                pruned += 1;
                kept += size.kept_objects;
                total += size.total_objects;
                fewest = fewest.min(size.kept_objects);
                most = most.max(size.kept_objects);
            }
        }
    }
    assert!(
        requests >= 8,
        "{requests} expert replays reached their goal"
    );
    // Nearly every sub-problem is pruned and keeps a small part of its scene.
    assert!(
        pruned * 10 >= sub_plans * 9,
        "{pruned} of {sub_plans} pruned"
    );
    assert!(kept * 4 <= total, "{kept} of {total} objects kept");
    eprintln!(
        "{requests} replays: {pruned} of {sub_plans} sub-problems pruned, {kept} of {total} \
         objects kept ({fewest} to {most} a sub-problem)"
    );
}
