//! Regenerates the tables Graph2NL ships in the crate from the shared data folder, and
//! measures the target extraction:
//! - `src/scene/ai2thor_object_types.csv`: the knowledge table (compact form);
//! - `src/graph2nl/target_table.tsv`: everyday phrases -> types and the target priors,
//!   learned from the goal sentences of ALFRED `train` and their `pddl_params`;
//! - then prints the extraction's accuracy on `train` and `valid_seen` against
//!   `pddl_params.object_target` (the scene's types from the floor plan's
//!   `FloorPlan<N>-objects.json` and the trajectory's object poses).
//!
//! ```sh
//! cargo run --release --example graph2nl_tables -- ../shared
//! ```

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use roblm::graph2nl::target::{find_target_with, Example, TargetMatch, TargetTable};
use roblm::scene::Knowledge;
use serde::Deserialize;

#[derive(Deserialize)]
struct Traj {
    pddl_params: Params,
    scene: SceneInfo,
    turk_annotations: Annotations,
}

#[derive(Deserialize)]
struct Params {
    object_target: String,
    #[serde(default)]
    parent_target: String,
    #[serde(default)]
    mrecep_target: String,
    #[serde(default)]
    toggle_target: String,
}

#[derive(Deserialize)]
struct SceneInfo {
    floor_plan: String,
    #[serde(default)]
    object_poses: Vec<Pose>,
}

#[derive(Deserialize)]
struct Pose {
    #[serde(rename = "objectName")]
    object_name: String,
}

#[derive(Deserialize)]
struct Annotations {
    anns: Vec<Ann>,
}

#[derive(Deserialize)]
struct Ann {
    task_desc: String,
}

fn trajectories(split: &Path) -> Result<Vec<(PathBuf, Traj)>, String> {
    let mut files = Vec::new();
    let tasks = std::fs::read_dir(split).map_err(|e| format!("{}: {e}", split.display()))?;
    for task in tasks.flatten() {
        let Ok(trials) = std::fs::read_dir(task.path()) else {
            continue;
        };
        for trial in trials.flatten() {
            let f = trial.path().join("traj_data.json");
            if f.is_file() {
                files.push(f);
            }
        }
    }
    files.sort();
    files
        .into_iter()
        .map(|f| {
            let text = std::fs::read_to_string(&f).map_err(|e| format!("{}: {e}", f.display()))?;
            let t: Traj =
                serde_json::from_str(&text).map_err(|e| format!("{}: {e}", f.display()))?;
            Ok((f, t))
        })
        .collect()
}

fn examples(trajs: &[(PathBuf, Traj)]) -> Vec<Example> {
    let mut out = Vec::new();
    for (_, t) in trajs {
        let p = &t.pddl_params;
        let others: Vec<String> = [&p.parent_target, &p.mrecep_target, &p.toggle_target]
            .into_iter()
            .filter(|s| !s.is_empty())
            .cloned()
            .collect();
        for a in &t.turk_annotations.anns {
            out.push(Example {
                sentence: a.task_desc.clone(),
                object: p.object_target.clone(),
                others: others.clone(),
            });
        }
    }
    out
}

/// Accuracy of the extraction against `object_target`: (correct, absent, total).
fn accuracy(
    trajs: &[(PathBuf, Traj)],
    layouts: &Path,
    table: &TargetTable,
    knowledge: &Knowledge,
) -> Result<(usize, usize, usize), String> {
    let mut floor_types: BTreeMap<String, Vec<String>> = BTreeMap::new();
    let (mut correct, mut absent, mut total) = (0, 0, 0);
    for (_, t) in trajs {
        let plan = &t.scene.floor_plan;
        if !floor_types.contains_key(plan) {
            let f = layouts.join(format!("{plan}-objects.json"));
            let text = std::fs::read_to_string(&f).map_err(|e| format!("{}: {e}", f.display()))?;
            let types: Vec<String> =
                serde_json::from_str(&text).map_err(|e| format!("{}: {e}", f.display()))?;
            floor_types.insert(plan.clone(), types);
        }
        let mut present: Vec<String> = floor_types.get(plan).cloned().unwrap_or_default();
        for p in &t.scene.object_poses {
            let ty = p.object_name.split('_').next().unwrap_or_default();
            if !present.iter().any(|x| x.eq_ignore_ascii_case(ty)) {
                present.push(ty.to_owned());
            }
        }
        let present: Vec<&str> = present.iter().map(String::as_str).collect();
        for a in &t.turk_annotations.anns {
            total += 1;
            match find_target_with(&a.task_desc, &present, table, knowledge) {
                TargetMatch::Found { type_name, .. }
                    if type_name.eq_ignore_ascii_case(&t.pddl_params.object_target) =>
                {
                    correct += 1;
                }
                other => {
                    if matches!(other, TargetMatch::Absent { .. }) {
                        absent += 1;
                    }
                    if std::env::var_os("SHOW_MISSES").is_some() {
                        eprintln!(
                            "miss: {:?} want {} got {other:?}",
                            a.task_desc, t.pddl_params.object_target
                        );
                    }
                }
            }
        }
    }
    Ok((correct, absent, total))
}

fn run(shared: &Path) -> Result<(), String> {
    let crate_dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let knowledge = Knowledge::from_path(shared.join("knowledge/ai2thor_object_types.csv"))
        .map_err(|e| e.to_string())?;
    let out = crate_dir.join("src/scene/ai2thor_object_types.csv");
    std::fs::write(&out, knowledge.to_csv()).map_err(|e| format!("{}: {e}", out.display()))?;
    eprintln!("wrote {} ({} types)", out.display(), knowledge.len());

    let alfred = shared.join("alfred/json_2.1.0");
    let start = std::time::Instant::now();
    let train = trajectories(&alfred.join("train"))?;
    let valid = trajectories(&alfred.join("valid_seen"))?;
    eprintln!(
        "read {} train and {} valid_seen trajectories in {:.1} s",
        train.len(),
        valid.len(),
        start.elapsed().as_secs_f64()
    );
    let table = TargetTable::learn(&examples(&train), &knowledge, 5);
    let out = crate_dir.join("src/graph2nl/target_table.tsv");
    std::fs::write(&out, table.to_tsv()).map_err(|e| format!("{}: {e}", out.display()))?;
    eprintln!(
        "wrote {} ({} synonyms, {} priors)",
        out.display(),
        table.synonyms.len(),
        table.priors.len()
    );
    let layouts = shared.join("alfred/layouts");
    for (name, split) in [("train", &train), ("valid_seen", &valid)] {
        let (correct, absent, total) = accuracy(split, &layouts, &table, &knowledge)?;
        println!(
            "{name}: {correct}/{total} goal sentences = {:.1}% exact object_target ({absent} answered absent)",
            100.0 * correct as f64 / total.max(1) as f64
        );
    }
    Ok(())
}

fn main() -> ExitCode {
    let shared = std::env::args_os()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("../shared"));
    match run(&shared) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
