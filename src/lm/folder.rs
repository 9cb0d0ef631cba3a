//! A model folder as the planner uses it by default: the GPT-2 proposer, re-ranked by the
//! goal reader its `roblm.json` names, or writing the subgoals for the goals read by the
//! goal model it names (that model re-ranked by its own reader), and the contexts the
//! models were trained to read. It is what `roblm plan` and `roblm eval` load without
//! options, so a program that plans through the library gets the plans the command line
//! gets.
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
use crate::subgoal::{GoalFirstProposer, RerankedProposer, SubgoalProposer};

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
    /// The goal model the folder names: its folder and what that records.
    goal_model: Option<(PathBuf, ModelContext)>,
}

impl ModelFolder {
    /// Reads what the folder records ([`ModelContext::of_folder`]), and what the goal
    /// model it names records; the weights are loaded by [`proposer`](Self::proposer).
    /// A folder that is not there, or whose `roblm.json` cannot be read, is an error
    /// naming it (for the goal model's, naming the `roblm.json` that names it too).
    pub fn open(dir: impl AsRef<Path>) -> Result<Self, Error> {
        let dir = dir.as_ref().to_path_buf();
        let recorded = recorded_in(&dir)?;
        let goal_model = match recorded.goal_model_in(&dir) {
            Some(goal_dir) => {
                let goal = recorded_in(&goal_dir).map_err(|e| Error::Data {
                    path: dir.join(MODEL_CONTEXT_FILE).display().to_string(),
                    message: format!("its goal model {}: {e}", goal_dir.display()),
                })?;
                Some((goal_dir, goal))
            }
            None => None,
        };
        Ok(ModelFolder {
            dir,
            recorded,
            goal_model,
        })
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
    /// mode it was trained with, and beside it the goal model's mode when the folder names
    /// one ([`ContextSource::with_goal_mode`]).
    pub fn context(&self) -> ContextSource {
        let source = self.recorded.source();
        match &self.goal_model {
            Some((_, goal)) => source.with_goal_mode(goal.context),
            None => source,
        }
    }

    /// The goal model the folder's `roblm.json` names, found from the folder; `None` when
    /// it names none.
    pub fn goal_model(&self) -> Option<&Path> {
        self.goal_model.as_ref().map(|(dir, _)| dir.as_path())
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
    /// on). When the folder names a goal model, that model (decoding as `options` say,
    /// re-ranked by the reader its own folder names) reads the goals and this one writes
    /// the subgoals for them ([`GoalFirstProposer`]'s defaults), unranked by a reader of
    /// its own. A folder that names no reader gives the GPT-2 alone and never opens
    /// `encoder`. A named reader, encoder or goal model that cannot be loaded is an
    /// error naming `roblm.json`, so a caller can choose [`Gpt2Proposer::load`] (the
    /// model alone) instead.
    pub fn proposer(
        &self,
        options: ProposerOptions,
        encoder: impl AsRef<Path>,
    ) -> Result<Box<dyn SubgoalProposer>, Error> {
        let Some((goal_dir, goal)) = &self.goal_model else {
            return reranked_as_recorded(&self.dir, &self.recorded, options, encoder.as_ref());
        };
        let named = |e: Error| Error::Data {
            path: self.dir.join(MODEL_CONTEXT_FILE).display().to_string(),
            message: format!("its goal model {}: {e}", goal_dir.display()),
        };
        let goals = reranked_as_recorded(goal_dir, goal, options.clone(), encoder.as_ref())
            .map_err(named)?;
        let writer = Gpt2Proposer::load(&self.dir, options)?;
        Ok(Box::new(GoalFirstProposer::new(goals, writer)))
    }
}

/// What the model folder `dir` records; a missing folder or an unreadable `roblm.json`
/// is an error naming it.
fn recorded_in(dir: &Path) -> Result<ModelContext, Error> {
    if !dir.is_dir() {
        return Err(Error::io(
            dir,
            std::io::Error::new(std::io::ErrorKind::NotFound, "no such model folder"),
        ));
    }
    ModelContext::of_folder(dir).map_err(|e| Error::Data {
        path: dir.join(MODEL_CONTEXT_FILE).display().to_string(),
        message: e.to_string(),
    })
}

/// The GPT-2 in `dir`, re-ranked by the goal reader `recorded` names (on `encoder`'s
/// embeddings), or alone when it names none.
fn reranked_as_recorded(
    dir: &Path,
    recorded: &ModelContext,
    options: ProposerOptions,
    encoder: &Path,
) -> Result<Box<dyn SubgoalProposer>, Error> {
    let model = Gpt2Proposer::load(dir, options)?;
    let Some(reader) = recorded.goal_reader_in(dir) else {
        return Ok(Box::new(model));
    };
    let named = |e: Error| Error::Data {
        path: dir.join(MODEL_CONTEXT_FILE).display().to_string(),
        message: format!("its goal reader {}: {e}", reader.display()),
    };
    let encoder = SentenceEncoder::load(encoder).map_err(named)?;
    reranked_by_reader(
        Box::new(model),
        &reader,
        encoder,
        DEFAULT_GOAL_READER_WEIGHT,
    )
    .map_err(named)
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
