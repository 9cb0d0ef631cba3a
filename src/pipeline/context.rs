//! How the planner writes the proposer's context for a scene: the Graph2NL text of the
//! requested mode, with the target type found in the goal sentence or given (and, with
//! [`ContextSource::tools`], the tools the target's subgoals need in hand), optionally
//! refined by the user's first step instruction ([`ContextSource::refined_context`]),
//! and the text of a second mode the goal is read from ([`ContextSource::goal_mode`]),
//! which stands alone where the sentence's target is missing; and [`ModelContext`], the
//! mode and style a trained model was trained with.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Component, Path, PathBuf};

use crate::graph2nl::describe::describe_targets;
use crate::graph2nl::target::{find_mentions, words};
use crate::graph2nl::{
    find_target, full_context, scene_context, DescribeOptions, Form, TargetMatch, TargetTable,
};
use crate::scene::knowledge::Property;
use crate::scene::{GraphOptions, Knowledge, Scene, SceneGraph};

/// The types a held object must have to slice another (the household domain's
/// `SliceObject`: a `Knife` or a `ButterKnife`), lower-case.
pub const SLICING_TOOLS: [&str; 2] = ["knife", "butterknife"];

/// The tools a subgoal on `target` (any case) may need in hand, lower-case: the
/// [`SLICING_TOOLS`] when `knowledge` says the type can be sliced, else none.
pub fn tools_for(target: &str, knowledge: &Knowledge) -> &'static [&'static str] {
    if knowledge.has(target, Property::Sliceable) == Some(true) {
        &SLICING_TOOLS
    } else {
        &[]
    }
}

use super::world::{ContextMode, GroundingContext, Refusal};
use super::Error;

/// The style of the context text; it must match what the model was trained on.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(default)]
pub struct ContextSource {
    /// Which context a world writes for its proposer (the one the proposer was trained
    /// to read: a model folder records it, see [`ModelContext::source`]). Not part of
    /// the recorded source: `roblm.json` keeps it as `context`.
    #[serde(skip)]
    pub mode: ContextMode,
    /// Condensed symbols (`fnk sink`) instead of words (`closer below left sink`).
    pub condensed: bool,
    /// The most edges on a graph-context path.
    pub depth: usize,
    /// Domain-knowledge infusion in the scene graph.
    pub knowledge: bool,
    /// Objects whose receptacle the scene records hang from it alone
    /// ([`GraphOptions::placement`]): the context says where each instance is.
    pub placement: bool,
    /// The graph context also has the lines of the tools the target may need: the
    /// [`SLICING_TOOLS`] after a sliceable target's own lines.
    pub tools: bool,
    /// A second context a world writes beside the `mode` one, for a proposer that reads
    /// the goal from it ([`GroundingContext::goal_context`]; a model trained on that
    /// mode, in this source's style). `None`, or `mode` itself: none. Not recorded.
    #[serde(skip)]
    pub goal_mode: Option<ContextMode>,
}

impl Default for ContextSource {
    fn default() -> Self {
        ContextSource {
            mode: ContextMode::None,
            condensed: false,
            depth: 2,
            knowledge: true,
            placement: false,
            tools: false,
            goal_mode: None,
        }
    }
}

impl ContextSource {
    /// The same source writing the `mode` context.
    pub fn with_mode(mut self, mode: ContextMode) -> Self {
        self.mode = mode;
        self
    }

    /// The same source also writing the `mode` context for a goal reader
    /// ([`goal_mode`](Self::goal_mode)).
    pub fn with_goal_mode(mut self, mode: ContextMode) -> Self {
        self.goal_mode = Some(mode);
        self
    }

