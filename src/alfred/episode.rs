//! An episode in an ALFRED world: the current state, subgoal -> PDDL goal compilation,
//! chaining of the plans that reach each goal, instance bindings, and robot actions.
//!
//! Subgoals compile through the household compiler ([`crate::household::compile`]) on
//! the nearest matching instance (by grid distance from the agent), so that plans
//! follow the expert's; [`Episode::compile_in_context`] gives it the next subgoal.
//!
//! Plans are applied with the validator's semantics ([`crate::validate::World`]).

use std::collections::BTreeMap;
use std::sync::{Arc, OnceLock};

use super::facts::{Fact, State};
use super::problem::{domain, problem};
use super::world::{Ref, TrajectoryWorld, AGENT};
use super::Error;
use crate::household::{
    compile_subgoal, ChainMemory, Choice, CompileError, CompiledSubgoal, HouseholdAction,
    HouseholdFacts, Rules,
};
use crate::pddl::ast::{Atom, Condition, Domain, PlanStep, Problem};
use crate::subgoal::Subgoal;
use crate::validate;

/// An agent pose for a robot: metres, degrees.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// x in metres.
    pub x: f64,
    /// z in metres.
    pub z: f64,
    /// Heading in degrees (0 faces +z, 90 faces +x).
    pub rotation: f64,
    /// Camera pitch in degrees.
    pub horizon: f64,
}

/// One step for a robot: the ALFRED action with AI2-THOR ids and a pose.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotAction {
    /// `GotoLocation`, `PickupObject`, `PutObject`, `OpenObject`, `CloseObject`,
    /// `HeatObject`, `CoolObject`, `CleanObject`, `SliceObject`, `ToggleObject`.
    pub action: String,
    /// The object acted on (held for Put/Heat/Cool/Clean; sliced for Slice).
    pub object_id: Option<String>,
    /// The receptacle or appliance (the knife for `SliceObject`).
    pub receptacle_id: Option<String>,
    /// Where the agent stands for the step.
    pub pose: Option<Pose>,
}

/// An ALFRED world in progress.
#[derive(Debug, Clone)]
pub struct Episode {
    world: TrajectoryWorld,
    domain: Domain,
    exec: validate::World,
    state: validate::State,
    memory: ChainMemory,
    steps: Vec<PlanStep>,
    ground: Arc<OnceLock<Arc<crate::task::Task>>>,
}

/// Predicates no action changes: left out of the atoms handed to a grounding.
const STATIC_PREDICATES: [&str; 10] = [
    "receptacleAtLocation",
    "openable",
    "isReceptacleObject",
    "receptacleType",
    "objectType",
    "cleanable",
    "heatable",
    "coolable",
    "toggleable",
    "sliceable",
];

impl Episode {
    /// An episode at the world's initial state.
    pub fn new(world: TrajectoryWorld) -> Result<Self, Error> {
        let domain = domain()?;
        let init = world.initial_state();
        let p = problem(&world, &init, Condition::And(Vec::new()), "episode");
        let exec = validate::World::new(&domain, &p).map_err(|e| Error::Domain(e.to_string()))?;
        let state = exec.initial_state().clone();
        Ok(Episode {
            world,
            domain,
            exec,
            state,
            memory: ChainMemory::default(),
            steps: Vec::new(),
            ground: Arc::new(OnceLock::new()),
        })
    }

    /// The task grounded once, from the initial state (every later state is reached by
    /// actions, so the grounding covers it); shared by clones of the episode.
    pub fn grounded(&self) -> Result<Arc<crate::task::Task>, Error> {
        if let Some(t) = self.ground.get() {
            return Ok(t.clone());
        }
        let init = self.world.initial_state();
        let p = problem(&self.world, &init, Condition::And(Vec::new()), "episode");
        let task = Arc::new(crate::task::Task::ground(&self.domain, &p)?);
        Ok(self.ground.get_or_init(|| task).clone())
    }

