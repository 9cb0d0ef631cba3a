//! `roblm plan`.

use crate::exit;

/// Plan a household request end to end.
#[derive(Debug, clap::Args)]
pub struct PlanArgs {}

/// Runs `plan`.
pub fn run(_args: PlanArgs) -> u8 {
    eprintln!("error: plan is not available in this build");
    exit::UNSUPPORTED
}
