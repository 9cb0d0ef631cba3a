//! An episode in an ALFRED world: the current state, subgoal -> PDDL goal compilation,
//! chaining of the plans that reach each goal, instance bindings, and robot actions.
//!
//! Each of the eight high-level actions, with lower-case type arguments, becomes a
//! ground PDDL goal that the agent reaches from the current state, on the cheapest
//! matching instance (by grid distance from the agent):
//!
//! | subgoal | goal |
//! |---|---|
//! | `GotoLocation(t)` | `(atLocation agent1 L)`, L where an instance of t (receptacle or object) is |
//! | `PickupObject(o)` | `(holds agent1 x)` |
//! | `PutObject(o,r)` | `(inReceptacle x R)`, or `(inReceptacleObject x R)` when r is a bowl, plate... |
//! | `Heat/Cool/CleanObject(o)` | `(isHot x)` / `(isCool x)` / `(isClean x)` |
//! | `SliceObject(o)` | `(isSliced x)` |
//! | `ToggleObject(o)` | `(isToggled x)` |
//!
//! Rules that keep chains right:
//! - instances are bound along the chain: after a plan picks, places, heats... an
//!   instance of a type, later subgoals naming the type mean that instance (the one
//!   held, else the last one acted on); receptacles are bound the same way, so the two
//!   objects of `pick_two_obj_and_place` land in the same receptacle;
//! - a goal counts only if the agent's actions achieve it: instances for which it
//!   already holds are not candidates (another apple already on the counter does not
//!   satisfy `PutObject(apple,countertop)`), `PickupObject` does not take back an
//!   object the agent placed while another instance is available, and `PutObject` does
//!   not put an object straight back into the receptacle it was taken from (nothing
//!   done with it in between) while another one is available;
//! - `GotoLocation(t)` may name an object (`desklamp`); given the next subgoal
//!   ([`Episode::compile_in_context`]) it prefers a location where that subgoal's
//!   object is.
//!
//! Plans are applied with the validator's semantics ([`crate::validate::World`]).

use std::collections::{BTreeMap, BTreeSet};
use std::sync::{Arc, OnceLock};

use super::facts::{Fact, State};
use super::problem::{domain, problem};
use super::world::{Ref, World, AGENT};
use super::Error;
use crate::household::HouseholdAction;
use crate::pddl::ast::{Atom, Condition, Domain, PlanStep, Problem};
use crate::search::{Budget, SearchConfig, SolveReport};
use crate::subgoal::Subgoal;
use crate::validate;

