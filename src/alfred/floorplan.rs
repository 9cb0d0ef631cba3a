//! The per-floor-plan map of fixed things: receptacles and static objects (lamps) with
//! their ids, positions and interaction poses, and "support points" (where objects were
//! found in each receptacle) used to place objects by geometry.
//!
//! The layouts alone are incomplete (`-openable.json` lacks stove burners, some sink
//! basins, toilets, lamps...), so a [`FloorPlanIndex`] also gathers what the expert
//! plans of a floor plan's trajectories saw: every receptacle and static object id in
//! their `planner_action`s, the location the agent stood at when using it, and the
//! positions of objects picked up from each receptacle. [`FloorPlanIndex::map_for`]
//! builds the map for one trajectory from every trajectory *except* that one, so a
//! sample's own plan never leaks into its scene.

use std::collections::{BTreeMap, HashSet};
use std::path::{Path, PathBuf};

use super::dataset::Trajectory;
use super::ids::{GridPose, ObjectId};
use super::layout::Layout;
use super::types::TypeTable;

/// Two observations within this distance (metres, per axis) are the same thing.
const SAME_POSITION: f64 = 0.03;

/// A fixed receptacle or static object of the map.
#[derive(Debug, Clone, PartialEq)]
pub struct MapEntry {
    /// The AI2-THOR id (`Sink|+00.00|+00.89|-01.44|SinkBasin`); synthesised from the type
    /// and position when only coordinates were seen.
    pub id: String,
    /// The type (`SinkBasin`).
    pub type_name: String,
    /// Position in metres (x, y, z).
    pub position: [f64; 3],
    /// The pose the agent takes to use it.
    pub pose: GridPose,
    /// Whether the pose comes from the layout's `-openable.json` (else from plans).
    pub from_layout: bool,
}

/// Where an object was found inside a receptacle: the object's position and the index
/// of the receptacle in [`FloorPlanMap::receptacles`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Support {
    /// The object's position in metres.
    pub position: [f64; 3],
    /// The receptacle's index.
    pub receptacle: usize,
}

/// The fixed things of one floor plan, as seen by one trajectory.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FloorPlanMap {
    /// `FloorPlan205`.
    pub floor_plan: String,
    /// Fixed receptacles, sorted by id.
    pub receptacles: Vec<MapEntry>,
    /// Static non-receptacle objects (desk and floor lamps), sorted by id.
    pub statics: Vec<MapEntry>,
    /// Support points of the receptacles.
    pub supports: Vec<Support>,
}

/// What one trajectory's plan saw.
#[derive(Debug, Clone, Default)]
struct Sighting {
    receptacles: Vec<(String, String, [f64; 3], Option<GridPose>)>,
    statics: Vec<(String, String, [f64; 3], Option<GridPose>)>,
    /// (object position, receptacle type, receptacle position)
    supports: Vec<([f64; 3], String, [f64; 3])>,
}

/// All trajectories of one floor plan, ready to build per-trajectory maps.
#[derive(Debug, Clone)]
pub struct FloorPlanIndex {
    layout: Layout,
    types: TypeTable,
    sightings: Vec<(PathBuf, Sighting)>,
}

fn same(a: [f64; 3], b: [f64; 3]) -> bool {
    a.iter()
        .zip(b.iter())
        .all(|(x, y)| (x - y).abs() <= SAME_POSITION)
}