    /// The context of `mode` for `goal` in `scene`; `target` overrides the type found in
    /// the goal sentence. A refusal when the graph context has no target in the scene.
    /// With a [`goal_mode`](Self::goal_mode) other than `mode`, its text is the
    /// context's [`goal_context`](GroundingContext::goal_context), and a graph context
    /// without its target is no refusal where the sentence names something else of the
    /// scene ("a bowl on the table" where there is a vase and a table): the goal is then
    /// read from the goal context, the text is empty (what a graph model is trained on
    /// for such requests) and [`text_refused`](GroundingContext::text_refused) says why.
    /// A sentence that names nothing of the scene is refused whatever the modes.
    pub fn context(
        &self,
        scene: &Scene,
        goal: &str,
        mode: ContextMode,
        target: Option<&str>,
    ) -> Result<GroundingContext, Refusal> {
        // Each type with how many instances of it the scene has: a goal names no more.
        let mut counts: BTreeMap<String, u32> = BTreeMap::new();
        for n in &scene.nodes {
            *counts.entry(n.type_name.to_ascii_lowercase()).or_default() += 1;
        }
        let scene_types: Vec<String> = counts.keys().cloned().collect();
        let mut vocabulary = crate::household::goal_vocabulary(&scene_types, Knowledge::builtin());
        for (t, &n) in &counts {
            vocabulary.limit_instances(t, n);
        }
        let goal_vocabulary = Some(vocabulary);
        let goal_mode = self.goal_mode.filter(|&m| m != mode);
        // One scene graph for both texts, built only when a text needs it.
        let graph = (mode != ContextMode::None
            || goal_mode.is_some_and(|m| m != ContextMode::None))
        .then(|| {
            let options = GraphOptions {
                knowledge: self.knowledge,
                placement: self.placement,
                ..Default::default()
            };
            SceneGraph::build(scene, Knowledge::builtin(), &options)
        });
        let goal_context = match goal_mode {
            Some(m) => Some(self.mode_text(scene, graph.as_ref(), goal, m, target)?.0),
            None => None,
        };
        let (text, found, text_refused) =
            match self.mode_text(scene, graph.as_ref(), goal, mode, target) {
                Ok((text, found)) => (text, found, None),
                Err(refusal)
                    if goal_mode.is_some_and(|m| m != ContextMode::None)
                        && names_some_type_of(scene, goal) =>
                {
                    (String::new(), None, Some(refusal.reason))
                }
                Err(refusal) => return Err(refusal),
            };
        Ok(GroundingContext {
            text,
            target: found,
            scene_types,
            goal_vocabulary,
            goal_context,
            text_refused,
        })
    }

    /// The text of `mode` over `graph` (the scene's, `None` for [`ContextMode::None`]),
    /// and the target type it is about when it has one.
    fn mode_text(
        &self,
        scene: &Scene,
        graph: Option<&SceneGraph>,
        goal: &str,
        mode: ContextMode,
        target: Option<&str>,
    ) -> Result<(String, Option<String>), Refusal> {
        let Some(graph) = graph.filter(|_| mode != ContextMode::None) else {
            return Ok((String::new(), None));
        };
        let form = if self.condensed {
            Form::Condensed
        } else {
            Form::Verbose
        };
        Ok(match mode {
            ContextMode::None => (String::new(), None),
            ContextMode::Scene => (scene_context(graph), None),
            ContextMode::Full => (full_context(graph, form), None),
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
                let mut types = vec![t.as_str()];
                if self.tools {
                    types.extend(tools_for(&t, Knowledge::builtin()));
                }
                let text = describe_targets(
                    graph,
                    &types,
                    &DescribeOptions {
                        form,
                        depth: self.depth,
                    },
                );
                (text, Some(t))
            }
        })
    }

    /// The context of `mode` for `goal`, refined by the user's first step
    /// `instruction` (ALFRED's first `high_descs` line, "walk to the microwave"): where
    /// the goal sentence names no type of the scene, the graph context's target is the
    /// one the instruction names; and a graph context keeps only the paths through the
    /// first place the instruction names that some path passes, and not all of them do
    /// (the apple in the microwave, not the one on the counter). Other modes, and instructions that
    /// name no such place, give [`context`](Self::context) unchanged.
    pub fn refined_context(
        &self,
        scene: &Scene,
        goal: &str,
        instruction: &str,
        mode: ContextMode,
        target: Option<&str>,
    ) -> Result<GroundingContext, Refusal> {
        let mut out = match self.context(scene, goal, mode, target) {
            Ok(c) if c.text_refused.is_none() => c,
            first if mode == ContextMode::Graph && target.is_none() => {
                match self.context(scene, instruction, mode, None) {
                    Ok(c) if c.text_refused.is_none() => c,
                    _ => first?,
                }
            }
            first => first?,
        };
        if mode != ContextMode::Graph {
            return Ok(out);
        }
        let present: Vec<&str> = scene.nodes.iter().map(|n| n.type_name.as_str()).collect();
        let places: Vec<String> = find_mentions(instruction, &present, TargetTable::builtin())
            .into_iter()
            .map(|t| t.to_ascii_lowercase())
            .filter(|t| out.target.as_deref() != Some(t.as_str()))
            .collect();
        // The first place named that some path passes.
        for place in &places {
            let kept = keep_paths_through(&out.text, place);
            if kept != out.text {
                out.text = kept;
                break;
            }
        }
        Ok(out)
    }
}

