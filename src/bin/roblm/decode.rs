//! How a GPT-2 proposer decodes, as the planning commands' options say (`--beams`,
//! `--rank-by-goal`, `--sample`, `--threads`, `--lm-backend`), and the goal reader that
//! re-ranks its candidates (`--goal-reader`), and the model that reads the goal for it
//! (`--goal-model`): read by `plan` and `eval`, and by
//! `roblm-lm`'s model loader.

/// How a GPT-2 proposer decodes and ranks (the CLI's `--beams` and `--rank-by-goal`).
/// Only `roblm-lm` loads models, so `roblm` itself reads none of it but `describe`.
#[derive(Debug, Clone, Copy)]
#[allow(dead_code)]
pub struct Decode {
    /// Beams (1: greedy).
    pub beams: usize,
    /// Rank candidates by their goal first.
    pub rank_by_goal: bool,
    /// Sample instead of beam search (`--sample`), with its settings.
    pub sampling: Option<Sampling>,
    /// libtorch CPU threads of whichever thread decodes (`--threads`).
    pub threads: i32,
    /// What evaluates the model (`--lm-backend`).
    pub backend: LmBackend,
}

/// `--goal-reader`: a second reader of the request's goal that re-ranks the proposer's
/// candidates, and `--goal-model`: a model that reads the goal for the proposer (feature
/// `lm`).
#[derive(Debug, Clone, clap::Args)]
pub struct GoalReaderArgs {
    /// Re-rank the candidates with this goal reader (a folder with goal-reader.json and
    /// heads.safetensors, e.g. `models/goal-reader`): each score plus the reader's
    /// log-probability of its goal. Needs `--sentence-encoder`. `auto`: the reader the
    /// model's `roblm.json` names (`goal_reader`; the shipped models name
    /// `models/goal-reader`), none if it names none; `none`: no reader.
    #[arg(long, value_name = "DIR|auto|none", default_value = "auto", value_parser = folder_choice)]
    pub goal_reader: FolderChoice,
    /// The sentence encoder the goal reader was trained on (a Hugging Face BERT folder;
    /// `bash scripts/setup_sentence_encoder.sh` unpacks all-MiniLM-L6-v2 there).
    #[arg(long, value_name = "DIR", default_value = "target/sentence-encoder")]
    pub sentence_encoder: std::path::PathBuf,
    /// The weight of the reader's log-probability.
    #[arg(long, value_name = "W", default_value_t = 1.0, value_parser = crate::args::non_negative_number)]
    pub goal_reader_weight: f64,
    /// Read the goal with this model folder's GPT-2 (one trained with `--goals`, on the
    /// context its `roblm.json` records, e.g. `scene`) and write the subgoals with
    /// `--model` for the goals it reads, each given to it. `--goal-reader` then
    /// re-ranks this model's candidates (`auto`: the reader its `roblm.json` names).
    /// `auto`: the goal model `--model`'s `roblm.json` names (`goal_model`; the shipped
    /// `models/gpt2-graph` names `models/gpt2-scene`), none if it names none; `none`:
    /// `--model` reads the goal itself.
    #[arg(long, value_name = "DIR|auto|none", default_value = "auto", value_parser = folder_choice)]
    pub goal_model: FolderChoice,
    /// With `--goal-model`: how many of its best distinct goals get subgoals.
    #[arg(long, value_name = "N", default_value_t = roblm::subgoal::goal_first::DEFAULT_GOALS,
          value_parser = crate::args::positive)]
    pub goal_model_goals: usize,
    /// With `--goal-model`: how many candidates `--model` writes for each goal.
    #[arg(long, value_name = "N", default_value_t = roblm::subgoal::goal_first::DEFAULT_PLANS_PER_GOAL,
          value_parser = crate::args::positive)]
    pub goal_model_plans: usize,
}

/// `--lm-backend`: what evaluates the GPT-2 while it decodes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum LmBackend {
    /// The CPU decoder when the model runs on the CPU, libtorch on a GPU.
    #[default]
    Auto,
    /// libtorch wherever the model is.
    Torch,
    /// The CPU decoder (the weights copied once; no libtorch call per step).
    Cpu,
}

/// Sampled decoding: the truncation, temperature, how many sequences and the seed.
#[derive(Debug, Clone, Copy)]
pub struct Sampling {
    /// `top-k` and/or `top-p`.
    pub spec: crate::args::SampleSpec,
    /// Temperature (> 0).
    pub temperature: f64,
    /// Sequences drawn per request.
    pub num_samples: usize,
    /// Seed of the sampler (every request draws from the same seed: reproducible).
    pub seed: u64,
}

