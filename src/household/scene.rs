//! A scene as a household problem: the documented scene JSON ([`Scene`]) written as a
//! PDDL problem of the household domain, so a robot with a scene graph and no dataset
//! plans in it.
//!
//! Pickupable types become the domain's `object`s (those that hold others are
//! receptacle objects), other receptacles its `receptacle`s, and what is neither (a
//! floor lamp) a static object. Each node's parent places it (`inReceptacle`, or
//! `inReceptacleObject` and its holder's receptacle); its states become the domain's
//! facts (`opened`, `isOn`, `isSliced`, `isClean` for a node known not dirty, `isHot`,
//! `isCool`). Locations are the navigation graph's places, distances its shortest
//! paths; without a graph, each receptacle (and each object outside receptacles) is
//! reached from a location of its own, the agent starts at one more, and distances are
//! the floor-plane distances in 0.25 m grid steps. PDDL names are the scene's names
//! made PDDL-safe; [`SceneProblem::scene_name`] maps them back.

use std::collections::{BTreeMap, BTreeSet, BinaryHeap};

use super::domain::{self, DOMAIN_CONSTANTS};
use crate::pddl::ast::{Atom, Condition, InitElement, Name, Problem, Span, Term, Type, TypedName};
use crate::scene::knowledge::{Knowledge, Property};
use crate::scene::{Error, Scene};

/// The PDDL name of the robot.
pub const AGENT: &str = "agent1";

/// The most locations a scene problem has: its distances are one fact per ordered pair,
/// so 2,000 locations are already 4 million facts.
pub const MAX_LOCATIONS: usize = 2000;

/// Metres per grid step of the household domain's distances.
const GRID_STEP: f64 = 0.25;

/// A scene written as a household problem, with the way back to the scene's names.
#[derive(Debug, Clone)]
pub struct SceneProblem {
    /// The problem (goal empty: worlds compile goals of their own).
    pub problem: Problem,
    /// Lower-case PDDL name -> the scene's name (nodes and navigation places).
    names: BTreeMap<String, String>,
}

impl SceneProblem {
    /// The scene's name of a PDDL object of the problem (a node, a place, `agent` for
    /// the robot, `near NODE` for a location of one node); `None` for type objects.
    pub fn scene_name(&self, pddl: &str) -> Option<&str> {
        self.names
            .get(&pddl.to_ascii_lowercase())
            .map(String::as_str)
    }

    /// The problem and the map from lower-case PDDL names to the scene's names.
    pub fn into_parts(self) -> (Problem, BTreeMap<String, String>) {
        (self.problem, self.names)
    }
}

/// How a node enters the household domain.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Class {
    /// A pickupable object (`holds` others when `receptacle_object`).
    Movable { receptacle_object: bool },
    /// A fixed receptacle.
    Receptacle,
    /// Neither: a static object (a floor lamp).
    Fixture,
}