/// Whether `sentence` names some type of `scene` (a place, a tool, anything): a
/// mention the target table resolves to a type there, or a word of four letters or
/// more that ends a type's name there ("table" by a coffee table, "lamps" by a floor
/// lamp).
fn names_some_type_of(scene: &Scene, sentence: &str) -> bool {
    let present: Vec<&str> = scene.nodes.iter().map(|n| n.type_name.as_str()).collect();
    if !find_mentions(sentence, &present, TargetTable::builtin()).is_empty() {
        return true;
    }
    let heads: BTreeSet<String> = present
        .iter()
        .filter_map(|t| {
            let start = t.rfind(|c: char| c.is_ascii_uppercase()).unwrap_or(0);
            let head = t[start..].to_ascii_lowercase();
            (head.len() >= 4).then_some(head)
        })
        .collect();
    words(sentence)
        .iter()
        .any(|w| heads.contains(w) || w.strip_suffix('s').is_some_and(|one| heads.contains(one)))
}

/// A graph context (`[Room=\n- path\n- path]`) kept to the paths that name `place`
/// (as a whole word); unchanged when none does.
pub fn keep_paths_through(text: &str, place: &str) -> String {
    let Some(body) = text.strip_suffix(']') else {
        return text.to_string();
    };
    let mut parts = body.split("\n-");
    let head = parts.next().unwrap_or_default();
    let paths: Vec<&str> = parts.collect();
    let kept: Vec<&str> = paths
        .iter()
        .copied()
        .filter(|p| p.split_whitespace().any(|w| w == place))
        .collect();
    if kept.is_empty() || kept.len() == paths.len() {
        return text.to_string();
    }
    let mut out = head.to_string();
    for p in kept {
        out.push_str("\n-");
        out.push_str(p);
    }
    out.push(']');
    out
}

/// The file of a model folder recording its [`ModelContext`] (written by `roblm train`).
pub const MODEL_CONTEXT_FILE: &str = "roblm.json";

/// The file of a model folder recording how it was trained (written by `roblm train`).
const TRAINING_RECORD_FILE: &str = "training.json";

