//! The ALFRED `json_2.1.0` files as typed values: trajectories, their expert plans and
//! the language samples drawn from them.
//!
//! A [`Trajectory`] is one `traj_data.json`; unknown fields (the official release's
//! `images`, `plan.low_actions`...) are ignored, missing or malformed ones are an
//! [`Error::Json`] naming the file and the field path. [`Trajectory::samples`] gives one
//! [`Sample`] per human annotation; a step with an empty argument or an unknown action
//! makes the trajectory's samples a [`SampleIssue`] (reported and counted, never a panic).

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::Error;
use crate::household::HouseholdAction;
use crate::subgoal::Subgoal;

/// The seven ALFRED task types.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TaskType {
    /// Hold an object and stand by a toggled lamp.
    LookAtObjInLight,
    /// Put an object into a receptacle.
    PickAndPlaceSimple,
    /// Put two different objects into the same receptacle.
    PickTwoObjAndPlace,
    /// Put an object into a movable receptacle and that into a receptacle.
    PickAndPlaceWithMovableRecep,
    /// Clean an object, then put it into a receptacle.
    PickCleanThenPlaceInRecep,
    /// Cool an object, then put it into a receptacle.
    PickCoolThenPlaceInRecep,
    /// Heat an object, then put it into a receptacle.
    PickHeatThenPlaceInRecep,
}

impl TaskType {
    /// All seven, in a fixed order.
    pub const ALL: [TaskType; 7] = [
        TaskType::LookAtObjInLight,
        TaskType::PickAndPlaceSimple,
        TaskType::PickTwoObjAndPlace,
        TaskType::PickAndPlaceWithMovableRecep,
        TaskType::PickCleanThenPlaceInRecep,
        TaskType::PickCoolThenPlaceInRecep,
        TaskType::PickHeatThenPlaceInRecep,
    ];

    /// The name as ALFRED writes it (`pick_and_place_simple`).
    pub fn as_str(&self) -> &'static str {
        match self {
            TaskType::LookAtObjInLight => "look_at_obj_in_light",
            TaskType::PickAndPlaceSimple => "pick_and_place_simple",
            TaskType::PickTwoObjAndPlace => "pick_two_obj_and_place",
            TaskType::PickAndPlaceWithMovableRecep => "pick_and_place_with_movable_recep",
            TaskType::PickCleanThenPlaceInRecep => "pick_clean_then_place_in_recep",
            TaskType::PickCoolThenPlaceInRecep => "pick_cool_then_place_in_recep",
            TaskType::PickHeatThenPlaceInRecep => "pick_heat_then_place_in_recep",
        }
    }
}

impl std::fmt::Display for TaskType {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// `pddl_params`: the task's type arguments (AI2-THOR type names; empty when unused).
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct PddlParams {
    /// The object to move (`Apple`).
    #[serde(default)]
    pub object_target: String,
    /// The receptacle to put it in (`CounterTop`).
    #[serde(default)]
    pub parent_target: String,
    /// The toggleable to switch on (`DeskLamp`).
    #[serde(default)]
    pub toggle_target: String,
    /// The movable receptacle (`Plate`).
    #[serde(default)]
    pub mrecep_target: String,
    /// Whether the placed object must be sliced.
    #[serde(default)]
    pub object_sliced: bool,
}

/// A step's `discrete_action`: the high-level action with lower-case type arguments.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct DiscreteAction {
    /// `GotoLocation`, `PickupObject`, ..., `NoOp`.
    pub action: String,
    /// Lower-case type arguments.
    #[serde(default)]
    pub args: Vec<String>,
}

impl DiscreteAction {
    /// The typed subgoal: an unknown action, a wrong number of arguments or an empty
    /// argument is an error (`NoOp` is an unknown action here).
    pub fn to_subgoal(&self) -> Result<Subgoal, Error> {
        let action = HouseholdAction::from_name(&self.action)
            .ok_or_else(|| Error::UnknownAction(self.action.clone()))?;
        if self.args.len() != action.arity() {
            return Err(Error::WrongArity {
                action: action.to_string(),
                expected: action.arity(),
                found: self.args.len(),
            });
        }
        if self.args.iter().any(|a| a.trim().is_empty()) {
            return Err(Error::Subgoal(format!(
                "empty argument in {}({})",
                action,
                self.args
                    .iter()
                    .map(|a| format!("'{a}'"))
                    .collect::<Vec<_>>()
                    .join(",")
            )));
        }
        let args: Vec<&str> = self.args.iter().map(|a| a.trim()).collect();
        Ok(Subgoal::new(action, &args))
    }
}