    /// The task from the current state to `goal`, as a view over the grounding (any
    /// solver of ground tasks can search it; nothing is grounded again).
    pub fn goal_view(&self, goal: &Condition) -> Result<crate::task::Task, Error> {
        let task = self.grounded()?;
        let atoms: Vec<Atom> = self
            .state
            .facts()
            .map(|f| self.exec.to_atom(f))
            .filter(|a| {
                !STATIC_PREDICATES
                    .iter()
                    .any(|p| a.predicate.as_str().eq_ignore_ascii_case(p))
            })
            .collect();
        Ok(task.with_initial_atoms(atoms.iter())?.with_goal(goal)?)
    }

    /// The world.
    pub fn world(&self) -> &TrajectoryWorld {
        &self.world
    }

    /// The household domain.
    pub fn domain(&self) -> &Domain {
        &self.domain
    }

    /// The current state's facts (written out from the validator's state).
    pub fn state(&self) -> State {
        self.state
            .facts()
            .filter_map(|f| Fact::from_atom(&self.exec.to_atom(f)))
            .collect()
    }

    /// The current state in the validator's form.
    pub fn exec_state(&self) -> &validate::State {
        &self.state
    }

    /// The validator's compiled world (to check conditions).
    pub fn exec(&self) -> &validate::World {
        &self.exec
    }

    /// Every step applied so far.
    pub fn steps(&self) -> &[PlanStep] {
        &self.steps
    }

    /// Current bindings: lower-case type -> instance name.
    pub fn bindings(&self) -> &BTreeMap<String, String> {
        self.memory.bindings()
    }

    /// The problem of reaching `goal` (a condition over the world's instances, such as
    /// a compiled [`Goal`](crate::goal::Goal)) from the current state.
    pub fn problem_to(&self, goal: &Condition) -> Problem {
        problem(&self.world, &self.state(), goal.clone(), "task")
    }

    /// Whether `goal` holds now.
    pub fn holds(&self, goal: &Condition) -> bool {
        self.exec.check(&self.state, goal).unwrap_or(false)
    }

    /// Whether a compiled goal holds now.
    pub fn reached(&self, goal: &CompiledSubgoal) -> bool {
        self.exec
            .check(&self.state, &goal.condition)
            .unwrap_or(false)
    }

    /// The problem of reaching `goal` from the current state.
    pub fn problem(&self, goal: &CompiledSubgoal) -> Problem {
        let name = format!(
            "{}_{}",
            goal.subgoal.action.to_ascii_lowercase(),
            self.steps.len()
        );
        problem(&self.world, &self.state(), goal.condition.clone(), &name)
    }

    /// Applies a plan from the current state; the state, bindings and history advance
    /// only when every step applies. Returns whether `goal` (if given) holds afterwards.
    pub fn advance(
        &mut self,
        steps: &[PlanStep],
        goal: Option<&CompiledSubgoal>,
    ) -> Result<bool, Error> {
        let mut state = self.state.clone();
        for (i, step) in steps.iter().enumerate() {
            state = self.exec.apply(&state, step).map_err(|e| Error::Plan {
                step: i,
                action: step.to_string(),
                message: e.to_string(),
            })?;
        }
        self.state = state;
        let mut memory = std::mem::take(&mut self.memory);
        let reached = memory.record(&EpisodeFacts::new(self), steps, goal);
        self.memory = memory;
        self.steps.extend(steps.iter().cloned());
        Ok(reached && goal.is_none_or(|g| self.reached(g)))
    }

    /// Compiles a subgoal into a goal from the current state.
    pub fn compile(&self, subgoal: &Subgoal) -> Result<CompiledSubgoal, Error> {
        self.compile_in_context(subgoal, None)
    }

