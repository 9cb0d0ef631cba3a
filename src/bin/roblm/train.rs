//! `roblm train`: trains a GPT-2 subgoal model on an ALFRED split (feature `lm`).

use std::path::PathBuf;

use crate::exit;

/// Train a GPT-2 subgoal model on ALFRED.
///
/// From scratch (a byte-level BPE trained on the split, and a config from `--config` or
/// `--preset`), or fine-tuning a Hugging Face GPT-2 folder (`--init`). Writes config.json,
/// model.safetensors, tokenizer.json and training.json into `--out`; `--out/checkpoint`
/// holds the resumable state while it runs (rerun the same command to resume).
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
    #[arg(long, value_name = "SECS")]
    time_limit: Option<f64>,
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
    /// Extra special tokens (e.g. Graph2NL symbols), comma-separated.
    #[arg(long, value_name = "TOKENS", value_delimiter = ',')]
    special_tokens: Vec<String>,
    /// libtorch CPU threads (default: libtorch's choice; 1 is fastest on a busy machine).
    #[arg(long, value_name = "N")]
    threads: Option<i32>,
    /// Start afresh even if --out holds a checkpoint.
    #[arg(long)]
    no_resume: bool,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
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
    use super::*;
    use roblm::lm::sample::{alfred_none_samples, AlfredRecord, EncodedSample};
    use roblm::lm::{
        ContextKind, Gpt2, Gpt2Config, PlanTokenizer, TrainOptions, Trainer, TrainingSample,
    };

    enum Failure {
        Input(String),
        Unsupported(String),
    }

    impl From<roblm::lm::Error> for Failure {
        fn from(e: roblm::lm::Error) -> Self {
            Failure::Input(e.to_string())
        }
    }

    pub fn run(args: TrainArgs) -> u8 {
        match train(args) {
            Ok(()) => exit::SUCCESS,
            Err(Failure::Input(e)) => {
                eprintln!("error: {e}");
                exit::BAD_INPUT
            }
            Err(Failure::Unsupported(e)) => {
                eprintln!("error: {e}");
                exit::UNSUPPORTED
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

    fn train(args: TrainArgs) -> Result<(), Failure> {
        let context = ContextKind::from_name(&args.context).ok_or_else(|| {
            Failure::Input(format!(
                "--context must be none, scene, graph or full, not `{}`",
                args.context
            ))
        })?;
        if context != ContextKind::None {
            return Err(Failure::Unsupported(format!(
                "--context {} needs the ALFRED world rebuild and Graph2NL, which this build \
                 cannot feed to the trainer yet; use --context none",
                args.context
            )));
        }
        if let Some(layouts) = &args.layouts {
            if !layouts.is_dir() {
                return Err(Failure::Input(format!(
                    "--layouts {}: not a folder",
                    layouts.display()
                )));
            }
        }
        if let Some(n) = args.threads {
            tch::set_num_threads(n.max(1));
        }
        let records = alfred_none_samples(&args.split)?;
        let (train_samples, valid_samples): (Vec<TrainingSample>, Vec<TrainingSample>) =
            match &args.valid {
                Some(dir) => (
                    records.into_iter().flat_map(|(_, s)| s).collect(),
                    alfred_none_samples(dir)?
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
                if !args.special_tokens.is_empty() {
                    tokenizer = PlanTokenizer::from_tokenizer(
                        tokenizer.inner().clone(),
                        &args.special_tokens,
                    )?;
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
                    &args.special_tokens,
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
        let encode = |s: &[TrainingSample]| -> Result<Vec<EncodedSample>, roblm::lm::Error> {
            s.iter().map(|x| x.encode(&tokenizer)).collect()
        };
        let train_enc = encode(&train_samples)?;
        let valid_enc = encode(&valid_samples)?;
        eprintln!(
            "training on {} samples ({} validation), {} parameters, vocabulary {}, device {:?}",
            train_enc.len(),
            valid_enc.len(),
            model.num_parameters(),
            tokenizer.vocab_size(),
            device
        );
        let options = TrainOptions {
            epochs: args.epochs,
            batch_size: args.batch_size,
            learning_rate: args.lr.unwrap_or(default_lr),
            warmup_steps: args.warmup,
            seed: args.seed,
            time_limit: args.time_limit.map(std::time::Duration::from_secs_f64),
            resume: !args.no_resume,
            progress: !args.quiet,
            ..TrainOptions::default()
        };
        let report = Trainer::new(options, &args.out)
            .train(&mut model, &tokenizer, &train_enc, &valid_enc)?;
        println!(
            "{}",
            serde_json::to_string(&report).map_err(|e| Failure::Input(e.to_string()))?
        );
        Ok(())
    }
}
