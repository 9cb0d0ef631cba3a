//! From the PDDL AST to a compact ground task: normalisation, grounding, axioms, goal views.

/// Errors of this module.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// Not available in this build.
    #[error("not available: {0}")]
    Unavailable(String),
}
