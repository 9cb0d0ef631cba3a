//! ALFRED tasks through the dialect conversion: Fast Downward refuses ALFRED's cost
//! syntax as it is; through the adapter it solves them with the same costs.

use crate::common;
use crate::fast_downward_support;

use fast_downward_support::{assert_valid, fast_downward, load, solved};
use roblm::search::Budget;
use roblm::solver::fast_downward::dialect;
use roblm::SymbolicSolver;

/// ALFRED's own generated problem with its `PutTask` domain.
#[test]
fn alfred_problem_0_0_is_solved_and_valid() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let Some(fd) = fast_downward() else {
        return;
    };
    let alfred = shared.join("benchmarks/alfred");
    let (domain, problem) = load(
        &alfred.join("PutTask_domain.pddl"),
        &alfred.join("problem_0_0.pddl"),
    );
    let run = fd.run(&domain, &problem, &Budget::unlimited()).unwrap();
    assert!(
        run.dialect_changes.iter().any(|c| c.contains("total-cost")),
        "{:?}",
        run.dialect_changes
    );
    let plan = solved(&run.report, "problem_0_0");
    assert_valid(&domain, &problem, plan, "problem_0_0");
    // Names come back in the task's spelling, not Fast Downward's lower case.
    assert!(plan
        .steps
        .iter()
        .any(|s| s.action.original() == "GotoLocation"));
    assert!(
        plan.cost > plan.steps.len() as u64,
        "distances count: {}",
        plan.cost
    );
}

/// The same small task written ALFRED's way and in the `:action-costs` form: the
/// optimal search finds the same optimal cost for both, and the plan for the ALFRED
/// form is valid, with that cost, on the original task.
#[test]
fn alfred_distance_costs_equal_action_costs() {
    let Some(fd) = fast_downward() else {
        return;
    };
    let fd = fd.search("astar(lmcut())");
    let (alfred_d, alfred_p) = load(
        &common::data("fast_downward/nav_alfred_domain.pddl"),
        &common::data("fast_downward/nav_alfred_problem.pddl"),
    );
    let (costs_d, costs_p) = load(
        &common::data("fast_downward/nav_costs_domain.pddl"),
        &common::data("fast_downward/nav_costs_problem.pddl"),
    );
    let alfred = fd
        .solve(&alfred_d, &alfred_p, &Budget::unlimited())
        .unwrap();
    let costs = fd.solve(&costs_d, &costs_p, &Budget::unlimited()).unwrap();
    let alfred_plan = solved(&alfred, "ALFRED form");
    let costs_plan = solved(&costs, ":action-costs form");
    assert_valid(&alfred_d, &alfred_p, alfred_plan, "ALFRED form");
    assert_valid(&costs_d, &costs_p, costs_plan, ":action-costs form");
    // Cheapest: l1 -> l2 -> l3, pick up, l3 -> l4 (2 + 2 + 1 + 2); the 3-step plan costs 8.
    assert_eq!(alfred_plan.cost, 7);
    assert_eq!(costs_plan.cost, 7);
    assert_eq!(alfred_plan.steps.len(), 4);
    let text: Vec<String> = alfred_plan.steps.iter().map(|s| s.to_string()).collect();
    assert!(
        text.contains(&"(PickupObject agent1 l3 Apple)".to_string()),
        "{text:?}"
    );
}

/// The converted task is what Fast Downward reads: written and parsed back, it keeps
/// the `:action-costs` form.
#[test]
fn converted_alfred_task_is_in_action_costs_form() {
    let (d, p) = load(
        &common::data("fast_downward/nav_alfred_domain.pddl"),
        &common::data("fast_downward/nav_alfred_problem.pddl"),
    );
    let c = dialect::to_fast_downward(&d, &p).unwrap();
    let domain_text = roblm::pddl::write_domain(&c.domain);
    let problem_text = roblm::pddl::write_problem(&c.problem);
    assert!(domain_text.contains(":action-costs"), "{domain_text}");
    assert!(
        domain_text.contains("(increase (total-cost) (distance ?lstart ?lend))")
            || domain_text.contains("(increase (total-cost) (distance ?lStart ?lEnd))"),
        "{domain_text}"
    );
    assert!(
        !domain_text.to_lowercase().contains("totalcost"),
        "{domain_text}"
    );
    let metric_at = problem_text.find("(:metric").expect("metric written");
    let goal_at = problem_text.find("(:goal").expect("goal written");
    assert!(metric_at > goal_at, "metric before goal:\n{problem_text}");
    let again = roblm::pddl::parse_problem(&problem_text, "converted").unwrap();
    assert_eq!(again, c.problem);
    assert_eq!(
        c.problem.objects.len(),
        6,
        "the repeated l3 is declared once"
    );
}

/// The demo kitchen's request planned with Fast Downward on every subgoal: each
/// sub-problem it is given is pruned to a small part of the scene, every sub-plan holds
/// in the full sub-problem, and the chained plan reaches the kitchen's task goal.
#[test]
fn subgoal_problems_reach_fast_downward_pruned() {
    use roblm::alfred::Library;
    use roblm::pipeline::rules::RuleProposer;
    use roblm::pipeline::{AlfredWorld, ContextMode, PlanRequest, Planner, World};

    let Some(fd) = fast_downward() else {
        return;
    };
    let root = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let traj = root.join("domains/household/scenes/demo/pick_clean_then_place_in_recep-Apple-None-DiningTable-90/trial_demo_kitchen/traj_data.json");
    let world = Library::new(&root.join("domains/household/scenes/layouts"))
        .world(&traj)
        .unwrap();
    let world = AlfredWorld::new(world)
        .unwrap()
        .with_context(roblm::pipeline::ContextSource::default().with_mode(ContextMode::Graph));
    let planner = Planner::new(RuleProposer::new(), fd);
    let request = PlanRequest::new("Put a washed apple on the table.");
    let report = planner.plan(&world, &request).unwrap();
    assert!(
        report.achieved_without_fallback(),
        "{:?}",
        report.failure_reason()
    );
    assert_eq!(report.sub_plans.len(), 6);
    for p in &report.sub_plans {
        let size = p
            .pruned
            .unwrap_or_else(|| panic!("{:?} not pruned", p.subgoal));
        assert!(
            size.kept_objects * 4 <= size.total_objects,
            "{:?}: {size:?}",
            p.subgoal
        );
    }
    let goal = world.dataset_goal().unwrap().unwrap().1;
    let problem = world.goal_problem(&world.initial_state(), &goal);
    let plan = roblm::pddl::Plan {
        steps: report.steps.clone(),
    };
    let verdict = roblm::validate::validate(world.domain(), &problem, &plan).unwrap();
    assert!(verdict.is_valid(), "{verdict}");
}
