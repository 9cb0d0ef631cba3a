//! `roblm train`: trains a GPT-2 subgoal model on an ALFRED split (feature `lm`).

use std::path::PathBuf;

use crate::exit;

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
#[derive(Debug, clap::Args)]
pub struct TrainArgs {
    /// ALFRED split folder (`.../json_2.1.0/train`).
    #[arg(long, value_name = "SPLIT_DIR")]
    split: PathBuf,
    /// ALFRED floor-plan layouts (for the scene and graph contexts).
    #[arg(long, value_name = "DIR")]
    layouts: Option<PathBuf>,
    /// Output folder.
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// Grounding context of the samples: none, scene, graph or full.
    #[arg(long, default_value = "none", value_name = "KIND")]
    context: String,
    /// Fine-tune this Hugging Face GPT-2 folder (config.json, model.safetensors, tokenizer.json).
    #[arg(long, value_name = "HF_DIR", conflicts_with_all = ["config", "preset"])]
    init: Option<PathBuf>,
    /// Train from scratch with this config.json (its vocab_size is set to the tokenizer's).
    #[arg(long, value_name = "FILE")]
    config: Option<PathBuf>,
    /// Train from scratch with a named shape: alfred-small, tiny, gpt2.
    #[arg(long, default_value = "alfred-small", value_name = "NAME")]
    preset: String,
    /// Size of the byte-level BPE trained on the split (from scratch only).
    #[arg(long, default_value_t = 2048, value_name = "N")]
    vocab_size: usize,
    /// Validation split folder (default: 5% of the training trajectories held out).
    #[arg(long, value_name = "SPLIT_DIR")]
    valid: Option<PathBuf>,
    /// Epochs.
    #[arg(long, default_value_t = 10, value_name = "E")]
    epochs: usize,
    /// Stop after this many seconds (with a checkpoint to resume from).
    #[arg(long, value_name = "SECS", value_parser = crate::args::seconds)]
    time_limit: Option<std::time::Duration>,
    /// Sequences per batch.
    #[arg(long, default_value_t = 32, value_name = "N")]
    batch_size: usize,
    /// Peak learning rate (default 1e-3 from scratch, 5e-5 fine-tuning).
    #[arg(long, value_name = "LR")]
    lr: Option<f64>,
    /// Warm-up steps.
    #[arg(long, default_value_t = 200, value_name = "N")]
    warmup: usize,
    /// Seed.
    #[arg(long, default_value_t = 0, value_name = "S")]
    seed: u64,
    /// Graph-context samples whose goal names no type of the scene: `empty` (no context,
    /// as the planner proposes then), `oracle` (the trajectory's `pddl_params` object
    /// target) or `skip`.
    #[arg(long, value_enum, default_value_t = MissingTarget::Empty, value_name = "HOW")]
    missing_target: MissingTarget,
    /// Condensed Graph2NL symbols (`fnk sink`) instead of words.
    #[arg(long)]
    condensed: bool,
    /// The most edges on a graph-context path.
    #[arg(long, default_value_t = 2, value_name = "N")]
    depth: usize,
    /// Scene graphs without domain-knowledge edges.
    #[arg(long)]
    no_knowledge: bool,
    /// Graph contexts from where each object is (its placement in the rebuilt world)
    /// instead of every receptacle that could hold it.
    #[arg(long)]
    placement: bool,
    /// Graph contexts of a sliceable target also describe the knives.
    #[arg(long)]
    tools: bool,
    /// Longest prompt in tokens (longer contexts are cut at their end, in training and
    /// when planning); default: the model's positions less 96 for the plan.
    #[arg(long, value_name = "N")]
    max_prompt_tokens: Option<usize>,
    /// Add the 64 condensed Graph2NL triples (`ami` .. `hnl`) as special tokens, so each
    /// relation of a `--condensed` context is one token.
    #[arg(long)]
    graph_tokens: bool,
    /// Extra special tokens (e.g. Graph2NL symbols), comma-separated.
    #[arg(long, value_name = "TOKENS", value_delimiter = ',')]
    special_tokens: Vec<String>,
    /// libtorch CPU threads (default: libtorch's choice; 1 is fastest on a busy machine).
    #[arg(long, value_name = "N", value_parser = crate::args::threads)]
    threads: Option<i32>,
    /// Start afresh even if --out holds a checkpoint.
    #[arg(long)]
    no_resume: bool,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
}

/// What a graph-context sample gets when its goal names no type of the scene.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum MissingTarget {
    /// No context (the planner's behaviour).
    Empty,
    /// The trajectory's `pddl_params.object_target`.
    Oracle,
    /// Leave the sample out.
    Skip,
}

