//! `roblm eval`.

use crate::exit;

/// Evaluate the planner on an ALFRED split.
#[derive(Debug, clap::Args)]
pub struct EvalArgs {}

/// Runs `eval`.
pub fn run(_args: EvalArgs) -> u8 {
    eprintln!("error: eval is not available in this build");
    exit::UNSUPPORTED
}
