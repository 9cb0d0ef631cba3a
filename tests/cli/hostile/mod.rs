//! Hostile inputs against the `roblm` command line, one module per kind of fault, each
//! test named after the case it keeps fixed (`case_01_...` for the first kind: budgets
//! in grounding; docs/cli.md says what each exit code means).
//!
//! Every test runs the built binary in a sandbox (see `support`) and asserts the exit
//! code, that stderr names the file and position or the field at fault, and that
//! nothing is left behind: no temporary folder, no partial output, no child process.
//! Budgets are checked with generous bounds (limit x 1.2 + 2 s), never exact timings.
//! Tests that need Fast Downward find it as the library suite's Fast Downward tests do, and skip
//! with a message when it is absent; most use a shell script standing in for it.

mod support;

mod alfred;
mod budgets;
mod checks;
mod costs;
mod exit_codes;
mod fast_downward;
mod graph2nl;
mod inputs;
#[cfg(feature = "lm")]
mod lm;
mod outputs;