/// `coordinateObjectId` / `coordinateReceptacleObjectId`: a type and its position as
/// `[x, x, z, z, y, y]` in 0.25 m units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CoordinateId(pub String, pub Vec<f64>);

impl CoordinateId {
    /// The AI2-THOR type.
    pub fn type_name(&self) -> &str {
        &self.0
    }

    /// The position (x, y, z) in metres, when the coordinates are complete.
    pub fn position(&self) -> Option<[f64; 3]> {
        let c = &self.1;
        if c.len() < 6 {
            return None;
        }
        Some([
            (c[0] + c[1]) / 8.0,
            (c[4] + c[5]) / 8.0,
            (c[2] + c[3]) / 8.0,
        ])
    }
}

/// A step's `planner_action`: the grounded ids the expert planner used.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct PlannerAction {
    /// The planner's action name.
    pub action: String,
    /// The object (for Heat, Cool and Clean: the appliance).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub object_id: Option<String>,
    /// The receptacle of a `PutObject`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub receptacle_object_id: Option<String>,
    /// `loc|x|z|rotation|horizon` of a `GotoLocation`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub location: Option<String>,
    /// The object's type and position.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub coordinate_object_id: Option<CoordinateId>,
    /// The receptacle's type and position (for pickups: where the object was).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub coordinate_receptacle_object_id: Option<CoordinateId>,
    /// The object cleaned by a `CleanObject`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub clean_object_id: Option<String>,
}

/// One step of `plan.high_pddl`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HighPddl {
    /// The high-level action.
    pub discrete_action: DiscreteAction,
    /// The step's index.
    #[serde(default)]
    pub high_idx: usize,
    /// The grounded planner action.
    pub planner_action: PlannerAction,
}

/// `plan`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlanData {
    /// The expert high-level plan.
    pub high_pddl: Vec<HighPddl>,
}

/// A position or rotation `{x, y, z}`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Vec3 {
    /// x
    pub x: f64,
    /// y (up)
    pub y: f64,
    /// z
    pub z: f64,
}

/// One entry of `scene.object_poses`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct ObjectPose {
    /// `Watch_6926efef`: the type, an underscore and a hash.
    pub object_name: String,
    /// Position in metres.
    pub position: Vec3,
    /// Rotation in degrees.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rotation: Option<Vec3>,
}

impl ObjectPose {
    /// The type part of the name (`Watch`), as spelled in the file.
    pub fn type_name(&self) -> &str {
        self.object_name
            .split('_')
            .next()
            .unwrap_or(&self.object_name)
    }
}

/// One entry of `scene.object_toggles`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct ObjectToggle {
    /// Whether objects of the type start switched on.
    pub is_on: bool,
    /// The type.
    pub object_type: String,
}

/// `scene.init_action`: where the agent starts.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct InitAction {
    /// x in metres.
    pub x: f64,
    /// y in metres (camera height).
    #[serde(default)]
    pub y: f64,
    /// z in metres.
    pub z: f64,
    /// Heading in degrees.
    pub rotation: f64,
    /// Camera pitch in degrees.
    pub horizon: f64,
}

/// `scene`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SceneData {
    /// `FloorPlan205`.
    pub floor_plan: String,
    /// 205.
    pub scene_num: u32,
    /// The agent's start.
    pub init_action: InitAction,
    /// The movable objects (a name at several positions is several instances).
    pub object_poses: Vec<ObjectPose>,
    /// Initial on/off state per type.
    #[serde(default)]
    pub object_toggles: Vec<ObjectToggle>,
    /// Whether receptacles start dirty and empty.
    #[serde(default)]
    pub dirty_and_empty: bool,
}

/// One human annotation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Annotation {
    /// The goal sentence.
    pub task_desc: String,
    /// One sentence per high-level step.
    #[serde(default)]
    pub high_descs: Vec<String>,
}

/// `turk_annotations`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct TurkAnnotations {
    /// The annotations.
    #[serde(default)]
    pub anns: Vec<Annotation>,
}

