//! Plan validation on the lifted PDDL semantics, independent of any search code.

/// Errors of this module.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// Not available in this build.
    #[error("not available: {0}")]
    Unavailable(String),
}
