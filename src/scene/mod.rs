//! Scenes: the agent and the object/receptacle instances with their positions, the
//! scene graph over them (petgraph), and the AI2-THOR knowledge table.
//!
//! A [`Scene`] is the plain data (it is also the documented scene JSON); the scene
//! graph is built from it. [`knowledge`] holds the AI2-THOR object types.
//!
//! Beside positions, a scene says what a perception stack knows: each node's parent
//! (the receptacle it is in or on), its states ([`NodeState`]: open, on, dirty, sliced,
//! hot, cold) and, optionally, a navigation graph ([`Navigation`]: the places the robot
//! stands at, the nodes reached from each, and the paths between places with their
//! costs). Without one, each receptacle is reached from a place of its own and costs
//! follow from positions. [`Scene::check_household`] checks states against what each
//! type affords.

mod csv;
pub mod from_pddl;
pub mod geometry;
pub mod graph;
pub mod knowledge;

pub use graph::{GraphOptions, SceneGraph};

pub use knowledge::Knowledge;

use nalgebra::Point3;
use serde::{Deserialize, Serialize};

/// The largest coordinate a scene takes, in metres (rooms span about ten).
pub const MAX_COORDINATE: f64 = 1000.0;

/// Whether a node is a movable object or a receptacle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum NodeKind {
    /// A pickupable object (a bowl or mug is an object that can hold others).
    Object,
    /// A receptacle (furniture, appliance).
    Receptacle,
}

/// The agent: position and heading (AI2-THOR axes: y up; yaw 0 faces +z, 90 faces +x).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Agent {
    /// Position in metres.
    pub position: Point3<f64>,
    /// Heading in degrees.
    pub yaw: f64,
    /// The navigation place it stands at (with a [`Navigation`] graph).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub place: Option<String>,
}

/// What a perception stack knows of a node's state; an absent field is unknown (read
/// as the type's usual state: closed, off, not sliced, neither hot nor cold, and not
/// known clean).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct NodeState {
    /// Open (receptacles that open).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub open: Option<bool>,
    /// Switched on (toggleable objects).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub on: Option<bool>,
    /// Dirty (`false`: known clean).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dirty: Option<bool>,
    /// Sliced (sliceable objects).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sliced: Option<bool>,
    /// Hot (pickupable objects).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hot: Option<bool>,
    /// Cold (pickupable objects).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cold: Option<bool>,
}

impl NodeState {
    /// Whether nothing is known.
    pub fn is_empty(&self) -> bool {
        *self == NodeState::default()
    }
}

/// A navigation graph: where the robot can stand, what it reaches from there, and
/// what going from one place to another costs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Navigation {
    /// The places.
    pub places: Vec<Place>,
    /// The paths between places (both ways unless `one_way`).
    pub paths: Vec<NavPath>,
}

/// A place the robot stands at.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Place {
    /// Its unique name (`by_the_sink`).
    pub name: String,
    /// The nodes reached from it (receptacles, and objects outside receptacles).
    #[serde(default)]
    pub reaches: Vec<String>,
}

/// A path between two places.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NavPath {
    /// Where it starts.
    pub from: String,
    /// Where it ends.
    pub to: String,
    /// What going along it costs: a whole number (of 0.25 m grid steps, as the
    /// household domain counts distances).
    pub cost: f64,
    /// Only from `from` to `to`.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub one_way: bool,
}

/// One object or receptacle instance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SceneNode {
    /// A unique instance name (`soapbar_1`, or an ALFRED id).
    pub name: String,
    /// The AI2-THOR type (`SoapBar`).
    #[serde(rename = "type")]
    pub type_name: String,
    /// Object or receptacle; when absent in JSON, derived from the knowledge table.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kind: Option<NodeKind>,
    /// Position in metres.
    pub position: Point3<f64>,
    /// The receptacle instance it was observed in or on (`countertop_1`), when known:
    /// with [`GraphOptions::placement`] the scene graph links the object to it alone.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub parent: Option<String>,
    /// What is known of its state.
    #[serde(default, flatten)]
    pub state: NodeState,
}

