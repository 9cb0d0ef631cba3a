//! The [`Planner`]: proposals chained into one validated plan, the one grounded with the
//! fewest detours chosen ([`Selection`]), with fallback.

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use log::{debug, info, warn};

use super::trace::{Attempt, AttemptFailure, PlanPath, PlanReport, PlanStatus, SubPlan, Timings};
use super::world::{ContextMode, GroundingContext, World};
use super::Error;
use crate::pddl::ast::PlanStep;
use crate::pddl::Problem;
use crate::search::{Budget, CancelToken, Limit, Outcome};
use crate::solver::{Error as SolverError, SymbolicSolver};
use crate::subgoal::{ProposalRequest, Subgoal, SubgoalProposer};
use crate::task::Task;

/// How the planner behaves. The defaults suit ALFRED.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PlannerOptions {
    /// How many of the proposer's candidates to try, best first.
    pub candidates: usize,
    /// Whether to solve the remaining task goal directly when no candidate reaches it.
    pub fallback: bool,
    /// Whether each sub-plan is validated against its subgoal problem before it is
    /// applied (the chained plan is always validated).
    pub validate_sub_plans: bool,
    /// Which of the proposals that reach the goal is returned.
    pub selection: Selection,
}

impl Default for PlannerOptions {
    fn default() -> Self {
        PlannerOptions {
            candidates: 3,
            fallback: true,
            validate_sub_plans: true,
            selection: Selection::default(),
        }
    }
}

/// Which of the proposals that reach the goal the planner returns.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Selection {
    /// The best-ranked one; the candidates after it are not tried.
    First,
    /// The one whose sub-plans took the fewest detours ([`World::detour`]: steps the
    /// subgoals did not say, such as a move before a pickup because the proposal went
    /// where the object is not), the better-ranked one on ties. The first proposal
    /// without detour ends the search, so a proposal grounded as it was written costs
    /// nothing more than with [`Selection::First`].
    #[default]
    LeastDetour,
}

/// The proposal that reached the goal with the fewest detours so far: its chain (an
/// index into the planner's chains), detours and validated cost.
struct Reached {
    chain: usize,
    detour: usize,
    cost: u64,
}

/// Limits on one request. The default is unlimited.
#[derive(Debug, Clone, Default)]
pub struct PlanBudget {
    /// Wall-clock limit for the whole request (context, proposals, every solve).
    pub total: Option<Duration>,
    /// Wall-clock limit for each solve (a subgoal or the fallback).
    pub per_solve: Option<Duration>,
    /// Node-expansion limit for each solve.
    pub expansions_per_solve: Option<u64>,
    /// Cooperative cancellation, passed to every solve.
    pub cancel: Option<CancelToken>,
}

impl PlanBudget {
    /// No limits.
    pub fn unlimited() -> Self {
        Self::default()
    }
    /// With a limit for the whole request.
    pub fn with_total(mut self, limit: Duration) -> Self {
        self.total = Some(limit);
        self
    }
    /// With a limit for each solve.
    pub fn with_per_solve(mut self, limit: Duration) -> Self {
        self.per_solve = Some(limit);
        self
    }
    /// With an expansion limit for each solve.
    pub fn with_expansions_per_solve(mut self, n: u64) -> Self {
        self.expansions_per_solve = Some(n);
        self
    }
    /// With a cancellation token.
    pub fn with_cancel(mut self, token: CancelToken) -> Self {
        self.cancel = Some(token);
        self
    }
}

/// One request: a goal sentence, the context mode and the budget.
#[derive(Debug, Clone, Default)]
pub struct PlanRequest {
    /// The goal sentence.
    pub goal: String,
    /// Which context the proposer reads.
    pub context: ContextMode,
    /// Limits.
    pub budget: PlanBudget,
}

impl PlanRequest {
    /// A request with no context and no limits.
    pub fn new(goal: impl Into<String>) -> Self {
        PlanRequest {
            goal: goal.into(),
            ..Default::default()
        }
    }
    /// With a context mode.
    pub fn context(mut self, mode: ContextMode) -> Self {
        self.context = mode;
        self
    }
    /// With a budget.
    pub fn budget(mut self, budget: PlanBudget) -> Self {
        self.budget = budget;
        self
    }
}

