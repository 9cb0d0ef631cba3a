//! [`Decoder`] for the libtorch [`Gpt2`]: its [`KvCache`] on the model's device, the
//! log-probabilities computed there and copied to the CPU once a step.

use tch::{Kind, Tensor};

use super::Decoder;
use crate::lm::model::{Gpt2, KvCache};
use crate::lm::Error;

impl Decoder for Gpt2 {
    type Cache = KvCache;

    fn n_positions(&self) -> usize {
        self.config().n_positions.max(0) as usize
    }

    fn prefill_shared(
        &self,
        prompt: &[u32],
        n: usize,
        capacity: usize,
    ) -> Result<(KvCache, Vec<f32>), Error> {
        let _guard = tch::no_grad_guard();
        let device = self.device();
        let ids: Vec<i64> = prompt.iter().map(|&t| t as i64).collect();
        let input = Tensor::from_slice(&ids)
            .f_view([1, ids.len() as i64])?
            .f_to_device(device)?;
        let mut cache = self.new_cache(1, capacity as i64)?;
        let logits = self.forward_cached(&input, None, &mut cache)?;
        cache.share_prefix()?;
        let rows = Tensor::f_zeros([n as i64], (Kind::Int64, device))?;
        cache.reorder(&rows)?;
        Ok((cache, log_probs_on_cpu(&logits.f_index_select(0, &rows)?)?))
    }

    /// Prompts left-padded to the longest, `n` rows each, run as one batch.
    fn prefill_batch(
        &self,
        prompts: &[Vec<u32>],
        n: usize,
        capacity: usize,
    ) -> Result<(KvCache, Vec<f32>), Error> {
        let _guard = tch::no_grad_guard();
        let device = self.device();
        let longest = prompts.iter().map(Vec::len).max().unwrap_or(0);
        let rows_count = prompts.len() * n;
        let mut ids = Vec::with_capacity(rows_count * longest);
        let mut real = Vec::with_capacity(rows_count * longest);
        for p in prompts {
            for _ in 0..n {
                let pad = longest - p.len();
                ids.extend(std::iter::repeat_n(0i64, pad));
                ids.extend(p.iter().map(|&t| t as i64));
                real.extend(std::iter::repeat_n(false, pad));
                real.extend(std::iter::repeat_n(true, p.len()));
            }
        }
        let padded = prompts.iter().any(|p| p.len() != longest);
        let input = Tensor::from_slice(&ids)
            .f_view([rows_count as i64, longest as i64])?
            .f_to_device(device)?;
        let mask = if padded {
            Some(
                Tensor::from_slice(&real)
                    .f_view([rows_count as i64, longest as i64])?
                    .f_to_device(device)?,
            )
        } else {
            None
        };
        let mut cache = self.new_cache(rows_count as i64, capacity as i64)?;
        let logits = self.forward_cached(&input, mask.as_ref(), &mut cache)?;
        Ok((cache, log_probs_on_cpu(&logits)?))
    }

    fn step(&self, cache: &mut KvCache, tokens: &[u32]) -> Result<Vec<f32>, Error> {
        let _guard = tch::no_grad_guard();
        let ids: Vec<i64> = tokens.iter().map(|&t| t as i64).collect();
        let input = Tensor::from_slice(&ids)
            .f_view([ids.len() as i64, 1])?
            .f_to_device(self.device())?;
        log_probs_on_cpu(&self.forward_cached(&input, None, cache)?)
    }

    fn reorder(&self, cache: &mut KvCache, origin: &[usize]) -> Result<(), Error> {
        let _guard = tch::no_grad_guard();
        let index: Vec<i64> = origin.iter().map(|&o| o as i64).collect();
        cache.reorder(&Tensor::from_slice(&index).f_to_device(self.device())?)
    }

    fn remaining(&self, cache: &KvCache) -> usize {
        cache.remaining().max(0) as usize
    }
}

/// Log-softmax of `[rows, vocab]` logits, copied to the CPU row after row in one copy.
fn log_probs_on_cpu(logits: &Tensor) -> Result<Vec<f32>, Error> {
    let log_probs = logits
        .f_to_kind(Kind::Float)?
        .f_log_softmax(-1, Kind::Float)?;
    Ok(Vec::<f32>::try_from(
        log_probs.f_to_device(tch::Device::Cpu)?.f_flatten(0, -1)?,
    )?)
}