/// A scene: room, agent and instances.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Scene {
    /// The room (`Kitchen`, `LivingRoom`, `Bedroom`, `Bathroom`).
    pub room: String,
    /// The agent.
    pub agent: Agent,
    /// The instances.
    pub nodes: Vec<SceneNode>,
    /// The navigation graph, when the robot has one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub navigation: Option<Navigation>,
}

impl Scene {
    /// Parses the documented scene JSON; `file` names it in errors. Node names must be
    /// unique and types non-empty.
    pub fn from_json_str(text: &str, file: &str) -> Result<Scene, Error> {
        let scene: Scene = serde_json::from_str(text).map_err(|e| Error::Json {
            file: file.to_owned(),
            message: e.to_string(),
        })?;
        scene.check(file)?;
        Ok(scene)
    }

    /// Reads a scene JSON file.
    pub fn from_json_file(path: impl AsRef<std::path::Path>) -> Result<Scene, Error> {
        let path = path.as_ref();
        Scene::from_json_str(&read(path)?, &path.display().to_string())
    }

    /// The scene as pretty JSON (the documented form).
    pub fn to_json(&self) -> String {
        // A Scene holds only strings, numbers and lists: serialising cannot fail.
        serde_json::to_string_pretty(self).unwrap_or_default()
    }

    /// Checks what the JSON schema cannot: unique names, non-empty types, finite
    /// positions within [`MAX_COORDINATE`] metres and a finite yaw, parents that name another node and never lead back to the node itself
    /// (a cycle of any length is refused at the first node on it: `nodes[3].parent`).
    pub fn check(&self, file: &str) -> Result<(), Error> {
        let bad = |field: String, message: String| Error::Field {
            file: file.to_owned(),
            field,
            message,
        };
        let finite = |p: &Point3<f64>| p.iter().all(|v| v.is_finite() && v.abs() <= MAX_COORDINATE);
        if !finite(&self.agent.position) || !self.agent.yaw.is_finite() {
            return Err(bad(
                "agent".into(),
                format!("positions must be finite and within ±{MAX_COORDINATE} m, yaw finite"),
            ));
        }
        let mut seen: std::collections::HashMap<&str, usize> = std::collections::HashMap::new();
        for (i, n) in self.nodes.iter().enumerate() {
            if n.type_name.trim().is_empty() {
                return Err(bad(format!("nodes[{i}].type"), "empty type".into()));
            }
            if !finite(&n.position) {
                return Err(bad(
                    format!("nodes[{i}].position"),
                    format!("must be finite and within ±{MAX_COORDINATE} m"),
                ));
            }
            if let Some(first) = seen.insert(n.name.as_str(), i) {
                return Err(bad(
                    format!("nodes[{i}].name"),
                    format!("`{}` is already the name of nodes[{first}]", n.name),
                ));
            }
        }
        for (i, n) in self.nodes.iter().enumerate() {
            let Some(parent) = &n.parent else { continue };
            if parent == &n.name {
                return Err(bad(
                    format!("nodes[{i}].parent"),
                    "a node cannot be its own parent".into(),
                ));
            }
            if !seen.contains_key(parent.as_str()) {
                return Err(bad(
                    format!("nodes[{i}].parent"),
                    format!("`{parent}` is not the name of a node"),
                ));
            }
        }
        // Follow each chain of parents once: 0 unvisited, 1 on the current chain, 2 done.
        let parent_of = |i: usize| {
            self.nodes[i]
                .parent
                .as_ref()
                .and_then(|p| seen.get(p.as_str()))
                .copied()
        };
        let mut state = vec![0u8; self.nodes.len()];
        for start in 0..self.nodes.len() {
            let mut chain = Vec::new();
            let mut at = Some(start);
            while let Some(i) = at {
                match state[i] {
                    2 => break,
                    1 => {
                        let first = chain.iter().position(|&j| j == i).unwrap_or(0);
                        let cycle: Vec<&str> = chain[first..]
                            .iter()
                            .chain(std::iter::once(&i))
                            .map(|&j| self.nodes[j].name.as_str())
                            .collect();
                        let at = chain[first..].iter().copied().min().unwrap_or(i);
                        return Err(bad(
                            format!("nodes[{at}].parent"),
                            format!(
                                "the parents form a cycle of {} nodes: {}",
                                cycle.len() - 1,
                                abbreviate(&cycle)
                            ),
                        ));
                    }
                    _ => {
                        state[i] = 1;
                        chain.push(i);
                        at = parent_of(i);
                    }
                }
            }
            for j in chain {
                state[j] = 2;
            }
        }
        match &self.navigation {
            Some(nav) => self.check_navigation(nav, &seen, &bad),
            None if self.agent.place.is_some() => Err(bad(
                "agent.place".into(),
                "a place needs a navigation graph".into(),
            )),
            None => Ok(()),
        }
    }

