//! The [`Planner`]: proposals read a goal from the request and subgoals that serve it;
//! each is chained into a validated plan and accepted only when that plan reaches the
//! goal it was proposed with; the best-ranked accepted one is returned ([`Selection`]);
//! when none is, the best-read goal is solved directly ([`PlannerOptions::fallback`]).

use std::time::Instant;

use log::{debug, info, warn};

use super::chain::{resume, Chain, Clock, SolveEnd, Solves};
use super::request::PlanRequest;
use super::trace::{
    Attempt, AttemptFailure, GoalSource, PlanPath, PlanReport, PlanStatus, SubPlan, Timings,
};
use super::world::{GroundingContext, World};
use super::Error;
use crate::goal::Goal;
use crate::pddl::ast::Condition;
use crate::pddl::Problem;
use crate::solver::SymbolicSolver;

mod options;
mod targets;

use crate::subgoal::{ProposalRequest, SubgoalProposer};
pub use options::{PlannerOptions, Selection};
use targets::Targets;

/// The neuro-symbolic planner: a [`SubgoalProposer`] reads the request's goal and
/// proposes subgoal sequences that serve it, each subgoal becomes a small problem of the
/// [`World`], a [`SymbolicSolver`] solves it from the current state, and the sub-plans
/// are chained into one plan that the world validates from the initial state against
/// the goal the candidate was proposed with.
///
/// Generic over both parts; `Planner<dyn SubgoalProposer, dyn SymbolicSolver>` (from
/// [`Planner::from_boxes`]) picks them at run time.
pub struct Planner<P: ?Sized, S: ?Sized> {
    proposer: Box<P>,
    solver: Box<S>,
    options: PlannerOptions,
}

impl<P: SubgoalProposer, S: SymbolicSolver> Planner<P, S> {
    /// A planner with default options.
    pub fn new(proposer: P, solver: S) -> Self {
        Planner::from_boxes(Box::new(proposer), Box::new(solver))
    }
}

/// A candidate whose chained plan reached its goal.
struct Accepted {
    chain: usize,
    target: Option<usize>,
    score: f64,
    detour: usize,
    cost: u64,
}

impl<P: SubgoalProposer + ?Sized, S: SymbolicSolver + ?Sized> Planner<P, S> {
    /// A planner over boxed parts, with default options.
    pub fn from_boxes(proposer: Box<P>, solver: Box<S>) -> Self {
        Planner {
            proposer,
            solver,
            options: PlannerOptions::default(),
        }
    }

    /// With these options.
    pub fn with_options(mut self, options: PlannerOptions) -> Self {
        self.options = options;
        self
    }

    /// The options.
    pub fn options(&self) -> &PlannerOptions {
        &self.options
    }

    /// The proposer.
    pub fn proposer(&self) -> &P {
        &self.proposer
    }

    /// The solver.
    pub fn solver(&self) -> &S {
        &self.solver
    }

