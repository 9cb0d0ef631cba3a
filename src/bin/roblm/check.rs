//! `roblm check` and `roblm validate`.

use std::path::PathBuf;

use crate::exit;

/// Parse and check a domain, and optionally a problem against it.
#[derive(Debug, clap::Args)]
pub struct CheckArgs {
    /// The domain file.
    pub domain: PathBuf,
    /// A problem file to check against the domain.
    pub problem: Option<PathBuf>,
}

/// Validate a plan for a problem.
#[derive(Debug, clap::Args)]
pub struct ValidateArgs {
    /// The domain file.
    pub domain: PathBuf,
    /// The problem file.
    pub problem: PathBuf,
    /// The plan file (IPC format).
    pub plan: PathBuf,
}

/// Runs `check`.
pub fn run_check(_args: CheckArgs) -> u8 {
    eprintln!("error: check is not available in this build");
    exit::UNSUPPORTED
}

/// Runs `validate`.
pub fn run_validate(_args: ValidateArgs) -> u8 {
    eprintln!("error: validate is not available in this build");
    exit::UNSUPPORTED
}
