//! The language model's side of the command line: model folders loaded as proposers,
//! libtorch's threads, and the `lm` and `train` commands. `roblm`'s own `models`
//! hands these commands here.

use std::path::Path;

use roblm::SubgoalProposer;

use crate::decode::Decode;
use crate::exit;
use crate::exit::Failure;
use crate::lm::LmArgs;
use crate::train::TrainArgs;

/// This binary runs every command itself.
pub fn hand_over(_needs_model: bool) -> Option<u8> {
    None
}

/// Sets libtorch's CPU threads for the language model.
pub fn set_lm_threads(threads: i32) {
    tch::set_num_threads(threads.max(1));
}

/// A model folder's GPT-2 as a proposer, decoding as `decode` says; errors name
/// `option`, the flag that named the folder.
pub fn load_model(
    option: &str,
    dir: &Path,
    decode: Decode,
) -> Result<Box<dyn SubgoalProposer>, Failure> {
    use crate::decode::LmBackend;
    use roblm::lm::{Backend, Decoding, Gpt2Proposer, ProposerOptions};
    let mut options = ProposerOptions {
        rank_by_goal: decode.rank_by_goal,
        threads: Some(decode.threads),
        backend: match decode.backend {
            LmBackend::Auto => Backend::Auto,
            LmBackend::Torch => Backend::Torch,
            LmBackend::Cpu => Backend::Cpu,
        },
        ..ProposerOptions::default()
    };
    if let Some(s) = decode.sampling {
        options.decoding = Decoding::Sample {
            temperature: s.temperature,
            top_k: s.spec.top_k,
            top_p: s.spec.top_p,
            seed: s.seed,
        };
        options.num_samples = Some(s.num_samples);
    } else if decode.beams <= 1 {
        options.decoding = Decoding::Greedy;
    } else if let Decoding::Beam { beams: b, .. } = &mut options.decoding {
        *b = decode.beams;
    }
    let proposer = Gpt2Proposer::load(dir, options)
        .map_err(|e| (exit::BAD_INPUT, format!("{option} {}: {e}", dir.display())))?;
    Ok(Box::new(proposer))
}

/// `proposer` re-ranked by the chosen goal reader (`--goal-reader`, or the model's own),
/// if any.
pub fn with_goal_reader(
    proposer: Box<dyn SubgoalProposer>,
    chosen: Option<&crate::decode::ChosenFolder>,
    reader: &crate::decode::GoalReaderArgs,
) -> Result<Box<dyn SubgoalProposer>, Failure> {
    let Some(chosen) = chosen else {
        return Ok(proposer);
    };
    let encoder = roblm::lm::SentenceEncoder::load(&reader.sentence_encoder).map_err(|e| {
        (
            exit::BAD_INPUT,
            format!(
                "--sentence-encoder {}: {e} (bash scripts/setup_sentence_encoder.sh unpacks one), for {}",
                reader.sentence_encoder.display(),
                chosen.named_by
            ),
        )
    })?;
    roblm::lm::folder::reranked_by_reader(proposer, &chosen.dir, encoder, reader.goal_reader_weight)
        .map_err(|e| (exit::BAD_INPUT, format!("{}: {e}", chosen.named_by)))
}

/// `roblm lm`.
pub fn run_lm(args: LmArgs) -> u8 {
    crate::lm_tools::run(args)
}

/// `roblm train`.
pub fn run_train(args: TrainArgs) -> u8 {
    crate::training::run(args)
}
