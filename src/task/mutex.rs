//! Facts that never hold together, proven from the ground operators, and goals they make
//! unreachable.
//!
//! A *mutex group* is a set of literals of which at most one holds in every state
//! reachable from the task's initial state. A set is one when at most one of its
//! literals holds initially and no operator can make a second one hold: every operator
//! that may make a literal of the set true (an add, a delete for a negated fact, a
//! conditional effect counted as if it fired) makes only one of them true, and either
//! makes false one that its precondition requires (it moves the one true literal; for a
//! conditional effect, one its condition requires and it deletes under that condition),
//! or already requires that literal, or requires every other literal of the set false.
//!
//! [`Task::goal_proven_unreachable`] grows such a group from two literals of the goal:
//! when an operator breaks the proof, a literal its precondition requires and it makes
//! false joins the set (`holds(agent, bowl)` and `inReceptacle(bowl, table)` grow into
//! "the bowl is held or in exactly one receptacle"): one of the same predicate as the
//! group's own when there is one, else up to three tried depth first, each pair of goal
//! literals first with a small share of a fixed budget, then with more. A goal is unreachable when each
//! way to satisfy it (its helper facts expanded into their axiom bodies) holds two
//! literals of one group, or a literal and its negation. The proof is sound and
//! incomplete: a goal it cannot refute is searched as before. It is what lets a search
//! answer "unsolvable" at once for a goal that asks for the impossible ("hold the pen
//! and the mug", "hold the bowl while it is on the table"), instead of exhausting its
//! budget on a state space without such a state.
//!
//! The proof reads a [`Meter`] like every other stage: the index of operators by the
//! literals they make true is charged to its memory when first built, and each
//! operator check is one unit of work, so a time limit or a cancellation stops it.

use super::ground::{FactKind, Task};
use super::hash::{FxHashMap, FxHashSet};
use super::ids::{FactId, Literal, OpId};
use super::state;
use crate::budget::{Meter, Stop};

/// Operator checks one goal refutation may spend, all groups together.
const STEP_BUDGET: usize = 200_000;
/// Operator checks one pair of literals may spend, round by round: every pair of the
/// goal is tried cheaply first, so that pairs that are no mutex cannot starve one that
/// is (a group of an object's twenty places takes a few thousand checks).
const PAIR_BUDGETS: [usize; 3] = [500, 5_000, 50_000];
/// At each operator that breaks a proof, at most this many literals are tried.
const BRANCHES: usize = 3;
/// A group stops growing at this many literals (the proof is abandoned).
const MAX_GROUP: usize = 512;
/// Helper facts are expanded into their axiom bodies to at most this depth.
const MAX_DEPTH: usize = 3;
/// At most this many ways of satisfying the goal are refuted before giving up.
const MAX_DISJUNCTS: usize = 4_096;

/// Operators that may make each literal true, by [`Literal::index`]; its bytes are
/// charged to `meter` when it is built.
pub(super) fn makers<'t>(task: &'t Task, meter: &Meter) -> Result<&'t [Vec<OpId>], Stop> {
    if let Some(index) = task.core.makers.get() {
        return Ok(index);
    }
    let entries: usize = task
        .operators()
        .iter()
        .map(|op| op.add.len() + op.del.len() + op.cond.len())
        .sum();
    meter.charge(
        2 * task.core.facts.len() * std::mem::size_of::<Vec<OpId>>()
            + entries * std::mem::size_of::<OpId>(),
    )?;
    Ok(task.core.makers.get_or_init(|| {
        let mut out = vec![Vec::new(); 2 * task.core.facts.len()];
        for (i, op) in task.operators().iter().enumerate() {
            let id = OpId(i as u32);
            let mut push = |l: Literal| {
                if let Some(v) = out.get_mut(l.index()) {
                    if v.last() != Some(&id) {
                        v.push(id);
                    }
                }
            };
            op.add.iter().for_each(|&f| push(Literal::pos(f)));
            op.del.iter().for_each(|&f| push(Literal::neg(f)));
            for e in &op.cond {
                push(Literal::new(e.fact, e.add));
            }
        }
        out
    }))
}

/// Why one operator does not break a group.
enum Check {
    /// It makes no literal of the group true, or moves the true one: true whatever
    /// joins the group later (another literal it makes true is found through that
    /// literal's makers).
    Safe,
    /// It requires every other literal of the group false (a bigger group is checked
    /// anew).
    WhileOthersFalse,
    /// It may make a literal true without making another false; these literals, which
    /// its precondition requires and it makes false, could balance it.
    Breaks(Vec<Literal>),
}

