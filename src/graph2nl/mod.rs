//! Graph2NL: scene graphs to the text the language model reads (verbose words or
//! condensed symbols).
//!
//! - [`relations`]: the mapping table from geometry to words and symbols, and the
//!   symbol lists to register as special tokens;
//! - [`describe`]: the graph, full and scene contexts;
//! - [`target`]: the target type named by a goal sentence.

pub mod describe;
pub mod relations;
pub mod target;

pub use describe::{
    describe_target, full_context, scene_context, Context, DescribeOptions, Describer, Form,
};
pub use relations::Relation;
pub use target::{find_target, TargetMatch, TargetTable};

/// Errors of this module.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// Not available in this build.
    #[error("not available: {0}")]
    Unavailable(String),
}
