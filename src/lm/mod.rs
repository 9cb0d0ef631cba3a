//! GPT-2 in libtorch (feature `lm`): config, model, tokenizer, training, generation, and the GPT-2 subgoal proposer.

/// Errors of this module.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// Not available in this build.
    #[error("not available: {0}")]
    Unavailable(String),
}
