//! The `roblm lm` and `roblm train` commands.

mod common;

use std::process::Command;

fn roblm() -> Command {
    Command::new(env!("CARGO_BIN_EXE_roblm"))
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
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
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
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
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
    let grammar = roblm::subgoal::PlanGrammar::new(["mug", "coffeemachine", "fridge"]);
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
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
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
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let bad = roblm()
        .args(["train", "--split"])
        .arg(common::data("lm/alfred_mini"))
        .arg("--out")
        .arg(&out_dir)
        .args(["--context", "graph"])
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(3));
    let bad = roblm()
        .args(["train", "--split", "/nonexistent", "--out"])
        .arg(&out_dir)
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
    std::fs::remove_dir_all(&out_dir).unwrap();
}
