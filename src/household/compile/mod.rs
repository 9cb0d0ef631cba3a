//! The household subgoal compiler: one of ALFRED's eight high-level actions, with
//! lower-case type arguments, becomes a ground PDDL goal that the agent reaches from the
//! current state. Every household world (a rebuilt ALFRED trajectory, a household PDDL
//! problem, a scene) compiles its subgoals here, reading its state through
//! [`HouseholdFacts`] and remembering the chain so far in a [`ChainMemory`].
//!
//! | subgoal | goal |
//! |---|---|
//! | `GotoLocation(t)` | `(atLocation agent L)`, L where an instance of t (receptacle or object) is |
//! | `PickupObject(o)` | `(holds agent x)` |
//! | `PutObject(o,r)` | `(inReceptacle x R)`, or `(inReceptacleObject x R)` when r is a bowl, plate... |
//! | `Heat/Cool/CleanObject(o)` | `(isHot x)` / `(isCool x)` / `(isClean x)` |
//! | `SliceObject(o)` | `(isSliced x)` |
//! | `ToggleObject(o)` | `(isToggled x)` |
//!
//! Which instances x, R, L may be is the same in every world; how many of them the goal
//! names is the world's [`Choice`]: the nearest one (a world with geometry, whose plans
//! then match an expert's), or any of them as a disjunction (the solver picks).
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
//! - `GotoLocation(t)` may name an object (`desklamp`); given the next subgoal it
//!   prefers a location where that subgoal's object is (for a put, the receptacle the
//!   held object will go into);
//! - `PutObject(o,r)` with a receptacle r means the object directly in it: not inside a
//!   bowl or cup that stands in r (the domain's put into a receptacle object also makes
//!   the object `inReceptacle` the receptacle under it, at the same cost);
//! - with [`Rules::closed_after_put`], an object placed in an openable receptacle
//!   counts once the receptacle is closed again.

use std::collections::{BTreeMap, BTreeSet};

use crate::household::HouseholdAction;
use crate::pddl::ast::{Atom, Condition, Name, PlanStep, Span, Term};
use crate::subgoal::Subgoal;

/// What the compiler reads about a household state. Types and instance names are
/// lower case (`apple`, `apple_1`); predicates are spelled as the domain declares them
/// (`inReceptacle`) and compared without case.
pub trait HouseholdFacts {
    /// Whether some instance (object or receptacle) has this type.
    fn has_type(&self, type_name: &str) -> bool;
    /// The objects of a type, sorted.
    fn objects(&self, type_name: &str) -> Vec<String>;
    /// The objects that hold others (`isReceptacleObject`: bowls, plates, cups), sorted.
    fn receptacle_objects(&self) -> Vec<String>;
    /// The receptacles of a type, sorted.
    fn receptacles(&self, type_name: &str) -> Vec<String>;
    /// The type of an instance.
    fn type_of(&self, instance: &str) -> Option<String>;
    /// Whether an object can be picked up.
    fn movable(&self, object: &str) -> bool;
    /// Whether a ground atom holds now.
    fn holds(&self, predicate: &str, args: &[&str]) -> bool;
    /// The agent's name.
    fn agent(&self) -> Option<String>;
    /// The objects the agent holds.
    fn held(&self) -> Vec<String>;
    /// The locations an instance is reached from now (none for a held object).
    fn locations_of(&self, instance: &str) -> Vec<String>;
    /// What reaching an instance costs the agent (0 when held; equal for all when the
    /// world has no geometry: ties go by name).
    fn cost_to(&self, instance: &str) -> u64;
    /// Whether the domain declares a predicate.
    fn declares(&self, predicate: &str) -> bool;
}

/// How many instances a compiled goal names.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Choice {
    /// The bound instance, else the cheapest ([`HouseholdFacts::cost_to`], ties by name).
    Nearest,
    /// The bound instance, else any candidate (a disjunction).
    Any,
}

/// The rules a world compiles with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Rules {
    /// How many instances a goal names.
    pub choice: Choice,
    /// A put into an openable receptacle also asks for it closed again.
    pub closed_after_put: bool,
}