/// The context a trained model reads: its mode and the [`ContextSource`] that wrote its
/// training contexts, as `roblm train` records them in the model folder's `roblm.json`
/// (other fields of that file are ignored here). Planning with the model should use both.
/// The file may also name the goal reader the model plans with
/// ([`goal_reader_in`](Self::goal_reader_in)) and a model that reads the goal for it
/// ([`goal_model_in`](Self::goal_model_in)), which `roblm plan` and `roblm eval` load
/// unless told otherwise.
///
/// ```
/// use roblm::pipeline::{ContextMode, ModelContext};
/// use std::path::Path;
/// let m: ModelContext = serde_json::from_str(r#"{"context": "graph"}"#).unwrap();
/// assert_eq!(m.context, ContextMode::Graph);
/// assert_eq!(m.context_source, roblm::pipeline::ContextSource::default());
/// assert_eq!(m.goal_reader_in(Path::new("models/gpt2-graph")), None);
/// let m: ModelContext =
///     serde_json::from_str(r#"{"context": "graph", "goal_reader": "../goal-reader"}"#).unwrap();
/// assert_eq!(
///     m.goal_reader_in(Path::new("models/gpt2-graph")),
///     Some(Path::new("models/goal-reader").to_path_buf())
/// );
/// ```
#[derive(Debug, Clone, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub struct ModelContext {
    /// The context mode of the training samples.
    pub context: ContextMode,
    /// How their context text was written.
    #[serde(default)]
    pub context_source: ContextSource,
    /// The goal reader (a folder with `goal-reader.json`) that re-ranks this model's
    /// candidates when it plans, as written in the file: a path relative to the model
    /// folder, or absolute. `roblm train` writes none; a model's maker adds it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub goal_reader: Option<PathBuf>,
    /// A model folder whose GPT-2 reads the request's goal for this model, which then
    /// writes the subgoals for the goals read
    /// ([`GoalFirstProposer`](crate::subgoal::GoalFirstProposer)), as written in the
    /// file (relative to the model folder, or absolute). The goal model's own goal
    /// reader re-ranks its goals; its own goal model is not followed. `roblm train`
    /// writes none; a model's maker adds it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub goal_model: Option<PathBuf>,
}

impl ModelContext {
    /// The source a world writes this model's contexts with: its recorded style and
    /// its context mode.
    pub fn source(&self) -> ContextSource {
        self.context_source.clone().with_mode(self.context)
    }

    /// Where the goal reader named for a model in `dir` is: a relative path is taken
    /// from `dir`, with `dir/../x` written `x` (so reports name `models/goal-reader`,
    /// not `models/gpt2-graph/../goal-reader`). `None` when the file names none.
    pub fn goal_reader_in(&self, dir: &Path) -> Option<PathBuf> {
        self.goal_reader
            .as_deref()
            .map(|reader| folded(&dir.join(reader)))
    }

    /// Where the goal model named for a model in `dir` is, found as
    /// [`goal_reader_in`](Self::goal_reader_in) finds the reader. `None` when the file
    /// names none.
    pub fn goal_model_in(&self, dir: &Path) -> Option<PathBuf> {
        self.goal_model
            .as_deref()
            .map(|model| folded(&dir.join(model)))
    }

