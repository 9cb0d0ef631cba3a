//! What the benches share: where `../shared` is.

use std::path::PathBuf;

/// The shared data folder (`$ROBLM_SHARED` or `../shared`), or `None` with a skip message.
pub fn shared() -> Option<PathBuf> {
    let dir = std::env::var_os("ROBLM_SHARED")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared"));
    if dir.is_dir() {
        Some(dir)
    } else {
        eprintln!("skipped: {} is absent (set ROBLM_SHARED)", dir.display());
        None
    }
}