/// A subgoal the compiler refused.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum CompileError {
    /// The subgoal's action is not one of the eight.
    #[error("`{0}` is not a household verb")]
    UnknownVerb(String),
    /// The subgoal has the wrong number of arguments.
    #[error("{action} takes {expected} argument(s), found {found}")]
    WrongArity {
        /// The action.
        action: HouseholdAction,
        /// Its arity.
        expected: usize,
        /// The arguments given.
        found: usize,
    },
    /// No (suitable) instance of a type.
    #[error("{}", absent(type_name, what))]
    Absent {
        /// The type argument, lower case.
        type_name: String,
        /// What was looked for (`instance`, `movable object`, `receptacle`...).
        what: &'static str,
    },
    /// The state has no agent location.
    #[error("the problem has no agent location")]
    NoAgent,
    /// The goal needs a predicate the domain lacks.
    #[error("the domain has no `{0}`")]
    Undeclared(String),
}

fn absent(type_name: &str, what: &str) -> String {
    match what {
        "instance" | "reachable instance" => format!("no {type_name} in this scene"),
        _ => format!("no {what} of type {type_name} in this scene"),
    }
}

/// One way of reaching a compiled goal: the atom that shows it and the instances that
/// are bound when it holds (the instance acted on first, then the receptacle).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct GoalOption {
    /// The predicate, as the domain spells it.
    pub predicate: &'static str,
    /// Its ground arguments.
    pub args: Vec<String>,
    /// The instances to bind.
    pub instances: Vec<String>,
}

/// A compiled subgoal: the ground goal and the ways of reaching it.
#[derive(Debug, Clone, PartialEq)]
pub struct CompiledSubgoal {
    /// The subgoal.
    pub subgoal: Subgoal,
    /// Its action.
    pub action: HouseholdAction,
    /// The goal condition (ground).
    pub condition: Condition,
    options: Vec<GoalOption>,
}

impl AsRef<Condition> for CompiledSubgoal {
    fn as_ref(&self) -> &Condition {
        &self.condition
    }
}

impl CompiledSubgoal {
    /// The ways of reaching it (one under [`Choice::Nearest`]).
    pub fn options(&self) -> &[GoalOption] {
        &self.options
    }

    /// The instance acted on (for `GotoLocation`: the instance gone to), when the goal
    /// names one.
    pub fn target(&self) -> Option<&str> {
        match self.options.as_slice() {
            [only] => only.instances.first().map(String::as_str),
            _ => None,
        }
    }

    /// `PutObject`'s receptacle (or receptacle object), when the goal names one.
    pub fn receptacle(&self) -> Option<&str> {
        match self.options.as_slice() {
            [only] => only.instances.get(1).map(String::as_str),
            _ => None,
        }
    }
}

/// What a chain has done so far, for the rules above: bindings, placed objects, and
/// where each held object was just taken from.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct ChainMemory {
    /// Lower-case type -> the instance bound to it.
    bindings: BTreeMap<String, String>,
    /// Objects the agent placed (and did not pick again).
    placed: BTreeSet<String>,
    /// The receptacle each held object was picked up from, while nothing else was done
    /// with it.
    taken_from: BTreeMap<String, String>,
}

impl ChainMemory {
    /// Current bindings: lower-case type -> instance name.
    pub fn bindings(&self) -> &BTreeMap<String, String> {
        &self.bindings
    }

    fn bind(&mut self, facts: &impl HouseholdFacts, name: &str) {
        if let Some(t) = facts.type_of(name) {
            self.bindings.insert(t, name.to_ascii_lowercase());
        }
    }

