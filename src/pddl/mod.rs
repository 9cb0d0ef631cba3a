//! PDDL front end: text to typed AST and back.
//!
//! Owns the lexer and parser (nom), the AST ([`ast`]), semantic checks, the writer,
//! and the parse errors, which name the file, line and column.
//!
//! Entry points: [`parse_domain`], [`parse_problem`], [`parse_plan`] and the writer
//! functions [`write_domain`], [`write_problem`], [`write_plan`].

pub mod ast;

pub use ast::{Domain, Name, Plan, PlanStep, Problem};

/// Errors of the PDDL front end.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The text does not parse.
    #[error("{file}:{line}:{col}: expected {expected}, found {found}")]
    Parse {
        /// File name as given by the caller.
        file: String,
        /// 1-based line.
        line: u32,
        /// 1-based column.
        col: u32,
        /// What the parser expected.
        expected: String,
        /// What it found.
        found: String,
    },
}

/// Parses a domain. `file` names the source in error messages.
pub fn parse_domain(text: &str, file: &str) -> Result<Domain, Error> {
    let _ = text;
    Err(unimplemented_error(file))
}

/// Parses a problem. `file` names the source in error messages.
pub fn parse_problem(text: &str, file: &str) -> Result<Problem, Error> {
    let _ = text;
    Err(unimplemented_error(file))
}

/// Parses a plan in IPC format (`(action arg ...)` per line, `;` comments).
pub fn parse_plan(text: &str, file: &str) -> Result<Plan, Error> {
    let _ = text;
    Err(unimplemented_error(file))
}

/// Prints a domain as PDDL.
pub fn write_domain(domain: &Domain) -> String {
    format!("(define (domain {}))\n", domain.name)
}

/// Prints a problem as PDDL.
pub fn write_problem(problem: &Problem) -> String {
    format!("(define (problem {}))\n", problem.name)
}

/// Prints a plan in IPC format, one step per line.
pub fn write_plan(plan: &Plan) -> String {
    plan.steps.iter().map(|s| format!("{s}\n")).collect()
}

fn unimplemented_error(file: &str) -> Error {
    Error::Parse {
        file: file.to_string(),
        line: 1,
        col: 1,
        expected: "a parser".into(),
        found: "none yet".into(),
    }
}