    /// Plans `request` in `world`.
    ///
    /// `Ok` whether or not the request was achieved (see [`PlanReport::status`]); `Err`
    /// only when the proposer or the solver is broken.
    pub fn plan<W: World>(&self, world: &W, request: &PlanRequest) -> Result<PlanReport, Error> {
        let clock = Clock::new(&request.budget);
        let mut timings = Timings::default();
        let mut report = PlanReport::new(&request.sentence);
        let given = request.required_goal.is_some();

        // The context; without it, a request with a given goal can still be planned for.
        let t = Instant::now();
        let context = match &request.instruction {
            Some(i) => world.refined_context(&request.sentence, i),
            None => world.context(&request.sentence),
        };
        let context = match context {
            Ok(c) => {
                // The main text refused, the goal context written: planned on, and said.
                if let Some(reason) = &c.text_refused {
                    info!("no context: {reason}; the goal is read from the goal context");
                    report.context_refusal = Some(reason.clone());
                }
                Some(c)
            }
            Err(refusal) if given => {
                warn!("no context: {refusal}; proposing without one");
                report.context_refusal = Some(refusal.reason);
                None
            }
            Err(refusal) => {
                timings.context_s = t.elapsed().as_secs_f64();
                report.context_refusal = Some(refusal.reason.clone());
                return Ok(finish(
                    report,
                    PlanStatus::NotAchieved(refusal.reason),
                    timings,
                    &clock,
                ));
            }
        };
        let context_refused = context.is_none();
        let context = context.unwrap_or_else(GroundingContext::default);
        timings.context_s = t.elapsed().as_secs_f64();
        report.context = context.text.clone();
        report.target = context.target.clone();

        // The candidates.
        let wanted = self.options.candidates.max(1);
        let t = Instant::now();
        let proposals = self
            .proposer
            .propose(&ProposalRequest {
                goal: request.sentence.clone(),
                context: context.text,
                scene_types: context.scene_types,
                goal_vocabulary: context.goal_vocabulary,
                vocabulary: Some(world.vocabulary()),
                max_candidates: wanted,
                given_goal: None,
                goal_context: context.goal_context,
            })
            .map_err(|source| Error::Proposer {
                name: self.proposer.name().to_string(),
                source,
            })?;
        timings.propose_s = t.elapsed().as_secs_f64();
        report.proposals = proposals.into_iter().take(wanted).collect();
        debug!(
            "{} proposals for {:?}",
            report.proposals.len(),
            request.sentence
        );

        let initial = world.initial_state();
        let mut targets = Targets::default();
        let t = Instant::now();
        if let Some(goal) = &request.required_goal {
            targets.given(world, &initial, goal);
        }
        timings.compile_s += t.elapsed().as_secs_f64();
        let solves = Solves {
            solver: &*self.solver,
            ground_views: self.solver.accepts_ground_tasks(),
            validate_sub_plans: self.options.validate_sub_plans,
            prune: self.options.prune_sub_problems,
            budget: &request.budget,
            clock: &clock,
        };
        let mut unchecked: Option<Problem> = None;
        let mut chains: Vec<Chain<W::State>> = Vec::new();
        let mut attempt_targets: Vec<Option<usize>> = Vec::new();
        let mut accepted: Vec<Accepted> = Vec::new();
        let proposals = report.proposals.clone();

        for (k, proposal) in proposals.iter().enumerate() {
            if let Some(stop) = clock.stop_reason() {
                if !accepted.is_empty() {
                    break;
                }
                return Ok(finish(report, stop, timings, &clock));
            }
            if proposals[..k]
                .iter()
                .any(|p| p.subgoals == proposal.subgoals && p.goal == proposal.goal)
                && !proposal.subgoals.is_empty()
            {
                debug!("proposal {k} repeats an earlier one; skipped");
                continue;
            }
            let mut attempt = Attempt {
                index: k,
                proposal: proposal.clone(),
                sub_plans: Vec::new(),
                reached: 0,
                failure: None,
                detour: None,
            };
            // The goal this candidate must reach.
            let target = if given {
                Some(0)
            } else if let Some(goal) = &proposal.goal {
                let t = Instant::now();
                let i = targets.read(world, &initial, goal);
                timings.compile_s += t.elapsed().as_secs_f64();
                if let Err(reason) = &targets.list[i].compiled {
                    attempt.failure = Some(AttemptFailure::GoalRefused(reason.clone()));
                    report.attempts.push(attempt);
                    continue;
                }
                Some(i)
            } else {
                None
            };
            // With `LeastDetour`, once a goal is served only its candidates compete.
            if let Some(first) = accepted.first() {
                if self.options.selection == Selection::LeastDetour && first.target != target {
                    debug!("proposal {k} serves another goal; skipped");
                    continue;
                }
            }
            if proposal.subgoals.is_empty() {
                attempt.failure = Some(AttemptFailure::Empty);
                report.attempts.push(attempt);
                continue;
            }
            let (mut chain, reused) = resume(&chains, &proposal.subgoals, &initial, k);
            let end = solves.extend(world, &mut chain, &proposal.subgoals, reused, &mut timings)?;
            attempt.reached = chain.subgoals.len();
            attempt.sub_plans = chain.sub_plans.clone();
            attempt.sub_plans.extend(end.failed);
            attempt.failure = end.failure;
            if attempt.failure.is_none() {
                let steps = chain.steps();
                let t = Instant::now();
                let problem = match target.and_then(|i| targets.problem(i)) {
                    Some(p) => p,
                    None => unchecked.get_or_insert_with(|| {
                        world.goal_problem(&initial, &Condition::And(Vec::new()))
                    }),
                };
                let checked = world.check_plan(problem, &steps);
                timings.validate_s += t.elapsed().as_secs_f64();
                match checked {
                    Ok(cost) => {
                        let detour: usize = chain
                            .subgoals
                            .iter()
                            .zip(&chain.sub_plans)
                            .map(|(g, p)| world.detour(g, &p.steps))
                            .sum();
                        info!(
                            "proposal {k} reached its goal with {} actions, {detour} of them detours",
                            steps.len()
                        );
                        attempt.detour = Some(detour);
                        accepted.push(Accepted {
                            chain: chains.len(),
                            target,
                            score: proposal.score,
                            detour,
                            cost,
                        });
                    }
                    Err(refusal) => {
                        attempt.failure = Some(AttemptFailure::GoalMissed(refusal.reason));
                    }
                }
            }
            report.attempts.push(attempt);
            chains.push(chain);
            attempt_targets.push(target);
            if let Some(stop) = end.stopped {
                if !accepted.is_empty() {
                    break;
                }
                return Ok(finish(report, stop, timings, &clock));
            }
            if self.search_is_over(&accepted, proposals.get(k + 1).map(|p| p.score)) {
                break;
            }
        }

        report.read_goal = best_read_goal(&report, &targets);
        if let Some(best) = self.choose(&accepted) {
            let a = &accepted[best];
            let chain = chains.swap_remove(a.chain);
            report.goal_source = match a.target {
                _ if given => GoalSource::Given,
                Some(i) => {
                    report.read_goal = targets.goal(i).cloned();
                    GoalSource::Read
                }
                None => GoalSource::Unchecked,
            };
            report.steps = chain.steps();
            report.path = PlanPath::Proposal(chain.attempt);
            report.subgoals = chain.subgoals;
            report.sub_plans = chain.sub_plans;
            report.cost = a.cost;
            report.detour = a.detour;
            return Ok(finish(report, PlanStatus::Achieved, timings, &clock));
        }

        // Fallback: the given goal, else the best-ranked goal read that the world could
        // state, solved after the deepest prefix a candidate serving it reached, then
        // from the initial state.
        let fallback_target = if given {
            Some(0)
        } else {
            report
                .proposals
                .iter()
                .filter_map(|p| p.goal.as_ref())
                .find_map(|g| {
                    targets.list.iter().position(|t| {
                        t.compiled.is_ok() && t.goal.as_ref().is_some_and(|x| x.equivalent(g))
                    })
                })
        };
        let mut fell_back = false;
        if let (true, Some(ti)) = (self.options.fallback, fallback_target) {
            fell_back = true;
            let deepest = (0..chains.len())
                .filter(|&c| given || attempt_targets[c] == Some(ti))
                .filter(|&c| chains[c].sub_plans.iter().any(|p| !p.steps.is_empty()))
                .max_by_key(|&c| (chains[c].subgoals.len(), std::cmp::Reverse(c)));
            let mut starts: Vec<Option<usize>> = deepest.into_iter().map(Some).collect();
            starts.push(None);
            for from in starts {
                if let Some(stop) = clock.stop_reason() {
                    return Ok(finish(report, stop, timings, &clock));
                }
                let (Some(goal), Some(problem)) = (targets.condition(ti), targets.problem(ti))
                else {
                    break;
                };
                let (state, prefix, kept, attempt_index) = match from {
                    Some(c) => {
                        let chain = &chains[c];
                        let Some(state) = chain.states.last() else {
                            continue;
                        };
                        (
                            state,
                            chain.sub_plans.clone(),
                            chain.subgoals.len(),
                            Some(chain.attempt),
                        )
                    }
                    None => (&initial, Vec::new(), 0, None),
                };
                let SolveEnd::Solved(last) =
                    solves.solve_goal(world, state, goal, kept, &mut timings)?
                else {
                    continue;
                };
                let mut sub_plans: Vec<SubPlan> = prefix;
                sub_plans.push(last);
                let steps = super::chain::concat(&sub_plans);
                let t = Instant::now();
                let checked = world.check_plan(problem, &steps);
                timings.validate_s += t.elapsed().as_secs_f64();
                match checked {
                    Ok(cost) => {
                        info!("fallback reached the goal with {} actions", steps.len());
                        report.subgoals = from
                            .and_then(|c| chains.get(c))
                            .map(|c| c.subgoals.clone())
                            .unwrap_or_default();
                        report.goal_source = if given {
                            GoalSource::Given
                        } else {
                            report.read_goal = targets.goal(ti).cloned();
                            GoalSource::Read
                        };
                        report.sub_plans = sub_plans;
                        report.steps = steps;
                        report.cost = cost;
                        report.path = PlanPath::Fallback {
                            from: attempt_index,
                            kept,
                        };
                        return Ok(finish(report, PlanStatus::Achieved, timings, &clock));
                    }
                    Err(refusal) => warn!("fallback plan rejected by the validator: {refusal}"),
                }
            }
        }

        let reason = failure_reason(&report, context_refused, fell_back);
        Ok(finish(
            report,
            PlanStatus::NotAchieved(reason),
            timings,
            &clock,
        ))
    }

