//! A trajectory's initial world rebuilt from its scene and its floor-plan map: instances
//! with positions, placement by geometry, interaction locations, grid distances; written
//! as a PDDL problem for the household domain and as a [`Scene`] for Graph2NL.
//!
//! Fixed receptacles and static objects come from the [`FloorPlanMap`]; movable objects
//! from the trajectory's own `scene.object_poses` (each pose its own instance). Every
//! movable object is placed in the compatible receptacle nearest to it, measured to the
//! receptacle and to the support points other trajectories saw in it; an object sitting
//! in a bowl or on a plate is also `inReceptacleObject` of it. An object shares the
//! location of its receptacle; an unplaced one gets a pose facing it on the nearest
//! reachable cell. A thing the map only assumes (a lamp no plan saw, a sink basin the
//! layout omits) stands at the receptacle it is assumed by and holds nothing; an assumed
//! lamp is left out when the scene lists one of its type.

use std::collections::{BTreeMap, BTreeSet, HashSet};
use std::path::{Path, PathBuf};

use nalgebra::Point3;

use super::dataset::{DatasetTask, Trajectory};
use super::facts::{Fact, State};
use super::floorplan::{facing_pose, FloorPlanMap};
use super::ids::{pddl_name, GridPose, ObjectId};
use super::layout::Layout;
use super::types::TypeTable;
use super::Error;
use crate::scene::{Agent, NodeKind, Scene, SceneNode};

/// The PDDL name of the agent.
pub const AGENT: &str = "agent1";

/// Objects farther than this (metres, weighted) from every compatible receptacle stay unplaced.
const MAX_PLACEMENT_DISTANCE: f64 = 1.5;
/// Vertical offsets count this much more than horizontal ones when placing.
const VERTICAL_WEIGHT: f64 = 2.0;

/// A receptacle or object of the world.
#[derive(Debug, Clone, PartialEq)]
pub struct Instance {
    /// The PDDL name (the id spelled as a lower-case PDDL name).
    pub name: String,
    /// The AI2-THOR id.
    pub id: String,
    /// The AI2-THOR type.
    pub type_name: String,
    /// Position in metres (x, y, z).
    pub position: [f64; 3],
    /// Index of its location in [`TrajectoryWorld::locations`] (for objects: where it starts).
    pub location: usize,
    /// Whether it can be picked up.
    pub movable: bool,
    /// Receptacles: whether it opens.
    pub openable: bool,
    /// Objects: whether it switches on and off.
    pub toggleable: bool,
    /// Objects: whether it can be sliced.
    pub sliceable: bool,
    /// Objects: whether it holds other objects.
    pub receptacle_object: bool,
    /// Objects: whether it starts switched on.
    pub is_on: bool,
}

/// Where a movable object starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Placement {
    /// The receptacle (index in [`TrajectoryWorld::receptacles`]).
    pub receptacle: Option<usize>,
    /// The receptacle object it is in (index in [`TrajectoryWorld::objects`]).
    pub inside: Option<usize>,
}

/// How often placement agrees with the expert plan's `coordinateReceptacleObjectId`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Agreement {
    /// Pickups with a receptacle to compare.
    pub checked: usize,
    /// Of those, the ones placed in that receptacle.
    pub agreed: usize,
}

/// A rebuilt ALFRED world.
#[derive(Debug, Clone)]
pub struct TrajectoryWorld {
    /// The trajectory file.
    pub file: PathBuf,
    /// `FloorPlan205`.
    pub floor_plan: String,
    /// 205.
    pub scene_num: u32,
    /// The trajectory's task as the dataset labels it (absent for unlabelled files):
    /// for scoring and for the oracle goal, never read when planning.
    pub dataset_task: Option<DatasetTask>,
    /// Interaction poses; `locations[start]` is the agent's start.
    pub locations: Vec<GridPose>,
    /// The agent's start location.
    pub start: usize,
    /// The agent's start position (metres) and heading (degrees).
    pub agent: Agent,
    /// Fixed receptacles.
    pub receptacles: Vec<Instance>,
    /// Objects: movable ones, then static ones (lamps).
    pub objects: Vec<Instance>,
    /// Where each object starts (parallel to `objects`).
    pub placements: Vec<Placement>,
    /// `distances[a][b]`: grid steps from location a to b.
    pub distances: Vec<Vec<u32>>,
    /// Placement agreement with the expert plan.
    pub agreement: Agreement,
    by_name: BTreeMap<String, Ref>,
}

