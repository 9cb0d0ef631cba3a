//! A household world read from a PDDL problem (ALFRED's predicates): for problems that
//! come without an ALFRED trajectory, such as ALFRED's own generated problems or a
//! robot's current state written as PDDL.
//!
//! Subgoals compile into ground disjunctive goals over the instances of the named types
//! (`PickupObject(apple)` = holding one of the apples), bound along the chain as in the
//! ALFRED world: once an instance is picked, placed, heated..., later subgoals naming its
//! type mean it. Types are the problem's `otype`/`rtype` objects (`AppleType`). Goals
//! read from requests compile over the same instances; the problem's own `:goal` is
//! planned for only when a request requires it ([`PddlWorld::problem_goal`]). The problem
//! is grounded once, on first use, and the native solver searches goal views over it.

use std::collections::{BTreeMap, BTreeSet};
use std::sync::Arc;

use crate::goal::Goal as RequestGoal;
use crate::household::HouseholdAction;
use crate::pddl::ast::{Atom, Condition, Name, PlanStep, Span, Term};
use crate::pddl::{Domain, Problem};
use crate::scene::Scene;
use crate::subgoal::{Subgoal, SubgoalVocabulary};
use crate::task::Task;
use crate::validate;

use super::context::ContextSource;
use super::grounded::GroundedProblem;
use super::world::{ContextMode, GroundingContext, Refusal, World};

type Fact = (String, Vec<String>);

/// A household-domain PDDL problem as a planner world.
#[derive(Debug, Clone)]
pub struct PddlWorld {
    core: GroundedProblem,
    scene: Option<Scene>,
    context: ContextSource,
    /// Lower-case instance name -> lower-case type (`apple`).
    type_of: BTreeMap<String, String>,
    /// Lower-case type -> the spelling of its type object (`AppleType`).
    type_objects: BTreeMap<String, String>,
}

/// A chain state: the validator's state and the bindings made so far.
#[derive(Debug, Clone)]
pub struct PddlState {
    state: validate::State,
    bindings: BTreeMap<String, String>,
    placed: BTreeSet<String>,
}

/// A compiled subgoal: the goal and, per way of reaching it, the atom that shows it and
/// the instances to bind then.
#[derive(Debug, Clone)]
pub struct PddlGoal {
    condition: Condition,
    options: Vec<(Fact, Vec<String>)>,
    action: HouseholdAction,
}

impl PddlGoal {
    /// The goal condition.
    pub fn condition(&self) -> &Condition {
        &self.condition
    }
}

fn atom(predicate: &str, args: &[&str]) -> Condition {
    Condition::Atom(Atom {
        predicate: Name::new(predicate),
        args: args.iter().map(|a| Term::Const(Name::new(*a))).collect(),
        span: Span::default(),
    })
}

fn fact(predicate: &str, args: &[&str]) -> Fact {
    (
        predicate.to_ascii_lowercase(),
        args.iter().map(|a| a.to_ascii_lowercase()).collect(),
    )
}

impl PddlWorld {
    /// The world of `problem` in `domain`; `scene` gives the context's geometry.
    pub fn new(domain: Domain, problem: Problem, scene: Option<Scene>) -> Result<Self, Refusal> {
        let mut w = PddlWorld {
            core: GroundedProblem::new(domain, problem)?,
            scene,
            context: ContextSource::default(),
            type_of: BTreeMap::new(),
            type_objects: BTreeMap::new(),
        };
        for o in w
            .core
            .problem
            .objects
            .iter()
            .chain(&w.core.domain.constants)
        {
            let n = o.name.as_str();
            if let Some(t) = n.strip_suffix("type") {
                w.type_objects
                    .insert(t.to_string(), o.name.original().to_string());
            }
        }
        for (p, args) in w.facts(w.core.exec.initial_state()) {
            if (p == "objecttype" || p == "receptacletype") && args.len() == 2 {
                let t = args[1].strip_suffix("type").unwrap_or(&args[1]).to_string();
                w.type_of.insert(args[0].clone(), t);
            }
        }
        Ok(w)
    }