    /// Compiles a subgoal, knowing the next one (lets `GotoLocation` go where the next
    /// subgoal's object is).
    pub fn compile_in_context(
        &self,
        subgoal: &Subgoal,
        next: Option<&Subgoal>,
    ) -> Result<CompiledSubgoal, Error> {
        let rules = Rules {
            choice: Choice::Nearest,
            closed_after_put: false,
        };
        compile_subgoal(&EpisodeFacts::new(self), &self.memory, rules, subgoal, next).map_err(|e| {
            match e {
                CompileError::UnknownVerb(a) => Error::UnknownAction(a),
                CompileError::WrongArity {
                    action,
                    expected,
                    found,
                } => Error::WrongArity {
                    action: action.to_string(),
                    expected,
                    found,
                },
                CompileError::Absent { type_name, what } => Error::TypeAbsent {
                    subgoal: subgoal.to_string(),
                    type_name,
                    what: what.into(),
                },
                other => Error::Domain(other.to_string()),
            }
        })
    }

    /// A ground plan as robot actions: ALFRED action names, AI2-THOR ids, poses.
    pub fn robot_actions(&self, steps: &[PlanStep]) -> Vec<RobotAction> {
        let id = |n: &crate::pddl::ast::Name| -> Option<String> {
            match self.world.lookup(n.as_str())? {
                Ref::Receptacle(i) => Some(self.world.receptacles[i].id.clone()),
                Ref::Object(i) => Some(self.world.objects[i].id.clone()),
                Ref::Location(_) => None,
            }
        };
        let pose = |n: &crate::pddl::ast::Name| -> Option<Pose> {
            match self.world.lookup(n.as_str())? {
                Ref::Location(l) => {
                    let g = self.world.locations[l];
                    let (x, z) = g.metres();
                    Some(Pose {
                        x,
                        z,
                        rotation: g.rotation_deg(),
                        horizon: g.horizon as f64,
                    })
                }
                _ => None,
            }
        };
        steps
            .iter()
            .map(|s| {
                let a = &s.args;
                let arg = |i: usize| a.get(i);
                let (name, object, receptacle, at) = match s.action.as_str() {
                    "gotolocation" => ("GotoLocation", None, None, arg(2)),
                    "openobject" => ("OpenObject", None, arg(2), arg(1)),
                    "closeobject" => ("CloseObject", None, arg(2), arg(1)),
                    "pickupobjectinreceptacle1" => ("PickupObject", arg(2), arg(3), arg(1)),
                    "pickupobjectnoreceptacle" => ("PickupObject", arg(2), None, arg(1)),
                    "putobjectinreceptacle1" | "putreceptacleobjectinreceptacle1" => {
                        ("PutObject", arg(3), arg(4), arg(1))
                    }
                    "putobjectinreceptacleobject1" => ("PutObject", arg(3), arg(4), arg(1)),
                    "cleanobject" => ("CleanObject", arg(3), arg(2), arg(1)),
                    "heatobject" => ("HeatObject", arg(3), arg(2), arg(1)),
                    "coolobject" => ("CoolObject", arg(3), arg(2), arg(1)),
                    "sliceobject" => ("SliceObject", arg(2), arg(3), arg(1)),
                    "toggleobject" => ("ToggleObject", arg(2), None, arg(1)),
                    _ => ("", None, None, None),
                };
                RobotAction {
                    action: if name.is_empty() {
                        s.action.original().to_string()
                    } else {
                        name.to_string()
                    },
                    object_id: object.and_then(id),
                    receptacle_id: receptacle.and_then(id),
                    pose: at.and_then(pose),
                }
            })
            .collect()
    }
}

/// The names of the instances of a type (any case).
fn names_of_type(instances: &[super::world::Instance], type_name: &str) -> Vec<String> {
    instances
        .iter()
        .filter(|i| i.type_name.eq_ignore_ascii_case(type_name))
        .map(|i| i.name.clone())
        .collect()
}

