//! GPT-2 in libtorch (feature `lm`): config, model, tokenizer, sample format, training,
//! generation, and the GPT-2 subgoal proposer.
//!
//! - [`Gpt2Config`] ([`config`]): the model's shape, Hugging Face `config.json` in and out.
//! - [`Gpt2`] ([`model`]): the network; loads and saves Hugging Face checkpoints
//!   (`model.safetensors`) unchanged, with a key/value cache for decoding.
//! - [`CpuGpt2`] ([`cpu`]): the same network evaluated over its weights on the CPU
//!   without libtorch's per-operation cost, what proposals decode with there.
//! - [`PlanTokenizer`] ([`tokenizer`]): a GPT-2 `tokenizer.json`, or a byte-level BPE trained
//!   on the training texts, with the special tokens `<SEP>`, `<BOS>`, `<EOS>`.
//! - [`TrainingSample`] ([`sample`]): `sentence [<SEP> context] <BOS> [GOAL ; ]0.Action(arg) ... <EOS>`,
//!   and [`alfred_samples`], which writes them from an ALFRED split.
//! - [`train`]: causal-LM fine-tuning or training from scratch on the plan tokens.
//! - [`generate`]: greedy, sampling, beam search, batched, optionally constrained, over
//!   any [`Decoder`].
//! - [`Gpt2Proposer`] ([`proposer`]): a [`SubgoalProposer`](crate::SubgoalProposer).
//! - [`SentenceEncoder`] ([`encoder`]): a pretrained BERT sentence encoder (such as
//!   all-MiniLM-L6-v2), and [`EncoderGoalReader`] ([`goal_reader`]): heads on it that
//!   read a request's goal a second way, to re-rank the proposer's candidates
//!   ([`RerankedProposer`](crate::subgoal::RerankedProposer)).
//! - [`ModelFolder`] ([`folder`]): a model folder as the planner uses it by default, the
//!   proposer re-ranked by the goal reader its `roblm.json` names, and its context.
//!
//! ```no_run
//! use roblm::lm::{Gpt2Proposer, ProposerOptions};
//! use roblm::subgoal::{ProposalRequest, SubgoalProposer};
//! let proposer = Gpt2Proposer::load("models/gpt2-none", ProposerOptions::default())?;
//! let request = ProposalRequest {
//!     goal: "put a washed apple on the table".into(),
//!     max_candidates: 3,
//!     ..Default::default()
//! };
//! for p in proposer.propose(&request)? {
//!     println!("{:.2} {}", p.score, p.text);
//! }
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use std::path::Path;

pub mod config;
pub mod cpu;
pub mod encoder;
pub mod folder;
pub mod generate;
pub mod goal_reader;
pub mod model;
pub mod proposer;
mod rng;
pub mod sample;
pub mod tokenizer;
pub mod train;

pub use config::Gpt2Config;
pub use cpu::{CpuCache, CpuGpt2};
pub use encoder::SentenceEncoder;
pub use folder::ModelFolder;
pub use generate::{Decoder, Decoding, GenerateOptions, Generated, Generator};
pub use goal_reader::{
    alfred_goal_examples, train_goal_reader, EncoderGoalReader, GoalReaderOptions,
};
pub use model::{Gpt2, KvCache};
pub use proposer::{Backend, Gpt2Proposer, ProposerOptions};
pub use sample::{alfred_samples, MissingTarget, SampleOptions, TrainingSample};
pub use tokenizer::PlanTokenizer;
pub use train::{PhaseSeconds, TrainOptions, TrainReport, Trainer};

/// Errors of the language model.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// libtorch failed.
    #[error("libtorch: {0}")]
    Torch(#[from] tch::TchError),
    /// Reading or writing a file.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
    /// A JSON file is malformed.
    #[error("{path}: {message}")]
    Json {
        /// The file.
        path: String,
        /// What is wrong (serde's message names the field, line and column).
        message: String,
    },
    /// A configuration field is unusable.
    #[error("config field `{field}`: {message}")]
    Config {
        /// The field.
        field: String,
        /// Why.
        message: String,
    },
    /// A checkpoint does not fit the model.
    #[error("checkpoint {path}: {message}")]
    Checkpoint {
        /// The file.
        path: String,
        /// What is wrong.
        message: String,
    },
    /// The tokenizer failed or lacks a needed token.
    #[error("tokenizer: {0}")]
    Tokenizer(String),
    /// Training data is unusable.
    #[error("{path}: {message}")]
    Data {
        /// The file or folder.
        path: String,
        /// What is wrong (with the field).
        message: String,
    },
    /// Tensors of unexpected shapes (a bug, reported instead of a panic).
    #[error("shape: {0}")]
    Shape(String),
    /// A bad argument (too long a sequence, zero beams...).
    #[error("{0}")]
    Invalid(String),
    /// Something this implementation does not support.
    #[error("unsupported: {0}")]
    Unsupported(String),
}

impl Error {
    pub(crate) fn io(path: impl AsRef<Path>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.as_ref().display().to_string(),
            source,
        }
    }
}

/// Writes `bytes` to `path` with the crate's output writer ([`crate::output::write`]).
pub(crate) fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), Error> {
    crate::output::write(path, bytes).map_err(|e| Error::io(path, e))
}

/// The device to compute on: CUDA when libtorch sees a GPU, else the CPU.
pub fn default_device() -> tch::Device {
    tch::Device::cuda_if_available()
}
