//! What `roblm` does with the commands that need a language model, which this binary
//! does not link. In an `lm` build it hands them to `roblm-lm` beside it (the same
//! command line with libtorch linked in): the process is replaced, so arguments, exit
//! code, signals and output are the other binary's. Built without `lm` it says so
//! (exit 3). Keeping libtorch out of `roblm` keeps every symbolic command's start-up at
//! a few milliseconds: libtorch's loading and static initialisers take about 0.3 s and
//! 100 MB before `main` runs (docs/speed.md).

use std::path::Path;

use roblm::SubgoalProposer;

use crate::decode::Decode;
use crate::exit;
use crate::exit::Failure;
use crate::lm::LmArgs;
use crate::train::TrainArgs;

/// What a model command says in a build without the feature.
const WITHOUT_LM: &str = "roblm was built without the lm feature (rebuild with `--features lm`)";

/// The binary that runs model commands, beside this one.
const LM_BINARY: &str = "roblm-lm";

/// Set in the environment of the binary a command is handed to: a `roblm-lm` that is
/// itself a `roblm` (a copy, a link, a build without the language model under that
/// name) would hand the command on again, replacing itself for ever.
const HANDED_OVER: &str = "ROBLM_HANDED_OVER";

/// Hands a command that needs a model (`needs_model`) to `roblm-lm` (in an `lm` build);
/// `None` when this binary runs it. Returns only when the hand-over failed, with the exit code.
pub fn hand_over(needs_model: bool) -> Option<u8> {
    if !cfg!(feature = "lm") || !needs_model {
        return None;
    }
    if let Some(from) = std::env::var_os(HANDED_OVER) {
        eprintln!(
            "error: this command needs the language model, and {} was handed it by {} \
             but is not the language model binary (a copy or link of roblm?); build it \
             with `cargo build --features lm --bins`",
            std::env::current_exe()
                .map(|p| p.display().to_string())
                .unwrap_or_else(|_| LM_BINARY.to_string()),
            Path::new(&from).display()
        );
        return Some(exit::UNSUPPORTED);
    }
    let me = match std::env::current_exe() {
        Ok(me) => me,
        Err(e) => {
            eprintln!("error: cannot find this binary's folder to start {LM_BINARY}: {e}");
            return Some(exit::UNSUPPORTED);
        }
    };
    let lm = me.with_file_name(format!("{LM_BINARY}{}", std::env::consts::EXE_SUFFIX));
    let mut child = std::process::Command::new(&lm);
    child
        .args(std::env::args_os().skip(1))
        .env(HANDED_OVER, &me);
    let failure = run_in_place(child);
    eprintln!(
        "error: this command needs the language model binary {} ({failure}); build it \
         with `cargo build --features lm --bins`",
        lm.display()
    );
    Some(exit::UNSUPPORTED)
}

/// Replaces this process with `child`; returns only why that failed.
#[cfg(unix)]
fn run_in_place(mut child: std::process::Command) -> std::io::Error {
    use std::os::unix::process::CommandExt;
    child.exec()
}

/// Runs `child` and exits with its code (no `exec` here).
#[cfg(not(unix))]
fn run_in_place(mut child: std::process::Command) -> std::io::Error {
    match child.status() {
        Ok(status) => std::process::exit(status.code().unwrap_or(exit::EXTERNAL as i32)),
        Err(e) => e,
    }
}

/// libtorch's threads: nothing to set without libtorch.
pub fn set_lm_threads(_threads: i32) {}

/// A model folder's proposer: not in this binary.
pub fn load_model(
    option: &str,
    dir: &Path,
    _decode: Decode,
) -> Result<Box<dyn SubgoalProposer>, Failure> {
    Err((
        exit::UNSUPPORTED,
        format!(
            "{option} {}: language models need roblm built with `--features lm` (or use `--model rules`)",
            dir.display()
        ),
    ))
}

/// The proposer as it is; a goal reader needs roblm built with `--features lm`.
pub fn with_goal_reader(
    proposer: Box<dyn SubgoalProposer>,
    chosen: Option<&crate::decode::ChosenFolder>,
    _reader: &crate::decode::GoalReaderArgs,
) -> Result<Box<dyn SubgoalProposer>, Failure> {
    match chosen {
        None => Ok(proposer),
        Some(chosen) => Err((
            exit::UNSUPPORTED,
            format!(
                "{}: goal readers need roblm built with `--features lm`",
                chosen.named_by
            ),
        )),
    }
}

/// `roblm lm`: not in this binary.
pub fn run_lm(_args: LmArgs) -> u8 {
    eprintln!("error: {WITHOUT_LM}");
    exit::UNSUPPORTED
}

/// `roblm train`: not in this binary.
pub fn run_train(_args: TrainArgs) -> u8 {
    eprintln!("error: {WITHOUT_LM}");
    exit::UNSUPPORTED
}
