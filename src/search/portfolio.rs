//! Sequential portfolios: several [`SearchConfig`]s tried one after another on the same
//! task until one finds a plan or proves there is none, as Fast Downward's satisficing
//! portfolios do.
//!
//! **With a time budget**, one pass: each stage gets its weight's share of the time left
//! when it starts (`left * weight / weights of this and the later stages`), so time an
//! early stage does not use passes on to the later ones, and the last stage gets all
//! that is left. **Without one**, the stages take turns in rounds whose slices double
//! (the first round gives them [`FIRST_ROUND`] together, shared by weight), so every
//! stage eventually runs as long as it needs; a stage that ends without a plan and
//! without running out of its slice (incomplete, or out of memory, which more time does
//! not cure) is not run again. A single stage runs once on the whole budget, exactly as
//! [`search::solve`](crate::search::solve) would.
//!
//! The memory budget and the cancellation token hold for every stage; the expansion
//! budget is counted over all of them together. A proof of unsolvability from any stage
//! ends the portfolio.

use std::time::{Duration, Instant};

use super::{engine, Budget, ConfigError, Error, Limit, Outcome, SearchConfig, SolveReport, Stats};
use crate::search::heuristics::{CostType, HeuristicKind, HeuristicSpec};
use crate::task::Task;

/// What the first round of a portfolio without a time budget gives all its stages
/// together; every later round doubles it. 20 s is the per-task limit the default
/// portfolio's shares were measured at (docs/solver.md), so whatever that measurement
/// solves, a solve without a time limit solves the same way.
pub const FIRST_ROUND: Duration = Duration::from_secs(20);

/// One configuration of a [`Portfolio`] and its share of the time.
#[derive(Debug, Clone, PartialEq)]
pub struct Stage {
    /// The search this stage runs.
    pub config: SearchConfig,
    /// Its share of the time, relative to the other stages' weights (at least 1).
    pub weight: u32,
}

/// Search configurations run one after another (see [the module docs](self)).
#[derive(Debug, Clone, PartialEq)]
pub struct Portfolio {
    stages: Vec<Stage>,
}

impl Portfolio {
    /// A portfolio of `stages`, run in this order. Refuses an empty list, a weight of
    /// zero and a configuration without evaluators.
    pub fn new(stages: Vec<Stage>) -> Result<Portfolio, ConfigError> {
        if stages.is_empty() {
            return Err(ConfigError::EmptyPortfolio);
        }
        for (i, stage) in stages.iter().enumerate() {
            if stage.weight == 0 {
                return Err(ConfigError::ZeroWeight(i + 1));
            }
            stage.config.validate()?;
        }
        Ok(Portfolio { stages })
    }

    /// The one-stage portfolio that runs `config` on the whole budget.
    pub fn single(config: SearchConfig) -> Portfolio {
        Portfolio {
            stages: vec![Stage { config, weight: 1 }],
        }
    }

    /// The stages in the order they run.
    pub fn stages(&self) -> &[Stage] {
        &self.stages
    }

    /// The default satisficing portfolio of `roblm solve` and of the IPC bench, in this
    /// order: h^FF, h^add and the landmark count in one search
    /// ([`SearchConfig::ff_add_landmarks`], weight 1: what it solves, it mostly solves
    /// in a fraction of a second, and it alone solves most `optical-telegraphs` tasks of
    /// the IPC set); h^FF alone with its preferred operators
    /// ([`SearchConfig::lama_like`], weight 8: alone the broadest of these searches on
    /// the further IPC domains, 75 of their 112 tasks at 20 s, so it gets most of the
    /// time); the landmark count alone with its own preferred operators (weight 2: the
    /// cheapest evaluation by far, millions of states in seconds). All lazy greedy
    /// search under unit costs, boost 1000. Each stage solves IPC tasks the others do
    /// not (docs/solver.md has the measurements behind the choice).
    pub fn satisficing() -> Portfolio {
        let one = |kind| HeuristicSpec::new(kind).cost_type(CostType::One);
        let lm = one(HeuristicKind::LmCount);
        let landmarks_alone = SearchConfig::lazy_greedy(lm).with_preferred(lm);
        Portfolio {
            stages: vec![
                Stage {
                    config: SearchConfig::ff_add_landmarks(),
                    weight: 1,
                },
                Stage {
                    config: SearchConfig::lama_like(),
                    weight: 8,
                },
                Stage {
                    config: landmarks_alone,
                    weight: 2,
                },
            ],
        }
    }

