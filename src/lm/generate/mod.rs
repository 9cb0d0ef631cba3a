//! Decoding: greedy, top-k/top-p sampling with a seed and temperature, beam search; `n`
//! sequences per prompt, batched prompts, a key/value cache (one position per new token),
//! stop at `<EOS>`, and optional constrained decoding over the proposal language (a goal,
//! then a plan).
//!
//! The [`Generator`] drives any [`Decoder`]: the libtorch [`Gpt2`] (`torch`) or the CPU
//! [`CpuGpt2`](super::CpuGpt2); both give it log-probabilities on the CPU.

use std::borrow::Cow;

use crate::subgoal::{PrefixState, ProposalCursor, ProposalGrammar};

use super::model::Gpt2;
use super::rng::SplitMix64;
use super::Error;

mod torch;

/// A language model as decoding drives it: prompts in, then one new position per row and
/// step, rows reordered to follow beams. Log-probabilities of the next token come back on
/// the CPU as `[rows, vocab]`, row after row.
pub trait Decoder {
    /// The keys and values cached for the rows.
    type Cache;

    /// Positions the model has.
    fn n_positions(&self) -> usize;

    /// Runs one prompt once for `n` rows that all continue it (the prompt kept once for
    /// them), with room for `capacity` positions a row.
    fn prefill_shared(
        &self,
        prompt: &[u32],
        n: usize,
        capacity: usize,
    ) -> Result<(Self::Cache, Vec<f32>), Error>;

    /// Runs several prompts as one batch, `n` rows each (prompt after prompt).
    fn prefill_batch(
        &self,
        prompts: &[Vec<u32>],
        n: usize,
        capacity: usize,
    ) -> Result<(Self::Cache, Vec<f32>), Error>;

    /// Feeds each row its next token.
    fn step(&self, cache: &mut Self::Cache, tokens: &[u32]) -> Result<Vec<f32>, Error>;

    /// Keeps the rows `origin` (in that order, repeats allowed).
    fn reorder(&self, cache: &mut Self::Cache, origin: &[usize]) -> Result<(), Error>;

    /// Positions a row may still take.
    fn remaining(&self, cache: &Self::Cache) -> usize;
}

/// How to pick the next token.
#[derive(Debug, Clone, PartialEq)]
pub enum Decoding {
    /// The most likely token.
    Greedy,
    /// Sampling from the temperature-scaled distribution, cut to the `top_k` most likely
    /// tokens and/or the smallest set with probability `top_p`; reproducible by `seed`.
    Sample {
        /// Temperature (> 0).
        temperature: f64,
        /// Keep only this many most likely tokens.
        top_k: Option<usize>,
        /// Keep the smallest set of most likely tokens with this much probability.
        top_p: Option<f64>,
        /// Seed of the sampler.
        seed: u64,
    },
    /// Beam search with `beams` hypotheses; finished ones ranked by log-probability over
    /// length to the power `length_penalty` (Hugging Face's rule).
    Beam {
        /// Number of beams.
        beams: usize,
        /// Length penalty exponent (1.0: mean log-probability per token).
        length_penalty: f64,
    },
}

impl Decoding {
    /// Checks the parameters: a finite positive temperature, `top_k` at least 1, `top_p`
    /// in (0, 1], at least one beam and a finite length penalty. (A NaN temperature
    /// sampled garbage; `top_k` 0 indexed past an empty candidate list.)
    pub fn validate(&self) -> Result<(), Error> {
        match self {
            Decoding::Greedy => Ok(()),
            Decoding::Sample {
                temperature,
                top_k,
                top_p,
                ..
            } => {
                if !(temperature.is_finite() && *temperature > 0.0) {
                    return Err(Error::Invalid(format!(
                        "temperature {temperature}: must be a positive number"
                    )));
                }
                if *top_k == Some(0) {
                    return Err(Error::Invalid("top_k 0: must be at least 1".into()));
                }
                if let Some(p) = top_p {
                    if !(*p > 0.0 && *p <= 1.0) {
                        return Err(Error::Invalid(format!("top_p {p}: must be in (0, 1]")));
                    }
                }
                Ok(())
            }
            Decoding::Beam {
                beams,
                length_penalty,
            } => {
                if *beams == 0 {
                    return Err(Error::Invalid("beams 0: must be at least 1".into()));
                }
                if !length_penalty.is_finite() {
                    return Err(Error::Invalid(format!(
                        "length penalty {length_penalty}: must be finite"
                    )));
                }
                Ok(())
            }
        }
    }
}

