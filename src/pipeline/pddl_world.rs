//! A household world read from a PDDL problem (ALFRED's predicates): for problems that
//! come without an ALFRED trajectory, such as ALFRED's own generated problems or a
//! robot's current state written as PDDL.
//!
//! Subgoals compile through the household compiler ([`crate::household::compile`]) into
//! ground disjunctive goals over the instances of the named types
//! (`PickupObject(apple)` = holding one of the apples), with the ALFRED world's rules:
//! once an instance is picked, placed, heated..., later subgoals naming its type mean it;
//! a placed object counts once its receptacle is closed again. Types are the problem's `otype`/`rtype` objects (`AppleType`). Goals
//! read from requests compile over the same instances; the problem's own `:goal` is
//! planned for only when a request requires it ([`PddlWorld::problem_goal`]). The problem
//! is grounded once, on first use, and the native solver searches goal views over it.

use std::collections::{BTreeMap, BTreeSet};
use std::sync::Arc;

use crate::goal::Goal as RequestGoal;
use crate::household::{
    compile_subgoal, ChainMemory, Choice, CompiledSubgoal, HouseholdFacts, Rules,
};
use crate::pddl::ast::{Condition, PlanStep};
use crate::pddl::{Domain, Problem};
use crate::scene::Scene;
use crate::subgoal::{Subgoal, SubgoalVocabulary};
use crate::task::Task;
use crate::validate;

use super::context::ContextSource;
use super::grounded::GroundedProblem;
use super::world::{ContextMode, GroundingContext, Refusal, World};

/// A household-domain PDDL problem as a planner world.
#[derive(Debug, Clone)]
pub struct PddlWorld {
    core: GroundedProblem,
    scene: Option<Scene>,
    context: ContextSource,
    /// Lower-case instance name -> lower-case type (`apple`).
    type_of: BTreeMap<String, String>,
    /// The instances typed by `objectType` (the rest of `type_of` are receptacles).
    objects: BTreeSet<String>,
    /// Lower-case type -> the spelling of its type object (`AppleType`).
    type_objects: BTreeMap<String, String>,
}

/// A chain state: the validator's state and what the chain did so far.
#[derive(Debug, Clone)]
pub struct PddlState {
    state: validate::State,
    memory: ChainMemory,
}

/// A compiled subgoal of a household PDDL problem.
pub type PddlGoal = CompiledSubgoal;

const RULES: Rules = Rules {
    choice: Choice::Any,
    closed_after_put: true,
};

impl PddlWorld {
    /// The world of `problem` in `domain`; `scene` gives the context's geometry.
    pub fn new(domain: Domain, problem: Problem, scene: Option<Scene>) -> Result<Self, Refusal> {
        let mut w = PddlWorld {
            core: GroundedProblem::new(domain, problem)?,
            scene,
            context: ContextSource::default(),
            type_of: BTreeMap::new(),
            objects: BTreeSet::new(),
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
        // In the order of the facts' text (`objectType` before `receptacleType`), so
        // that an instance given two types keeps the same one every run.
        let exec = &w.core.exec;
        let mut typings: Vec<(u8, String, String)> = exec
            .initial_state()
            .facts()
            .filter(|f| f.arity() == 2)
            .filter_map(|f| {
                let rank = match exec.predicate_name(f.predicate()).as_str() {
                    "objecttype" => 0,
                    "receptacletype" => 1,
                    _ => return None,
                };
                let mut args = f.args().map(|o| exec.object_name(o).as_str().to_string());
                Some((rank, args.next()?, args.next()?))
            })
            .collect();
        typings.sort();
        for (rank, instance, ty) in typings {
            let t = ty.strip_suffix("type").unwrap_or(&ty).to_string();
            if rank == 0 {
                w.objects.insert(instance.clone());
            }
            w.type_of.insert(instance, t);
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

    fn instances(&self, t: &str) -> Vec<String> {
        self.type_of
            .iter()
            .filter(|(_, v)| *v == t)
            .map(|(k, _)| k.clone())
            .collect()
    }
}

/// A state of the problem as the household compiler reads it: the validator's state
/// itself, read through the compiled world's names (nothing converted per compile).
struct PddlFacts<'a> {
    world: &'a PddlWorld,
    state: &'a validate::State,
}

impl PddlFacts<'_> {
    fn exec(&self) -> &validate::World {
        &self.world.core.exec
    }

    /// The second arguments of `predicate(first, ?)`, lower case, sorted.
    fn second_args(&self, predicate: &str, first: &str) -> Vec<String> {
        let exec = self.exec();
        let (Some(p), Some(first)) = (exec.predicate(predicate), exec.object(first)) else {
            return Vec::new();
        };
        let mut out: Vec<String> = self
            .state
            .facts()
            .filter(|f| f.predicate() == p && f.arity() == 2)
            .filter_map(|f| {
                let mut args = f.args();
                (args.next() == Some(first)).then(|| args.next()).flatten()
            })
            .map(|o| exec.object_name(o).as_str().to_string())
            .collect();
        out.sort();
        out
    }

    /// The instances of a type that are objects (`true`) or receptacles (`false`).
    fn typed(&self, type_name: &str, objects: bool) -> Vec<String> {
        self.world
            .instances(type_name)
            .into_iter()
            .filter(|i| self.world.objects.contains(i) == objects)
            .collect()
    }
}

impl HouseholdFacts for PddlFacts<'_> {
    fn has_type(&self, type_name: &str) -> bool {
        self.world.type_of.values().any(|v| v == type_name)
    }