/// `scene` (from `file`, for errors) as a household problem; checks it first
/// ([`Scene::check`], [`Scene::check_household`]). Errors name the field.
pub fn scene_problem(
    scene: &Scene,
    knowledge: &Knowledge,
    file: &str,
) -> Result<SceneProblem, Error> {
    scene.check(file)?;
    scene.check_household(knowledge, file)?;
    let bad = |field: String, message: String| Error::Field {
        file: file.to_owned(),
        field,
        message,
    };
    let mut names = Names::default();
    let mut classes = Vec::new();
    let mut types = Vec::new();
    for n in &scene.nodes {
        // Known: check_household refused unknown types.
        let entry = knowledge
            .get(&n.type_name)
            .ok_or_else(|| bad("nodes".into(), format!("unknown type `{}`", n.type_name)))?;
        let canonical = knowledge
            .canonical_name(&n.type_name)
            .unwrap_or(&n.type_name)
            .to_string();
        classes.push(if entry.has(Property::Pickupable) {
            Class::Movable {
                receptacle_object: entry.has(Property::Receptacle),
            }
        } else if entry.has(Property::Receptacle) {
            Class::Receptacle
        } else {
            Class::Fixture
        });
        types.push(canonical);
    }
    let node_names: Vec<String> = scene
        .nodes
        .iter()
        .map(|n| names.add(&n.name, &n.name))
        .collect();
    let index: BTreeMap<&str, usize> = scene
        .nodes
        .iter()
        .enumerate()
        .map(|(i, n)| (n.name.as_str(), i))
        .collect();
    let parent = |i: usize| {
        scene.nodes[i]
            .parent
            .as_ref()
            .and_then(|p| index.get(p.as_str()).copied())
    };
    // A movable object's parent holds it (a receptacle or a receptacle object); a
    // fixture's parent (a desk lamp's desk) only says where it is reached.
    for (i, n) in scene.nodes.iter().enumerate() {
        let Some(p) = parent(i) else { continue };
        let ok = match classes[i] {
            Class::Movable { .. } => matches!(
                classes[p],
                Class::Receptacle
                    | Class::Movable {
                        receptacle_object: true
                    }
            ),
            Class::Fixture | Class::Receptacle => classes[p] == Class::Receptacle,
        };
        if !ok {
            return Err(bad(
                format!("nodes[{i}].parent"),
                format!(
                    "a {} cannot be in or on a {} (`{}`)",
                    n.type_name, scene.nodes[p].type_name, scene.nodes[p].name
                ),
            ));
        }
    }
    // The receptacle an object is reached through: its parent, or its holder's.
    let receptacle_of = |i: usize| -> Option<usize> {
        let mut at = parent(i)?;
        for _ in 0..scene.nodes.len() {
            if classes[at] == Class::Receptacle {
                return Some(at);
            }
            at = parent(at)?;
        }
        None
    };

    // Locations and distances.
    let mut location_names: Vec<String> = Vec::new();
    let mut location_of: Vec<Option<usize>> = vec![None; scene.nodes.len()];
    let steps: Vec<Vec<u64>>;
    let start: usize;
    match &scene.navigation {
        Some(nav) => {
            if nav.places.len() > MAX_LOCATIONS {
                return Err(bad(
                    "navigation.places".into(),
                    format!("{} places; at most {MAX_LOCATIONS}", nav.places.len()),
                ));
            }
            for p in &nav.places {
                location_names.push(names.add(&format!("place_{}", p.name), &p.name));
            }
            let place: BTreeMap<&str, usize> = nav
                .places
                .iter()
                .enumerate()
                .map(|(i, p)| (p.name.as_str(), i))
                .collect();
            for (k, p) in nav.places.iter().enumerate() {
                for r in &p.reaches {
                    if let Some(&i) = index.get(r.as_str()) {
                        location_of[i].get_or_insert(k);
                    }
                }
            }
            let mut next: Vec<Vec<(usize, u64)>> = vec![Vec::new(); nav.places.len()];
            for path in &nav.paths {
                // Checked: both ends are places, the cost a whole number.
                let (Some(&a), Some(&b)) =
                    (place.get(path.from.as_str()), place.get(path.to.as_str()))
                else {
                    continue;
                };
                let cost = path.cost as u64;
                next[a].push((b, cost));
                if !path.one_way {
                    next[b].push((a, cost));
                }
            }
            steps = (0..nav.places.len())
                .map(|a| shortest_paths(&next, a))
                .collect();
            start = scene
                .agent
                .place
                .as_deref()
                .and_then(|p| place.get(p).copied())
                .ok_or_else(|| bad("agent.place".into(), "the agent needs a place".into()))?;
        }
        None => {
            let own = |i: usize| classes[i] == Class::Receptacle || parent(i).is_none();
            let wanted = (0..scene.nodes.len()).filter(|&i| own(i)).count() + 1;
            if wanted > MAX_LOCATIONS {
                return Err(bad(
                    "nodes".into(),
                    format!(
                        "{wanted} locations (one per receptacle and per object outside \
                         receptacles); at most {MAX_LOCATIONS}: give a navigation graph"
                    ),
                ));
            }
            let mut points: Vec<[f64; 2]> = Vec::new();
            for (i, n) in scene.nodes.iter().enumerate() {
                if own(i) {
                    location_of[i] = Some(location_names.len());
                    location_names
                        .push(names.add(&format!("loc_{}", n.name), &format!("near {}", n.name)));
                    points.push([n.position.x, n.position.z]);
                }
            }
            start = location_names.len();
            location_names.push(names.add("loc_start", "start"));
            points.push([scene.agent.position.x, scene.agent.position.z]);
            steps = points
                .iter()
                .map(|a| {
                    points
                        .iter()
                        .map(|b| ((a[0] - b[0]).hypot(a[1] - b[1]) / GRID_STEP).round() as u64)
                        .collect()
                })
                .collect();
        }
    }
    // Objects in receptacles (or in what is in one) are reached where their receptacle is;
    // without a navigation graph, an object in a receptacle object with no receptacle
    // is reached where its holder is.
    for i in 0..scene.nodes.len() {
        if location_of[i].is_some() && scene.navigation.is_some() && parent(i).is_none() {
            continue;
        }
        let via = receptacle_of(i).or_else(|| {
            let mut at = parent(i)?;
            while let Some(p) = parent(at) {
                at = p;
            }
            Some(at)
        });
        if let Some(r) = via {
            if let Some(l) = location_of[r] {
                location_of[i] = Some(l);
            }
        }
    }

    // Objects.
    let mut objects = vec![typed(AGENT, "agent")];
    names.names.insert(AGENT.to_string(), "agent".to_string());
    for l in &location_names {
        objects.push(typed(l, "location"));
    }
    for (i, n) in node_names.iter().enumerate() {
        let ty = if classes[i] == Class::Receptacle {
            "receptacle"
        } else {
            "object"
        };
        objects.push(typed(n, ty));
    }
    let constant = |t: &str| {
        DOMAIN_CONSTANTS
            .iter()
            .any(|c| c.eq_ignore_ascii_case(&format!("{t}Type")))
    };
    let mut declared = BTreeSet::new();
    for (i, t) in types.iter().enumerate() {
        if !constant(t) && declared.insert(t.to_ascii_lowercase()) {
            let kind = if classes[i] == Class::Receptacle {
                "rtype"
            } else {
                "otype"
            };
            objects.push(typed(&format!("{t}Type"), kind));
        }
    }

    // The initial state.
    let mut init = vec![
        InitElement::FunctionValue(domain::total_cost(), 0.0),
        fact("atLocation", &[AGENT, &location_names[start]]),
    ];
    for (i, n) in scene.nodes.iter().enumerate() {
        let me = node_names[i].as_str();
        let type_object = format!("{}Type", types[i]);
        let here = location_of[i].map(|l| location_names[l].as_str());
        let s = &n.state;
        match classes[i] {
            Class::Receptacle => {
                init.push(fact("receptacleType", &[me, &type_object]));
                if let Some(l) = here {
                    init.push(fact("receptacleAtLocation", &[me, l]));
                }
                if knowledge.has(&n.type_name, Property::Openable) == Some(true) {
                    init.push(fact("openable", &[me]));
                }
                if s.open == Some(true) {
                    init.push(fact("opened", &[me]));
                }
            }
            class => {
                init.push(fact("objectType", &[me, &type_object]));
                if let Some(l) = here {
                    init.push(fact("objectAtLocation", &[me, l]));
                }
                if let Class::Movable { receptacle_object } = class {
                    for p in ["cleanable", "heatable", "coolable"] {
                        init.push(fact(p, &[me]));
                    }
                    if receptacle_object {
                        init.push(fact("isReceptacleObject", &[me]));
                    }
                }
                if knowledge.has(&n.type_name, Property::Toggleable) == Some(true) {
                    init.push(fact("toggleable", &[me]));
                }
                if knowledge.has(&n.type_name, Property::Sliceable) == Some(true) {
                    init.push(fact("sliceable", &[me]));
                }
                for (known, predicate) in [
                    (s.on == Some(true), "isOn"),
                    (s.sliced == Some(true), "isSliced"),
                    (s.dirty == Some(false), "isClean"),
                    (s.hot == Some(true), "isHot"),
                    (s.cold == Some(true), "isCool"),
                ] {
                    if known {
                        init.push(fact(predicate, &[me]));
                    }
                }
                if let Class::Movable { .. } = class {
                    if let Some(r) = receptacle_of(i) {
                        init.push(fact("inReceptacle", &[me, &node_names[r]]));
                    }
                    if let Some(p) = parent(i).filter(|&p| classes[p] != Class::Receptacle) {
                        init.push(fact("inReceptacleObject", &[me, &node_names[p]]));
                    }
                }
            }
        }
    }
    init.extend(domain::distances(&location_names, |a, b| {
        steps[a][b] as f64
    }));
    let problem = domain::problem("scene", objects, init, Condition::And(Vec::new()));
    Ok(SceneProblem {
        problem,
        names: names.names,
    })
}