/// The neuro-symbolic planner: a [`SubgoalProposer`] proposes subgoal sequences, each
/// subgoal becomes a small problem of the [`World`], a [`SymbolicSolver`] solves it from
/// the current state, and the sub-plans are chained into one plan that the world
/// validates from the initial state.
///
/// Generic over both parts; `Planner<dyn SubgoalProposer, dyn SymbolicSolver>` (from
/// [`Planner::from_boxes`]) picks them at run time.
pub struct Planner<P: ?Sized, S: ?Sized> {
    proposer: Box<P>,
    solver: Box<S>,
    options: PlannerOptions,
    /// Set once the solver refused a ground view: later solves read problems.
    views_unsupported: AtomicBool,
}

impl<P: SubgoalProposer, S: SymbolicSolver> Planner<P, S> {
    /// A planner with default options.
    pub fn new(proposer: P, solver: S) -> Self {
        Planner::from_boxes(Box::new(proposer), Box::new(solver))
    }
}

/// What a chain reached: its state after each subgoal and the sub-plans so far.
struct Chain<St> {
    /// The attempt (proposal rank) it belongs to.
    attempt: usize,
    subgoals: Vec<Subgoal>,
    /// `states[i]` is the state after `i` subgoals (`states[0]` the initial one).
    states: Vec<St>,
    sub_plans: Vec<SubPlan>,
}

/// Where a solve ended, for the chaining loop.
enum SolveEnd {
    Solved(SubPlan),
    Failed(SubPlan, AttemptFailure),
    Stopped(SubPlan),
}

struct Clock {
    start: Instant,
    deadline: Option<Instant>,
    cancel: Option<CancelToken>,
}

impl Clock {
    fn stop_reason(&self) -> Option<PlanStatus> {
        if self.cancel.as_ref().is_some_and(|c| c.is_cancelled()) {
            return Some(PlanStatus::Cancelled);
        }
        if self.deadline.is_some_and(|d| Instant::now() >= d) {
            return Some(PlanStatus::OutOfTime);
        }
        None
    }
}

