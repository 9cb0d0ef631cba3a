//! The `roblm lm` and `roblm train` commands.

#[cfg(feature = "lm")]
use crate::common;

use std::process::Command;

fn roblm() -> Command {
    Command::new(env!("CARGO_BIN_EXE_roblm"))
}

/// The sentence encoder of the shipped models' goal reader, which `roblm plan` and
/// `roblm eval` load by default from `target/sentence-encoder` (the tests run from the
/// repository root); `None` (skip) without it, a failure under CI.
#[cfg(feature = "lm")]
fn shipped_encoder() -> Option<std::path::PathBuf> {
    common::sentence_encoder(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target/sentence-encoder"),
    )
}

/// `roblm plan` with `model` in the hand-written kitchen for `goal`, with `extra`
/// options.
#[cfg(feature = "lm")]
fn plan_in_the_kitchen(
    model: &std::path::Path,
    goal: &str,
    extra: &[&str],
) -> std::process::Output {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    roblm()
        .args(["plan", "--model"])
        .arg(model)
        .arg("--scene")
        .arg(root.join("domains/household/scenes/kitchen.json"))
        .args(["--goal", goal])
        .args(extra)
        .output()
        .unwrap()
}

/// `roblm plan --json` with `model` in the hand-written kitchen for "Put a washed apple
/// on the table.", with `extra` options.
#[cfg(feature = "lm")]
fn plan_the_washed_apple(model: &std::path::Path, extra: &[&str]) -> std::process::Output {
    let args = [&["--json"][..], extra].concat();
    plan_in_the_kitchen(model, "Put a washed apple on the table.", &args)
}

#[cfg(not(feature = "lm"))]
#[test]
fn without_the_feature_lm_commands_exit_3() {
    for args in [
        vec!["lm", "logits", "--model", "m", "--text", "t"],
        vec!["train", "--split", "s", "--out", "o"],
    ] {
        let out = roblm().args(&args).output().unwrap();
        assert_eq!(out.status.code(), Some(3), "{args:?}");
        assert!(String::from_utf8_lossy(&out.stderr).contains("built without the lm feature"));
    }
    // A goal reader needs the feature even with `--model rules`.
    let out = roblm()
        .args([
            "plan",
            "--model",
            "rules",
            "--goal-reader",
            "models/goal-reader",
            "--scene",
        ])
        .arg(crate::common::data("scene/living_room.json"))
        .args(["--goal", "put a pillow on the sofa"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(3));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--goal-reader models/goal-reader: goal readers need"),
        "{err}"
    );
}