/// One `traj_data.json`.
///
/// ALFRED's test splits carry no answer: their files hold only `scene`, `task_id` and
/// `turk_annotations`, so the task type, its parameters and the expert plan are
/// optional. Planning needs none of them; they train models and score results.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Trajectory {
    /// The task id.
    #[serde(default)]
    pub task_id: String,
    /// The task type (absent in unlabelled splits).
    #[serde(default)]
    pub task_type: Option<TaskType>,
    /// The task's type arguments (absent in unlabelled splits).
    #[serde(default)]
    pub pddl_params: Option<PddlParams>,
    /// The expert plan (absent in unlabelled splits).
    #[serde(default)]
    pub plan: Option<PlanData>,
    /// The scene.
    pub scene: SceneData,
    /// The human annotations.
    #[serde(default)]
    pub turk_annotations: TurkAnnotations,
}

/// A trajectory's task as the dataset labels it: what its requests ask for, known only
/// to score a planner's result (or to train a model), never to plan.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct DatasetTask {
    /// The task type.
    pub task_type: TaskType,
    /// Its type arguments.
    pub params: PddlParams,
}

/// One (goal sentence, expert plan) pair: a trajectory seen through one annotation.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    /// The trajectory file.
    pub file: PathBuf,
    /// The annotation's index in the file.
    pub annotation: usize,
    /// The goal sentence.
    pub goal: String,
    /// The human step sentences.
    pub step_descs: Vec<String>,
    /// The expert subgoals, without the trailing `NoOp`.
    pub subgoals: Vec<Subgoal>,
    /// The task type.
    pub task_type: TaskType,
    /// The task's type arguments.
    pub params: PddlParams,
}

/// A trajectory whose expert plan cannot be used, with the reason.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SampleIssue {
    /// The trajectory file.
    pub file: PathBuf,
    /// The step's index.
    pub step: usize,
    /// What is wrong (`empty argument in CoolObject('')`).
    pub reason: String,
}

impl std::fmt::Display for SampleIssue {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{}: step {}: {}",
            self.file.display(),
            self.step,
            self.reason
        )
    }
}

/// The largest coordinate taken, in metres: a scene's ([`crate::scene::MAX_COORDINATE`]).
pub const MAX_COORDINATE: f64 = crate::scene::MAX_COORDINATE;

impl Trajectory {
    /// Parses a `traj_data.json` text; `file` names it in errors. Coordinates must be
    /// finite and within [`MAX_COORDINATE`] metres (a pose at 1e308 would become an
    /// object named `..._00inf_...`), angles finite.
    pub fn from_json(text: &str, file: &Path) -> Result<Self, Error> {
        let de = &mut serde_json::Deserializer::from_str(text);
        let t: Trajectory = serde_path_to_error::deserialize(de).map_err(|e| {
            let field = e.path().to_string();
            Error::Json {
                file: file.to_path_buf(),
                field,
                message: e.into_inner().to_string(),
            }
        })?;
        t.check_numbers(file)?;
        Ok(t)
    }

    fn check_numbers(&self, file: &Path) -> Result<(), Error> {
        let bad = |field: String, v: f64, what: &str| Error::Json {
            file: file.to_path_buf(),
            field,
            // 1e308, not its 309 digits.
            message: if v.abs() >= 1e6 {
                format!("{v:e} is not {what}")
            } else {
                format!("{v} is not {what}")
            },
        };
        let coordinate = |field: String, v: f64| {
            if v.is_finite() && v.abs() <= MAX_COORDINATE {
                Ok(())
            } else {
                Err(bad(
                    field,
                    v,
                    &format!("a coordinate within ±{MAX_COORDINATE} m"),
                ))
            }
        };
        let angle = |field: String, v: f64| {
            if v.is_finite() && v.abs() <= 1e6 {
                Ok(())
            } else {
                Err(bad(field, v, "an angle in degrees"))
            }
        };
        let a = &self.scene.init_action;
        for (axis, v) in [("x", a.x), ("y", a.y), ("z", a.z)] {
            coordinate(format!("scene.init_action.{axis}"), v)?;
        }
        angle("scene.init_action.rotation".into(), a.rotation)?;
        angle("scene.init_action.horizon".into(), a.horizon)?;
        for (i, pose) in self.scene.object_poses.iter().enumerate() {
            let p = &pose.position;
            for (axis, v) in [("x", p.x), ("y", p.y), ("z", p.z)] {
                coordinate(format!("scene.object_poses[{i}].position.{axis}"), v)?;
            }
            if let Some(r) = &pose.rotation {
                for (axis, v) in [("x", r.x), ("y", r.y), ("z", r.z)] {
                    angle(format!("scene.object_poses[{i}].rotation.{axis}"), v)?;
                }
            }
        }
        for (i, step) in self.expert_steps().iter().enumerate() {
            let pa = &step.planner_action;
            for (name, c) in [
                ("coordinateObjectId", &pa.coordinate_object_id),
                (
                    "coordinateReceptacleObjectId",
                    &pa.coordinate_receptacle_object_id,
                ),
            ] {
                for (j, v) in c.iter().flat_map(|c| c.1.iter().enumerate()) {
                    // Grid units of 0.25 m.
                    coordinate(
                        format!("plan.high_pddl[{i}].planner_action.{name}[1][{j}]"),
                        v * 0.25,
                    )?;
                }
            }
        }
        Ok(())
    }