/// The group search of one refutation.
struct Prover<'t> {
    task: &'t Task,
    makers: &'t [Vec<OpId>],
    meter: &'t Meter,
    steps_left: usize,
    /// Groups proven so far.
    groups: Vec<FxHashSet<Literal>>,
    /// Pairs no group could be found for, with the pair budget they ran out of
    /// (`usize::MAX`: no group exists within the search's choices).
    failed: FxHashMap<(Literal, Literal), usize>,
    /// The budget of one pair in this round.
    pair_budget: usize,
    /// Whether the current pair's search ran out of steps.
    ran_out: bool,
}

impl<'t> Prover<'t> {
    fn new(task: &'t Task, meter: &'t Meter) -> Result<Self, Stop> {
        Ok(Prover {
            task,
            makers: makers(task, meter)?,
            meter,
            steps_left: STEP_BUDGET,
            groups: Vec::new(),
            failed: FxHashMap::default(),
            pair_budget: PAIR_BUDGETS[0],
            ran_out: false,
        })
    }

    fn is_basic(&self, l: Literal) -> bool {
        l.fact().index() < self.task.core.facts.len() && !self.task.fact(l.fact()).derived
    }

    fn holds_initially(&self, l: Literal) -> bool {
        state::holds(self.task.initial_state().words(), l)
    }

    /// Whether `op` makes `l` false whatever the state (an unconditional delete not
    /// undone by a conditional add; an unconditional add for a negated fact).
    fn makes_false(&self, op: OpId, l: Literal) -> bool {
        let o = self.task.operator(op);
        let f = l.fact();
        if l.is_positive() {
            o.del.contains(&f) && !o.cond.iter().any(|e| e.add && e.fact == f)
        } else {
            o.add.contains(&f)
        }
    }

    /// Whether `op` makes `l` false whenever `cond` holds before it: unconditionally,
    /// or by a conditional effect under exactly `cond` that nothing else undoes.
    fn makes_false_under(&self, op: OpId, l: Literal, cond: &[Literal]) -> bool {
        if self.makes_false(op, l) {
            return true;
        }
        let o = self.task.operator(op);
        let f = l.fact();
        // `l` is made false by a delete of its fact (a positive literal) or by an add (a
        // negated one), under exactly `cond`.
        let by_delete = l.is_positive();
        let falsifies = |e: &super::CondEffect| e.fact == f && e.add != by_delete && e.cond == cond;
        // Nothing else may undo it: adds win, so a delete needs no add of the fact at all;
        // an add, no delete but under the same condition.
        let undoes = |e: &super::CondEffect| {
            e.fact == f && e.add == by_delete && (by_delete || e.cond != cond)
        };
        let listed_opposite = if by_delete { &o.add } else { &o.del };
        o.cond.iter().any(falsifies) && !listed_opposite.contains(&f) && !o.cond.iter().any(undoes)
    }

    fn check(&self, op: OpId, group: &FxHashSet<Literal>) -> Option<Check> {
        let o = self.task.operator(op);
        // Each way the operator may make a literal of the group true, with the
        // condition it needs (empty: always).
        let sources: Vec<(Literal, &[Literal])> = o
            .add
            .iter()
            .map(|&f| (Literal::pos(f), &[][..]))
            .chain(o.del.iter().map(|&f| (Literal::neg(f), &[][..])))
            .chain(
                o.cond
                    .iter()
                    .map(|e| (Literal::new(e.fact, e.add), e.cond.as_slice())),
            )
            .filter(|(l, _)| group.contains(l))
            .collect();
        let Some(&(a, _)) = sources.first() else {
            return Some(Check::Safe);
        };
        if sources.iter().any(|&(l, _)| l != a) {
            return None; // two at once: no literal added to the group helps
        }
        let mut holds_whatever_joins = true;
        for &(_, cond) in &sources {
            let requires = |l: Literal| o.pre.contains(&l) || cond.contains(&l);
            let moves = || {
                o.pre
                    .iter()
                    .chain(cond)
                    .any(|&d| d != a && group.contains(&d) && self.makes_false_under(op, d, cond))
            };
            if requires(a) || moves() {
                continue;
            }
            if group.iter().all(|&g| g == a || requires(g.negated())) {
                holds_whatever_joins = false;
                continue;
            }
            let same_predicate = |l: Literal| {
                group.iter().any(|&g| {
                    g.is_positive() == l.is_positive() && self.predicate(g) == self.predicate(l)
                })
            };
            let mut balancing: Vec<Literal> = Vec::new();
            for &d in o.pre.iter().chain(cond) {
                if !group.contains(&d)
                    && !balancing.contains(&d)
                    && self.is_basic(d)
                    && self.makes_false_under(op, d, cond)
                {
                    balancing.push(d);
                }
            }
            // A literal like the group's own ("in this place" beside "in that one") is
            // the choice: a group of one object's places grows one place at a time, with
            // the whole budget. Otherwise each of a few literals is tried.
            if let Some(&like) = balancing.iter().find(|&&l| same_predicate(l)) {
                return Some(Check::Breaks(vec![like]));
            }
            return Some(Check::Breaks(balancing));
        }
        Some(if holds_whatever_joins {
            Check::Safe
        } else {
            Check::WhileOthersFalse
        })
    }

