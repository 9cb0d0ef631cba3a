//! PDDL front end: text to typed AST and back.
//!
//! Owns the lexer ([`lexer`], nom), the parser (domains, problems, plans), the AST
//! ([`ast`]), the semantic checks ([`check`]), the writer, and the errors ([`Error`]),
//! which name the file, line and column and print the offending line.
//!
//! Entry points: [`parse_domain`], [`parse_problem`], [`parse_plan`] on text, their
//! `*_file` twins ([`parse_domain_file`], [`parse_problem_file`], [`parse_plan_file`])
//! that read a file and use its path in errors, and the writers [`write_domain`],
//! [`write_problem`], [`write_plan`], for which `parse(write(x)) == x`.
//!
//! ```
//! use roblm::pddl;
//! let domain = pddl::parse_domain(
//!     "(define (domain d) (:predicates (p ?x)) (:action a :parameters (?x) :effect (p ?x)))",
//!     "d.pddl",
//! )?;
//! assert_eq!(domain.actions[0].name.as_str(), "a");
//! assert_eq!(pddl::parse_domain(&pddl::write_domain(&domain), "again")?, domain);
//!
//! let err = pddl::parse_domain("(define (domain d) (:action))", "d.pddl").unwrap_err();
//! assert!(err.to_string().starts_with("d.pddl:1:28: expected the action's name, found `)`"));
//! # Ok::<(), pddl::Error>(())
//! ```

pub mod ast;
pub mod check;
mod domain;
mod error;
pub mod lexer;
mod parser;
mod plan;
mod problem;
mod write;

use std::path::Path;

pub use ast::{Domain, Name, Plan, PlanStep, Problem};
pub use check::{check_domain, check_problem, Checked};
pub use domain::parse_domain;
pub use error::{Error, Location, Warning, WarningKind};
pub use plan::parse_plan;
pub use problem::parse_problem;
pub use write::{write_condition, write_domain, write_plan, write_problem};

/// Reads a file as text (at most [`crate::input::MAX_INPUT_BYTES`]); errors name the
/// path.
pub fn read_file(path: impl AsRef<Path>) -> Result<String, Error> {
    let path = path.as_ref();
    crate::input::read_text(path, crate::input::MAX_INPUT_BYTES).map_err(|source| Error::Io {
        file: path.display().to_string(),
        source,
    })
}

/// Reads and parses a domain file; errors name its path.
pub fn parse_domain_file(path: impl AsRef<Path>) -> Result<Domain, Error> {
    let path = path.as_ref();
    parse_domain(&read_file(path)?, &path.display().to_string())
}

/// Reads and parses a problem file; errors name its path.
pub fn parse_problem_file(path: impl AsRef<Path>) -> Result<Problem, Error> {
    let path = path.as_ref();
    parse_problem(&read_file(path)?, &path.display().to_string())
}

/// Reads and parses a plan file (IPC format); errors name its path.
pub fn parse_plan_file(path: impl AsRef<Path>) -> Result<Plan, Error> {
    let path = path.as_ref();
    parse_plan(&read_file(path)?, &path.display().to_string())
}
