//! The trainer's data: padded batches with targets only on the plan tokens, batches of
//! similar length in a seeded order, and a fingerprint that keeps a resumed run on the
//! data it started with.

use tch::Tensor;

use crate::lm::rng::SplitMix64;
use crate::lm::sample::EncodedSample;
use crate::lm::Error;

/// A padded batch: inputs `[B, L]`, and the targets only where there are some (the plan
/// tokens): their flat positions in `[B * L]` and their ids.
pub(super) struct Batch {
    pub(super) inputs: Tensor,
    pub(super) target_positions: Tensor,
    pub(super) target_ids: Tensor,
    /// Input tokens, padding excluded.
    pub(super) tokens: u64,
    /// Targets.
    pub(super) targets: usize,
}

pub(super) fn make_batch(samples: &[&EncodedSample], device: tch::Device) -> Result<Batch, Error> {
    let len = samples
        .iter()
        .map(|s| s.ids.len().saturating_sub(1))
        .max()
        .unwrap_or(0);
    let b = samples.len();
    let mut inputs = vec![0i64; b * len];
    let mut positions = Vec::new();
    let mut ids = Vec::new();
    let mut tokens = 0u64;
    for (row, s) in samples.iter().enumerate() {
        let n = s.ids.len().saturating_sub(1);
        tokens += n as u64;
        for i in 0..n {
            inputs[row * len + i] = s.ids[i] as i64;
            if i + 1 >= s.plan_start {
                positions.push((row * len + i) as i64);
                ids.push(s.ids[i + 1] as i64);
            }
        }
    }
    let shape = [b as i64, len as i64];
    Ok(Batch {
        inputs: Tensor::from_slice(&inputs)
            .f_view(shape)?
            .f_to_device(device)?,
        target_positions: Tensor::from_slice(&positions).f_to_device(device)?,
        target_ids: Tensor::from_slice(&ids).f_to_device(device)?,
        tokens,
        targets: ids.len(),
    })
}

/// Batches of similar length: shuffle (seeded by epoch), sort by length (stable), cut into
/// `batch_size` chunks, shuffle the chunks.
pub(super) fn bucketed_batches(
    samples: &[EncodedSample],
    batch_size: usize,
    seed: u64,
) -> Vec<Vec<usize>> {
    let mut rng = SplitMix64::new(seed);
    let mut order: Vec<usize> = (0..samples.len()).collect();
    shuffle(&mut order, &mut rng);
    order.sort_by_key(|&i| samples[i].ids.len());
    let mut batches: Vec<Vec<usize>> = order
        .chunks(batch_size.max(1))
        .map(|c| c.to_vec())
        .collect();
    shuffle(&mut batches, &mut rng);
    batches
}

fn shuffle<T>(items: &mut [T], rng: &mut SplitMix64) {
    for i in (1..items.len()).rev() {
        let j = (rng.next_u64() % (i as u64 + 1)) as usize;
        items.swap(i, j);
    }
}

pub(super) fn fingerprint(samples: &[EncodedSample]) -> u64 {
    // FNV-1a over the ids and plan starts.
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut eat = |x: u64| {
        h ^= x;
        h = h.wrapping_mul(0x0100_0000_01b3);
    };
    for s in samples {
        eat(s.plan_start as u64);
        for &t in &s.ids {
            eat(t as u64);
        }
        eat(u64::MAX);
    }
    h
}
