//! Regenerates the tables Graph2NL ships in the crate from the shared data folder, and
//! measures the target extraction:
//! - `src/scene/ai2thor_object_types.csv`: the knowledge table (compact form);
//! - `src/graph2nl/target_table.tsv`: everyday phrases -> types and the target priors,
//!   learned from the goal sentences of ALFRED `train` and their `pddl_params`;
//! - then prints the extraction's accuracy on `train` and `valid_seen` against
//!   `pddl_params.object_target` (the scene's types from the floor plan's
//!   `FloorPlan<N>-objects.json` and the trajectory's object poses);
//! - and times the contexts of every `train` trajectory (its object poses plus the
//!   floor plan's receptacles).
//!
//! ```sh
//! cargo run --release --example graph2nl_tables -- ../shared
//! ```

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use nalgebra::Point3;
use roblm::graph2nl::describe::{scene_context, DescribeOptions, Describer, Form};
use roblm::graph2nl::target::{find_target_with, Example, TargetMatch, TargetTable};
use roblm::scene::{Agent, GraphOptions, Knowledge, NodeKind, Scene, SceneGraph, SceneNode};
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
    init_action: InitAction,
}

#[derive(Deserialize)]
struct InitAction {
    x: f64,
    y: f64,
    z: f64,
    rotation: f64,
}

#[derive(Deserialize)]
struct Pose {
    #[serde(rename = "objectName")]
    object_name: String,
    position: Xyz,
}

#[derive(Deserialize)]
struct Xyz {
    x: f64,
    y: f64,
    z: f64,
}

/// A trajectory's scene: its object poses and the floor plan's receptacles (from the
/// ids of `FloorPlan<N>-openable.json`), for timing the contexts.
fn scene_of(t: &Traj, openable: &[String]) -> Scene {
    let mut nodes: Vec<SceneNode> = Vec::new();
    for id in openable {
        let parts: Vec<&str> = id.split('|').collect();
        let xyz: Vec<f64> = parts
            .iter()
            .skip(1)
            .take(3)
            .filter_map(|v| v.parse().ok())
            .collect();
        if xyz.len() == 3 {
            nodes.push(SceneNode {
                name: id.clone(),
                type_name: parts.get(4).unwrap_or(&parts[0]).to_string(),
                kind: Some(NodeKind::Receptacle),
                position: Point3::new(xyz[0], xyz[1], xyz[2]),
                parent: None,
                state: Default::default(),
            });
        }
    }
    for (i, p) in t.scene.object_poses.iter().enumerate() {
        nodes.push(SceneNode {
            name: format!("{}#{i}", p.object_name),
            type_name: p
                .object_name
                .split('_')
                .next()
                .unwrap_or_default()
                .to_owned(),
            kind: Some(NodeKind::Object),
            position: Point3::new(p.position.x, p.position.y, p.position.z),
            parent: None,
            state: Default::default(),
        });
    }
    let a = &t.scene.init_action;
    Scene {
        room: "Room".into(),
        agent: Agent {
            position: Point3::new(a.x, a.y, a.z),
            yaw: a.rotation,
            place: None,
        },
        nodes,
        navigation: None,
    }
}

/// Builds every trajectory's graph and writes its graph (object target, condensed),
/// full and scene contexts; prints the time taken.
fn time_contexts(trajs: &[(PathBuf, Traj)], layouts: &Path) -> Result<(), String> {
    let mut openable: BTreeMap<String, Vec<String>> = BTreeMap::new();
    for (_, t) in trajs {
        let plan = &t.scene.floor_plan;
        if !openable.contains_key(plan) {
            let f = layouts.join(format!("{plan}-openable.json"));
            let text = std::fs::read_to_string(&f).map_err(|e| format!("{}: {e}", f.display()))?;
            let map: BTreeMap<String, serde_json::Value> =
                serde_json::from_str(&text).map_err(|e| format!("{}: {e}", f.display()))?;
            openable.insert(plan.clone(), map.into_keys().collect());
        }
    }
    let scenes: Vec<(Scene, &str)> = trajs
        .iter()
        .map(|(_, t)| {
            let ids = openable
                .get(&t.scene.floor_plan)
                .map(Vec::as_slice)
                .unwrap_or(&[]);
            (scene_of(t, ids), t.pddl_params.object_target.as_str())
        })
        .collect();
    let start = std::time::Instant::now();
    let options = DescribeOptions {
        form: Form::Condensed,
        ..DescribeOptions::default()
    };
    let mut describer = Describer::new();
    let (mut bytes, mut nodes) = (0usize, 0usize);
    for (scene, target) in &scenes {
        let g = SceneGraph::build(scene, Knowledge::builtin(), &GraphOptions::default());
        let mut out = String::new();
        describer.describe_target_into(&g, target, &options, &mut out);
        describer.full_into(&g, Form::Condensed, &mut out);
        out.push_str(&scene_context(&g));
        bytes += out.len();
        nodes += scene.nodes.len();
    }
    println!(
        "contexts (graph for the object target, full, scene) of {} train trajectories ({:.0} nodes on average, {} bytes of text): {:.2} s",
        scenes.len(),
        nodes as f64 / scenes.len().max(1) as f64,
        bytes,
        start.elapsed().as_secs_f64()
    );
    Ok(())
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
    time_contexts(&train, &layouts)?;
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