    /// Reads and parses a `traj_data.json`.
    pub fn load(path: &Path) -> Result<Self, Error> {
        let text =
            crate::input::read_text(path, crate::input::MAX_INPUT_BYTES).map_err(|source| {
                Error::Io {
                    path: path.to_path_buf(),
                    source,
                }
            })?;
        Self::from_json(&text, path)
    }

    /// The labelled task, when the file has one (`task_type` and `pddl_params`).
    pub fn dataset_task(&self) -> Option<DatasetTask> {
        Some(DatasetTask {
            task_type: self.task_type?,
            params: self.pddl_params.clone()?,
        })
    }

    /// The expert plan's steps (none in an unlabelled file).
    pub fn expert_steps(&self) -> &[HighPddl] {
        self.plan.as_ref().map_or(&[], |p| p.high_pddl.as_slice())
    }

    /// The goal sentences of the annotations, trimmed (empty ones left out).
    pub fn goal_sentences(&self) -> Vec<String> {
        self.requests().into_iter().map(|(goal, _)| goal).collect()
    }

    /// The annotations' goal sentences with their first step instruction (trimmed;
    /// `None` when the annotation has none), in the order of
    /// [`goal_sentences`](Self::goal_sentences).
    pub fn requests(&self) -> Vec<(String, Option<String>)> {
        self.turk_annotations
            .anns
            .iter()
            .map(|a| {
                let first = a
                    .high_descs
                    .first()
                    .map(|s| s.trim().to_string())
                    .filter(|s| !s.is_empty());
                (a.task_desc.trim().to_string(), first)
            })
            .filter(|(g, _)| !g.is_empty())
            .collect()
    }

    /// The expert plan as subgoals, without a trailing `NoOp`. `file` names the
    /// trajectory in the issue; an unlabelled file is an issue too.
    pub fn expert_subgoals(&self, file: &Path) -> Result<Vec<Subgoal>, SampleIssue> {
        let Some(plan) = &self.plan else {
            return Err(SampleIssue {
                file: file.to_path_buf(),
                step: 0,
                reason: "no expert plan (an unlabelled trajectory)".into(),
            });
        };
        let steps = &plan.high_pddl;
        let mut out = Vec::with_capacity(steps.len());
        for (i, step) in steps.iter().enumerate() {
            let da = &step.discrete_action;
            if da.action == "NoOp" {
                if i + 1 == steps.len() {
                    break;
                }
                return Err(SampleIssue {
                    file: file.to_path_buf(),
                    step: i,
                    reason: "NoOp before the last step".into(),
                });
            }
            let subgoal = da.to_subgoal().map_err(|e| SampleIssue {
                file: file.to_path_buf(),
                step: i,
                reason: match e {
                    Error::Subgoal(m) => m,
                    other => other.to_string(),
                },
            })?;
            out.push(subgoal);
        }
        Ok(out)
    }

    /// One sample per annotation, or the reason the expert plan is unusable (or absent).
    pub fn samples(&self, file: &Path) -> Result<Vec<Sample>, SampleIssue> {
        let subgoals = self.expert_subgoals(file)?;
        let Some(task) = self.dataset_task() else {
            return Err(SampleIssue {
                file: file.to_path_buf(),
                step: 0,
                reason: "no task_type or pddl_params (an unlabelled trajectory)".into(),
            });
        };
        Ok(self
            .turk_annotations
            .anns
            .iter()
            .enumerate()
            .map(|(i, a)| Sample {
                file: file.to_path_buf(),
                annotation: i,
                goal: a.task_desc.trim().to_string(),
                step_descs: a.high_descs.iter().map(|s| s.trim().to_string()).collect(),
                subgoals: subgoals.clone(),
                task_type: task.task_type,
                params: task.params.clone(),
            })
            .collect())
    }
}