    /// Places unique, what they reach and what paths join named, costs whole and
    /// non-negative, the agent at a place from which every place can be reached.
    fn check_navigation(
        &self,
        nav: &Navigation,
        nodes: &std::collections::HashMap<&str, usize>,
        bad: &dyn Fn(String, String) -> Error,
    ) -> Result<(), Error> {
        let mut places: std::collections::HashMap<&str, usize> = std::collections::HashMap::new();
        for (i, p) in nav.places.iter().enumerate() {
            if p.name.trim().is_empty() {
                return Err(bad(
                    format!("navigation.places[{i}].name"),
                    "empty name".into(),
                ));
            }
            if let Some(first) = places.insert(p.name.as_str(), i) {
                return Err(bad(
                    format!("navigation.places[{i}].name"),
                    format!(
                        "`{}` is already the name of navigation.places[{first}]",
                        p.name
                    ),
                ));
            }
            for (j, r) in p.reaches.iter().enumerate() {
                if !nodes.contains_key(r.as_str()) {
                    return Err(bad(
                        format!("navigation.places[{i}].reaches[{j}]"),
                        format!("`{r}` is not the name of a node"),
                    ));
                }
            }
        }
        let mut next: Vec<Vec<usize>> = vec![Vec::new(); nav.places.len()];
        for (i, path) in nav.paths.iter().enumerate() {
            let end = |field: &str, name: &str| {
                places.get(name).copied().ok_or_else(|| {
                    bad(
                        format!("navigation.paths[{i}].{field}"),
                        format!("`{name}` is not the name of a place"),
                    )
                })
            };
            let (a, b) = (end("from", &path.from)?, end("to", &path.to)?);
            if !path.cost.is_finite()
                || path.cost < 0.0
                || path.cost.fract() != 0.0
                || path.cost > 1e9
            {
                return Err(bad(
                    format!("navigation.paths[{i}].cost"),
                    "must be a whole number of steps, 0 to 10^9".into(),
                ));
            }
            next[a].push(b);
            if !path.one_way {
                next[b].push(a);
            }
        }
        let Some(start) = &self.agent.place else {
            return Err(bad(
                "agent.place".into(),
                "the agent's place is needed with a navigation graph".into(),
            ));
        };
        let Some(&start) = places.get(start.as_str()) else {
            return Err(bad(
                "agent.place".into(),
                format!("`{start}` is not the name of a place"),
            ));
        };
        // Every place reached from the agent's and the agent's reached back from it, so
        // every place reaches every other.
        let reached = |next: &[Vec<usize>]| {
            let mut seen = vec![false; next.len()];
            let mut stack = vec![start];
            seen[start] = true;
            while let Some(p) = stack.pop() {
                for &q in &next[p] {
                    if !seen[q] {
                        seen[q] = true;
                        stack.push(q);
                    }
                }
            }
            seen
        };
        let mut back: Vec<Vec<usize>> = vec![Vec::new(); next.len()];
        for (p, qs) in next.iter().enumerate() {
            for &q in qs {
                back[q].push(p);
            }
        }
        for (seen, how) in [
            (reached(&next), "be reached from"),
            (reached(&back), "reach"),
        ] {
            if let Some(i) = seen.iter().position(|s| !s) {
                return Err(bad(
                    format!("navigation.places[{i}]"),
                    format!(
                        "`{}` cannot {how} the agent's place `{}`",
                        nav.places[i].name, nav.places[start].name
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Checks the scene against the object knowledge, for planning in the household
    /// domain: every type is known, and every state a node has is one its type can be in
    /// (only what opens is open, only toggleable things on, only sliceable ones sliced,
    /// only pickupable ones dirty, hot or cold). The error names the field
    /// (`nodes[3].open`).
    pub fn check_household(&self, knowledge: &Knowledge, file: &str) -> Result<(), Error> {
        let bad = |field: String, message: String| Error::Field {
            file: file.to_owned(),
            field,
            message,
        };
        for (i, n) in self.nodes.iter().enumerate() {
            let Some(entry) = knowledge.get(&n.type_name) else {
                return Err(bad(
                    format!("nodes[{i}].type"),
                    format!(
                        "unknown type `{}` (not in the object knowledge)",
                        n.type_name
                    ),
                ));
            };
            let pickupable = entry.has(knowledge::Property::Pickupable);
            let s = &n.state;
            for (field, value, allowed, what) in [
                (
                    "open",
                    s.open,
                    entry.has(knowledge::Property::Openable) && !pickupable,
                    "opens",
                ),
                (
                    "on",
                    s.on,
                    entry.has(knowledge::Property::Toggleable),
                    "switches on and off",
                ),
                (
                    "sliced",
                    s.sliced,
                    entry.has(knowledge::Property::Sliceable),
                    "can be sliced",
                ),
                ("dirty", s.dirty, pickupable, "can be picked up and washed"),
                ("hot", s.hot, pickupable, "can be picked up and heated"),
                ("cold", s.cold, pickupable, "can be picked up and cooled"),
            ] {
                if value.is_some() && !allowed {
                    return Err(bad(
                        format!("nodes[{i}].{field}"),
                        format!("`{}` is not something that {what}", n.type_name),
                    ));
                }
            }
        }
        Ok(())
    }
}

/// Reads an input file of this module (size-capped, see [`crate::input`]).
fn read(path: &std::path::Path) -> Result<String, Error> {
    crate::input::read_text(path, crate::input::MAX_INPUT_BYTES).map_err(|source| Error::Io {
        path: path.display().to_string(),
        source,
    })
}

/// `a -> b -> c -> a`, the middle of a long cycle left out.
fn abbreviate(names: &[&str]) -> String {
    if names.len() <= 8 {
        return names.join(" -> ");
    }
    format!(
        "{} -> ... -> {}",
        names[..4].join(" -> "),
        names[names.len() - 3..].join(" -> ")
    )
}

/// Errors of this module.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A file could not be read.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
    /// A CSV table is malformed.
    #[error("{file}:{line}:{column}: {message}")]
    Csv {
        /// The file (or `builtin`).
        file: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What is wrong.
        message: String,
    },
    /// A JSON document does not parse as the expected form.
    #[error("{file}: {message}")]
    Json {
        /// The file.
        file: String,
        /// What serde found, with line and column.
        message: String,
    },
    /// A field holds a value that is not allowed.
    #[error("{file}: {field}: {message}")]
    Field {
        /// The file.
        file: String,
        /// The field (`nodes[3].name`).
        field: String,
        /// What is wrong.
        message: String,
    },
    /// A CSV table lacks a needed column.
    #[error("{file}: missing column `{column}`")]
    MissingColumn {
        /// The file.
        file: String,
        /// The column's header.
        column: String,
    },
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene_json(parent: &str) -> String {
        format!(
            r#"{{"room": "Kitchen", "agent": {{"position": [0, 0.9, 0], "yaw": 0}},
               "nodes": [{{"name": "fridge_1", "type": "Fridge", "position": [0, 0.9, 1.5]}},
                         {{"name": "apple_1", "type": "Apple", "position": [0, 0.5, 1.5]{parent}}}]}}"#
        )
    }

    #[test]
    fn a_parent_names_another_node() {
        let s = Scene::from_json_str(&scene_json(r#", "parent": "fridge_1""#), "s.json").unwrap();
        assert_eq!(s.nodes[1].parent.as_deref(), Some("fridge_1"));
        assert_eq!(Scene::from_json_str(&s.to_json(), "again").unwrap(), s);
        let plain = Scene::from_json_str(&scene_json(""), "s.json").unwrap();
        assert_eq!(plain.nodes[1].parent, None);
        assert!(!plain.to_json().contains("parent"));
        let e = Scene::from_json_str(&scene_json(r#", "parent": "sink_1""#), "s.json")
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            "s.json: nodes[1].parent: `sink_1` is not the name of a node"
        );
        let e = Scene::from_json_str(&scene_json(r#", "parent": "apple_1""#), "s.json")
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            "s.json: nodes[1].parent: a node cannot be its own parent"
        );
    }

    /// Found by the scene_json fuzz target: a long number read back one bit off after
    /// writing (serde_json's default float parser), and one that large is no position.
    #[test]
    fn numbers_read_back_exactly_and_absurd_positions_are_refused() {
        let scene = |x: &str| {
            format!(
                r#"{{"room": "Bathroom", "agent": {{"position": [{x}, 1.5, 0], "yaw": 0}}, "nodes": []}}"#
            )
        };
        let s = Scene::from_json_str(&scene("0.30000000000000004"), "s.json").unwrap();
        assert_eq!(Scene::from_json_str(&s.to_json(), "again").unwrap(), s);
        let long = "2.2222222222262222222222222222222222222222222222222222222222222222222222222";
        let s = Scene::from_json_str(&scene(long), "s.json").unwrap();
        assert_eq!(Scene::from_json_str(&s.to_json(), "again").unwrap(), s);
        let huge = "22222222222262222222222222222222222222222222222222222222222222222222222220";
        let e = Scene::from_json_str(&scene(huge), "s.json")
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("s.json: agent: positions must be finite and within"),
            "{e}"
        );
    }

    #[test]
    fn parent_cycles_of_any_length_are_refused() {
        let node = |i: usize, parent: usize| {
            format!(
                r#"{{"name": "box_{i}", "type": "Box", "position": [0, 0, {i}], "parent": "box_{parent}"}}"#
            )
        };
        for n in [2, 3, 1000] {
            let mut nodes =
                vec![r#"{"name": "bed_1", "type": "Bed", "position": [1, 0, 0]}"#.to_string()];
            nodes.extend((0..n).map(|i| node(i, (i + 1) % n)));
            let text = format!(
                r#"{{"room": "Bedroom", "agent": {{"position": [0, 0.9, 0], "yaw": 0}}, "nodes": [{}]}}"#,
                nodes.join(",")
            );
            let e = Scene::from_json_str(&text, "s.json")
                .unwrap_err()
                .to_string();
            assert!(
                e.starts_with(&format!("s.json: nodes[1].parent: the parents form a cycle of {n} nodes: box_0 -> box_1")),
                "{e}"
            );
        }
        // A chain into a cycle names the cycle, not the chain.
        let text = r#"{"room": "Bedroom", "agent": {"position": [0, 0.9, 0], "yaw": 0}, "nodes": [
            {"name": "a", "type": "Box", "position": [0, 0, 0], "parent": "b"},
            {"name": "b", "type": "Box", "position": [0, 0, 0], "parent": "c"},
            {"name": "c", "type": "Box", "position": [0, 0, 0], "parent": "b"}]}"#;
        let e = Scene::from_json_str(text, "s.json")
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            "s.json: nodes[1].parent: the parents form a cycle of 2 nodes: b -> c -> b"
        );
    }
}