/// `--goal-reader`'s or `--goal-model`'s value.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum FolderChoice {
    /// The one the model folder names, if any.
    Auto,
    /// None.
    Off,
    /// This folder.
    Dir(std::path::PathBuf),
}

/// Parses `--goal-reader` and `--goal-model`: `auto`, `none` or a folder.
fn folder_choice(s: &str) -> Result<FolderChoice, String> {
    match s {
        "" => Err("a folder, `auto` or `none`".into()),
        "auto" => Ok(FolderChoice::Auto),
        "none" => Ok(FolderChoice::Off),
        dir => Ok(FolderChoice::Dir(dir.into())),
    }
}

/// The goal reader or goal model a planning command loads, and where it was named.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ChosenFolder {
    /// The reader's or model's folder.
    pub dir: std::path::PathBuf,
    /// How errors name it: `--goal-reader DIR`, or the model file that names it.
    pub named_by: String,
}

impl GoalReaderArgs {
    /// Whether a goal reader or a goal model is named on the command line (both need
    /// the `lm` binary; a model folder's own reader needs it through the model).
    pub fn needs_model(&self) -> bool {
        matches!(self.goal_reader, FolderChoice::Dir(_))
            || matches!(self.goal_model, FolderChoice::Dir(_))
    }

    /// The goal model that reads the goal for `model` (`--model`'s folder, or `rules`):
    /// the one named on the command line, else, for `auto`, the one `model`'s
    /// `roblm.json` names.
    pub fn goal_model_for(
        &self,
        model: &str,
    ) -> Result<Option<ChosenFolder>, crate::exit::Failure> {
        match &self.goal_model {
            FolderChoice::Off => Ok(None),
            FolderChoice::Dir(dir) => Ok(Some(ChosenFolder {
                dir: dir.clone(),
                named_by: "--goal-model".into(),
            })),
            FolderChoice::Auto => {
                let named = named_in_model_file(model, |card, dir| card.goal_model_in(dir))?;
                Ok(named.map(|(dir, file)| ChosenFolder {
                    named_by: format!("{}'s goal_model", file.display()),
                    dir,
                }))
            }
        }
    }

    /// The goal reader that re-ranks `model`'s candidates (`model`: `--goal-model`'s
    /// folder when one is named, else `--model`'s, or `rules`): the one named on the
    /// command line, else, for `auto`, the one `model`'s `roblm.json` names.
    pub fn reader_for(&self, model: &str) -> Result<Option<ChosenFolder>, crate::exit::Failure> {
        match &self.goal_reader {
            FolderChoice::Off => Ok(None),
            FolderChoice::Dir(dir) => Ok(Some(ChosenFolder {
                dir: dir.clone(),
                named_by: format!("--goal-reader {}", dir.display()),
            })),
            FolderChoice::Auto => {
                let named = named_in_model_file(model, |card, dir| card.goal_reader_in(dir))?;
                Ok(named.map(|(dir, file)| ChosenFolder {
                    named_by: format!(
                        "goal reader {} (named by {}; `--goal-reader none` plans without it)",
                        dir.display(),
                        file.display()
                    ),
                    dir,
                }))
            }
        }
    }
}

/// The folder `pick` finds in `model`'s `roblm.json`, and that file's path; `None` for
/// `rules`, a folder without the file, or a file that names none.
fn named_in_model_file(
    model: &str,
    pick: impl Fn(&roblm::pipeline::ModelContext, &std::path::Path) -> Option<std::path::PathBuf>,
) -> Result<Option<(std::path::PathBuf, std::path::PathBuf)>, crate::exit::Failure> {
    if model == "rules" {
        return Ok(None);
    }
    let dir = std::path::Path::new(model);
    let card = roblm::pipeline::ModelContext::load(dir)
        .map_err(|e| (crate::exit::BAD_INPUT, e.to_string()))?;
    let file = dir.join(roblm::pipeline::context::MODEL_CONTEXT_FILE);
    Ok(card.and_then(|c| pick(&c, dir)).map(|named| (named, file)))
}

impl Decode {
    /// How it decodes, for reports: `greedy`, `beams=8`, or the sampling settings.
    pub fn describe(&self) -> String {
        match &self.sampling {
            Some(s) => format!(
                "sample {} temperature={} samples={} seed={}",
                s.spec, s.temperature, s.num_samples, s.seed
            ),
            None if self.beams <= 1 => "greedy".to_string(),
            None => format!("beams={}", self.beams),
        }
    }
}
