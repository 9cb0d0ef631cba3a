//! How the planner writes the proposer's context for a scene: the Graph2NL text of the
//! requested mode, with the target type found in the goal sentence or given; and
//! [`ModelContext`], the mode and style a trained model was trained with.

use std::collections::BTreeSet;
use std::path::Path;

use crate::graph2nl::{
    describe_target, find_target, full_context, scene_context, DescribeOptions, Form, TargetMatch,
    TargetTable,
};
use crate::scene::{GraphOptions, Knowledge, Scene, SceneGraph};

use super::world::{ContextMode, GroundingContext, Refusal};
use super::Error;

/// The style of the context text; it must match what the model was trained on.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(default)]
pub struct ContextSource {
    /// Condensed symbols (`fnk sink`) instead of words (`closer below left sink`).
    pub condensed: bool,
    /// The most edges on a graph-context path.
    pub depth: usize,
    /// Domain-knowledge infusion in the scene graph.
    pub knowledge: bool,
}

impl Default for ContextSource {
    fn default() -> Self {
        ContextSource {
            condensed: false,
            depth: 2,
            knowledge: true,
        }
    }
}

impl ContextSource {
    /// The context of `mode` for `goal` in `scene`; `target` overrides the type found in
    /// the goal sentence. A refusal when the graph context has no target in the scene.
    pub fn context(
        &self,
        scene: &Scene,
        goal: &str,
        mode: ContextMode,
        target: Option<&str>,
    ) -> Result<GroundingContext, Refusal> {
        let scene_types: Vec<String> = scene
            .nodes
            .iter()
            .map(|n| n.type_name.to_ascii_lowercase())
            .collect::<BTreeSet<_>>()
            .into_iter()
            .collect();
        let mut out = GroundingContext {
            text: String::new(),
            target: None,
            scene_types,
        };
        if mode == ContextMode::None {
            return Ok(out);
        }
        let options = GraphOptions {
            knowledge: self.knowledge,
            ..Default::default()
        };
        let graph = SceneGraph::build(scene, Knowledge::builtin(), &options);
        let form = if self.condensed {
            Form::Condensed
        } else {
            Form::Verbose
        };
        out.text = match mode {
            ContextMode::None => String::new(),
            ContextMode::Scene => scene_context(&graph),
            ContextMode::Full => full_context(&graph, form),
            ContextMode::Graph => {
                let t = match target {
                    Some(t) => t.to_ascii_lowercase(),
                    None => {
                        let present: Vec<&str> =
                            scene.nodes.iter().map(|n| n.type_name.as_str()).collect();
                        match find_target(goal, &present, TargetTable::builtin()) {
                            TargetMatch::Found { type_name, .. } => type_name.to_ascii_lowercase(),
                            other => return Err(Refusal::new(other.to_string())),
                        }
                    }
                };
                let text = describe_target(
                    &graph,
                    &t,
                    &DescribeOptions {
                        form,
                        depth: self.depth,
                    },
                );
                out.target = Some(t);
                text
            }
        };
        Ok(out)
    }
}

/// The file of a model folder recording its [`ModelContext`] (written by `roblm train`).
pub const MODEL_CONTEXT_FILE: &str = "roblm.json";

/// The context a trained model reads: its mode and the [`ContextSource`] that wrote its
/// training contexts, as `roblm train` records them in the model folder's `roblm.json`
/// (other fields of that file are ignored here). Planning with the model should use both.
///
/// ```
/// use roblm::pipeline::{ContextMode, ModelContext};
/// let m: ModelContext = serde_json::from_str(r#"{"context": "graph"}"#).unwrap();
/// assert_eq!(m.context, ContextMode::Graph);
/// assert_eq!(m.context_source, roblm::pipeline::ContextSource::default());
/// ```
#[derive(Debug, Clone, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub struct ModelContext {
    /// The context mode of the training samples.
    pub context: ContextMode,
    /// How their context text was written.
    #[serde(default)]
    pub context_source: ContextSource,
}

impl ModelContext {
    /// Reads `dir/roblm.json`; `Ok(None)` when the folder has none.
    pub fn load(dir: &Path) -> Result<Option<Self>, Error> {
        let path = dir.join(MODEL_CONTEXT_FILE);
        if !path.is_file() {
            return Ok(None);
        }
        let bad = |message: String| Error::ModelFolder {
            path: path.display().to_string(),
            message,
        };
        let text = std::fs::read_to_string(&path).map_err(|e| bad(e.to_string()))?;
        serde_json::from_str(&text)
            .map(Some)
            .map_err(|e| bad(e.to_string()))
    }
}