    /// Whether two literals could belong to one group worth looking for: they share an
    /// object or a predicate (`at-robot rooma`, `at-robot roomb`), or one has no object
    /// (`handempty`). Groups of unrelated facts are rare and costly to refute.
    fn related(&self, a: Literal, b: Literal) -> bool {
        match (
            &self.task.fact(a.fact()).kind,
            &self.task.fact(b.fact()).kind,
        ) {
            (
                FactKind::Atom {
                    predicate: p,
                    args: x,
                },
                FactKind::Atom {
                    predicate: q,
                    args: y,
                },
            ) => p == q || x.is_empty() || y.is_empty() || x.iter().any(|o| y.contains(o)),
            _ => false,
        }
    }

    fn predicate(&self, l: Literal) -> Option<u32> {
        match &self.task.fact(l.fact()).kind {
            FactKind::Atom { predicate, .. } => Some(*predicate),
            FactKind::Auxiliary(_) => None,
        }
    }

    /// A mutex group holding every literal of `group`, if one is found within the
    /// budget. The literals in `pending` have makers not yet checked against it;
    /// `conditional` are operators that hold only while the group's other literals are
    /// false, checked again against the final group.
    fn grow(
        &mut self,
        group: FxHashSet<Literal>,
        mut pending: Vec<Literal>,
        mut conditional: Vec<OpId>,
    ) -> Option<FxHashSet<Literal>> {
        if group.len() > MAX_GROUP
            || group.iter().any(|&l| !self.is_basic(l))
            || group.iter().filter(|&&l| self.holds_initially(l)).count() > 1
        {
            return None;
        }
        while let Some(l) = pending.pop() {
            let makers = self.makers.get(l.index())?;
            for &op in makers {
                if self.steps_left == 0 || self.meter.tick().is_err() {
                    self.ran_out = true;
                    return None;
                }
                self.steps_left -= 1;
                match self.check(op, &group)? {
                    Check::Safe => {}
                    Check::WhileOthersFalse => conditional.push(op),
                    Check::Breaks(balancing) => {
                        // Every maker of `l` is checked again against the bigger group.
                        // Each choice gets a fair share of what is left, so that one
                        // that leads nowhere cannot starve the next.
                        pending.push(l);
                        let n = balancing.len().min(BRANCHES);
                        for (k, d) in balancing.into_iter().take(BRANCHES).enumerate() {
                            let mut bigger = group.clone();
                            bigger.insert(d);
                            let mut next = pending.clone();
                            next.push(d);
                            let left = self.steps_left;
                            let share = left / (n - k);
                            self.steps_left = share;
                            let found = self.grow(bigger, next, conditional.clone());
                            self.steps_left = left - (share - self.steps_left);
                            if found.is_some() {
                                return found;
                            }
                        }
                        return None;
                    }
                }
            }
        }
        conditional
            .iter()
            .all(|&op| {
                matches!(
                    self.check(op, &group),
                    Some(Check::Safe | Check::WhileOthersFalse)
                )
            })
            .then_some(group)
    }

    /// Whether `a` and `b` never hold together.
    fn exclusive(&mut self, a: Literal, b: Literal) -> bool {
        if a == b.negated() {
            return true;
        }
        if a == b {
            return false;
        }
        let key = if a < b { (a, b) } else { (b, a) };
        if self
            .groups
            .iter()
            .any(|g| g.contains(&key.0) && g.contains(&key.1))
        {
            return true;
        }
        if self
            .failed
            .get(&key)
            .is_some_and(|&b| b >= self.pair_budget)
            || self.steps_left == 0
        {
            return false;
        }
        let seed: FxHashSet<Literal> = [key.0, key.1].into_iter().collect();
        let budget = self.steps_left;
        let share = budget.min(self.pair_budget);
        self.steps_left = share;
        self.ran_out = false;
        let found = self.grow(seed, vec![key.0, key.1], Vec::new());
        self.steps_left = budget - (share - self.steps_left);
        match found {
            Some(group) => {
                self.groups.push(group);
                true
            }
            None => {
                let reached = if self.ran_out { share } else { usize::MAX };
                self.failed.insert(key, reached);
                false
            }
        }
    }

