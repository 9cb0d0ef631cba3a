//! Case 12, the language model's part (feature `lm`): NaN weights are refused and a
//! prompt that is cut says so.

use crate::hostile::support::{secs, test_data, Sandbox};

/// A copy of the tiny test model with one weight set to NaN.
fn nan_model(s: &Sandbox) -> String {
    let dir = s.path("nan-model");
    std::fs::create_dir(&dir).unwrap();
    for f in ["config.json", "tokenizer.json", "model.safetensors"] {
        std::fs::copy(format!("{}/{f}", test_data("lm/tiny-gpt2")), dir.join(f)).unwrap();
    }
    let path = dir.join("model.safetensors");
    let mut bytes = std::fs::read(&path).unwrap();
    let n = u64::from_le_bytes(bytes[..8].try_into().unwrap()) as usize;
    let header: serde_json::Value = serde_json::from_slice(&bytes[8..8 + n]).unwrap();
    let (name, info) = header
        .as_object()
        .unwrap()
        .iter()
        .find(|(k, v)| *k != "__metadata__" && v["dtype"] == "F32")
        .unwrap();
    let at = 8 + n + info["data_offsets"][0].as_u64().unwrap() as usize;
    bytes[at..at + 4].copy_from_slice(&f32::NAN.to_le_bytes());
    std::fs::write(&path, bytes).unwrap();
    name.clone()
}

#[test]
fn case_12_nan_weights_are_refused_naming_the_tensor() {
    let s = Sandbox::new();
    let tensor = nan_model(&s);
    s.run(
        &[
            "lm",
            "generate",
            "--model",
            "nan-model",
            "--prompt",
            "put a mug",
        ],
        secs(120),
    )
    .assert_code(2)
    .assert_stderr(&["nan-model/model.safetensors", &tensor, "NaN"]);
    s.assert_clean(&["nan-model"]);
}

#[test]
fn case_12_a_cut_prompt_is_reported() {
    let model = crate::common::domain_file("../models/gpt2-none")
        .display()
        .to_string();
    if !std::path::Path::new(&model).is_dir() {
        eprintln!("skipped: no models/gpt2-none");
        return;
    }
    let s = Sandbox::new();
    let context = vec!["closer below left sink"; 200].join(" ");
    let prompt = format!("put a mug in the sink <SEP> {context}");
    s.run(
        &[
            "lm",
            "generate",
            "--model",
            &model,
            "--prompt",
            &prompt,
            "--max-new-tokens",
            "2",
        ],
        secs(120),
    )
    .assert_code(0)
    .assert_stderr(&["the prompt was cut to"]);
    s.assert_clean(&[]);
}
