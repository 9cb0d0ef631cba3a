//! `roblm train`.

use crate::exit;

/// Train a GPT-2 subgoal model on ALFRED.
#[derive(Debug, clap::Args)]
pub struct TrainArgs {}

/// Runs `train`.
pub fn run(_args: TrainArgs) -> u8 {
    eprintln!("error: train is not available in this build");
    exit::UNSUPPORTED
}
