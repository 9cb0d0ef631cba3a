//! `roblm-lm`: the `roblm` command line with the language model linked in (feature `lm`).
//! `roblm` hands it the commands that need a model; it runs every command itself.

#[path = "../roblm/alfred.rs"]
mod alfred;
#[path = "../roblm/args.rs"]
mod args;
#[path = "../roblm/check.rs"]
mod check;
#[path = "../roblm/cli.rs"]
mod cli;
#[path = "../roblm/decode.rs"]
mod decode;
#[path = "../roblm/eval.rs"]
mod eval;
#[path = "../roblm/exit.rs"]
mod exit;
#[path = "../roblm/graph2nl.rs"]
mod graph2nl;
#[path = "../roblm/lm.rs"]
mod lm;
mod lm_tools;
#[path = "../roblm/logging.rs"]
mod logging;
mod models;
#[path = "../roblm/paper.rs"]
mod paper;
#[path = "../roblm/plan.rs"]
mod plan;
#[path = "../roblm/setup.rs"]
mod setup;
#[path = "../roblm/signals.rs"]
mod signals;
#[path = "../roblm/solve.rs"]
mod solve;
#[path = "../roblm/train.rs"]
mod train;
mod training;

fn main() -> std::process::ExitCode {
    cli::main()
}