/// Costs of the cheapest paths from `from` (Dijkstra); every place is reachable (the
/// scene check saw to it), an unreachable one would cost `u64::MAX / 4`.
fn shortest_paths(next: &[Vec<(usize, u64)>], from: usize) -> Vec<u64> {
    let mut best = vec![u64::MAX / 4; next.len()];
    best[from] = 0;
    let mut open = BinaryHeap::new();
    open.push(std::cmp::Reverse((0u64, from)));
    while let Some(std::cmp::Reverse((d, p))) = open.pop() {
        if d > best[p] {
            continue;
        }
        for &(q, c) in &next[p] {
            let nd = d.saturating_add(c);
            if nd < best[q] {
                best[q] = nd;
                open.push(std::cmp::Reverse((nd, q)));
            }
        }
    }
    best
}

/// PDDL-safe names, unique, with the scene's name each stands for.
#[derive(Default)]
struct Names {
    names: BTreeMap<String, String>,
}

impl Names {
    /// A PDDL name for `wanted` (letters, digits, `_` and `-`, starting with a letter;
    /// numbered when taken), standing for the scene's `scene`.
    fn add(&mut self, wanted: &str, scene: &str) -> String {
        let mut base: String = wanted
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() || c == '-' {
                    c.to_ascii_lowercase()
                } else {
                    '_'
                }
            })
            .collect();
        if !base.starts_with(|c: char| c.is_ascii_alphabetic()) {
            base.insert_str(0, "n_");
        }
        let mut name = base.clone();
        let mut k = 2;
        while self.names.contains_key(&name) || name == AGENT || name.ends_with("type") {
            name = format!("{base}_{k}");
            k += 1;
        }
        self.names.insert(name.clone(), scene.to_string());
        name
    }
}

fn typed(name: &str, ty: &str) -> TypedName {
    TypedName {
        name: Name::new(name),
        ty: Type::Named(Name::new(ty)),
        span: Span::default(),
    }
}

fn fact(predicate: &str, args: &[&str]) -> InitElement {
    InitElement::Atom(Atom {
        predicate: Name::new(predicate),
        args: args.iter().map(|a| Term::Const(Name::new(*a))).collect(),
        span: Span::default(),
    })
}