    /// Whether the candidates after the last tried need not be tried.
    fn search_is_over(&self, accepted: &[Accepted], next_score: Option<f64>) -> bool {
        let Some(first) = accepted.first() else {
            return false;
        };
        match self.options.selection {
            // Only an equally scored candidate could still win.
            Selection::BestScore => next_score.is_none_or(|s| s != first.score),
            Selection::LeastDetour => accepted.iter().any(|a| a.detour == 0),
        }
    }

    /// The accepted candidate to return.
    fn choose(&self, accepted: &[Accepted]) -> Option<usize> {
        let first = accepted.first()?;
        let contenders =
            accepted
                .iter()
                .enumerate()
                .filter(|(_, a)| match self.options.selection {
                    Selection::BestScore => a.score == first.score,
                    Selection::LeastDetour => a.target == first.target,
                });
        contenders
            .min_by_key(|(i, a)| (a.detour, *i))
            .map(|(i, _)| i)
    }
}

/// The best-ranked goal read that the world could state, else the best-ranked goal read.
fn best_read_goal(report: &PlanReport, targets: &Targets) -> Option<Goal> {
    let read: Vec<&Goal> = report
        .proposals
        .iter()
        .filter_map(|p| p.goal.as_ref())
        .collect();
    read.iter()
        .find(|g| {
            targets
                .list
                .iter()
                .any(|t| t.compiled.is_ok() && t.goal.as_ref().is_some_and(|x| x.equivalent(g)))
        })
        .or(read.first())
        .map(|g| (*g).clone())
}

fn finish(
    mut report: PlanReport,
    status: PlanStatus,
    mut timings: Timings,
    clock: &Clock,
) -> PlanReport {
    timings.total_s = clock.start.elapsed().as_secs_f64();
    report.timings = timings;
    report.status = status;
    report
}

/// Why nothing was achieved, from the best attempt.
fn failure_reason(report: &PlanReport, context_refused: bool, fell_back: bool) -> String {
    let best = report.attempts.iter().max_by_key(|a| {
        (
            a.reached,
            a.failure
                .as_ref()
                .is_some_and(|f| !matches!(f, AttemptFailure::GoalRefused(_))),
            std::cmp::Reverse(a.index),
        )
    });
    let mut reason = match best {
        None if context_refused => "no context for the request".to_string(),
        None => "the proposer gave no candidates".to_string(),
        Some(a) => match &a.failure {
            Some(f) => f.describe(&a.proposal.subgoals),
            None => "no candidate reached its goal".to_string(),
        },
    };
    if fell_back {
        reason.push_str("; solving the goal directly failed too");
    }
    reason
}

#[cfg(test)]
mod tests;