/// In an `lm` build `roblm` hands model commands to `roblm-lm` beside it; without it they
/// exit 3 naming the binary, and the symbolic commands still run.
#[cfg(feature = "lm")]
#[test]
fn model_commands_need_roblm_lm_beside_roblm() {
    let dir = tempfile::tempdir().unwrap();
    let alone = dir.path().join("roblm");
    std::fs::copy(env!("CARGO_BIN_EXE_roblm"), &alone).unwrap();
    let out = Command::new(&alone)
        .args(["lm", "logits", "--model"])
        .arg(common::data("lm/tiny-gpt2"))
        .args(["--text", "put"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(3));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("roblm-lm") && err.contains("--features lm --bins"),
        "{err}"
    );
    assert!(out.stdout.is_empty());
    let blocks = common::domain_file("blocksworld/domain.pddl");
    let out = Command::new(&alone)
        .arg("check")
        .arg(&blocks)
        .output()
        .unwrap();
    common::assert_success(&out);
    // `--model rules` needs no model: `plan` runs in `roblm` itself.
    let out = Command::new(&alone)
        .args(["plan", "--model", "rules", "--scene"])
        .arg(common::data("scene/living_room.json"))
        .args(["--goal", "put a pillow on the sofa", "--json"])
        .output()
        .unwrap();
    assert_ne!(
        out.status.code(),
        Some(3),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// A `roblm-lm` beside `roblm` that is itself a `roblm` (a copy, or a link) would be
/// handed the command again and again, replacing itself for ever: it says what it is
/// instead (exit 3), within seconds.
#[cfg(feature = "lm")]
#[test]
fn a_roblm_named_roblm_lm_is_not_handed_the_command_again() {
    let dir = tempfile::tempdir().unwrap();
    let roblm = dir.path().join("roblm");
    std::fs::copy(env!("CARGO_BIN_EXE_roblm"), &roblm).unwrap();
    std::fs::copy(env!("CARGO_BIN_EXE_roblm"), dir.path().join("roblm-lm")).unwrap();
    let mut child = Command::new(&roblm)
        .args(["lm", "logits", "--model"])
        .arg(common::data("lm/tiny-gpt2"))
        .args(["--text", "put"])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let started = std::time::Instant::now();
    while child.try_wait().unwrap().is_none() {
        if started.elapsed() > std::time::Duration::from_secs(60) {
            child.kill().unwrap();
            panic!("roblm handed the command to itself without end");
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(3));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("is not the language model binary") && err.contains("--features lm --bins"),
        "{err}"
    );
    assert!(out.stdout.is_empty());
}

#[cfg(feature = "lm")]
#[test]
fn logits_prints_hugging_face_numbers() {
    let reference: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(common::data("lm/reference.json")).unwrap())
            .unwrap();
    let case = &reference["cases"][0];
    let out = roblm()
        .args(["lm", "logits", "--model"])
        .arg(common::data("lm/tiny-gpt2"))
        .args(["--text", case["text"].as_str().unwrap()])
        .output()
        .unwrap();
    common::assert_success(&out);
    let got: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(got["ids"], case["ids"]);
    let last = case["logits"]
        .as_array()
        .unwrap()
        .last()
        .unwrap()
        .as_array()
        .unwrap();
    let ours = got["last_logits"].as_array().unwrap();
    assert_eq!(ours.len(), last.len());
    for (a, b) in ours.iter().zip(last) {
        assert!((a.as_f64().unwrap() - b.as_f64().unwrap()).abs() < 1e-4);
    }
}

#[cfg(feature = "lm")]
#[test]
fn generate_decodes_and_constrains() {
    let model = common::data("lm/tiny-gpt2");
    let run = |extra: &[&str]| {
        let out = roblm()
            .args(["lm", "generate", "--model"])
            .arg(&model)
            .args([
                "--prompt",
                "put a chilled mug in the coffee machine",
                "--max-new-tokens",
                "12",
            ])
            .args(extra)
            .output()
            .unwrap();
        common::assert_success(&out);
        String::from_utf8(out.stdout).unwrap()
    };
    assert_eq!(run(&[]).lines().count(), 1);
    let sampled = run(&[
        "--top-k",
        "5",
        "--top-p",
        "0.9",
        "--seed",
        "4",
        "--num-return-sequences",
        "3",
    ]);
    assert_eq!(sampled.lines().count(), 3);
    assert_eq!(
        sampled,
        run(&[
            "--top-k",
            "5",
            "--top-p",
            "0.9",
            "--seed",
            "4",
            "--num-return-sequences",
            "3"
        ])
    );
    assert_eq!(
        run(&["--beams", "3", "--num-return-sequences", "2"])
            .lines()
            .count(),
        2
    );
    // Constrained: whatever the random model writes is a plan prefix over the types.
    let text = run(&["--constrain", "mug,coffeemachine,fridge"]);
    let grammar = roblm::subgoal::PlanGrammar::new(
        roblm::household::vocabulary(),
        ["mug", "coffeemachine", "fridge"],
    );
    assert_ne!(
        grammar.check(text.trim()),
        roblm::subgoal::PrefixState::Invalid,
        "{text}"
    );
    let bad = roblm()
        .args(["lm", "generate", "--model", "/nonexistent", "--prompt", "x"])
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
}

#[cfg(feature = "lm")]
#[test]
fn train_writes_a_model_that_generates() {
    let out_dir = std::env::temp_dir().join(format!("roblm-cli-train-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out_dir);
    let out = roblm()
        .args(["train", "--split"])
        .arg(common::data("lm/alfred_mini"))
        .arg("--out")
        .arg(&out_dir)
        .args([
            "--preset",
            "tiny",
            "--vocab-size",
            "300",
            "--epochs",
            "2",
            "--batch-size",
            "8",
            "--quiet",
        ])
        .output()
        .unwrap();
    common::assert_success(&out);
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(report["epochs_completed"], 2);
    let out = roblm()
        .args(["lm", "generate", "--model"])
        .arg(&out_dir)
        .args([
            "--prompt",
            "turn on the lamp",
            "--constrain",
            "any",
            "--max-new-tokens",
            "20",
        ])
        .output()
        .unwrap();
    common::assert_success(&out);
    let card: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out_dir.join("roblm.json")).unwrap())
            .unwrap();
    assert_eq!(card["context"], "none");
    assert_eq!(card["max_prompt_tokens"], 128 - 96);
    // Contexts rebuild the worlds: they need the layouts.
    let bad = roblm()
        .args(["train", "--split"])
        .arg(common::data("lm/alfred_mini"))
        .arg("--out")
        .arg(&out_dir)
        .args(["--context", "graph"])
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--layouts"));
    let bad = roblm()
        .args(["train", "--split"])
        .arg(common::data("lm/alfred_mini"))
        .arg("--out")
        .arg(&out_dir)
        .args(["--context", "scenes"])
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
    let bad = roblm()
        .args(["train", "--split", "/nonexistent", "--out"])
        .arg(&out_dir)
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
    std::fs::remove_dir_all(&out_dir).unwrap();
}

/// `--context graph`: the contexts are the planner's (`ContextSource::context` on the
/// rebuilt world), recorded in `roblm.json` with the conversion counts, and `Gpt2Proposer`
/// reads the prompt limit back.
#[cfg(feature = "lm")]
#[test]
fn train_with_the_graph_context_records_how_prompts_are_written() {
    use roblm::alfred::dataset::trajectory_files;
    use roblm::alfred::{Library, Trajectory};
    use roblm::pipeline::{ContextMode, ContextSource, ModelContext};
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let layouts = shared.join("alfred/layouts");
    // A few valid_seen trajectories beside the whole train split (their floor-plan maps
    // come from train, as for the real split).
    let root = std::env::temp_dir().join(format!("roblm-cli-graph-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    let split = root.join("valid_seen");
    let shared_valid = shared.join("alfred/json_2.1.0/valid_seen");
    for file in trajectory_files(&shared_valid, None)
        .unwrap()
        .iter()
        .step_by(60)
    {
        let trial = file.parent().unwrap();
        let dir = split
            .join(trial.parent().unwrap().file_name().unwrap())
            .join(trial.file_name().unwrap());
        std::fs::create_dir_all(&dir).unwrap();
        std::os::unix::fs::symlink(file, dir.join("traj_data.json")).unwrap();
    }
    std::os::unix::fs::symlink(shared.join("alfred/json_2.1.0/train"), root.join("train")).unwrap();
    let out_dir = root.join("model");
    let out = roblm()
        .args(["train", "--split"])
        .arg(&split)
        .arg("--layouts")
        .arg(&layouts)
        .arg("--out")
        .arg(&out_dir)
        .args([
            "--context",
            "graph",
            "--condensed",
            "--missing-target",
            "skip",
            "--preset",
            "tiny",
            "--vocab-size",
            "400",
            "--epochs",
            "1",
            "--batch-size",
            "4",
            "--max-prompt-tokens",
            "60",
            "--goals",
            "--quiet",
        ])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(stderr.contains("prompts cut to 60 tokens"), "{stderr}");
    let card_text = std::fs::read_to_string(out_dir.join("roblm.json")).unwrap();
    let card: serde_json::Value = serde_json::from_str(&card_text).unwrap();
    assert_eq!(card["missing_target"], "skip");
    assert_eq!(card["max_prompt_tokens"], 60);
    assert_eq!(card["goals"], true);
    let conversion = &card["conversion"]["train"];
    let files = trajectory_files(&split, None).unwrap();
    assert_eq!(conversion["trajectories"], files.len());
    // Every goal is a sample, or counted as skipped, or its trajectory counted as failed.
    let sentences = |f: &std::path::Path| Trajectory::load(f).unwrap().goal_sentences();
    let goals: usize = files.iter().map(|f| sentences(f).len()).sum();
    let samples = conversion["samples"].as_u64().unwrap() as usize;
    let skipped = conversion["skipped"].as_u64().unwrap() as usize;
    assert!(samples > 0, "{card_text}");
    assert!(samples + skipped <= goals, "{card_text}");
    if conversion["failed"] == 0 {
        assert_eq!(samples + skipped, goals, "{card_text}");
    }
    // The recorded context is what `plan` and the evaluation read back.
    let recorded = ModelContext::load(&out_dir).unwrap().unwrap();
    let source = ContextSource {
        condensed: true,
        ..Default::default()
    };
    assert_eq!(recorded.context, ContextMode::Graph);
    assert_eq!(recorded.context_source, source);
    // The same text the planner writes for the first trajectory's first goal.
    let mut library = Library::new(&layouts);
    let world = library.world(&files[0]).unwrap();
    let first = sentences(&files[0])[0].clone();
    let context = source.context(&world.scene(), &first, ContextMode::Graph, None);
    if let Ok(c) = &context {
        assert!(!c.text.is_empty());
        let tok = roblm::lm::PlanTokenizer::load(out_dir.join("tokenizer.json")).unwrap();
        let (ids, _) = roblm::lm::sample::encode_prompt(&tok, &first, &c.text, Some(60)).unwrap();
        assert!(ids.len() <= 60);
        assert!(ids.contains(&tok.sep_id()));
    }
    let proposer = roblm::lm::Gpt2Proposer::load(
        &out_dir,
        roblm::lm::ProposerOptions {
            device: Some(tch::Device::Cpu),
            ..Default::default()
        },
    )
    .unwrap();
    let request = roblm::subgoal::ProposalRequest {
        goal: first.clone(),
        context: "fnk sink ".repeat(200),
        max_candidates: 1,
        ..Default::default()
    };
    // A context far longer than the model's positions is cut as in training, not an error.
    proposer.propose_lm(&request).unwrap();
    // The model writes goals: under the scene's vocabulary each proposal has one.
    if let Ok(c) = context {
        let request = roblm::subgoal::ProposalRequest {
            goal: first,
            context: c.text,
            scene_types: c.scene_types,
            goal_vocabulary: c.goal_vocabulary,
            vocabulary: Some(roblm::household::vocabulary()),
            max_candidates: 2,
            ..Default::default()
        };
        for p in proposer.propose_lm(&request).unwrap() {
            assert!(p.goal.is_some(), "{}", p.text);
        }
    }
    std::fs::remove_dir_all(&root).unwrap();
}

/// With the shipped graph model, `roblm plan`'s defaults plan a `valid_seen` sample as
/// `roblm eval`'s do: the same goal read (by the scene model its folder names), the
/// same subgoals.
#[cfg(feature = "lm")]
#[test]
fn plan_and_eval_agree_with_the_shipped_model() {
    plan_and_eval_agree(&[]);
}

/// The same with the graph model reading the goal itself (`--goal-model none`): both
/// commands read the same goal and return the same plan.
#[cfg(feature = "lm")]
#[test]
fn plan_and_eval_agree_without_the_goal_model() {
    plan_and_eval_agree(&["--goal-model", "none"]);
}

#[cfg(feature = "lm")]
fn plan_and_eval_agree(extra: &[&str]) {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    if shipped_encoder().is_none() {
        return;
    }
    let model = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("models/gpt2-graph");
    let layouts = shared.join("alfred/layouts");
    let dir = std::env::temp_dir().join(format!(
        "roblm-agree-{}-{}",
        std::process::id(),
        extra.len()
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let samples = dir.join("samples.jsonl");
    let out = roblm()
        .args([
            "eval",
            "--baselines",
            "none",
            "--limit",
            "2",
            "-q",
            "--model",
        ])
        .arg(&model)
        .arg("--split")
        .arg(shared.join("alfred/json_2.1.0/valid_seen"))
        .arg("--layouts")
        .arg(&layouts)
        .arg("--samples")
        .arg(&samples)
        .args(extra)
        .output()
        .unwrap();
    common::assert_success(&out);
    let report = String::from_utf8_lossy(&out.stdout);
    assert_eq!(
        report.contains("models/gpt2-scene (2 goals, 4 plans each)"),
        !extra.contains(&"none"),
        "{report}"
    );
    // The model folders name their goal reader: both commands load it by default.
    assert!(
        report.contains("re-ranked by goal reader") && report.contains("goal-reader (weight 1)"),
        "{report}"
    );
    let text = std::fs::read_to_string(&samples).unwrap();
    let line: serde_json::Value = serde_json::from_str(text.lines().next().unwrap()).unwrap();
    let out = roblm()
        .args(["plan", "--json", "--model"])
        .arg(&model)
        .arg("--traj")
        .arg(line["file"].as_str().unwrap())
        .arg("--layouts")
        .arg(&layouts)
        .arg("--goal")
        .arg(line["goal"].as_str().unwrap())
        .args(extra)
        .output()
        .unwrap();
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["read_goal"], line["read_goal"], "{line}");
    assert_eq!(v["achieved"], line["planned"], "{line}");
    let reader = v["goal_reader"].as_str().unwrap_or_default();
    assert!(reader.ends_with("models/goal-reader"), "{v}");
    if line["path"]
        .as_str()
        .is_some_and(|p| p.starts_with("proposal"))
    {
        let selected = roblm::subgoal::parse_plan(
            line["selected"].as_str().unwrap(),
            &roblm::household::vocabulary(),
        )
        .unwrap();
        let selected: Vec<String> = selected.iter().map(|s| s.to_string()).collect();
        let subgoals: Vec<&str> = v["subgoals"]
            .as_array()
            .unwrap()
            .iter()
            .filter_map(|s| s.as_str())
            .collect();
        assert_eq!(subgoals, selected, "{line}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `--goal-reader` re-ranks the shipped model's candidates: the plan names the reader
/// and the plan reaches the goal it read; a missing encoder is a clear error (exit 2).
#[cfg(feature = "lm")]
#[test]
fn plan_with_the_goal_reader() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let model = root.join("models/gpt2-graph");
    let reader = root.join("models/goal-reader");
    let task = shared.join(
        "alfred/json_2.1.0/valid_seen/pick_clean_then_place_in_recep-AppleSliced-None-DiningTable-27",
    );
    let traj = std::fs::read_dir(&task)
        .unwrap()
        .next()
        .unwrap()
        .unwrap()
        .path()
        .join("traj_data.json");
    let plan = |encoder: &std::path::Path| {
        roblm()
            .args(["plan", "--json", "--model"])
            .arg(&model)
            .arg("--goal-reader")
            .arg(&reader)
            .arg("--sentence-encoder")
            .arg(encoder)
            .arg("--traj")
            .arg(&traj)
            .arg("--layouts")
            .arg(shared.join("alfred/layouts"))
            .args(["--goal", "Put a washed apple on the table."])
            .output()
            .unwrap()
    };
    let out = plan(std::path::Path::new("/nonexistent/encoder"));
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--sentence-encoder /nonexistent/encoder"),
        "{err}"
    );
    let encoder = root.join("target/sentence-encoder");
    if !encoder.join("model.safetensors").is_file() {
        assert!(
            std::env::var_os("CI").is_none(),
            "no sentence encoder under CI"
        );
        eprintln!("skipped: no sentence encoder (scripts/setup_sentence_encoder.sh)");
        return;
    }
    let out = plan(&encoder);
    common::assert_success(&out);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["achieved"], true, "{v}");
    let read = v["read_goal"].as_str().unwrap_or_default();
    assert!(
        read.contains("isClean(apple)") && read.contains("diningtable"),
        "{v}"
    );
}

/// `--goal-model`: the shipped scene model reads the goal in the hand-written kitchen and
/// the graph model writes the plan for it, which reaches the goal read; a goal model
/// that is not there, or no goal to plan for, is a clear error (exit 2).
#[cfg(feature = "lm")]
#[test]
fn plan_with_a_goal_model() {
    if shipped_encoder().is_none() {
        return;
    }
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let plan = |goal_model: &std::path::Path, extra: &[&str]| {
        let goal_model = goal_model.to_str().unwrap();
        let args = [&["--goal-model", goal_model][..], extra].concat();
        plan_the_washed_apple(&root.join("models/gpt2-graph"), &args)
    };
    let out = plan(&root.join("models/gpt2-scene"), &[]);
    common::assert_success(&out);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["achieved"], true, "{v}");
    let read = v["read_goal"].as_str().unwrap_or_default();
    assert!(read.contains("isClean(apple)"), "{v}");

    let out = plan(std::path::Path::new("/nonexistent/model"), &[]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--goal-model /nonexistent/model"), "{err}");
    let out = plan(
        &root.join("models/gpt2-scene"),
        &["--goal-model-goals", "0"],
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--goal-model-goals"));
}

/// A request whose object the scene lacks but that names something of it ("a vase on
/// the table" in a kitchen without vases): the goal model reads the goal from the
/// scene's types and the plan serves it, the refusal said; the graph model reading the
/// goal itself needs its target and refuses; a request naming nothing of the scene is
/// refused either way.
#[cfg(feature = "lm")]
#[test]
fn a_missing_object_leaves_the_goal_to_the_goal_model() {
    if shipped_encoder().is_none() {
        return;
    }
    let model = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("models/gpt2-graph");
    let plan = |goal: &str, extra: &[&str]| {
        plan_in_the_kitchen(&model, goal, &[&["--json"][..], extra].concat())
    };
    let out = plan("Put a washed vase on the table.", &[]);
    common::assert_success(&out);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["achieved"], true, "{v}");
    assert_eq!(v["context"], "", "{v}");
    assert_eq!(v["context_refusal"], "no vase in this scene", "{v}");
    let read = v["read_goal"].as_str().unwrap_or_default();
    assert!(read.contains("diningtable"), "{v}");

    let out = plan("Put a washed vase on the table.", &["--goal-model", "none"]);
    assert_eq!(out.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["achieved"], false, "{v}");
    assert_eq!(v["context_refusal"], "no vase in this scene", "{v}");
    assert!(String::from_utf8_lossy(&out.stderr).contains("no vase in this scene"));

    for extra in [&[][..], &["--goal-model", "none"][..]] {
        let out = plan("Dance with a vase.", extra);
        assert_eq!(out.status.code(), Some(1), "{extra:?}");
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(v["read_goal"], serde_json::Value::Null, "{v}");
    }
}

/// A model whose training a limit cut short plans, and the command warns that it is one.
#[cfg(feature = "lm")]
#[test]
fn a_model_cut_short_plans_with_a_warning() {
    if shipped_encoder().is_none() {
        return;
    }
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    // Its reader named by an absolute path, as a model kept elsewhere would name it.
    let dir = copy_of_the_graph_model(Some(&root.join("models/goal-reader")));
    let path = dir.path().join("training.json");
    let mut record: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    record["stopped_early"] = serde_json::Value::Bool(true);
    std::fs::write(&path, record.to_string()).unwrap();
    let out = plan_in_the_kitchen(dir.path(), "Put a washed apple on the table.", &[]);
    common::assert_success(&out);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("training stopped before the last epoch"),
        "{err}"
    );
}

/// A copy of `models/gpt2-graph` in a temporary folder, its `roblm.json` naming
/// `reader` as its goal reader (an absolute path), or naming none, and no goal model.
#[cfg(feature = "lm")]
fn copy_of_the_graph_model(reader: Option<&std::path::Path>) -> tempfile::TempDir {
    copy_of_the_graph_model_with(reader, None)
}

/// As [`copy_of_the_graph_model`], its `roblm.json` naming `goal_model` as its goal
/// model when given.
#[cfg(feature = "lm")]
fn copy_of_the_graph_model_with(
    reader: Option<&std::path::Path>,
    goal_model: Option<&std::path::Path>,
) -> tempfile::TempDir {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = tempfile::tempdir().unwrap();
    for file in std::fs::read_dir(root.join("models/gpt2-graph")).unwrap() {
        let file = file.unwrap().path();
        std::fs::copy(&file, dir.path().join(file.file_name().unwrap())).unwrap();
    }
    let path = dir.path().join("roblm.json");
    let mut card: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    for (field, named) in [("goal_reader", reader), ("goal_model", goal_model)] {
        match named {
            Some(r) => card[field] = serde_json::json!(r),
            None => {
                card.as_object_mut().unwrap().remove(field);
            }
        }
    }
    std::fs::write(&path, card.to_string()).unwrap();
    dir
}

/// The shipped models name `models/goal-reader` in their `roblm.json`: `roblm plan`
/// loads it unless `--goal-reader none`, the same reader as naming it on the command
/// line (it re-ranks the goal model's candidates, so the goal model's file names it);
/// its missing encoder, or a reader the file names that is not there, is a clear
/// error (exit 2) that names the file and the way out.
#[cfg(feature = "lm")]
#[test]
fn the_model_folder_names_its_goal_reader() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let plan = plan_the_washed_apple;
    let shipped = root.join("models/gpt2-graph");
    let no_encoder = ["--sentence-encoder", "/nonexistent/encoder"];
    let out = plan(&shipped, &no_encoder);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--sentence-encoder /nonexistent/encoder")
            && err.contains("models/gpt2-scene/roblm.json")
            && err.contains("`--goal-reader none`"),
        "{err}"
    );
    // Without the reader the encoder is not needed.
    let out = plan(
        &shipped,
        &[
            &["--goal-reader", "none", "--goal-model", "none"],
            &no_encoder[..],
        ]
        .concat(),
    );
    common::assert_success(&out);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["goal_reader"], serde_json::Value::Null, "{v}");
    // A model that names no reader plans without one, encoder or not.
    let bare = copy_of_the_graph_model(None);
    let out = plan(bare.path(), &no_encoder);
    common::assert_success(&out);
    let alone: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(alone["goal_reader"], serde_json::Value::Null, "{alone}");
    assert_eq!(alone["read_goal"], v["read_goal"]);

    if shipped_encoder().is_none() {
        return;
    }
    let missing = copy_of_the_graph_model(Some(std::path::Path::new("/nonexistent/reader")));
    let out = plan(missing.path(), &[]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("goal reader /nonexistent/reader (named by") && err.contains("roblm.json"),
        "{err}"
    );
    let out = plan(&shipped, &[]);
    common::assert_success(&out);
    let auto: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let named = root.join("models/goal-reader");
    let out = plan(&shipped, &["--goal-reader", named.to_str().unwrap()]);
    common::assert_success(&out);
    let explicit: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(auto["goal_reader"], explicit["goal_reader"], "{auto}");
    assert_eq!(auto["read_goal"], explicit["read_goal"]);
    assert_eq!(auto["subgoals"], explicit["subgoals"]);
    assert_eq!(auto["achieved"], true, "{auto}");
}

