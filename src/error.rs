//! The crate-wide error: one variant per module error.

/// Any error of the library.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// PDDL parsing or checking.
    #[error(transparent)]
    Pddl(#[from] crate::pddl::Error),
    /// Plan validation input.
    #[error(transparent)]
    Validate(#[from] crate::validate::Error),
    /// Normalisation and grounding.
    #[error(transparent)]
    Task(#[from] crate::task::Error),
    /// A solver.
    #[error(transparent)]
    Solver(#[from] crate::solver::Error),
    /// Scenes and the knowledge table.
    #[error(transparent)]
    Scene(#[from] crate::scene::Error),
    /// Graph2NL.
    #[error(transparent)]
    Graph2nl(#[from] crate::graph2nl::Error),
    /// A subgoal proposer.
    #[error(transparent)]
    Proposer(#[from] crate::subgoal::ProposerError),
    /// The ALFRED world.
    #[error(transparent)]
    Alfred(#[from] crate::alfred::Error),
    /// The language model.
    #[cfg(feature = "lm")]
    #[error(transparent)]
    Lm(#[from] crate::lm::Error),
    /// The planning pipeline.
    #[error(transparent)]
    Pipeline(#[from] crate::pipeline::Error),
    /// Reading or writing a file.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
}

/// A result with the crate's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;
