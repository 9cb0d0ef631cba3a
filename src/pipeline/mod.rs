//! The neuro-symbolic planner: subgoals to small PDDL problems to one chained, validated plan; ALFRED evaluation.

/// Errors of this module.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// Not available in this build.
    #[error("not available: {0}")]
    Unavailable(String),
}
