//! The sentence encoder against Hugging Face `transformers`, and the goal reader on it:
//! training, saving and loading, the shipped heads, and bad folders.
//!
//! The encoder (all-MiniLM-L6-v2, 23 MB) is not in the repository: the tests that need
//! it read it from `$ROBLM_SENTENCE_ENCODER`, else `target/sentence-encoder`
//! (`bash scripts/setup_sentence_encoder.sh`), and skip without it (fail under CI). A
//! tiny random BERT written by the tests covers the loader's checks and training
//! without it.

use std::path::{Path, PathBuf};
use std::process::Command;

use roblm::goal::Goal;
use roblm::lm::goal_reader::UNSEEN_LOG_PROB;
use roblm::lm::{train_goal_reader, EncoderGoalReader, GoalReaderOptions, SentenceEncoder};

use crate::common;

fn encoder_dir() -> Option<PathBuf> {
    let dir = std::env::var_os("ROBLM_SENTENCE_ENCODER")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target/sentence-encoder")
        });
    common::sentence_encoder(dir)
}

fn goal(text: &str) -> Goal {
    text.parse().unwrap()
}

/// Our embeddings are `transformers`' mean-pooled, normalised last layer, padding and all.
#[test]
fn embeddings_match_hugging_face_to_1e_5() {
    let Some(dir) = encoder_dir() else {
        return;
    };
    let Some(python) = crate::python_with_transformers() else {
        return;
    };
    let texts = [
        "Put a washed apple on the table.",
        "examine an alarm clock under the lamp",
        "x",
        "Place two salt shakers on black shelves next to the counter, then stop.",
    ];
    let script = r#"
import json, sys, torch
from transformers import AutoModel, AutoTokenizer
d, texts = sys.argv[1], json.loads(sys.argv[2])
tok = AutoTokenizer.from_pretrained(d); m = AutoModel.from_pretrained(d).eval()
b = tok(texts, padding=True, truncation=True, max_length=128, return_tensors="pt")
with torch.no_grad():
    h = m(**b).last_hidden_state
mask = b["attention_mask"].unsqueeze(-1).float()
e = torch.nn.functional.normalize((h * mask).sum(1) / mask.sum(1), dim=-1)
print(json.dumps(e.tolist()))
"#;
    let out = Command::new(&python)
        .args(["-c", script])
        .arg(&dir)
        .arg(serde_json::to_string(&texts).unwrap())
        .output()
        .unwrap();
    common::assert_success(&out);
    let theirs: Vec<Vec<f32>> = serde_json::from_slice(&out.stdout).unwrap();
    let encoder = SentenceEncoder::load(&dir).unwrap();
    let ours = encoder.embed(&texts).unwrap();
    assert_eq!(ours.size(), [4, encoder.dim() as i64]);
    for (i, row) in theirs.iter().enumerate() {
        let mine = Vec::<f32>::try_from(ours.get(i as i64)).unwrap();
        let diff = mine
            .iter()
            .zip(row)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0f32, f32::max);
        assert!(diff < 1e-5, "text {i}: max |diff| {diff}");
    }
    // One at a time gives what the padded batch gives.
    let alone = encoder.embed(&[texts[2]]).unwrap();
    let diff = (alone.get(0) - ours.get(2)).abs().max().double_value(&[]);
    assert!(diff < 1e-5, "alone vs batched: {diff}");
    assert_eq!(
        encoder.embed(&[]).unwrap().size(),
        [0, encoder.dim() as i64]
    );
}

fn examples() -> Vec<(String, Goal)> {
    let cool = goal("inReceptacle(apple,fridge) isCool(apple) !opened(*receptacle)");
    let hot = goal("inReceptacle(apple,countertop) isHot(apple) !opened(*receptacle)");
    let two = goal("inReceptacle(pillow,sofa) inReceptacle(pillow#2,sofa) !opened(*receptacle)");
    let mut out = Vec::new();
    for s in [
        "chill an apple in the fridge",
        "put a cold apple in the refrigerator",
        "cool the apple and leave it in the fridge",
    ] {
        out.push((s.to_string(), cool.clone()));
    }
    for s in [
        "heat an apple and put it on the counter",
        "microwave the apple, then set it on the countertop",
        "put a hot apple on the counter",
    ] {
        out.push((s.to_string(), hot.clone()));
    }
    for s in [
        "put two pillows on the sofa",
        "place a pair of pillows on the couch",
        "move both pillows to the sofa",
    ] {
        out.push((s.to_string(), two.clone()));
    }
    out
}