    /// Whether no reachable state satisfies every literal of `conjunction`.
    fn refutes(
        &mut self,
        conjunction: &[Literal],
        bodies: &FxHashMap<FactId, Vec<&'t [Literal]>>,
        depth: usize,
        disjuncts: &mut usize,
    ) -> bool {
        *disjuncts += 1;
        if *disjuncts > MAX_DISJUNCTS {
            return false;
        }
        let basic: Vec<Literal> = conjunction
            .iter()
            .copied()
            .filter(|&l| self.is_basic(l))
            .collect();
        for (i, &a) in basic.iter().enumerate() {
            for &b in &basic[i + 1..] {
                if self.related(a, b) && self.exclusive(a, b) {
                    return true;
                }
            }
        }
        if depth >= MAX_DEPTH {
            return false;
        }
        // A helper fact holds through one of its axioms: refuted when every one is.
        for &h in conjunction.iter().filter(|l| l.is_positive()) {
            let Some(rules) = bodies.get(&h.fact()) else {
                continue;
            };
            let all = rules.iter().all(|body| {
                let mut joined = basic.clone();
                joined.extend_from_slice(body);
                self.refutes(&joined, bodies, depth + 1, disjuncts)
            });
            if all {
                return true;
            }
        }
        false
    }
}

impl Task {
    /// Whether the goal is proven unreachable from the initial state: every way to
    /// satisfy it holds two literals of one mutex group (see the module documentation).
    /// `false` means "not refuted", not "reachable". Bounded: at most a few hundred
    /// thousand operator checks, whatever the task.
    ///
    /// ```
    /// # use roblm::task::Task;
    /// # fn main() -> Result<(), Box<dyn std::error::Error>> {
    /// let domain = roblm::pddl::parse_domain("(define (domain hand) (:requirements
    ///   :negative-preconditions) (:predicates (holds ?a ?o) (busy ?a))
    ///   (:action pick :parameters (?a ?o) :precondition (not (busy ?a))
    ///     :effect (and (holds ?a ?o) (busy ?a)))
    ///   (:action drop :parameters (?a ?o) :precondition (holds ?a ?o)
    ///     :effect (and (not (holds ?a ?o)) (not (busy ?a)))))", "hand.pddl")?;
    /// let problem = |goal: &str| roblm::pddl::parse_problem(&format!("(define (problem p)
    ///   (:domain hand) (:objects robot pen mug) (:init) (:goal {goal}))"), "p.pddl");
    /// // One hand: the pen and the mug are never held at once.
    /// let both = problem("(and (holds robot pen) (holds robot mug))")?;
    /// assert!(Task::ground(&domain, &both)?.goal_proven_unreachable());
    /// let one = problem("(holds robot mug)")?;
    /// assert!(!Task::ground(&domain, &one)?.goal_proven_unreachable());
    /// # Ok(()) }
    /// ```
    pub fn goal_proven_unreachable(&self) -> bool {
        self.goal_proven_unreachable_within(&Meter::unlimited())
            .unwrap_or(false)
    }

    /// [`Task::goal_proven_unreachable`] on `meter`: its index charged to the meter's
    /// memory, each operator check one unit of work. `Err` when the meter stopped the
    /// proof before it refuted the goal.
    pub fn goal_proven_unreachable_within(&self, meter: &Meter) -> Result<bool, Stop> {
        let mut bodies: FxHashMap<FactId, Vec<&[Literal]>> = FxHashMap::default();
        for a in self.axioms() {
            if matches!(self.fact(a.head).kind, FactKind::Auxiliary(_)) {
                bodies.entry(a.head).or_default().push(&a.body);
            }
        }
        let mut prover = Prover::new(self, meter)?;
        for pair_budget in PAIR_BUDGETS {
            prover.pair_budget = pair_budget;
            let mut disjuncts = 0;
            if prover.refutes(self.goal(), &bodies, 0, &mut disjuncts) {
                return Ok(true);
            }
            meter.result()?;
            if prover.steps_left == 0 || !prover.failed.values().any(|&b| b < usize::MAX) {
                break;
            }
        }
        Ok(false)
    }
}
