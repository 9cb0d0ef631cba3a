//! Scenes: the agent and the object/receptacle instances with their positions, the
//! scene graph over them (petgraph), and the AI2-THOR knowledge table.
//!
//! A [`Scene`] is the plain data (it is also the documented scene JSON); the scene
//! graph is built from it. [`knowledge`] holds the AI2-THOR object types.

mod csv;
pub mod knowledge;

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
    /// A CSV table lacks a needed column.
    #[error("{file}: missing column `{column}`")]
    MissingColumn {
        /// The file.
        file: String,
        /// The column's header.
        column: String,
    },
}
