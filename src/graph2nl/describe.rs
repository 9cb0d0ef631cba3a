//! Scene graph to text: the contexts the language model reads.
//!
//! - [`Context::Graph`] (the default): for a target type, every simple path from the
//!   agent to an instance of that type with at most `depth` edges, one line per path,
//!   each edge written `<distance> <pitch> <yaw> <node>` (or condensed `<dpy> <node>`)
//!   with the node's lower-case type name. Paths are sorted by their summed edge
//!   length, then by the type names along them, then by the instance names.
//! - [`Context::Full`]: one line per instance with the agent->instance relation, sorted
//!   by distance (then type name, then instance name).
//! - [`Context::Scene`]: the lower-case types present, deduplicated, sorted, separated
//!   by `, `.
//!
//! [`describe_targets`] writes the graph contexts of several types, one after the
//! other, in one frame. All are framed as `[<Room>=` ... `]`, with a line per entry:
//!
//! ```text
//! [Bathroom=
//! - closer below left sink near below back soapbar
//! - close below back toilet closer below back soapbar]
//! ```
//!
//! A [`Describer`] keeps its scratch buffers between calls, so describing many targets
//! allocates only the output text. Paths are enumerated backwards from the target
//! instances over the graph's precomputed incoming edges, so the work is bounded by the
//! paths that reach the target, not by the size of the scene. Simple paths can still be
//! exponentially many (receptacles that hold each other, a large depth), so one call
//! extends at most [`MAX_STEPS`] partial paths and keeps at most [`MAX_PATHS`] paths per
//! target; [`Describer::truncated`] says when a limit cut the enumeration short.
//!
//! ```
//! use roblm::graph2nl::describe::{describe_target, DescribeOptions, Form};
//! use roblm::scene::{Agent, Knowledge, Scene, SceneGraph, SceneNode, GraphOptions};
//! use nalgebra::Point3;
//! let scene = Scene {
//!     room: "Kitchen".into(),
//!     agent: Agent { position: Point3::new(0.0, 0.9, 0.0), yaw: 0.0, place: None },
//!     navigation: None,
//!     nodes: vec![
//!         SceneNode { name: "fridge_1".into(), type_name: "Fridge".into(), kind: None,
//!                     position: Point3::new(0.0, 0.9, 1.5), parent: None, state: Default::default() },
//!         SceneNode { name: "apple_1".into(), type_name: "Apple".into(), kind: None,
//!                     position: Point3::new(0.0, 0.5, 1.5), parent: None, state: Default::default() },
//!     ],
//! };
//! let g = SceneGraph::build(&scene, Knowledge::builtin(), &GraphOptions::default());
//! let options = DescribeOptions { form: Form::Condensed, ..DescribeOptions::default() };
//! assert_eq!(describe_target(&g, "Apple", &options), "[Kitchen=\n- eml fridge gnl apple]");
//! ```

use std::cmp::Ordering;

use petgraph::graph::{EdgeIndex, NodeIndex};

use super::relations::Relation;
use crate::scene::geometry::{snap, Spatial};
use crate::scene::SceneGraph;

/// The most paths one target's graph context keeps.
pub const MAX_PATHS: usize = 100_000;

/// The most partial paths one target's enumeration extends (about a second of work).
pub const MAX_STEPS: usize = 10_000_000;

/// Verbose words or condensed symbols.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Form {
    /// `closer below left sink`.
    #[default]
    Verbose,
    /// `fnk sink`.
    Condensed,
}

/// Which context to write.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[non_exhaustive]
pub enum Context {
    /// The paths from the agent to a target type.
    #[default]
    Graph,
    /// Every instance with its relation to the agent.
    Full,
    /// The types present.
    Scene,
}

/// Options of the text.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct DescribeOptions {
    /// Verbose or condensed.
    pub form: Form,
    /// The most edges on a path (graph context).
    pub depth: usize,
}

impl Default for DescribeOptions {
    fn default() -> Self {
        DescribeOptions {
            form: Form::Verbose,
            depth: 2,
        }
    }
}

/// One path from the agent to a target instance.
#[derive(Debug, Clone, PartialEq)]
pub struct Path {
    /// The edges from the agent on.
    pub edges: Vec<EdgeIndex>,
    /// The summed edge length in metres.
    pub distance: f64,
}