    /// Parses `portfolio` (the [`satisficing`](Self::satisficing) portfolio) or any
    /// search string [`SearchConfig::parse`] reads (a one-stage portfolio).
    pub fn parse(text: &str) -> Result<Portfolio, ConfigError> {
        if text.trim().eq_ignore_ascii_case("portfolio") {
            return Ok(Portfolio::satisficing());
        }
        SearchConfig::parse(text).map(Portfolio::single)
    }
}

impl From<SearchConfig> for Portfolio {
    fn from(config: SearchConfig) -> Portfolio {
        Portfolio::single(config)
    }
}

/// Searches `task` with the stages of `portfolio` within `budget` (see [the module
/// docs](self)). The report's stats add up the stages' work.
pub fn solve_portfolio(
    task: &Task,
    portfolio: &Portfolio,
    budget: &Budget,
) -> Result<SolveReport, Error> {
    if let [stage] = portfolio.stages() {
        return super::solve(task, &stage.config, budget);
    }
    let budget = &match super::refute_first(task, budget) {
        Ok(rest) => rest,
        Err(answer) => return Ok(answer),
    };
    let start = Instant::now();
    let mut stats = Stats::default();
    let outcome = if let Some(time) = budget.time {
        one_pass(task, portfolio, budget, start, time, &mut stats)?
    } else {
        doubling_rounds(task, portfolio, budget, &mut stats)?
    };
    stats.facts = task.num_facts() as u64;
    stats.ground_actions = task.operators().len() as u64;
    stats.search_s = start.elapsed().as_secs_f64();
    stats.total_s = stats.search_s;
    Ok(SolveReport { outcome, stats })
}

/// Runs one stage, adding its work to `stats`.
fn run_stage(
    task: &Task,
    config: &SearchConfig,
    budget: &Budget,
    stats: &mut Stats,
) -> Result<Outcome, Error> {
    let (outcome, s) = engine::run(task, config, budget)?;
    stats.expanded += s.expanded;
    stats.generated += s.generated;
    stats.evaluated += s.evaluated;
    log::debug!(
        "portfolio stage: {} after {} expansions",
        outcome.name(),
        s.expanded
    );
    Ok(outcome)
}

/// What a stage's outcome means for the portfolio.
enum Next {
    /// The portfolio ends with this outcome.
    Stop(Outcome),
    /// The stage ran out of its slice: more time might help.
    SliceOver,
    /// The stage ended without an answer that more time would change.
    GiveUp(Outcome),
}

fn classify(outcome: Outcome) -> Next {
    match outcome {
        Outcome::Solved(_)
        | Outcome::Unsolvable
        | Outcome::Cancelled
        | Outcome::BudgetExhausted(Limit::Expansions) => Next::Stop(outcome),
        Outcome::BudgetExhausted(Limit::Time) => Next::SliceOver,
        other => Next::GiveUp(other),
    }
}

/// Runs one stage for `slice` of time and the expansions not yet used, and reads its
/// outcome for the portfolio.
fn run_slice(
    task: &Task,
    config: &SearchConfig,
    budget: &Budget,
    slice: Duration,
    stats: &mut Stats,
) -> Result<Next, Error> {
    let mut b = budget.clone();
    b.time = Some(slice);
    b.expansions = budget.expansions.map(|n| n.saturating_sub(stats.expanded));
    Ok(classify(run_stage(task, config, &b, stats)?))
}

fn one_pass(
    task: &Task,
    portfolio: &Portfolio,
    budget: &Budget,
    start: Instant,
    time: Duration,
    stats: &mut Stats,
) -> Result<Outcome, Error> {
    let stages = portfolio.stages();
    let mut last = Outcome::BudgetExhausted(Limit::Time);
    for (i, stage) in stages.iter().enumerate() {
        let left = time.saturating_sub(start.elapsed());
        if left.is_zero() {
            return Ok(Outcome::BudgetExhausted(Limit::Time));
        }
        let weights: u64 = stages[i..].iter().map(|s| u64::from(s.weight)).sum();
        let slice = left.mul_f64(f64::from(stage.weight) / weights as f64);
        match run_slice(task, &stage.config, budget, slice, stats)? {
            Next::Stop(o) => return Ok(o),
            Next::SliceOver => last = Outcome::BudgetExhausted(Limit::Time),
            Next::GiveUp(o) => last = o,
        }
    }
    if start.elapsed() >= time {
        return Ok(Outcome::BudgetExhausted(Limit::Time));
    }
    Ok(last)
}

