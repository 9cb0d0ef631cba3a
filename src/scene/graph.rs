//! The scene graph (petgraph): an agent node and one node per object/receptacle
//! instance; each directed edge carries the [`Spatial`] relation between its ends.
//!
//! Which edges exist depends on [`GraphOptions::knowledge`]:
//! - with knowledge infusion, the agent connects to every receptacle, and every node
//!   whose type is a receptacle (furniture, but also a bowl or a mug) connects to the
//!   objects whose type lists that receptacle type as a default compatible receptacle;
//! - without it, the agent connects to every node.
//!
//! With [`GraphOptions::orphans_to_agent`] (the default), an object that no receptacle
//! of the scene can hold (its type is unknown to the table, or none of its receptacles
//! is present) connects to the agent directly, and so does one whose holders the agent
//! cannot reach (boxes that only boxes hold, parents in a cycle): every instance has a
//! path.
//!
//! With [`GraphOptions::placement`] (and knowledge), an object whose
//! [`SceneNode::parent`](super::SceneNode::parent) is known connects to that parent
//! alone: the graph says where it is instead of everywhere it could be. Objects without
//! a parent keep the knowledge edges.
//!
//! Construction precomputes, per node, the list of incoming edges and, per lower-case
//! type name, the instances: describing a target walks these arrays backwards from the
//! target instances and allocates nothing per node.
//!
//! ```
//! use roblm::scene::{Agent, Knowledge, Scene, SceneNode};
//! use roblm::scene::graph::{GraphOptions, SceneGraph};
//! use nalgebra::Point3;
//! let node = |name: &str, t: &str, x: f64| SceneNode {
//!     name: name.into(), type_name: t.into(), kind: None, position: Point3::new(x, 0.5, 1.0),
//!     parent: None,
//!     state: Default::default(),
//! };
//! let scene = Scene {
//!     room: "Bathroom".into(),
//!     agent: Agent { position: Point3::new(0.0, 0.9, 0.0), yaw: 0.0, place: None },
//!     navigation: None,
//!     nodes: vec![node("sink_1", "Sink", 0.0), node("soapbar_1", "SoapBar", 0.2)],
//! };
//! let g = SceneGraph::build(&scene, Knowledge::builtin(), &GraphOptions::default());
//! assert_eq!(g.graph().edge_count(), 2); // agent -> sink -> soapbar
//! assert_eq!(g.instances_of("soapbar").len(), 1);
//! ```

use std::collections::HashMap;

use nalgebra::Point3;
use petgraph::graph::{DiGraph, EdgeIndex, NodeIndex};

use super::geometry::Spatial;
use super::knowledge::{Knowledge, Property};
use super::{NodeKind, Scene};

/// How the edges are chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GraphOptions {
    /// Domain knowledge infusion (see the module doc); `false` connects the agent to
    /// every node and nothing else.
    pub knowledge: bool,
    /// With knowledge: connect objects that no receptacle of the scene can hold to the
    /// agent directly.
    pub orphans_to_agent: bool,
    /// With knowledge: an object with a known parent connects to its parent only.
    pub placement: bool,
}

impl Default for GraphOptions {
    fn default() -> Self {
        GraphOptions {
            knowledge: true,
            orphans_to_agent: true,
            placement: false,
        }
    }
}

/// What a node of the graph is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Role {
    /// The agent (the only node without incoming edges).
    Agent,
    /// An object or receptacle instance.
    Instance(NodeKind),
}

/// A node: the agent or an instance.
#[derive(Debug, Clone, PartialEq)]
pub struct GraphNode {
    /// Instance name (`agent` for the agent).
    pub name: String,
    /// AI2-THOR type (`SoapBar`; `Agent` for the agent).
    pub type_name: String,
    /// The lower-case type name, as the text writes it (`soapbar`).
    pub label: String,
    /// Agent or instance kind (resolved: never missing).
    pub role: Role,
    /// Position in metres.
    pub position: Point3<f64>,
}

/// The scene graph with its precomputed adjacency.
#[derive(Debug, Clone)]
pub struct SceneGraph {
    room: String,
    agent_yaw: f64,
    graph: DiGraph<GraphNode, Spatial>,
    agent: NodeIndex,
    /// `incoming[in_start[n]..in_start[n + 1]]` are the (source, edge) pairs into `n`.
    in_start: Vec<u32>,
    incoming: Vec<(NodeIndex, EdgeIndex)>,
    /// Lower-case type name -> instances, in scene order.
    by_label: HashMap<String, Vec<NodeIndex>>,
}