    fn objects(&self, type_name: &str) -> Vec<String> {
        self.typed(type_name, true)
    }

    fn receptacle_objects(&self) -> Vec<String> {
        self.world
            .objects
            .iter()
            .filter(|o| self.holds("isReceptacleObject", &[o.as_str()]))
            .cloned()
            .collect()
    }

    fn receptacles(&self, type_name: &str) -> Vec<String> {
        self.typed(type_name, false)
    }

    fn type_of(&self, instance: &str) -> Option<String> {
        self.world.type_of.get(instance).cloned()
    }

    fn movable(&self, object: &str) -> bool {
        self.world.objects.contains(object)
    }

    fn holds(&self, predicate: &str, args: &[&str]) -> bool {
        let exec = self.exec();
        let Some(p) = exec.predicate(predicate) else {
            return false;
        };
        let ids: Option<Vec<validate::ObjectId>> = args.iter().map(|a| exec.object(a)).collect();
        ids.is_some_and(|ids| self.state.contains(&validate::Fact::new(p, &ids)))
    }

    fn agent(&self) -> Option<String> {
        let exec = self.exec();
        let p = exec.predicate("atlocation")?;
        self.state
            .facts()
            .filter(|f| f.predicate() == p && f.arity() == 2)
            .filter_map(|f| f.args().next())
            .map(|o| exec.object_name(o).as_str().to_string())
            .min()
    }

    fn held(&self) -> Vec<String> {
        match self.agent() {
            Some(agent) => self.second_args("holds", &agent),
            None => Vec::new(),
        }
    }

    fn locations_of(&self, instance: &str) -> Vec<String> {
        let mut out = self.second_args("receptacleatlocation", instance);
        out.extend(self.second_args("objectatlocation", instance));
        out
    }

    fn cost_to(&self, _instance: &str) -> u64 {
        0
    }

    fn declares(&self, predicate: &str) -> bool {
        self.world
            .core
            .domain
            .predicates
            .iter()
            .any(|d| d.name.as_str().eq_ignore_ascii_case(predicate))
    }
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
            memory: ChainMemory::default(),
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
    ) -> Result<PddlGoal, Refusal> {
        let facts = PddlFacts {
            world: self,
            state: &s.state,
        };
        compile_subgoal(&facts, &s.memory, RULES, subgoal, next)
            .map_err(|e| Refusal::new(format!("{subgoal}: {e}")))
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

    fn advance_validates(&self) -> bool {
        true
    }

    fn advance(
        &self,
        s: &PddlState,
        goal: Option<&PddlGoal>,
        plan: &[PlanStep],
    ) -> Result<PddlState, Refusal> {
        let state = self.core.run(&s.state, plan)?;
        let after = PddlFacts {
            world: self,
            state: &state,
        };
        let mut memory = s.memory.clone();
        // The option's atom binds instances; the whole condition (a put's receptacle
        // closed again) must hold too.
        let reached = memory.record(&after, plan, goal)
            && goal.is_none_or(|g| self.core.exec.check(&state, &g.condition).unwrap_or(false));
        if !reached {
            return Err(Refusal::new("the sub-plan does not reach its subgoal"));
        }
        Ok(PddlState { state, memory })
    }

    fn detour(&self, subgoal: &Subgoal, plan: &[PlanStep]) -> usize {
        crate::alfred::detour(subgoal, plan)
    }

    fn check_plan(&self, problem: &Problem, plan: &[PlanStep]) -> Result<u64, Refusal> {
        self.core.check_plan(problem, plan)
    }

    fn check_sub_plan(
        &self,
        state: &Self::State,
        goal: &Condition,
        plan: &[PlanStep],
    ) -> Result<(), Refusal> {
        self.core.check_from(&state.state, goal, plan)
    }
}