/// The episode's current state as the household compiler reads it: the validator's
/// state, indexed once for the agent, what it holds and where objects are.
struct EpisodeFacts<'a> {
    episode: &'a Episode,
    /// The agent's location.
    agent_at: Option<usize>,
    /// The objects the agent holds.
    held: Vec<String>,
    /// Object -> the location it is at (none for held objects).
    object_at: BTreeMap<String, usize>,
}

impl<'a> EpisodeFacts<'a> {
    fn new(episode: &'a Episode) -> Self {
        let exec = &episode.exec;
        let id = |p: &str| exec.predicate(p);
        let (at, holds, object_at) = (id("atLocation"), id("holds"), id("objectAtLocation"));
        let name = |o| exec.object_name(o).as_str().to_string();
        let location = |o| match episode.world.lookup(exec.object_name(o).as_str()) {
            Some(Ref::Location(l)) => Some(l),
            _ => None,
        };
        let mut out = EpisodeFacts {
            episode,
            agent_at: None,
            held: Vec::new(),
            object_at: BTreeMap::new(),
        };
        for f in episode.state.facts() {
            let p = Some(f.predicate());
            let args: Vec<_> = f.args().collect();
            let [first, second] = args[..] else {
                continue;
            };
            if p == at && exec.object_name(first).as_str() == AGENT {
                out.agent_at = location(second);
            } else if p == holds {
                out.held.push(name(second));
            } else if p == object_at {
                if let Some(l) = location(second) {
                    out.object_at.insert(name(first), l);
                }
            }
        }
        out.held.sort();
        out
    }

    /// The location of an instance now (`None` for a held object).
    fn location(&self, name: &str) -> Option<usize> {
        let world = &self.episode.world;
        match world.lookup(name)? {
            Ref::Receptacle(i) => Some(world.receptacles[i].location),
            Ref::Object(_) => self.object_at.get(&name.to_ascii_lowercase()).copied(),
            Ref::Location(l) => Some(l),
        }
    }
}

impl HouseholdFacts for EpisodeFacts<'_> {
    fn has_type(&self, type_name: &str) -> bool {
        let world = &self.episode.world;
        world
            .receptacles
            .iter()
            .chain(&world.objects)
            .any(|i| i.type_name.eq_ignore_ascii_case(type_name))
    }

    fn objects(&self, type_name: &str) -> Vec<String> {
        names_of_type(&self.episode.world.objects, type_name)
    }

    fn receptacle_objects(&self) -> Vec<String> {
        let mut out: Vec<String> = self
            .episode
            .world
            .objects
            .iter()
            .filter(|i| i.receptacle_object)
            .map(|i| i.name.clone())
            .collect();
        out.sort();
        out
    }

    fn receptacles(&self, type_name: &str) -> Vec<String> {
        names_of_type(&self.episode.world.receptacles, type_name)
    }

    fn type_of(&self, instance: &str) -> Option<String> {
        let world = &self.episode.world;
        match world.lookup(instance)? {
            Ref::Receptacle(i) => Some(world.receptacles[i].type_name.to_ascii_lowercase()),
            Ref::Object(i) => Some(world.objects[i].type_name.to_ascii_lowercase()),
            Ref::Location(_) => None,
        }
    }

    fn movable(&self, object: &str) -> bool {
        let world = &self.episode.world;
        matches!(world.lookup(object), Some(Ref::Object(i)) if world.objects[i].movable)
    }

    fn holds(&self, predicate: &str, args: &[&str]) -> bool {
        let exec = &self.episode.exec;
        let Some(p) = exec.predicate(predicate) else {
            return false;
        };
        let objects: Option<Vec<_>> = args.iter().map(|a| exec.object(a)).collect();
        objects.is_some_and(|o| self.episode.state.contains(&validate::Fact::new(p, &o)))
    }

    fn agent(&self) -> Option<String> {
        Some(AGENT.to_string())
    }

    fn held(&self) -> Vec<String> {
        self.held.clone()
    }

    fn locations_of(&self, instance: &str) -> Vec<String> {
        self.location(instance)
            .map(|l| self.episode.world.location_name(l))
            .into_iter()
            .collect()
    }

    fn cost_to(&self, instance: &str) -> u64 {
        if self.held.iter().any(|h| h == instance) {
            return 0;
        }
        match (self.agent_at, self.location(instance)) {
            (Some(a), Some(b)) => self.episode.world.distances[a][b] as u64,
            _ => u64::MAX / 2,
        }
    }

    fn declares(&self, predicate: &str) -> bool {
        self.episode
            .domain
            .predicates
            .iter()
            .any(|d| d.name.as_str().eq_ignore_ascii_case(predicate))
    }
}