/// Whether a trajectory is in the stable 5% of a labelled split that training holds out
/// for validation (and evaluation can use as unseen data): a hash of its trial folder's
/// name (`trial_T2019...`, which says nothing of the task).
pub fn is_held_out(file: &Path) -> bool {
    let trial = file
        .parent()
        .and_then(|p| p.file_name())
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in trial.bytes() {
        h ^= b as u64;
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h % 20 == 0
}

/// The `traj_data.json` files of a split folder, sorted by path: ALFRED's labelled
/// layout `<split>/<task>/<trial>/traj_data.json` and its test splits' layout
/// `<split>/<trial>/traj_data.json`. `scene` keeps only task folders ending in
/// `-<scene>` (ALFRED names the labelled splits' folders so), which lets a caller read
/// one floor plan's labelled files without parsing the rest; it finds no file of the
/// test layout.
pub fn trajectory_files(split: &Path, scene: Option<u32>) -> Result<Vec<PathBuf>, Error> {
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| Error::Io { path, source }
    };
    let mut out = Vec::new();
    let suffix = scene.map(|s| format!("-{s}"));
    for task in std::fs::read_dir(split).map_err(io(split))? {
        let task = task.map_err(io(split))?.path();
        if !task.is_dir() {
            continue;
        }
        let own = task.join("traj_data.json");
        if own.is_file() {
            if suffix.is_none() {
                out.push(own);
            }
            continue;
        }
        if let Some(suffix) = &suffix {
            let name = task.file_name().and_then(|n| n.to_str()).unwrap_or("");
            if !name.ends_with(suffix.as_str()) {
                continue;
            }
        }
        for trial in std::fs::read_dir(&task).map_err(io(&task))? {
            let file = trial.map_err(io(&task))?.path().join("traj_data.json");
            if file.is_file() {
                out.push(file);
            }
        }
    }
    out.sort();
    Ok(out)
}

/// A split read from disk: the trajectories that parsed and the errors of those that did not.
#[derive(Debug, Default)]
pub struct Split {
    /// Parsed trajectories with their files, sorted by path.
    pub trajectories: Vec<(PathBuf, Trajectory)>,
    /// Files that failed to parse.
    pub errors: Vec<Error>,
}

impl Split {
    /// Reads every trajectory of a split folder (see [`trajectory_files`]).
    pub fn load(split: &Path, scene: Option<u32>) -> Result<Self, Error> {
        let mut out = Split::default();
        for file in trajectory_files(split, scene)? {
            match Trajectory::load(&file) {
                Ok(t) => out.trajectories.push((file, t)),
                Err(e) => {
                    log::warn!("{e}");
                    out.errors.push(e)
                }
            }
        }
        Ok(out)
    }

    /// All samples of the split, with the issues of unusable trajectories.
    pub fn samples(&self) -> (Vec<Sample>, Vec<SampleIssue>) {
        let mut samples = Vec::new();
        let mut issues = Vec::new();
        for (file, t) in &self.trajectories {
            match t.samples(file) {
                Ok(s) => samples.extend(s),
                Err(i) => issues.push(i),
            }
        }
        (samples, issues)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MINI: &str = r#"{
      "task_id": "t1", "task_type": "pick_and_place_simple", "images": [1, 2],
      "pddl_params": {"object_target": "Apple", "parent_target": "Fridge",
                      "toggle_target": "", "mrecep_target": "", "object_sliced": false},
      "plan": {"low_actions": [], "high_pddl": [
        {"discrete_action": {"action": "GotoLocation", "args": ["countertop"]}, "high_idx": 0,
         "planner_action": {"action": "GotoLocation", "location": "loc|1|2|3|45"}},
        {"discrete_action": {"action": "PickupObject", "args": ["apple"]}, "high_idx": 1,
         "planner_action": {"action": "PickupObject", "objectId": "Apple|+00.25|+00.90|+00.50",
           "coordinateReceptacleObjectId": ["CounterTop", [1.0, 1.0, 2.0, 2.0, 3.6, 3.6]]}},
        {"discrete_action": {"action": "NoOp", "args": []}, "high_idx": 2,
         "planner_action": {"action": "End", "value": 1}}]},
      "scene": {"floor_plan": "FloorPlan1", "scene_num": 1,
        "init_action": {"action": "TeleportFull", "x": 0.5, "y": 0.9, "z": 0.25, "rotation": 90, "horizon": 30},
        "object_poses": [{"objectName": "Apple_1a2b", "position": {"x": 0.25, "y": 0.9, "z": 0.5},
                          "rotation": {"x": 0, "y": 0, "z": 0}}],
        "object_toggles": [], "dirty_and_empty": false, "random_seed": 7},
      "turk_annotations": {"anns": [{"task_desc": "Chill an apple.", "high_descs": ["a", "b"]},
                                    {"task_desc": " Cool the apple. ", "high_descs": ["c", "d"]}]}
    }"#;