impl FloorPlanIndex {
    /// An index over a layout and the trajectories of its floor plan (others are skipped).
    pub fn new<'a>(
        layout: Layout,
        trajectories: impl IntoIterator<Item = (&'a Path, &'a Trajectory)>,
        types: &TypeTable,
    ) -> Self {
        let mut sightings = Vec::new();
        for (file, t) in trajectories {
            if t.scene.floor_plan != layout.floor_plan {
                continue;
            }
            sightings.push((file.to_path_buf(), sight(t, types)));
        }
        FloorPlanIndex {
            layout,
            types: types.clone(),
            sightings,
        }
    }

    /// The layout.
    pub fn layout(&self) -> &Layout {
        &self.layout
    }

    /// How many trajectories the index holds.
    pub fn len(&self) -> usize {
        self.sightings.len()
    }

    /// True when it holds none.
    pub fn is_empty(&self) -> bool {
        self.sightings.is_empty()
    }

    /// The map for the trajectory in `file`: the layout's receptacles plus what every
    /// other trajectory's plan saw.
    pub fn map_for(&self, file: &Path) -> FloorPlanMap {
        let types = &self.types;
        let mut receptacles: Vec<Builder> = Vec::new();
        for (id, pose) in &self.layout.openable {
            let Some(parsed) = ObjectId::parse(id) else {
                log::debug!("{}: skipping malformed id {id}", self.layout.floor_plan);
                continue;
            };
            if types.is_movable(&parsed.type_name) {
                continue;
            }
            let type_name = types.canonical(&parsed.type_name);
            receptacles.push(Builder::new(
                id.clone(),
                type_name,
                parsed.position,
                true,
                *pose,
            ));
        }
        let mut statics: Vec<Builder> = Vec::new();
        let mut supports = Vec::new();
        for (other, s) in &self.sightings {
            if other == file {
                continue;
            }
            for (id, ty, pos, pose) in &s.receptacles {
                merge(&mut receptacles, id, ty, *pos, *pose);
            }
            for (id, ty, pos, pose) in &s.statics {
                merge(&mut statics, id, ty, *pos, *pose);
            }
            supports.extend(s.supports.iter().cloned());
        }
        let finish = |list: Vec<Builder>| -> Vec<MapEntry> {
            let mut out: Vec<MapEntry> = list
                .into_iter()
                .filter_map(|b| b.finish(&self.layout))
                .collect();
            out.sort_by(|a, b| a.id.cmp(&b.id));
            out
        };
        let receptacles = finish(receptacles);
        let statics = finish(statics);
        let supports = supports
            .into_iter()
            .filter_map(|(obj, ty, pos)| {
                receptacles
                    .iter()
                    .position(|r| r.type_name == ty && same(r.position, pos))
                    .map(|receptacle| Support {
                        position: obj,
                        receptacle,
                    })
            })
            .collect();
        FloorPlanMap {
            floor_plan: self.layout.floor_plan.clone(),
            receptacles,
            statics,
            supports,
        }
    }
}

/// A map entry being assembled from several observations.
#[derive(Debug)]
struct Builder {
    id: String,
    synthetic_id: bool,
    type_name: String,
    position: [f64; 3],
    layout_pose: Option<GridPose>,
    poses: BTreeMap<GridPose, u32>,
}

impl Builder {
    fn new(
        id: String,
        type_name: String,
        position: [f64; 3],
        from_layout: bool,
        pose: GridPose,
    ) -> Self {
        let mut b = Builder {
            id,
            synthetic_id: false,
            type_name,
            position,
            layout_pose: None,
            poses: BTreeMap::new(),
        };
        if from_layout {
            b.layout_pose = Some(pose);
        } else {
            b.poses.insert(pose, 1);
        }
        b
    }

    fn finish(self, layout: &Layout) -> Option<MapEntry> {
        let (pose, from_layout) = match self.layout_pose {
            Some(p) => (p, true),
            None => {
                // The most frequent pose, ties to the smallest.
                let best = self
                    .poses
                    .iter()
                    .max_by(|a, b| a.1.cmp(b.1).then(b.0.cmp(a.0)))
                    .map(|(p, _)| *p);
                match best {
                    Some(p) => (p, false),
                    None => (facing_pose(layout, self.position)?, false),
                }
            }
        };
        Some(MapEntry {
            id: self.id,
            type_name: self.type_name,
            position: self.position,
            pose,
            from_layout,
        })
    }
}