/// What a PDDL name stands for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ref {
    /// A receptacle index.
    Receptacle(usize),
    /// An object index.
    Object(usize),
    /// A location index.
    Location(usize),
}

fn weighted_distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    let (dx, dy, dz) = (a[0] - b[0], (a[1] - b[1]) * VERTICAL_WEIGHT, a[2] - b[2]);
    (dx * dx + dy * dy + dz * dz).sqrt()
}

fn close(a: [f64; 3], b: [f64; 3], tol: f64) -> bool {
    a.iter().zip(b.iter()).all(|(x, y)| (x - y).abs() <= tol)
}

/// The PDDL name of a location.
pub fn location_name(pose: &GridPose) -> String {
    pddl_name(&pose.alfred()).to_ascii_lowercase()
}

/// The PDDL name of an object or receptacle type (`AppleType`).
pub fn type_object_name(type_name: &str) -> String {
    format!("{type_name}Type")
}

impl TrajectoryWorld {
    /// Rebuilds the world of `trajectory` (read from `file`) on its floor-plan map.
    pub fn build(
        file: &Path,
        trajectory: &Trajectory,
        layout: &Layout,
        map: &FloorPlanMap,
        types: &TypeTable,
    ) -> Result<Self, Error> {
        let scene = &trajectory.scene;
        if scene.floor_plan != layout.floor_plan {
            return Err(Error::Mismatch {
                file: file.to_path_buf(),
                message: format!(
                    "scene is {} but the layout is {}",
                    scene.floor_plan, layout.floor_plan
                ),
            });
        }
        let mut types = types.clone();
        for p in &scene.object_poses {
            types.add_movable(p.type_name());
        }
        let mut poses: Vec<GridPose> = Vec::new();
        let mut pose_index: BTreeMap<GridPose, usize> = BTreeMap::new();
        let mut add_pose = |p: GridPose, poses: &mut Vec<GridPose>| -> usize {
            *pose_index.entry(p).or_insert_with(|| {
                poses.push(p);
                poses.len() - 1
            })
        };
        let init = &scene.init_action;
        let start = add_pose(
            GridPose::from_metres(init.x, init.z, init.rotation, init.horizon),
            &mut poses,
        );

        let mut used: HashSet<String> = HashSet::new();
        let mut unique = |base: String| -> String {
            let mut name = base.clone();
            let mut k = 1;
            while !used.insert(name.clone()) {
                k += 1;
                name = format!("{base}_{k}");
            }
            name
        };

        let mut receptacles = Vec::new();
        for e in &map.receptacles {
            let location = add_pose(e.pose, &mut poses);
            receptacles.push(Instance {
                name: unique(pddl_name(&e.id).to_ascii_lowercase()),
                id: e.id.clone(),
                type_name: e.type_name.clone(),
                position: e.position,
                location,
                movable: false,
                openable: types.is_openable(&e.type_name),
                toggleable: false,
                sliceable: false,
                receptacle_object: false,
                is_on: false,
            });
        }

        let toggled_on: HashSet<String> = scene
            .object_toggles
            .iter()
            .filter(|t| t.is_on)
            .map(|t| t.object_type.to_ascii_lowercase())
            .collect();
        let mut objects = Vec::new();
        let mut seen_positions: Vec<(String, [f64; 3])> = Vec::new();
        for p in &scene.object_poses {
            let type_name = types.canonical(p.type_name());
            let pos = [p.position.x, p.position.y, p.position.z];
            if seen_positions
                .iter()
                .any(|(t, q)| *t == type_name && close(*q, pos, 1e-4))
            {
                continue; // the same instance listed twice
            }
            seen_positions.push((type_name.clone(), pos));
            let id = ObjectId::format(&type_name, pos);
            objects.push(Instance {
                name: unique(pddl_name(&id).to_ascii_lowercase()),
                id,
                type_name: type_name.clone(),
                position: pos,
                location: usize::MAX,
                movable: true,
                openable: false,
                toggleable: types.is_toggleable(&type_name),
                sliceable: types.is_sliceable(&type_name),
                receptacle_object: types.is_receptacle_object(&type_name),
                is_on: toggled_on.contains(&type_name.to_ascii_lowercase()),
            });
        }
        let movable_count = objects.len();
        for e in &map.statics {
            let in_scene = |o: &Instance| o.type_name == e.type_name;
            if e.assumed_on.is_some() && objects[..movable_count].iter().any(in_scene) {
                continue; // the scene has it where it is
            }
            let location = add_pose(e.pose, &mut poses);
            objects.push(Instance {
                name: unique(pddl_name(&e.id).to_ascii_lowercase()),
                id: e.id.clone(),
                type_name: e.type_name.clone(),
                position: e.position,
                location,
                movable: false,
                openable: false,
                toggleable: types.is_toggleable(&e.type_name) || !types.is_known(&e.type_name),
                sliceable: false,
                receptacle_object: false,
                is_on: toggled_on.contains(&e.type_name.to_ascii_lowercase()),
            });
        }

        let placements = place(&objects[..movable_count], &receptacles, map, &types);
        let mut placements_all = placements;
        placements_all.resize(objects.len(), Placement::default());
        for (i, pl) in placements_all.iter().enumerate().take(movable_count) {
            let location = match pl.receptacle {
                Some(r) => receptacles[r].location,
                None => match facing_pose(layout, objects[i].position) {
                    Some(p) => add_pose(p, &mut poses),
                    None => start,
                },
            };
            objects[i].location = location;
        }

        let distances = layout.grid.distances(&poses);
        let agent = Agent {
            position: Point3::new(init.x, init.y, init.z),
            yaw: init.rotation,
            place: None,
        };
        let mut world = TrajectoryWorld {
            file: file.to_path_buf(),
            floor_plan: scene.floor_plan.clone(),
            scene_num: scene.scene_num,
            dataset_task: trajectory.dataset_task(),
            locations: poses,
            start,
            agent,
            receptacles,
            objects,
            placements: placements_all,
            distances,
            agreement: Agreement::default(),
            by_name: BTreeMap::new(),
        };
        world.index_names();
        world.agreement = world.agreement_with(trajectory);
        Ok(world)
    }