/// The shipped graph model names `models/gpt2-scene` as its goal model: `roblm plan`
/// has it read the goals unless `--goal-model none`, as naming it on the command line
/// does, and says so (`goal_model` in `--json`); a goal model the file names that is
/// not there is a clear error (exit 2) naming the file and the way out.
#[cfg(feature = "lm")]
#[test]
fn the_model_folder_names_its_goal_model() {
    if shipped_encoder().is_none() {
        return;
    }
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let shipped = root.join("models/gpt2-graph");
    let scene = root.join("models/gpt2-scene");
    let json = |out: std::process::Output| -> serde_json::Value {
        common::assert_success(&out);
        serde_json::from_slice(&out.stdout).unwrap()
    };
    let auto = json(plan_the_washed_apple(&shipped, &[]));
    let explicit = json(plan_the_washed_apple(
        &shipped,
        &["--goal-model", scene.to_str().unwrap()],
    ));
    let alone = json(plan_the_washed_apple(&shipped, &["--goal-model", "none"]));
    let named = auto["goal_model"].as_str().unwrap_or_default();
    assert!(named.ends_with("models/gpt2-scene"), "{auto}");
    assert_eq!(alone["goal_model"], serde_json::Value::Null, "{alone}");
    for field in ["read_goal", "subgoals", "goal_reader"] {
        assert_eq!(
            auto[field], explicit[field],
            "{field}: {auto} against {explicit}"
        );
    }
    assert_eq!(auto["achieved"], true, "{auto}");
    assert_eq!(alone["achieved"], true, "{alone}");
    // The proposals are the goal model's goals with the graph model's plans: their
    // scores are not the graph model's alone, and the text says who read the goals.
    let text = |extra: &[&str]| {
        let out = plan_in_the_kitchen(&shipped, "Put a washed apple on the table.", extra);
        common::assert_success(&out);
        String::from_utf8_lossy(&out.stdout).into_owned()
    };
    let scored = |t: &str| -> Vec<String> {
        t.lines()
            .filter(|l| l.starts_with("proposal "))
            .map(String::from)
            .collect()
    };
    let (auto_text, alone_text) = (text(&[]), text(&["--goal-model", "none"]));
    assert!(
        auto_text.contains("goals read by ") && auto_text.contains("models/gpt2-scene"),
        "{auto_text}"
    );
    assert!(!alone_text.contains("goals read by"), "{alone_text}");
    assert_ne!(scored(&auto_text), scored(&alone_text), "{auto_text}");

    let missing =
        copy_of_the_graph_model_with(None, Some(std::path::Path::new("/nonexistent/goal-model")));
    let out = plan_the_washed_apple(missing.path(), &[]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("roblm.json's goal_model /nonexistent/goal-model")
            && err.contains("`--goal-model none`"),
        "{err}"
    );
    let out = plan_the_washed_apple(missing.path(), &["--goal-model", "none"]);
    common::assert_success(&out);
}

