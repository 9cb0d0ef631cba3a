//! Planning in a world of one's own: a warehouse robot, its own PDDL domain, its own
//! subgoal verbs and its own proposer, with the library's planner and native solver.
//! Nothing here comes from ALFRED or the household domain.
//!
//! The domain and problems are `domains/warehouse` (`domain.pddl`, `p01`-`p03`); the
//! verbs (`GoTo`, `Fetch`, `Deliver`, `Scan`, `Wrap`) and what each means over the
//! domain's predicates are `domains/warehouse/verbs.txt`. The proposer reads a request
//! with a few keywords, writes the goal it understood and two candidate subgoal chains:
//! a hasty one that only moves the loads, and a careful one that scans and wraps them
//! first. The planner compiles each subgoal into a small problem from the current
//! state, solves it, chains the sub-plans and accepts a candidate only when the chained
//! plan reaches the goal read, so the hasty candidate is refused whenever the request
//! asked for more.
//!
//! ```sh
//! cargo run --example custom_world [PROBLEM REQUEST]
//! cargo run --example custom_world p02 "scan crate1 and crate2 and bring them to dock1"
//! ```

use std::path::Path;
use std::process::ExitCode;
use std::sync::Arc;

use roblm::goal::{Goal, Literal, Term};
use roblm::pddl::{parse_domain_file, parse_problem_file};
use roblm::pipeline::{DomainWorld, PlanRequest, Planner};
use roblm::search::SearchConfig;
use roblm::solver::NativeSolver;
use roblm::subgoal::{
    Proposal, ProposalRequest, ProposerError, Subgoal, SubgoalProposer, SubgoalVocabulary,
};

/// Reads warehouse requests: the loads are the words naming crates or pallets (`them`
/// and `it` mean the loads named before), the destination the word after `to`;
/// `scan` and `wrap` ask for those steps.
struct KeywordProposer;

impl SubgoalProposer for KeywordProposer {
    fn name(&self) -> &str {
        "warehouse-keywords"
    }

    fn propose(&self, request: &ProposalRequest) -> Result<Vec<Proposal>, ProposerError> {
        let sentence = request.goal.to_ascii_lowercase();
        let words: Vec<&str> = sentence
            .split(|c: char| !c.is_ascii_alphanumeric())
            .filter(|w| !w.is_empty())
            .collect();
        let loads: Vec<&str> = words
            .iter()
            .copied()
            .filter(|w| w.starts_with("crate") || w.starts_with("pallet"))
            .collect();
        let destination = words
            .iter()
            .position(|w| *w == "to")
            .and_then(|i| words[i + 1..].iter().find(|w| **w != "the"))
            .copied();
        let (Some(destination), false) = (destination, loads.is_empty()) else {
            return Ok(Vec::new());
        };
        let scan = words.contains(&"scan") || words.contains(&"scanned");
        let wrap = words.contains(&"wrap") || words.contains(&"wrapped");
        // An argument that is an object of the scene is that object, else a type.
        let term = |w: &str| {
            if w.chars().any(|c| c.is_ascii_digit()) {
                Term::named(w)
            } else {
                Term::some(w)
            }
        };
        let mut literals = Vec::new();
        for l in &loads {
            literals.push(Literal::atom("at", vec![term(l), term(destination)]));
            if scan || wrap {
                literals.push(Literal::atom("scanned", vec![term(l)]));
            }
            if wrap {
                literals.push(Literal::atom("wrapped", vec![term(l)]));
            }
        }
        let goal = Goal::new(literals);
        let chain = |careful: bool| -> Vec<Subgoal> {
            let mut out = Vec::new();
            for l in &loads {
                out.push(Subgoal::new("Fetch", &[l]));
                if careful && (scan || wrap) {
                    out.push(Subgoal::new("Scan", &[l]));
                }
                if careful && wrap {
                    out.push(Subgoal::new("Wrap", &[l]));
                }
                out.push(Subgoal::new("Deliver", &[l, destination]));
            }
            out
        };
        Ok([chain(false), chain(true)]
            .into_iter()
            .take(request.max_candidates.max(1))
            .enumerate()
            .map(|(rank, subgoals)| Proposal::new(subgoals, -(rank as f64)).with_goal(goal.clone()))
            .collect())
    }
}

fn main() -> ExitCode {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("domains/warehouse");
    let args: Vec<String> = std::env::args().skip(1).collect();
    let requests: Vec<(String, String)> = match args.as_slice() {
        [problem, request] => vec![(problem.clone(), request.clone())],
        [] => vec![
            ("p01".into(), "Bring crate1 to the dock.".into()),
            (
                "p02".into(),
                "Scan crate1 and crate2 and bring them to dock1.".into(),
            ),
            ("p03".into(), "Wrap pallet1 and take it to dock1.".into()),
            ("p03".into(), "Move pallet1 to dock1.".into()),
        ],
        _ => {
            eprintln!("usage: custom_world [PROBLEM REQUEST]");
            return ExitCode::from(2);
        }
    };
    let verbs = match SubgoalVocabulary::from_file(root.join("verbs.txt")) {
        Ok(v) => Arc::new(v),
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let domain = match parse_domain_file(root.join("domain.pddl")) {
        Ok(d) => d,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let planner = Planner::new(KeywordProposer, NativeSolver::new(SearchConfig::default()));
    let mut failed = false;
    for (name, request) in requests {
        let problem = match parse_problem_file(root.join(format!("{name}.pddl"))) {
            Ok(p) => p,
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::from(2);
            }
        };
        let world = match DomainWorld::new(domain.clone(), problem, verbs.clone()) {
            Ok(w) => w,
            Err(e) => {
                eprintln!("error: {name}: {e}");
                return ExitCode::from(2);
            }
        };
        let report = match planner.plan(&world, &PlanRequest::new(&request)) {
            Ok(r) => r,
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::from(4);
            }
        };
        println!("{name}: {request}");
        if let Some(goal) = &report.read_goal {
            println!("  goal read: {goal}");
        }
        for a in &report.attempts {
            let verdict = match &a.failure {
                None => "accepted".to_string(),
                Some(f) => format!("refused: {}", f.describe(&a.proposal.subgoals)),
            };
            println!(
                "  candidate {}: {verdict}",
                roblm::subgoal::format_plan(&a.proposal.subgoals)
            );
        }
        if !report.achieved() {
            println!(
                "  not achieved: {}",
                report.failure_reason().unwrap_or_default()
            );
            failed = true;
            continue;
        }
        println!(
            "  validated plan, {} actions, cost {}:",
            report.steps.len(),
            report.cost
        );
        for step in &report.steps {
            println!("    {step}");
        }
    }
    if failed {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    }
}
