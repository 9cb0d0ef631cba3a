//! The [`World`] trait: what the planner plans in.
//!
//! A world owns a PDDL domain and one task's initial state; it writes the proposer's
//! context, compiles the goals read from requests and the subgoals that serve them into
//! PDDL goals and problems from a chain state, advances the chain by a plan, and
//! validates plans. The planner knows nothing else about it, so the same chaining,
//! goal checking and fallback serve the ALFRED household world and any other domain.

use std::fmt;
use std::str::FromStr;
use std::sync::Arc;

use crate::goal::{Goal, GoalVocabulary};
use crate::pddl::ast::{Condition, PlanStep};
use crate::pddl::{Domain, Problem};
use crate::subgoal::{Subgoal, SubgoalVocabulary};
use crate::task::Task;

/// Which scene text the proposer reads beside the goal (the paper's contexts).
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, Default, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "lowercase")]
pub enum ContextMode {
    /// The goal sentence alone.
    #[default]
    None,
    /// The object types present in the scene.
    Scene,
    /// Graph2NL paths from the agent to the instances of the target type.
    Graph,
    /// One agent->node relation per node.
    Full,
}

impl ContextMode {
    /// All modes, in a fixed order.
    pub const ALL: [ContextMode; 4] = [
        ContextMode::None,
        ContextMode::Scene,
        ContextMode::Graph,
        ContextMode::Full,
    ];

    /// `none`, `scene`, `graph` or `full`.
    pub fn as_str(&self) -> &'static str {
        match self {
            ContextMode::None => "none",
            ContextMode::Scene => "scene",
            ContextMode::Graph => "graph",
            ContextMode::Full => "full",
        }
    }
}

impl fmt::Display for ContextMode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for ContextMode {
    type Err = super::Error;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        ContextMode::ALL
            .into_iter()
            .find(|m| m.as_str().eq_ignore_ascii_case(s))
            .ok_or_else(|| super::Error::UnknownContext(s.to_string()))
    }
}

/// The context a world builds for a goal sentence.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct GroundingContext {
    /// The text the proposer reads after `<SEP>` (empty for [`ContextMode::None`]).
    pub text: String,
    /// The target type the text is about, when one was determined (lower-case).
    pub target: Option<String>,
    /// Lower-case object types present in the scene, for proposers that constrain output.
    pub scene_types: Vec<String>,
    /// What goals in this world may say, for proposers that read goals and constrain
    /// them to goals the world can state.
    pub goal_vocabulary: Option<GoalVocabulary>,
    /// The context of a second mode, for a proposer that reads the goal from another
    /// context than the one writing the subgoals
    /// ([`GoalFirstProposer`](crate::subgoal::GoalFirstProposer)); `None` when none was
    /// asked for ([`ContextSource::goal_mode`](super::ContextSource::goal_mode)).
    pub goal_context: Option<String>,
    /// Why [`text`](Self::text) is empty where its mode writes one, when the world
    /// refused it but wrote the goal context ("no bowl in this scene": the graph
    /// context's target is missing, the goal is read from the scene's types).
    pub text_refused: Option<String>,
}

/// Why a world refused a subgoal, a context or a plan. An answer, not an error: the
/// planner records it and tries the next candidate.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Refusal {
    /// A sentence for people ("no sofa in this scene").
    pub reason: String,
}

impl Refusal {
    /// A refusal with this reason.
    pub fn new(reason: impl Into<String>) -> Self {
        Refusal {
            reason: reason.into(),
        }
    }
}

impl fmt::Display for Refusal {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.reason)
    }
}

impl std::error::Error for Refusal {}

/// What the planner plans in: a domain, one task's initial state, goal and subgoal
/// compilation, chaining and plan validation.
///
/// `State` is the state of a chain: the PDDL state plus whatever the world tracks along
/// it (in ALFRED, which instance each type name is bound to).
pub trait World {
    /// The state of a chain.
    type State: Clone;

    /// A compiled subgoal: whatever the world keeps of it (in ALFRED, the instances it
    /// was grounded on) and, through `as_ref`, the ground condition that shows it is
    /// reached. A world that keeps nothing else uses [`Condition`] itself.
    type Goal: AsRef<Condition>;

    /// The PDDL domain every problem of this world uses.
    fn domain(&self) -> &Domain;

    /// The verbs its subgoals are written in; the planner hands them to the proposer,
    /// and [`compile`](Self::compile) refuses any other.
    fn vocabulary(&self) -> Arc<SubgoalVocabulary>;

    /// The task's initial chain state.
    fn initial_state(&self) -> Self::State;

