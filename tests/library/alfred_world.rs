//! ALFRED worlds rebuilt from real trajectories: conversion to PDDL, the floor-plan map,
//! the scene, subgoal compilation rules and chaining (plans applied with the validator).

use crate::common;

use std::path::{Path, PathBuf};

use roblm::alfred::dataset::DiscreteAction;
use roblm::alfred::{Episode, Error, FloorPlanIndex, Layout, Library, Trajectory};
use roblm::household::HouseholdAction;
use roblm::pddl::ast::{Name, PlanStep, Span};
use roblm::subgoal::Subgoal;

const LOOK_AT: &str = "valid_seen/look_at_obj_in_light-AlarmClock-None-DeskLamp-323/trial_T20190909_044715_250790/traj_data.json";
const SIMPLE: &str = "valid_seen/pick_and_place_simple-Book-None-SideTable-329/trial_T20190908_050633_745514/traj_data.json";
const MOVABLE: &str = "valid_seen/pick_and_place_with_movable_recep-AppleSliced-Pan-CounterTop-8/trial_T20190909_002950_338362/traj_data.json";
const CLEAN: &str = "valid_seen/pick_clean_then_place_in_recep-AppleSliced-None-DiningTable-27/trial_T20190907_151802_277016/traj_data.json";
const COOL: &str = "valid_seen/pick_cool_then_place_in_recep-Apple-None-CounterTop-14/trial_T20190909_044933_815840/traj_data.json";
const HEAT: &str = "valid_seen/pick_heat_then_place_in_recep-Apple-None-DiningTable-26/trial_T20190907_060234_011675/traj_data.json";
const TWO: &str = "valid_seen/pick_two_obj_and_place-AlarmClock-None-Dresser-305/trial_T20190907_165826_194855/traj_data.json";
const EMPTY_ARG: &str = "train/pick_clean_then_place_in_recep-Cloth-None-Drawer-416/trial_T20190908_040609_717998/traj_data.json";

fn paths() -> Option<(PathBuf, PathBuf)> {
    let shared = common::shared_dir()?;
    Some((
        shared.join("alfred/json_2.1.0"),
        shared.join("alfred/layouts"),
    ))
}

fn step(action: &str, args: &[&str]) -> PlanStep {
    PlanStep {
        action: Name::new(action),
        args: args.iter().map(|a| Name::new(*a)).collect(),
        span: Span::default(),
    }
}

/// The first argument of the fact `predicate(first, ...)` whose argument `at` is `name`.
fn fact_arg(e: &Episode, predicate: &str, at: usize, name: &str, want: usize) -> Option<String> {
    e.state()
        .with(predicate)
        .find(|f| f.args.get(at).map(String::as_str) == Some(name))
        .and_then(|f| f.args.get(want).cloned())
}

fn agent_at(e: &Episode) -> String {
    fact_arg(e, "atLocation", 0, "agent1", 1).expect("agent has a location")
}

/// A hand-written plan for the goal forms of pickup and put (test oracle, no search).
fn hand_plan(e: &Episode, goal: &roblm::household::CompiledSubgoal) -> Vec<PlanStep> {
    let mut steps = Vec::new();
    let here = agent_at(e);
    match HouseholdAction::of(&goal.subgoal).expect("a household verb") {
        HouseholdAction::PickupObject => {
            let x = goal.target().expect("a pickup names its object");
            let l = fact_arg(e, "objectAtLocation", 0, x, 1).expect("object has a location");
            if l != here {
                steps.push(step("GotoLocation", &["agent1", &here, &l]));
            }
            match fact_arg(e, "inReceptacle", 0, x, 1) {
                Some(r) => steps.push(step("PickupObjectInReceptacle1", &["agent1", &l, x, &r])),
                None => steps.push(step("PickupObjectNoReceptacle", &["agent1", &l, x])),
            }
        }
        HouseholdAction::PutObject => {
            let x = goal.target().expect("a put names its object");
            let r = goal.receptacle().expect("put has a receptacle");
            let l = fact_arg(e, "receptacleAtLocation", 0, r, 1).expect("receptacle location");
            if l != here {
                steps.push(step("GotoLocation", &["agent1", &here, &l]));
            }
            let ot = fact_arg(e, "objectType", 0, x, 1).expect("object type");
            steps.push(step("PutObjectInReceptacle1", &["agent1", &l, &ot, x, r]));
        }
        other => panic!("no hand plan for {other}"),
    }
    steps
}

