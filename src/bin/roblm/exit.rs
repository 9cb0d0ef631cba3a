//! Exit codes shared by every `roblm` command.
#![allow(dead_code)] // each command uses its own subset

/// Success.
pub const SUCCESS: u8 = 0;
/// A negative answer: an invalid plan, a task not achieved.
pub const NEGATIVE: u8 = 1;
/// Bad input or usage.
pub const BAD_INPUT: u8 = 2;
/// An unsupported feature.
pub const UNSUPPORTED: u8 = 3;
/// An external program failed.
pub const EXTERNAL: u8 = 4;
/// `solve`: proven unsolvable.
pub const UNSOLVABLE: u8 = 10;
/// `solve`: search ended without plan or proof.
pub const INCOMPLETE: u8 = 11;
/// `solve`: a budget ran out.
pub const BUDGET: u8 = 12;

/// The exit code of a solver's error: bad input 2 (Fast Downward's input errors too: a
/// task or search string only it rejects), unsupported 3, a failed external program 4.
pub fn of_solver_error(e: &roblm::solver::Error) -> u8 {
    use roblm::solver::fast_downward::FdError;
    use roblm::solver::Error;
    match e {
        Error::InvalidTask(_) => BAD_INPUT,
        Error::Unsupported(_) => UNSUPPORTED,
        Error::FastDownward(FdError::Reported { code, .. }) if code.is_input_error() => BAD_INPUT,
        Error::FastDownward(FdError::Reported { code, .. }) if code.is_unsupported() => UNSUPPORTED,
        Error::FastDownward(FdError::Config(_)) => BAD_INPUT,
        _ => EXTERNAL,
    }
}

/// The exit code of a PDDL front-end error: unsupported 3 (a construct read but not
/// planned with, such as a numeric comparison), bad input 2 otherwise.
pub fn of_pddl_error(e: &roblm::pddl::Error) -> u8 {
    match e {
        roblm::pddl::Error::Unsupported { .. } => UNSUPPORTED,
        _ => BAD_INPUT,
    }
}

/// A PDDL front-end error with its exit code.
pub fn pddl_failure(e: roblm::pddl::Error) -> Failure {
    (of_pddl_error(&e), e.to_string())
}

/// The text appended to `roblm --help`.
pub const HELP: &str = "\
Exit codes:
  0   success
  1   a negative answer (invalid plan, task not achieved)
  2   bad input or usage
  3   unsupported feature
  4   an external program failed
  10  solve: proven unsolvable
  11  solve: search ended without plan or proof
  12  solve: budget exhausted";

/// An error with its exit code.
pub type Failure = (u8, String);