    /// Writes contexts this way.
    pub fn with_context(mut self, context: ContextSource) -> Self {
        self.context = context;
        self
    }

    /// The problem it plans in.
    pub fn problem(&self) -> &Problem {
        &self.core.problem
    }

    /// The problem's own `:goal`, for a request that requires it
    /// ([`PlanRequest::require_goal`](super::PlanRequest::require_goal)).
    pub fn problem_goal(&self) -> &Condition {
        &self.core.problem.goal
    }

    /// Lower-case type -> the instances of that type.
    fn type_instances(&self) -> BTreeMap<String, Vec<String>> {
        let mut out: BTreeMap<String, Vec<String>> = BTreeMap::new();
        for (name, t) in &self.type_of {
            let spelled = self
                .core
                .exec
                .object(name)
                .map(|o| self.core.exec.object_name(o).original().to_string())
                .unwrap_or_else(|| name.clone());
            out.entry(t.clone()).or_default().push(spelled);
        }
        out
    }

    fn facts(&self, state: &validate::State) -> BTreeSet<Fact> {
        state
            .facts()
            .map(|f| {
                let a = self.core.exec.to_atom(f);
                (
                    a.predicate.as_str().to_string(),
                    a.args
                        .iter()
                        .map(|t| t.name().as_str().to_string())
                        .collect(),
                )
            })
            .collect()
    }

    fn resolve(&self, subgoal: &Subgoal, arg: &str) -> Result<String, Refusal> {
        let key = arg.to_ascii_lowercase();
        let base = key.strip_suffix("sliced").unwrap_or(&key).to_string();
        [key, base]
            .into_iter()
            .find(|t| self.type_of.values().any(|v| v == t))
            .ok_or_else(|| Refusal::new(format!("{subgoal}: no {arg} in this scene")))
    }

    fn instances(&self, t: &str) -> Vec<String> {
        self.type_of
            .iter()
            .filter(|(_, v)| *v == t)
            .map(|(k, _)| k.clone())
            .collect()
    }
}

/// Facts of one predicate, indexed by the first argument.
fn second_args(facts: &BTreeSet<Fact>, predicate: &str, first: &str) -> Vec<String> {
    facts
        .iter()
        .filter(|(p, a)| p == predicate && a.len() == 2 && a[0] == first)
        .map(|(_, a)| a[1].clone())
        .collect()
}

impl World for PddlWorld {
    type State = PddlState;
    type Goal = PddlGoal;

    fn domain(&self) -> &Domain {
        &self.core.domain
    }

    fn vocabulary(&self) -> Arc<SubgoalVocabulary> {
        crate::household::vocabulary()
    }

    fn initial_state(&self) -> PddlState {
        PddlState {
            state: self.core.exec.initial_state().clone(),
            bindings: BTreeMap::new(),
            placed: BTreeSet::new(),
        }
    }

    fn refined_context(&self, goal: &str, instruction: &str) -> Result<GroundingContext, Refusal> {
        let mode = self.context.mode;
        match &self.scene {
            Some(scene) => self
                .context
                .refined_context(scene, goal, instruction, mode, None),
            None => self.context(goal),
        }
    }

    fn context(&self, goal: &str) -> Result<GroundingContext, Refusal> {
        let mode = self.context.mode;
        match &self.scene {
            Some(scene) => self.context.context(scene, goal, mode, None),
            None if mode == ContextMode::None => Ok(GroundingContext {
                scene_types: self.type_objects.keys().cloned().collect(),
                ..Default::default()
            }),
            None => Err(Refusal::new(format!(
                "the {mode} context needs a scene (give --scene, or names with coordinates)"
            ))),
        }
    }

