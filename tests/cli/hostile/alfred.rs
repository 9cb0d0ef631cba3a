//! Case 10: `alfred convert` refuses a trajectory that states no possible task or has
//! coordinates no room has, naming the field, instead of writing a goal nothing
//! reaches or an object named `..._00inf_...`.

use std::path::{Path, PathBuf};

use crate::hostile::support::{secs, Sandbox};

/// A valid_seen pick-and-place trajectory with `change` applied, inside a split folder
/// of the sandbox (the floor-plan map comes from `train` beside it, here absent, and
/// the split itself).
fn variant(
    s: &Sandbox,
    shared: &Path,
    name: &str,
    change: impl Fn(&mut serde_json::Value),
) -> PathBuf {
    let split = shared.join("alfred/json_2.1.0/valid_seen");
    let mut tasks: Vec<PathBuf> = std::fs::read_dir(&split)
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .filter(|p| {
            p.file_name()
                .is_some_and(|n| n.to_string_lossy().starts_with("pick_and_place_simple"))
        })
        .collect();
    tasks.sort();
    let trial = std::fs::read_dir(&tasks[0])
        .unwrap()
        .flatten()
        .next()
        .unwrap()
        .path();
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(trial.join("traj_data.json")).unwrap())
            .unwrap();
    change(&mut v);
    let dir = s.path("valid_seen").join(name).join("trial_1");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("traj_data.json");
    std::fs::write(&file, v.to_string()).unwrap();
    file
}

/// An edit of a trajectory's JSON.
type Change = fn(&mut serde_json::Value);

fn convert(s: &Sandbox, shared: &Path, file: &Path) -> crate::hostile::support::Run {
    let layouts = shared.join("alfred/layouts").display().to_string();
    s.run(
        &[
            "alfred",
            "convert",
            &file.display().to_string(),
            "--layouts",
            &layouts,
            "--out",
            "problem.pddl",
        ],
        secs(120),
    )
}

#[test]
fn case_10_convert_refuses_trajectories_without_a_possible_task() {
    let Some(shared) = crate::common::shared_dir() else {
        return;
    };
    let s = Sandbox::new();
    let ok = variant(&s, &shared, "ok", |_| {});
    convert(&s, &shared, &ok).assert_code(0);
    assert!(s.path("problem.pddl").is_file());
    let cases: [(&str, Change, &str); 5] = [
        (
            "unknown",
            |v| v["pddl_params"]["object_target"] = "Unicorn".into(),
            "pddl_params.object_target",
        ),
        (
            "empty",
            |v| v["pddl_params"]["object_target"] = "".into(),
            "pddl_params.object_target`: is empty",
        ),
        (
            "no_objects",
            |v| v["scene"]["object_poses"] = serde_json::json!([]),
            "scene.object_poses",
        ),
        (
            "far_object",
            |v| v["scene"]["object_poses"][0]["position"]["x"] = 1e308.into(),
            "scene.object_poses[0].position.x`: 1e308 is not a coordinate",
        ),
        (
            "far_agent",
            |v| v["scene"]["init_action"]["x"] = 1e300.into(),
            "scene.init_action.x`: 1e300 is not a coordinate",
        ),
    ];
    for (name, change, field) in cases {
        let file = variant(&s, &shared, name, change);
        convert(&s, &shared, &file)
            .assert_code(2)
            .assert_stderr(&[&format!("{name}/trial_1/traj_data.json"), field]);
        // The earlier problem.pddl is gone too: a failed conversion leaves no answer.
        assert!(!s.path("problem.pddl").exists(), "{name}");
    }
    s.assert_clean(&["valid_seen"]);
}
