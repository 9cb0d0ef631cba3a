//! `roblm alfred`.

use crate::exit;

/// ALFRED dataset tools.
#[derive(Debug, clap::Args)]
pub struct AlfredArgs {}

/// Runs `alfred`.
pub fn run(_args: AlfredArgs) -> u8 {
    eprintln!("error: alfred is not available in this build");
    exit::UNSUPPORTED
}
