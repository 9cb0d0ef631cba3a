//! Scenes from ALFRED-style PDDL problems, whose object names encode coordinates.
//!
//! ALFRED writes characters that PDDL names cannot hold as words: `_minus_` `-`,
//! `_plus_` `+`, `_dot_` `.`, `_comma_` `,`, `_bar_` `|`. Decoded, a name is one of
//! - `Tomato_-9.03,-7.83,5.71,6.23,2.35,3.75`: a type and six numbers, a bounding box
//!   as (min, max) pairs along x, y, z; the node sits at its centre;
//! - `Apple|-01.75|+00.83|+01.11` (an AI2-THOR object id, possibly with a sub-object
//!   type after a fourth `|`, as in `Sink|...|SinkBasin`): the node sits at the point;
//! - `loc|x|z|rotation|horizon`: a grid pose (0.25 m cells, rotation in quarter turns),
//!   used for the agent.
//!
//! Objects are typed by `(objectType o TomatoType)` / `(receptacleType r SinkType)`
//! facts when present (which also give the kind), else by the name; an
//! `(inReceptacle o r)` fact makes `r` the [`SceneNode::parent`] of `o`. The agent stands at
//! its `(atLocation agent loc)`; its height is not in the problem and is taken as
//! [`AGENT_HEIGHT`]. The room is inferred from the types present (see [`infer_room`]).
//!
//! ```
//! use roblm::scene::from_pddl::{decode_name, decode_object, decode_location};
//! assert_eq!(decode_name("Mug_6_dot_5_comma__minus_1"), "Mug_6.5,-1");
//! let o = decode_object("Egg__minus_1_comma_1_comma_2_comma_4_comma_0_comma_1").expect("coordinates");
//! assert_eq!((o.type_name.as_str(), o.position.x, o.position.y, o.position.z), ("Egg", 0.0, 3.0, 0.5));
//! let l = decode_location("loc_bar__minus_3_bar_7_bar_3_bar_60").expect("a pose");
//! assert_eq!((l.x, l.z, l.rotation, l.horizon), (-3, 7, 3, 60));
//! ```

use std::collections::{HashMap, HashSet};

use nalgebra::Point3;

use super::{Agent, Error, Knowledge, NodeKind, Scene, SceneNode};
use crate::pddl::ast::{InitElement, Problem, Type};

/// The agent's height in metres where the problem does not give it (AI2-THOR's agent).
pub const AGENT_HEIGHT: f64 = 0.9;

/// The side of a grid cell in metres.
pub const GRID_CELL: f64 = 0.25;

const TOKENS: [(&str, char); 5] = [
    ("_minus_", '-'),
    ("_plus_", '+'),
    ("_dot_", '.'),
    ("_comma_", ','),
    ("_bar_", '|'),
];

/// Replaces ALFRED's character words (`_minus_`, `_dot_`, ...) by the characters, in
/// one left-to-right pass.
pub fn decode_name(name: &str) -> String {
    let mut out = String::with_capacity(name.len());
    let mut rest = name;
    'scan: while let Some(c) = rest.chars().next() {
        if c == '_' {
            for (token, ch) in TOKENS {
                if let Some(after) = rest.strip_prefix(token) {
                    out.push(ch);
                    rest = after;
                    continue 'scan;
                }
            }
        }
        out.push(c);
        rest = &rest[c.len_utf8()..];
    }
    out
}

/// An instance decoded from its name.
#[derive(Debug, Clone, PartialEq)]
pub struct DecodedObject {
    /// The AI2-THOR type (the sub-object type for `Sink|...|SinkBasin`).
    pub type_name: String,
    /// Its position (the centre of a bounding box).
    pub position: Point3<f64>,
}

/// A grid pose `loc|x|z|rotation|horizon`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct GridPose {
    /// Grid x (0.25 m cells).
    pub x: i64,
    /// Grid z (0.25 m cells).
    pub z: i64,
    /// Heading in quarter turns (1 = 90 degrees).
    pub rotation: i64,
    /// Camera horizon in degrees.
    pub horizon: i64,
}

impl GridPose {
    /// The position in metres at height `y`.
    pub fn position(&self, y: f64) -> Point3<f64> {
        Point3::new(self.x as f64 * GRID_CELL, y, self.z as f64 * GRID_CELL)
    }

