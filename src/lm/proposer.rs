//! [`Gpt2Proposer`]: a trained GPT-2 and its tokenizer as a [`SubgoalProposer`].
//!
//! The request's goal and context become the prompt `goal [<SEP> context] <BOS>`; beam
//! search (or sampling) writes candidate plans, which are parsed into subgoals and ranked
//! by log-probability. With [`ProposerOptions::constrained`] and scene types in the
//! request, decoding keeps to the plan language over those types, so every candidate
//! parses.

use std::path::Path;
use std::sync::Mutex;

use crate::subgoal::{
    parse_plan, PlanGrammar, Proposal, ProposalRequest, ProposerError, SubgoalProposer,
};

use super::generate::{Decoding, GenerateOptions, Generator};
use super::model::Gpt2;
use super::sample::prompt_text;
use super::tokenizer::PlanTokenizer;
use super::Error;

/// How the proposer decodes.
#[derive(Debug, Clone)]
pub struct ProposerOptions {
    /// Beam search by default; the beam count is raised to the candidates asked for.
    pub decoding: Decoding,
    /// Longest plan, in tokens.
    pub max_new_tokens: usize,
    /// Constrain decoding to valid plans over the request's scene types (when given).
    pub constrained: bool,
    /// Where to run (`None`: CUDA when available, else CPU).
    pub device: Option<tch::Device>,
}

impl Default for ProposerOptions {
    fn default() -> Self {
        ProposerOptions {
            decoding: Decoding::Beam {
                beams: 4,
                length_penalty: 1.0,
            },
            max_new_tokens: 96,
            constrained: true,
            device: None,
        }
    }
}

/// A GPT-2 subgoal proposer.
pub struct Gpt2Proposer {
    name: String,
    model: Gpt2,
    tokenizer: PlanTokenizer,
    token_texts: Vec<Option<String>>,
    options: ProposerOptions,
    /// libtorch modules are not meant to run one forward from many threads at once.
    lock: Mutex<()>,
}

impl std::fmt::Debug for Gpt2Proposer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Gpt2Proposer")
            .field("name", &self.name)
            .field("options", &self.options)
            .finish()
    }
}

impl Gpt2Proposer {
    /// A proposer from a model and its tokenizer.
    pub fn new(
        model: Gpt2,
        tokenizer: PlanTokenizer,
        options: ProposerOptions,
    ) -> Result<Self, Error> {
        if (tokenizer.vocab_size() as i64) > model.config().vocab_size {
            return Err(Error::Invalid(format!(
                "the tokenizer has {} tokens, the model {}",
                tokenizer.vocab_size(),
                model.config().vocab_size
            )));
        }
        let token_texts = tokenizer.token_texts(model.config().vocab_size as usize);
        Ok(Gpt2Proposer {
            name: "gpt2".into(),
            model,
            tokenizer,
            token_texts,
            options,
            lock: Mutex::new(()),
        })
    }

    /// Loads a model folder (`config.json`, `model.safetensors`, `tokenizer.json`).
    pub fn load(dir: impl AsRef<Path>, options: ProposerOptions) -> Result<Self, Error> {
        let dir = dir.as_ref();
        let device = options.device.unwrap_or_else(super::default_device);
        let model = Gpt2::load(dir, device)?;
        let tokenizer = PlanTokenizer::load(dir.join("tokenizer.json"))?;
        let mut proposer = Self::new(model, tokenizer, options)?;
        proposer.name = format!(
            "gpt2:{}",
            dir.file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default()
        );
        Ok(proposer)
    }

    /// The model.
    pub fn model(&self) -> &Gpt2 {
        &self.model
    }

    /// The tokenizer.
    pub fn tokenizer(&self) -> &PlanTokenizer {
        &self.tokenizer
    }

    /// Ranked proposals, with the library's error type.
    pub fn propose_lm(&self, request: &ProposalRequest) -> Result<Vec<Proposal>, Error> {
        let wanted = request.max_candidates.max(1);
        let prompt = self
            .tokenizer
            .encode(&prompt_text(&request.goal, &request.context))?;
        let decoding = match &self.options.decoding {
            Decoding::Beam {
                beams,
                length_penalty,
            } => Decoding::Beam {
                beams: (*beams).max(wanted),
                length_penalty: *length_penalty,
            },
            other => other.clone(),
        };
        let grammar = (self.options.constrained).then(|| {
            if request.scene_types.is_empty() {
                PlanGrammar::any_types()
            } else {
                PlanGrammar::new(&request.scene_types)
            }
        });
        let options = GenerateOptions {
            max_new_tokens: self.options.max_new_tokens,
            decoding,
            num_return_sequences: wanted,
            eos: Some(self.tokenizer.eos_id()),
            grammar,
        };
        let generated = {
            let _lock = self
                .lock
                .lock()
                .map_err(|_| Error::Invalid("proposer lock poisoned".into()))?;
            let generator = Generator::new(&self.model, Some(self.token_texts.clone()));
            generator.generate(&[prompt], &options)?
        };
        let mut proposals: Vec<Proposal> = Vec::new();
        for g in generated.into_iter().flatten() {
            let text = self.tokenizer.decode(&g.ids, true)?.trim().to_string();
            match parse_plan(&text) {
                Ok(subgoals) if g.finished => {
                    if proposals.iter().all(|p| p.subgoals != subgoals) {
                        proposals.push(Proposal {
                            subgoals,
                            score: g.log_prob,
                            text,
                        });
                    }
                }
                Ok(_) => log::debug!("unfinished candidate dropped: {text}"),
                Err(e) => log::debug!("unparsable candidate dropped: {e}"),
            }
        }
        proposals.sort_by(|a, b| b.score.total_cmp(&a.score));
        proposals.truncate(wanted);
        Ok(proposals)
    }
}

impl SubgoalProposer for Gpt2Proposer {
    fn name(&self) -> &str {
        &self.name
    }

    fn propose(&self, request: &ProposalRequest) -> Result<Vec<Proposal>, ProposerError> {
        self.propose_lm(request)
            .map_err(|e| ProposerError::Failed(e.to_string()))
    }
}