#[derive(Debug, Clone, Copy)]
struct PathRef {
    start: u32,
    len: u32,
    distance: f64,
}

/// Writes contexts, reusing its buffers between calls.
#[derive(Debug, Default, Clone)]
pub struct Describer {
    paths: Vec<PathRef>,
    edges: Vec<EdgeIndex>,
    nodes: Vec<NodeIndex>,
    back_edges: Vec<EdgeIndex>,
    frames: Vec<usize>,
    order: Vec<u32>,
    truncated: bool,
}

fn push_edge(out: &mut String, relation: Relation, label: &str, form: Form) {
    match form {
        Form::Verbose => relation.write_words(out),
        Form::Condensed => relation.write_symbols(out),
    }
    out.push(' ');
    out.push_str(label);
}

impl Describer {
    /// A describer with empty buffers.
    pub fn new() -> Describer {
        Describer::default()
    }

    /// True when [`MAX_PATHS`] or [`MAX_STEPS`] cut the last call's enumeration short
    /// (for any of its targets): its text lists the paths found before the limit.
    pub fn truncated(&self) -> bool {
        self.truncated
    }

    /// Finds the simple paths from the agent to the instances of `target` (any case)
    /// with at most `depth` edges, in the documented order.
    pub fn paths(&mut self, g: &SceneGraph, target: &str, depth: usize) -> Vec<Path> {
        self.collect(g, target, depth);
        self.order
            .iter()
            .map(|&i| {
                let p = self.paths[i as usize];
                Path {
                    edges: self.edges[p.start as usize..(p.start + p.len) as usize].to_vec(),
                    distance: p.distance,
                }
            })
            .collect()
    }

    /// Appends the graph context of `target` to `out`.
    pub fn describe_target_into(
        &mut self,
        g: &SceneGraph,
        target: &str,
        options: &DescribeOptions,
        out: &mut String,
    ) {
        self.describe_targets_into(g, &[target], options, out);
    }

    /// Appends one frame with the lines of each type of `targets` in turn (each type's
    /// lines in the documented order; a type absent from the scene adds none).
    pub fn describe_targets_into(
        &mut self,
        g: &SceneGraph,
        targets: &[&str],
        options: &DescribeOptions,
        out: &mut String,
    ) {
        out.push('[');
        out.push_str(g.room());
        out.push('=');
        let graph = g.graph();
        let mut truncated = false;
        for target in targets {
            self.collect(g, target, options.depth);
            truncated |= self.truncated;
            for &i in &self.order {
                let p = self.paths[i as usize];
                out.push_str("\n-");
                for &e in &self.edges[p.start as usize..(p.start + p.len) as usize] {
                    out.push(' ');
                    let target = graph.raw_edges()[e.index()].target();
                    push_edge(
                        out,
                        Relation::of(&graph[e]),
                        &g.node(target).label,
                        options.form,
                    );
                }
            }
        }
        self.truncated = truncated;
        out.push(']');
    }

    /// Appends the full context (every instance, agent->instance) to `out`.
    pub fn full_into(&mut self, g: &SceneGraph, form: Form, out: &mut String) {
        let agent = g.node(g.agent()).position;
        let yaw = g.agent_yaw();
        let spatial: Vec<(NodeIndex, Spatial)> = g
            .instances()
            .map(|n| (n, Spatial::between(&agent, &g.node(n).position, yaw)))
            .collect();
        let mut order: Vec<usize> = (0..spatial.len()).collect();
        order.sort_by(|&a, &b| {
            let (na, sa) = &spatial[a];
            let (nb, sb) = &spatial[b];
            sa.distance
                .total_cmp(&sb.distance)
                .then_with(|| g.node(*na).label.cmp(&g.node(*nb).label))
                .then_with(|| g.node(*na).name.cmp(&g.node(*nb).name))
        });
        out.push('[');
        out.push_str(g.room());
        out.push('=');
        for i in order {
            let (n, s) = &spatial[i];
            out.push_str("\n- ");
            push_edge(out, Relation::of(s), &g.node(*n).label, form);
        }
        out.push(']');
    }

