//! ALFRED: rebuilding a trajectory's world, grounding it, compiling its task goal, and
//! solving that goal and its expert subgoal chain with the native search on goal views.
//!
//! Run: `cargo bench --bench alfred` (needs `../shared`; prints a skip message without it).

mod common;
use common::shared;

use criterion::{criterion_group, criterion_main, Criterion};

use roblm::alfred::{Episode, Library, Trajectory};
use roblm::search::heuristics::relaxed::Relaxed;
use roblm::search::{Budget, CostType, SearchConfig};

const TRAJECTORIES: [&str; 3] = [
    "valid_seen/pick_heat_then_place_in_recep-Apple-None-DiningTable-26/trial_T20190907_060234_011675/traj_data.json",
    "valid_seen/pick_two_obj_and_place-AlarmClock-None-Dresser-305/trial_T20190907_165826_194855/traj_data.json",
    "valid_seen/look_at_obj_in_light-AlarmClock-None-DeskLamp-323/trial_T20190909_044715_250790/traj_data.json",
];

fn bench(c: &mut Criterion) {
    let Some(shared) = shared() else { return };
    let data = shared.join("alfred/json_2.1.0");
    let mut lib = Library::new(&shared.join("alfred/layouts"));
    let config = SearchConfig::default();
    let budget = Budget::unlimited();
    for rel in TRAJECTORIES {
        let file = data.join(rel);
        let Ok(t) = Trajectory::load(&file) else {
            eprintln!("skipped: {} does not load", file.display());
            continue;
        };
        let name = rel.split('/').nth(1).unwrap_or(rel);
        // The floor-plan index is built once per floor plan and cached; measure the
        // per-trajectory rebuild on top of it.
        if lib.world_of(&file, &t).is_err() {
            continue;
        }
        c.bench_function(&format!("convert/{name}"), |b| {
            b.iter(|| {
                let w = lib.world_of(&file, &t).expect("converts");
                roblm::alfred::problem::problem(
                    &w,
                    &w.initial_state(),
                    roblm::pddl::ast::Condition::And(Vec::new()),
                    "bench",
                )
            })
        });
        let world = lib.world_of(&file, &t).expect("converts");
        let episode = Episode::new(world).expect("episode");
        let task = t.dataset_task().expect("a labelled trajectory");
        let dataset = roblm::alfred::goal::dataset_goal(&task).expect("a task goal");
        c.bench_function(&format!("ground/{name}"), |b| {
            b.iter(|| {
                Episode::new(episode.world().clone())
                    .expect("episode")
                    .grounded()
                    .expect("grounds")
            })
        });
        episode.grounded().expect("grounds");
        c.bench_function(&format!("compile_task_goal/{name}"), |b| {
            b.iter(|| episode.compile_goal(&dataset).expect("compiles"))
        });
        let goal = episode.compile_goal(&dataset).expect("compiles");
        // h^FF's relaxation of a goal view, its grounding's relaxed operators shared with
        // the other views, against the same task grounded on its own (built whole).
        let view = episode.goal_view(&goal).expect("a goal view");
        let _ = Relaxed::new(&view, CostType::Normal);
        c.bench_function(&format!("relaxation_of_a_view/{name}"), |b| {
            b.iter(|| Relaxed::new(&view, CostType::Normal).ops.len())
        });
        let w = episode.world();
        let problem = roblm::alfred::problem::problem(w, &w.initial_state(), goal.clone(), "bench");
        let alone = roblm::task::Task::ground(episode.domain(), &problem).expect("grounds");
        c.bench_function(&format!("relaxation_alone/{name}"), |b| {
            b.iter(|| Relaxed::new(&alone, CostType::Normal).ops.len())
        });
        c.bench_function(&format!("solve_task_goal/{name}"), |b| {
            b.iter(|| {
                let view = episode.goal_view(&goal).expect("a goal view");
                roblm::search::solve(&view, &config, &budget).expect("solves")
            })
        });
        let subgoals = t.expert_subgoals(&file).expect("usable plan");
        c.bench_function(&format!("expert_chain/{name}"), |b| {
            b.iter(|| {
                let mut e = episode.clone();
                for (i, sg) in subgoals.iter().enumerate() {
                    let goal = e
                        .compile_in_context(sg, subgoals.get(i + 1))
                        .expect("compiles");
                    let view = e.goal_view(&goal.condition).expect("a goal view");
                    let report = roblm::search::solve(&view, &config, &budget).expect("solves");
                    let plan = report.outcome.plan().expect("a plan").clone();
                    e.advance(&plan.steps, Some(&goal)).expect("applies");
                }
                e.holds(&goal)
            })
        });
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = bench
}
criterion_main!(benches);
