//! What the planner returns: the chained plan, the goal it reaches and where that goal
//! came from, every attempt with its sub-plans and solve statistics, which path was
//! taken, and timings.

use serde_json::{json, Value};

use crate::goal::Goal;
use crate::pddl::ast::PlanStep;
use crate::search::{OutcomeKind, Stats};
use crate::subgoal::{Proposal, Subgoal};

/// How a request ended.
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub enum PlanStatus {
    /// The validated plan achieves the request: it reaches the goal read from it (or
    /// given with it; for proposers that read no goal, every subgoal).
    Achieved,
    /// No candidate and no fallback reached the goal; the reason says why.
    NotAchieved(String),
    /// The total time budget ran out.
    OutOfTime,
    /// The caller cancelled.
    Cancelled,
}

impl PlanStatus {
    /// True for [`PlanStatus::Achieved`].
    pub fn is_achieved(&self) -> bool {
        matches!(self, PlanStatus::Achieved)
    }

    /// `achieved`, `not-achieved`, `out-of-time` or `cancelled`.
    pub fn name(&self) -> &'static str {
        match self {
            PlanStatus::Achieved => "achieved",
            PlanStatus::NotAchieved(_) => "not-achieved",
            PlanStatus::OutOfTime => "out-of-time",
            PlanStatus::Cancelled => "cancelled",
        }
    }
}

/// Which path produced the returned plan.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlanPath {
    /// Every subgoal of proposal `k` (0 = the proposer's best) was reached.
    Proposal(usize),
    /// The goal was solved directly after the first `kept` subgoals of proposal `from`
    /// (`kept` 0 and `from` `None`: from the initial state).
    Fallback {
        /// The proposal whose reached prefix was kept.
        from: Option<usize>,
        /// How many of its subgoals were kept.
        kept: usize,
    },
    /// No plan.
    None,
}

impl PlanPath {
    /// True when the plan came from a proposal without falling back.
    pub fn is_proposal(&self) -> bool {
        matches!(self, PlanPath::Proposal(_))
    }

    /// `proposal 0`, `fallback after 2 subgoals of proposal 1`, `fallback from the start`, `none`.
    pub fn describe(&self) -> String {
        match self {
            PlanPath::Proposal(k) => format!("proposal {k}"),
            PlanPath::Fallback {
                from: Some(k),
                kept,
            } => format!("fallback after {kept} subgoals of proposal {k}"),
            PlanPath::Fallback { from: None, .. } => "fallback from the start".to_string(),
            PlanPath::None => "none".to_string(),
        }
    }
}

/// Which goal the returned plan was checked against.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum GoalSource {
    /// The goal the proposer read from the request ([`PlanReport::read_goal`]).
    Read,
    /// The goal given with the request ([`PlanRequest::required_goal`](super::PlanRequest)).
    Given,
    /// None: the proposer reads no goal, so the plan reaches its subgoals unchecked.
    Unchecked,
    /// No plan was returned.
    #[default]
    None,
}

impl GoalSource {
    /// `read`, `given`, `unchecked` or `none`.
    pub fn name(&self) -> &'static str {
        match self {
            GoalSource::Read => "read",
            GoalSource::Given => "given",
            GoalSource::Unchecked => "unchecked",
            GoalSource::None => "none",
        }
    }
}

/// One solve: a subgoal (or the goal itself, for a fallback) and what the solver did.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct SubPlan {
    /// The subgoal; `None` for the goal of a fallback.
    pub subgoal: Option<Subgoal>,
    /// What the solver's search ended with (`solved`, `unsolvable`, `time-limit`...).
    pub outcome: OutcomeKind,
    /// The ground actions (empty unless solved).
    pub steps: Vec<PlanStep>,
    /// The plan's cost (0 unless solved).
    pub cost: u64,
    /// The solver's statistics and timings.
    pub stats: Stats,
    /// How far relevance pruning cut the problem the solver was given
    /// ([`crate::solver::relevance`]); `None` when it solved the full problem.
    pub pruned: Option<PrunedSize>,
}

/// The objects of a pruned sub-problem against those of the full one.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub struct PrunedSize {
    /// Objects the pruned problem kept.
    pub kept_objects: usize,
    /// Objects of the full problem.
    pub total_objects: usize,
}

