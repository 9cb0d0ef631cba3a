//! `roblm solve`.

use crate::exit;

/// Solve a PDDL task.
#[derive(Debug, clap::Args)]
pub struct SolveArgs {}

/// Runs `solve`.
pub fn run(_args: SolveArgs) -> u8 {
    eprintln!("error: solve is not available in this build");
    exit::UNSUPPORTED
}