/// Options of [`Generator::generate`].
#[derive(Debug, Clone)]
pub struct GenerateOptions {
    /// At most this many new tokens.
    pub max_new_tokens: usize,
    /// The decoding rule.
    pub decoding: Decoding,
    /// Sequences returned per prompt (at most `beams` for beam search).
    pub num_return_sequences: usize,
    /// Stop a sequence at this token (`None`: run to `max_new_tokens`).
    pub eos: Option<u32>,
    /// Only allow tokens that keep the text a valid proposal prefix (a goal and a plan,
    /// or a plan; `eos` only after a complete plan).
    pub grammar: Option<ProposalGrammar>,
}

impl Default for GenerateOptions {
    fn default() -> Self {
        GenerateOptions {
            max_new_tokens: 64,
            decoding: Decoding::Greedy,
            num_return_sequences: 1,
            eos: None,
            grammar: None,
        }
    }
}

/// One generated continuation.
#[derive(Debug, Clone, PartialEq)]
pub struct Generated {
    /// The new token ids (without `eos`).
    pub ids: Vec<u32>,
    /// Sum of the log-probabilities of the chosen tokens (with `eos` when it ended there).
    pub log_prob: f64,
    /// Whether it ended with `eos`.
    pub finished: bool,
}

/// Runs a model over prompts. Token texts are needed only for constrained decoding.
pub struct Generator<'a, M: Decoder = Gpt2> {
    model: &'a M,
    token_texts: Option<Cow<'a, [Option<String>]>>,
}

/// How many of the likeliest tokens constrained decoding tries before it looks further.
const SCAN: usize = 128;

/// How far below a beam search's cut-off tokens are still looked at (log-probability):
/// the cut-off is computed in `f64`, the tokens' log-probabilities are `f32`.
const FLOOR_SLACK: f32 = 1e-3;

/// A row being decoded.
#[derive(Debug, Clone)]
struct Row {
    ids: Vec<u32>,
    text: String,
    /// Where `text` leaves the grammar (`None` without one, or once the text left it).
    cursor: Option<ProposalCursor>,
    log_prob: f64,
    finished: bool,
    /// Constrained decoding found no token to continue it (it is dropped, unfinished).
    dead: bool,
}

impl Row {
    fn new(grammar: Option<&ProposalGrammar>) -> Self {
        Row {
            ids: Vec::new(),
            text: String::new(),
            cursor: grammar.map(ProposalGrammar::start),
            log_prob: 0.0,
            finished: false,
            dead: false,
        }
    }
}

impl<'a, M: Decoder> Generator<'a, M> {
    /// A generator; pass the tokenizer's [`token_texts`](super::PlanTokenizer::token_texts)
    /// to allow constrained decoding.
    pub fn new(model: &'a M, token_texts: Option<Vec<Option<String>>>) -> Self {
        Generator {
            model,
            token_texts: token_texts.map(Cow::Owned),
        }
    }

    /// A generator for constrained decoding that borrows the token texts (a proposer
    /// keeps them once for all its requests).
    pub fn with_token_texts(model: &'a M, token_texts: &'a [Option<String>]) -> Self {
        Generator {
            model,
            token_texts: Some(Cow::Borrowed(token_texts)),
        }
    }