    fn collect(&mut self, g: &SceneGraph, target: &str, depth: usize) {
        self.paths.clear();
        self.edges.clear();
        self.order.clear();
        self.truncated = false;
        let agent = g.agent();
        let graph = g.graph();
        let mut steps = 0usize;
        'targets: for &t in g.instances_of(target) {
            self.nodes.clear();
            self.back_edges.clear();
            self.frames.clear();
            self.nodes.push(t);
            self.frames.push(0);
            while let Some(pos) = self.frames.last_mut() {
                steps += 1;
                if steps > MAX_STEPS || self.paths.len() >= MAX_PATHS {
                    self.truncated = true;
                    log::warn!(
                        "graph context of `{target}`: more paths than the limits allow \
                         ({MAX_PATHS} paths, {MAX_STEPS} steps); the first {} found are kept",
                        self.paths.len()
                    );
                    break 'targets;
                }
                let Some(&x) = self.nodes.last() else { break };
                let into = g.incoming(x);
                if *pos >= into.len() || self.back_edges.len() >= depth {
                    self.frames.pop();
                    self.nodes.pop();
                    self.back_edges.pop();
                    continue;
                }
                let (source, e) = into[*pos];
                *pos += 1;
                if source == agent {
                    let start = self.edges.len();
                    self.edges.push(e);
                    self.edges.extend(self.back_edges.iter().rev());
                    let distance =
                        snap(self.edges[start..].iter().map(|&e| graph[e].distance).sum());
                    self.paths.push(PathRef {
                        start: start as u32,
                        len: (self.edges.len() - start) as u32,
                        distance,
                    });
                } else if self.back_edges.len() + 1 < depth && !self.nodes.contains(&source) {
                    self.nodes.push(source);
                    self.back_edges.push(e);
                    self.frames.push(0);
                }
            }
        }
        self.order.extend(0..self.paths.len() as u32);
        let (paths, edges) = (&self.paths, &self.edges);
        let targets = |p: &PathRef| {
            edges[p.start as usize..(p.start + p.len) as usize]
                .iter()
                .map(|e| g.node(graph.raw_edges()[e.index()].target()))
        };
        self.order.sort_by(|&a, &b| {
            let (pa, pb) = (&paths[a as usize], &paths[b as usize]);
            pa.distance
                .total_cmp(&pb.distance)
                .then_with(|| cmp_by(targets(pa), targets(pb), |n| n.label.as_str()))
                .then_with(|| cmp_by(targets(pa), targets(pb), |n| n.name.as_str()))
        });
    }
}

/// Lexicographic comparison of two sequences by a key.
fn cmp_by<'a, T: 'a, I: Iterator<Item = &'a T>>(
    a: I,
    b: I,
    key: impl Fn(&'a T) -> &'a str,
) -> Ordering {
    a.map(&key).cmp(b.map(&key))
}

/// The graph context of `target` (see the module doc).
pub fn describe_target(g: &SceneGraph, target: &str, options: &DescribeOptions) -> String {
    let mut out = String::new();
    Describer::new().describe_target_into(g, target, options, &mut out);
    out
}

/// The graph contexts of several types in one frame (see
/// [`Describer::describe_targets_into`]).
pub fn describe_targets(g: &SceneGraph, targets: &[&str], options: &DescribeOptions) -> String {
    let mut out = String::new();
    Describer::new().describe_targets_into(g, targets, options, &mut out);
    out
}

/// The full context: every instance with its relation to the agent.
pub fn full_context(g: &SceneGraph, form: Form) -> String {
    let mut out = String::new();
    Describer::new().full_into(g, form, &mut out);
    out
}

