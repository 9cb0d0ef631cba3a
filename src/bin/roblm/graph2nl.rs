//! `roblm graph2nl`.

use crate::exit;

/// Describe a scene as Graph2NL text.
#[derive(Debug, clap::Args)]
pub struct Graph2nlArgs {}

/// Runs `graph2nl`.
pub fn run(_args: Graph2nlArgs) -> u8 {
    eprintln!("error: graph2nl is not available in this build");
    exit::UNSUPPORTED
}
