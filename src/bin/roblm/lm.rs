//! `roblm lm`.

use crate::exit;

/// Language-model tools.
#[derive(Debug, clap::Args)]
pub struct LmArgs {}

/// Runs `lm`.
pub fn run(_args: LmArgs) -> u8 {
    eprintln!("error: lm is not available in this build");
    exit::UNSUPPORTED
}
