//! Symbolic-only solving: a goal written in the goal language ("a clean apple on the
//! dining table, every receptacle closed":
//! `inReceptacle(apple,diningtable) isClean(apple) !opened(*receptacle)`), compiled over
//! the shipped kitchen's instances into one PDDL problem of the household domain, solved
//! by the native search (A* with LM-cut, then the default lazy greedy h^FF setup) and
//! checked by the validator. No proposer, no subgoals.
//!
//! ```sh
//! cargo run --example solve_symbolic
//! ```

use std::path::Path;
use std::process::ExitCode;
use std::time::Duration;

use roblm::alfred::{Episode, Library};
use roblm::goal::Goal;
use roblm::pddl::Plan;
use roblm::search::{Budget, Outcome, SearchConfig};
use roblm::solver::NativeSolver;
use roblm::SymbolicSolver;

const KITCHEN: &str = "domains/household/scenes/demo/pick_clean_then_place_in_recep-Apple-None-DiningTable-90/trial_demo_kitchen/traj_data.json";
const LAYOUTS: &str = "domains/household/scenes/layouts";

fn main() -> ExitCode {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let world = match Library::new(&root.join(LAYOUTS)).world(&root.join(KITCHEN)) {
        Ok(w) => w,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let domain = match roblm::alfred::domain() {
        Ok(d) => d,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let floor_plan = world.floor_plan.clone();
    let goal: Goal =
        match "inReceptacle(apple,diningtable) isClean(apple) !opened(*receptacle)".parse() {
            Ok(g) => g,
            Err(e) => {
                eprintln!("error: goal: {e}");
                return ExitCode::from(2);
            }
        };
    let compiled = Episode::new(world)
        .map_err(|e| e.to_string())
        .and_then(|e| {
            e.compile_goal(&goal)
                .map(|c| e.problem_to(&c))
                .map_err(|e| e.to_string())
        });
    let problem = match compiled {
        Ok(p) => p,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    println!("goal: {goal}");
    println!(
        "{}: {} objects, {} init facts",
        floor_plan,
        problem.objects.len(),
        problem.init.len()
    );
    let budget = Budget {
        time: Some(Duration::from_secs(60)),
        ..Budget::unlimited()
    };
    let configs = [
        ("astar(lmcut())", SearchConfig::parse("astar(lmcut())")),
        ("default", Ok(SearchConfig::default())),
    ];
    let mut code = ExitCode::SUCCESS;
    for (name, config) in configs {
        let config = match config {
            Ok(c) => c,
            Err(e) => {
                eprintln!("{name}: {e}");
                return ExitCode::from(2);
            }
        };
        let solved = match NativeSolver::new(config).solve(&domain, &problem, &budget) {
            Ok(s) => s,
            Err(e) => {
                eprintln!("{name}: {e}");
                return ExitCode::from(4);
            }
        };
        let Outcome::Solved(plan) = solved.outcome else {
            println!("{name}: {}", solved.outcome.name());
            code = ExitCode::from(1);
            continue;
        };
        let plan = Plan { steps: plan.steps };
        let verdict = match roblm::validate::validate(&domain, &problem, &plan) {
            Ok(v) => v,
            Err(e) => {
                eprintln!("{name}: {e}");
                return ExitCode::from(2);
            }
        };
        println!(
            "{name}: {} actions, {verdict}, {} expanded, {:.3} s",
            plan.steps.len(),
            solved.stats.expanded,
            solved.stats.total_s
        );
        for s in &plan.steps {
            println!("  {s}");
        }
    }
    code
}
