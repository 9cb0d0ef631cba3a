//! Regenerates the tables Graph2NL ships in the crate from the shared data folder:
//! `src/scene/ai2thor_object_types.csv` (the knowledge table, compact form).
//!
//! ```sh
//! cargo run --release --example graph2nl_tables -- ../shared
//! ```

use std::path::PathBuf;
use std::process::ExitCode;

use roblm::scene::Knowledge;

fn main() -> ExitCode {
    let shared = std::env::args_os()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("../shared"));
    let crate_dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let knowledge = match Knowledge::from_path(shared.join("knowledge/ai2thor_object_types.csv")) {
        Ok(k) => k,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let out = crate_dir.join("src/scene/ai2thor_object_types.csv");
    if let Err(e) = std::fs::write(&out, knowledge.to_csv()) {
        eprintln!("error: {}: {e}", out.display());
        return ExitCode::from(2);
    }
    eprintln!("wrote {} ({} types)", out.display(), knowledge.len());
    ExitCode::SUCCESS
}
