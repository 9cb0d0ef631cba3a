//! Scenes: the agent and the object/receptacle instances with their positions, the
//! scene graph over them (petgraph), and the AI2-THOR knowledge table.
//!
//! A [`Scene`] is the plain data (it is also the documented scene JSON); the scene
//! graph is built from it. [`knowledge`] holds the AI2-THOR object types.

mod csv;
pub mod from_pddl;
pub mod geometry;
pub mod graph;
pub mod knowledge;

pub use graph::{GraphOptions, SceneGraph};

pub use knowledge::Knowledge;

use nalgebra::Point3;
use serde::{Deserialize, Serialize};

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
        let text =
            crate::input::read_text(path, crate::input::MAX_INPUT_BYTES).map_err(|source| {
                Error::Io {
                    path: path.display().to_string(),
                    source,
                }
            })?;
        Scene::from_json_str(&text, &path.display().to_string())
    }

    /// The scene as pretty JSON (the documented form).
    pub fn to_json(&self) -> String {
        // A Scene holds only strings, numbers and lists: serialising cannot fail.
        serde_json::to_string_pretty(self).unwrap_or_default()
    }

    /// Checks what the JSON schema cannot: unique names, non-empty types, finite numbers.
    pub fn check(&self, file: &str) -> Result<(), Error> {
        let bad = |field: String, message: String| Error::Field {
            file: file.to_owned(),
            field,
            message,
        };
        let finite = |p: &Point3<f64>| p.iter().all(|v| v.is_finite());
        if !finite(&self.agent.position) || !self.agent.yaw.is_finite() {
            return Err(bad(
                "agent".into(),
                "positions and yaw must be finite".into(),
            ));
        }
        let mut seen: std::collections::HashMap<&str, usize> = std::collections::HashMap::new();
        for (i, n) in self.nodes.iter().enumerate() {
            if n.type_name.trim().is_empty() {
                return Err(bad(format!("nodes[{i}].type"), "empty type".into()));
            }
            if !finite(&n.position) {
                return Err(bad(format!("nodes[{i}].position"), "must be finite".into()));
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
        Ok(())
    }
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
}