impl SceneGraph {
    /// Builds the graph of `scene`. `knowledge` gives the kinds of nodes whose kind the
    /// scene leaves open (pickupable types are objects, the rest, unknown types
    /// included, receptacles) and, with infusion, which receptacle holds what.
    pub fn build(scene: &Scene, knowledge: &Knowledge, options: &GraphOptions) -> SceneGraph {
        let mut graph: DiGraph<GraphNode, Spatial> =
            DiGraph::with_capacity(scene.nodes.len() + 1, 2 * scene.nodes.len());
        let agent = graph.add_node(GraphNode {
            name: "agent".to_owned(),
            type_name: "Agent".to_owned(),
            label: "agent".to_owned(),
            role: Role::Agent,
            position: scene.agent.position,
        });
        let mut by_label: HashMap<String, Vec<NodeIndex>> = HashMap::new();
        let mut by_name: HashMap<&str, NodeIndex> = HashMap::new();
        let mut parents: Vec<(NodeIndex, &str)> = Vec::new();
        for node in &scene.nodes {
            let entry = knowledge.get(&node.type_name);
            let kind = node.kind.unwrap_or_else(|| match entry {
                Some(t) => t.default_kind(),
                None => {
                    log::warn!(
                        "{}: type `{}` is not in the knowledge table; taken as a receptacle",
                        node.name,
                        node.type_name
                    );
                    NodeKind::Receptacle
                }
            });
            let label = node.type_name.to_ascii_lowercase();
            let index = graph.add_node(GraphNode {
                name: node.name.clone(),
                type_name: node.type_name.clone(),
                label: label.clone(),
                role: Role::Instance(kind),
                position: node.position,
            });
            by_label.entry(label).or_default().push(index);
            if options.placement {
                by_name.insert(node.name.as_str(), index);
                if let Some(parent) = &node.parent {
                    parents.push((index, parent.as_str()));
                }
            }
        }
        // Known parents (collected with placement only): object -> its parent node.
        let mut parent_of: HashMap<NodeIndex, NodeIndex> = HashMap::new();
        for (child, parent) in parents {
            match by_name.get(parent) {
                Some(&p) if p != child => {
                    parent_of.insert(child, p);
                }
                _ => log::warn!(
                    "{}: parent `{parent}` is not another node of the scene; ignored",
                    graph[child].name
                ),
            }
        }
        let yaw = scene.agent.yaw;
        let connect = |graph: &mut DiGraph<GraphNode, Spatial>, u: NodeIndex, v: NodeIndex| {
            let s = Spatial::between(&graph[u].position, &graph[v].position, yaw);
            graph.add_edge(u, v, s);
        };
        let instances: Vec<NodeIndex> = graph.node_indices().filter(|&n| n != agent).collect();
        if !options.knowledge {
            for &v in &instances {
                connect(&mut graph, agent, v);
            }
        } else {
            for &v in &instances {
                if graph[v].role == Role::Instance(NodeKind::Receptacle) {
                    connect(&mut graph, agent, v);
                }
            }
            // Holders: receptacle nodes, and objects whose type is a receptacle.
            let mut holders: HashMap<&str, Vec<NodeIndex>> = HashMap::new();
            for &u in &instances {
                if graph[u].role == Role::Instance(NodeKind::Receptacle)
                    || knowledge.has(&graph[u].type_name, Property::Receptacle) == Some(true)
                {
                    holders.entry(graph[u].label.as_str()).or_default().push(u);
                }
            }
            // The holders of each object type, found once per type.
            let mut holders_of: HashMap<&str, Vec<NodeIndex>> = HashMap::new();
            let mut pending: Vec<(NodeIndex, NodeIndex)> = Vec::new();
            for &v in &instances {
                if graph[v].role != Role::Instance(NodeKind::Object) {
                    continue;
                }
                if let Some(&p) = parent_of.get(&v) {
                    pending.push((p, v));
                    continue;
                }
                let label = graph[v].label.as_str();
                let found = holders_of.entry(label).or_insert_with(|| {
                    let Some(t) = knowledge.get(label) else {
                        return Vec::new();
                    };
                    let mut found = Vec::new();
                    for r in &t.compatible_receptacles {
                        if let Some(us) = holders.get(r.to_ascii_lowercase().as_str()) {
                            found.extend_from_slice(us);
                        }
                    }
                    found
                });
                let mut held = false;
                for &u in found.iter().filter(|&&u| u != v) {
                    pending.push((u, v));
                    held = true;
                }
                if !held && options.orphans_to_agent {
                    pending.push((agent, v));
                }
            }
            for (u, v) in pending {
                connect(&mut graph, u, v);
            }
            if options.orphans_to_agent {
                // Holders that only hold each other (a box in a box in a box...) are
                // out of the agent's reach: connect their objects to the agent too.
                let mut reached = vec![false; graph.node_count()];
                let mut stack = vec![agent];
                reached[agent.index()] = true;
                while let Some(u) = stack.pop() {
                    for v in graph.neighbors(u) {
                        if !reached[v.index()] {
                            reached[v.index()] = true;
                            stack.push(v);
                        }
                    }
                }
                for &v in &instances {
                    if !reached[v.index()] {
                        connect(&mut graph, agent, v);
                    }
                }
            }
        }
        // Incoming adjacency in compressed rows.
        let n = graph.node_count();
        let mut in_start = vec![0u32; n + 1];
        for e in graph.raw_edges() {
            in_start[e.target().index() + 1] += 1;
        }
        for i in 0..n {
            in_start[i + 1] += in_start[i];
        }
        let mut fill: Vec<u32> = in_start[..n].to_vec();
        let mut incoming = vec![(agent, EdgeIndex::new(0)); graph.edge_count()];
        for (i, e) in graph.raw_edges().iter().enumerate() {
            let slot = &mut fill[e.target().index()];
            incoming[*slot as usize] = (e.source(), EdgeIndex::new(i));
            *slot += 1;
        }
        SceneGraph {
            room: scene.room.clone(),
            agent_yaw: yaw,
            graph,
            agent,
            in_start,
            incoming,
            by_label,
        }
    }

