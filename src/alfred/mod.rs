//! The ALFRED benchmark: dataset loading, world rebuild as PDDL problems, task goals, subgoal compilation.

/// Errors of this module.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// Not available in this build.
    #[error("not available: {0}")]
    Unavailable(String),
}