    fn index_names(&mut self) {
        let mut m = BTreeMap::new();
        for (i, r) in self.receptacles.iter().enumerate() {
            m.insert(r.name.clone(), Ref::Receptacle(i));
        }
        for (i, o) in self.objects.iter().enumerate() {
            m.insert(o.name.clone(), Ref::Object(i));
        }
        for (i, l) in self.locations.iter().enumerate() {
            m.insert(location_name(l), Ref::Location(i));
        }
        self.by_name = m;
    }

    /// What a PDDL name (any case) stands for.
    pub fn lookup(&self, name: &str) -> Option<Ref> {
        self.by_name.get(&name.to_ascii_lowercase()).copied()
    }

    /// The PDDL name of a location index.
    pub fn location_name(&self, index: usize) -> String {
        location_name(&self.locations[index])
    }

    /// How often the placement agrees with the pickups' `coordinateReceptacleObjectId`:
    /// each object's first pickup, before the plan moved it.
    pub fn agreement_with(&self, trajectory: &Trajectory) -> Agreement {
        let mut a = Agreement::default();
        let mut moved: HashSet<usize> = HashSet::new();
        for step in trajectory.expert_steps() {
            let pa = &step.planner_action;
            if pa.action != "PickupObject" {
                continue;
            }
            let pos = pa
                .coordinate_object_id
                .as_ref()
                .and_then(|c| c.position())
                .or_else(|| {
                    pa.object_id
                        .as_deref()
                        .and_then(|id| ObjectId::parse(id).map(|o| o.position))
                });
            let Some(pos) = pos else { continue };
            let Some(obj) = self
                .objects
                .iter()
                .enumerate()
                .filter(|(_, o)| o.movable)
                .min_by(|x, y| {
                    weighted_distance(x.1.position, pos)
                        .total_cmp(&weighted_distance(y.1.position, pos))
                })
                .filter(|(_, o)| close(o.position, pos, 0.02))
                .map(|(i, _)| i)
            else {
                continue;
            };
            if !moved.insert(obj) {
                continue;
            }
            let Some(rec) = pa.coordinate_receptacle_object_id.as_ref() else {
                continue;
            };
            let Some(rpos) = rec.position() else { continue };
            a.checked += 1;
            if let Some(r) = self.placements[obj].receptacle {
                let r = &self.receptacles[r];
                if r.type_name.eq_ignore_ascii_case(rec.type_name())
                    && close(r.position, rpos, 0.03)
                {
                    a.agreed += 1;
                }
            }
        }
        a
    }

