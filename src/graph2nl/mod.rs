//! Graph2NL: scene graphs to the text the language model reads (verbose words or condensed symbols).

/// Errors of this module.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// Not available in this build.
    #[error("not available: {0}")]
    Unavailable(String),
}
