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
use crate::subgoal::{ProposalRequest, SubgoalProposer};

/// How the planner behaves. The defaults suit ALFRED.
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub struct PlannerOptions {
    /// How many of the proposer's candidates to try, best first.
    pub candidates: usize,
    /// Whether to solve the goal directly (the one given with the request, else the
    /// best-read one) when no candidate reaches it.
    pub fallback: bool,
    /// Whether each sub-plan is validated against its subgoal problem before it is
    /// applied (the chained plan is always validated).
    pub validate_sub_plans: bool,
    /// Which of the accepted candidates is returned.
    pub selection: Selection,
    /// Whether a solver that grounds problems itself (Fast Downward) is first given the
    /// subgoal problem cut down to the objects that matter to it
    /// ([`crate::solver::relevance`]); its plan is checked against the full problem,
    /// which is solved instead when the pruned one fails. Solvers of ground views never
    /// need it.
    pub prune_sub_problems: bool,
}

impl Default for PlannerOptions {
    fn default() -> Self {
        PlannerOptions {
            candidates: 8,
            fallback: true,
            validate_sub_plans: true,
            selection: Selection::default(),
            prune_sub_problems: true,
        }
    }
}

impl PlannerOptions {
    /// With this many candidates tried.
    pub fn with_candidates(mut self, n: usize) -> Self {
        self.candidates = n.max(1);
        self
    }

    /// With or without the fallback.
    pub fn with_fallback(mut self, fallback: bool) -> Self {
        self.fallback = fallback;
        self
    }

    /// With this selection.
    pub fn with_selection(mut self, selection: Selection) -> Self {
        self.selection = selection;
        self
    }

    /// With or without relevance pruning of the problems given to the solver.
    pub fn with_pruning(mut self, prune: bool) -> Self {
        self.prune_sub_problems = prune;
        self
    }
}

/// Which of the accepted candidates (those whose chained plan reaches their goal) the
/// planner returns.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Selection {
    /// The best-ranked one (the proposer's order), the one with fewer detours among
    /// candidates of exactly equal score ([`World::detour`]); the candidates after it are
    /// not tried.
    #[default]
    BestScore,
    /// Of the candidates that serve the same goal as the best-scored accepted one, the
    /// one whose sub-plans took the fewest detours (steps the subgoals did not say, such
    /// as a move before a pickup because the proposal went where the object is not),
    /// the better-ranked on ties. The first without detour ends the search.
    LeastDetour,
}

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

/// A goal a candidate must reach, compiled once per request.
struct Target {
    /// The goal as read (`None`: given with the request).
    goal: Option<Goal>,
    /// Its compiled form, or why the world refused it.
    compiled: Result<(Condition, Problem), String>,
}

/// The goals of one request: the given one first when there is one, then each distinct
/// goal read, in the order candidates named them.
#[derive(Default)]
struct Targets {
    list: Vec<Target>,
}

impl Targets {
    fn given<W: World>(&mut self, world: &W, initial: &W::State, goal: &Condition) {
        let problem = world.goal_problem(initial, goal);
        self.list.push(Target {
            goal: None,
            compiled: Ok((goal.clone(), problem)),
        });
    }

    /// The index of a read goal, compiling it the first time it is seen.
    fn read<W: World>(&mut self, world: &W, initial: &W::State, goal: &Goal) -> usize {
        if let Some(i) = self
            .list
            .iter()
            .position(|t| t.goal.as_ref().is_some_and(|g| g.equivalent(goal)))
        {
            return i;
        }
        let compiled = world
            .compile_goal(goal)
            .map(|c| {
                let p = world.goal_problem(initial, &c);
                (c, p)
            })
            .map_err(|r| r.reason);
        self.list.push(Target {
            goal: Some(goal.clone()),
            compiled,
        });
        self.list.len() - 1
    }

    fn problem(&self, i: usize) -> Option<&Problem> {
        self.list.get(i)?.compiled.as_ref().ok().map(|(_, p)| p)
    }