/// The scene context: `[Kitchen=apple, countertop, fridge]`.
pub fn scene_context(g: &SceneGraph) -> String {
    format!("[{}={}]", g.room(), g.labels().join(", "))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{Agent, GraphOptions, Knowledge, NodeKind, Scene, SceneNode};
    use nalgebra::Point3;

    fn node(name: &str, t: &str, p: [f64; 3]) -> SceneNode {
        SceneNode {
            name: name.into(),
            type_name: t.into(),
            kind: None,
            position: Point3::new(p[0], p[1], p[2]),
            parent: None,
            state: Default::default(),
        }
    }

    /// The paper's example: an agent facing +z at eye height in a bathroom, a sink
    /// just below and to its left, a toilet behind it and a bar of soap behind both.
    fn bathroom() -> Scene {
        Scene {
            room: "Bathroom".into(),
            navigation: None,
            agent: Agent {
                position: Point3::new(0.0, 1.5, 0.0),
                yaw: 0.0,
                place: None,
            },
            nodes: vec![
                node("toilet_1", "Toilet", [0.83, 0.31, -1.21]),
                node("sink_1", "Sink", [-0.03, 0.91, -0.02]),
                node("soapbar_1", "SoapBar", [0.33, 0.12, -1.95]),
                node("mirror_1", "Mirror", [-0.6, 1.8, 0.3]),
            ],
        }
    }

    fn graph(scene: &Scene, knowledge: bool) -> SceneGraph {
        let options = GraphOptions {
            knowledge,
            ..GraphOptions::default()
        };
        SceneGraph::build(scene, Knowledge::builtin(), &options)
    }

    #[test]
    fn paper_example_verbose_and_condensed() {
        let g = graph(&bathroom(), true);
        let verbose = describe_target(&g, "SoapBar", &DescribeOptions::default());
        assert_eq!(
            verbose,
            "[Bathroom=\n- closer below left sink near below back soapbar\n- close below back toilet closer below back soapbar]"
        );
        let condensed = DescribeOptions {
            form: Form::Condensed,
            ..DescribeOptions::default()
        };
        assert_eq!(
            describe_target(&g, "soapbar", &condensed),
            "[Bathroom=\n- fnk sink dnj soapbar\n- enj toilet fnj soapbar]"
        );
    }

    #[test]
    fn several_targets_share_one_frame_in_the_order_given() {
        let g = graph(&bathroom(), true);
        let condensed = DescribeOptions {
            form: Form::Condensed,
            ..DescribeOptions::default()
        };
        assert_eq!(
            describe_targets(&g, &["soapbar", "sofa", "sink"], &condensed),
            "[Bathroom=\n- fnk sink dnj soapbar\n- enj toilet fnj soapbar\n- fnk sink]"
        );
        assert_eq!(
            describe_targets(&g, &["soapbar"], &condensed),
            describe_target(&g, "soapbar", &condensed)
        );
        assert_eq!(describe_targets(&g, &[], &condensed), "[Bathroom=]");
    }

    #[test]
    fn depth_bounds_the_paths() {
        let g = graph(&bathroom(), true);
        let one = DescribeOptions {
            depth: 1,
            ..DescribeOptions::default()
        };
        assert_eq!(describe_target(&g, "SoapBar", &one), "[Bathroom=]");
        assert_eq!(
            describe_target(&g, "Sink", &one),
            "[Bathroom=\n- closer below left sink]"
        );
        let zero = DescribeOptions {
            depth: 0,
            ..DescribeOptions::default()
        };
        assert_eq!(describe_target(&g, "Sink", &zero), "[Bathroom=]");
        assert_eq!(
            describe_target(&g, "Sofa", &DescribeOptions::default()),
            "[Bathroom=]"
        );
    }

    #[test]
    fn without_knowledge_the_agent_reaches_each_node_directly() {
        let g = graph(&bathroom(), false);
        assert_eq!(
            describe_target(&g, "SoapBar", &DescribeOptions::default()),
            "[Bathroom=\n- near below back soapbar]"
        );
    }

    #[test]
    fn full_and_scene_contexts() {
        let g = graph(&bathroom(), true);
        assert_eq!(
            full_context(&g, Form::Verbose),
            "[Bathroom=\n- closer below left sink\n- closer above left mirror\n- close below back toilet\n- near below back soapbar]"
        );
        assert_eq!(
            full_context(&g, Form::Condensed),
            "[Bathroom=\n- fnk sink\n- fmk mirror\n- enj toilet\n- dnj soapbar]"
        );
        assert_eq!(
            scene_context(&g),
            "[Bathroom=mirror, sink, soapbar, toilet]"
        );
    }

    #[test]
    fn ties_break_by_type_names_then_instance_names() {
        // Two identical shelves and two counters at the same distances: order by the
        // type names along the path, then by instance names.
        let scene = Scene {
            room: "Kitchen".into(),
            navigation: None,
            agent: Agent {
                position: Point3::new(0.0, 0.0, 0.0),
                yaw: 0.0,
                place: None,
            },
            nodes: vec![
                node("shelf_b", "Shelf", [0.0, 0.0, 1.0]),
                node("shelf_a", "Shelf", [0.0, 0.0, -1.0]),
                node("counter", "CounterTop", [1.0, 0.0, 0.0]),
                node("mug", "Mug", [0.0, 0.0, 0.0]),
            ],
        };
        let g = graph(&scene, true);
        let mut d = Describer::new();
        let names: Vec<Vec<&str>> = d
            .paths(&g, "Mug", 2)
            .iter()
            .map(|p| {
                p.edges
                    .iter()
                    .map(|&e| {
                        g.node(g.graph().raw_edges()[e.index()].target())
                            .name
                            .as_str()
                    })
                    .collect()
            })
            .collect();
        assert_eq!(
            names,
            vec![
                vec!["counter", "mug"],
                vec!["shelf_a", "mug"],
                vec!["shelf_b", "mug"]
            ]
        );
    }

    #[test]
    fn paths_through_holding_objects_need_depth_three() {
        let scene = Scene {
            room: "Kitchen".into(),
            navigation: None,
            agent: Agent {
                position: Point3::new(0.0, 1.0, 0.0),
                yaw: 90.0,
                place: None,
            },
            nodes: vec![
                node("counter", "CounterTop", [2.5, 1.0, 0.0]),
                node("bowl", "Bowl", [2.5, 1.0, 0.0]),
                node("apple", "Apple", [2.5, 1.05, 0.0]),
            ],
        };
        // A purely vertical displacement has world bearing 0 (+z): for an agent facing
        // +x that is to its left.
        let g = graph(&scene, true);
        let three = DescribeOptions {
            depth: 3,
            form: Form::Condensed,
        };
        assert_eq!(
            describe_target(&g, "apple", &three),
            "[Kitchen=\n- dml countertop hmk apple\n- dml countertop hmk bowl hmk apple]"
        );
        assert_eq!(
            describe_target(&g, "apple", &DescribeOptions { depth: 2, ..three }),
            "[Kitchen=\n- dml countertop hmk apple]"
        );
    }

    #[test]
    fn thresholds_through_positions() {
        // An agent at the origin facing +z; one receptacle per case, alone in the scene.
        let word = |p: [f64; 3], yaw: f64| {
            let scene = Scene {
                room: "R".into(),
                navigation: None,
                agent: Agent {
                    position: Point3::new(0.0, 0.0, 0.0),
                    yaw,
                    place: None,
                },
                nodes: vec![SceneNode {
                    kind: Some(NodeKind::Receptacle),
                    ..node("x", "Shelf", p)
                }],
            };
            describe_target(&graph(&scene, true), "shelf", &DescribeOptions::default())
        };
        let line = |w: &str| format!("[R=\n- {w} shelf]");
        assert_eq!(word([0.0, 0.0, 5.0], 0.0), line("far above front"));
        assert_eq!(
            word([0.0, 0.0, 5.000_001], 0.0),
            line("distant above front")
        );
        assert_eq!(word([0.0, 0.0, 4.0], 0.0), line("reachable above front"));
        assert_eq!(word([0.0, 0.0, 3.0], 0.0), line("near above front"));
        assert_eq!(word([0.0, 0.0, 2.0], 0.0), line("close above front"));
        assert_eq!(word([0.0, 0.0, 1.0], 0.0), line("closer above front"));
        assert_eq!(word([0.0, 0.0, 0.5], 0.0), line("next above front"));
        assert_eq!(word([0.0, 0.0, 0.1], 0.0), line("in above front"));
        // 0.3 - 0.2 is 0.09999999999999998 in floating point: still exactly 0.1.
        assert_eq!(word([0.0, 0.0, 0.3 - 0.2], 0.0), line("in above front"));
        assert_eq!(word([0.0, -1e-6, 0.3], 0.0), line("next below front"));
        assert_eq!(word([1.0, 0.0, 1.0], 0.0), line("close above right"));
        assert_eq!(word([1.0, 0.0, -1.0], 0.0), line("close above back"));
        assert_eq!(word([-1.0, 0.0, -1.0], 0.0), line("close above left"));
        assert_eq!(word([-1.0, 0.0, 1.0], 0.0), line("close above front"));
        // The agent's heading turns the frame: facing +x, +z is to the left.
        assert_eq!(word([0.0, 0.0, 1.5], 90.0), line("close above left"));
        assert_eq!(word([1.5, 0.0, 0.0], 90.0), line("close above front"));
    }
}