    #[test]
    fn reads_a_trajectory_and_ignores_extra_fields() {
        let t = Trajectory::from_json(MINI, Path::new("mini.json")).unwrap();
        assert_eq!(t.task_type, Some(TaskType::PickAndPlaceSimple));
        let c = t.expert_steps()[1]
            .planner_action
            .coordinate_receptacle_object_id
            .clone()
            .unwrap();
        assert_eq!(c.type_name(), "CounterTop");
        assert_eq!(c.position(), Some([0.25, 0.9, 0.5]));
        let samples = t.samples(Path::new("mini.json")).unwrap();
        assert_eq!(samples.len(), 2);
        assert_eq!(samples[1].goal, "Cool the apple.");
        assert_eq!(samples[0].subgoals.len(), 2, "the NoOp is dropped");
        assert_eq!(samples[0].subgoals[1].to_string(), "PickupObject(apple)");
    }

    #[test]
    fn missing_field_names_file_and_field() {
        let text = MINI.replace("\"scene_num\": 1,", "");
        let e = Trajectory::from_json(&text, Path::new("x/traj_data.json")).unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains("x/traj_data.json"), "{msg}");
        assert!(msg.contains("scene"), "{msg}");
        assert!(msg.contains("scene_num"), "{msg}");
    }

    #[test]
    fn wrong_type_names_the_path() {
        let text = MINI.replace("\"x\": 0.5", "\"x\": \"west\"");
        let e = Trajectory::from_json(&text, Path::new("f.json")).unwrap_err();
        assert!(e.to_string().contains("scene.init_action.x"), "{e}");
    }

    #[test]
    fn empty_argument_is_an_issue_not_a_panic() {
        let text = MINI.replace("[\"apple\"]", "[\"\"]");
        let t = Trajectory::from_json(&text, Path::new("f.json")).unwrap();
        let issue = t.samples(Path::new("f.json")).unwrap_err();
        assert_eq!(issue.step, 1);
        assert!(issue.reason.contains("empty argument"), "{issue}");
    }

    #[test]
    fn an_unlabelled_trajectory_loads_and_has_no_samples() {
        let text = r#"{"task_id": "t9", "scene": {"floor_plan": "FloorPlan1", "scene_num": 1,
            "init_action": {"x": 0.5, "z": 0.25, "rotation": 90, "horizon": 30},
            "object_poses": []},
          "turk_annotations": {"anns": [{"task_desc": "Chill an apple.", "high_descs": []}]}}"#;
        let t = Trajectory::from_json(text, Path::new("test/trial_1/traj_data.json")).unwrap();
        assert!(t.dataset_task().is_none());
        assert!(t.expert_steps().is_empty());
        assert_eq!(t.goal_sentences(), ["Chill an apple."]);
        let issue = t.samples(Path::new("f.json")).unwrap_err();
        assert!(issue.reason.contains("unlabelled"), "{issue}");
    }

    #[test]
    fn unknown_action_is_an_issue() {
        let text = MINI.replace("\"PickupObject\", \"args\"", "\"Juggle\", \"args\"");
        let t = Trajectory::from_json(&text, Path::new("f.json")).unwrap();
        let issue = t.samples(Path::new("f.json")).unwrap_err();
        assert!(issue.reason.contains("Juggle"), "{issue}");
    }
}