#[test]
fn a_trained_reader_prefers_what_its_examples_teach_and_round_trips() {
    let Some(dir) = encoder_dir() else {
        return;
    };
    let _rng = crate::TORCH_RNG.lock().unwrap_or_else(|e| e.into_inner());
    let mut stages = Vec::new();
    let reader = train_goal_reader(
        SentenceEncoder::load(&dir).unwrap(),
        &examples(),
        &GoalReaderOptions {
            steps: 150,
            ..GoalReaderOptions::default()
        },
        &mut |stage, done, total| stages.push((stage.to_string(), done, total)),
    )
    .unwrap();
    assert_eq!(
        stages.last().unwrap(),
        &("heads".to_string(), 7, 7),
        "{stages:?}"
    );
    assert!(stages
        .iter()
        .any(|(s, d, t)| s == "embed" && d == t && *t == 9));
    // 3 forms: a form head, and 2 + 2 + 2 role heads.
    assert_eq!(reader.heads(), 7);
    let cool = goal("inReceptacle(apple,fridge) isCool(apple) !opened(*receptacle)");
    let hot = goal("inReceptacle(apple,countertop) isHot(apple) !opened(*receptacle)");
    let wrong_place = goal("inReceptacle(apple,countertop) isCool(apple) !opened(*receptacle)");
    let unseen_form = goal("isSliced(apple)");
    let unseen_type = goal("inReceptacle(tomato,fridge) isCool(tomato) !opened(*receptacle)");
    let goals = [&cool, &hot, &wrong_place, &unseen_form, &unseen_type];
    let s = reader.score("refrigerate an apple", &goals).unwrap();
    assert!(s[0] > s[1] && s[0] > s[2], "{s:?}");
    assert!(s.iter().all(|x| *x <= 0.0), "{s:?}");
    assert_eq!(s[3], UNSEEN_LOG_PROB);
    assert!(s[4] <= UNSEEN_LOG_PROB + 1e-9, "{s:?}");
    let h = reader
        .score("warm the apple up and put it on the counter", &goals)
        .unwrap();
    assert!(h[1] > h[0], "{h:?}");
    // Saved and loaded, it scores exactly the same.
    let out = tempfile::tempdir().unwrap();
    reader.save(out.path()).unwrap();
    let back = EncoderGoalReader::load(out.path(), SentenceEncoder::load(&dir).unwrap()).unwrap();
    assert_eq!(back.score("refrigerate an apple", &goals).unwrap(), s);
    assert_eq!(back.training()["examples"], 9);
    assert!(train_goal_reader(
        SentenceEncoder::load(&dir).unwrap(),
        &[],
        &GoalReaderOptions::default(),
        &mut |_, _, _| {}
    )
    .is_err());
}

/// The shipped heads (`models/goal-reader`, trained on ALFRED `train`) read household
/// requests: the stated state and place beat their neighbours.
#[test]
fn the_shipped_reader_reads_household_requests() {
    let Some(dir) = encoder_dir() else {
        return;
    };
    let shipped = Path::new(env!("CARGO_MANIFEST_DIR")).join("models/goal-reader");
    let reader = EncoderGoalReader::load(&shipped, SentenceEncoder::load(&dir).unwrap()).unwrap();
    let cases = [
        (
            "Put a washed apple on the table.",
            "inReceptacle(apple,diningtable) isClean(apple) !opened(*receptacle)",
            vec![
                "inReceptacle(apple,diningtable) isHot(apple) !opened(*receptacle)",
                "inReceptacle(apple,diningtable) !opened(*receptacle)",
                "inReceptacle(tomato,diningtable) isClean(tomato) !opened(*receptacle)",
            ],
        ),
        (
            "Place two pillows on the sofa.",
            "inReceptacle(pillow,sofa) inReceptacle(pillow#2,sofa) !opened(*receptacle)",
            vec![
                "inReceptacle(pillow,sofa) !opened(*receptacle)",
                "inReceptacle(pillow,armchair) inReceptacle(pillow#2,armchair) !opened(*receptacle)",
            ],
        ),
        (
            "Look at the alarm clock under the desk lamp.",
            "holds(agent,alarmclock) isToggled(desklamp) objectAtLocation(desklamp,location) atLocation(agent,location)",
            vec![
                "holds(agent,alarmclock) isToggled(floorlamp) objectAtLocation(floorlamp,location) atLocation(agent,location)",
                "inReceptacle(alarmclock,desk) !opened(*receptacle)",
            ],
        ),
    ];
    for (request, right, others) in cases {
        let mut goals = vec![goal(right)];
        goals.extend(others.iter().map(|g| goal(g)));
        let refs: Vec<&Goal> = goals.iter().collect();
        let s = reader.score(request, &refs).unwrap();
        for (i, x) in s.iter().enumerate().skip(1) {
            assert!(
                s[0] > *x,
                "{request}: {right} {} <= {} {}",
                s[0],
                x,
                others[i - 1]
            );
        }
    }
}