    /// The proposer's context for `goal` in this scene; a refusal when the goal names
    /// nothing the scene holds and the context needs a target. Which context a world
    /// writes is its own business and its proposer's: the scene worlds write the one
    /// their [`ContextSource`](super::ContextSource) says (the mode the model was
    /// trained with, [`ModelContext::source`](super::ModelContext::source)).
    fn context(&self, goal: &str) -> Result<GroundingContext, Refusal>;

    /// The context for `goal` refined by the user's first step `instruction` ("walk to
    /// the microwave"). The default ignores the instruction; scene worlds keep the graph
    /// context to the paths through the place it names
    /// ([`ContextSource::refined_context`](super::ContextSource::refined_context)).
    fn refined_context(&self, goal: &str, instruction: &str) -> Result<GroundingContext, Refusal> {
        let _ = instruction;
        self.context(goal)
    }

    /// Compiles `subgoal` from `state` into the world's goal (its condition, through
    /// `as_ref`, shows it is reached); `next` is the subgoal after it, when there is one (a
    /// `GotoLocation` can then go where the next subgoal acts). A refusal when the
    /// subgoal means nothing here (unknown types, wrong arity, nothing to pick up...).
    /// The planner writes the condition's problem ([`goal_problem`](Self::goal_problem))
    /// only for a solver that reads PDDL.
    fn compile(
        &self,
        state: &Self::State,
        subgoal: &Subgoal,
        next: Option<&Subgoal>,
    ) -> Result<Self::Goal, Refusal>;

    /// Compiles a goal read from a request into a PDDL goal over the world's instances
    /// (see [`goal::compile`](fn@crate::goal::compile)); a refusal says why the world cannot
    /// state it ("no sofa in this scene").
    fn compile_goal(&self, goal: &Goal) -> Result<Condition, Refusal>;

    /// The problem of reaching `goal` (a condition over the world's instances) from
    /// `state`.
    fn goal_problem(&self, state: &Self::State, goal: &Condition) -> Problem;

    /// The ground task of reaching `goal` from `state`, when the world can build it
    /// without grounding again (a goal view over one grounding). Solvers of ground tasks
    /// then search it; `None` (the default) lets every solver read the problem.
    fn ground_view(&self, state: &Self::State, goal: &Condition) -> Option<Task> {
        let _ = (state, goal);
        None
    }

    /// Whether [`advance`](Self::advance) applies a plan with the validator's semantics
    /// and refuses one that misses the compiled goal's condition. The planner then
    /// checks each sub-plan by applying it once, in `advance`, instead of checking it
    /// first ([`check_sub_plan`](Self::check_sub_plan)) and applying it again. The
    /// default is `false`.
    fn advance_validates(&self) -> bool {
        false
    }

    /// The chain state after `plan` runs from `state`; `goal` is the compiled subgoal
    /// the plan reaches (`None` for a fallback plan), so the world can bind the instances
    /// it used. A refusal when the plan does not apply or misses the goal.
    fn advance(
        &self,
        state: &Self::State,
        goal: Option<&Self::Goal>,
        plan: &[PlanStep],
    ) -> Result<Self::State, Refusal>;

    /// Checks that `plan` is applicable in `problem`'s initial state and reaches its
    /// goal; returns its cost under the problem's metric (its length when none).
    fn check_plan(&self, problem: &Problem, plan: &[PlanStep]) -> Result<u64, Refusal>;

    /// Checks that `plan`, a sub-plan, applies from `state` and reaches `goal`. Worlds
    /// that keep their problem compiled for validation check against that (nothing is
    /// compiled again per sub-plan); the default writes the problem and validates it
    /// from scratch, as [`check_plan`](Self::check_plan).
    fn check_sub_plan(
        &self,
        state: &Self::State,
        goal: &Condition,
        plan: &[PlanStep],
    ) -> Result<(), Refusal> {
        self.check_plan(&self.goal_problem(state, goal), plan)
            .map(|_| ())
    }

    /// How many steps of `plan`, the sub-plan that reached `subgoal`, do something the
    /// subgoal did not say: in ALFRED, a move before a pickup (the proposal went to the
    /// wrong place), an object put down to clean another (it picked up the wrong one).
    /// 0 when the subgoal was reached where and how the proposal said.
    /// [`Selection::LeastDetour`](super::Selection::LeastDetour) ranks the proposals that
    /// reach the goal by the sum over their sub-plans. The default counts nothing.
    fn detour(&self, subgoal: &Subgoal, plan: &[PlanStep]) -> usize {
        let _ = (subgoal, plan);
        0
    }
}
