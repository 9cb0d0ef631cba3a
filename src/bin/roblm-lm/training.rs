//! `roblm train`: ALFRED samples built, the GPT-2 trained, the model folder written.

use std::path::Path;

use crate::exit;
use crate::train::*;
use roblm::alfred::dataset::is_held_out;
use roblm::alfred::Library;
use roblm::lm::sample::{alfred_samples, EncodedSample, SampleOptions, TrajectorySamples};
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

fn missing(m: MissingTarget) -> roblm::lm::MissingTarget {
    match m {
        MissingTarget::Empty => roblm::lm::MissingTarget::Empty,
        MissingTarget::Oracle => roblm::lm::MissingTarget::Oracle,
        MissingTarget::Skip => roblm::lm::MissingTarget::Skip,
    }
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
        mode,
        condensed: args.condensed,
        depth: args.depth,
        knowledge: !args.no_knowledge,
        placement: args.placement,
        tools: args.tools,
        goal_mode: None,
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
    let options = SampleOptions {
        context: mode,
        source: source.clone(),
        missing_target: missing(args.missing_target),
        goals: args.goals,
    };
    let mut stats = serde_json::Map::new();
    let mut read = |dir: &Path, name: &str| -> Result<Vec<TrajectorySamples>, Failure> {
        let (records, s) = alfred_samples(dir, library.as_mut(), &options)?;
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
    };
    let records = read(&args.split, "train")?;
    let flatten = |r: Vec<TrajectorySamples>| -> Vec<TrainingSample> {
        r.into_iter().flat_map(|t| t.samples).collect()
    };
    let (train_samples, valid_samples) = match &args.valid {
        Some(dir) => (flatten(records), flatten(read(dir, "valid")?)),
        None => {
            let (valid, train): (Vec<_>, Vec<_>) =
                records.into_iter().partition(|t| is_held_out(&t.file));
            (flatten(train), flatten(valid))
        }
    };
    let goal_tokens = if args.goals {
        roblm::household::goal_tokens()
    } else {
        Vec::new()
    };
    let device = roblm::lm::default_device();
    let (mut model, tokenizer, default_lr) = match &args.init {
        Some(dir) => {
            let mut tokenizer = PlanTokenizer::load(dir.join("tokenizer.json"))?;
            if !specials.is_empty() {
                tokenizer = PlanTokenizer::from_tokenizer(tokenizer.inner().clone(), &specials)?;
            }
            let tokenizer = tokenizer.with_added_tokens(&goal_tokens);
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
            )?
            .with_added_tokens(&goal_tokens);
            let vocab = tokenizer.vocab_size() as i64;
            let config = match &args.config {
                Some(file) => Gpt2Config {
                    vocab_size: vocab,
                    ..Gpt2Config::load(file)?
                },
                None => Gpt2Config::preset(&args.preset, vocab)
                    .ok_or_else(|| Failure::Input(format!("unknown preset `{}`", args.preset)))?,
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
    let report =
        Trainer::new(options, &args.out).train(&mut model, &tokenizer, &train_enc, &valid_enc)?;
    // How to write this model's prompts at planning time.
    let card = ModelContext {
        context: mode,
        context_source: source,
        goal_reader: None,
        goal_model: None,
    };
    let mut info = match serde_json::to_value(&card) {
        Ok(serde_json::Value::Object(m)) => m,
        _ => serde_json::Map::new(),
    };
    info.insert("missing_target".into(), json!(missing(args.missing_target)));
    info.insert("max_prompt_tokens".into(), json!(max_prompt));
    info.insert("goals".into(), json!(args.goals));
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