    /// The heading in degrees.
    pub fn yaw(&self) -> f64 {
        (self.rotation * 90) as f64
    }
}

fn numbers(text: &str, sep: char) -> Option<Vec<f64>> {
    text.split(sep)
        .map(|t| t.parse::<f64>().ok().filter(|v| v.is_finite()))
        .collect()
}

/// Decodes an object name carrying coordinates; `None` when it carries none.
pub fn decode_object(name: &str) -> Option<DecodedObject> {
    let decoded = decode_name(name);
    if decoded.contains('|') {
        let parts: Vec<&str> = decoded.split('|').collect();
        if parts.len() < 4 || parts[0].is_empty() || parts[0].eq_ignore_ascii_case("loc") {
            return None;
        }
        let xyz = numbers(&parts[1..4].join("|"), '|')?;
        let type_name = match parts.get(4) {
            Some(sub) if sub.starts_with(|c: char| c.is_ascii_alphabetic()) => {
                sub.split('_').next().unwrap_or(sub)
            }
            _ => parts[0],
        };
        return Some(DecodedObject {
            type_name: type_name.to_owned(),
            position: Point3::new(xyz[0], xyz[1], xyz[2]),
        });
    }
    let (type_name, coords) = decoded.split_once('_')?;
    if type_name.is_empty() {
        return None;
    }
    let v = numbers(coords, ',')?;
    let position = match v.len() {
        6 => Point3::new(
            (v[0] + v[1]) / 2.0,
            (v[2] + v[3]) / 2.0,
            (v[4] + v[5]) / 2.0,
        ),
        3 => Point3::new(v[0], v[1], v[2]),
        _ => return None,
    };
    Some(DecodedObject {
        type_name: type_name.to_owned(),
        position,
    })
}

/// Decodes a location name `loc_bar_x_bar_z_bar_rotation_bar_horizon`.
pub fn decode_location(name: &str) -> Option<GridPose> {
    let decoded = decode_name(name);
    let mut parts = decoded.split('|');
    if !parts.next()?.eq_ignore_ascii_case("loc") {
        return None;
    }
    let mut next = || parts.next()?.parse::<i64>().ok();
    let pose = GridPose {
        x: next()?,
        z: next()?,
        rotation: next()?,
        horizon: next()?,
    };
    parts.next().is_none().then_some(pose)
}

/// The room suggested by the types present: a toilet, bathtub or shower means a
/// bathroom; a fridge, stove or microwave a kitchen; a bed a bedroom; a sofa, TV stand
/// or armchair a living room; else `Room`.
pub fn infer_room<'a>(types: impl IntoIterator<Item = &'a str>) -> &'static str {
    const RULES: [(&str, &[&str]); 4] = [
        (
            "Bathroom",
            &[
                "toilet",
                "bathtub",
                "bathtubbasin",
                "showerhead",
                "toiletpaperhanger",
            ],
        ),
        (
            "Kitchen",
            &[
                "fridge",
                "stoveburner",
                "microwave",
                "toaster",
                "coffeemachine",
            ],
        ),
        ("Bedroom", &["bed"]),
        ("LivingRoom", &["sofa", "tvstand", "armchair", "ottoman"]),
    ];
    let present: HashSet<String> = types.into_iter().map(str::to_ascii_lowercase).collect();
    RULES
        .iter()
        .find(|(_, marks)| marks.iter().any(|m| present.contains(*m)))
        .map_or("Room", |(room, _)| room)
}

