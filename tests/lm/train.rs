//! Training: the loss falls, runs are deterministic, a resumed run ends where a straight one
//! does, fine-tuning a Hugging Face checkpoint grows its vocabulary, and ALFRED reads.

use crate::common;

use roblm::lm::sample::{alfred_samples, EncodedSample, SampleOptions};
use roblm::lm::{Gpt2, Gpt2Config, PlanTokenizer, TrainOptions, Trainer, TrainingSample};
use roblm::subgoal::parse_plan;
use tch::Device;

use crate::TORCH_RNG;

fn samples() -> (PlanTokenizer, Vec<EncodedSample>) {
    let (records, _) = alfred_samples(
        &common::data("lm/alfred_mini"),
        None,
        &SampleOptions::default(),
    )
    .unwrap();
    let samples: Vec<TrainingSample> = records.into_iter().flat_map(|t| t.samples).collect();
    assert!(samples.len() >= 15, "{}", samples.len());
    let tok = PlanTokenizer::train(samples.iter().map(|s| s.text()), 400, &[]).unwrap();
    let enc = samples.iter().map(|s| s.encode(&tok).unwrap()).collect();
    (tok, enc)
}

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("roblm-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn options(epochs: usize) -> TrainOptions {
    TrainOptions {
        epochs,
        batch_size: 4,
        learning_rate: 3e-3,
        warmup_steps: 5,
        seed: 11,
        checkpoint_every: 0,
        progress: false,
        ..Default::default()
    }
}

fn weights(model: &Gpt2) -> Vec<f32> {
    let vars = model.var_store().variables();
    let mut names: Vec<_> = vars.keys().cloned().collect();
    names.sort();
    names
        .iter()
        .flat_map(|n| Vec::<f32>::try_from(vars[n].flatten(0, -1)).unwrap())
        .collect()
}

fn fresh(tok: &PlanTokenizer) -> Gpt2 {
    tch::manual_seed(5);
    Gpt2::new(&Gpt2Config::tiny(tok.vocab_size() as i64), Device::Cpu).unwrap()
}