    /// Lower-case type name -> canonical spelling, over every instance of the world.
    pub fn type_names(&self) -> BTreeMap<String, String> {
        self.receptacles
            .iter()
            .chain(self.objects.iter())
            .map(|i| (i.type_name.to_ascii_lowercase(), i.type_name.clone()))
            .collect()
    }

    /// The otypes (object types) and rtypes (receptacle types) present, sorted.
    pub fn type_sets(&self) -> (BTreeSet<String>, BTreeSet<String>) {
        let o = self.objects.iter().map(|i| i.type_name.clone()).collect();
        let r = self
            .receptacles
            .iter()
            .map(|i| i.type_name.clone())
            .collect();
        (o, r)
    }

    /// The static facts (types, locations of receptacles, properties).
    pub fn static_facts(&self) -> Vec<Fact> {
        let mut out = Vec::new();
        for r in &self.receptacles {
            out.push(Fact::new(
                "receptacleType",
                [&r.name, &type_object_name(&r.type_name)],
            ));
            out.push(Fact::new(
                "receptacleAtLocation",
                [&r.name, &self.location_name(r.location)],
            ));
            if r.openable {
                out.push(Fact::new("openable", [&r.name]));
            }
        }
        for o in &self.objects {
            out.push(Fact::new(
                "objectType",
                [&o.name, &type_object_name(&o.type_name)],
            ));
            if o.movable {
                for p in ["cleanable", "heatable", "coolable"] {
                    out.push(Fact::new(p, [&o.name]));
                }
            }
            if o.toggleable {
                out.push(Fact::new("toggleable", [&o.name]));
            }
            if o.sliceable {
                out.push(Fact::new("sliceable", [&o.name]));
            }
            if o.receptacle_object {
                out.push(Fact::new("isReceptacleObject", [&o.name]));
            }
        }
        out
    }

    /// The initial state: the agent at its start, objects in their receptacles, lamps'
    /// switches.
    pub fn initial_state(&self) -> State {
        let mut s = State::default();
        s.insert(Fact::new(
            "atLocation",
            [AGENT, &self.location_name(self.start)],
        ));
        for (i, o) in self.objects.iter().enumerate() {
            s.insert(Fact::new(
                "objectAtLocation",
                [&o.name, &self.location_name(o.location)],
            ));
            let pl = self.placements[i];
            if let Some(r) = pl.receptacle {
                s.insert(Fact::new(
                    "inReceptacle",
                    [&o.name, &self.receptacles[r].name],
                ));
            }
            if let Some(m) = pl.inside {
                s.insert(Fact::new(
                    "inReceptacleObject",
                    [&o.name, &self.objects[m].name],
                ));
            }
            if o.is_on {
                s.insert(Fact::new("isOn", [&o.name]));
            }
        }
        s
    }

    /// The scene for Graph2NL: room, agent, and every instance with its position; a
    /// movable object's `parent` is the receptacle its placement puts it in or on.
    pub fn scene(&self) -> Scene {
        let node = |i: &Instance, kind, parent: Option<String>| SceneNode {
            name: i.name.clone(),
            type_name: i.type_name.clone(),
            kind: Some(kind),
            position: Point3::new(i.position[0], i.position[1], i.position[2]),
            parent,
            state: Default::default(),
        };
        let mut nodes: Vec<SceneNode> = self
            .receptacles
            .iter()
            .map(|r| node(r, NodeKind::Receptacle, None))
            .collect();
        nodes.extend(self.objects.iter().enumerate().map(|(i, o)| {
            if o.movable {
                let parent = self
                    .placements
                    .get(i)
                    .and_then(|p| p.receptacle)
                    .and_then(|r| self.receptacles.get(r))
                    .map(|r| r.name.clone());
                node(o, NodeKind::Object, parent)
            } else {
                node(o, NodeKind::Receptacle, None)
            }
        }));
        Scene {
            room: room_of(self.scene_num).to_string(),
            agent: self.agent.clone(),
            nodes,
            navigation: None,
        }
    }
}