/// Goals the scene cannot take as asked (the bowl is on the table already, with the
/// potato in it) refuse every candidate written for them for the same reason: one line
/// says so for each goal's run of candidates, and the request is not achieved (exit 1,
/// the reason on stderr).
#[cfg(feature = "lm")]
#[test]
fn candidates_refused_alike_share_one_line() {
    if shipped_encoder().is_none() {
        return;
    }
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let out = plan_in_the_kitchen(
        &root.join("models/gpt2-graph"),
        "Put the bowl on the table.",
        &[],
    );
    assert_eq!(out.status.code(), Some(1));
    let text = String::from_utf8_lossy(&out.stdout);
    let refusals: Vec<&str> = text.lines().filter(|l| l.contains(" failed: ")).collect();
    let proposals = text.lines().filter(|l| l.starts_with("proposal ")).count();
    assert!(!refusals.is_empty() && refusals.len() < proposals, "{text}");
    // The runs follow one another and cover every candidate.
    let mut next = 0;
    for line in &refusals {
        let run = format!("proposals {next}-");
        assert!(line.starts_with(&run), "{text}");
        let (range, why) = line.split_once(" failed: ").unwrap();
        assert!(
            why.starts_with("goal refused: ") && why.contains("already holds at the start"),
            "{text}"
        );
        next = range.rsplit('-').next().unwrap().parse::<usize>().unwrap() + 1;
    }
    assert_eq!(next, proposals, "{text}");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("not achieved: goal refused:"), "{err}");
}