    /// What the model folder `dir` records: its `roblm.json`; for a folder without one,
    /// the context mode its `training.json` names (folders trained before `roblm.json`
    /// was written), else the default (no context). `training.json` only informs, so one
    /// that cannot be read is left out; a `roblm.json` that cannot be read is an error.
    pub fn of_folder(dir: &Path) -> Result<Self, Error> {
        if let Some(recorded) = Self::load(dir)? {
            return Ok(recorded);
        }
        let context = std::fs::read_to_string(dir.join(TRAINING_RECORD_FILE))
            .ok()
            .and_then(|text| serde_json::from_str::<serde_json::Value>(&text).ok())
            .and_then(|record| record.get("context")?.as_str()?.parse().ok())
            .unwrap_or_default();
        Ok(ModelContext {
            context,
            ..ModelContext::default()
        })
    }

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

/// `path` with `.` dropped and each `name/..` pair removed, without asking the file
/// system (a link's `..` is not followed): the path as a reader would write it.
fn folded(path: &Path) -> PathBuf {
    let mut out: Vec<Component> = Vec::new();
    for part in path.components() {
        match part {
            Component::CurDir => {}
            Component::ParentDir if matches!(out.last(), Some(Component::Normal(_))) => {
                out.pop();
            }
            Component::ParentDir if matches!(out.last(), Some(Component::RootDir)) => {}
            other => out.push(other),
        }
    }
    if out.is_empty() {
        return PathBuf::from(".");
    }
    out.iter().collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{Agent, SceneNode};
    use nalgebra::Point3;

    fn kitchen() -> Scene {
        let node = |name: &str, t: &str, x: f64, parent: Option<&str>| SceneNode {
            name: name.into(),
            type_name: t.into(),
            kind: None,
            position: Point3::new(x, 0.9, 1.0),
            parent: parent.map(str::to_owned),
            state: Default::default(),
        };
        Scene {
            room: "Kitchen".into(),
            navigation: None,
            agent: Agent {
                position: Point3::new(0.0, 0.9, 0.0),
                yaw: 0.0,
                place: None,
            },
            nodes: vec![
                node("counter", "CounterTop", 0.0, None),
                node("table", "DiningTable", 2.0, None),
                node("apple", "Apple", 0.1, Some("counter")),
                node("knife", "Knife", 2.1, Some("table")),
                node("mug", "Mug", 2.2, Some("table")),
            ],
        }
    }

    fn lines(source: &ContextSource, target: &str) -> Vec<String> {
        let c = source
            .context(&kitchen(), "", ContextMode::Graph, Some(target))
            .unwrap_or_else(|r| panic!("{r:?}"));
        c.text
            .lines()
            .skip(1)
            .map(|l| {
                let words: Vec<&str> = l.trim_end_matches(']').split(' ').collect();
                // "- <rel> <receptacle> <rel> <object>": receptacle and object.
                format!("{} {}", words[2], words[words.len() - 1])
            })
            .collect()
    }

    #[test]
    fn placement_and_tools_shape_the_graph_context() {
        let plain = ContextSource {
            condensed: true,
            ..ContextSource::default()
        };
        // Knowledge alone: the apple could be on the counter or the table.
        assert_eq!(
            lines(&plain, "apple"),
            ["countertop apple", "diningtable apple"]
        );
        let placed = ContextSource {
            placement: true,
            ..plain.clone()
        };
        assert_eq!(lines(&placed, "apple"), ["countertop apple"]);
        let tools = ContextSource {
            tools: true,
            ..placed.clone()
        };
        // A sliceable target brings the knives (the butter knife is absent).
        assert_eq!(
            lines(&tools, "apple"),
            ["countertop apple", "diningtable knife"]
        );
        // A mug cannot be sliced: no tools.
        assert_eq!(lines(&tools, "mug"), ["diningtable mug"]);
        assert_eq!(tools_for("Apple", Knowledge::builtin()), SLICING_TOOLS);
        assert!(tools_for("Mug", Knowledge::builtin()).is_empty());
        assert!(tools_for("Unobtainium", Knowledge::builtin()).is_empty());
    }

    #[test]
    fn a_goal_mode_writes_its_context_beside_the_main_one() {
        let graph = ContextSource {
            condensed: true,
            ..ContextSource::default()
        };
        let alone = graph
            .context(&kitchen(), "chill the apple", ContextMode::Graph, None)
            .unwrap();
        assert_eq!(alone.goal_context, None);
        let both = graph
            .clone()
            .with_goal_mode(ContextMode::Scene)
            .context(&kitchen(), "chill the apple", ContextMode::Graph, None)
            .unwrap();
        assert_eq!(both.text, alone.text);
        assert_eq!(both.target.as_deref(), Some("apple"));
        let scene = graph
            .context(&kitchen(), "chill the apple", ContextMode::Scene, None)
            .unwrap();
        assert_eq!(both.goal_context.as_deref(), Some(scene.text.as_str()));
        assert!(scene.text.starts_with("[Kitchen="), "{}", scene.text);
        // The goal mode the same as the main one, or none at all: no second text.
        for goal_mode in [ContextMode::Graph, ContextMode::None] {
            let c = graph
                .clone()
                .with_goal_mode(goal_mode)
                .context(&kitchen(), "chill the apple", ContextMode::Graph, None)
                .unwrap();
            let want = (goal_mode == ContextMode::None).then(String::new);
            assert_eq!(c.goal_context, want);
        }
        // The main context's refusal is the request's, whatever the goal mode.
        assert!(graph
            .with_goal_mode(ContextMode::Scene)
            .context(&kitchen(), "dance", ContextMode::Graph, None)
            .is_err());
    }

    #[test]
    fn a_missing_target_leaves_the_goal_to_the_goal_context() {
        let graph = ContextSource {
            condensed: true,
            ..ContextSource::default()
        };
        let goal = "put the bowl on the table";
        // Without a goal mode the graph context's refusal is the request's.
        let Err(refusal) = graph.context(&kitchen(), goal, ContextMode::Graph, None) else {
            panic!("no bowl, yet a graph context");
        };
        assert_eq!(refusal.reason, "no bowl in this scene");
        let both = graph.clone().with_goal_mode(ContextMode::Scene);
        let c = both
            .context(&kitchen(), goal, ContextMode::Graph, None)
            .unwrap();
        assert_eq!(c.text, "");
        assert_eq!(c.target, None);
        assert_eq!(c.text_refused.as_deref(), Some("no bowl in this scene"));
        let scene = graph
            .context(&kitchen(), goal, ContextMode::Scene, None)
            .unwrap();
        assert_eq!(c.goal_context.as_deref(), Some(scene.text.as_str()));
        assert!(c.goal_vocabulary.is_some());
        // "table" names the coffee table, which the target table does not link it to.
        let mut coffee = kitchen();
        coffee.nodes[1].type_name = "CoffeeTable".into();
        let c = both
            .context(&coffee, "place a bowl on a table", ContextMode::Graph, None)
            .unwrap();
        assert_eq!(c.text_refused.as_deref(), Some("no bowl in this scene"));
        // A sentence naming nothing of the scene is refused all the same, and an
        // instruction that names the target gives the graph context back.
        assert!(both
            .context(
                &kitchen(),
                "put the bowl on the sofa",
                ContextMode::Graph,
                None
            )
            .is_err());
        let refined = both
            .refined_context(
                &kitchen(),
                goal,
                "pick up the mug",
                ContextMode::Graph,
                None,
            )
            .unwrap();
        assert_eq!(refined.target.as_deref(), Some("mug"));
        assert_eq!(refined.text_refused, None);
    }

    #[test]
    fn goals_name_no_more_instances_than_the_scene_has() {
        use crate::goal::GoalGrammar;
        use crate::subgoal::PrefixState;
        let mut scene = kitchen();
        let mut second = scene.nodes[4].clone();
        second.name = "mug_2".into();
        scene.nodes.push(second);
        let c = ContextSource::default()
            .context(&scene, "chill the apple", ContextMode::Scene, None)
            .unwrap();
        let vocabulary = c.goal_vocabulary.unwrap();
        assert_eq!(vocabulary.most_instances.get("apple"), Some(&1));
        assert_eq!(vocabulary.most_instances.get("mug"), Some(&2));
        let g = GoalGrammar::new(vocabulary);
        assert_eq!(g.check("isCool(mug) isCool(mug#2)"), PrefixState::Complete);
        assert_eq!(g.check("isCool(apple) isCool(apple#"), PrefixState::Invalid);
    }

    #[test]
    fn the_first_instruction_keeps_the_paths_through_the_place_it_names() {
        // Knowledge alone: the apple could be on the counter or the table.
        let plain = ContextSource::default();
        let refined = |goal: &str, instruction: &str| {
            plain
                .refined_context(&kitchen(), goal, instruction, ContextMode::Graph, None)
                .unwrap_or_else(|r| panic!("{r:?}"))
        };
        let both = plain
            .context(&kitchen(), "chill an apple", ContextMode::Graph, None)
            .unwrap_or_else(|r| panic!("{r:?}"));
        assert_eq!(both.text.lines().count(), 3, "{}", both.text);
        let table = refined("chill an apple", "walk over to the dining table");
        assert_eq!(table.text.lines().count(), 2, "{}", table.text);
        assert!(table.text.contains("diningtable") && table.text.ends_with(']'));
        assert!(!table.text.contains("countertop"), "{}", table.text);
        assert_eq!(table.target.as_deref(), Some("apple"));
        // A place no path passes, or the target itself, changes nothing.
        assert_eq!(refined("chill an apple", "turn to the mug").text, both.text);
        assert_eq!(refined("chill an apple", "grab the apple").text, both.text);
        assert_eq!(refined("chill an apple", "turn around").text, both.text);
        // A goal naming nothing of the scene takes its target from the instruction.
        let mug = refined("make it cold", "pick up the mug on the table");
        assert_eq!(mug.target.as_deref(), Some("mug"));
        assert!(plain
            .refined_context(
                &kitchen(),
                "make it cold",
                "turn around",
                ContextMode::Graph,
                None
            )
            .is_err());
        // Other modes are left alone.
        let scene = plain
            .refined_context(
                &kitchen(),
                "chill an apple",
                "go to the table",
                ContextMode::Scene,
                None,
            )
            .unwrap_or_else(|r| panic!("{r:?}"));
        assert!(scene.text.contains("countertop"), "{}", scene.text);
        assert_eq!(keep_paths_through("no brackets", "x"), "no brackets");
    }

    #[test]
    fn old_model_files_read_with_the_new_options_off() {
        let m: ModelContext = serde_json::from_str(
            r#"{"context": "graph", "context_source": {"condensed": true, "depth": 2, "knowledge": true}}"#,
        )
        .unwrap_or_else(|e| panic!("{e}"));
        assert!(!m.context_source.placement && !m.context_source.tools);
        assert!(m.context_source.condensed);
        assert_eq!(m.goal_reader, None);
        assert_eq!(m.goal_model, None);
    }

    #[test]
    fn a_named_goal_reader_is_found_from_the_model_folder() {
        let named = |reader: &str, dir: &str| {
            let m = ModelContext {
                goal_reader: Some(PathBuf::from(reader)),
                ..Default::default()
            };
            m.goal_reader_in(Path::new(dir))
        };
        let p = |s: &str| Some(PathBuf::from(s));
        assert_eq!(
            named("../goal-reader", "models/gpt2-graph"),
            p("models/goal-reader")
        );
        assert_eq!(
            named("../goal-reader", "./models/gpt2-graph/"),
            p("models/goal-reader")
        );
        assert_eq!(named("reader", "/opt/m"), p("/opt/m/reader"));
        assert_eq!(named("/srv/reader", "models/m"), p("/srv/reader"));
        assert_eq!(named("../../r", "m"), p("../r"));
        assert_eq!(named("../r", "/m"), p("/r"));
        assert_eq!(named("../../r", "/m"), p("/r"));
        assert_eq!(named("..", "m"), p("."));
        // Written back only when named: files without one stay as they were.
        let text = serde_json::to_string(&ModelContext::default()).unwrap_or_default();
        assert!(!text.contains("goal_reader"), "{text}");
        assert!(!text.contains("goal_model"), "{text}");
        let m: ModelContext = serde_json::from_str(r#"{"context": "graph", "goal_model": "../s"}"#)
            .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(m.goal_model_in(Path::new("models/g")), p("models/s"));
        assert_eq!(m.goal_reader_in(Path::new("models/g")), None);
    }

    #[test]
    fn a_folder_without_roblm_json_reads_its_training_record() {
        let dir = tempfile::tempdir().unwrap();
        assert_eq!(
            ModelContext::of_folder(dir.path()).unwrap(),
            ModelContext::default()
        );
        let training = dir.path().join(TRAINING_RECORD_FILE);
        std::fs::write(&training, r#"{"context": "scene", "epochs": 2}"#).unwrap();
        assert_eq!(
            ModelContext::of_folder(dir.path()).unwrap().context,
            ContextMode::Scene
        );
        // Only informs: an unreadable record is left out.
        std::fs::write(&training, "{").unwrap();
        assert_eq!(
            ModelContext::of_folder(dir.path()).unwrap(),
            ModelContext::default()
        );
        // roblm.json wins, and one that cannot be read is an error naming it.
        let card = dir.path().join(MODEL_CONTEXT_FILE);
        std::fs::write(&card, r#"{"context": "graph", "goal_reader": "../r"}"#).unwrap();
        let m = ModelContext::of_folder(dir.path()).unwrap();
        assert_eq!(m.context, ContextMode::Graph);
        assert_eq!(m.goal_reader, Some(PathBuf::from("../r")));
        std::fs::write(&card, r#"{"context": "sideways"}"#).unwrap();
        let e = ModelContext::of_folder(dir.path()).unwrap_err().to_string();
        assert!(e.contains("roblm.json") && e.contains("sideways"), "{e}");
    }
}