#[test]
fn every_task_type_converts_and_round_trips_through_pddl() {
    let Some((data, layouts)) = paths() else {
        return;
    };
    let mut lib = Library::new(&layouts);
    let domain = roblm::alfred::domain().expect("household domain parses");
    for rel in [LOOK_AT, SIMPLE, MOVABLE, CLEAN, COOL, HEAT, TWO] {
        let file = data.join(rel);
        let world = lib.world(&file).unwrap_or_else(|e| panic!("{rel}: {e}"));
        assert!(!world.receptacles.is_empty(), "{rel}");
        assert!(world.objects.iter().any(|o| o.movable), "{rel}");
        for o in &world.objects {
            assert!(
                o.location < world.locations.len(),
                "{rel}: {} unplaced",
                o.name
            );
        }
        assert_eq!(world.distances.len(), world.locations.len());
        assert!(world.distances.iter().enumerate().all(|(i, r)| r[i] == 0));

        let episode = Episode::new(world).unwrap();
        let problem = episode.dataset_problem().unwrap().unwrap();
        let text = roblm::pddl::write_problem(&problem);
        let back = roblm::pddl::parse_problem(&text, rel).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(back.objects.len(), problem.objects.len(), "{rel}");
        assert_eq!(back.goal, problem.goal, "{rel}");
        roblm::validate::World::new(&domain, &back).unwrap_or_else(|e| panic!("{rel}: {e}"));
        assert!(
            !episode.holds(&problem.goal),
            "{rel}: task goal true before acting"
        );
    }
}

/// The look-at trajectory with an index of its floor plan that holds it alone.
fn look_at_alone(
    data: &Path,
    layouts: &Path,
) -> (
    PathBuf,
    Trajectory,
    Layout,
    roblm::alfred::types::TypeTable,
    FloorPlanIndex,
) {
    let file = data.join(LOOK_AT);
    let t = Trajectory::load(&file).unwrap();
    let layout = Layout::load(layouts, &t.scene.floor_plan).unwrap();
    let types = roblm::alfred::types::TypeTable::default();
    let index = FloorPlanIndex::new(layout.clone(), [(file.as_path(), &t)], &types);
    (file, t, layout, types, index)
}

#[test]
fn a_trajectorys_own_plan_never_enters_its_map() {
    let Some((data, layouts)) = paths() else {
        return;
    };
    let (file, t, _, _, index) = look_at_alone(&data, &layouts);
    let own = index.map_for(&file);
    // The desk lamp is known only from this trajectory's ToggleObject step: its own map
    // only assumes one, by a receptacle, never where the plan found it.
    let seen = t
        .expert_steps()
        .iter()
        .find_map(|s| {
            s.planner_action
                .object_id
                .clone()
                .filter(|o| o.starts_with("DeskLamp|"))
        })
        .unwrap();
    assert!(own
        .statics
        .iter()
        .all(|s| s.assumed_on.is_some() && s.id != seen));
    assert!(own.receptacles.iter().all(|r| r.from_layout));
    assert!(own.supports.is_empty());
    let other = index.map_for(Path::new("some/other/traj_data.json"));
    assert!(other
        .statics
        .iter()
        .any(|s| s.type_name == "DeskLamp" && s.id == seen && s.assumed_on.is_none()));
    assert_eq!(
        other
            .statics
            .iter()
            .filter(|s| s.type_name == "DeskLamp")
            .count(),
        1
    );
    assert!(!other.supports.is_empty());
}