    /// Records a plan the agent carried out: every step's effect on the rules, then, when
    /// it served `goal`, the instances of the option that holds in `after` (the state the
    /// plan reached). Returns whether the goal's option holds (true without a goal).
    pub fn record(
        &mut self,
        after: &impl HouseholdFacts,
        steps: &[PlanStep],
        goal: Option<&CompiledSubgoal>,
    ) -> bool {
        for step in steps {
            self.note(after, step);
        }
        let Some(goal) = goal else {
            return true;
        };
        let reached = goal.options.iter().find(|o| {
            let args: Vec<&str> = o.args.iter().map(String::as_str).collect();
            after.holds(o.predicate, &args)
        });
        match reached {
            Some(option) => {
                for n in &option.instances {
                    self.bind(after, n);
                }
                true
            }
            None => false,
        }
    }

    /// Updates bindings, the placed set and the pick-up sources from one step of the
    /// household domain.
    fn note(&mut self, facts: &impl HouseholdFacts, step: &PlanStep) {
        let a: Vec<String> = step.args.iter().map(|n| n.as_str().to_string()).collect();
        let action = step.action.as_str();
        match action {
            "pickupobjectinreceptacle1" | "pickupobjectnoreceptacle" if a.len() >= 3 => {
                self.placed.remove(&a[2]);
                self.bind(facts, &a[2]);
                match a.get(3).filter(|_| action == "pickupobjectinreceptacle1") {
                    Some(r) => self.taken_from.insert(a[2].clone(), r.clone()),
                    None => self.taken_from.remove(&a[2]),
                };
            }
            "putobjectinreceptacle1"
            | "putreceptacleobjectinreceptacle1"
            | "putobjectinreceptacleobject1"
                if a.len() >= 5 =>
            {
                self.placed.insert(a[3].clone());
                self.taken_from.remove(&a[3]);
                self.bind(facts, &a[3]);
                self.bind(facts, &a[4]);
            }
            "cleanobject" | "heatobject" | "coolobject" if a.len() >= 4 => {
                self.taken_from.remove(&a[3]);
                self.bind(facts, &a[2]);
                self.bind(facts, &a[3]);
            }
            "sliceobject" if a.len() >= 4 => {
                self.bind(facts, &a[2]);
                self.bind(facts, &a[3]);
            }
            "toggleobject" if a.len() >= 3 => self.bind(facts, &a[2]),
            _ => {}
        }
    }
}

/// Compiles `subgoal` from the state `facts` describes, after the chain `memory`
/// recorded; `next` is the subgoal after it, when known (lets `GotoLocation` go where
/// the next subgoal acts).
pub fn compile_subgoal(
    facts: &impl HouseholdFacts,
    memory: &ChainMemory,
    rules: Rules,
    subgoal: &Subgoal,
    next: Option<&Subgoal>,
) -> Result<CompiledSubgoal, CompileError> {
    let action = HouseholdAction::of(subgoal)
        .ok_or_else(|| CompileError::UnknownVerb(subgoal.action.clone()))?;
    if subgoal.args.len() != action.arity() {
        return Err(CompileError::WrongArity {
            action,
            expected: action.arity(),
            found: subgoal.args.len(),
        });
    }
    let c = Compiler {
        facts,
        memory,
        rules,
    };
    let options = c.options(action, subgoal, next)?;
    if let Some(o) = options.iter().find(|o| !facts.declares(o.predicate)) {
        return Err(CompileError::Undeclared(o.predicate.to_string()));
    }
    // The receptacle objects a put into a receptacle must not go through.
    let outers = if action == HouseholdAction::PutObject && facts.declares("inReceptacleObject") {
        facts.receptacle_objects()
    } else {
        Vec::new()
    };
    let atoms: Vec<Condition> = options
        .iter()
        .map(|o| {
            let mut parts = vec![atom(o.predicate, &o.args)];
            if let (Some(x), Some(r), "inReceptacle") = (o.args.first(), o.args.get(1), o.predicate)
            {
                // The domain never deletes `inReceptacleObject`: only the receptacle
                // objects the object is not in already can be refused.
                for outer in outers.iter().filter(|m| *m != x) {
                    if !facts.holds("inReceptacleObject", &[x, outer]) {
                        let inside = atom("inReceptacleObject", &[x.clone(), outer.clone()]);
                        parts.push(Condition::Not(Box::new(inside)));
                    }
                }
                if rules.closed_after_put && facts.holds("openable", &[r]) {
                    let opened = atom("opened", std::slice::from_ref(r));
                    parts.push(Condition::Not(Box::new(opened)));
                }
            }
            match <[Condition; 1]>::try_from(parts) {
                Ok([one]) => one,
                Err(all) => Condition::And(all),
            }
        })
        .collect();
    let condition = match <[Condition; 1]>::try_from(atoms) {
        Ok([one]) => one,
        Err(many) => Condition::Or(many),
    };
    Ok(CompiledSubgoal {
        subgoal: subgoal.clone(),
        action,
        condition,
        options,
    })
}

