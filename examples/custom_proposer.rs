//! A custom [`SubgoalProposer`] plugged into the same planner: a "recipe book" that reads
//! the goal from the verbs of the request (a household goal over the types it names) and
//! maps the verbs to fixed subgoal templates. The careful book's first candidate reaches
//! its goal; the careless one forgets to wash, so its chained plan misses the goal it
//! read and the planner falls back to solving that goal directly. Every plan is
//! re-checked by the validator either way.
//!
//! ```sh
//! cargo run --example custom_proposer ["REQUEST"]
//! ```

use std::path::Path;
use std::process::ExitCode;

use roblm::alfred::Library;
use roblm::household::{HouseholdGoal, ObjectState};
use roblm::pipeline::{AlfredWorld, PlanRequest, Planner, PlannerOptions};
use roblm::search::SearchConfig;
use roblm::solver::NativeSolver;
use roblm::subgoal::{parse_plan, Proposal, ProposalRequest, ProposerError, SubgoalProposer};

const KITCHEN: &str = "domains/household/scenes/demo/pick_clean_then_place_in_recep-Apple-None-DiningTable-90/trial_demo_kitchen/traj_data.json";
const LAYOUTS: &str = "domains/household/scenes/layouts";

const WASH: &str = "GotoLocation({o}) PickupObject({o}) GotoLocation(sinkbasin) CleanObject({o}) GotoLocation({r}) PutObject({o},{r})";
const HEAT: &str = "GotoLocation({o}) PickupObject({o}) GotoLocation(microwave) HeatObject({o}) GotoLocation({r}) PutObject({o},{r})";
const CARRY: &str = "GotoLocation({o}) PickupObject({o}) GotoLocation({r}) PutObject({o},{r})";

/// Subgoal templates chosen by the verbs of the request, over the first and last scene
/// types it names (`{o}` the object, `{r}` the destination).
struct RecipeBook {
    /// Forgets to wash: proposes only carrying for a washing request (a wrong plan).
    careless: bool,
}

impl SubgoalProposer for RecipeBook {
    fn name(&self) -> &str {
        "recipe-book"
    }

    fn propose(&self, request: &ProposalRequest) -> Result<Vec<Proposal>, ProposerError> {
        let words: Vec<String> = request
            .goal
            .split(|c: char| !c.is_alphanumeric())
            .map(str::to_lowercase)
            .filter(|w| !w.is_empty())
            .collect();
        let has = |set: &[&str]| words.iter().any(|w| set.contains(&w.as_str()));
        let named: Vec<&String> = words
            .iter()
            .filter(|w| request.scene_types.contains(w))
            .collect();
        let Some(object) = named.first() else {
            return Ok(Vec::new());
        };
        let destination = match named.last() {
            Some(d) if d != object => d.as_str(),
            _ if has(&["table"]) => "diningtable",
            _ => "countertop",
        };
        let mut goal = HouseholdGoal::place(object, destination);
        let templates: Vec<&str> = if has(&["wash", "washed", "clean", "rinse", "rinsed"]) {
            goal = goal.with_state(ObjectState::Clean);
            if self.careless {
                vec![CARRY]
            } else {
                vec![WASH, CARRY]
            }
        } else if has(&["heat", "heated", "warm", "hot"]) {
            goal = goal.with_state(ObjectState::Hot);
            vec![HEAT, CARRY]
        } else {
            vec![CARRY]
        };
        let goal = goal.to_goal();
        // The verbs of the world the planner asks for (the household verbs here).
        let verbs = request
            .vocabulary
            .clone()
            .unwrap_or_else(roblm::household::vocabulary);
        Ok(templates
            .into_iter()
            .take(request.max_candidates.max(1))
            .enumerate()
            .map(|(k, t)| {
                // The plan text format: `0.GotoLocation(apple) 1.PickupObject(apple) ...`.
                let text = t
                    .replace("{o}", object)
                    .replace("{r}", destination)
                    .split_whitespace()
                    .enumerate()
                    .map(|(i, step)| format!("{i}.{step}"))
                    .collect::<Vec<_>>()
                    .join(" ");
                // An unparseable text is an empty proposal, which the planner skips.
                Proposal::new(parse_plan(&text, &verbs).unwrap_or_default(), -(k as f64))
                    .with_goal(goal.clone())
            })
            .collect())
    }
}

fn main() -> ExitCode {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let request = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "Put a washed apple on the table.".to_string());
    let world = match Library::new(&root.join(LAYOUTS))
        .world(&root.join(KITCHEN))
        .map_err(|e| e.to_string())
        .and_then(|w| AlfredWorld::new(w).map_err(|e| e.to_string()))
    {
        Ok(w) => w,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let mut code = ExitCode::SUCCESS;
    for (title, careless) in [("careful", false), ("careless", true)] {
        let planner = Planner::new(
            RecipeBook { careless },
            NativeSolver::new(SearchConfig::default()),
        )
        .with_options(PlannerOptions::default().with_candidates(2));
        let report = match planner.plan(&world, &PlanRequest::new(&request)) {
            Ok(r) => r,
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::from(4);
            }
        };
        println!("== {title}");
        for p in &report.proposals {
            println!("  proposal: {}", p.text);
        }
        for a in report.attempts.iter().filter(|a| a.failure.is_some()) {
            if let Some(f) = &a.failure {
                println!(
                    "  proposal {} refused: {}",
                    a.index,
                    f.describe(&a.proposal.subgoals)
                );
            }
        }
        match report.failure_reason() {
            None => println!(
                "  achieved by {}: {} actions, cost {}",
                report.path.describe(),
                report.steps.len(),
                report.cost
            ),
            Some(why) => {
                println!("  not achieved: {why}");
                code = ExitCode::from(1);
            }
        }
    }
    code
}