/// A lamp the layout lists but no other plan saw stands by a receptacle, so the task of
/// looking at something under it can be solved in the world rebuilt without its plan.
#[test]
fn a_lamp_no_plan_saw_is_assumed_and_the_task_can_be_solved() {
    let Some((data, layouts)) = paths() else {
        return;
    };
    let (file, t, layout, types, index) = look_at_alone(&data, &layouts);
    let map = index.map_for(&file);
    let lamp = map
        .statics
        .iter()
        .find(|s| s.type_name == "DeskLamp")
        .expect("the layout lists a desk lamp");
    let support = map
        .receptacles
        .iter()
        .find(|r| Some(&r.id) == lamp.assumed_on.as_ref())
        .unwrap();
    assert!(["SideTable", "Dresser", "Desk"].contains(&support.type_name.as_str()));
    assert_eq!(lamp.pose, support.pose);

    let world = roblm::alfred::TrajectoryWorld::build(&file, &t, &layout, &map, &types).unwrap();
    let desk_lamp = world
        .objects
        .iter()
        .find(|o| o.type_name == "DeskLamp")
        .unwrap();
    assert!(desk_lamp.toggleable && !desk_lamp.movable);
    let domain = roblm::alfred::domain().expect("household domain parses");
    let problem = Episode::new(world)
        .unwrap()
        .dataset_problem()
        .unwrap()
        .unwrap();
    let solver = roblm::solver::native::NativeSolver::new(Default::default());
    let report = roblm::SymbolicSolver::solve(
        &solver,
        &domain,
        &problem,
        &roblm::budget::Budget::unlimited(),
    )
    .unwrap();
    let plan = report
        .outcome
        .plan()
        .expect("the task is solvable with the assumed lamp")
        .to_plan();
    let verdict = roblm::validate::validate(&domain, &problem, &plan).unwrap();
    assert!(verdict.is_valid(), "{verdict}");
    let actions: Vec<&str> = plan.steps.iter().map(|s| s.action.as_str()).collect();
    assert!(
        actions
            .iter()
            .any(|a| a.eq_ignore_ascii_case("toggleobject")),
        "{actions:?}"
    );
}

/// The rule that stands an unseen lamp by a receptacle, measured against the lamps the
/// `valid_seen` plans toggle, each floor plan's map built from its layout alone: every
/// lamp type toggled is assumed somewhere, and most desk lamps land within 1 m of a
/// lamp of their type (floor lamps stand free: only the count is checked).
#[test]
fn assumed_lamps_land_near_the_lamps_the_plans_toggle() {
    let Some((data, layouts)) = paths() else {
        return;
    };
    let split = data.join("valid_seen");
    let types = roblm::alfred::types::TypeTable::default();
    let mut toggled: std::collections::BTreeMap<(u32, String), Vec<[f64; 3]>> = Default::default();
    for file in roblm::alfred::dataset::trajectory_files(&split, None).unwrap() {
        let t = Trajectory::load(&file).unwrap();
        for s in t.expert_steps() {
            let pa = &s.planner_action;
            let Some(id) = pa
                .object_id
                .as_deref()
                .filter(|_| pa.action == "ToggleObject")
            else {
                continue;
            };
            let parsed = roblm::alfred::ids::ObjectId::parse(id).unwrap();
            let at = toggled
                .entry((t.scene.scene_num, parsed.type_name.clone()))
                .or_default();
            at.push(parsed.position);
        }
    }
    assert!(toggled.len() >= 20, "{}", toggled.len());
    let (mut desk, mut desk_near) = (0, 0);
    for ((scene, type_name), positions) in &toggled {
        let layout = Layout::load(&layouts, &format!("FloorPlan{scene}")).unwrap();
        let map = FloorPlanIndex::new(layout, [], &types).map_for(Path::new("none"));
        let lamp = map
            .statics
            .iter()
            .find(|s| &s.type_name == type_name)
            .unwrap_or_else(|| panic!("FloorPlan{scene}: no {type_name} assumed"));
        assert!(lamp.assumed_on.is_some());
        let off = positions
            .iter()
            .map(|p| (p[0] - lamp.position[0]).hypot(p[2] - lamp.position[2]))
            .fold(f64::INFINITY, f64::min);
        eprintln!("FloorPlan{scene} {type_name}: {off:.2} m");
        if type_name == "DeskLamp" {
            desk += 1;
            desk_near += usize::from(off <= 1.0);
        }
    }
    eprintln!("desk lamps within 1 m: {desk_near} of {desk}");
    assert!(2 * desk_near >= desk, "{desk_near} of {desk}");
}

