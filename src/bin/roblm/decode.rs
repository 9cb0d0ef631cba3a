//! How a GPT-2 proposer decodes, as the planning commands' options say (`--beams`,
//! `--rank-by-goal`, `--sample`, `--threads`, `--lm-backend`): read by `plan` and `eval`, and by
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