#[test]
fn loss_falls_and_outputs_load_back() {
    let _rng = TORCH_RNG.lock().unwrap_or_else(|e| e.into_inner());
    let (tok, enc) = samples();
    let (train, valid) = enc.split_at(enc.len() - 3);
    let out = tmp("train-falls");
    let mut model = fresh(&tok);
    let trainer = Trainer::new(options(8), &out);
    let before = trainer.evaluate(&model, valid).unwrap();
    let report = trainer.train(&mut model, &tok, train, valid).unwrap();
    assert_eq!(report.epochs_completed, 8);
    assert_eq!(report.valid_losses.len(), 8);
    assert!(
        report.train_losses[7] < report.train_losses[0] * 0.7,
        "{:?}",
        report.train_losses
    );
    assert!(
        report.valid_losses[7] < before,
        "{before} -> {:?}",
        report.valid_losses
    );
    assert!(report.tokens_per_second > 0.0);
    assert_eq!(report.final_valid_loss, report.valid_losses[7]);
    assert!(report.phases.forward > 0.0 && report.phases.backward > 0.0);
    assert!(report.phases.validation > 0.0);
    for f in [
        "config.json",
        "model.safetensors",
        "tokenizer.json",
        "training.json",
        "checkpoint/trainer_state.json",
    ] {
        assert!(out.join(f).is_file(), "{f}");
    }
    let back = Gpt2::load(&out, Device::Cpu).unwrap();
    assert_eq!(weights(&back), weights(&model));
    PlanTokenizer::load(out.join("tokenizer.json")).unwrap();
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn training_is_deterministic_and_resume_matches_a_straight_run() {
    let _rng = TORCH_RNG.lock().unwrap_or_else(|e| e.into_inner());
    let (tok, enc) = samples();
    let straight_dir = tmp("train-straight");
    let mut straight = fresh(&tok);
    Trainer::new(options(2), &straight_dir)
        .train(&mut straight, &tok, &enc, &[])
        .unwrap();

    let again_dir = tmp("train-again");
    let mut again = fresh(&tok);
    Trainer::new(options(2), &again_dir)
        .train(&mut again, &tok, &enc, &[])
        .unwrap();
    assert_eq!(weights(&straight), weights(&again));

    // Stop mid-epoch after 3 steps, then resume in a new process-like run.
    let resumed_dir = tmp("train-resumed");
    let mut first = fresh(&tok);
    let stop = TrainOptions {
        max_steps: Some(3),
        ..options(2)
    };
    let report = Trainer::new(stop, &resumed_dir)
        .train(&mut first, &tok, &enc, &[])
        .unwrap();
    assert!(report.stopped_early);
    assert_eq!(report.steps, 3);
    let mut resumed = fresh(&tok);
    let report = Trainer::new(options(2), &resumed_dir)
        .train(&mut resumed, &tok, &enc, &[])
        .unwrap();
    assert_eq!(report.epochs_completed, 2);
    assert_eq!(weights(&resumed), weights(&straight));

    // A checkpoint refuses other data.
    let err = Trainer::new(options(3), &resumed_dir)
        .train(&mut fresh(&tok), &tok, &enc[1..], &[])
        .unwrap_err();
    assert!(err.to_string().contains("other samples"), "{err}");
    for d in [straight_dir, again_dir, resumed_dir] {
        std::fs::remove_dir_all(d).unwrap();
    }
}

#[test]
fn fine_tuning_a_hugging_face_checkpoint_grows_the_vocabulary() {
    let _rng = TORCH_RNG.lock().unwrap_or_else(|e| e.into_inner());
    // The reference checkpoint's tokenizer without our special tokens stands for `gpt2`.
    let dir = common::data("lm/tiny-gpt2");
    let base = Gpt2::load(&dir, Device::Cpu).unwrap();
    let tok = PlanTokenizer::load(dir.join("tokenizer.json")).unwrap();
    let extra =
        PlanTokenizer::from_tokenizer(tok.inner().clone(), &["fnk".into(), "bnk".into()]).unwrap();
    assert_eq!(extra.vocab_size(), tok.vocab_size() + 2);
    let mut model = Gpt2::load_for_vocab(&dir, extra.vocab_size() as i64, Device::Cpu).unwrap();
    assert_eq!(model.config().vocab_size, extra.vocab_size() as i64);
    let ids = tch::Tensor::from_slice(&[5i64, 9, 30]).view([1, 3]);
    tch::no_grad(|| {
        let a = base.forward(&ids, false).unwrap();
        let b = model
            .forward(&ids, false)
            .unwrap()
            .narrow(2, 0, tok.vocab_size() as i64);
        assert!(f64::try_from((a - b).abs().max()).unwrap() < 1e-5);
    });
    let samples = [TrainingSample {
        sentence: "cool the mug".into(),
        context: "fnk fridge".into(),
        task_goal: None,
        plan: parse_plan(
            "0.GotoLocation(fridge) 1.CoolObject(mug)",
            &roblm::household::vocabulary(),
        )
        .unwrap(),
    }];
    let enc: Vec<_> = samples.iter().map(|s| s.encode(&extra).unwrap()).collect();
    let out = tmp("finetune");
    let report = Trainer::new(
        TrainOptions {
            learning_rate: 5e-5,
            ..options(1)
        },
        &out,
    )
    .train(&mut model, &extra, &enc, &[])
    .unwrap();
    assert_eq!(report.steps, 1);
    let saved = Gpt2::load(&out, Device::Cpu).unwrap();
    assert_eq!(saved.config().vocab_size, extra.vocab_size() as i64);
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn reads_the_alfred_train_split() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    // One task family keeps this quick; the loader walks <task>/<trial>/traj_data.json.
    let split = shared.join("alfred/json_2.1.0/valid_seen");
    let options = SampleOptions {
        goals: true,
        ..Default::default()
    };
    let (records, stats) = alfred_samples(&split, None, &options).unwrap();
    assert!(records.len() > 200, "{}", records.len());
    assert_eq!(stats.trajectories, 251);
    let samples: usize = records.iter().map(|t| t.samples.len()).sum();
    assert!(samples > 600, "{samples}");
    for t in &records {
        let s = &t.samples[0];
        assert!(!s.plan.is_empty());
        let text = s.text();
        let target = text
            .split("<BOS>")
            .nth(1)
            .unwrap()
            .trim()
            .trim_end_matches("<EOS>")
            .trim();
        let (goal, plan) =
            roblm::subgoal::parse_proposal(target, &roblm::household::vocabulary()).unwrap();
        assert_eq!(plan, s.plan, "{}", t.file.display());
        assert_eq!(goal, s.task_goal, "{}", t.file.display());
    }
}

/// The goal language's predicates are whole tokens: a household goal costs a few
/// tokens, and decodes back as written.
#[test]
fn goal_tokens_keep_goals_short() {
    let dir = common::data("lm/tiny-gpt2");
    let tok = PlanTokenizer::load(dir.join("tokenizer.json"))
        .unwrap()
        .with_added_tokens(&roblm::household::goal_tokens());
    let goal = "inReceptacle(apple,diningtable) isClean(apple) !opened(*receptacle)";
    let ids = tok.encode(goal).unwrap();
    let plain = PlanTokenizer::load(dir.join("tokenizer.json")).unwrap();
    assert!(ids.len() * 2 < plain.encode(goal).unwrap().len(), "{ids:?}");
    assert_eq!(tok.decode(&ids, true).unwrap(), goal);
}
