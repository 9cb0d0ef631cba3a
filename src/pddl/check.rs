//! Semantic checks (placeholder while the parser lands).
use crate::pddl::ast::{Domain, Problem};
use crate::pddl::error::{Error, Warning};

/// Result of a check.
pub type Checked = Vec<Warning>;

/// Checks a domain.
pub fn check_domain(_d: &Domain) -> Result<Checked, Error> {
    Ok(Vec::new())
}
/// Checks a problem.
pub fn check_problem(_d: &Domain, _p: &Problem) -> Result<Checked, Error> {
    Ok(Vec::new())
}

/// Checks a domain; errors name `file`.
pub fn check_domain_in(d: &Domain, _file: &str) -> Result<Checked, Error> {
    check_domain(d)
}
/// Checks a problem; errors name the files.
pub fn check_problem_in(d: &Domain, _df: &str, p: &Problem, _pf: &str) -> Result<Checked, Error> {
    check_problem(d, p)
}