/// Runs `train`.
pub fn run(args: TrainArgs) -> u8 {
    imp::run(args)
}

#[cfg(not(feature = "lm"))]
mod imp {
    use super::*;

    pub fn run(_args: TrainArgs) -> u8 {
        eprintln!("error: roblm was built without the lm feature (rebuild with `--features lm`)");
        exit::UNSUPPORTED
    }
}

#[cfg(feature = "lm")]
mod imp {
    use std::path::Path;

    use super::*;
    use roblm::alfred::{Library, Trajectory};
    use roblm::lm::sample::{
        alfred_none_samples, alfred_trajectory_files, read_alfred_record, AlfredRecord,
        EncodedSample,
    };
    use roblm::lm::{Gpt2, Gpt2Config, PlanTokenizer, TrainOptions, Trainer, TrainingSample};
    use roblm::pipeline::{ContextMode, ContextSource, ModelContext};
    use serde_json::json;

    /// Positions kept for the plan when `--max-prompt-tokens` is not given (the proposer's
    /// default plan length).
    const PLAN_RESERVE: usize = 96;

    enum Failure {
        Input(String),
    }

    impl From<roblm::lm::Error> for Failure {
        fn from(e: roblm::lm::Error) -> Self {
            Failure::Input(e.to_string())
        }
    }

    pub fn run(args: TrainArgs) -> u8 {
        // Training reports its progress as info records.
        crate::logging::command_default(if args.quiet {
            log::LevelFilter::Warn
        } else {
            log::LevelFilter::Info
        });
        match train(args) {
            Ok(()) => exit::SUCCESS,
            Err(Failure::Input(e)) => {
                eprintln!("error: {e}");
                exit::BAD_INPUT
            }
        }
    }