/// The high-level action a step of the household domain (or of ALFRED's own domain
/// files) performs (`pickupobjectinreceptacle1` is a `PickupObject`); `None` for opening
/// and closing, which serve any action, and for names the domain does not have.
pub fn step_action(step: &PlanStep) -> Option<HouseholdAction> {
    use HouseholdAction::*;
    Some(match step.action.as_str() {
        "gotolocation" => GotoLocation,
        "pickupobject" | "pickupobjectinreceptacle1" | "pickupobjectnoreceptacle" => PickupObject,
        "putobject"
        | "putobjectinreceptacle1"
        | "putobjectinreceptacleobject1"
        | "putreceptacleobjectinreceptacle1" => PutObject,
        "cleanobject" => CleanObject,
        "heatobject" => HeatObject,
        "coolobject" => CoolObject,
        "sliceobject" => SliceObject,
        "toggleobject" => ToggleObject,
        _ => return None,
    })
}

/// How many steps of `plan`, the sub-plan that reached `subgoal`, perform another
/// high-level action than the subgoal's own: a move the proposal did not say before a
/// pickup, an object put down to clean another... 0 when the subgoal was reached where
/// and how the proposal said (opening and closing are free).
pub fn detour(subgoal: &Subgoal, plan: &[PlanStep]) -> usize {
    plan.iter()
        .filter(|s| step_action(s).is_some_and(|a| !subgoal.is(a)))
        .count()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pddl::ast::{Name, Span};
    use HouseholdAction::*;

    fn step(action: &str) -> PlanStep {
        PlanStep {
            action: Name::new(action),
            args: Vec::new(),
            span: Span::default(),
        }
    }

    #[test]
    fn every_household_action_serves_one_subgoal_action() {
        let domain = crate::alfred::domain().unwrap();
        for action in &domain.actions {
            let served = step_action(&step(action.name.original()));
            let free = matches!(action.name.as_str(), "openobject" | "closeobject");
            assert_eq!(served.is_none(), free, "{}", action.name.original());
        }
        assert_eq!(
            step_action(&step("PutReceptacleObjectInReceptacle1")),
            Some(PutObject)
        );
        assert_eq!(step_action(&step("stack")), None);
    }

    #[test]
    fn a_detour_is_a_step_of_another_action() {
        let put = Subgoal::new(PutObject, &["apple", "fridge"]);
        // Opening and closing the fridge are part of putting the apple in.
        let plan = [
            step("OpenObject"),
            step("PutObjectInReceptacle1"),
            step("CloseObject"),
        ];
        assert_eq!(detour(&put, &plan), 0);
        // A move first: the proposal's GotoLocation went elsewhere.
        let plan = [step("GotoLocation"), step("PutObjectInReceptacle1")];
        assert_eq!(detour(&put, &plan), 1);
        // Cleaning another object than the one held: put it down, pick the other up.
        let clean = Subgoal::new(CleanObject, &["knife"]);
        let plan = [
            step("PutObjectInReceptacle1"),
            step("PickupObjectInReceptacle1"),
            step("CleanObject"),
        ];
        assert_eq!(detour(&clean, &plan), 2);
        assert_eq!(detour(&clean, &[]), 0);
    }
}
