//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::path::PathBuf;

/// The `shared/` data folder: `$ROBLM_SHARED`, else `../shared` beside the crate.
///
/// Returns `None` (and prints why) when it is absent, so the test can skip. Under CI
/// (`CI` set) the folder must be present: a missing one fails the test instead.
pub fn shared_dir() -> Option<PathBuf> {
    let dir = std::env::var_os("ROBLM_SHARED")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared"));
    if dir.is_dir() {
        return Some(dir);
    }
    if std::env::var_os("CI").is_some() {
        panic!("shared data folder {} is missing under CI", dir.display());
    }
    eprintln!(
        "skipped: shared data folder {} is absent (set ROBLM_SHARED)",
        dir.display()
    );
    None
}

/// The sentence encoder folder `dir` (all-MiniLM-L6-v2, which
/// `bash scripts/setup_sentence_encoder.sh` unpacks into `target/sentence-encoder`) when
/// it holds the weights; `None` (and prints that the test is skipped) when not. Under CI
/// a missing encoder fails the test instead.
pub fn sentence_encoder(dir: PathBuf) -> Option<PathBuf> {
    if dir.join("model.safetensors").is_file() {
        return Some(dir);
    }
    assert!(
        std::env::var_os("CI").is_none(),
        "no sentence encoder in {} under CI (scripts/setup_sentence_encoder.sh)",
        dir.display()
    );
    eprintln!(
        "skipped: no sentence encoder in {} (run scripts/setup_sentence_encoder.sh)",
        dir.display()
    );
    None
}

/// Path of a file in `tests/data/`.
pub fn data(path: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(path)
}

/// Path of a file in `domains/`.
pub fn domain_file(path: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("domains")
        .join(path)
}

/// Asserts that a command exited with success, showing its stderr when it did not.
#[track_caller]
pub fn assert_success(out: &std::process::Output) {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}