/// The rule that assumes a sink basin on the countertop, measured on the bathroom
/// layouts that list their basins: with the basins taken out of `-openable.json`, most
/// are put back within 1 m of one of them.
#[test]
fn assumed_sink_basins_land_near_the_layouts_own() {
    let Some((_, layouts)) = paths() else {
        return;
    };
    let types = roblm::alfred::types::TypeTable::default();
    let (mut rooms, mut near) = (0, 0);
    for scene in 401..=430 {
        let Ok(mut layout) = Layout::load(&layouts, &format!("FloorPlan{scene}")) else {
            continue;
        };
        let basins: Vec<[f64; 3]> = layout
            .openable
            .keys()
            .filter_map(|id| roblm::alfred::ids::ObjectId::parse(id))
            .filter(|o| o.type_name == "SinkBasin")
            .map(|o| o.position)
            .collect();
        if basins.is_empty() {
            continue;
        }
        layout.openable.retain(|id, _| !id.ends_with("SinkBasin"));
        layout.object_types.push("SinkBasin".into());
        let map = FloorPlanIndex::new(layout, [], &types).map_for(Path::new("none"));
        let Some(basin) = map.receptacles.iter().find(|r| r.type_name == "SinkBasin") else {
            continue;
        };
        assert!(basin.assumed_on.is_some());
        let off = basins
            .iter()
            .map(|p| (p[0] - basin.position[0]).hypot(p[2] - basin.position[2]))
            .fold(f64::INFINITY, f64::min);
        eprintln!("FloorPlan{scene}: {off:.2} m");
        rooms += 1;
        near += usize::from(off <= 1.0);
    }
    eprintln!("sink basins within 1 m: {near} of {rooms}");
    assert!(rooms >= 20, "{rooms}");
    assert!(2 * near >= rooms, "{near} of {rooms}");
}

#[test]
fn the_scene_has_room_agent_and_positions() {
    let Some((data, layouts)) = paths() else {
        return;
    };
    let file = data.join(LOOK_AT);
    let t = Trajectory::load(&file).unwrap();
    let world = Library::new(&layouts).world_of(&file, &t).unwrap();
    let scene = world.scene();
    assert_eq!(scene.room, "Bedroom");
    assert_eq!(scene.agent.position.x, t.scene.init_action.x);
    assert_eq!(scene.agent.yaw, t.scene.init_action.rotation);
    let clock = scene
        .nodes
        .iter()
        .find(|n| n.type_name == "AlarmClock")
        .expect("an alarm clock");
    assert_eq!(clock.kind, Some(roblm::scene::NodeKind::Object));
    assert!(scene
        .nodes
        .iter()
        .any(|n| n.kind == Some(roblm::scene::NodeKind::Receptacle) && n.type_name == "Desk"));
    // Each object's parent is the receptacle the initial state puts it in.
    let state = world.initial_state();
    let mut with_parent = 0;
    for n in &scene.nodes {
        let placed = state
            .with("inReceptacle")
            .find(|f| f.args[0] == n.name)
            .map(|f| f.args[1].clone());
        assert_eq!(n.parent, placed, "{}", n.name);
        with_parent += usize::from(n.parent.is_some());
    }
    assert!(with_parent > 10, "{with_parent} objects with a parent");
    // The expert's first pickup: the clock on the dresser, so its context line is the dresser's.
    let dresser = |p: &Option<String>| {
        p.as_ref()
            .and_then(|p| scene.nodes.iter().find(|m| &m.name == p))
            .is_some_and(|m| m.type_name == "Dresser")
    };
    assert!(scene
        .nodes
        .iter()
        .any(|n| n.type_name == "AlarmClock" && dresser(&n.parent)));
    let graph = roblm::scene::SceneGraph::build(
        &scene,
        roblm::scene::Knowledge::builtin(),
        &roblm::scene::GraphOptions {
            placement: true,
            ..Default::default()
        },
    );
    let text = roblm::graph2nl::describe_target(
        &graph,
        "alarmclock",
        &roblm::graph2nl::DescribeOptions::default(),
    );
    // One line per clock (three), the nearest first: the dresser's.
    assert_eq!(text.lines().count(), 4, "{text}");
    let first = text.lines().nth(1).unwrap_or_default();
    assert!(first.contains(" dresser "), "{text}");
}

