//! `roblm train`: trains a GPT-2 subgoal model on an ALFRED split (feature `lm`).

use std::path::PathBuf;

/// Train a GPT-2 subgoal model on ALFRED.
///
/// From scratch (a byte-level BPE trained on the split, and a config from `--config` or
/// `--preset`), or fine-tuning a Hugging Face GPT-2 folder (`--init`). Writes config.json,
/// model.safetensors, tokenizer.json, training.json and roblm.json (the context mode and
/// style, and the prompt limit, which `roblm plan` and the proposer read back) into
/// `--out`; `--out/checkpoint` holds the resumable state while it runs (rerun the same
/// command to resume).
///
/// The scene, graph and full contexts rebuild each trajectory's world (`--layouts`) and
/// write its context with the planner's own code, so the model reads at planning time
/// the text it was trained on. A graph-context sample whose goal sentence names no type
/// of its scene gets what the planner does then (`--missing-target empty`: no context).
/// With `--goals` the model learns to write the task's goal (from `pddl_params`) before
/// the plan, `GOAL ; PLAN`, and the goal language's predicates become tokens.
#[derive(Debug, clap::Args)]
pub struct TrainArgs {
    /// ALFRED split folder (`.../json_2.1.0/train`).
    #[arg(long, value_name = "SPLIT_DIR")]
    pub split: PathBuf,
    /// ALFRED floor-plan layouts (for the scene and graph contexts).
    #[arg(long, value_name = "DIR")]
    pub layouts: Option<PathBuf>,
    /// Output folder.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Grounding context of the samples: none, scene, graph or full.
    #[arg(long, default_value = "none", value_name = "KIND")]
    pub context: String,
    /// Fine-tune this Hugging Face GPT-2 folder (config.json, model.safetensors, tokenizer.json).
    #[arg(long, value_name = "HF_DIR", conflicts_with_all = ["config", "preset"])]
    pub init: Option<PathBuf>,
    /// Train from scratch with this config.json (its vocab_size is set to the tokenizer's).
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Train from scratch with a named shape: alfred-small, tiny, gpt2.
    #[arg(long, default_value = "alfred-small", value_name = "NAME")]
    pub preset: String,
    /// Size of the byte-level BPE trained on the split (from scratch only).
    #[arg(long, default_value_t = 2048, value_name = "N")]
    pub vocab_size: usize,
    /// Validation split folder (default: 5% of the training trajectories held out).
    #[arg(long, value_name = "SPLIT_DIR")]
    pub valid: Option<PathBuf>,
    /// Epochs.
    #[arg(long, default_value_t = 10, value_name = "E")]
    pub epochs: usize,
    /// Stop after this many seconds (with a checkpoint to resume from).
    #[arg(long, value_name = "SECS", value_parser = crate::args::seconds)]
    pub time_limit: Option<std::time::Duration>,
    /// Sequences per batch.
    #[arg(long, default_value_t = 32, value_name = "N")]
    pub batch_size: usize,
    /// Peak learning rate (default 1e-3 from scratch, 5e-5 fine-tuning).
    #[arg(long, value_name = "LR")]
    pub lr: Option<f64>,
    /// Warm-up steps.
    #[arg(long, default_value_t = 200, value_name = "N")]
    pub warmup: usize,
    /// Seed.
    #[arg(long, default_value_t = 0, value_name = "S")]
    pub seed: u64,
    /// Graph-context samples whose goal names no type of the scene: `empty` (no context,
    /// as the planner proposes then), `oracle` (the trajectory's `pddl_params` object
    /// target) or `skip`.
    #[arg(long, value_enum, default_value_t = MissingTarget::Empty, value_name = "HOW")]
    pub missing_target: MissingTarget,
    /// Condensed Graph2NL symbols (`fnk sink`) instead of words.
    #[arg(long)]
    pub condensed: bool,
    /// The most edges on a graph-context path.
    #[arg(long, default_value_t = 2, value_name = "N")]
    pub depth: usize,
    /// Scene graphs without domain-knowledge edges.
    #[arg(long)]
    pub no_knowledge: bool,
    /// Graph contexts from where each object is (its placement in the rebuilt world)
    /// instead of every receptacle that could hold it.
    #[arg(long)]
    pub placement: bool,
    /// Graph contexts of a sliceable target also describe the knives.
    #[arg(long)]
    pub tools: bool,
    /// Longest prompt in tokens (longer contexts are cut at their end, in training and
    /// when planning); default: the model's positions less 96 for the plan.
    #[arg(long, value_name = "N")]
    pub max_prompt_tokens: Option<usize>,
    /// Add the 64 condensed Graph2NL triples (`ami` .. `hnl`) as special tokens, so each
    /// relation of a `--condensed` context is one token.
    #[arg(long)]
    pub graph_tokens: bool,
    /// Samples write the task's goal before the plan (`GOAL ; PLAN`); the household goal
    /// predicates (`inReceptacle(`...) become tokens.
    #[arg(long)]
    pub goals: bool,
    /// Extra special tokens (e.g. Graph2NL symbols), comma-separated.
    #[arg(long, value_name = "TOKENS", value_delimiter = ',')]
    pub special_tokens: Vec<String>,
    /// libtorch CPU threads (default: libtorch's choice; 1 is fastest on a busy machine).
    #[arg(long, value_name = "N", value_parser = crate::args::threads)]
    pub threads: Option<i32>,
    /// Start afresh even if --out holds a checkpoint.
    #[arg(long)]
    pub no_resume: bool,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

/// What a graph-context sample gets when its goal names no type of the scene.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum MissingTarget {
    /// No context (the planner's behaviour).
    Empty,
    /// The trajectory's `pddl_params.object_target`.
    Oracle,
    /// Leave the sample out.
    Skip,
}