    /// The room name (`Bathroom`).
    pub fn room(&self) -> &str {
        &self.room
    }

    /// The agent's heading in degrees.
    pub fn agent_yaw(&self) -> f64 {
        self.agent_yaw
    }

    /// The petgraph graph.
    pub fn graph(&self) -> &DiGraph<GraphNode, Spatial> {
        &self.graph
    }

    /// The agent node.
    pub fn agent(&self) -> NodeIndex {
        self.agent
    }

    /// A node's data.
    pub fn node(&self, n: NodeIndex) -> &GraphNode {
        &self.graph[n]
    }

    /// An edge's relation.
    pub fn spatial(&self, e: EdgeIndex) -> &Spatial {
        &self.graph[e]
    }

    /// The (source, edge) pairs of the edges into `n`.
    pub fn incoming(&self, n: NodeIndex) -> &[(NodeIndex, EdgeIndex)] {
        let i = n.index();
        match (self.in_start.get(i), self.in_start.get(i + 1)) {
            (Some(&a), Some(&b)) => &self.incoming[a as usize..b as usize],
            _ => &[],
        }
    }

    /// The instances of a type (any case), in scene order; empty when none.
    pub fn instances_of(&self, type_name: &str) -> &[NodeIndex] {
        let key = type_name.trim_end_matches('*').to_ascii_lowercase();
        self.by_label.get(&key).map(Vec::as_slice).unwrap_or(&[])
    }

    /// Whether the scene has an instance of the type (any case).
    pub fn contains_type(&self, type_name: &str) -> bool {
        !self.instances_of(type_name).is_empty()
    }

    /// The lower-case type names present, sorted and deduplicated.
    pub fn labels(&self) -> Vec<&str> {
        let mut labels: Vec<&str> = self.by_label.keys().map(String::as_str).collect();
        labels.sort_unstable();
        labels
    }

    /// The instance nodes (all but the agent), in scene order.
    pub fn instances(&self) -> impl Iterator<Item = NodeIndex> + '_ {
        self.graph.node_indices().filter(move |&n| n != self.agent)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{Agent, SceneNode};

    fn scene(nodes: &[(&str, &str, Option<NodeKind>)]) -> Scene {
        Scene {
            room: "Kitchen".into(),
            navigation: None,
            agent: Agent {
                position: Point3::new(0.0, 0.9, 0.0),
                yaw: 0.0,
                place: None,
            },
            nodes: nodes
                .iter()
                .enumerate()
                .map(|(i, (name, t, kind))| SceneNode {
                    name: (*name).into(),
                    type_name: (*t).into(),
                    kind: *kind,
                    position: Point3::new(i as f64, 0.5, 1.0),
                    parent: None,
                    state: Default::default(),
                })
                .collect(),
        }
    }