impl<P: SubgoalProposer + ?Sized, S: SymbolicSolver + ?Sized> Planner<P, S> {
    /// A planner over boxed parts, with default options.
    pub fn from_boxes(proposer: Box<P>, solver: Box<S>) -> Self {
        Planner {
            proposer,
            solver,
            options: PlannerOptions::default(),
            views_unsupported: AtomicBool::new(false),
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
        let start = Instant::now();
        let clock = Clock {
            start,
            deadline: request.budget.total.map(|d| start + d),
            cancel: request.budget.cancel.clone(),
        };
        let mut timings = Timings::default();
        let mut report = PlanReport {
            goal: request.goal.clone(),
            status: PlanStatus::NotAchieved(String::new()),
            path: PlanPath::None,
            context: String::new(),
            target: None,
            proposals: Vec::new(),
            attempts: Vec::new(),
            subgoals: Vec::new(),
            sub_plans: Vec::new(),
            steps: Vec::new(),
            cost: 0,
            detour: 0,
            timings,
        };

        // The context; without it, a world with a task goal can still be planned for.
        let t = Instant::now();
        let context = match world.context(&request.goal, request.context) {
            Ok(c) => Some(c),
            Err(refusal) if world.has_task_goal() => {
                warn!(
                    "no {} context: {refusal}; proposing without one",
                    request.context
                );
                None
            }
            Err(refusal) => {
                timings.context_s = t.elapsed().as_secs_f64();
                return Ok(finish(
                    report,
                    PlanStatus::NotAchieved(refusal.reason),
                    timings,
                    &clock,
                ));
            }
        };
        let context_refusal = context.is_none();
        let context = context.unwrap_or_else(GroundingContext::default);
        timings.context_s = t.elapsed().as_secs_f64();
        report.context = context.text.clone();
        report.target = context.target.clone();

        // The candidates.
        let t = Instant::now();
        let proposals = self
            .proposer
            .propose(&ProposalRequest {
                goal: request.goal.clone(),
                context: context.text.clone(),
                scene_types: context.scene_types.clone(),
                max_candidates: self.options.candidates.max(1),
            })
            .map_err(|source| Error::Proposer {
                name: self.proposer.name().to_string(),
                source,
            })?;
        timings.propose_s = t.elapsed().as_secs_f64();
        report.proposals = proposals
            .into_iter()
            .take(self.options.candidates.max(1))
            .collect();
        debug!(
            "{} proposals for {:?}",
            report.proposals.len(),
            request.goal
        );

        let initial = world.initial_state();
        let task = {
            let t = Instant::now();
            let p = world.task_problem(&initial);
            timings.compile_s += t.elapsed().as_secs_f64();
            p
        };
        let mut chains: Vec<Chain<W::State>> = Vec::new();
        let mut tried: Vec<&[Subgoal]> = Vec::new();
        let mut best: Option<Reached> = None;

        for (k, proposal) in report.proposals.iter().enumerate() {
            if let Some(stop) = clock.stop_reason() {
                if best.is_some() {
                    break;
                }
                return Ok(finish(report, stop, timings, &clock));
            }
            if !proposal.subgoals.is_empty() && tried.contains(&proposal.subgoals.as_slice()) {
                debug!("proposal {k} repeats an earlier one; skipped");
                continue;
            }
            tried.push(&proposal.subgoals);
            let mut attempt = Attempt {
                index: k,
                proposal: proposal.clone(),
                sub_plans: Vec::new(),
                reached: 0,
                failure: None,
                detour: None,
            };
            if proposal.subgoals.is_empty() {
                attempt.failure = Some(AttemptFailure::Empty);
                report.attempts.push(attempt);
                continue;
            }
            // Reuse the longest prefix an earlier chain already reached.
            let (mut chain, reused) = resume(&chains, &proposal.subgoals, &initial, k);
            attempt.reached = reused;
            let mut stopped = None;
            for i in reused..proposal.subgoals.len() {
                let subgoal = &proposal.subgoals[i];
                let Some(state) = chain.states.last() else {
                    break;
                };
                let t = Instant::now();
                let compiled = world.compile(state, subgoal, proposal.subgoals.get(i + 1));
                timings.compile_s += t.elapsed().as_secs_f64();
                let (goal, problem) = match compiled {
                    Ok(c) => c,
                    Err(refusal) => {
                        attempt.failure = Some(AttemptFailure::Refused {
                            at: i,
                            reason: refusal.reason,
                        });
                        break;
                    }
                };
                let view = self.view(world, state, Some(&goal), &mut timings);
                match self.solve(
                    world,
                    &problem,
                    view,
                    Some(subgoal),
                    i,
                    &request.budget,
                    &clock,
                    &mut timings,
                )? {
                    SolveEnd::Solved(sub_plan) => {
                        let t = Instant::now();
                        let next = world.advance(state, Some(&goal), &sub_plan.steps);
                        timings.compile_s += t.elapsed().as_secs_f64();
                        match next {
                            Ok(next) => {
                                chain.states.push(next);
                                chain.subgoals.push(subgoal.clone());
                                chain.sub_plans.push(sub_plan);
                                attempt.reached = i + 1;
                            }
                            Err(refusal) => {
                                attempt.sub_plans.push(sub_plan);
                                attempt.failure = Some(AttemptFailure::InvalidSubPlan {
                                    at: i,
                                    reason: refusal.reason,
                                });
                                break;
                            }
                        }
                    }
                    SolveEnd::Failed(sub_plan, failure) => {
                        attempt.sub_plans.push(sub_plan);
                        attempt.failure = Some(failure);
                        break;
                    }
                    SolveEnd::Stopped(sub_plan) => {
                        attempt.sub_plans.push(sub_plan);
                        attempt.failure = Some(AttemptFailure::Stopped);
                        stopped = clock.stop_reason();
                        break;
                    }
                }
            }
            // The attempt's own record: its reached sub-plans, then the failing solve.
            let mut own = chain.sub_plans.clone();
            own.append(&mut attempt.sub_plans);
            attempt.sub_plans = own;

            if attempt.failure.is_none() {
                let steps = concat(&chain.sub_plans);
                let t = Instant::now();
                let checked = world.check_plan(&task, &steps);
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
                            "proposal {k} reached the goal with {} actions, {detour} of them detours",
                            steps.len()
                        );
                        attempt.detour = Some(detour);
                        report.attempts.push(attempt);
                        chains.push(chain);
                        if best.as_ref().is_none_or(|b| detour < b.detour) {
                            best = Some(Reached {
                                chain: chains.len() - 1,
                                detour,
                                cost,
                            });
                        }
                        if detour == 0 || self.options.selection == Selection::First {
                            break;
                        }
                        continue;
                    }
                    Err(refusal) => {
                        attempt.failure = Some(AttemptFailure::TaskGoalMissed(refusal.reason));
                    }
                }
            }
            report.attempts.push(attempt);
            chains.push(chain);
            if let Some(stop) = stopped {
                if best.is_some() {
                    break;
                }
                return Ok(finish(report, stop, timings, &clock));
            }
        }
        if let Some(best) = best {
            let chain = chains.swap_remove(best.chain);
            return Ok(achieved(report, chain, best, timings, &clock));
        }

        // Fallback: the task goal solved directly, after the deepest reached prefix, else
        // from the initial state.
        if self.options.fallback && world.has_task_goal() {
            let best = (0..chains.len())
                .filter(|&c| chains[c].sub_plans.iter().any(|p| !p.steps.is_empty()))
                .max_by_key(|&c| (chains[c].subgoals.len(), std::cmp::Reverse(c)));
            let mut starts: Vec<Option<usize>> = best.into_iter().map(Some).collect();
            starts.push(None);
            for from in starts {
                if let Some(stop) = clock.stop_reason() {
                    return Ok(finish(report, stop, timings, &clock));
                }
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
                let t = Instant::now();
                let problem = world.task_problem(state);
                timings.compile_s += t.elapsed().as_secs_f64();
                let view = self.view(world, state, None, &mut timings);
                let SolveEnd::Solved(last) = self.solve(
                    world,
                    &problem,
                    view,
                    None,
                    kept,
                    &request.budget,
                    &clock,
                    &mut timings,
                )?
                else {
                    continue;
                };
                let mut sub_plans = prefix;
                sub_plans.push(last);
                let steps = concat(&sub_plans);
                let t = Instant::now();
                let checked = world.check_plan(&task, &steps);
                timings.validate_s += t.elapsed().as_secs_f64();
                match checked {
                    Ok(cost) => {
                        info!("fallback reached the goal with {} actions", steps.len());
                        report.subgoals = chains
                            .get(from.unwrap_or(usize::MAX))
                            .map(|c| c.subgoals.clone())
                            .unwrap_or_default();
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

        let reason = failure_reason(
            &report,
            context_refusal,
            world.has_task_goal() && self.options.fallback,
        );
        Ok(finish(
            report,
            PlanStatus::NotAchieved(reason),
            timings,
            &clock,
        ))
    }

    /// The world's ground view of a solve, unless the solver has shown it cannot use one.
    fn view<W: World>(
        &self,
        world: &W,
        state: &W::State,
        goal: Option<&W::Goal>,
        timings: &mut Timings,
    ) -> Option<Task> {
        if self.views_unsupported.load(Ordering::Relaxed) {
            return None;
        }
        let t = Instant::now();
        let view = world.ground_view(state, goal);
        timings.compile_s += t.elapsed().as_secs_f64();
        view
    }

    /// One solve under the request's budget (on the ground `view` when given and the
    /// solver takes ground tasks, else on `problem`); validates the plan against `problem`.
    #[allow(clippy::too_many_arguments)]
    fn solve<W: World>(
        &self,
        world: &W,
        problem: &Problem,
        view: Option<Task>,
        subgoal: Option<&Subgoal>,
        at: usize,
        budget: &PlanBudget,
        clock: &Clock,
        timings: &mut Timings,
    ) -> Result<SolveEnd, Error> {
        let mut solve_budget = Budget::unlimited();
        let remaining = clock
            .deadline
            .map(|d| d.saturating_duration_since(Instant::now()));
        solve_budget.time = match (budget.per_solve, remaining) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        };
        solve_budget.expansions = budget.expansions_per_solve;
        solve_budget.cancel = budget.cancel.clone();
        let t = Instant::now();
        let on_view = match view {
            Some(task) => match self.solver.solve_task(&task, &solve_budget) {
                Err(SolverError::Unsupported(m)) => {
                    debug!("{}: {m}; solving problems instead", self.solver.name());
                    self.views_unsupported.store(true, Ordering::Relaxed);
                    None
                }
                other => Some(other),
            },
            None => None,
        };
        let solved = match on_view {
            Some(r) => r,
            None => self.solver.solve(world.domain(), problem, &solve_budget),
        }
        .map_err(|source| Error::Solver {
            name: self.solver.name().to_string(),
            source,
        })?;
        timings.solve_s += t.elapsed().as_secs_f64();
        let mut sub_plan = SubPlan {
            subgoal: subgoal.cloned(),
            outcome: solved.outcome.name(),
            steps: Vec::new(),
            cost: 0,
            stats: solved.stats,
        };
        let plan = match solved.outcome {
            Outcome::Solved(plan) => plan,
            Outcome::Cancelled => return Ok(SolveEnd::Stopped(sub_plan)),
            Outcome::BudgetExhausted(Limit::Time) if clock.stop_reason().is_some() => {
                return Ok(SolveEnd::Stopped(sub_plan))
            }
            other => {
                let outcome = other.name();
                return Ok(SolveEnd::Failed(
                    sub_plan,
                    AttemptFailure::NotSolved { at, outcome },
                ));
            }
        };
        sub_plan.steps = plan.steps;
        sub_plan.cost = plan.cost;
        if self.options.validate_sub_plans {
            let t = Instant::now();
            let checked = world.check_plan(problem, &sub_plan.steps);
            timings.validate_s += t.elapsed().as_secs_f64();
            if let Err(refusal) = checked {
                let failure = AttemptFailure::InvalidSubPlan {
                    at,
                    reason: refusal.reason,
                };
                return Ok(SolveEnd::Failed(sub_plan, failure));
            }
        }
        Ok(SolveEnd::Solved(sub_plan))
    }
}

/// The longest prefix of `subgoals` an earlier chain reached, as a new chain.
fn resume<St: Clone>(
    chains: &[Chain<St>],
    subgoals: &[Subgoal],
    initial: &St,
    attempt: usize,
) -> (Chain<St>, usize) {
    let mut best: Option<(&Chain<St>, usize)> = None;
    for chain in chains {
        let shared = chain
            .subgoals
            .iter()
            .zip(subgoals)
            .take_while(|(a, b)| a == b)
            .count();
        if shared > best.map_or(0, |(_, n)| n) {
            best = Some((chain, shared));
        }
    }
    match best {
        Some((chain, n)) => (
            Chain {
                attempt,
                subgoals: chain.subgoals[..n].to_vec(),
                states: chain.states[..=n].to_vec(),
                sub_plans: chain.sub_plans[..n].to_vec(),
            },
            n,
        ),
        None => (
            Chain {
                attempt,
                subgoals: Vec::new(),
                states: vec![initial.clone()],
                sub_plans: Vec::new(),
            },
            0,
        ),
    }
}

fn concat(sub_plans: &[SubPlan]) -> Vec<PlanStep> {
    sub_plans
        .iter()
        .flat_map(|p| p.steps.iter().cloned())
        .collect()
}

/// The report of a request achieved by the proposal of `chain` (the one `best` chose).
fn achieved<St>(
    mut report: PlanReport,
    chain: Chain<St>,
    best: Reached,
    timings: Timings,
    clock: &Clock,
) -> PlanReport {
    report.steps = concat(&chain.sub_plans);
    report.path = PlanPath::Proposal(chain.attempt);
    report.subgoals = chain.subgoals;
    report.sub_plans = chain.sub_plans;
    report.cost = best.cost;
    report.detour = best.detour;
    finish(report, PlanStatus::Achieved, timings, clock)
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
    let best = report
        .attempts
        .iter()
        .max_by_key(|a| (a.reached, std::cmp::Reverse(a.index)));
    let mut reason = match best {
        None if context_refused => "no context for the goal".to_string(),
        None => "the proposer gave no subgoals".to_string(),
        Some(a) => match &a.failure {
            Some(f) => f.describe(&a.proposal.subgoals),
            None => "no proposal reached the goal".to_string(),
        },
    };
    if fell_back {
        reason.push_str("; solving the task goal directly failed too");
    }
    reason
}

#[cfg(test)]
mod tests {
    use std::sync::atomic::Ordering;

    use super::*;
    use crate::pipeline::toy::{FixedProposer, ToySolver, ToyWorld};

    fn planner(
        candidates: Vec<Vec<&'static str>>,
        reachable: &[&str],
    ) -> Planner<FixedProposer, ToySolver> {
        Planner::new(FixedProposer(candidates), ToySolver::new(reachable))
    }

    #[test]
    fn the_best_proposal_is_chained_and_validated() {
        let world = ToyWorld::new(&["apple", "knife"], Some(&["apple", "knife"]));
        let p = planner(vec![vec!["knife", "apple"]], &["apple", "knife"]);
        let r = p.plan(&world, &PlanRequest::new("slice an apple")).unwrap();
        assert_eq!(r.status, PlanStatus::Achieved);
        assert_eq!(r.path, PlanPath::Proposal(0));
        assert_eq!(r.subgoals.len(), 2);
        assert_eq!(r.sub_plans.len(), 2);
        let plan: Vec<String> = r.steps.iter().map(|s| s.to_string()).collect();
        assert_eq!(plan, ["(get knife)", "(get apple)"]);
        assert_eq!(r.cost, 2);
        assert!(r.achieved_without_fallback());
    }

    #[test]
    fn an_unsolvable_subgoal_moves_on_to_the_next_candidate() {
        let world = ToyWorld::new(&["apple", "knife", "mug"], Some(&["apple"]));
        let p = planner(vec![vec!["mug", "apple"], vec!["apple"]], &["apple"]);
        let r = p.plan(&world, &PlanRequest::new("get an apple")).unwrap();
        assert_eq!(r.path, PlanPath::Proposal(1));
        assert_eq!(
            r.attempts[0].failure,
            Some(AttemptFailure::NotSolved {
                at: 0,
                outcome: "unsolvable"
            })
        );
        assert_eq!(r.attempts.len(), 2);
    }

    #[test]
    fn a_refused_subgoal_is_recorded_with_the_reason() {
        let world = ToyWorld::new(&["apple"], None);
        let p = planner(vec![vec!["sofa"]], &["apple"]);
        let r = p
            .plan(&world, &PlanRequest::new("sit on the sofa"))
            .unwrap();
        assert_eq!(r.path, PlanPath::None);
        assert!(r.steps.is_empty());
        assert_eq!(
            r.failure_reason().unwrap(),
            "PickupObject(sofa): no sofa in this scene"
        );
    }

    #[test]
    fn a_missed_task_goal_falls_back_after_the_deepest_prefix() {
        let world = ToyWorld::new(&["apple", "knife", "mug"], Some(&["apple", "knife"]));
        // The first reaches `knife` then fails; the second reaches everything but misses `apple`.
        let p = planner(
            vec![vec!["knife", "bread"], vec!["knife"]],
            &["apple", "knife"],
        );
        let r = p.plan(&world, &PlanRequest::new("slice an apple")).unwrap();
        assert!(r.achieved());
        assert!(!r.achieved_without_fallback());
        assert_eq!(
            r.path,
            PlanPath::Fallback {
                from: Some(0),
                kept: 1
            }
        );
        assert!(matches!(
            r.attempts[1].failure,
            Some(AttemptFailure::TaskGoalMissed(_))
        ));
        let plan: Vec<String> = r.steps.iter().map(|s| s.to_string()).collect();
        assert_eq!(plan, ["(get knife)", "(get apple)"]);
        assert_eq!(r.sub_plans.last().unwrap().subgoal, None);
    }

    #[test]
    fn the_proposal_with_the_fewest_detours_is_returned() {
        // All three reach the goal; the knife costs two detours, the cup none.
        let world = ToyWorld::new(&["apple", "knife", "cup"], Some(&["apple"]))
            .with_detour("knife", 2)
            .with_detour("apple", 0);
        let candidates = vec![vec!["knife", "apple"], vec!["cup", "apple"], vec!["apple"]];
        let p = planner(candidates.clone(), &["apple", "knife", "cup"]);
        let r = p.plan(&world, &PlanRequest::new("x")).unwrap();
        assert_eq!(r.path, PlanPath::Proposal(1));
        assert_eq!(r.detour, 0);
        assert_eq!(r.subgoals[0].args[0], "cup");
        // The first without detour ends the search: the third was not tried.
        assert_eq!(r.attempts.len(), 2);
        assert_eq!(r.attempts[0].detour, Some(2));
        assert_eq!(r.attempts[1].detour, Some(0));
        // The plan returned is the selected proposal's.
        let plan: Vec<String> = r.steps.iter().map(|s| s.to_string()).collect();
        assert_eq!(plan, ["(get cup)", "(get apple)"]);

        // With `Selection::First`, the best-ranked one that reaches the goal.
        let first = planner(candidates, &["apple", "knife", "cup"]).with_options(PlannerOptions {
            selection: Selection::First,
            ..Default::default()
        });
        let r = first.plan(&world, &PlanRequest::new("x")).unwrap();
        assert_eq!(r.path, PlanPath::Proposal(0));
        assert_eq!(r.attempts.len(), 1);
    }

    #[test]
    fn among_detours_the_least_and_then_the_best_ranked_wins() {
        let world = ToyWorld::new(&["apple", "knife", "cup"], Some(&["apple"]))
            .with_detour("knife", 2)
            .with_detour("cup", 1)
            .with_detour("apple", 1);
        let p = planner(
            vec![vec!["knife", "apple"], vec!["apple"], vec!["cup", "apple"]],
            &["apple", "knife", "cup"],
        );
        let r = p.plan(&world, &PlanRequest::new("x")).unwrap();
        assert_eq!(r.status, PlanStatus::Achieved);
        // Detours 3, 1, 2: the second.
        assert_eq!(r.path, PlanPath::Proposal(1));
        assert_eq!(r.detour, 1);
        assert_eq!(r.attempts.len(), 3);
        let plan: Vec<String> = r.steps.iter().map(|s| s.to_string()).collect();
        assert_eq!(plan, ["(get apple)"]);
    }

    #[test]
    fn a_proposal_with_detours_is_kept_when_the_budget_ends_the_search() {
        let world = ToyWorld::new(&["apple", "knife"], Some(&["apple"])).with_detour("knife", 1);
        let token = CancelToken::new();
        let mut solver = ToySolver::new(&["apple", "knife"]);
        // Cancelled in the second candidate's solve, after the first reached the goal.
        solver.cancel_after = Some((2, token.clone()));
        let p = Planner::new(
            FixedProposer(vec![vec!["knife", "apple"], vec!["apple"]]),
            solver,
        );
        let request =
            PlanRequest::new("x").budget(PlanBudget::unlimited().with_cancel(token.clone()));
        let r = p.plan(&world, &request).unwrap();
        assert!(token.is_cancelled());
        assert_eq!(r.status, PlanStatus::Achieved);
        assert_eq!(r.path, PlanPath::Proposal(0));
        assert_eq!(r.detour, 1);
        assert_eq!(r.attempts.len(), 2);
    }

    #[test]
    fn without_fallback_a_missed_goal_is_not_achieved() {
        let world = ToyWorld::new(&["apple", "knife"], Some(&["apple", "knife"]));
        let p = planner(vec![vec!["knife"]], &["apple", "knife"]).with_options(PlannerOptions {
            fallback: false,
            ..Default::default()
        });
        let r = p.plan(&world, &PlanRequest::new("x")).unwrap();
        assert!(!r.achieved());
        assert!(r
            .failure_reason()
            .unwrap()
            .contains("task goal not reached"));
    }

    #[test]
    fn shared_prefixes_are_solved_once_and_repeats_skipped() {
        let world = ToyWorld::new(&["a", "b", "c", "d"], Some(&["a", "b", "d"]));
        let p = planner(
            vec![
                vec!["a", "b", "c"],
                vec!["a", "b", "c"],
                vec!["a", "b", "d"],
            ],
            &["a", "b", "d"],
        );
        let r = p.plan(&world, &PlanRequest::new("x")).unwrap();
        assert_eq!(r.path, PlanPath::Proposal(2));
        // a, b, c (fails) for the first; only d for the third; the repeat is skipped.
        assert_eq!(p.solver().calls.load(Ordering::Relaxed), 4);
        assert_eq!(r.attempts.len(), 2);
        assert_eq!(r.attempts[1].reached, 3);
        assert_eq!(r.sub_plans.len(), 3);
    }

    #[test]
    fn an_invalid_sub_plan_is_never_returned() {
        let world = ToyWorld::new(&["apple"], Some(&["apple"]));
        let mut solver = ToySolver::new(&["apple"]);
        solver.lies = true;
        let p = Planner::new(FixedProposer(vec![vec!["apple"]]), solver);
        let r = p.plan(&world, &PlanRequest::new("x")).unwrap();
        assert!(!r.achieved());
        assert!(r.steps.is_empty());
        assert!(matches!(
            r.attempts[0].failure,
            Some(AttemptFailure::InvalidSubPlan { .. })
        ));
    }

    #[test]
    fn a_refused_context_without_a_task_goal_is_the_answer() {
        let world = ToyWorld::new(&["apple"], None);
        let p = planner(vec![vec!["apple"]], &["apple"]);
        let r = p
            .plan(
                &world,
                &PlanRequest::new("sit on the sofa").context(ContextMode::Graph),
            )
            .unwrap();
        assert_eq!(
            r.status,
            PlanStatus::NotAchieved("no sofa in this scene".into())
        );
        assert!(r.proposals.is_empty());
    }

    #[test]
    fn a_refused_context_with_a_task_goal_still_plans() {
        let world = ToyWorld::new(&["apple"], Some(&["apple"]));
        let p = planner(vec![vec!["apple"]], &["apple"]);
        let r = p
            .plan(
                &world,
                &PlanRequest::new("fetch the sofa").context(ContextMode::Graph),
            )
            .unwrap();
        assert!(r.achieved_without_fallback());
        assert_eq!(r.context, "");
    }

    #[test]
    fn cancellation_stops_before_any_solve() {
        let world = ToyWorld::new(&["apple"], Some(&["apple"]));
        let p = planner(vec![vec!["apple"]], &["apple"]);
        let token = CancelToken::new();
        token.cancel();
        let request = PlanRequest::new("x").budget(PlanBudget::unlimited().with_cancel(token));
        let r = p.plan(&world, &request).unwrap();
        assert_eq!(r.status, PlanStatus::Cancelled);
        assert_eq!(p.solver().calls.load(Ordering::Relaxed), 0);
    }

    #[test]
    fn a_spent_time_budget_is_out_of_time() {
        let world = ToyWorld::new(&["apple"], Some(&["apple"]));
        let p = planner(vec![vec!["apple"]], &["apple"]);
        let request =
            PlanRequest::new("x").budget(PlanBudget::unlimited().with_total(Duration::ZERO));
        let r = p.plan(&world, &request).unwrap();
        assert_eq!(r.status, PlanStatus::OutOfTime);
    }

    #[test]
    fn empty_proposals_fall_back_from_the_start() {
        let world = ToyWorld::new(&["apple"], Some(&["apple"]));
        let p = planner(vec![vec![]], &["apple"]);
        let r = p.plan(&world, &PlanRequest::new("x")).unwrap();
        assert_eq!(r.attempts[0].failure, Some(AttemptFailure::Empty));
        assert_eq!(
            r.path,
            PlanPath::Fallback {
                from: None,
                kept: 0
            }
        );
        assert!(r.achieved());
    }

    #[test]
    fn boxed_parts_plan_the_same() {
        let world = ToyWorld::new(&["apple"], Some(&["apple"]));
        let p: Planner<dyn SubgoalProposer, dyn SymbolicSolver> = Planner::from_boxes(
            Box::new(FixedProposer(vec![vec!["apple"]])),
            Box::new(ToySolver::new(&["apple"])),
        );
        let r = p.plan(&world, &PlanRequest::new("x")).unwrap();
        assert!(r.achieved_without_fallback());
        assert!(r.to_json()["plan"].is_array());
    }
}