    fn compile(
        &self,
        s: &PddlState,
        subgoal: &Subgoal,
        next: Option<&Subgoal>,
    ) -> Result<(PddlGoal, Problem), Refusal> {
        let action = HouseholdAction::of(subgoal).ok_or_else(|| {
            Refusal::new(format!(
                "{subgoal}: `{}` is not a household verb",
                subgoal.action
            ))
        })?;
        if subgoal.args.len() != action.arity() {
            return Err(Refusal::new(format!(
                "{subgoal}: {action} takes {} argument(s)",
                action.arity()
            )));
        }
        let facts = self.facts(&s.state);
        let has = |p: &str, a: &[&str]| facts.contains(&fact(p, a));
        let agent = facts
            .iter()
            .find(|(p, a)| p == "atlocation" && a.len() == 2)
            .map(|(_, a)| a[0].clone())
            .ok_or_else(|| Refusal::new("the problem has no agent location"))?;
        let held: Vec<String> = second_args(&facts, "holds", &agent);
        let t = self.resolve(subgoal, &subgoal.args[0])?;
        let objects: Vec<String> = self
            .instances(&t)
            .into_iter()
            .filter(|o| facts.iter().any(|(p, a)| p == "objecttype" && a[0] == *o))
            .collect();
        // The instance meant: held, else bound, else every candidate (unplaced first).
        // A new pickup does not take back the bound instance once the agent placed it,
        // while another is still unplaced ("two pillows": the second pillow).
        let pickup = action == HouseholdAction::PickupObject;
        let subject =
            |ok: &dyn Fn(&str) -> bool| -> Vec<String> {
                if let Some(h) = held.iter().find(|h| objects.contains(h) && ok(h)) {
                    return vec![h.clone()];
                }
                let mut c: Vec<String> = objects.iter().filter(|o| ok(o)).cloned().collect();
                let unplaced_left = c.iter().any(|x| !s.placed.contains(x));
                if let Some(b) = s.bindings.get(&t).filter(|b| {
                    c.contains(b) && !(pickup && s.placed.contains(*b) && unplaced_left)
                }) {
                    return vec![b.clone()];
                }
                if c.iter().any(|x| !s.placed.contains(x)) {
                    c.retain(|x| !s.placed.contains(x));
                }
                c
            };
        let mut options: Vec<(Fact, Vec<String>)> = Vec::new();
        match action {
            HouseholdAction::GotoLocation => {
                let mut spots: Vec<(String, String)> = Vec::new();
                for i in self.instances(&t) {
                    if held.contains(&i) {
                        continue;
                    }
                    for l in second_args(&facts, "receptacleatlocation", &i)
                        .into_iter()
                        .chain(second_args(&facts, "objectatlocation", &i))
                    {
                        spots.push((i.clone(), l));
                    }
                }
                if let Some(n) = next.filter(|n| {
                    matches!(
                        HouseholdAction::of(n),
                        Some(
                            HouseholdAction::PickupObject
                                | HouseholdAction::SliceObject
                                | HouseholdAction::ToggleObject
                        )
                    )
                }) {
                    // The next subgoal is not checked yet: it may lack its argument.
                    let target = n.args.first().map(|a| self.resolve(n, a));
                    if let Some(Ok(nt)) = target {
                        let wanted: BTreeSet<String> = self
                            .instances(&nt)
                            .iter()
                            .flat_map(|o| second_args(&facts, "objectatlocation", o))
                            .collect();
                        if spots.iter().any(|(_, l)| wanted.contains(l)) {
                            spots.retain(|(_, l)| wanted.contains(l));
                        }
                    }
                }
                if let Some(b) = s.bindings.get(&t) {
                    if spots.iter().any(|(i, _)| i == b) {
                        spots.retain(|(i, _)| i == b);
                    }
                }
                for (i, l) in spots {
                    options.push((fact("atLocation", &[&agent, &l]), vec![i]));
                }
            }
            HouseholdAction::PickupObject => {
                for x in subject(&|_| true) {
                    options.push((fact("holds", &[&agent, &x]), vec![x]));
                }
            }
            HouseholdAction::PutObject => {
                let rt = self.resolve(subgoal, &subgoal.args[1])?;
                let outers = self.instances(&rt);
                for x in subject(&|_| true) {
                    for r in outers.iter().filter(|r| **r != x) {
                        let p = if has("isReceptacleObject", &[r]) {
                            "inReceptacleObject"
                        } else {
                            "inReceptacle"
                        };
                        if !has(p, &[&x, r]) {
                            options.push((fact(p, &[&x, r]), vec![x.clone(), r.clone()]));
                        }
                    }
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
                for x in subject(&|o| !has(p, &[o])) {
                    options.push((fact(p, &[&x]), vec![x]));
                }
            }
            HouseholdAction::SliceObject => {
                for x in subject(&|o| has("sliceable", &[o]) && !has("isSliced", &[o])) {
                    options.push((fact("isSliced", &[&x]), vec![x]));
                }
            }
            HouseholdAction::ToggleObject => {
                for x in subject(&|o| has("toggleable", &[o]) && !has("isToggled", &[o])) {
                    options.push((fact("isToggled", &[&x]), vec![x]));
                }
            }
        }
        if options.is_empty() {
            return Err(Refusal::new(format!(
                "{subgoal}: nothing in this scene to act on"
            )));
        }
        let declared = |p: &str| {
            self.core
                .domain
                .predicates
                .iter()
                .any(|d| d.name.as_str() == p)
        };
        if let Some(((p, _), _)) = options.iter().find(|((p, _), _)| !declared(p)) {
            return Err(Refusal::new(format!("{subgoal}: the domain has no `{p}`")));
        }
        // A placed object counts once its receptacle is closed again.
        let atoms: Vec<Condition> = options
            .iter()
            .map(|((p, a), _)| {
                let goal = atom(p, &a.iter().map(String::as_str).collect::<Vec<_>>());
                match a.get(1) {
                    Some(r) if p == "inreceptacle" && has("openable", &[r]) => {
                        Condition::And(vec![goal, Condition::Not(Box::new(atom("opened", &[r])))])
                    }
                    _ => goal,
                }
            })
            .collect();
        let condition = if atoms.len() == 1 {
            atoms.into_iter().next().unwrap_or_default()
        } else {
            Condition::Or(atoms)
        };
        let problem = self.core.goal_problem(&s.state, &condition);
        Ok((
            PddlGoal {
                condition,
                options,
                action,
            },
            problem,
        ))
    }

    fn compile_goal(&self, goal: &RequestGoal) -> Result<Condition, Refusal> {
        let init = self.core.exec.initial_state();
        self.core.compile_goal(goal, init, self.type_instances())
    }

    fn goal_problem(&self, s: &PddlState, goal: &Condition) -> Problem {
        self.core.goal_problem(&s.state, goal)
    }

    fn ground_view(&self, s: &PddlState, goal: &Condition) -> Option<Task> {
        self.core.ground_view(&s.state, goal)
    }

    fn advance(
        &self,
        s: &PddlState,
        goal: Option<&PddlGoal>,
        plan: &[PlanStep],
    ) -> Result<PddlState, Refusal> {
        let state = self.core.run(&s.state, plan)?;
        let mut next = PddlState {
            state,
            bindings: s.bindings.clone(),
            placed: s.placed.clone(),
        };
        let Some(goal) = goal else {
            return Ok(next);
        };
        let facts = self.facts(&next.state);
        let Some((_, names)) = goal.options.iter().find(|(f, _)| facts.contains(f)) else {
            return Err(Refusal::new("the sub-plan does not reach its subgoal"));
        };
        for n in names {
            if let Some(t) = self.type_of.get(n) {
                next.bindings.insert(t.clone(), n.clone());
            }
        }
        if let Some(x) = names.first() {
            match goal.action {
                HouseholdAction::PutObject => {
                    next.placed.insert(x.clone());
                }
                HouseholdAction::PickupObject => {
                    next.placed.remove(x);
                }
                _ => {}
            }
        }
        Ok(next)
    }

    fn detour(&self, subgoal: &Subgoal, plan: &[PlanStep]) -> usize {
        crate::alfred::detour(subgoal, plan)
    }

    fn check_plan(&self, problem: &Problem, plan: &[PlanStep]) -> Result<u64, Refusal> {
        self.core.check_plan(problem, plan)
    }
}