/// A pose on the nearest reachable cell, turned towards `target` (horizon 30).
pub(crate) fn facing_pose(layout: &Layout, target: [f64; 3]) -> Option<GridPose> {
    let want = GridPose::from_metres(target[0], target[2], 0.0, 30.0);
    let (x, z) = layout.grid.snap((want.x, want.z))?;
    let (dx, dz) = (target[0] - x as f64 * 0.25, target[2] - z as f64 * 0.25);
    // AI2-THOR yaw: 0 faces +z, 90 faces +x.
    let yaw = dx.atan2(dz).to_degrees();
    Some(GridPose::from_metres(
        x as f64 * 0.25,
        z as f64 * 0.25,
        yaw.rem_euclid(360.0),
        30.0,
    ))
}

fn merge(
    list: &mut Vec<Builder>,
    id: &str,
    type_name: &str,
    position: [f64; 3],
    pose: Option<GridPose>,
) {
    let synthetic = id.is_empty();
    if let Some(b) = list
        .iter_mut()
        .find(|b| b.type_name == type_name && same(b.position, position))
    {
        if b.synthetic_id && !synthetic {
            b.id = id.to_string();
            b.synthetic_id = false;
        }
        if let Some(p) = pose {
            *b.poses.entry(p).or_insert(0) += 1;
        }
        return;
    }
    let mut b = Builder {
        id: if synthetic {
            ObjectId::format(type_name, position)
        } else {
            id.to_string()
        },
        synthetic_id: synthetic,
        type_name: type_name.to_string(),
        position,
        layout_pose: None,
        poses: BTreeMap::new(),
    };
    if let Some(p) = pose {
        b.poses.insert(p, 1);
    }
    list.push(b);
}

/// What a trajectory's expert plan shows of the fixed world.
fn sight(t: &Trajectory, types: &TypeTable) -> Sighting {
    let mut s = Sighting::default();
    let mut at: Option<GridPose> = None;
    let mut moved: HashSet<String> = HashSet::new();
    let fixed = |s: &mut Sighting, id: &str, pose: Option<GridPose>| {
        if let Some(p) = ObjectId::parse(id) {
            if !types.is_movable(&p.type_name) {
                let ty = types.canonical(&p.type_name);
                if types.is_receptacle(&ty) {
                    s.receptacles.push((id.to_string(), ty, p.position, pose));
                } else {
                    s.statics.push((id.to_string(), ty, p.position, pose));
                }
            }
        }
    };
    for step in t.expert_steps() {
        let pa = &step.planner_action;
        match pa.action.as_str() {
            "GotoLocation" => {
                at = pa.location.as_deref().and_then(GridPose::parse);
            }
            "PickupObject" => {
                if let (Some(obj), Some(rec)) = (
                    pa.object_id.as_deref(),
                    pa.coordinate_receptacle_object_id.as_ref(),
                ) {
                    let ty = types.canonical(rec.type_name());
                    if let Some(rpos) = rec.position() {
                        if !types.is_movable(&ty) {
                            s.receptacles.push((String::new(), ty.clone(), rpos, at));
                            let obj_pos = pa
                                .coordinate_object_id
                                .as_ref()
                                .and_then(|c| c.position())
                                .or_else(|| ObjectId::parse(obj).map(|o| o.position));
                            let base = obj.split('|').take(4).collect::<Vec<_>>().join("|");
                            if let (Some(p), false) = (obj_pos, moved.contains(&base)) {
                                s.supports.push((p, ty, rpos));
                            }
                        }
                    }
                }
                if let Some(obj) = pa.object_id.as_deref() {
                    moved.insert(obj.split('|').take(4).collect::<Vec<_>>().join("|"));
                }
            }
            "PutObject" => {
                if let Some(r) = pa.receptacle_object_id.as_deref() {
                    fixed(&mut s, r, at);
                }
            }
            "HeatObject" | "CoolObject" | "CleanObject" | "ToggleObject" => {
                if let Some(o) = pa.object_id.as_deref() {
                    fixed(&mut s, o, at);
                }
            }
            _ => {}
        }
    }
    s
}