/// A compiled subgoal: the PDDL goal and the instances it was grounded on.
#[derive(Debug, Clone, PartialEq)]
pub struct Goal {
    /// The subgoal.
    pub subgoal: Subgoal,
    /// The goal condition (ground).
    pub condition: Condition,
    /// The instance acted on (for `GotoLocation`: the instance gone to).
    pub target: String,
    /// `PutObject`: the receptacle (or receptacle object).
    pub receptacle: Option<String>,
}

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
    world: World,
    domain: Domain,
    exec: validate::World,
    state: validate::State,
    facts: State,
    bindings: BTreeMap<String, String>,
    placed: BTreeSet<String>,
    /// The receptacle each held object was picked up from, while nothing else was done
    /// with it (putting it straight back achieves nothing).
    taken_from: BTreeMap<String, String>,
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
    pub fn new(world: World) -> Result<Self, Error> {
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
            facts: init,
            bindings: BTreeMap::new(),
            placed: BTreeSet::new(),
            taken_from: BTreeMap::new(),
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

    /// Solves `goal` from the current state with the native search, as a goal view over
    /// the grounding (nothing is grounded again). The plan is not applied: pass it to
    /// [`advance`](Self::advance), which checks it with the validator.
    pub fn solve(
        &self,
        goal: &Condition,
        config: &SearchConfig,
        budget: &Budget,
    ) -> Result<SolveReport, Error> {
        let start = std::time::Instant::now();
        let view = self.goal_view(goal)?;
        let ground_s = start.elapsed().as_secs_f64();
        let mut report = crate::search::solve(&view, config, budget)?;
        report.stats.ground_s = ground_s;
        report.stats.total_s = start.elapsed().as_secs_f64();
        Ok(report)
    }

    /// The task from the current state to `goal`, as a view over the grounding (what
    /// [`solve`](Self::solve) searches; any solver of ground tasks can search it).
    pub fn goal_view(&self, goal: &Condition) -> Result<crate::task::Task, Error> {
        let task = self.grounded()?;
        let atoms: Vec<Atom> = self
            .facts
            .iter()
            .filter(|f| !STATIC_PREDICATES.contains(&f.predicate.as_str()))
            .map(Fact::to_atom)
            .collect();
        Ok(task.with_initial_atoms(atoms.iter())?.with_goal(goal)?)
    }

    /// The world.
    pub fn world(&self) -> &World {
        &self.world
    }

    /// The household domain.
    pub fn domain(&self) -> &Domain {
        &self.domain
    }

    /// The current state's facts.
    pub fn state(&self) -> &State {
        &self.facts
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
        &self.bindings
    }

    /// The problem of reaching `goal` (a condition over the world's instances, such as
    /// a compiled [`Goal`](crate::goal::Goal)) from the current state.
    pub fn problem_to(&self, goal: &Condition) -> Problem {
        problem(&self.world, &self.facts, goal.clone(), "task")
    }

    /// Whether `goal` holds now.
    pub fn holds(&self, goal: &Condition) -> bool {
        self.exec.check(&self.state, goal).unwrap_or(false)
    }

    /// Whether a compiled goal holds now.
    pub fn reached(&self, goal: &Goal) -> bool {
        self.exec
            .check(&self.state, &goal.condition)
            .unwrap_or(false)
    }

    /// The problem of reaching `goal` from the current state.
    pub fn problem(&self, goal: &Goal) -> Problem {
        let name = format!(
            "{}_{}",
            goal.subgoal.action.to_ascii_lowercase(),
            self.steps.len()
        );
        problem(&self.world, &self.facts, goal.condition.clone(), &name)
    }

    /// Applies a plan from the current state; the state, bindings and history advance
    /// only when every step applies. Returns whether `goal` (if given) holds afterwards.
    pub fn advance(&mut self, steps: &[PlanStep], goal: Option<&Goal>) -> Result<bool, Error> {
        let mut state = self.state.clone();
        for (i, step) in steps.iter().enumerate() {
            state = self.exec.apply(&state, step).map_err(|e| Error::Plan {
                step: i,
                action: step.to_string(),
                message: e.to_string(),
            })?;
        }
        self.state = state;
        self.facts = self
            .state
            .facts()
            .filter_map(|f| Fact::from_atom(&self.exec.to_atom(f)))
            .collect();
        for step in steps {
            self.note(step);
        }
        self.steps.extend(steps.iter().cloned());
        if let Some(goal) = goal {
            self.bind(&goal.target);
            if let Some(r) = &goal.receptacle {
                self.bind(r);
            }
            return Ok(self.reached(goal));
        }
        Ok(true)
    }

    fn type_of(&self, name: &str) -> Option<String> {
        match self.world.lookup(name)? {
            Ref::Receptacle(i) => Some(self.world.receptacles[i].type_name.to_ascii_lowercase()),
            Ref::Object(i) => Some(self.world.objects[i].type_name.to_ascii_lowercase()),
            Ref::Location(_) => None,
        }
    }

    fn bind(&mut self, name: &str) {
        if let Some(t) = self.type_of(name) {
            self.bindings.insert(t, name.to_ascii_lowercase());
        }
    }

    /// Updates bindings and the placed set from one applied step.
    fn note(&mut self, step: &PlanStep) {
        let a: Vec<String> = step.args.iter().map(|n| n.as_str().to_string()).collect();
        match step.action.as_str() {
            "pickupobjectinreceptacle1" | "pickupobjectnoreceptacle" if a.len() >= 3 => {
                self.placed.remove(&a[2]);
                self.bind(&a[2]);
                match a
                    .get(3)
                    .filter(|_| step.action.as_str() == "pickupobjectinreceptacle1")
                {
                    Some(r) => self.taken_from.insert(a[2].clone(), r.clone()),
                    None => self.taken_from.remove(&a[2]),
                };
            }
            "putobjectinreceptacle1" | "putreceptacleobjectinreceptacle1" if a.len() >= 5 => {
                self.placed.insert(a[3].clone());
                self.taken_from.remove(&a[3]);
                self.bind(&a[3]);
                self.bind(&a[4]);
            }
            "putobjectinreceptacleobject1" if a.len() >= 5 => {
                self.placed.insert(a[3].clone());
                self.taken_from.remove(&a[3]);
                self.bind(&a[3]);
                self.bind(&a[4]);
            }
            "cleanobject" | "heatobject" | "coolobject" if a.len() >= 4 => {
                self.taken_from.remove(&a[3]);
                self.bind(&a[2]);
                self.bind(&a[3]);
            }
            "sliceobject" if a.len() >= 4 => {
                self.bind(&a[2]);
                self.bind(&a[3]);
            }
            "toggleobject" if a.len() >= 3 => self.bind(&a[2]),
            _ => {}
        }
    }

    // ----- queries on the current state ------------------------------------------

    fn agent_location(&self) -> Option<usize> {
        self.facts
            .with("atLocation")
            .find(|f| f.args.first().map(String::as_str) == Some(AGENT))
            .and_then(|f| match self.world.lookup(f.args.get(1)?) {
                Some(Ref::Location(l)) => Some(l),
                _ => None,
            })
    }

    fn held(&self) -> Vec<String> {
        self.facts
            .with("holds")
            .filter_map(|f| f.args.get(1).cloned())
            .collect()
    }

    /// The location of an instance now (`None` for a held object).
    fn location_of(&self, name: &str) -> Option<usize> {
        match self.world.lookup(name)? {
            Ref::Receptacle(i) => Some(self.world.receptacles[i].location),
            Ref::Object(_) => self
                .facts
                .with("objectAtLocation")
                .find(|f| f.args.first().map(String::as_str) == Some(name))
                .and_then(|f| match self.world.lookup(f.args.get(1)?) {
                    Some(Ref::Location(l)) => Some(l),
                    _ => None,
                }),
            Ref::Location(l) => Some(l),
        }
    }

    /// Grid steps from the agent to an instance (0 when held).
    fn cost_to(&self, name: &str) -> u64 {
        if self.held().iter().any(|h| h == name) {
            return 0;
        }
        match (self.agent_location(), self.location_of(name)) {
            (Some(a), Some(b)) => self.world.distances[a][b] as u64,
            _ => u64::MAX / 2,
        }
    }

    fn flag(&self, predicate: &str, name: &str) -> bool {
        self.facts.holds(predicate, &[name])
    }

    /// The canonical type for a lower-case argument, if any instance has it.
    fn resolve(&self, subgoal: &Subgoal, arg: &str) -> Result<String, Error> {
        let names = self.world.type_names();
        let key = arg.to_ascii_lowercase();
        if let Some(t) = names.get(&key) {
            return Ok(t.clone());
        }
        if let Some(t) = key.strip_suffix("sliced").and_then(|b| names.get(b)) {
            return Ok(t.clone());
        }
        Err(Error::TypeAbsent {
            subgoal: subgoal.to_string(),
            type_name: arg.to_string(),
            what: "instance".into(),
        })
    }

    fn objects_of(&self, type_name: &str) -> impl Iterator<Item = &str> + '_ {
        let t = type_name.to_string();
        self.world
            .objects
            .iter()
            .filter(move |o| o.type_name.eq_ignore_ascii_case(&t))
            .map(|o| o.name.as_str())
    }

    fn receptacles_of(&self, type_name: &str) -> impl Iterator<Item = &str> + '_ {
        let t = type_name.to_string();
        self.world
            .receptacles
            .iter()
            .filter(move |r| r.type_name.eq_ignore_ascii_case(&t))
            .map(|r| r.name.as_str())
    }

    /// The bound instance among `candidates`, else the cheapest (ties by name).
    fn choose(&self, type_name: &str, candidates: &[String]) -> Option<String> {
        if let Some(b) = self.bindings.get(&type_name.to_ascii_lowercase()) {
            if candidates.iter().any(|c| c == b) {
                return Some(b.clone());
            }
        }
        candidates
            .iter()
            .min_by_key(|c| (self.cost_to(c), (*c).clone()))
            .cloned()
    }

    /// The instance of `type_name` bound along the chain, if it is among `candidates`.
    fn bound_among(&self, type_name: &str, candidates: &[String]) -> Option<String> {
        self.bindings
            .get(&type_name.to_ascii_lowercase())
            .filter(|b| candidates.contains(b))
            .cloned()
    }

    /// The bound instance of `type_name` among `candidates` when the agent sliced it: a
    /// pickup after slicing means the slice, wherever the sliced object was put.
    fn sliced_bound(&self, type_name: &str, candidates: &[String]) -> Option<String> {
        self.bound_among(type_name, candidates)
            .filter(|b| self.flag("isSliced", b))
    }

    /// Keeps the instances the agent did not place, unless that leaves none.
    fn prefer_unplaced(&self, mut c: Vec<String>) -> Vec<String> {
        if c.iter().any(|x| !self.placed.contains(x)) {
            c.retain(|x| !self.placed.contains(x));
        }
        c
    }

    /// The instance of type `t` a subgoal about an object means: the held one, else the
    /// bound one, else the cheapest not yet `done`.
    fn subject(
        &self,
        subgoal: &Subgoal,
        t: &str,
        what: &str,
        ok: impl Fn(&str) -> bool,
        done: impl Fn(&str) -> bool,
    ) -> Result<String, Error> {
        let all: Vec<String> = self
            .objects_of(t)
            .filter(|o| ok(o))
            .map(str::to_string)
            .collect();
        let held = self.held();
        if let Some(h) = held.iter().find(|h| all.contains(h)) {
            return Ok(h.clone());
        }
        if subgoal.is(HouseholdAction::PickupObject) {
            if let Some(b) = self.sliced_bound(t, &all) {
                return Ok(b);
            }
        }
        let open: Vec<String> = all.iter().filter(|o| !done(o)).cloned().collect();
        let candidates = if open.is_empty() { all } else { open };
        // Acting on an object (slice, toggle...) means the bound instance even when the
        // agent placed it; only a new pickup avoids taking back what was placed.
        if !subgoal.is(HouseholdAction::PickupObject) {
            if let Some(b) = self.bound_among(t, &candidates) {
                return Ok(b);
            }
        }
        self.choose(t, &self.prefer_unplaced(candidates))
            .ok_or_else(|| Error::TypeAbsent {
                subgoal: subgoal.to_string(),
                type_name: t.to_ascii_lowercase(),
                what: what.into(),
            })
    }

    /// Compiles a subgoal into a goal from the current state.
    pub fn compile(&self, subgoal: &Subgoal) -> Result<Goal, Error> {
        self.compile_in_context(subgoal, None)
    }

    /// Compiles a subgoal, knowing the next one (lets `GotoLocation` go where the next
    /// subgoal's object is).
    pub fn compile_in_context(
        &self,
        subgoal: &Subgoal,
        next: Option<&Subgoal>,
    ) -> Result<Goal, Error> {
        let action = HouseholdAction::of(subgoal)
            .ok_or_else(|| Error::UnknownAction(subgoal.action.clone()))?;
        if subgoal.args.len() != action.arity() {
            return Err(Error::WrongArity {
                action: action.to_string(),
                expected: action.arity(),
                found: subgoal.args.len(),
            });
        }
        let t = self.resolve(subgoal, &subgoal.args[0])?;
        let goal = |condition: Fact, target: String, receptacle: Option<String>| Goal {
            subgoal: subgoal.clone(),
            condition: Condition::Atom(condition.to_atom()),
            target,
            receptacle,
        };
        let movable = |o: &str| matches!(self.world.lookup(o), Some(Ref::Object(i)) if self.world.objects[i].movable);
        match action {
            HouseholdAction::GotoLocation => {
                let held = self.held();
                let mut here: Vec<(String, usize)> = self
                    .receptacles_of(&t)
                    .chain(self.objects_of(&t))
                    .filter(|n| !held.iter().any(|h| h == n))
                    .filter_map(|n| Some((n.to_string(), self.location_of(n)?)))
                    .collect();
                if here.is_empty() {
                    return Err(Error::TypeAbsent {
                        subgoal: subgoal.to_string(),
                        type_name: subgoal.args[0].clone(),
                        what: "reachable instance".into(),
                    });
                }
                if let Some(wanted) = next.and_then(|n| self.next_objects(n)) {
                    let spots: BTreeSet<usize> =
                        wanted.iter().filter_map(|w| self.location_of(w)).collect();
                    if here.iter().any(|(_, l)| spots.contains(l)) {
                        here.retain(|(_, l)| spots.contains(l));
                    }
                }
                let names: Vec<String> = here.iter().map(|(n, _)| n.clone()).collect();
                let target = self.choose(&t, &names).unwrap_or_else(|| names[0].clone());
                let loc = here
                    .iter()
                    .find(|(n, _)| *n == target)
                    .map(|(_, l)| *l)
                    .unwrap_or(here[0].1);
                Ok(goal(
                    Fact::new("atLocation", [AGENT, &self.world.location_name(loc)]),
                    target,
                    None,
                ))
            }
            HouseholdAction::PickupObject => {
                let x = self.subject(subgoal, &t, "movable object", movable, |_| false)?;
                Ok(goal(Fact::new("holds", [AGENT, &x]), x, None))
            }
            HouseholdAction::PutObject => {
                let rt = self.resolve(subgoal, &subgoal.args[1])?;
                let x = self.subject(subgoal, &t, "movable object", movable, |_| false)?;
                let (targets, into_object) = self.put_targets(&x, &rt);
                let r = self
                    .choose(&rt, &targets)
                    .ok_or_else(|| Error::TypeAbsent {
                        subgoal: subgoal.to_string(),
                        type_name: subgoal.args[1].clone(),
                        what: "receptacle".into(),
                    })?;
                let predicate = if into_object {
                    "inReceptacleObject"
                } else {
                    "inReceptacle"
                };
                Ok(goal(Fact::new(predicate, [&x, &r]), x, Some(r)))
            }
            HouseholdAction::HeatObject
            | HouseholdAction::CoolObject
            | HouseholdAction::CleanObject => {
                let p = match action {
                    HouseholdAction::HeatObject => "isHot",
                    HouseholdAction::CoolObject => "isCool",
                    _ => "isClean",
                };
                let x =
                    self.subject(subgoal, &t, "movable object", movable, |o| self.flag(p, o))?;
                Ok(goal(Fact::new(p, [&x]), x, None))
            }
            HouseholdAction::SliceObject => {
                let x = self.subject(
                    subgoal,
                    &t,
                    "sliceable object",
                    |o| self.flag("sliceable", o),
                    |o| self.flag("isSliced", o),
                )?;
                Ok(goal(Fact::new("isSliced", [&x]), x, None))
            }
            HouseholdAction::ToggleObject => {
                let x = self.subject(
                    subgoal,
                    &t,
                    "toggleable object",
                    |o| self.flag("toggleable", o),
                    |o| self.flag("isToggled", o),
                )?;
                Ok(goal(Fact::new("isToggled", [&x]), x, None))
            }
        }
    }

    /// Where `PutObject` may put `x` into a `rt`: the receptacles of that type that do
    /// not already hold it (`false`), else the receptacle objects (`true`: bowls,
    /// plates...). Not the receptacle `x` was just taken from, unchanged, while another
    /// one is left: putting it straight back achieves nothing.
    fn put_targets(&self, x: &str, rt: &str) -> (Vec<String>, bool) {
        let source = self.taken_from.get(x);
        let not_back = |mut v: Vec<String>| {
            if v.iter().any(|r| Some(r) != source) {
                v.retain(|r| Some(r) != source);
            }
            v
        };
        let recs: Vec<String> = self
            .receptacles_of(rt)
            .filter(|r| !self.facts.holds("inReceptacle", &[x, r]))
            .map(str::to_string)
            .collect();
        if !recs.is_empty() {
            return (not_back(recs), false);
        }
        let held = self.held();
        let outers: Vec<String> = self
            .objects_of(rt)
            .filter(|m| *m != x && !held.iter().any(|h| h == m))
            .filter(|m| self.flag("isReceptacleObject", m))
            .filter(|m| !self.facts.holds("inReceptacleObject", &[x, m]))
            .map(str::to_string)
            .collect();
        (not_back(outers), true)
    }

    /// The instances the next subgoal would act on at the place gone to (for a put, the
    /// receptacle it will go into).
    fn next_objects(&self, next: &Subgoal) -> Option<Vec<String>> {
        let t = self.resolve(next, next.args.first()?).ok()?;
        let list: Vec<String> = match HouseholdAction::of(next)? {
            HouseholdAction::PutObject => {
                // Where the held instance of its object will go.
                let held = self.held();
                let x = self.objects_of(&t).find(|o| held.iter().any(|h| h == o))?;
                let rt = self.resolve(next, next.args.get(1)?).ok()?;
                let (targets, _) = self.put_targets(x, &rt);
                match self.choose(&rt, &targets) {
                    Some(r) => vec![r],
                    None => targets,
                }
            }
            HouseholdAction::PickupObject
            | HouseholdAction::SliceObject
            | HouseholdAction::ToggleObject => {
                let held = self.held();
                let all: Vec<String> = self
                    .objects_of(&t)
                    .filter(|o| !held.iter().any(|h| h == o))
                    .map(str::to_string)
                    .collect();
                // As in `subject`: a pickup avoids what the agent placed, slicing and
                // toggling mean the bound instance wherever it is.
                let bound = self.bound_among(&t, &all);
                match (HouseholdAction::of(next), bound) {
                    (Some(HouseholdAction::PickupObject), _)
                        if self.sliced_bound(&t, &all).is_some() =>
                    {
                        self.sliced_bound(&t, &all).into_iter().collect()
                    }
                    (Some(HouseholdAction::PickupObject), _) | (_, None) => {
                        let all = self.prefer_unplaced(all);
                        match self.bound_among(&t, &all) {
                            Some(b) => vec![b],
                            None => all,
                        }
                    }
                    (_, Some(b)) => vec![b],
                }
            }
            _ => return None,
        };
        (!list.is_empty()).then_some(list)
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