/// Why an attempt stopped before reaching its goal.
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub enum AttemptFailure {
    /// The proposal had no subgoals (e.g. unparseable text).
    Empty,
    /// The world cannot state the goal the proposal read ("no sofa in this scene").
    GoalRefused(String),
    /// The world refused subgoal `at` (its index): unknown type, nothing to act on...
    Refused {
        /// Index of the subgoal.
        at: usize,
        /// The world's reason.
        reason: String,
    },
    /// The solver found no plan for subgoal `at`.
    NotSolved {
        /// Index of the subgoal.
        at: usize,
        /// What the solver's search ended with.
        outcome: OutcomeKind,
    },
    /// The solver's plan for subgoal `at` failed validation.
    InvalidSubPlan {
        /// Index of the subgoal.
        at: usize,
        /// The validator's reason.
        reason: String,
    },
    /// Every subgoal was reached but the chained plan misses the goal.
    GoalMissed(String),
    /// The time budget ran out or the caller cancelled during this attempt.
    Stopped,
}

impl AttemptFailure {
    /// A short name of the kind of failure (`goal refused`, `subgoal refused`, `not
    /// solved`, `invalid sub-plan`, `goal missed`, `empty`, `stopped`), for tallies.
    pub fn kind(&self) -> &'static str {
        match self {
            AttemptFailure::Empty => "empty",
            AttemptFailure::GoalRefused(_) => "goal refused",
            AttemptFailure::Refused { .. } => "subgoal refused",
            AttemptFailure::NotSolved { .. } => "not solved",
            AttemptFailure::InvalidSubPlan { .. } => "invalid sub-plan",
            AttemptFailure::GoalMissed(_) => "goal missed",
            AttemptFailure::Stopped => "stopped",
        }
    }

    /// A sentence for people.
    pub fn describe(&self, subgoals: &[Subgoal]) -> String {
        let name = |at: &usize| {
            subgoals
                .get(*at)
                .map(|s| s.to_string())
                .unwrap_or_else(|| format!("#{at}"))
        };
        match self {
            AttemptFailure::Empty => "the proposal has no subgoals".to_string(),
            AttemptFailure::GoalRefused(r) => format!("goal refused: {r}"),
            AttemptFailure::Refused { at, reason } => format!("{}: {reason}", name(at)),
            AttemptFailure::NotSolved { at, outcome } => format!("{}: {outcome}", name(at)),
            AttemptFailure::InvalidSubPlan { at, reason } => {
                format!("{}: invalid sub-plan: {reason}", name(at))
            }
            AttemptFailure::GoalMissed(r) => format!("goal not reached: {r}"),
            AttemptFailure::Stopped => "stopped".to_string(),
        }
    }
}

/// One proposal chained as far as it went.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Attempt {
    /// The proposal's rank (0 = best).
    pub index: usize,
    /// The proposal as the proposer gave it.
    pub proposal: Proposal,
    /// The sub-plans of the reached subgoals, then the failing solve if there was one.
    pub sub_plans: Vec<SubPlan>,
    /// How many subgoals were reached.
    pub reached: usize,
    /// Why it stopped; `None` when it achieved the goal.
    pub failure: Option<AttemptFailure>,
    /// When it achieved the goal: the steps of its sub-plans that its subgoals did not
    /// say ([`World::detour`](super::World::detour)).
    pub detour: Option<usize>,
}

impl Attempt {
    /// Whether the candidate's chained plan reached its goal.
    pub fn served(&self) -> bool {
        self.failure.is_none() && self.detour.is_some()
    }
}

/// Seconds spent in each stage of one request.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
#[non_exhaustive]
pub struct Timings {
    /// Building the context.
    pub context_s: f64,
    /// Asking the proposer.
    pub propose_s: f64,
    /// Compiling goals and subgoals into problems and advancing states.
    pub compile_s: f64,
    /// In the solver (sub-plans and fallback).
    pub solve_s: f64,
    /// Validating plans.
    pub validate_s: f64,
    /// The whole request.
    pub total_s: f64,
}

/// Everything about one planning request.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct PlanReport {
    /// The request sentence.
    pub sentence: String,
    /// The goal read from the request: the one the returned plan reaches (a serving
    /// candidate's, or the fallback's); when nothing was returned, or the goal was
    /// given, the best-ranked goal read that the world could state (else the
    /// best-ranked one read).
    pub read_goal: Option<Goal>,
    /// Which goal the returned plan was checked against.
    pub goal_source: GoalSource,
    /// How it ended.
    pub status: PlanStatus,
    /// Which path produced [`steps`](Self::steps).
    pub path: PlanPath,
    /// The context text the proposer read.
    pub context: String,
    /// Why the world wrote no context, when it refused one ("no sofa in this scene"); a
    /// request can still be planned for without it (with a given goal, or a goal
    /// context the world wrote: [`GroundingContext::text_refused`](super::world::GroundingContext::text_refused)).
    pub context_refusal: Option<String>,
    /// The target type of the context, when one was determined.
    pub target: Option<String>,
    /// The proposer's candidates, best first.
    pub proposals: Vec<Proposal>,
    /// Each candidate as far as it was chained (and the fallback's prefix source).
    pub attempts: Vec<Attempt>,
    /// The subgoals the returned plan reached, in order.
    pub subgoals: Vec<Subgoal>,
    /// The sub-plans of the returned plan, in order (a fallback's last one has no subgoal).
    pub sub_plans: Vec<SubPlan>,
    /// The full ground plan, validated from the initial state (empty unless achieved).
    pub steps: Vec<PlanStep>,
    /// Its cost.
    pub cost: u64,
    /// Steps of the returned sub-plans that their subgoals did not say
    /// ([`World::detour`](super::World::detour)); 0 when the plan came from the fallback.
    pub detour: usize,
    /// Seconds per stage.
    pub timings: Timings,
}

