//! `roblm`: the command line, without libtorch. Every command runs here except those
//! that need a language model (`lm`, `train`, `plan`/`eval` with a model folder): in an
//! `lm` build they are handed to `roblm-lm` beside this binary, so the symbolic commands
//! never load libtorch (see `models`).

mod alfred;
mod args;
mod check;
mod cli;
mod decode;
mod eval;
mod exit;
mod graph2nl;
mod lm;
mod logging;
mod models;
mod paper;
mod plan;
mod setup;
mod signals;
mod solve;
mod train;

fn main() -> std::process::ExitCode {
    cli::main()
}