#[test]
fn an_empty_argument_is_reported_with_file_and_reason() {
    let Some((data, _)) = paths() else { return };
    let file = data.join(EMPTY_ARG);
    let t = Trajectory::load(&file).expect("the file itself is well formed");
    let issue = t.samples(&file).unwrap_err();
    let text = issue.to_string();
    assert!(
        text.contains("pick_clean_then_place_in_recep-Cloth"),
        "{text}"
    );
    assert!(issue.reason.contains("empty argument"), "{text}");
}

#[test]
fn bad_subgoals_are_typed_errors() {
    let Some((data, layouts)) = paths() else {
        return;
    };
    let world = Library::new(&layouts).world(&data.join(SIMPLE)).unwrap();
    let e = Episode::new(world).unwrap();
    let absent = e.compile(&Subgoal::new(HouseholdAction::PickupObject, &["spaceship"]));
    assert!(
        matches!(absent, Err(Error::TypeAbsent { .. })),
        "{absent:?}"
    );
    let arity = e.compile(&Subgoal {
        action: HouseholdAction::PutObject.to_string(),
        args: vec!["book".into()],
    });
    assert!(
        matches!(
            arity,
            Err(Error::WrongArity {
                expected: 2,
                found: 1,
                ..
            })
        ),
        "{arity:?}"
    );
    let unknown = DiscreteAction {
        action: "Juggle".into(),
        args: vec!["apple".into()],
    }
    .to_subgoal();
    assert!(
        matches!(unknown, Err(Error::UnknownAction(_))),
        "{unknown:?}"
    );
    // A receptacle type cannot be picked up.
    let fixed = e.compile(&Subgoal::new(HouseholdAction::PickupObject, &["sidetable"]));
    assert!(matches!(fixed, Err(Error::TypeAbsent { .. })), "{fixed:?}");
}

#[test]
fn two_objects_chain_binds_instances_and_never_takes_back_the_first() {
    let Some((data, layouts)) = paths() else {
        return;
    };
    let world = Library::new(&layouts).world(&data.join(TWO)).unwrap();
    let mut e = Episode::new(world).unwrap();
    let (_, task_goal) = e.dataset_goal().unwrap().unwrap();
    let pick = Subgoal::new(HouseholdAction::PickupObject, &["alarmclock"]);
    let put = Subgoal::new(HouseholdAction::PutObject, &["alarmclock", "dresser"]);

    let g1 = e.compile(&pick).unwrap();
    let plan = hand_plan(&e, &g1);
    assert!(e.advance(&plan, Some(&g1)).unwrap());
    let first = g1.target().map(str::to_string);

    let g2 = e.compile(&put).unwrap();
    assert_eq!(
        g2.target().map(str::to_string),
        first,
        "put means the held clock"
    );
    let plan = hand_plan(&e, &g2);
    assert!(e.advance(&plan, Some(&g2)).unwrap());
    let dresser = g2.receptacle().unwrap().to_string();
    assert!(!e.holds(&task_goal), "one clock is not two");

    let g3 = e.compile(&pick).unwrap();
    assert_ne!(
        g3.target().map(str::to_string),
        first,
        "the placed clock is not picked again"
    );
    let plan = hand_plan(&e, &g3);
    assert!(e.advance(&plan, Some(&g3)).unwrap());

    let g4 = e.compile(&put).unwrap();
    assert_eq!(g4.target(), g3.target());
    assert_eq!(g4.receptacle(), Some(dresser.as_str()), "the same dresser");
    let plan = hand_plan(&e, &g4);
    assert!(e.advance(&plan, Some(&g4)).unwrap());
    assert!(e.holds(&task_goal));

    // The chained plan as robot actions: ids and poses.
    let actions = e.robot_actions(e.steps());
    assert!(actions.iter().all(|a| a.pose.is_some()));
    let puts: Vec<_> = actions.iter().filter(|a| a.action == "PutObject").collect();
    assert_eq!(puts.len(), 2);
    assert!(puts.iter().all(|a| a
        .receptacle_id
        .as_deref()
        .is_some_and(|r| r.starts_with("Dresser|"))));
    assert!(puts[0]
        .object_id
        .as_deref()
        .is_some_and(|o| o.starts_with("AlarmClock|")));
}