impl PlanReport {
    /// An empty report for `sentence`, nothing achieved yet.
    pub fn new(sentence: &str) -> Self {
        PlanReport {
            sentence: sentence.to_string(),
            read_goal: None,
            goal_source: GoalSource::None,
            status: PlanStatus::NotAchieved(String::new()),
            path: PlanPath::None,
            context: String::new(),
            context_refusal: None,
            target: None,
            proposals: Vec::new(),
            attempts: Vec::new(),
            subgoals: Vec::new(),
            sub_plans: Vec::new(),
            steps: Vec::new(),
            cost: 0,
            detour: 0,
            timings: Timings::default(),
        }
    }

    /// True when the request was achieved.
    pub fn achieved(&self) -> bool {
        self.status.is_achieved()
    }

    /// True when it was achieved by a proposal, without falling back.
    pub fn achieved_without_fallback(&self) -> bool {
        self.achieved() && self.path.is_proposal()
    }

    /// The reason it was not achieved (`None` when achieved).
    pub fn failure_reason(&self) -> Option<String> {
        match &self.status {
            PlanStatus::Achieved => None,
            PlanStatus::NotAchieved(r) => Some(r.clone()),
            PlanStatus::OutOfTime => Some("the time budget ran out".to_string()),
            PlanStatus::Cancelled => Some("cancelled".to_string()),
        }
    }

    /// The report as JSON (for logs and `--json` outputs).
    pub fn to_json(&self) -> Value {
        json!({
            "sentence": self.sentence,
            "read_goal": self.read_goal.as_ref().map(|g| g.to_string()),
            "goal_source": self.goal_source.name(),
            "status": self.status.name(),
            "reason": self.failure_reason(),
            "path": self.path.describe(),
            "context": self.context,
            "context_refusal": self.context_refusal,
            "target": self.target,
            "proposals": self.proposals.iter().map(|p| json!({
                "goal": p.goal.as_ref().map(|g| g.to_string()),
                "text": p.text,
                "score": p.score,
                "subgoals": p.subgoals.iter().map(|s| s.to_string()).collect::<Vec<_>>(),
            })).collect::<Vec<_>>(),
            "attempts": self.attempts.iter().map(|a| json!({
                "index": a.index,
                "reached": a.reached,
                "failure": a.failure.as_ref().map(|f| f.describe(&a.proposal.subgoals)),
                "served": a.served(),
                "detour": a.detour,
            })).collect::<Vec<_>>(),
            "subgoals": self.subgoals.iter().map(|s| s.to_string()).collect::<Vec<_>>(),
            "sub_plans": self.sub_plans.iter().map(sub_plan_json).collect::<Vec<_>>(),
            "plan": self.steps.iter().map(|s| s.to_string()).collect::<Vec<_>>(),
            "cost": self.cost,
            "detour": self.detour,
            "timings": {
                "context_s": self.timings.context_s,
                "propose_s": self.timings.propose_s,
                "compile_s": self.timings.compile_s,
                "solve_s": self.timings.solve_s,
                "validate_s": self.timings.validate_s,
                "total_s": self.timings.total_s,
            },
        })
    }
}

/// A report serialises as [`PlanReport::to_json`] writes it (the `--json` form).
impl serde::Serialize for PlanReport {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        self.to_json().serialize(serializer)
    }
}

fn sub_plan_json(p: &SubPlan) -> Value {
    json!({
        "subgoal": p.subgoal.as_ref().map(|s| s.to_string()),
        "outcome": p.outcome,
        "plan": p.steps.iter().map(|s| s.to_string()).collect::<Vec<_>>(),
        "cost": p.cost,
        "expanded": p.stats.expanded,
        "generated": p.stats.generated,
        "search_s": p.stats.search_s,
        "total_s": p.stats.total_s,
        "objects": p.pruned.map(|s| json!({
            "kept": s.kept_objects,
            "total": s.total_objects,
        })),
    })
}