    /// Continuations of each prompt (`num_return_sequences` each, best first for beams).
    pub fn generate(
        &self,
        prompts: &[Vec<u32>],
        options: &GenerateOptions,
    ) -> Result<Vec<Vec<Generated>>, Error> {
        if prompts.iter().any(|p| p.is_empty()) {
            return Err(Error::Invalid("empty prompt".into()));
        }
        if options.grammar.is_some() && self.token_texts.is_none() {
            return Err(Error::Invalid(
                "constrained decoding needs the tokenizer's token texts".into(),
            ));
        }
        if options.num_return_sequences == 0 {
            return Err(Error::Invalid(
                "num_return_sequences must be at least 1".into(),
            ));
        }
        options.decoding.validate()?;
        match &options.decoding {
            Decoding::Beam {
                beams,
                length_penalty,
            } => {
                if *beams == 0 || options.num_return_sequences > *beams {
                    return Err(Error::Invalid(format!(
                        "{} sequences from {beams} beams",
                        options.num_return_sequences
                    )));
                }
                prompts
                    .iter()
                    .map(|p| self.beam_search(p, *beams, *length_penalty, options))
                    .collect()
            }
            _ => self.sample_batch(prompts, options),
        }
    }

    fn capacity(&self, longest_prompt: usize, options: &GenerateOptions) -> Result<usize, Error> {
        let n_positions = self.model.n_positions();
        if longest_prompt >= n_positions {
            return Err(Error::Invalid(format!(
                "prompt of {longest_prompt} tokens, the model has {n_positions} positions"
            )));
        }
        Ok((longest_prompt + options.max_new_tokens).min(n_positions))
    }

    /// Greedy or sampled decoding of all prompts (x `num_return_sequences`) in one batch.
    fn sample_batch(
        &self,
        prompts: &[Vec<u32>],
        options: &GenerateOptions,
    ) -> Result<Vec<Vec<Generated>>, Error> {
        let n = options.num_return_sequences;
        let longest = prompts.iter().map(Vec::len).max().unwrap_or(0);
        let capacity = self.capacity(longest, options)?;
        let rows_count = prompts.len() * n;
        // One prompt drawn several times is run once; its rows share it.
        let (mut cache, mut log_probs) = match prompts {
            [prompt] if n > 1 => self.model.prefill_shared(prompt, n, capacity)?,
            _ => self.model.prefill_batch(prompts, n, capacity)?,
        };
        let mut rows = vec![Row::new(options.grammar.as_ref()); rows_count];
        let mut rng = match &options.decoding {
            Decoding::Sample { seed, .. } => SplitMix64::new(*seed),
            _ => SplitMix64::new(0),
        };
        let max_steps = options
            .max_new_tokens
            .min(capacity.saturating_sub(longest) + 1);
        for step in 0..max_steps {
            let next = self.pick(&log_probs, &mut rows, options, &mut rng);
            if rows.iter().all(|r| r.finished || r.dead)
                || step + 1 == max_steps
                || self.model.remaining(&cache) == 0
            {
                break;
            }
            log_probs = self.model.step(&mut cache, &next)?;
        }
        Ok(rows
            .chunks(n)
            .map(|chunk| {
                chunk
                    .iter()
                    .map(|r| Generated {
                        ids: r.ids.clone(),
                        log_prob: r.log_prob,
                        finished: r.finished,
                    })
                    .collect()
            })
            .collect())
    }

