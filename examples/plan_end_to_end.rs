//! End-to-end planning in the kitchen the project ships: a request in words becomes
//! subgoals, each subgoal a small PDDL problem solved from the current state, and the
//! sub-plans one validated plan, printed as robot actions (AI2-THOR ids and poses).
//!
//! Built with `--features lm`, it uses a shipped GPT-2 model (`models/gpt2-graph`, else
//! `models/gpt2-none`) as `roblm plan` does by default, with the goal model and the goal
//! reader the model folder names (`lm::ModelFolder`; the reader's sentence encoder is set
//! up by `bash scripts/setup_sentence_encoder.sh`, and without it the model plans alone);
//! otherwise, or when no model is there, the rule-based proposer.
//!
//! ```sh
//! cargo run --example plan_end_to_end ["REQUEST"]
//! cargo run --features lm --example plan_end_to_end ["REQUEST"]
//! ```

use std::path::Path;
use std::process::ExitCode;

use roblm::alfred::Library;
use roblm::pipeline::rules::RuleProposer;
use roblm::pipeline::{AlfredWorld, ContextMode, ContextSource, PlanRequest, Planner};
use roblm::search::SearchConfig;
use roblm::solver::NativeSolver;
use roblm::SubgoalProposer;

const KITCHEN: &str = "domains/household/scenes/demo/pick_clean_then_place_in_recep-Apple-None-DiningTable-90/trial_demo_kitchen/traj_data.json";
const LAYOUTS: &str = "domains/household/scenes/layouts";

/// A shipped GPT-2 model as `roblm plan` uses it by default (with the goal model and the
/// goal reader its `roblm.json` names) and the contexts they read, when this build has
/// the language model.
#[cfg(feature = "lm")]
fn proposer(root: &Path) -> (Box<dyn SubgoalProposer>, ContextSource) {
    use roblm::lm::{Gpt2Proposer, ModelFolder};
    let encoder = root.join("target/sentence-encoder");
    for name in ["gpt2-graph", "gpt2-none"] {
        let dir = root.join("models").join(name);
        if !dir.join("model.safetensors").is_file() {
            continue;
        }
        let folder = match ModelFolder::open(&dir) {
            Ok(folder) => folder,
            Err(e) => {
                eprintln!("{e}");
                continue;
            }
        };
        match folder.proposer(ModelFolder::planning_options(), &encoder) {
            Ok(p) => return (p, folder.context()),
            Err(e) => eprintln!(
                "{e}\n(bash scripts/setup_sentence_encoder.sh sets up the encoder); \
                 planning with the model alone"
            ),
        }
        match Gpt2Proposer::load(&dir, ModelFolder::planning_options()) {
            // Its own context alone: no goal model reads another.
            Ok(p) => return (Box::new(p), folder.recorded().source()),
            Err(e) => eprintln!("{}: {e}", dir.display()),
        }
    }
    eprintln!("no shipped model could be loaded; using the rule-based proposer");
    (
        Box::new(RuleProposer::new()),
        ContextSource::default().with_mode(ContextMode::Graph),
    )
}

#[cfg(not(feature = "lm"))]
fn proposer(_: &Path) -> (Box<dyn SubgoalProposer>, ContextSource) {
    (
        Box::new(RuleProposer::new()),
        ContextSource::default().with_mode(ContextMode::Graph),
    )
}

fn main() -> ExitCode {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let request = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "Put a washed apple on the table.".to_string());
    let world = match Library::new(&root.join(LAYOUTS)).world(&root.join(KITCHEN)) {
        Ok(w) => w,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let (proposer, context) = proposer(root);
    let world = match AlfredWorld::new(world) {
        Ok(w) => w.with_context(context.clone()),
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    println!("proposer: {}, context: {}", proposer.name(), context.mode);
    let planner = Planner::from_boxes(
        proposer,
        Box::new(NativeSolver::new(SearchConfig::default())),
    );
    let report = match planner.plan(&world, &PlanRequest::new(&request)) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(4);
        }
    };
    println!("request: {request}");
    if !report.context.is_empty() {
        println!("context: {}", report.context);
    }
    for (i, s) in report.subgoals.iter().enumerate() {
        println!("subgoal {i}: {s}");
    }
    if !report.achieved() {
        println!(
            "not achieved: {}",
            report.failure_reason().unwrap_or_default()
        );
        return ExitCode::from(1);
    }
    println!(
        "validated plan, {} actions ({}), {:.3} s:",
        report.steps.len(),
        report.path.describe(),
        report.timings.total_s
    );
    for a in world
        .robot_json(&report.steps)
        .as_array()
        .into_iter()
        .flatten()
    {
        println!("  {a}");
    }
    ExitCode::SUCCESS
}