fn atom(predicate: &str, args: &[String]) -> Condition {
    Condition::Atom(Atom {
        predicate: Name::new(predicate),
        args: args.iter().map(|a| Term::Const(Name::new(a))).collect(),
        span: Span::default(),
    })
}

fn option(predicate: &'static str, args: &[&str], instances: &[&str]) -> GoalOption {
    GoalOption {
        predicate,
        args: args.iter().map(|a| a.to_string()).collect(),
        instances: instances.iter().map(|a| a.to_string()).collect(),
    }
}

struct Compiler<'a, F> {
    facts: &'a F,
    memory: &'a ChainMemory,
    rules: Rules,
}

impl<F: HouseholdFacts> Compiler<'_, F> {
    /// The type an argument means: itself, or the type it is a slice of (`applesliced`).
    fn resolve(&self, arg: &str) -> Result<String, CompileError> {
        let key = arg.to_ascii_lowercase();
        let base = key.strip_suffix("sliced").map(str::to_string);
        std::iter::once(key.clone())
            .chain(base)
            .find(|t| self.facts.has_type(t))
            .ok_or(CompileError::Absent {
                type_name: key,
                what: "instance",
            })
    }

    fn bound(&self, type_name: &str) -> Option<&String> {
        self.memory.bindings.get(type_name)
    }

    /// The instance of `type_name` bound along the chain, if it is among `candidates`.
    fn bound_among(&self, type_name: &str, candidates: &[String]) -> Option<String> {
        self.bound(type_name)
            .filter(|b| candidates.contains(b))
            .cloned()
    }

    /// The bound instance of `type_name` among `candidates` when the agent sliced it: a
    /// pickup after slicing means the slice, wherever the sliced object was put.
    fn sliced_bound(&self, type_name: &str, candidates: &[String]) -> Option<String> {
        self.bound_among(type_name, candidates)
            .filter(|b| self.facts.holds("isSliced", &[b]))
    }

    /// Keeps the instances the agent did not place, unless that leaves none.
    fn prefer_unplaced(&self, mut c: Vec<String>) -> Vec<String> {
        if c.iter().any(|x| !self.memory.placed.contains(x)) {
            c.retain(|x| !self.memory.placed.contains(x));
        }
        c
    }

    /// The instances a goal names among `candidates`: the bound one, else the cheapest
    /// or all of them, by the rules' choice.
    fn pick(&self, type_name: &str, candidates: Vec<String>) -> Vec<String> {
        if let Some(b) = self.bound_among(type_name, &candidates) {
            return vec![b];
        }
        match self.rules.choice {
            Choice::Any => candidates,
            Choice::Nearest => candidates
                .into_iter()
                .min_by_key(|c| (self.facts.cost_to(c), c.clone()))
                .into_iter()
                .collect(),
        }
    }

    /// The instances of type `t` a subgoal about an object means: the held one, else the
    /// bound one, else the cheapest (or any) not yet `done`.
    fn subject(
        &self,
        action: HouseholdAction,
        t: &str,
        what: &'static str,
        ok: impl Fn(&str) -> bool,
        done: impl Fn(&str) -> bool,
    ) -> Result<Vec<String>, CompileError> {
        let all: Vec<String> = self
            .facts
            .objects(t)
            .into_iter()
            .filter(|o| ok(o))
            .collect();
        if let Some(h) = self.facts.held().into_iter().find(|h| all.contains(h)) {
            return Ok(vec![h]);
        }
        let pickup = action == HouseholdAction::PickupObject;
        if pickup {
            if let Some(b) = self.sliced_bound(t, &all) {
                return Ok(vec![b]);
            }
        }
        let open: Vec<String> = all.iter().filter(|o| !done(o)).cloned().collect();
        let candidates = if open.is_empty() { all } else { open };
        // Acting on an object (slice, toggle...) means the bound instance even when the
        // agent placed it; only a new pickup avoids taking back what was placed.
        if !pickup {
            if let Some(b) = self.bound_among(t, &candidates) {
                return Ok(vec![b]);
            }
        }
        let chosen = self.pick(t, self.prefer_unplaced(candidates));
        if chosen.is_empty() {
            return Err(CompileError::Absent {
                type_name: t.to_string(),
                what,
            });
        }
        Ok(chosen)
    }

    fn options(
        &self,
        action: HouseholdAction,
        subgoal: &Subgoal,
        next: Option<&Subgoal>,
    ) -> Result<Vec<GoalOption>, CompileError> {
        let f = self.facts;
        let t = self.resolve(&subgoal.args[0])?;
        let movable = |o: &str| f.movable(o);
        let mut out = Vec::new();
        match action {
            HouseholdAction::GotoLocation => {
                let agent = f.agent().ok_or(CompileError::NoAgent)?;
                let held = f.held();
                let mut here: Vec<(String, String)> = f
                    .receptacles(&t)
                    .into_iter()
                    .chain(f.objects(&t))
                    .filter(|n| !held.contains(n))
                    .flat_map(|n| f.locations_of(&n).into_iter().map(move |l| (n.clone(), l)))
                    .collect();
                if here.is_empty() {
                    return Err(CompileError::Absent {
                        type_name: t,
                        what: "reachable instance",
                    });
                }
                if let Some(wanted) = next.and_then(|n| self.next_objects(n)) {
                    let spots: BTreeSet<String> =
                        wanted.iter().flat_map(|w| f.locations_of(w)).collect();
                    if here.iter().any(|(_, l)| spots.contains(l)) {
                        here.retain(|(_, l)| spots.contains(l));
                    }
                }
                let mut names: Vec<String> = here.iter().map(|(n, _)| n.clone()).collect();
                names.dedup();
                let chosen = self.pick(&t, names);
                let mut seen = BTreeSet::new();
                for name in &chosen {
                    let spots = here.iter().filter(|(n, _)| n == name);
                    // One location per instance when the nearest is chosen.
                    let take = match self.rules.choice {
                        Choice::Nearest => 1,
                        Choice::Any => usize::MAX,
                    };
                    for (_, l) in spots.take(take) {
                        if seen.insert(l.clone()) {
                            out.push(option("atLocation", &[&agent, l], &[name]));
                        }
                    }
                }
            }
            HouseholdAction::PickupObject => {
                let agent = f.agent().ok_or(CompileError::NoAgent)?;
                for x in self.subject(action, &t, "movable object", movable, |_| false)? {
                    out.push(option("holds", &[&agent, &x], &[&x]));
                }
            }
            HouseholdAction::PutObject => {
                let rt = self.resolve(&subgoal.args[1])?;
                for x in self.subject(action, &t, "movable object", movable, |_| false)? {
                    let (targets, into_object) = self.put_targets(&x, &rt);
                    let predicate = if into_object {
                        "inReceptacleObject"
                    } else {
                        "inReceptacle"
                    };
                    for r in self.pick(&rt, targets) {
                        out.push(option(predicate, &[&x, &r], &[&x, &r]));
                    }
                }
                if out.is_empty() {
                    return Err(CompileError::Absent {
                        type_name: rt,
                        what: "receptacle",
                    });
                }
            }
            HouseholdAction::HeatObject
            | HouseholdAction::CoolObject
            | HouseholdAction::CleanObject => {
                let p = match action {
                    HouseholdAction::HeatObject => "isHot",
                    HouseholdAction::CoolObject => "isCool",
                    _ => "isClean",
                };
                let done = |o: &str| f.holds(p, &[o]);
                for x in self.subject(action, &t, "movable object", movable, done)? {
                    out.push(option(p, &[&x], &[&x]));
                }
            }
            HouseholdAction::SliceObject => {
                let ok = |o: &str| f.holds("sliceable", &[o]);
                let done = |o: &str| f.holds("isSliced", &[o]);
                for x in self.subject(action, &t, "sliceable object", ok, done)? {
                    out.push(option("isSliced", &[&x], &[&x]));
                }
            }
            HouseholdAction::ToggleObject => {
                let ok = |o: &str| f.holds("toggleable", &[o]);
                let done = |o: &str| f.holds("isToggled", &[o]);
                for x in self.subject(action, &t, "toggleable object", ok, done)? {
                    out.push(option("isToggled", &[&x], &[&x]));
                }
            }
        }
        Ok(out)
    }

    /// Where `PutObject` may put `x` into a `rt`: the receptacles of that type that do
    /// not already hold it (`false`), else the receptacle objects (`true`: bowls,
    /// plates...). Not the receptacle `x` was just taken from, unchanged, while another
    /// one is left: putting it straight back achieves nothing.
    fn put_targets(&self, x: &str, rt: &str) -> (Vec<String>, bool) {
        let f = self.facts;
        let source = self.memory.taken_from.get(x);
        let not_back = |mut v: Vec<String>| {
            if v.iter().any(|r| Some(r) != source) {
                v.retain(|r| Some(r) != source);
            }
            v
        };
        let recs: Vec<String> = f
            .receptacles(rt)
            .into_iter()
            .filter(|r| !f.holds("inReceptacle", &[x, r]))
            .collect();
        if !recs.is_empty() {
            return (not_back(recs), false);
        }
        let held = f.held();
        let outers: Vec<String> = f
            .objects(rt)
            .into_iter()
            .filter(|m| m != x && !held.contains(m))
            .filter(|m| f.holds("isReceptacleObject", &[m]))
            .filter(|m| !f.holds("inReceptacleObject", &[x, m]))
            .collect();
        (not_back(outers), true)
    }

    /// The instances the next subgoal would act on at the place gone to (for a put, the
    /// receptacle it will go into).
    fn next_objects(&self, next: &Subgoal) -> Option<Vec<String>> {
        let f = self.facts;
        let t = self.resolve(next.args.first()?).ok()?;
        let held = f.held();
        let action = HouseholdAction::of(next)?;
        let list: Vec<String> = match action {
            HouseholdAction::PutObject => {
                // Where the held instance of its object will go.
                let x = f.objects(&t).into_iter().find(|o| held.contains(o))?;
                let rt = self.resolve(next.args.get(1)?).ok()?;
                let (targets, _) = self.put_targets(&x, &rt);
                self.pick(&rt, targets)
            }
            HouseholdAction::PickupObject
            | HouseholdAction::SliceObject
            | HouseholdAction::ToggleObject => {
                let all: Vec<String> = f
                    .objects(&t)
                    .into_iter()
                    .filter(|o| !held.contains(o))
                    .collect();
                // As in `subject`: a pickup avoids what the agent placed, slicing and
                // toggling mean the bound instance wherever it is.
                let pickup = action == HouseholdAction::PickupObject;
                if let Some(b) = pickup.then(|| self.sliced_bound(&t, &all)).flatten() {
                    vec![b]
                } else if let Some(b) = (!pickup).then(|| self.bound_among(&t, &all)).flatten() {
                    vec![b]
                } else {
                    let all = self.prefer_unplaced(all);
                    match self.bound_among(&t, &all) {
                        Some(b) => vec![b],
                        None => all,
                    }
                }
            }
            _ => return None,
        };
        (!list.is_empty()).then_some(list)
    }
}

#[cfg(test)]
mod tests;