    /// Chooses each unfinished row's next token from `log_probs` `[rows, vocab]`; returns
    /// the tokens fed back (finished rows repeat their last token; its output is ignored).
    fn pick(
        &self,
        all: &[f32],
        rows: &mut [Row],
        options: &GenerateOptions,
        rng: &mut SplitMix64,
    ) -> Vec<u32> {
        let width = if rows.is_empty() {
            0
        } else {
            all.len() / rows.len()
        };
        let greedy_fast = matches!(options.decoding, Decoding::Greedy) && options.grammar.is_none();
        let mut next = Vec::with_capacity(rows.len());
        if greedy_fast {
            for (i, row) in rows.iter_mut().enumerate() {
                let lp = all.get(i * width..(i + 1) * width).unwrap_or(&[]);
                // The first of the likeliest, as an argmax gives it.
                let (token, best) =
                    lp.iter()
                        .enumerate()
                        .fold((0, f32::NEG_INFINITY), |(bt, bv), (t, &v)| {
                            if v > bv {
                                (t, v)
                            } else {
                                (bt, bv)
                            }
                        });
                let token = token as u32;
                next.push(token);
                if !row.finished {
                    self.advance(row, token, best as f64, options);
                }
            }
            return next;
        }
        for (i, row) in rows.iter_mut().enumerate() {
            if row.finished || row.dead {
                next.push(row.ids.last().copied().unwrap_or(0));
                continue;
            }
            let lp = all.get(i * width..(i + 1) * width).unwrap_or(&[]);
            let want = match &options.decoding {
                Decoding::Sample { top_k, .. } => top_k.unwrap_or(usize::MAX),
                _ => 1,
            };
            let candidates = self.allowed(row, lp, want, f32::NEG_INFINITY, options);
            if candidates.is_empty() {
                // Nothing continues it under the grammar: the row ends, unfinished.
                row.dead = true;
                next.push(row.ids.last().copied().unwrap_or(0));
                continue;
            }
            let (token, token_lp) = match &options.decoding {
                Decoding::Sample {
                    temperature, top_p, ..
                } => sample_from(&candidates, *temperature, *top_p, rng).unwrap_or(candidates[0]),
                _ => candidates[0],
            };
            next.push(token);
            self.advance(row, token, token_lp, options);
        }
        next
    }

    fn advance(&self, row: &mut Row, token: u32, token_lp: f64, options: &GenerateOptions) {
        row.log_prob += token_lp;
        if Some(token) == options.eos {
            row.finished = true;
            return;
        }
        row.ids.push(token);
        if let Some(texts) = &self.token_texts {
            if let Some(Some(t)) = texts.get(token as usize) {
                row.text.push_str(t);
                if let (Some(grammar), Some(cursor)) = (&options.grammar, &mut row.cursor) {
                    if !grammar.feed(cursor, t) {
                        row.cursor = None;
                    }
                }
            }
        }
    }

    /// The most likely tokens allowed after `text` (up to `want`), best first, with their
    /// log-probabilities. Without a grammar every token is allowed; with one, none may
    /// be (the text cannot go on), and the caller drops the row.
    ///
    /// Tokens less likely than `floor` are never looked at (a beam search passes the
    /// log-probability below which a token cannot make the next beams; `-inf`: none).
    fn allowed(
        &self,
        row: &Row,
        log_probs: &[f32],
        want: usize,
        floor: f32,
        options: &GenerateOptions,
    ) -> Vec<(u32, f64)> {
        let mut order: Vec<u32> = if floor > f32::NEG_INFINITY {
            (0..log_probs.len() as u32)
                .filter(|&t| log_probs[t as usize] >= floor)
                .collect()
        } else {
            (0..log_probs.len() as u32).collect()
        };
        let want = want.min(order.len());
        let key = |&t: &u32| std::cmp::Reverse(OrderedF32(log_probs[t as usize]));
        let (Some(grammar), Some(texts)) = (&options.grammar, &self.token_texts) else {
            if want < order.len() {
                order.select_nth_unstable_by_key(want.saturating_sub(1), key);
                order.truncate(want);
            }
            order.sort_by_key(key);
            return order
                .iter()
                .map(|&t| (t, log_probs[t as usize] as f64))
                .collect();
        };
        // The most likely tokens first. Where the grammar allows few tokens, fewer than
        // `want` may be allowed in all: the likeliest `SCAN` are tried, and the rest only
        // when none of those is allowed (so a row never dies for want of a look).
        let head = SCAN.max(4 * want).min(order.len());
        if head < order.len() {
            order.select_nth_unstable_by_key(head - 1, key);
        }
        order[..head].sort_by_key(key);
        // Each candidate token is fed from where the row's text ends.
        let start = grammar.start();
        let cursor = row.cursor.as_ref().unwrap_or(&start);
        let state = match &row.cursor {
            Some(c) => grammar.state(c),
            None => PrefixState::Invalid,
        };
        let mut out = Vec::new();
        let mut sorted_tail = false;
        for i in 0..order.len() {
            if i == head {
                if !out.is_empty() {
                    break;
                }
                if !sorted_tail {
                    order[head..].sort_by_key(key);
                    sorted_tail = true;
                }
            }
            let t = order[i];
            if out.len() >= want || log_probs[t as usize] == f32::NEG_INFINITY {
                break;
            }
            let ok = if Some(t) == options.eos {
                state == PrefixState::Complete
            } else {
                match texts.get(t as usize) {
                    Some(Some(piece)) if !piece.is_empty() && state != PrefixState::Invalid => {
                        grammar.feed(&mut cursor.clone(), piece)
                    }
                    _ => false,
                }
            };
            if ok {
                out.push((t, log_probs[t as usize] as f64));
            }
        }
        if out.is_empty() {
            log::debug!("constrained decoding: no token continues `{}`", row.text);
        }
        out
    }

