//! The CPU decoder against the libtorch model it was copied from: the same
//! log-probabilities after a prompt, after steps of beams that split and merge, and for
//! batches of prompts of different lengths; bad inputs refused.

use tch::{Device, Kind, Tensor};

use super::*;
use crate::lm::generate::{Decoding, GenerateOptions, Generator};

/// A random model whose next-token distributions are far from uniform.
fn model(activation: &str, seed: i64) -> Gpt2 {
    tch::manual_seed(seed);
    let mut config = Gpt2Config::tiny(61);
    config.activation_function = activation.into();
    config.initializer_range = 0.3;
    let model = Gpt2::new(&config, Device::Cpu).unwrap();
    // Layer norms away from the identity, so that they are tested too.
    tch::no_grad(|| {
        for (name, mut t) in model.var_store().variables() {
            if name.contains("ln_") && name.ends_with("weight") {
                let noise = Tensor::randn(t.size(), (Kind::Float, Device::Cpu)) * 0.2 + 1.0;
                t.copy_(&noise);
            }
        }
    });
    model
}

fn assert_close(a: &[f32], b: &[f32], what: &str) {
    assert_eq!(a.len(), b.len(), "{what}: lengths");
    let worst = a
        .iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0f32, f32::max);
    assert!(worst < 2e-4, "{what}: differ by {worst}");
}

#[test]
fn a_prompt_gives_the_log_probabilities_libtorch_gives() {
    for activation in ["gelu_new", "gelu", "relu"] {
        let torch = model(activation, 1);
        let cpu = CpuGpt2::from_model(&torch).unwrap();
        for len in [1usize, 2, 7, 40] {
            let prompt: Vec<u32> = (0..len as u32).map(|i| (i * 7 + 3) % 61).collect();
            let (_, want) = torch.prefill_shared(&prompt, 1, 64).unwrap();
            let (cache, got) = cpu.prefill_shared(&prompt, 1, 64).unwrap();
            assert_close(&got, &want, &format!("{activation}, {len} tokens"));
            assert_eq!(cache.positions(), len);
            assert_eq!(cpu.remaining(&cache), 64 - len);
        }
    }
}

#[test]
fn beams_that_split_and_merge_see_their_own_history() {
    let torch = model("gelu_new", 2);
    let cpu = CpuGpt2::from_model(&torch).unwrap();
    let prompt = [5u32, 9, 11, 2, 40];
    let (mut tc, want) = torch.prefill_shared(&prompt, 3, 32).unwrap();
    let (mut cc, got) = cpu.prefill_shared(&prompt, 3, 32).unwrap();
    assert_close(&got, &want, "prefill");
    let steps: [(&[u32], &[usize]); 4] = [
        (&[1, 2, 3], &[0, 1, 2]),
        (&[4, 4, 6], &[2, 0, 0]),
        (&[7, 8, 9], &[1, 1, 2]),
        (&[10, 11, 12], &[0, 2, 1]),
    ];
    for (i, (tokens, origin)) in steps.iter().enumerate() {
        let want = torch.step(&mut tc, tokens).unwrap();
        let got = cpu.step(&mut cc, tokens).unwrap();
        assert_close(&got, &want, &format!("step {i}"));
        torch.reorder(&mut tc, origin).unwrap();
        cpu.reorder(&mut cc, origin).unwrap();
    }
    // Nothing was copied to follow the beams: one position per row and step.
    assert_eq!(cc.positions(), prompt.len() + 3 * steps.len());
    assert_eq!(cpu.remaining(&cc), torch.remaining(&tc));
}

#[test]
fn prompts_of_different_lengths_share_a_batch() {
    let torch = model("gelu_new", 3);
    let cpu = CpuGpt2::from_model(&torch).unwrap();
    let prompts = vec![vec![1u32, 2, 3, 4, 5, 6], vec![7u32, 8], vec![9u32, 10, 11]];
    let (mut tc, want) = torch.prefill_batch(&prompts, 2, 24).unwrap();
    let (mut cc, got) = cpu.prefill_batch(&prompts, 2, 24).unwrap();
    assert_close(&got, &want, "padded prefill");
    let tokens = [3u32, 3, 4, 4, 5, 5];
    assert_close(
        &cpu.step(&mut cc, &tokens).unwrap(),
        &torch.step(&mut tc, &tokens).unwrap(),
        "step after padding",
    );
}

#[test]
fn decoding_chooses_what_libtorch_chooses() {
    let torch = model("gelu_new", 4);
    let cpu = CpuGpt2::from_model(&torch).unwrap();
    for decoding in [
        Decoding::Greedy,
        Decoding::Beam {
            beams: 4,
            length_penalty: 1.0,
        },
        Decoding::Sample {
            temperature: 0.8,
            top_k: Some(10),
            top_p: Some(0.9),
            seed: 7,
        },
    ] {
        let options = GenerateOptions {
            max_new_tokens: 12,
            num_return_sequences: if matches!(decoding, Decoding::Greedy) {
                1
            } else {
                3
            },
            decoding: decoding.clone(),
            eos: Some(0),
            grammar: None,
        };
        let prompts = vec![vec![3u32, 1, 4, 1, 5]];
        let want = Generator::new(&torch, None)
            .generate(&prompts, &options)
            .unwrap();
        let got = Generator::new(&cpu, None)
            .generate(&prompts, &options)
            .unwrap();
        for (w, g) in want[0].iter().zip(&got[0]) {
            assert_eq!(w.ids, g.ids, "{decoding:?}");
            assert!((w.log_prob - g.log_prob).abs() < 1e-3, "{decoding:?}");
        }
    }
}

#[test]
fn bad_inputs_are_refused() {
    let cpu = CpuGpt2::from_model(&model("gelu_new", 5)).unwrap();
    assert!(
        cpu.new_cache(129).is_err(),
        "more positions than the model has"
    );
    assert!(
        cpu.prefill_shared(&[61], 1, 8).is_err(),
        "a token outside the vocabulary"
    );
    assert!(
        cpu.prefill_batch(&[vec![]], 1, 8).is_err(),
        "an empty prompt"
    );
    let long: Vec<u32> = vec![1; 129];
    assert!(
        cpu.prefill_shared(&long, 1, 128).is_err(),
        "a prompt longer than the model"
    );
    let (mut cache, _) = cpu.prefill_shared(&[1, 2], 2, 3).unwrap();
    assert!(
        cpu.step(&mut cache, &[1]).is_err(),
        "one token for two rows"
    );
    assert!(
        cpu.reorder(&mut cache, &[2]).is_err(),
        "a row that is not there"
    );
    cpu.step(&mut cache, &[1, 1]).unwrap();
    assert_eq!(cpu.remaining(&cache), 0);
    assert!(cpu.step(&mut cache, &[1, 1]).is_err(), "past the capacity");
}
