//! A uniform-cost search specialised to the household domain, stepping with the
//! validator's semantics. Optimal and independent of the general search code, it is a
//! cross-check for the native solver on ALFRED problems.

use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashMap};
use std::time::Instant;

use super::facts::{Fact, State as Facts};
use crate::pddl::ast::{Domain, Name, PlanStep, Problem, Span, Type};
use crate::search::{Budget, Limit, Outcome, SolveReport, SolvedPlan, Stats};
use crate::solver::{Error, SymbolicSolver};
use crate::validate;

/// Uniform-cost search over household-domain states.
#[derive(Debug, Clone, Default)]
pub struct HouseholdSearch;

fn step(action: &str, args: &[&str]) -> PlanStep {
    PlanStep {
        action: Name::new(action),
        args: args.iter().map(|a| Name::new(*a)).collect(),
        span: Span::default(),
    }
}

fn successors(facts: &Facts, locations: &[String]) -> Vec<PlanStep> {
    let mut out = Vec::new();
    let agent = "agent1";
    let Some(at) = facts
        .with("atLocation")
        .find_map(|f| f.args.get(1).cloned())
    else {
        return out;
    };
    for l in locations {
        if *l != at {
            out.push(step("GotoLocation", &[agent, &at, l]));
        }
    }
    let here_r: Vec<&Fact> = facts
        .with("receptacleAtLocation")
        .filter(|f| f.args[1] == at)
        .collect();
    let here_o: Vec<&str> = facts
        .with("objectAtLocation")
        .filter(|f| f.args[1] == at)
        .map(|f| f.args[0].as_str())
        .collect();
    let held: Option<String> = facts.with("holds").find_map(|f| f.args.get(1).cloned());
    let otype = |o: &str| {
        facts
            .with("objectType")
            .find(|f| f.args[0] == o)
            .map(|f| f.args[1].clone())
    };
    match &held {
        None => {
            for o in &here_o {
                match facts.with("inReceptacle").find(|f| f.args[0] == *o) {
                    Some(r) => out.push(step(
                        "PickupObjectInReceptacle1",
                        &[agent, &at, o, &r.args[1]],
                    )),
                    None => out.push(step("PickupObjectNoReceptacle", &[agent, &at, o])),
                }
            }
        }
        Some(h) => {
            let Some(ot) = otype(h) else { return out };
            for r in &here_r {
                let r = &r.args[0];
                out.push(step("PutObjectInReceptacle1", &[agent, &at, &ot, h, r]));
                for a in ["CleanObject", "HeatObject", "CoolObject"] {
                    out.push(step(a, &[agent, &at, r, h]));
                }
            }
            for m in &here_o {
                if facts.holds("isReceptacleObject", &[m]) {
                    if let Some(r) = facts.with("inReceptacle").find(|f| f.args[0] == *m) {
                        out.push(step(
                            "PutObjectInReceptacleObject1",
                            &[agent, &at, &ot, h, m, &r.args[1]],
                        ));
                    }
                }
                if facts.holds("sliceable", &[m]) {
                    out.push(step("SliceObject", &[agent, &at, m, h]));
                }
            }
        }
    }
    for o in &here_o {
        if facts.holds("toggleable", &[o]) {
            out.push(step("ToggleObject", &[agent, &at, o]));
        }
    }
    out
}

impl SymbolicSolver for HouseholdSearch {
    fn name(&self) -> &str {
        "household-ucs"
    }

    fn solve(
        &self,
        domain: &Domain,
        problem: &Problem,
        budget: &Budget,
    ) -> Result<SolveReport, Error> {
        let start = Instant::now();
        let exec =
            validate::World::new(domain, problem).map_err(|e| Error::InvalidTask(e.to_string()))?;
        let goal = exec
            .compile_goal(&problem.goal)
            .map_err(|e| Error::InvalidTask(e.to_string()))?;
        let locations: Vec<String> = problem
            .objects
            .iter()
            .filter(|o| matches!(&o.ty, Type::Named(t) if t.as_str() == "location"))
            .map(|o| o.name.as_str().to_string())
            .collect();
        let to_facts = |s: &validate::State| -> Facts {
            s.facts()
                .filter_map(|f| Fact::from_atom(&exec.to_atom(f)))
                .collect()
        };
        let mut stats = Stats::default();
        let init = exec.initial_state().clone();
        let mut nodes: Vec<(validate::State, Option<(usize, PlanStep)>)> = vec![(init, None)];
        let mut best: HashMap<Vec<Fact>, u64> = HashMap::new();
        let mut open = BinaryHeap::new();
        open.push(Reverse((0u64, 0usize)));
        let cost_of = |s: &validate::State| -> u64 {
            exec.metric_value(s)
                .and_then(|r| r.ok())
                .map(|v| v.max(0.0) as u64)
                .unwrap_or(0)
        };
        while let Some(Reverse((g, id))) = open.pop() {
            if budget.time.is_some_and(|t| start.elapsed() >= t) {
                return Ok(report(Outcome::BudgetExhausted(Limit::Time), stats, start));
            }
            if budget.expansions.is_some_and(|n| stats.expanded >= n) {
                return Ok(report(
                    Outcome::BudgetExhausted(Limit::Expansions),
                    stats,
                    start,
                ));
            }
            let state = nodes[id].0.clone();
            let facts = to_facts(&state);
            let key: Vec<Fact> = facts.iter().cloned().collect();
            if best.get(&key).is_some_and(|&b| b < g) {
                continue;
            }
            if exec.holds(&state, &goal) {
                let mut steps = Vec::new();
                let mut cur = id;
                while let Some((parent, s)) = nodes[cur].1.clone() {
                    steps.push(s);
                    cur = parent;
                }
                steps.reverse();
                let plan = SolvedPlan { steps, cost: g };
                return Ok(report(Outcome::Solved(plan), stats, start));
            }
            stats.expanded += 1;
            for s in successors(&facts, &locations) {
                let Ok(next) = exec.apply(&state, &s) else {
                    continue;
                };
                stats.generated += 1;
                let ng = cost_of(&next);
                let nkey: Vec<Fact> = to_facts(&next).iter().cloned().collect();
                if best.get(&nkey).is_some_and(|&b| b <= ng) {
                    continue;
                }
                best.insert(nkey, ng);
                nodes.push((next, Some((id, s))));
                open.push(Reverse((ng, nodes.len() - 1)));
            }
        }
        Ok(report(Outcome::Unsolvable, stats, start))
    }
}

fn report(outcome: Outcome, mut stats: Stats, start: Instant) -> SolveReport {
    stats.total_s = start.elapsed().as_secs_f64();
    stats.search_s = stats.total_s;
    SolveReport { outcome, stats }
}