/// The room type of an AI2-THOR scene number.
pub fn room_of(scene_num: u32) -> &'static str {
    match scene_num {
        0..=100 => "Kitchen",
        200..=299 => "LivingRoom",
        300..=399 => "Bedroom",
        400..=499 => "Bathroom",
        _ => "Room",
    }
}

/// Places movable objects: each in the compatible receptacle nearest to it (to the
/// receptacle or to a support point of it), and inside a receptacle object it sits in.
/// A receptacle the map only assumes holds nothing.
fn place(
    objects: &[Instance],
    receptacles: &[Instance],
    map: &FloorPlanMap,
    types: &TypeTable,
) -> Vec<Placement> {
    // Support points per map receptacle, translated to world indices (same order).
    let index_of: BTreeMap<&str, usize> = receptacles
        .iter()
        .enumerate()
        .map(|(i, r)| (r.id.as_str(), i))
        .collect();
    let assumed: HashSet<&str> = map
        .receptacles
        .iter()
        .filter(|e| e.assumed_on.is_some())
        .map(|e| e.id.as_str())
        .collect();
    let mut supports: Vec<Vec<[f64; 3]>> = vec![Vec::new(); receptacles.len()];
    for s in &map.supports {
        if let Some(&i) = map
            .receptacles
            .get(s.receptacle)
            .and_then(|e| index_of.get(e.id.as_str()))
        {
            supports[i].push(s.position);
        }
    }
    let mut out: Vec<Placement> = objects
        .iter()
        .map(|o| {
            let mut best: Option<(f64, usize)> = None;
            let consider = |only_compatible: bool, best: &mut Option<(f64, usize)>| {
                for (i, r) in receptacles.iter().enumerate() {
                    if assumed.contains(r.id.as_str()) {
                        continue;
                    }
                    if only_compatible && !types.fits(&o.type_name, &r.type_name) {
                        continue;
                    }
                    let d = supports[i]
                        .iter()
                        .chain(std::iter::once(&r.position))
                        .map(|s| weighted_distance(o.position, *s))
                        .fold(f64::INFINITY, f64::min);
                    if best.is_none_or(|(bd, _)| d < bd) {
                        *best = Some((d, i));
                    }
                }
            };
            consider(true, &mut best);
            if best.is_none() {
                consider(false, &mut best);
            }
            Placement {
                receptacle: best
                    .filter(|(d, _)| *d <= MAX_PLACEMENT_DISTANCE)
                    .map(|(_, i)| i),
                inside: None,
            }
        })
        .collect();
    // Objects resting in a bowl, on a plate...: directly above and close to its centre.
    for (i, o) in objects.iter().enumerate() {
        if o.receptacle_object {
            continue;
        }
        let outer = objects
            .iter()
            .enumerate()
            .filter(|(j, m)| {
                *j != i && m.receptacle_object && types.fits(&o.type_name, &m.type_name) && {
                    let (dx, dz) = (o.position[0] - m.position[0], o.position[2] - m.position[2]);
                    let dy = o.position[1] - m.position[1];
                    (dx * dx + dz * dz).sqrt() < 0.12 && (-0.02..0.3).contains(&dy)
                }
            })
            .min_by(|a, b| {
                weighted_distance(o.position, a.1.position)
                    .total_cmp(&weighted_distance(o.position, b.1.position))
            })
            .map(|(j, _)| j);
        if let Some(m) = outer {
            out[i].inside = Some(m);
        }
    }
    for i in 0..out.len() {
        if let Some(m) = out[i].inside {
            out[i].receptacle = out[m].receptacle;
        }
    }
    out
}