    fn beam_search(
        &self,
        prompt: &[u32],
        beams: usize,
        length_penalty: f64,
        options: &GenerateOptions,
    ) -> Result<Vec<Generated>, Error> {
        let capacity = self.capacity(prompt.len(), options)?;
        // The prompt is kept once for all beams; following them copies only what they wrote.
        let (mut cache, mut all) = self.model.prefill_shared(prompt, 1, capacity)?;
        let mut alive = vec![Row::new(options.grammar.as_ref())];
        let mut done: Vec<(f64, Row)> = Vec::new();
        let normalized = |lp: f64, len: usize| lp / (len.max(1) as f64).powf(length_penalty);
        for step in 0..options.max_new_tokens {
            let width = all.len() / alive.len().max(1);
            let mut candidates: Vec<(f64, usize, u32, f64)> = Vec::new();
            // The best scores of candidates that would continue a beam (not `eos`): once
            // there are `beams` of them, a token scoring below the last cannot be kept.
            let mut best: Vec<f64> = Vec::with_capacity(beams + 1);
            for (b, row) in alive.iter().enumerate() {
                let lp = all.get(b * width..(b + 1) * width).unwrap_or(&[]);
                let floor = match best.get(beams.saturating_sub(1)) {
                    // A little below, so that rounding never drops a tie.
                    Some(&worst) if best.len() >= beams => {
                        (worst - row.log_prob) as f32 - FLOOR_SLACK
                    }
                    _ => f32::NEG_INFINITY,
                };
                for (t, tlp) in self.allowed(row, lp, 2 * beams, floor, options) {
                    let score = row.log_prob + tlp;
                    candidates.push((score, b, t, tlp));
                    if Some(t) != options.eos {
                        let at = best.partition_point(|&s| s >= score);
                        if at < beams {
                            best.insert(at, score);
                            best.truncate(beams);
                        }
                    }
                }
            }
            candidates.sort_by(|a, b| b.0.total_cmp(&a.0));
            let mut next_rows = Vec::new();
            let mut origin = Vec::new();
            for (score, b, t, tlp) in candidates {
                if Some(t) == options.eos {
                    let mut row = alive[b].clone();
                    row.log_prob = score;
                    row.finished = true;
                    let len = row.ids.len() + 1;
                    done.push((normalized(score, len), row));
                } else if next_rows.len() < beams {
                    let mut row = alive[b].clone();
                    self.advance(&mut row, t, tlp, options);
                    next_rows.push(row);
                    origin.push(b);
                }
                if next_rows.len() >= beams {
                    break;
                }
            }
            done.sort_by(|a, b| b.0.total_cmp(&a.0));
            done.truncate(beams);
            // Stop when no alive beam can beat the worst kept finished one (Hugging Face's
            // heuristic: its score at the current length), or nothing is alive.
            let best_alive = next_rows
                .iter()
                .map(|r| normalized(r.log_prob, r.ids.len()))
                .fold(f64::NEG_INFINITY, f64::max);
            let enough =
                done.len() >= beams && done.last().is_some_and(|(worst, _)| *worst >= best_alive);
            if next_rows.is_empty()
                || enough
                || step + 1 == options.max_new_tokens
                || self.model.remaining(&cache) == 0
            {
                for row in next_rows {
                    let s = normalized(row.log_prob, row.ids.len());
                    done.push((s, row));
                }
                break;
            }
            let identity =
                origin.len() == alive.len() && origin.iter().enumerate().all(|(i, &o)| o == i);
            if !identity {
                self.model.reorder(&mut cache, &origin)?;
            }
            let last: Vec<u32> = next_rows
                .iter()
                .map(|r| r.ids.last().copied().unwrap_or(0))
                .collect();
            all = self.model.step(&mut cache, &last)?;
            alive = next_rows;
        }
        done.sort_by(|a, b| b.1.finished.cmp(&a.1.finished).then(b.0.total_cmp(&a.0)));
        Ok(done
            .into_iter()
            .take(options.num_return_sequences)
            .map(|(_, r)| Generated {
                ids: r.ids,
                log_prob: r.log_prob,
                finished: r.finished,
            })
            .collect())
    }
}