    fn edges(g: &SceneGraph) -> Vec<(String, String)> {
        let mut out: Vec<(String, String)> = g
            .graph()
            .raw_edges()
            .iter()
            .map(|e| {
                (
                    g.node(e.source()).name.clone(),
                    g.node(e.target()).name.clone(),
                )
            })
            .collect();
        out.sort();
        out
    }

    fn pair(a: &str, b: &str) -> (String, String) {
        (a.to_owned(), b.to_owned())
    }

    #[test]
    fn knowledge_links_receptacles_to_what_they_hold() {
        let s = scene(&[
            ("counter", "CounterTop", None),
            ("fridge", "Fridge", None),
            ("bowl", "Bowl", None),
            ("apple", "Apple", None),
            ("bottle", "GlassBottle", Some(NodeKind::Object)),
        ]);
        let g = SceneGraph::build(&s, Knowledge::builtin(), &GraphOptions::default());
        assert_eq!(
            edges(&g),
            vec![
                pair("agent", "bottle"),
                pair("agent", "counter"),
                pair("agent", "fridge"),
                pair("bowl", "apple"),
                pair("counter", "apple"),
                pair("counter", "bowl"),
                pair("fridge", "apple"),
                pair("fridge", "bowl"),
            ]
        );
        assert_eq!(
            g.node(g.instances_of("bowl")[0]).role,
            Role::Instance(NodeKind::Object)
        );
        let apple = g.instances_of("APPLE")[0];
        let mut into: Vec<&str> = g
            .incoming(apple)
            .iter()
            .map(|(s, _)| g.node(*s).name.as_str())
            .collect();
        into.sort_unstable();
        assert_eq!(into, vec!["bowl", "counter", "fridge"]);
        assert!(g.incoming(g.agent()).is_empty());
        let strict = GraphOptions {
            orphans_to_agent: false,
            ..GraphOptions::default()
        };
        let g = SceneGraph::build(&s, Knowledge::builtin(), &strict);
        assert!(!edges(&g).contains(&pair("agent", "bottle")));
    }

    #[test]
    fn without_knowledge_the_agent_sees_every_node() {
        let s = scene(&[("counter", "CounterTop", None), ("apple", "Apple", None)]);
        let options = GraphOptions {
            knowledge: false,
            ..GraphOptions::default()
        };
        let g = SceneGraph::build(&s, Knowledge::builtin(), &options);
        assert_eq!(
            edges(&g),
            vec![pair("agent", "apple"), pair("agent", "counter")]
        );
        assert_eq!(g.labels(), vec!["apple", "countertop"]);
    }

    #[test]
    fn placement_links_an_object_to_its_parent_alone() {
        let mut s = scene(&[
            ("counter", "CounterTop", None),
            ("fridge", "Fridge", None),
            ("apple", "Apple", None),
            ("egg", "Egg", None),
            ("tomato", "Tomato", None),
        ]);
        s.nodes[2].parent = Some("fridge".into());
        s.nodes[4].parent = Some("nowhere".into());
        let placed = GraphOptions {
            placement: true,
            ..GraphOptions::default()
        };
        let g = SceneGraph::build(&s, Knowledge::builtin(), &placed);
        assert_eq!(
            edges(&g),
            vec![
                pair("agent", "counter"),
                pair("agent", "fridge"),
                pair("counter", "egg"),
                pair("counter", "tomato"),
                pair("fridge", "apple"),
                pair("fridge", "egg"),
                pair("fridge", "tomato"),
            ]
        );
        // Without the option the parent is not used.
        let g = SceneGraph::build(&s, Knowledge::builtin(), &GraphOptions::default());
        assert!(edges(&g).contains(&pair("counter", "apple")));
    }

    #[test]
    fn unknown_types_without_kind_are_receptacles() {
        let s = scene(&[("lamp", "Lamp", None)]);
        let g = SceneGraph::build(&s, Knowledge::builtin(), &GraphOptions::default());
        assert_eq!(
            g.node(g.instances_of("lamp")[0]).role,
            Role::Instance(NodeKind::Receptacle)
        );
        assert_eq!(edges(&g), vec![pair("agent", "lamp")]);
    }
}
