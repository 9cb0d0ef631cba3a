//! Proposals of the shipped GPT-2 on real requests: the first `valid_seen` trajectories'
//! requests with their graph contexts, proposed at 1, 4, 8 and 16 beams (constrained and
//! typed decoding, as `roblm plan` does). Prints a table of proposals/s and the median
//! and slowest time per request; building the contexts is not timed.
//!
//! Run: `cargo bench --features lm --bench proposals [-- TRAJECTORIES]` (default 10; needs
//! `../shared` and `models/gpt2-graph`, prints a skip message without them).

mod common;
use common::shared;

use std::path::Path;
use std::time::Instant;

use roblm::alfred::dataset::trajectory_files;
use roblm::alfred::{Library, Trajectory};
use roblm::lm::{Decoding, Gpt2Proposer, ProposerOptions};
use roblm::pipeline::{AlfredWorld, ContextMode, ContextSource, World};
use roblm::subgoal::{ProposalRequest, SubgoalProposer};

fn requests(shared: &Path, trajectories: usize) -> Vec<ProposalRequest> {
    let split = shared.join("alfred/json_2.1.0/valid_seen");
    let Ok(files) = trajectory_files(&split, None) else {
        return Vec::new();
    };
    let mut library = Library::new(&shared.join("alfred/layouts"));
    let mut out = Vec::new();
    for file in files.iter().take(trajectories) {
        let Ok(trajectory) = Trajectory::load(file) else {
            continue;
        };
        let Ok(world) = library.world_of(file, &trajectory) else {
            continue;
        };
        let Ok(world) = AlfredWorld::new(world) else {
            continue;
        };
        let world = world.with_context(ContextSource::default().with_mode(ContextMode::Graph));
        for (sentence, _) in trajectory.requests() {
            if let Ok(context) = world.context(&sentence) {
                out.push(ProposalRequest {
                    goal: sentence,
                    context: context.text,
                    scene_types: context.scene_types,
                    goal_vocabulary: context.goal_vocabulary,
                    vocabulary: Some(world.vocabulary()),
                    max_candidates: 1,
                });
            }
        }
    }
    out
}

fn main() {
    let Some(shared) = shared() else { return };
    let model = Path::new(env!("CARGO_MANIFEST_DIR")).join("models/gpt2-graph");
    if !model.join("model.safetensors").is_file() {
        eprintln!("skipped: no model at {}", model.display());
        return;
    }
    let trajectories = std::env::args()
        .skip(1)
        .find_map(|a| a.parse::<usize>().ok())
        .unwrap_or(10);
    // As `roblm plan` and `roblm eval` run it: one libtorch thread.
    tch::set_num_threads(1);
    let requests = requests(&shared, trajectories);
    if requests.is_empty() {
        eprintln!("skipped: no request could be built");
        return;
    }
    println!(
        "{} requests from {trajectories} valid_seen trajectories, models/gpt2-graph, CPU, {} libtorch thread",
        requests.len(),
        tch::get_num_threads()
    );
    println!("| beams | proposals/s | median ms | max ms | candidates |");
    println!("|---:|---:|---:|---:|---:|");
    for beams in [1usize, 4, 8, 16] {
        let options = ProposerOptions {
            decoding: if beams == 1 {
                Decoding::Greedy
            } else {
                Decoding::Beam {
                    beams,
                    length_penalty: 1.0,
                }
            },
            ..ProposerOptions::default()
        };
        let proposer = match Gpt2Proposer::load(&model, options) {
            Ok(p) => p,
            Err(e) => {
                eprintln!("skipped: {e}");
                return;
            }
        };
        // One warm-up request: the first call pays for libtorch's lazy set-up.
        let _ = proposer.propose(&requests[0]);
        let mut times = Vec::with_capacity(requests.len());
        let mut candidates = 0;
        let start = Instant::now();
        for request in &requests {
            let request = ProposalRequest {
                max_candidates: beams,
                ..request.clone()
            };
            let t = Instant::now();
            candidates += proposer.propose(&request).map_or(0, |p| p.len());
            times.push(t.elapsed().as_secs_f64() * 1e3);
        }
        let total = start.elapsed().as_secs_f64();
        times.sort_by(f64::total_cmp);
        println!(
            "| {beams} | {:.1} | {:.1} | {:.1} | {:.1} |",
            requests.len() as f64 / total,
            times[times.len() / 2],
            times.last().copied().unwrap_or(0.0),
            candidates as f64 / requests.len() as f64
        );
    }
}