/// Total order on `f32` for sorting logits (NaN last).
#[derive(Debug, Clone, Copy, PartialEq)]
struct OrderedF32(f32);
impl Eq for OrderedF32 {}
impl PartialOrd for OrderedF32 {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for OrderedF32 {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&other.0)
    }
}

/// Samples from `candidates` (best first, with log-probabilities) at `temperature`, within
/// nucleus `top_p`; returns the token and its (untempered) log-probability.
fn sample_from(
    candidates: &[(u32, f64)],
    temperature: f64,
    top_p: Option<f64>,
    rng: &mut SplitMix64,
) -> Option<(u32, f64)> {
    if candidates.is_empty() {
        return None;
    }
    let t = if temperature > 0.0 { temperature } else { 1.0 };
    let max = candidates.first().map_or(0.0, |c| c.1);
    let mut weights: Vec<f64> = candidates.iter().map(|c| ((c.1 - max) / t).exp()).collect();
    let total: f64 = weights.iter().sum();
    if let Some(p) = top_p {
        let mut acc = 0.0;
        let mut keep = weights.len();
        for (i, w) in weights.iter().enumerate() {
            acc += w / total;
            if acc >= p {
                keep = i + 1;
                break;
            }
        }
        weights.truncate(keep.max(1));
    }
    let total: f64 = weights.iter().sum();
    let mut u = rng.next_f64() * total;
    for (i, w) in weights.iter().enumerate() {
        if u < *w {
            return Some(candidates[i]);
        }
        u -= w;
    }
    candidates.get(weights.len().saturating_sub(1)).copied()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sampling_respects_top_p_and_seed() {
        let c = vec![(7, (0.7f64).ln()), (8, (0.2f64).ln()), (9, (0.1f64).ln())];
        let mut rng = SplitMix64::new(1);
        for _ in 0..200 {
            assert_eq!(sample_from(&c, 1.0, Some(0.5), &mut rng).unwrap().0, 7);
        }
        let draw = |seed| {
            let mut rng = SplitMix64::new(seed);
            (0..50)
                .map(|_| sample_from(&c, 1.0, None, &mut rng).unwrap().0)
                .collect::<Vec<_>>()
        };
        assert_eq!(draw(3), draw(3));
        let counts = draw(5).iter().filter(|&&t| t == 7).count();
        assert!((20..=48).contains(&counts), "{counts}");
        assert_eq!(sample_from(&[], 1.0, None, &mut SplitMix64::new(1)), None);
    }

    #[test]
    fn decoding_parameters_are_checked() {
        let sample = |temperature, top_k, top_p| Decoding::Sample {
            temperature,
            top_k,
            top_p,
            seed: 0,
        };
        assert!(sample(1.0, Some(5), Some(0.9)).validate().is_ok());
        for bad in [
            sample(f64::NAN, None, None),
            sample(f64::INFINITY, None, None),
            sample(0.0, None, None),
            sample(1.0, Some(0), None),
            sample(1.0, None, Some(0.0)),
            sample(1.0, None, Some(f64::NAN)),
            sample(1.0, None, Some(2.0)),
            Decoding::Beam {
                beams: 0,
                length_penalty: 1.0,
            },
        ] {
            assert!(bad.validate().is_err(), "{bad:?}");
        }
    }
}