/// Builds the scene of an ALFRED-style problem (see the module doc). `file` names the
/// problem in errors. The kind of an instance comes from `receptacleType` /
/// `objectType` facts, else from its declared PDDL type (`receptacle`), else from
/// `knowledge`.
pub fn scene_from_problem(
    problem: &Problem,
    knowledge: &Knowledge,
    file: &str,
) -> Result<Scene, Error> {
    // Types and kinds from the init facts.
    let mut typed: HashMap<&str, (String, NodeKind)> = HashMap::new();
    let mut at_facts: Vec<(&str, &str)> = Vec::new();
    let mut placed: HashMap<&str, &str> = HashMap::new();
    for fact in &problem.init {
        let InitElement::Atom(atom) = fact else {
            continue;
        };
        let args: Vec<&str> = atom.args.iter().map(|t| t.name().original()).collect();
        let predicate = atom.predicate.as_str();
        match (predicate, args.as_slice()) {
            ("objecttype" | "receptacletype", [object, ty]) => {
                let kind = if predicate == "objecttype" {
                    NodeKind::Object
                } else {
                    NodeKind::Receptacle
                };
                let type_name = ty.strip_suffix("Type").unwrap_or(ty).to_owned();
                typed.insert(object, (type_name, kind));
            }
            ("atlocation", [who, loc]) => at_facts.push((who, loc)),
            ("inreceptacle", [object, receptacle]) => {
                placed.insert(object, receptacle);
            }
            _ => {}
        }
    }
    let is_agent = |name: &str| {
        problem.objects.iter().any(|o| {
            o.name.original() == name && matches!(&o.ty, Type::Named(t) if t.as_str() == "agent")
        })
    };
    let (agent_name, loc) = at_facts
        .iter()
        .find(|(who, _)| is_agent(who))
        .or_else(|| {
            at_facts
                .iter()
                .find(|(who, _)| who.to_ascii_lowercase().starts_with("agent"))
        })
        .copied()
        .ok_or_else(|| Error::Field {
            file: file.to_owned(),
            field: ":init".to_owned(),
            message: "no `(atLocation <agent> <location>)` fact places the agent".to_owned(),
        })?;
    let pose = decode_location(loc).ok_or_else(|| Error::Field {
        file: file.to_owned(),
        field: format!("(atLocation {agent_name} {loc})"),
        message: "the location does not decode as `loc|x|z|rotation|horizon`".to_owned(),
    })?;
    let mut nodes = Vec::new();
    for object in &problem.objects {
        let name = object.name.original();
        if name == agent_name {
            continue;
        }
        let Some(decoded) = decode_object(name) else {
            continue;
        };
        let (type_name, kind) = match typed.get(name) {
            Some((t, k)) => (t.clone(), Some(*k)),
            None => {
                let receptacle = matches!(&object.ty, Type::Named(t) if t.as_str() == "receptacle");
                let kind = if receptacle {
                    Some(NodeKind::Receptacle)
                } else {
                    knowledge.default_kind(&decoded.type_name)
                };
                (decoded.type_name.clone(), kind)
            }
        };
        let type_name = knowledge
            .canonical_name(&type_name)
            .map_or(type_name.clone(), str::to_owned);
        nodes.push(SceneNode {
            name: name.to_owned(),
            type_name,
            kind,
            position: decoded.position,
            parent: placed.get(name).map(|r| (*r).to_owned()),
            state: Default::default(),
        });
    }
    // A parent must be a node of the scene (its name decoded too).
    let names: HashSet<String> = nodes.iter().map(|n| n.name.clone()).collect();
    for node in &mut nodes {
        if node
            .parent
            .as_ref()
            .is_some_and(|p| !names.contains(p) || p == &node.name)
        {
            node.parent = None;
        }
    }
    let room = infer_room(nodes.iter().map(|n| n.type_name.as_str()));
    Ok(Scene {
        room: room.to_owned(),
        agent: Agent {
            position: pose.position(AGENT_HEIGHT),
            yaw: pose.yaw(),
            place: None,
        },
        nodes,
        navigation: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decodes_words_in_one_pass() {
        assert_eq!(
            decode_name("Tomato__minus_9_dot_03_comma_5"),
            "Tomato_-9.03,5"
        );
        assert_eq!(
            decode_name("Apple_bar__minus_01_dot_75_bar__plus_00_dot_83_bar__plus_01_dot_11"),
            "Apple|-01.75|+00.83|+01.11"
        );
        assert_eq!(decode_name("plain_name"), "plain_name");
        assert_eq!(decode_name("_minus"), "_minus");
    }

    #[test]
    fn decodes_objects_boxes_points_and_ids() {
        let o = decode_object(
            "Sink_bar__minus_00_dot_50_bar__plus_00_dot_89_bar__minus_01_dot_44_bar_SinkBasin",
        );
        assert_eq!(
            o,
            Some(DecodedObject {
                type_name: "SinkBasin".into(),
                position: Point3::new(-0.5, 0.89, -1.44),
            })
        );
        let o = decode_object("Mug_1_comma_2_comma_3");
        assert_eq!(o.map(|o| o.position), Some(Point3::new(1.0, 2.0, 3.0)));
        for not_an_instance in [
            "Mug",
            "MugType",
            "agent1",
            "Mug_1_comma_2",
            "Mug_x_comma_y_comma_z",
            "loc_bar_1_bar_2_bar_0_bar_30",
        ] {
            assert_eq!(decode_object(not_an_instance), None, "{not_an_instance}");
        }
    }

    #[test]
    fn decodes_locations() {
        let l = decode_location("loc_bar_0_bar__minus_7_bar_2_bar_0");
        assert_eq!(
            l,
            Some(GridPose {
                x: 0,
                z: -7,
                rotation: 2,
                horizon: 0
            })
        );
        let l = l.unwrap_or(GridPose {
            x: 9,
            z: 9,
            rotation: 9,
            horizon: 9,
        });
        assert_eq!(l.position(0.9), Point3::new(0.0, 0.9, -1.75));
        assert_eq!(l.yaw(), 180.0);
        assert_eq!(decode_location("loc_bar_1_bar_2_bar_3"), None);
        assert_eq!(decode_location("loc_bar_1_bar_2_bar_3_bar_4_bar_5"), None);
        assert_eq!(decode_location("Mug_1_comma_2_comma_3"), None);
    }

    #[test]
    fn rooms_from_types() {
        assert_eq!(infer_room(["SoapBar", "Toilet"]), "Bathroom");
        assert_eq!(infer_room(["Fridge", "Apple"]), "Kitchen");
        assert_eq!(infer_room(["Bed"]), "Bedroom");
        assert_eq!(infer_room(["Sofa"]), "LivingRoom");
        assert_eq!(infer_room(["Apple"]), "Room");
    }

    #[test]
    fn scene_from_a_small_problem() {
        let text = "(define (problem p) (:domain put_task)
          (:objects agent1 - agent
             Mug_1_comma_2_comma_0_comma_1_comma_3_comma_5 - object
             Fridge_0_comma_0_comma_0 - receptacle
             loc_bar_4_bar_0_bar_1_bar_30 - location)
          (:init (atLocation agent1 loc_bar_4_bar_0_bar_1_bar_30)
                 (receptacleType Fridge_0_comma_0_comma_0 FridgeType)
                 (inReceptacle Mug_1_comma_2_comma_0_comma_1_comma_3_comma_5 Fridge_0_comma_0_comma_0))
          (:goal (and)))";
        let problem = match crate::pddl::parse_problem(text, "p.pddl") {
            Ok(p) => p,
            Err(e) => panic!("{e}"),
        };
        let scene = match scene_from_problem(&problem, Knowledge::builtin(), "p.pddl") {
            Ok(s) => s,
            Err(e) => panic!("{e}"),
        };
        assert_eq!(scene.room, "Kitchen");
        assert_eq!(scene.agent.position, Point3::new(1.0, AGENT_HEIGHT, 0.0));
        assert_eq!(scene.agent.yaw, 90.0);
        let nodes: Vec<(&str, Option<NodeKind>, [f64; 3])> = scene
            .nodes
            .iter()
            .map(|n| {
                (
                    n.type_name.as_str(),
                    n.kind,
                    [n.position.x, n.position.y, n.position.z],
                )
            })
            .collect();
        assert_eq!(
            nodes,
            vec![
                ("Mug", Some(NodeKind::Object), [1.5, 0.5, 4.0]),
                ("Fridge", Some(NodeKind::Receptacle), [0.0, 0.0, 0.0]),
            ]
        );
        assert_eq!(
            scene.nodes[0].parent.as_deref(),
            Some("Fridge_0_comma_0_comma_0")
        );
        assert_eq!(scene.nodes[1].parent, None);
        let no_agent = text.replace("(atLocation agent1 loc_bar_4_bar_0_bar_1_bar_30)", "");
        let problem = crate::pddl::parse_problem(&no_agent, "p.pddl");
        let err = problem.map_err(|e| e.to_string()).and_then(|p| {
            scene_from_problem(&p, Knowledge::builtin(), "p.pddl").map_err(|e| e.to_string())
        });
        assert_eq!(
            err.err(),
            Some(
                "p.pddl: :init: no `(atLocation <agent> <location>)` fact places the agent"
                    .to_owned()
            )
        );
    }
}
