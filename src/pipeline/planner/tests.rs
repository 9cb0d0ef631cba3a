//! The planner's loop on the toy world: acceptance, refusals, fallback, selection,
//! budgets.

use std::sync::atomic::Ordering;
use std::time::Duration;

use super::*;
use crate::pipeline::toy::{holding, proposer, ToySolver, ToyWorld};
use crate::pipeline::{ContextMode, PlanBudget};
use crate::search::CancelToken;
use crate::subgoal::FixedProposer;

type Candidates<'a> = &'a [(Option<&'a str>, &'a [&'a str])];

fn planner(candidates: Candidates, reachable: &[&str]) -> Planner<FixedProposer, ToySolver> {
    Planner::new(proposer(candidates), ToySolver::new(reachable))
}

fn plan_of(r: &PlanReport) -> Vec<String> {
    r.steps.iter().map(|s| s.to_string()).collect()
}

#[test]
fn the_best_proposal_is_chained_and_checked_against_its_goal() {
    let world = ToyWorld::new(&["apple", "knife"]);
    let p = planner(
        &[(Some("have(knife) have(apple)"), &["knife", "apple"])],
        &["apple", "knife"],
    );
    let r = p.plan(&world, &PlanRequest::new("slice an apple")).unwrap();
    assert_eq!(r.status, PlanStatus::Achieved);
    assert_eq!(r.path, PlanPath::Proposal(0));
    assert_eq!(r.goal_source, GoalSource::Read);
    assert_eq!(
        r.read_goal.as_ref().map(|g| g.to_string()).as_deref(),
        Some("have(knife) have(apple)")
    );
    assert_eq!(plan_of(&r), ["(get knife)", "(get apple)"]);
    assert_eq!(r.cost, 2);
    assert!(r.achieved_without_fallback());
    assert!(r.attempts[0].served());
}

#[test]
fn a_chain_that_misses_its_own_goal_is_not_accepted() {
    let world = ToyWorld::new(&["apple", "knife", "mug"]);
    // The best candidate says it wants apple and knife but fetches the knife only;
    // the second serves its goal.
    let p = planner(
        &[
            (Some("have(apple) have(knife)"), &["knife"]),
            (Some("have(mug)"), &["mug"]),
        ],
        &["apple", "knife", "mug"],
    )
    .with_options(PlannerOptions::default().with_fallback(false));
    let r = p.plan(&world, &PlanRequest::new("x")).unwrap();
    assert!(matches!(
        r.attempts[0].failure,
        Some(AttemptFailure::GoalMissed(_))
    ));
    assert_eq!(r.path, PlanPath::Proposal(1));
    assert_eq!(r.read_goal.unwrap().to_string(), "have(mug)");
}

#[test]
fn a_goal_the_world_cannot_state_is_refused_and_the_next_tried() {
    let world = ToyWorld::new(&["apple"]);
    let p = planner(
        &[
            (Some("have(sofa)"), &["apple"]),
            (Some("have(apple)"), &["apple"]),
        ],
        &["apple"],
    );
    let r = p.plan(&world, &PlanRequest::new("x")).unwrap();
    assert_eq!(
        r.attempts[0].failure,
        Some(AttemptFailure::GoalRefused("no sofa in this scene".into()))
    );
    assert_eq!(r.path, PlanPath::Proposal(1));
    // Nothing was solved for the refused one.
    assert_eq!(p.solver().calls.load(Ordering::Relaxed), 1);
}

#[test]
fn an_unsolvable_subgoal_moves_on_to_the_next_candidate() {
    let world = ToyWorld::new(&["apple", "knife", "mug"]);
    let p = planner(
        &[
            (Some("have(apple)"), &["mug", "apple"]),
            (Some("have(apple)"), &["apple"]),
        ],
        &["apple"],
    );
    let r = p.plan(&world, &PlanRequest::new("get an apple")).unwrap();
    assert_eq!(r.path, PlanPath::Proposal(1));
    assert_eq!(
        r.attempts[0].failure,
        Some(AttemptFailure::NotSolved {
            at: 0,
            outcome: crate::search::OutcomeKind::Unsolvable
        })
    );
    assert_eq!(r.attempts.len(), 2);
    // The report serialises as its JSON form, outcomes by name.
    let json = serde_json::to_value(&r).unwrap();
    assert_eq!(json, r.to_json());
    assert_eq!(json["sub_plans"][0]["outcome"], "solved");
    assert_eq!(json["subgoals"][0], "Get(apple)");
    assert_eq!(json["read_goal"], "have(apple)");
    assert_eq!(
        serde_json::to_value(crate::search::OutcomeKind::ExpansionLimit).unwrap(),
        "expansion-limit"
    );
}

#[test]
fn a_refused_subgoal_is_recorded_with_the_reason() {
    let world = ToyWorld::new(&["apple"]);
    let p = planner(&[(None, &["sofa"])], &["apple"]);
    let r = p
        .plan(&world, &PlanRequest::new("sit on the sofa"))
        .unwrap();
    assert_eq!(r.path, PlanPath::None);
    assert!(r.steps.is_empty());
    assert_eq!(
        r.failure_reason().unwrap(),
        "Get(sofa): no sofa in this scene"
    );
}

#[test]
fn a_missed_goal_falls_back_after_the_deepest_prefix_serving_it() {
    let world = ToyWorld::new(&["apple", "knife", "mug", "bread"]);
    // The first reaches `knife` then fails on bread; the second reaches all its
    // subgoals but misses the apple of its goal.
    let p = planner(
        &[
            (Some("have(knife) have(apple)"), &["knife", "bread"]),
            (Some("have(knife) have(apple)"), &["knife"]),
        ],
        &["apple", "knife"],
    );
    let r = p.plan(&world, &PlanRequest::new("slice an apple")).unwrap();
    assert!(r.achieved());
    assert!(!r.achieved_without_fallback());
    assert_eq!(
        r.path,
        PlanPath::Fallback {
            from: Some(0),
            kept: 1
        }
    );
    assert!(matches!(
        r.attempts[1].failure,
        Some(AttemptFailure::GoalMissed(_))
    ));
    assert_eq!(plan_of(&r), ["(get knife)", "(get apple)"]);
    assert_eq!(r.sub_plans.last().unwrap().subgoal, None);
    assert_eq!(r.goal_source, GoalSource::Read);
}

#[test]
fn the_fallback_solves_the_best_ranked_goal_the_world_can_state() {
    let world = ToyWorld::new(&["apple", "mug"]);
    let p = planner(
        &[
            (Some("have(sofa)"), &[]),
            (Some("have(mug)"), &["apple"]),
            (Some("have(apple)"), &["sofa"]),
        ],
        &["apple", "mug"],
    );
    let r = p.plan(&world, &PlanRequest::new("x")).unwrap();
    assert_eq!(r.read_goal.as_ref().unwrap().to_string(), "have(mug)");
    // After the prefix of the candidate that served the same goal.
    assert_eq!(plan_of(&r), ["(get apple)", "(get mug)"]);
    assert_eq!(
        r.path,
        PlanPath::Fallback {
            from: Some(1),
            kept: 1
        }
    );
}

#[test]
fn a_given_goal_replaces_the_goals_read() {
    let world = ToyWorld::new(&["apple", "knife"]);
    // The candidate reaches its own goal, but not the one given.
    let p = planner(&[(Some("have(knife)"), &["knife"])], &["apple", "knife"]);
    let request = PlanRequest::new("x").require_goal(holding(&["apple"]));
    let r = p.plan(&world, &request).unwrap();
    assert!(matches!(
        r.attempts[0].failure,
        Some(AttemptFailure::GoalMissed(_))
    ));
    assert_eq!(r.goal_source, GoalSource::Given);
    assert_eq!(plan_of(&r), ["(get knife)", "(get apple)"]);
    // The goal read is still reported.
    assert_eq!(r.read_goal.as_ref().unwrap().to_string(), "have(knife)");
}

#[test]
fn proposals_without_goals_are_accepted_unchecked() {
    let world = ToyWorld::new(&["apple"]);
    let p = planner(&[(None, &["apple"])], &["apple"]);
    let r = p.plan(&world, &PlanRequest::new("x")).unwrap();
    assert!(r.achieved_without_fallback());
    assert_eq!(r.goal_source, GoalSource::Unchecked);
    assert_eq!(r.read_goal, None);
    // Without a goal read or given there is nothing to fall back to.
    let p = planner(&[(None, &["sofa"])], &["apple"]);
    let r = p.plan(&world, &PlanRequest::new("x")).unwrap();
    assert!(!r.achieved());
    assert!(!r.failure_reason().unwrap().contains("directly"));
}

#[test]
fn the_best_scored_accepted_candidate_is_returned() {
    let world = ToyWorld::new(&["apple", "knife", "cup"]).with_detour("knife", 2);
    let p = planner(
        &[
            (Some("have(apple)"), &["knife", "apple"]),
            (Some("have(apple)"), &["apple"]),
        ],
        &["apple", "knife", "cup"],
    );
    let r = p.plan(&world, &PlanRequest::new("x")).unwrap();
    assert_eq!(r.path, PlanPath::Proposal(0));
    assert_eq!(r.detour, 2);
    // The second was not tried.
    assert_eq!(r.attempts.len(), 1);
}

#[test]
fn least_detour_compares_candidates_of_the_same_goal() {
    // All reach their goal; the knife costs two detours, the cup none, but the cup's
    // candidate serves another goal.
    let world = ToyWorld::new(&["apple", "knife", "cup"])
        .with_detour("knife", 2)
        .with_detour("cup", 0);
    let p = planner(
        &[
            (Some("have(apple)"), &["knife", "apple"]),
            (Some("have(cup)"), &["cup"]),
            (Some("have(apple)"), &["apple"]),
            (Some("have(apple)"), &["apple", "knife"]),
        ],
        &["apple", "knife", "cup"],
    )
    .with_options(PlannerOptions::default().with_selection(Selection::LeastDetour));
    let r = p.plan(&world, &PlanRequest::new("x")).unwrap();
    assert_eq!(r.path, PlanPath::Proposal(2));
    assert_eq!(r.detour, 0);
    assert_eq!(r.read_goal.unwrap().to_string(), "have(apple)");
    // The other goal's candidate was skipped; the first without detour ended it.
    assert_eq!(r.attempts.len(), 2);
    assert_eq!(r.attempts[0].detour, Some(2));
    assert_eq!(r.attempts[1].detour, Some(0));
}

#[test]
fn a_proposal_with_detours_is_kept_when_the_budget_ends_the_search() {
    let world = ToyWorld::new(&["apple", "knife"]).with_detour("knife", 1);
    let token = CancelToken::new();
    let mut solver = ToySolver::new(&["apple", "knife"]);
    // Cancelled in the second candidate's solve, after the first reached the goal.
    solver.cancel_after = Some((2, token.clone()));
    let p = Planner::new(
        proposer(&[
            (Some("have(apple)"), &["knife", "apple"]),
            (Some("have(apple)"), &["apple"]),
        ]),
        solver,
    )
    .with_options(PlannerOptions::default().with_selection(Selection::LeastDetour));
    let request = PlanRequest::new("x").budget(PlanBudget::unlimited().with_cancel(token.clone()));
    let r = p.plan(&world, &request).unwrap();
    assert!(token.is_cancelled());
    assert_eq!(r.status, PlanStatus::Achieved);
    assert_eq!(r.path, PlanPath::Proposal(0));
    assert_eq!(r.detour, 1);
    assert_eq!(r.attempts.len(), 2);
}

#[test]
fn without_fallback_a_missed_goal_is_not_achieved() {
    let world = ToyWorld::new(&["apple", "knife"]);
    let p = planner(
        &[(Some("have(apple) have(knife)"), &["knife"])],
        &["apple", "knife"],
    )
    .with_options(PlannerOptions::default().with_fallback(false));
    let r = p.plan(&world, &PlanRequest::new("x")).unwrap();
    assert!(!r.achieved());
    assert!(r.failure_reason().unwrap().contains("goal not reached"));
}

#[test]
fn shared_prefixes_are_solved_once_and_repeats_skipped() {
    let world = ToyWorld::new(&["a", "b", "c", "d"]);
    let g = Some("have(a) have(b) have(d)");
    let p = planner(
        &[
            (g, &["a", "b", "c"]),
            (g, &["a", "b", "c"]),
            (g, &["a", "b", "d"]),
        ],
        &["a", "b", "d"],
    );
    let r = p.plan(&world, &PlanRequest::new("x")).unwrap();
    assert_eq!(r.path, PlanPath::Proposal(2));
    // a, b, c (fails) for the first; only d for the third; the repeat is skipped.
    assert_eq!(p.solver().calls.load(Ordering::Relaxed), 4);
    assert_eq!(r.attempts.len(), 2);
    assert_eq!(r.attempts[1].reached, 3);
    assert_eq!(r.sub_plans.len(), 3);
}

#[test]
fn an_invalid_sub_plan_is_never_returned() {
    let world = ToyWorld::new(&["apple"]);
    let mut solver = ToySolver::new(&["apple"]);
    solver.lies = true;
    let p = Planner::new(proposer(&[(Some("have(apple)"), &["apple"])]), solver);
    let r = p.plan(&world, &PlanRequest::new("x")).unwrap();
    assert!(!r.achieved());
    assert!(r.steps.is_empty());
    assert!(matches!(
        r.attempts[0].failure,
        Some(AttemptFailure::InvalidSubPlan { .. })
    ));
}

#[test]
fn a_refused_context_without_a_given_goal_is_the_answer() {
    let world = ToyWorld::new(&["apple"]).with_mode(ContextMode::Graph);
    let p = planner(&[(Some("have(apple)"), &["apple"])], &["apple"]);
    let r = p
        .plan(&world, &PlanRequest::new("sit on the sofa"))
        .unwrap();
    assert_eq!(
        r.status,
        PlanStatus::NotAchieved("no sofa in this scene".into())
    );
    assert!(r.proposals.is_empty());
}

#[test]
fn a_refused_context_with_a_given_goal_still_plans() {
    let world = ToyWorld::new(&["apple"]).with_mode(ContextMode::Graph);
    let p = planner(&[(None, &["apple"])], &["apple"]);
    let request = PlanRequest::new("fetch the sofa").require_goal(holding(&["apple"]));
    let r = p.plan(&world, &request).unwrap();
    assert!(r.achieved_without_fallback());
    assert_eq!(r.context, "");
}

#[test]
fn cancellation_stops_before_any_solve() {
    let world = ToyWorld::new(&["apple"]);
    let p = planner(&[(Some("have(apple)"), &["apple"])], &["apple"]);
    let token = CancelToken::new();
    token.cancel();
    let request = PlanRequest::new("x").budget(PlanBudget::unlimited().with_cancel(token));
    let r = p.plan(&world, &request).unwrap();
    assert_eq!(r.status, PlanStatus::Cancelled);
    assert_eq!(p.solver().calls.load(Ordering::Relaxed), 0);
}

#[test]
fn a_spent_time_budget_is_out_of_time() {
    let world = ToyWorld::new(&["apple"]);
    let p = planner(&[(Some("have(apple)"), &["apple"])], &["apple"]);
    let request = PlanRequest::new("x").budget(PlanBudget::unlimited().with_total(Duration::ZERO));
    let r = p.plan(&world, &request).unwrap();
    assert_eq!(r.status, PlanStatus::OutOfTime);
}

#[test]
fn empty_proposals_fall_back_from_the_start() {
    let world = ToyWorld::new(&["apple"]);
    let p = planner(&[(Some("have(apple)"), &[])], &["apple"]);
    let r = p.plan(&world, &PlanRequest::new("x")).unwrap();
    assert_eq!(r.attempts[0].failure, Some(AttemptFailure::Empty));
    assert_eq!(
        r.path,
        PlanPath::Fallback {
            from: None,
            kept: 0
        }
    );
    assert!(r.achieved());
}

#[test]
fn boxed_parts_plan_the_same() {
    let world = ToyWorld::new(&["apple"]);
    let p: Planner<dyn SubgoalProposer, dyn SymbolicSolver> = Planner::from_boxes(
        Box::new(proposer(&[(Some("have(apple)"), &["apple"])])),
        Box::new(ToySolver::new(&["apple"])),
    );
    let r = p.plan(&world, &PlanRequest::new("x")).unwrap();
    assert!(r.achieved_without_fallback());
    assert!(r.to_json()["plan"].is_array());
    assert_eq!(r.to_json()["read_goal"], "have(apple)");
}

#[test]
fn borrowed_and_boxed_parts_are_parts_too() {
    let world = ToyWorld::new(&["apple"]);
    let proposer = proposer(&[(Some("have(apple)"), &["apple"])]);
    let solver = ToySolver::new(&["apple"]);
    // One proposer and one solver serve two planners by reference...
    let first = Planner::new(&proposer, &solver);
    let second = Planner::new(&proposer, &solver);
    for p in [&first, &second] {
        assert!(p
            .plan(&world, &PlanRequest::new("x"))
            .unwrap()
            .achieved_without_fallback());
    }
    // ... and boxed trait objects are parts of a generic planner.
    let boxed: Box<dyn SymbolicSolver> = Box::new(ToySolver::new(&["apple"]));
    let p = Planner::new(&proposer, boxed);
    assert!(p
        .plan(&world, &PlanRequest::new("x"))
        .unwrap()
        .achieved_without_fallback());
}