#[test]
fn bad_reader_folders_are_errors_that_say_what() {
    let Some(dir) = encoder_dir() else {
        return;
    };
    let shipped = Path::new(env!("CARGO_MANIFEST_DIR")).join("models/goal-reader");
    let load = |d: &Path| EncoderGoalReader::load(d, SentenceEncoder::load(&dir).unwrap());
    let tmp = tempfile::tempdir().unwrap();
    let err = load(tmp.path()).err().unwrap().to_string();
    assert!(err.contains("goal-reader.json"), "{err}");
    let copy = |json: &str| {
        std::fs::write(tmp.path().join("goal-reader.json"), json).unwrap();
        std::fs::copy(
            shipped.join("heads.safetensors"),
            tmp.path().join("heads.safetensors"),
        )
        .unwrap();
    };
    let original = std::fs::read_to_string(shipped.join("goal-reader.json")).unwrap();
    copy(&original.replace("\"roblm-goal-reader\"", "\"something-else\""));
    let err = load(tmp.path()).err().unwrap().to_string();
    assert!(err.contains("format"), "{err}");
    copy(&original.replace("\"encoder_dim\": 384", "\"encoder_dim\": 768"));
    let err = load(tmp.path()).err().unwrap().to_string();
    assert!(err.contains("768") && err.contains("384"), "{err}");
    // A head with one label more than its tensors have.
    copy(&original.replacen("\"agent\"", "\"agent\", \"robot\"", 1));
    let err = load(tmp.path()).err().unwrap().to_string();
    assert!(
        err.contains("heads.safetensors") && err.contains("not"),
        "{err}"
    );
    copy("{");
    let err = load(tmp.path()).err().unwrap().to_string();
    assert!(err.contains("goal-reader.json"), "{err}");
    // The encoder's own folder, broken.
    let enc = tempfile::tempdir().unwrap();
    std::fs::write(enc.path().join("config.json"), r#"{"model_type": "gpt2"}"#).unwrap();
    let err = SentenceEncoder::load(enc.path()).err().unwrap().to_string();
    assert!(err.contains("only BERT"), "{err}");
}

/// A checkpoint's named tensors, as a test edits them before they are written.
type Tensors = Vec<(String, tch::Tensor)>;

/// A BERT folder of random weights with a word-level vocabulary: what the loader's
/// checks and the reader's training can be tested on without the real encoder.
fn tiny_bert(dir: &Path, edit: &dyn Fn(&mut Tensors)) {
    let words = [
        "[PAD]", "[UNK]", "[CLS]", "[SEP]", "put", "the", "an", "a", "apple", "in", "on", "fridge",
        "counter", "chill", "heat", "cold", "hot", "two", "pillows", "sofa",
    ];
    let (h, inner, layers) = (8i64, 16i64, 2usize);
    let config = serde_json::json!({
        "model_type": "bert", "hidden_act": "gelu", "hidden_size": h,
        "num_attention_heads": 2, "num_hidden_layers": layers, "intermediate_size": inner,
        "vocab_size": words.len(), "max_position_embeddings": 32, "type_vocab_size": 2,
        "layer_norm_eps": 1e-12
    });
    std::fs::write(dir.join("config.json"), config.to_string()).unwrap();
    let vocab: serde_json::Map<String, serde_json::Value> = words
        .iter()
        .enumerate()
        .map(|(i, w)| (w.to_string(), serde_json::json!(i)))
        .collect();
    let special = |id: usize, content: &str| {
        serde_json::json!({"id": id, "content": content, "single_word": false, "lstrip": false,
                           "rstrip": false, "normalized": false, "special": true})
    };
    let tokenizer = serde_json::json!({
        "version": "1.0", "truncation": null, "padding": null,
        "added_tokens": [special(0, "[PAD]"), special(1, "[UNK]"), special(2, "[CLS]"), special(3, "[SEP]")],
        "normalizer": {"type": "BertNormalizer", "clean_text": true, "handle_chinese_chars": true,
                       "strip_accents": null, "lowercase": true},
        "pre_tokenizer": {"type": "BertPreTokenizer"},
        "post_processor": {"type": "TemplateProcessing",
            "single": [{"SpecialToken": {"id": "[CLS]", "type_id": 0}}, {"Sequence": {"id": "A", "type_id": 0}},
                       {"SpecialToken": {"id": "[SEP]", "type_id": 0}}],
            "pair": [{"SpecialToken": {"id": "[CLS]", "type_id": 0}}, {"Sequence": {"id": "A", "type_id": 0}},
                     {"SpecialToken": {"id": "[SEP]", "type_id": 0}}, {"Sequence": {"id": "B", "type_id": 1}},
                     {"SpecialToken": {"id": "[SEP]", "type_id": 1}}],
            "special_tokens": {"[CLS]": {"id": "[CLS]", "ids": [2], "tokens": ["[CLS]"]},
                               "[SEP]": {"id": "[SEP]", "ids": [3], "tokens": ["[SEP]"]}}},
        "decoder": {"type": "WordPiece", "prefix": "##", "cleanup": true},
        "model": {"type": "WordPiece", "unk_token": "[UNK]", "continuing_subword_prefix": "##",
                  "max_input_chars_per_word": 100, "vocab": vocab}
    });
    std::fs::write(dir.join("tokenizer.json"), tokenizer.to_string()).unwrap();
    let r = |dims: &[i64]| tch::Tensor::randn(dims, (tch::Kind::Float, tch::Device::Cpu)) * 0.5;
    let mut t: Tensors = vec![
        (
            "embeddings.word_embeddings.weight".into(),
            r(&[words.len() as i64, h]),
        ),
        ("embeddings.position_embeddings.weight".into(), r(&[32, h])),
        ("embeddings.token_type_embeddings.weight".into(), r(&[2, h])),
        ("embeddings.LayerNorm.weight".into(), r(&[h]) + 1.0),
        ("embeddings.LayerNorm.bias".into(), r(&[h])),
    ];
    for l in 0..layers {
        let p = format!("encoder.layer.{l}");
        for (name, out, inp) in [
            ("attention.self.query", h, h),
            ("attention.self.key", h, h),
            ("attention.self.value", h, h),
            ("attention.output.dense", h, h),
            ("intermediate.dense", inner, h),
            ("output.dense", h, inner),
        ] {
            t.push((format!("{p}.{name}.weight"), r(&[out, inp])));
            t.push((format!("{p}.{name}.bias"), r(&[out])));
        }
        for name in ["attention.output.LayerNorm", "output.LayerNorm"] {
            t.push((format!("{p}.{name}.weight"), r(&[h]) + 1.0));
            t.push((format!("{p}.{name}.bias"), r(&[h])));
        }
    }
    edit(&mut t);
    tch::Tensor::write_safetensors(&t, dir.join("model.safetensors")).unwrap();
}

/// A reader trained on [`examples`] with no progress shown.
fn train_quietly(encoder: SentenceEncoder, options: GoalReaderOptions) -> EncoderGoalReader {
    train_goal_reader(encoder, &examples(), &options, &mut |_, _, _| {}).unwrap()
}

#[test]
fn a_tiny_random_bert_embeds_unit_vectors_and_trains_a_reader() {
    let _rng = crate::TORCH_RNG.lock().unwrap_or_else(|e| e.into_inner());
    tch::manual_seed(7);
    let dir = tempfile::tempdir().unwrap();
    tiny_bert(dir.path(), &|_| {});
    let encoder = SentenceEncoder::load(dir.path()).unwrap();
    assert_eq!(encoder.dim(), 8);
    let texts = ["put the apple in the fridge", "xyzzy", "Chill an APPLE."];
    let e = encoder.embed(&texts).unwrap();
    for i in 0..3 {
        let norm = e.get(i).norm().double_value(&[]);
        assert!((norm - 1.0).abs() < 1e-5, "row {i}: {norm}");
        let alone = encoder.embed(&[texts[i as usize]]).unwrap();
        let diff = (alone.get(0) - e.get(i)).abs().max().double_value(&[]);
        assert!(diff < 1e-5, "row {i} alone vs batched: {diff}");
    }
    // Training and a save/load round trip need nothing of the real encoder.
    let reader = train_quietly(
        encoder,
        GoalReaderOptions {
            steps: 50,
            ..GoalReaderOptions::default()
        },
    );
    let g = goal("inReceptacle(apple,fridge) isCool(apple) !opened(*receptacle)");
    let s = reader.score("chill the apple", &[&g]).unwrap();
    assert!(s[0] < 0.0 && s[0] > UNSEEN_LOG_PROB, "{s:?}");
    let out = tempfile::tempdir().unwrap();
    reader.save(out.path()).unwrap();
    let back =
        EncoderGoalReader::load(out.path(), SentenceEncoder::load(dir.path()).unwrap()).unwrap();
    assert_eq!(back.score("chill the apple", &[&g]).unwrap(), s);
}

/// Fine-tuning through adapters: the encoder's embedding moves, the heads learn what
/// the examples teach, and the adapters travel with the heads (the pretrained folder is
/// untouched); a reader folder whose adapters do not fit the encoder is refused.
#[test]
fn adapters_fine_tune_the_encoder_and_are_kept_with_the_heads() {
    let _rng = crate::TORCH_RNG.lock().unwrap_or_else(|e| e.into_inner());
    tch::manual_seed(11);
    let dir = tempfile::tempdir().unwrap();
    tiny_bert(dir.path(), &|_| {});
    let base = SentenceEncoder::load(dir.path()).unwrap();
    let text = "put the apple in the fridge";
    let before = base.embed(&[text]).unwrap();
    let mut stages = Vec::new();
    let reader = train_goal_reader(
        base,
        &examples(),
        &GoalReaderOptions {
            adapter_rank: 2,
            epochs: 40,
            batch_size: 4,
            adapter_learning_rate: 2e-2,
            ..GoalReaderOptions::default()
        },
        &mut |stage, done, total| stages.push((stage.to_string(), done, total)),
    )
    .unwrap();
    // 9 examples in batches of 4: 3 steps an epoch.
    assert_eq!(stages.last().unwrap(), &("tune".to_string(), 120, 120));
    assert_eq!(reader.training()["adapter_rank"], 2);
    let cool = goal("inReceptacle(apple,fridge) isCool(apple) !opened(*receptacle)");
    let hot = goal("inReceptacle(apple,countertop) isHot(apple) !opened(*receptacle)");
    let two = goal("inReceptacle(pillow,sofa) inReceptacle(pillow#2,sofa) !opened(*receptacle)");
    let goals = [&cool, &hot, &two];
    for (request, want) in [
        ("chill an apple in the fridge", 0),
        ("put a hot apple on the counter", 1),
        ("move both pillows to the sofa", 2),
    ] {
        let s = reader.score(request, &goals).unwrap();
        let best = (0..3).max_by(|&a, &b| s[a].total_cmp(&s[b])).unwrap();
        assert_eq!(best, want, "{request}: {s:?}");
    }
    let out = tempfile::tempdir().unwrap();
    reader.save(out.path()).unwrap();
    let json = std::fs::read_to_string(out.path().join("goal-reader.json")).unwrap();
    assert!(json.contains("\"adapter_rank\": 2"), "{json}");
    let back =
        EncoderGoalReader::load(out.path(), SentenceEncoder::load(dir.path()).unwrap()).unwrap();
    let s = reader.score(text, &goals).unwrap();
    assert_eq!(back.score(text, &goals).unwrap(), s);
    // The pretrained folder embeds as before; the reader's encoder does not.
    let again = SentenceEncoder::load(dir.path())
        .unwrap()
        .embed(&[text])
        .unwrap();
    assert_eq!(
        (&again - &before).abs().max().double_value(&[]),
        0.0,
        "the pretrained folder changed"
    );
    let heads_alone = train_quietly(
        SentenceEncoder::load(dir.path()).unwrap(),
        GoalReaderOptions {
            steps: 1,
            ..GoalReaderOptions::default()
        },
    );
    assert!(heads_alone.training().get("adapter_rank").is_none());
    // A time limit bounds fine-tuning: none left, no step taken, and the record says so.
    let stopped = train_quietly(
        SentenceEncoder::load(dir.path()).unwrap(),
        GoalReaderOptions {
            adapter_rank: 2,
            time_limit: Some(std::time::Duration::ZERO),
            ..GoalReaderOptions::default()
        },
    );
    assert_eq!(stopped.training()["steps"], 0);
    assert_eq!(stopped.training()["stopped_at_time_limit"], true);
    // Adapters for a 2-layer encoder do not fit a 1-layer one: the missing layer's
    // tensors are refused by name, not ignored.
    let one = tempfile::tempdir().unwrap();
    tiny_bert(one.path(), &|t| {
        t.retain(|(n, _)| !n.starts_with("encoder.layer.1."))
    });
    let cfg = std::fs::read_to_string(one.path().join("config.json")).unwrap();
    std::fs::write(
        one.path().join("config.json"),
        cfg.replace("\"num_hidden_layers\":2", "\"num_hidden_layers\":1"),
    )
    .unwrap();
    let load_error = |encoder: &Path| {
        EncoderGoalReader::load(out.path(), SentenceEncoder::load(encoder).unwrap())
            .err()
            .unwrap()
            .to_string()
    };
    let err = load_error(one.path());
    assert!(
        err.contains("heads.safetensors") && err.contains("encoder.layer.1."),
        "{err}"
    );
    // An adapter rank of 0 in the json with adapters in the file: also refused.
    std::fs::write(
        out.path().join("goal-reader.json"),
        json.replace("\"adapter_rank\": 2", "\"adapter_rank\": 0"),
    )
    .unwrap();
    let err = load_error(dir.path());
    assert!(err.contains("adapter"), "{err}");
}

#[test]
fn broken_encoder_folders_name_the_file_and_the_tensor() {
    let _rng = crate::TORCH_RNG.lock().unwrap_or_else(|e| e.into_inner());
    let err = |edit: &dyn Fn(&mut Tensors)| -> String {
        let dir = tempfile::tempdir().unwrap();
        tiny_bert(dir.path(), edit);
        SentenceEncoder::load(dir.path()).err().unwrap().to_string()
    };
    let e = err(&|t| t.retain(|(n, _)| n != "encoder.layer.1.output.dense.bias"));
    assert!(
        e.contains("model.safetensors")
            && e.contains("no tensor `encoder.layer.1.output.dense.bias`"),
        "{e}"
    );
    let e = err(&|t| {
        t.iter_mut()
            .find(|(n, _)| n == "encoder.layer.0.attention.self.key.weight")
            .unwrap()
            .1 = tch::Tensor::zeros([8, 4], (tch::Kind::Float, tch::Device::Cpu))
    });
    assert!(
        e.contains("attention.self.key.weight") && e.contains("config says"),
        "{e}"
    );
    let e = err(&|t| {
        let _ = t[0].1.get(0).get(0).fill_(f64::NAN);
    });
    assert!(e.contains("NaN"), "{e}");
    // Config and tokenizer problems: each file rewritten, the load's error read.
    let dir = tempfile::tempdir().unwrap();
    tiny_bert(dir.path(), &|_| {});
    let config = std::fs::read_to_string(dir.path().join("config.json")).unwrap();
    let with = |file: &str, text: &str| -> String {
        std::fs::write(dir.path().join(file), text).unwrap();
        SentenceEncoder::load(dir.path()).err().unwrap().to_string()
    };
    let e = with(
        "config.json",
        &config.replace("\"num_attention_heads\":2", "\"num_attention_heads\":3"),
    );
    assert!(e.contains("does not divide"), "{e}");
    let e = with("config.json", &config.replace("\"hidden_size\":8,", ""));
    assert!(e.contains("hidden_size"), "{e}");
    std::fs::write(dir.path().join("config.json"), &config).unwrap();
    let e = with("tokenizer.json", "{");
    assert!(e.contains("tokenizer.json"), "{e}");
    tiny_bert(dir.path(), &|_| {});
    std::fs::remove_file(dir.path().join("model.safetensors")).unwrap();
    let e = SentenceEncoder::load(dir.path()).err().unwrap().to_string();
    assert!(
        e.contains("model.safetensors") && e.contains("no such file"),
        "{e}"
    );
}