#[test]
fn a_subgoal_already_true_is_not_a_candidate_and_bad_plans_are_refused() {
    let Some((data, layouts)) = paths() else {
        return;
    };
    let world = Library::new(&layouts).world(&data.join(SIMPLE)).unwrap();
    let mut e = Episode::new(world).unwrap();
    // Every book the goal may name is not already on that side table.
    let g = e
        .compile(&Subgoal::new(
            HouseholdAction::PutObject,
            &["book", "sidetable"],
        ))
        .unwrap();
    assert!(!e.reached(&g));
    // A step that does not apply leaves the episode unchanged.
    let before = e.state();
    let bad = vec![step(
        "PickupObjectNoReceptacle",
        &["agent1", "nowhere", "book"],
    )];
    assert!(matches!(
        e.advance(&bad, None),
        Err(Error::Plan { step: 0, .. })
    ));
    assert_eq!(e.state(), before);
    assert!(e.steps().is_empty());
}

/// Over `valid_seen`: how often the graph context of each trajectory's first picked-up
/// type names, on its first line, the receptacle the expert plan goes to first, and how
/// many lines the contexts have, without and with placement (the figures of docs/graph2nl.md).
#[test]
fn placement_contexts_name_where_the_expert_goes_first() {
    let Some((data, layouts)) = paths() else {
        return;
    };
    let files = roblm::alfred::dataset::trajectory_files(&data.join("valid_seen"), None).unwrap();
    let mut library = Library::new(&layouts);
    let (mut trajectories, mut first, mut lines) = (0, [0, 0], [0, 0]);
    let condensed = roblm::graph2nl::DescribeOptions {
        form: roblm::graph2nl::Form::Condensed,
        ..Default::default()
    };
    for file in &files {
        let t = Trajectory::load(file).unwrap();
        let steps: Vec<&DiscreteAction> = t
            .expert_steps()
            .iter()
            .map(|h| &h.discrete_action)
            .collect();
        let Some(goto) = steps
            .first()
            .filter(|s| s.action == "GotoLocation")
            .and_then(|s| s.args.first())
        else {
            continue;
        };
        let Some(picked) = steps
            .iter()
            .find(|s| s.action == "PickupObject")
            .and_then(|s| s.args.first())
        else {
            continue;
        };
        let scene = library.world_of(file, &t).unwrap().scene();
        trajectories += 1;
        for (k, placement) in [false, true].into_iter().enumerate() {
            let options = roblm::scene::GraphOptions {
                placement,
                ..Default::default()
            };
            let graph = roblm::scene::SceneGraph::build(
                &scene,
                roblm::scene::Knowledge::builtin(),
                &options,
            );
            let text = roblm::graph2nl::describe_target(&graph, picked, &condensed);
            let paths: Vec<&str> = text.lines().filter(|l| l.starts_with("- ")).collect();
            lines[k] += paths.len();
            // "- <rel> <receptacle> <rel> <object>": the first path's receptacle.
            if paths.first().and_then(|l| l.split(' ').nth(2)) == Some(goto.as_str()) {
                first[k] += 1;
            }
        }
    }
    assert_eq!(trajectories, 251);
    assert_eq!(
        first,
        [112, 165],
        "first lines naming the expert's first location"
    );
    assert_eq!(lines, [6508, 648], "context lines");
}