    fn condition(&self, i: usize) -> Option<&Condition> {
        self.list.get(i)?.compiled.as_ref().ok().map(|(c, _)| c)
    }

    fn goal(&self, i: usize) -> Option<&Goal> {
        self.list.get(i)?.goal.as_ref()
    }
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
            Ok(c) => Some(c),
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
mod tests {
    use std::sync::atomic::Ordering;
    use std::time::Duration;

    use super::*;
    use crate::pipeline::toy::{holding, proposer, ToySolver, ToyWorld};
    use crate::pipeline::{ContextMode, PlanBudget};
    use crate::search::CancelToken;
    use crate::subgoal::FixedProposer;

    type Candidates<'a> = &'a [(Option<&'a str>, &'a [&'a str])];

    fn planner(candidates: Candidates, reachable: &[&str]) -> Planner<FixedProposer, ToySolver> {
        Planner::new(proposer(candidates), ToySolver::new(reachable))
    }

    fn plan_of(r: &PlanReport) -> Vec<String> {
        r.steps.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn the_best_proposal_is_chained_and_checked_against_its_goal() {
        let world = ToyWorld::new(&["apple", "knife"]);
        let p = planner(
            &[(Some("have(knife) have(apple)"), &["knife", "apple"])],
            &["apple", "knife"],
        );
        let r = p.plan(&world, &PlanRequest::new("slice an apple")).unwrap();
        assert_eq!(r.status, PlanStatus::Achieved);
        assert_eq!(r.path, PlanPath::Proposal(0));
        assert_eq!(r.goal_source, GoalSource::Read);
        assert_eq!(
            r.read_goal.as_ref().map(|g| g.to_string()).as_deref(),
            Some("have(knife) have(apple)")
        );
        assert_eq!(plan_of(&r), ["(get knife)", "(get apple)"]);
        assert_eq!(r.cost, 2);
        assert!(r.achieved_without_fallback());
        assert!(r.attempts[0].served());
    }

    #[test]
    fn a_chain_that_misses_its_own_goal_is_not_accepted() {
        let world = ToyWorld::new(&["apple", "knife", "mug"]);
        // The best candidate says it wants apple and knife but fetches the knife only;
        // the second serves its goal.
        let p = planner(
            &[
                (Some("have(apple) have(knife)"), &["knife"]),
                (Some("have(mug)"), &["mug"]),
            ],
            &["apple", "knife", "mug"],
        )
        .with_options(PlannerOptions::default().with_fallback(false));
        let r = p.plan(&world, &PlanRequest::new("x")).unwrap();
        assert!(matches!(
            r.attempts[0].failure,
            Some(AttemptFailure::GoalMissed(_))
        ));
        assert_eq!(r.path, PlanPath::Proposal(1));
        assert_eq!(r.read_goal.unwrap().to_string(), "have(mug)");
    }

    #[test]
    fn a_goal_the_world_cannot_state_is_refused_and_the_next_tried() {
        let world = ToyWorld::new(&["apple"]);
        let p = planner(
            &[
                (Some("have(sofa)"), &["apple"]),
                (Some("have(apple)"), &["apple"]),
            ],
            &["apple"],
        );
        let r = p.plan(&world, &PlanRequest::new("x")).unwrap();
        assert_eq!(
            r.attempts[0].failure,
            Some(AttemptFailure::GoalRefused("no sofa in this scene".into()))
        );
        assert_eq!(r.path, PlanPath::Proposal(1));
        // Nothing was solved for the refused one.
        assert_eq!(p.solver().calls.load(Ordering::Relaxed), 1);
    }

    #[test]
    fn an_unsolvable_subgoal_moves_on_to_the_next_candidate() {
        let world = ToyWorld::new(&["apple", "knife", "mug"]);
        let p = planner(
            &[
                (Some("have(apple)"), &["mug", "apple"]),
                (Some("have(apple)"), &["apple"]),
            ],
            &["apple"],
        );
        let r = p.plan(&world, &PlanRequest::new("get an apple")).unwrap();
        assert_eq!(r.path, PlanPath::Proposal(1));
        assert_eq!(
            r.attempts[0].failure,
            Some(AttemptFailure::NotSolved {
                at: 0,
                outcome: crate::search::OutcomeKind::Unsolvable
            })
        );
        assert_eq!(r.attempts.len(), 2);
        // The report serialises as its JSON form, outcomes by name.
        let json = serde_json::to_value(&r).unwrap();
        assert_eq!(json, r.to_json());
        assert_eq!(json["sub_plans"][0]["outcome"], "solved");
        assert_eq!(json["subgoals"][0], "Get(apple)");
        assert_eq!(json["read_goal"], "have(apple)");
        assert_eq!(
            serde_json::to_value(crate::search::OutcomeKind::ExpansionLimit).unwrap(),
            "expansion-limit"
        );
    }

    #[test]
    fn a_refused_subgoal_is_recorded_with_the_reason() {
        let world = ToyWorld::new(&["apple"]);
        let p = planner(&[(None, &["sofa"])], &["apple"]);
        let r = p
            .plan(&world, &PlanRequest::new("sit on the sofa"))
            .unwrap();
        assert_eq!(r.path, PlanPath::None);
        assert!(r.steps.is_empty());
        assert_eq!(
            r.failure_reason().unwrap(),
            "Get(sofa): no sofa in this scene"
        );
    }

    #[test]
    fn a_missed_goal_falls_back_after_the_deepest_prefix_serving_it() {
        let world = ToyWorld::new(&["apple", "knife", "mug", "bread"]);
        // The first reaches `knife` then fails on bread; the second reaches all its
        // subgoals but misses the apple of its goal.
        let p = planner(
            &[
                (Some("have(knife) have(apple)"), &["knife", "bread"]),
                (Some("have(knife) have(apple)"), &["knife"]),
            ],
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
            Some(AttemptFailure::GoalMissed(_))
        ));
        assert_eq!(plan_of(&r), ["(get knife)", "(get apple)"]);
        assert_eq!(r.sub_plans.last().unwrap().subgoal, None);
        assert_eq!(r.goal_source, GoalSource::Read);
    }

    #[test]
    fn the_fallback_solves_the_best_ranked_goal_the_world_can_state() {
        let world = ToyWorld::new(&["apple", "mug"]);
        let p = planner(
            &[
                (Some("have(sofa)"), &[]),
                (Some("have(mug)"), &["apple"]),
                (Some("have(apple)"), &["sofa"]),
            ],
            &["apple", "mug"],
        );
        let r = p.plan(&world, &PlanRequest::new("x")).unwrap();
        assert_eq!(r.read_goal.as_ref().unwrap().to_string(), "have(mug)");
        // After the prefix of the candidate that served the same goal.
        assert_eq!(plan_of(&r), ["(get apple)", "(get mug)"]);
        assert_eq!(
            r.path,
            PlanPath::Fallback {
                from: Some(1),
                kept: 1
            }
        );
    }

    #[test]
    fn a_given_goal_replaces_the_goals_read() {
        let world = ToyWorld::new(&["apple", "knife"]);
        // The candidate reaches its own goal, but not the one given.
        let p = planner(&[(Some("have(knife)"), &["knife"])], &["apple", "knife"]);
        let request = PlanRequest::new("x").require_goal(holding(&["apple"]));
        let r = p.plan(&world, &request).unwrap();
        assert!(matches!(
            r.attempts[0].failure,
            Some(AttemptFailure::GoalMissed(_))
        ));
        assert_eq!(r.goal_source, GoalSource::Given);
        assert_eq!(plan_of(&r), ["(get knife)", "(get apple)"]);
        // The goal read is still reported.
        assert_eq!(r.read_goal.as_ref().unwrap().to_string(), "have(knife)");
    }

    #[test]
    fn proposals_without_goals_are_accepted_unchecked() {
        let world = ToyWorld::new(&["apple"]);
        let p = planner(&[(None, &["apple"])], &["apple"]);
        let r = p.plan(&world, &PlanRequest::new("x")).unwrap();
        assert!(r.achieved_without_fallback());
        assert_eq!(r.goal_source, GoalSource::Unchecked);
        assert_eq!(r.read_goal, None);
        // Without a goal read or given there is nothing to fall back to.
        let p = planner(&[(None, &["sofa"])], &["apple"]);
        let r = p.plan(&world, &PlanRequest::new("x")).unwrap();
        assert!(!r.achieved());
        assert!(!r.failure_reason().unwrap().contains("directly"));
    }

    #[test]
    fn the_best_scored_accepted_candidate_is_returned() {
        let world = ToyWorld::new(&["apple", "knife", "cup"]).with_detour("knife", 2);
        let p = planner(
            &[
                (Some("have(apple)"), &["knife", "apple"]),
                (Some("have(apple)"), &["apple"]),
            ],
            &["apple", "knife", "cup"],
        );
        let r = p.plan(&world, &PlanRequest::new("x")).unwrap();
        assert_eq!(r.path, PlanPath::Proposal(0));
        assert_eq!(r.detour, 2);
        // The second was not tried.
        assert_eq!(r.attempts.len(), 1);
    }

    #[test]
    fn least_detour_compares_candidates_of_the_same_goal() {
        // All reach their goal; the knife costs two detours, the cup none, but the cup's
        // candidate serves another goal.
        let world = ToyWorld::new(&["apple", "knife", "cup"])
            .with_detour("knife", 2)
            .with_detour("cup", 0);
        let p = planner(
            &[
                (Some("have(apple)"), &["knife", "apple"]),
                (Some("have(cup)"), &["cup"]),
                (Some("have(apple)"), &["apple"]),
                (Some("have(apple)"), &["apple", "knife"]),
            ],
            &["apple", "knife", "cup"],
        )
        .with_options(PlannerOptions::default().with_selection(Selection::LeastDetour));
        let r = p.plan(&world, &PlanRequest::new("x")).unwrap();
        assert_eq!(r.path, PlanPath::Proposal(2));
        assert_eq!(r.detour, 0);
        assert_eq!(r.read_goal.unwrap().to_string(), "have(apple)");
        // The other goal's candidate was skipped; the first without detour ended it.
        assert_eq!(r.attempts.len(), 2);
        assert_eq!(r.attempts[0].detour, Some(2));
        assert_eq!(r.attempts[1].detour, Some(0));
    }

    #[test]
    fn a_proposal_with_detours_is_kept_when_the_budget_ends_the_search() {
        let world = ToyWorld::new(&["apple", "knife"]).with_detour("knife", 1);
        let token = CancelToken::new();
        let mut solver = ToySolver::new(&["apple", "knife"]);
        // Cancelled in the second candidate's solve, after the first reached the goal.
        solver.cancel_after = Some((2, token.clone()));
        let p = Planner::new(
            proposer(&[
                (Some("have(apple)"), &["knife", "apple"]),
                (Some("have(apple)"), &["apple"]),
            ]),
            solver,
        )
        .with_options(PlannerOptions::default().with_selection(Selection::LeastDetour));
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
        let world = ToyWorld::new(&["apple", "knife"]);
        let p = planner(
            &[(Some("have(apple) have(knife)"), &["knife"])],
            &["apple", "knife"],
        )
        .with_options(PlannerOptions::default().with_fallback(false));
        let r = p.plan(&world, &PlanRequest::new("x")).unwrap();
        assert!(!r.achieved());
        assert!(r.failure_reason().unwrap().contains("goal not reached"));
    }

    #[test]
    fn shared_prefixes_are_solved_once_and_repeats_skipped() {
        let world = ToyWorld::new(&["a", "b", "c", "d"]);
        let g = Some("have(a) have(b) have(d)");
        let p = planner(
            &[
                (g, &["a", "b", "c"]),
                (g, &["a", "b", "c"]),
                (g, &["a", "b", "d"]),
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
        let world = ToyWorld::new(&["apple"]);
        let mut solver = ToySolver::new(&["apple"]);
        solver.lies = true;
        let p = Planner::new(proposer(&[(Some("have(apple)"), &["apple"])]), solver);
        let r = p.plan(&world, &PlanRequest::new("x")).unwrap();
        assert!(!r.achieved());
        assert!(r.steps.is_empty());
        assert!(matches!(
            r.attempts[0].failure,
            Some(AttemptFailure::InvalidSubPlan { .. })
        ));
    }

    #[test]
    fn a_refused_context_without_a_given_goal_is_the_answer() {
        let world = ToyWorld::new(&["apple"]).with_mode(ContextMode::Graph);
        let p = planner(&[(Some("have(apple)"), &["apple"])], &["apple"]);
        let r = p
            .plan(&world, &PlanRequest::new("sit on the sofa"))
            .unwrap();
        assert_eq!(
            r.status,
            PlanStatus::NotAchieved("no sofa in this scene".into())
        );
        assert!(r.proposals.is_empty());
    }

    #[test]
    fn a_refused_context_with_a_given_goal_still_plans() {
        let world = ToyWorld::new(&["apple"]).with_mode(ContextMode::Graph);
        let p = planner(&[(None, &["apple"])], &["apple"]);
        let request = PlanRequest::new("fetch the sofa").require_goal(holding(&["apple"]));
        let r = p.plan(&world, &request).unwrap();
        assert!(r.achieved_without_fallback());
        assert_eq!(r.context, "");
    }

    #[test]
    fn cancellation_stops_before_any_solve() {
        let world = ToyWorld::new(&["apple"]);
        let p = planner(&[(Some("have(apple)"), &["apple"])], &["apple"]);
        let token = CancelToken::new();
        token.cancel();
        let request = PlanRequest::new("x").budget(PlanBudget::unlimited().with_cancel(token));
        let r = p.plan(&world, &request).unwrap();
        assert_eq!(r.status, PlanStatus::Cancelled);
        assert_eq!(p.solver().calls.load(Ordering::Relaxed), 0);
    }

    #[test]
    fn a_spent_time_budget_is_out_of_time() {
        let world = ToyWorld::new(&["apple"]);
        let p = planner(&[(Some("have(apple)"), &["apple"])], &["apple"]);
        let request =
            PlanRequest::new("x").budget(PlanBudget::unlimited().with_total(Duration::ZERO));
        let r = p.plan(&world, &request).unwrap();
        assert_eq!(r.status, PlanStatus::OutOfTime);
    }

    #[test]
    fn empty_proposals_fall_back_from_the_start() {
        let world = ToyWorld::new(&["apple"]);
        let p = planner(&[(Some("have(apple)"), &[])], &["apple"]);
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
        let world = ToyWorld::new(&["apple"]);
        let p: Planner<dyn SubgoalProposer, dyn SymbolicSolver> = Planner::from_boxes(
            Box::new(proposer(&[(Some("have(apple)"), &["apple"])])),
            Box::new(ToySolver::new(&["apple"])),
        );
        let r = p.plan(&world, &PlanRequest::new("x")).unwrap();
        assert!(r.achieved_without_fallback());
        assert!(r.to_json()["plan"].is_array());
        assert_eq!(r.to_json()["read_goal"], "have(apple)");
    }

    #[test]
    fn borrowed_and_boxed_parts_are_parts_too() {
        let world = ToyWorld::new(&["apple"]);
        let proposer = proposer(&[(Some("have(apple)"), &["apple"])]);
        let solver = ToySolver::new(&["apple"]);
        // One proposer and one solver serve two planners by reference...
        let first = Planner::new(&proposer, &solver);
        let second = Planner::new(&proposer, &solver);
        for p in [&first, &second] {
            assert!(p
                .plan(&world, &PlanRequest::new("x"))
                .unwrap()
                .achieved_without_fallback());
        }
        // ... and boxed trait objects are parts of a generic planner.
        let boxed: Box<dyn SymbolicSolver> = Box::new(ToySolver::new(&["apple"]));
        let p = Planner::new(&proposer, boxed);
        assert!(p
            .plan(&world, &PlanRequest::new("x"))
            .unwrap()
            .achieved_without_fallback());
    }
}
