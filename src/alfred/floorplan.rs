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
//!
//! A lamp or a sink basin the layout's `-objects.json` lists but neither
//! `-openable.json` nor another plan placed (every lamp of a floor plan with no labelled
//! trajectory) is assumed on or beside the receptacle such things stand by
//! ([`ASSUMED_SUPPORTS`]): the world keeps a thing it knows is there, at a guessed
//! place, rather than dropping it.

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
    /// For a thing only the layout's object list names: the id of the receptacle it is
    /// assumed to stand on or beside, whose position and pose it takes
    /// ([`ASSUMED_SUPPORTS`]).  An assumed receptacle holds nothing at the start.
    pub assumed_on: Option<String>,
}

/// Where a fixed thing the layout lists, but nothing placed, is assumed to stand: on or
/// beside the first of these receptacle types the floor plan has (its first instance by
/// id). Lamps: read from the lamps the labelled floor plans' plans toggle, by the receptacle
/// nearest to each: desk lamps stand on side tables (9 of 25), in dressers' and desks'
/// drawers (5), on desks (6) and dressers (3); floor lamps stand free, nearest a sofa
/// (6 of 24), an armchair (5) or a side table (5). Put back by this rule on layouts
/// alone, 7 of the 12 desk lamps `valid_seen` toggles land within 1 m of where they are;
/// floor lamps 1.4 to 4.4 m off: a place to walk to and switch the lamp on, not where it
/// is (the test `assumed_lamps_land_near_the_lamps_the_plans_toggle` prints each). Sink
/// basins (what cleaning needs; FloorPlan425's layout has none): put back on the first
/// countertop, 18 of the 23 bathroom layouts' basins are within 1 m of it (the test
/// `assumed_sink_basins_land_near_the_layouts_own` prints each). Other types are left
/// out.
pub const ASSUMED_SUPPORTS: &[(&str, &[&str])] = &[
    ("SinkBasin", &["CounterTop", "Cabinet"]),
    (
        "DeskLamp",
        &["SideTable", "Dresser", "Desk", "CoffeeTable", "Shelf"],
    ),
    ("FloorLamp", &["Sofa", "ArmChair", "SideTable", "TVStand"]),
];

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
        let mut receptacles = finish(receptacles);
        let mut statics = finish(statics);
        for e in self.assumed(&receptacles, &statics) {
            if self.types.is_receptacle(&e.type_name) {
                receptacles.push(e);
            } else {
                statics.push(e);
            }
        }
        receptacles.sort_by(|a, b| a.id.cmp(&b.id));
        statics.sort_by(|a, b| a.id.cmp(&b.id));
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

    /// One entry per type of [`ASSUMED_SUPPORTS`] the layout lists and the map lacks, at
    /// the first receptacle of its support types.
    fn assumed(&self, receptacles: &[MapEntry], statics: &[MapEntry]) -> Vec<MapEntry> {
        let types = &self.types;
        let mut listed: Vec<String> = self
            .layout
            .object_types
            .iter()
            .map(|t| types.canonical(t))
            .collect();
        listed.sort();
        listed.dedup();
        let mut out = Vec::new();
        for type_name in listed {
            let Some((_, stands_by)) = ASSUMED_SUPPORTS.iter().find(|(t, _)| *t == type_name)
            else {
                continue;
            };
            let placed = receptacles
                .iter()
                .chain(statics)
                .any(|s| s.type_name == type_name);
            if types.is_movable(&type_name) || placed {
                continue;
            }
            let support = stands_by
                .iter()
                .find_map(|want| receptacles.iter().find(|r| r.type_name == *want));
            let Some(r) = support else {
                log::debug!(
                    "{}: {type_name} listed but no receptacle to stand it by",
                    self.layout.floor_plan
                );
                continue;
            };
            out.push(MapEntry {
                id: ObjectId::format(&type_name, r.position),
                type_name,
                position: r.position,
                pose: r.pose,
                from_layout: false,
                assumed_on: Some(r.id.clone()),
            });
        }
        out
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
            assumed_on: None,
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::alfred::layout::Grid;

    /// A 4 x 4 m floor plan listing `objects`, with these receptacles in `-openable.json`.
    fn index(objects: &[&str], receptacles: &[&str]) -> FloorPlanIndex {
        let cells = (0..16).flat_map(|x| (0..16).map(move |z| (x as f64 * 0.25, z as f64 * 0.25)));
        let openable = receptacles
            .iter()
            .enumerate()
            .map(|(i, id)| {
                let pose = GridPose::from_metres(i as f64 * 0.5, 0.0, 0.0, 30.0);
                (id.to_string(), pose)
            })
            .collect();
        let layout = Layout {
            floor_plan: "FloorPlan999".into(),
            grid: Grid::from_metres(cells),
            openable,
            object_types: objects.iter().map(|s| s.to_string()).collect(),
        };
        FloorPlanIndex::new(layout, [], &TypeTable::default())
    }

    fn statics(map: &FloorPlanMap) -> Vec<(&str, Option<&str>)> {
        map.statics
            .iter()
            .map(|s| (s.type_name.as_str(), s.assumed_on.as_deref()))
            .collect()
    }

    #[test]
    fn a_listed_lamp_stands_by_the_first_support_type_present() {
        let ix = index(
            &["DeskLamp", "FloorLamp", "Pen"],
            &[
                "Desk|+01.00|+00.00|+01.00",
                "SideTable|+03.00|+00.00|+01.00",
                "SideTable|+02.00|+00.00|+03.00",
                "ArmChair|+01.00|+00.00|+03.00",
            ],
        );
        let map = ix.map_for(Path::new("any/traj_data.json"));
        // Side tables come before desks; of two, the first by id. No sofa: the armchair.
        assert_eq!(
            statics(&map),
            [
                ("DeskLamp", Some("SideTable|+02.00|+00.00|+03.00")),
                ("FloorLamp", Some("ArmChair|+01.00|+00.00|+03.00")),
            ]
        );
        let lamp = &map.statics[0];
        let table = map
            .receptacles
            .iter()
            .find(|r| r.id == "SideTable|+02.00|+00.00|+03.00")
            .unwrap();
        assert_eq!((lamp.position, lamp.pose), (table.position, table.pose));
        assert!(lamp.id.starts_with("DeskLamp|"));
        assert!(!lamp.from_layout);
    }

    #[test]
    fn a_listed_sink_basin_is_assumed_on_the_countertop_unless_the_layout_has_one() {
        let ix = index(
            &["SinkBasin", "SoapBar"],
            &[
                "Cabinet|+01.00|+00.00|+01.00",
                "CounterTop|+02.00|+00.90|+01.00",
            ],
        );
        let map = ix.map_for(Path::new("x"));
        let basins: Vec<_> = map
            .receptacles
            .iter()
            .filter(|r| r.type_name == "SinkBasin")
            .collect();
        assert_eq!(basins.len(), 1);
        assert_eq!(
            basins[0].assumed_on.as_deref(),
            Some("CounterTop|+02.00|+00.90|+01.00")
        );
        assert!(map.statics.is_empty());
        let ix = index(
            &["SinkBasin"],
            &[
                "CounterTop|+02.00|+00.90|+01.00",
                "Sink|+01.00|+00.90|+01.00|SinkBasin",
            ],
        );
        let map = ix.map_for(Path::new("x"));
        assert!(map.receptacles.iter().all(|r| r.assumed_on.is_none()));
        assert_eq!(map.receptacles.len(), 2);
    }

    #[test]
    fn nothing_is_assumed_without_a_support_or_a_rule() {
        // A desk lamp with nothing to stand on; a television and a light switch have no
        // rule; a lamp the layout does not list is not invented.
        let ix = index(
            &["DeskLamp", "Television", "LightSwitch"],
            &["Bed|+01.00|+00.00|+01.00"],
        );
        assert!(ix.map_for(Path::new("x")).statics.is_empty());
        let ix = index(&["Pen"], &["SideTable|+01.00|+00.00|+01.00"]);
        assert!(ix.map_for(Path::new("x")).statics.is_empty());
    }
}