    /// Trial folders hashed into a stable 5% validation share.
    fn held_out(record: &AlfredRecord) -> bool {
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        for b in record.trial.bytes() {
            h ^= b as u64;
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
        h % 20 == 0
    }

    /// A trajectory and its samples (one per goal sentence).
    type Records = (AlfredRecord, Vec<TrainingSample>);

    /// What converting a split into context samples did.
    #[derive(Debug, Default, serde::Serialize)]
    struct ContextStats {
        /// Trajectories read.
        trajectories: usize,
        /// Trajectories whose plan the sample format cannot write.
        unusable_plans: usize,
        /// Trajectories whose file or world failed to load (skipped).
        failed: usize,
        /// Samples written.
        samples: usize,
        /// Graph-context samples whose goal named no type of the scene.
        no_target: usize,
        /// Of those, left out (`--missing-target skip`).
        skipped: usize,
    }

    /// A split's samples with the context `mode` written by `source` on each rebuilt world.
    fn context_samples(
        split: &Path,
        library: &mut Library,
        mode: ContextMode,
        source: &ContextSource,
        missing: MissingTarget,
    ) -> Result<(Vec<Records>, ContextStats), Failure> {
        let files = alfred_trajectory_files(split)?;
        let mut stats = ContextStats::default();
        let mut out = Vec::new();
        let started = std::time::Instant::now();
        for (n, file) in files.iter().enumerate() {
            stats.trajectories += 1;
            if n % 500 == 0 {
                log::info!(
                    "{}: context of trajectory {n}/{} ({:.0} s)",
                    split.display(),
                    files.len(),
                    started.elapsed().as_secs_f64()
                );
            }
            let record = match read_alfred_record(file) {
                Ok(Some(r)) => r,
                Ok(None) => {
                    stats.unusable_plans += 1;
                    continue;
                }
                Err(e) => {
                    log::warn!("skipped: {e}");
                    stats.failed += 1;
                    continue;
                }
            };
            let world =
                Trajectory::load(file).and_then(|t| library.world_of(file, &t).map(|w| (t, w)));
            let (trajectory, world) = match world {
                Ok(x) => x,
                Err(e) => {
                    log::warn!("skipped: {e}");
                    stats.failed += 1;
                    continue;
                }
            };
            let scene = world.scene();
            let mut samples = Vec::new();
            for goal in &record.goals {
                let context = match source.context(&scene, goal, mode, None) {
                    Ok(c) => c.text,
                    Err(refusal) => {
                        stats.no_target += 1;
                        log::debug!("{}: {}", file.display(), refusal.reason);
                        match missing {
                            MissingTarget::Empty => String::new(),
                            MissingTarget::Oracle => source
                                .context(
                                    &scene,
                                    goal,
                                    mode,
                                    Some(&trajectory.pddl_params.object_target),
                                )
                                .map(|c| c.text)
                                .unwrap_or_default(),
                            MissingTarget::Skip => {
                                stats.skipped += 1;
                                continue;
                            }
                        }
                    }
                };
                samples.push(TrainingSample {
                    goal: goal.clone(),
                    context,
                    plan: record.plan.clone(),
                });
            }
            stats.samples += samples.len();
            out.push((record, samples));
        }
        log::info!(
            "{}: contexts of {} trajectories in {:.1} s",
            split.display(),
            files.len(),
            started.elapsed().as_secs_f64()
        );
        Ok((out, stats))
    }

    /// Encodes samples with the prompt limit; drops those still too long for the model.
    /// Returns the encoded samples, how many prompts were cut and how many were dropped.
    fn encode_all(
        samples: &[TrainingSample],
        tokenizer: &PlanTokenizer,
        max_prompt: usize,
        n_positions: usize,
    ) -> Result<(Vec<EncodedSample>, usize, usize), Failure> {
        let mut out = Vec::with_capacity(samples.len());
        let (mut cut, mut dropped) = (0, 0);
        for s in samples {
            let (e, was_cut) = s.encode_within(tokenizer, Some(max_prompt))?;
            cut += usize::from(was_cut);
            // Inputs are ids[..n-1]: n - 1 positions.
            if e.ids.len() > n_positions + 1 {
                dropped += 1;
                continue;
            }
            out.push(e);
        }
        Ok((out, cut, dropped))
    }

    fn train(args: TrainArgs) -> Result<(), Failure> {
        let mode: ContextMode = args.context.parse().map_err(|_| {
            Failure::Input(format!(
                "--context must be none, scene, graph or full, not `{}`",
                args.context
            ))
        })?;
        let source = ContextSource {
            condensed: args.condensed,
            depth: args.depth,
            knowledge: !args.no_knowledge,
            placement: args.placement,
            tools: args.tools,
        };
        let mut library = match (&args.layouts, mode) {
            (Some(layouts), _) if !layouts.is_dir() => {
                return Err(Failure::Input(format!(
                    "--layouts {}: not a folder",
                    layouts.display()
                )))
            }
            (Some(layouts), _) => Some(Library::new(layouts)),
            (None, ContextMode::None) => None,
            (None, _) => {
                return Err(Failure::Input(format!(
                    "--context {mode} rebuilds the ALFRED worlds: give --layouts DIR"
                )))
            }
        };
        if let Some(n) = args.threads {
            tch::set_num_threads(n.max(1));
        }
        let mut specials = args.special_tokens.clone();
        if args.graph_tokens {
            specials.extend(roblm::graph2nl::relations::triple_tokens());
        }
        let mut stats = serde_json::Map::new();
        let mut read =
            |dir: &Path, name: &str| -> Result<Vec<(AlfredRecord, Vec<TrainingSample>)>, Failure> {
                match (&mut library, mode) {
                    (Some(library), m) if m != ContextMode::None => {
                        let (records, s) =
                            context_samples(dir, library, mode, &source, args.missing_target)?;
                        eprintln!(
                        "{}: {} trajectories, {} samples; {} unusable plans, {} failed worlds, \
                         {} goals without a target in the scene ({} skipped)",
                        dir.display(),
                        s.trajectories,
                        s.samples,
                        s.unusable_plans,
                        s.failed,
                        s.no_target,
                        s.skipped
                    );
                        stats.insert(name.to_string(), json!(s));
                        Ok(records)
                    }
                    _ => Ok(alfred_none_samples(dir)?),
                }
            };
        let records = read(&args.split, "train")?;
        let (train_samples, valid_samples): (Vec<TrainingSample>, Vec<TrainingSample>) =
            match &args.valid {
                Some(dir) => (
                    records.into_iter().flat_map(|(_, s)| s).collect(),
                    read(dir, "valid")?
                        .into_iter()
                        .flat_map(|(_, s)| s)
                        .collect(),
                ),
                None => {
                    let (valid, train): (Vec<_>, Vec<_>) =
                        records.into_iter().partition(|(r, _)| held_out(r));
                    (
                        train.into_iter().flat_map(|(_, s)| s).collect(),
                        valid.into_iter().flat_map(|(_, s)| s).collect(),
                    )
                }
            };
        let device = roblm::lm::default_device();
        let (mut model, tokenizer, default_lr) = match &args.init {
            Some(dir) => {
                let mut tokenizer = PlanTokenizer::load(dir.join("tokenizer.json"))?;
                if !specials.is_empty() {
                    tokenizer =
                        PlanTokenizer::from_tokenizer(tokenizer.inner().clone(), &specials)?;
                }
                let model = Gpt2::load_for_vocab(dir, tokenizer.vocab_size() as i64, device)?;
                (model, tokenizer, 5e-5)
            }
            None if !args.no_resume && args.out.join("checkpoint/trainer_state.json").is_file() => {
                // Resuming: the vocabulary and shape are the checkpoint's.
                let ckpt = args.out.join("checkpoint");
                let tokenizer = PlanTokenizer::load(ckpt.join("tokenizer.json"))?;
                let config = Gpt2Config::load(ckpt.join("config.json"))?;
                (Gpt2::new(&config, device)?, tokenizer, 1e-3)
            }
            None => {
                let tokenizer = PlanTokenizer::train(
                    train_samples.iter().map(|s| s.text()),
                    args.vocab_size,
                    &specials,
                )?;
                let vocab = tokenizer.vocab_size() as i64;
                let config = match &args.config {
                    Some(file) => Gpt2Config {
                        vocab_size: vocab,
                        ..Gpt2Config::load(file)?
                    },
                    None => Gpt2Config::preset(&args.preset, vocab).ok_or_else(|| {
                        Failure::Input(format!("unknown preset `{}`", args.preset))
                    })?,
                };
                tch::manual_seed(args.seed as i64);
                (Gpt2::new(&config, device)?, tokenizer, 1e-3)
            }
        };
        let n_positions = model.config().n_positions as usize;
        let max_prompt = args
            .max_prompt_tokens
            .unwrap_or_else(|| n_positions.saturating_sub(PLAN_RESERVE))
            .clamp(2, n_positions.saturating_sub(1).max(2));
        let (train_enc, train_cut, train_dropped) =
            encode_all(&train_samples, &tokenizer, max_prompt, n_positions)?;
        let (valid_enc, valid_cut, valid_dropped) =
            encode_all(&valid_samples, &tokenizer, max_prompt, n_positions)?;
        let lengths = |e: &[EncodedSample]| {
            let mut l: Vec<usize> = e.iter().map(|x| x.ids.len()).collect();
            l.sort_unstable();
            (
                l.iter().sum::<usize>() as f64 / l.len().max(1) as f64,
                l.last().copied().unwrap_or(0),
            )
        };
        let (mean_len, max_len) = lengths(&train_enc);
        eprintln!(
            "training on {} samples ({} validation), {} parameters, vocabulary {}, device {:?}; \
             {mean_len:.1} tokens a sample on average, at most {max_len}; prompts cut to \
             {max_prompt} tokens: {train_cut} ({valid_cut} validation); too long for {} \
             positions, left out: {train_dropped} ({valid_dropped} validation)",
            train_enc.len(),
            valid_enc.len(),
            model.num_parameters(),
            tokenizer.vocab_size(),
            device,
            n_positions
        );
        let options = TrainOptions {
            epochs: args.epochs,
            batch_size: args.batch_size,
            learning_rate: args.lr.unwrap_or(default_lr),
            warmup_steps: args.warmup,
            seed: args.seed,
            time_limit: args.time_limit,
            resume: !args.no_resume,
            progress: !args.quiet,
            ..TrainOptions::default()
        };
        let report = Trainer::new(options, &args.out)
            .train(&mut model, &tokenizer, &train_enc, &valid_enc)?;
        // How to write this model's prompts at planning time.
        let card = ModelContext {
            context: mode,
            context_source: source,
        };
        let mut info = match serde_json::to_value(&card) {
            Ok(serde_json::Value::Object(m)) => m,
            _ => serde_json::Map::new(),
        };
        info.insert("missing_target".into(), json!(args.missing_target));
        info.insert("max_prompt_tokens".into(), json!(max_prompt));
        info.insert(
            "prompts_cut".into(),
            json!({"train": train_cut, "valid": valid_cut}),
        );
        info.insert(
            "samples_too_long".into(),
            json!({"train": train_dropped, "valid": valid_dropped}),
        );
        if !stats.is_empty() {
            info.insert("conversion".into(), serde_json::Value::Object(stats));
        }
        let file = args.out.join(roblm::pipeline::context::MODEL_CONTEXT_FILE);
        let text = serde_json::to_string_pretty(&serde_json::Value::Object(info))
            .map_err(|e| Failure::Input(e.to_string()))?;
        roblm::output::write(&file, text.as_bytes())
            .map_err(|e| Failure::Input(format!("{}: {e}", file.display())))?;
        println!(
            "{}",
            serde_json::to_string(&report).map_err(|e| Failure::Input(e.to_string()))?
        );
        Ok(())
    }
}
