//! The `roblm` command line as a user runs it: one module per command (output, JSON and
//! exit codes), and `hostile`, one module per kind of hostile input.

#[path = "../common/mod.rs"]
mod common;
#[path = "../fast_downward_support/mod.rs"]
mod fast_downward_support;

mod alfred;
mod fast_downward;
mod graph2nl;
mod hostile;
mod lm;
mod pddl;
mod solver;
mod validate;