/// `scripts/paper.sh --quick` runs every experiment of the paper on one trajectory per
/// split and writes the tables and figures.
#[cfg(feature = "lm")]
#[test]
fn the_paper_script_runs_every_experiment_quickly() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = std::env::temp_dir().join(format!("roblm-paper-quick-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = std::process::Command::new("bash")
        .arg(root.join("scripts/paper.sh"))
        .arg("--quick")
        .arg("--runs")
        .arg(dir.join("runs"))
        .arg("--out")
        .arg(dir.join("docs"))
        .env("ROBLM", env!("CARGO_BIN_EXE_roblm"))
        .env("ROBLM_SHARED", &shared)
        .output()
        .unwrap();
    common::assert_success(&out);
    let md = std::fs::read_to_string(dir.join("docs/results.md")).unwrap();
    for part in [
        "## valid_seen",
        "## train-held-out",
        "### Figure 5",
        "### Table 2",
        "### Table 3",
        "### Table 4",
        "### Figure 6",
        "fast-downward, whole task (oracle goal)",
        "sample top-k=10,top-p=0.92 temperature=1 samples=8 seed=0",
    ] {
        assert!(md.contains(part), "missing {part}:\n{md}");
    }
    for split in ["valid_seen", "train-held-out"] {
        for figure in ["fig5", "table3", "fig6"] {
            let svg = dir.join(format!("docs/{figure}-{split}.svg"));
            let text = std::fs::read_to_string(&svg).unwrap();
            assert!(text.starts_with("<svg"), "{}", svg.display());
        }
        // The first-instruction run says so in its report.
        let fig6: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(
                dir.join(format!("runs/{split}/fig6-2-first-instruction.json")),
            )
            .unwrap(),
        )
        .unwrap();
        assert_eq!(fig6["first_instruction"], true);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `lm train-goal-reader` refuses a time limit that is no duration before loading
/// anything (the folders named need not exist), with exit 2 and the flag named.
#[cfg(feature = "lm")]
#[test]
fn train_goal_reader_refuses_a_bad_time_limit_first() {
    for limit in ["-1", "NaN", "1e300"] {
        let out = roblm()
            .args([
                "lm",
                "train-goal-reader",
                "--encoder",
                "no-such-encoder",
                "--split",
                "no-such-split",
                "--out",
                "no-such-out",
                "--adapter-rank",
                "8",
            ])
            .arg(format!("--time-limit={limit}"))
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{limit}: {err}");
        assert!(err.contains("--time-limit"), "{limit}: {err}");
        assert!(!std::path::Path::new("no-such-out").exists());
    }
}

/// `lm::ModelFolder` gives a program the planner `roblm plan` runs by default: the
/// model re-ranked by the goal reader its folder names (other scores than the model
/// alone), in the context it records, so the two plan the same request alike.
#[cfg(feature = "lm")]
#[test]
fn the_library_plans_what_roblm_plan_plans() {
    use roblm::lm::{Gpt2Proposer, ModelFolder};
    use roblm::pipeline::{ContextMode, PlanRequest, Planner, SceneWorld};
    let Some(encoder) = shipped_encoder() else {
        return;
    };
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let shipped = root.join("models/gpt2-graph");
    let folder = ModelFolder::open(&shipped).unwrap();
    assert_eq!(folder.goal_reader(), Some(root.join("models/goal-reader")));
    assert_eq!(
        folder.goal_model(),
        Some(root.join("models/gpt2-scene").as_path())
    );
    assert_eq!(folder.context().mode, ContextMode::Graph);
    assert_eq!(folder.context().goal_mode, Some(ContextMode::Scene));
    let world = SceneWorld::from_json_file(root.join("domains/household/scenes/kitchen.json"))
        .unwrap()
        .with_context(folder.context());
    let request = PlanRequest::new("Put a washed apple on the table.");
    let plan = |proposer: Box<dyn roblm::SubgoalProposer>| {
        let solver = roblm::solver::NativeSolver::new(roblm::search::SearchConfig::default());
        Planner::from_boxes(proposer, Box::new(solver))
            .plan(&world, &request)
            .unwrap()
    };
    let options = ModelFolder::planning_options();
    let read = plan(folder.proposer(options.clone(), &encoder).unwrap());
    let alone = plan(Box::new(
        Gpt2Proposer::load(&shipped, options.clone()).unwrap(),
    ));
    let scores = |r: &roblm::pipeline::PlanReport| -> Vec<f64> {
        r.proposals.iter().map(|p| p.score).collect()
    };
    assert!(!read.proposals.is_empty() && read.proposals.len() <= 8);
    assert_ne!(
        scores(&read),
        scores(&alone),
        "the goal model and the reader rank"
    );

    let out = plan_the_washed_apple(&shipped, &[]);
    common::assert_success(&out);
    let cli: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let lib = read.to_json();
    for field in ["read_goal", "subgoals", "context", "cost", "path"] {
        assert_eq!(cli[field], lib[field], "{field}: {cli} against {lib}");
    }
    assert!(read.achieved());

    // A named reader needs its encoder: the error names the folder's roblm.json.
    let e = folder
        .proposer(options.clone(), "/nonexistent/encoder")
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.contains("gpt2-graph/roblm.json")
            && e.contains("goal model")
            && e.contains("gpt2-scene/roblm.json")
            && e.contains("goal reader"),
        "{e}"
    );
    // A folder that names none never opens one.
    let bare = copy_of_the_graph_model(None);
    let bare = ModelFolder::open(bare.path()).unwrap();
    assert_eq!(bare.goal_reader(), None);
    assert_eq!(bare.goal_model(), None);
    assert_eq!(bare.context().goal_mode, None);
    assert!(bare
        .proposer(options.clone(), "/nonexistent/encoder")
        .is_ok());
    // A goal model named but not there is an error at open, naming the file.
    let missing = copy_of_the_graph_model_with(None, Some(std::path::Path::new("/nonexistent/g")));
    let e = ModelFolder::open(missing.path()).unwrap_err().to_string();
    assert!(
        e.contains("roblm.json") && e.contains("goal model /nonexistent/g"),
        "{e}"
    );
    let e = ModelFolder::open("/nonexistent/model")
        .unwrap_err()
        .to_string();
    assert!(e.contains("/nonexistent/model"), "{e}");
}
