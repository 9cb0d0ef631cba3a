//! A model folder as the planner uses it by default: the GPT-2 proposer, re-ranked by the
//! goal reader its `roblm.json` names, and the context the model was trained to read.
//! It is what `roblm plan` and `roblm eval` load without options, so a program that
//! plans through the library gets the plans the command line gets.
//!
//! ```no_run
//! use roblm::lm::ModelFolder;
//! let folder = ModelFolder::open("models/gpt2-graph")?;
//! // The shipped reader's heads were trained on all-MiniLM-L6-v2's embeddings
//! // (`bash scripts/setup_sentence_encoder.sh` puts it in target/sentence-encoder).
//! let options = ModelFolder::planning_options();
//! let proposer = folder.proposer(options, "target/sentence-encoder")?;
//! let context = folder.context(); // what a world should write for it
//! # let _ = (proposer, context);
//! # Ok::<(), roblm::lm::Error>(())
//! ```

use std::path::{Path, PathBuf};

use super::{Decoding, EncoderGoalReader, Error, Gpt2Proposer, ProposerOptions, SentenceEncoder};
use crate::pipeline::context::MODEL_CONTEXT_FILE;
use crate::pipeline::{ContextSource, ModelContext};
use crate::subgoal::{RerankedProposer, SubgoalProposer};

/// The weight of the named goal reader's log-probability beside the model's own score,
/// as the command line's `--goal-reader-weight` defaults to.
pub const DEFAULT_GOAL_READER_WEIGHT: f64 = 1.0;

/// The beams `roblm plan` and `roblm eval` decode with by default (`--beams`): one
/// candidate per beam for the planner's eight (`PlannerOptions::candidates`).
pub const PLANNING_BEAMS: usize = 8;

/// A model folder (`config.json`, `model.safetensors`, `tokenizer.json`, and what
/// `roblm train` records beside them) and what it says about planning with it.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelFolder {
    dir: PathBuf,
    recorded: ModelContext,
}

impl ModelFolder {
    /// Reads what the folder records ([`ModelContext::of_folder`]); the weights are
    /// loaded by [`proposer`](Self::proposer). A folder that is not there, or whose
    /// `roblm.json` cannot be read, is an error naming it.
    pub fn open(dir: impl AsRef<Path>) -> Result<Self, Error> {
        let dir = dir.as_ref().to_path_buf();
        if !dir.is_dir() {
            return Err(Error::io(
                &dir,
                std::io::Error::new(std::io::ErrorKind::NotFound, "no such model folder"),
            ));
        }
        let recorded = ModelContext::of_folder(&dir).map_err(|e| Error::Data {
            path: dir.join(MODEL_CONTEXT_FILE).display().to_string(),
            message: e.to_string(),
        })?;
        Ok(ModelFolder { dir, recorded })
    }

    /// The decoding the command line plans with by default: [`ProposerOptions`]'s,
    /// with [`PLANNING_BEAMS`] beams.
    pub fn planning_options() -> ProposerOptions {
        ProposerOptions {
            decoding: Decoding::Beam {
                beams: PLANNING_BEAMS,
                length_penalty: 1.0,
            },
            ..ProposerOptions::default()
        }
    }

    /// The folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// What the folder records about its context and goal reader.
    pub fn recorded(&self) -> &ModelContext {
        &self.recorded
    }

    /// The context source a world should write this model's contexts with: the style and
    /// mode it was trained with.
    pub fn context(&self) -> ContextSource {
        self.recorded.source()
    }

    /// The goal reader the folder's `roblm.json` names, found from the folder; `None`
    /// when it names none.
    pub fn goal_reader(&self) -> Option<PathBuf> {
        self.recorded.goal_reader_in(&self.dir)
    }

    /// The model's proposer as the planner uses it by default: the GPT-2 decoding as
    /// `options` say, its candidates re-ranked by the goal reader the folder names
    /// ([`DEFAULT_GOAL_READER_WEIGHT`]), whose heads read the embeddings of the sentence
    /// encoder in `encoder` (a Hugging Face BERT folder; the one the reader was trained
    /// on). A folder that names no reader gives the GPT-2 alone and never opens
    /// `encoder`. A named reader or encoder that cannot be loaded is an error naming
    /// `roblm.json`, so a caller can choose [`Gpt2Proposer::load`] (no reader) instead.
    pub fn proposer(
        &self,
        options: ProposerOptions,
        encoder: impl AsRef<Path>,
    ) -> Result<Box<dyn SubgoalProposer>, Error> {
        let model = Gpt2Proposer::load(&self.dir, options)?;
        let Some(reader) = self.goal_reader() else {
            return Ok(Box::new(model));
        };
        let named = |e: Error| Error::Data {
            path: self.dir.join(MODEL_CONTEXT_FILE).display().to_string(),
            message: format!("its goal reader {}: {e}", reader.display()),
        };
        let encoder = SentenceEncoder::load(encoder.as_ref()).map_err(named)?;
        reranked_by_reader(
            Box::new(model),
            &reader,
            encoder,
            DEFAULT_GOAL_READER_WEIGHT,
        )
        .map_err(named)
    }
}

/// `proposer`'s candidates re-ranked by the goal reader in `reader` (its heads, on
/// `encoder`'s embeddings), its log-probability weighted by `weight`: what the
/// planning commands and [`ModelFolder::proposer`] compose.
pub fn reranked_by_reader(
    proposer: Box<dyn SubgoalProposer>,
    reader: &Path,
    encoder: SentenceEncoder,
    weight: f64,
) -> Result<Box<dyn SubgoalProposer>, Error> {
    let heads = EncoderGoalReader::load(reader, encoder)?;
    Ok(Box::new(RerankedProposer::new(
        proposer,
        Box::new(heads),
        weight,
    )))
}