fn doubling_rounds(
    task: &Task,
    portfolio: &Portfolio,
    budget: &Budget,
    stats: &mut Stats,
) -> Result<Outcome, Error> {
    let stages = portfolio.stages();
    let total: u64 = stages.iter().map(|s| u64::from(s.weight)).sum();
    let mut given_up: Vec<Option<Outcome>> = vec![None; stages.len()];
    let mut round = FIRST_ROUND;
    loop {
        for (i, stage) in stages.iter().enumerate() {
            if given_up[i].is_some() {
                continue;
            }
            let slice = round.mul_f64(f64::from(stage.weight) / total as f64);
            match run_slice(task, &stage.config, budget, slice, stats)? {
                Next::Stop(o) => return Ok(o),
                Next::SliceOver => {}
                Next::GiveUp(o) => given_up[i] = Some(o),
            }
        }
        if given_up.iter().all(Option::is_some) {
            return Ok(given_up.pop().flatten().unwrap_or(Outcome::Incomplete));
        }
        round = round.saturating_mul(2);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pddl::{parse_domain, parse_problem};

    const DOMAIN: &str = "(define (domain line) (:requirements :strips)
      (:predicates (at ?x) (next ?x ?y))
      (:action step :parameters (?x ?y) :precondition (and (at ?x) (next ?x ?y))
        :effect (and (at ?y) (not (at ?x)))))";

    fn line(goal: &str) -> Task {
        let problem = format!(
            "(define (problem p) (:domain line) (:objects a b c d)
              (:init (at a) (next a b) (next b c) (next c d)) (:goal {goal}))"
        );
        let d = parse_domain(DOMAIN, "d.pddl").unwrap();
        let p = parse_problem(&problem, "p.pddl").unwrap();
        Task::ground(&d, &p).unwrap()
    }

    #[test]
    fn the_satisficing_portfolio_solves_and_its_plan_replays() {
        let task = line("(at d)");
        for budget in [
            Budget::unlimited(),
            Budget::unlimited().with_time(Duration::from_secs(5)),
        ] {
            let report = solve_portfolio(&task, &Portfolio::satisficing(), &budget).unwrap();
            let plan = report.outcome.plan().expect("a plan");
            assert_eq!(plan.steps.len(), 3);
            let end = task.simulate(&plan.steps).expect("the plan applies");
            assert!(task.is_goal(end.words()));
        }
    }

    #[test]
    fn an_unsolvable_task_is_proven_so_by_the_first_stage() {
        // Every step leaves `a`: `a` and `d` never hold together.
        let task = line("(and (at a) (at d))");
        let report = solve_portfolio(&task, &Portfolio::satisficing(), &Budget::unlimited());
        assert_eq!(report.unwrap().outcome, Outcome::Unsolvable);
    }

    #[test]
    fn a_single_stage_is_the_plain_search() {
        let task = line("(at d)");
        let config = SearchConfig::lama_first();
        let budget = Budget::unlimited();
        let alone = crate::search::solve(&task, &config, &budget).unwrap();
        let staged = solve_portfolio(&task, &Portfolio::single(config), &budget).unwrap();
        assert_eq!(alone.outcome, staged.outcome);
        assert_eq!(alone.stats.expanded, staged.stats.expanded);
    }

    #[test]
    fn an_exhausted_expansion_budget_ends_the_portfolio() {
        let task = line("(at d)");
        let budget = Budget::unlimited().with_expansions(1);
        let report = solve_portfolio(&task, &Portfolio::satisficing(), &budget).unwrap();
        assert_eq!(report.outcome, Outcome::BudgetExhausted(Limit::Expansions));
        assert!(report.stats.expanded <= 1);
    }

    #[test]
    fn a_spent_time_budget_ends_as_time_limit() {
        let task = line("(at d)");
        let budget = Budget::unlimited().with_time(Duration::ZERO);
        let report = solve_portfolio(&task, &Portfolio::satisficing(), &budget).unwrap();
        assert_eq!(report.outcome, Outcome::BudgetExhausted(Limit::Time));
    }

    #[test]
    fn bad_portfolios_are_refused() {
        assert_eq!(Portfolio::new(Vec::new()), Err(ConfigError::EmptyPortfolio));
        let zero = Stage {
            config: SearchConfig::default(),
            weight: 0,
        };
        assert_eq!(Portfolio::new(vec![zero]), Err(ConfigError::ZeroWeight(1)));
        assert_eq!(
            Portfolio::parse("portfolio").unwrap(),
            Portfolio::satisficing()
        );
        assert_eq!(Portfolio::parse("lama-first").unwrap().stages().len(), 1);
        assert!(Portfolio::parse("nonsense(").is_err());
    }
}
