//! The delete relaxation shared by h^max, h^add and h^FF.
//!
//! Propositions are literals: `2f` for "fact f holds" and `2f + 1` for "fact f does not
//! hold" (so negative preconditions keep their information: a delete effect achieves the
//! negative literal). Negative literals of derived facts are dropped (treated as true),
//! which keeps the relaxation safe. Each conditional effect becomes its own relaxed
//! operator (precondition plus condition), each axiom a zero-cost one. The exploration
//! is a generalised Dijkstra over costs combined by sum (h^add) or max (h^max), its
//! queue a bucket per small cost ([`BucketQueue`]).

use super::bucket_queue::BucketQueue;
use super::CostType;
use crate::task::cost::capped_add;
use crate::task::{Axiom, FactId, Literal, State, Task};

/// Marks a relaxed operator that stands for an axiom.
pub const AXIOM: u32 = u32::MAX;

/// How precondition costs combine.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Combine {
    /// h^add: the sum.
    Sum,
    /// h^max: the maximum.
    Max,
}

/// One relaxed operator.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RelaxedOp {
    /// Start of its preconditions in the pool.
    pub pre_start: u32,
    /// Number of preconditions.
    pub pre_len: u32,
    /// Start of its effects in the pool.
    pub eff_start: u32,
    /// Number of effects.
    pub eff_len: u32,
    /// Its cost under the chosen cost type.
    pub cost: u64,
    /// The ground operator, or [`AXIOM`].
    pub op: u32,
}

/// A relaxed operator's state during an exploration.
#[derive(Debug, Clone, Copy)]
struct Progress {
    acc: u64,
    unsat: u32,
}

/// The relaxed task plus the buffers of one exploration.
pub struct Relaxed<'t> {
    /// The task.
    pub task: &'t Task,
    /// Relaxed operators.
    pub ops: Vec<RelaxedOp>,
    /// Precondition pool (proposition ids).
    pub pre: Vec<u32>,
    /// Effect pool (proposition ids).
    pub eff: Vec<u32>,
    /// For each proposition, the relaxed operators it is a precondition of (CSR).
    pub pre_of_start: Vec<u32>,
    /// CSR payload of `pre_of_start`.
    pub pre_of: Vec<u32>,
    /// Goal propositions.
    pub goal: Vec<u32>,
    /// How often each proposition occurs in `goal`.
    goal_count: Vec<u32>,
    /// Relaxed operators without preconditions.
    pub free: Vec<u32>,
    /// Which negative propositions are used (only those are tracked).
    pub neg_used: Vec<bool>,
    /// Cost of each proposition after [`explore`](Self::explore) (`u64::MAX`: unreached).
    /// Exact for the goal and every proposition at most as costly; the exploration stops
    /// once the goal is settled, so costlier ones may be left unreached or too high.
    pub cost: Vec<u64>,
    /// Cheapest achiever of each proposition (`u32::MAX`: none / initially true); final
    /// where `cost` is exact.
    pub supporter: Vec<u32>,
    /// Per relaxed operator during an exploration: its preconditions' combined cost
    /// so far and how many of them are still unreached.
    progress: Vec<Progress>,
    /// `progress` as an exploration starts (nothing reached yet).
    progress_start: Vec<Progress>,
    queue: BucketQueue,
    done: Vec<bool>,
}

/// The proposition of a literal (`None` for a dropped negative derived literal).
#[inline]
fn prop(task: &Task, l: Literal) -> Option<u32> {
    if !l.is_positive() && task.fact(l.fact()).derived {
        None
    } else {
        Some(l.index() as u32)
    }
}

/// Relaxed operators in pools: each operator's preconditions and effects, and the
/// operators without preconditions.
#[derive(Debug, Clone, Default)]
struct RelaxedOps {
    ops: Vec<RelaxedOp>,
    pre: Vec<u32>,
    eff: Vec<u32>,
    free: Vec<u32>,
}

impl RelaxedOps {
    fn push(&mut self, pre: &[u32], eff: &[u32], cost: u64, op: u32) {
        let id = self.ops.len() as u32;
        if pre.is_empty() {
            self.free.push(id);
        }
        self.ops.push(RelaxedOp {
            pre_start: self.pre.len() as u32,
            pre_len: pre.len() as u32,
            eff_start: self.eff.len() as u32,
            eff_len: eff.len() as u32,
            cost,
            op,
        });
        self.pre.extend_from_slice(pre);
        self.eff.extend_from_slice(eff);
    }

    /// The relaxed operators of `task`'s ground operators: one per operator with
    /// unconditional effects, one per conditional effect, deletes kept where `neg_used`.
    fn add_operators(&mut self, task: &Task, cost_type: CostType, neg_used: &[bool]) {
        let cond_count: usize = task.operators().iter().map(|o| o.cond.len()).sum();
        self.ops
            .reserve(task.operators().len() + cond_count + task.num_axioms());
        // Scratch lists reused for every operator (building one is a few pushes, not
        // allocations).
        let mut effs: Vec<u32> = Vec::new();
        let mut pre: Vec<u32> = Vec::new();
        let mut with_cond: Vec<u32> = Vec::new();
        for (i, o) in task.operators().iter().enumerate() {
            effs.clear();
            effs.extend(o.add.iter().map(|f| 2 * f.0));
            effs.extend(
                o.del
                    .iter()
                    .filter(|f| neg_used[f.index()])
                    .map(|f| 2 * f.0 + 1),
            );
            pre.clear();
            pre.extend(o.pre.iter().filter_map(|&l| prop(task, l)));
            let cost = cost_type.adjust(o.cost);
            if !effs.is_empty() {
                self.push(&pre, &effs, cost, i as u32);
            }
            for c in &o.cond {
                let eff = if c.add {
                    2 * c.fact.0
                } else if neg_used[c.fact.index()] {
                    2 * c.fact.0 + 1
                } else {
                    continue;
                };
                with_cond.clear();
                with_cond.extend_from_slice(&pre);
                with_cond.extend(c.cond.iter().filter_map(|&l| prop(task, l)));
                with_cond.sort_unstable();
                with_cond.dedup();
                self.push(&with_cond, &[eff], cost, i as u32);
            }
        }
    }

    /// One zero-cost relaxed operator per axiom.
    fn add_axioms<'a>(&mut self, task: &Task, axioms: impl Iterator<Item = &'a Axiom>) {
        let mut pre: Vec<u32> = Vec::new();
        for a in axioms {
            pre.clear();
            pre.extend(a.body.iter().filter_map(|&l| prop(task, l)));
            self.push(&pre, &[2 * a.head.0], 0, AXIOM);
        }
    }
}

/// Marks in `neg_used` the facts of `literals`' negative literals; true when one of
/// them was not marked yet and some operator changes its fact (so the operators'
/// relaxed deletes differ from those of the unmarked set).
fn mark_negatives<'a>(
    task: &Task,
    literals: impl Iterator<Item = &'a Literal>,
    neg_used: &mut [bool],
) -> bool {
    let mut fresh = false;
    for l in literals {
        if !l.is_positive() && !neg_used[l.fact().index()] {
            neg_used[l.fact().index()] = true;
            fresh |= task.changed_by_operators(l.fact());
        }
    }
    fresh
}

/// Marks in `neg_used` the negative literals of the operators' preconditions and
/// effect conditions.
fn mark_operator_negatives(task: &Task, neg_used: &mut [bool]) {
    for o in task.operators() {
        mark_negatives(task, o.pre.iter(), neg_used);
        for c in &o.cond {
            mark_negatives(task, c.cond.iter(), neg_used);
        }
    }
}

/// What every view of one grounding shares under one cost type: the negative literals
/// its operators and own axioms use, and their relaxed operators (built once per
/// grounding: a chain of subgoals searches many views of one grounding, and building
/// these walks every ground operator).
#[derive(Debug)]
struct SharedRelaxation {
    neg_used: Vec<bool>,
    ops: RelaxedOps,
}

impl SharedRelaxation {
    fn of(task: &Task, cost_type: CostType) -> Self {
        let mut neg_used = vec![false; task.num_core_facts()];
        mark_operator_negatives(task, &mut neg_used);
        let axioms = task.core_axioms();
        mark_negatives(task, axioms.iter().flat_map(|a| &a.body), &mut neg_used);
        let mut ops = RelaxedOps::default();
        ops.add_operators(task, cost_type, &neg_used);
        ops.add_axioms(task, axioms.iter());
        SharedRelaxation { neg_used, ops }
    }

    /// The key a task's views share it under.
    fn key(cost_type: CostType) -> &'static str {
        match cost_type {
            CostType::Normal => "relaxation/normal",
            CostType::One => "relaxation/one",
            CostType::PlusOne => "relaxation/plus-one",
        }
    }
}

impl<'t> Relaxed<'t> {
    /// Compiles `task` under `cost_type`. When other views of its grounding exist (a
    /// chain of subgoals searches many), the relaxed operators of the grounding are
    /// built on the first and shared by the others; this view adds its goal
    /// helpers' axioms, and builds every operator again only when its goal or helpers
    /// use a negative literal that the grounding's own do not and an operator can make
    /// true (the relaxed deletes differ then). Either way the result is the same as
    /// building it all for this view.
    pub fn new(task: &'t Task, cost_type: CostType) -> Self {
        if !task.shares_grounding() {
            // No other view to share with (a task searched on its own): nothing kept.
            return Self::built_alone(task, cost_type);
        }
        let shared = task.shared_by_views(SharedRelaxation::key(cost_type), || {
            SharedRelaxation::of(task, cost_type)
        });
        let mut neg_used = shared.neg_used.clone();
        neg_used.resize(task.num_facts(), false);
        let helpers = || task.axioms().skip(task.core_axioms().len());
        let fresh = mark_negatives(
            task,
            helpers().flat_map(|a| &a.body).chain(task.goal()),
            &mut neg_used,
        );
        let mut ops = if fresh {
            let mut ops = RelaxedOps::default();
            ops.add_operators(task, cost_type, &neg_used);
            ops.add_axioms(task, task.core_axioms().iter());
            ops
        } else {
            shared.ops.clone()
        };
        ops.add_axioms(task, helpers());
        Self::from_ops(task, ops, neg_used)
    }

    /// The relaxation built for `task` alone: every negative literal its operators,
    /// axioms and goal use, every operator and axiom compiled for it.
    fn built_alone(task: &'t Task, cost_type: CostType) -> Self {
        let mut neg_used = vec![false; task.num_facts()];
        mark_operator_negatives(task, &mut neg_used);
        mark_negatives(task, task.axioms().flat_map(|a| &a.body), &mut neg_used);
        mark_negatives(task, task.goal().iter(), &mut neg_used);
        let mut ops = RelaxedOps::default();
        ops.add_operators(task, cost_type, &neg_used);
        ops.add_axioms(task, task.axioms());
        Self::from_ops(task, ops, neg_used)
    }

    /// The relaxation of `task` with relaxed operators `ops`.
    fn from_ops(task: &'t Task, ops: RelaxedOps, neg_used: Vec<bool>) -> Self {
        let nprops = task.num_facts() * 2;
        let RelaxedOps {
            ops,
            pre,
            eff,
            free,
        } = ops;
        let mut r = Relaxed {
            task,
            ops,
            pre,
            eff,
            pre_of_start: Vec::new(),
            pre_of: Vec::new(),
            goal: Vec::new(),
            goal_count: vec![0; nprops],
            free,
            neg_used,
            cost: vec![u64::MAX; nprops],
            supporter: vec![u32::MAX; nprops],
            progress: Vec::new(),
            progress_start: Vec::new(),
            queue: BucketQueue::new(),
            done: Vec::new(),
        };
        r.goal = task.goal().iter().filter_map(|&l| prop(task, l)).collect();
        for &g in &r.goal {
            r.goal_count[g as usize] += 1;
        }
        // CSR of "precondition of".
        let mut counts = vec![0u32; nprops + 1];
        for &p in &r.pre {
            counts[p as usize + 1] += 1;
        }
        for i in 0..nprops {
            counts[i + 1] += counts[i];
        }
        let mut fill = counts.clone();
        let mut pre_of = vec![0u32; r.pre.len()];
        for (oi, o) in r.ops.iter().enumerate() {
            for &p in &r.pre[o.pre_start as usize..(o.pre_start + o.pre_len) as usize] {
                pre_of[fill[p as usize] as usize] = oi as u32;
                fill[p as usize] += 1;
            }
        }
        r.pre_of_start = counts;
        r.pre_of = pre_of;
        r.progress_start = r
            .ops
            .iter()
            .map(|o| Progress {
                acc: 0,
                unsat: o.pre_len,
            })
            .collect();
        r.progress = r.progress_start.clone();
        r
    }

    /// Preconditions of relaxed operator `i`.
    #[inline]
    pub fn pre_of_op(&self, i: u32) -> &[u32] {
        let o = &self.ops[i as usize];
        &self.pre[o.pre_start as usize..(o.pre_start + o.pre_len) as usize]
    }

    /// Effects of relaxed operator `i`.
    #[inline]
    pub fn eff_of_op(&self, i: u32) -> &[u32] {
        let o = &self.ops[i as usize];
        &self.eff[o.eff_start as usize..(o.eff_start + o.eff_len) as usize]
    }

    #[inline]
    fn reach(&mut self, p: u32, c: u64, sup: u32) {
        if c < self.cost[p as usize] {
            self.cost[p as usize] = c;
            self.supporter[p as usize] = sup;
            self.queue.push(c, p);
        }
    }

    /// Explores from `state`; returns the combined goal cost (`None`: unreachable).
    pub fn explore(&mut self, state: &[u64], combine: Combine) -> Option<u64> {
        self.cost.fill(u64::MAX);
        self.supporter.fill(u32::MAX);
        self.queue.clear();
        self.progress.copy_from_slice(&self.progress_start);
        let n = self.task.num_facts();
        for f in 0..n {
            let fact = FactId(f as u32);
            if State::contains_in(state, fact) {
                self.reach(2 * f as u32, 0, u32::MAX);
            } else if self.neg_used[f] {
                self.reach(2 * f as u32 + 1, 0, u32::MAX);
            }
        }
        for k in 0..self.free.len() {
            let oi = self.free[k];
            let c = self.ops[oi as usize].cost;
            for e in self.ops[oi as usize].eff_start
                ..self.ops[oi as usize].eff_start + self.ops[oi as usize].eff_len
            {
                let p = self.eff[e as usize];
                self.reach(p, c, oi);
            }
        }
        // A proposition's cost and supporter are final once popped, and whatever is
        // popped later costs at least as much: once every goal proposition is popped,
        // the goal's cost and its relaxed plan's supporters are settled. Stop there.
        let mut goals_left = self.goal.len();
        while let Some((c, p)) = self.queue.pop() {
            if c > self.cost[p as usize] {
                continue;
            }
            let need = self.goal_count[p as usize] as usize;
            if need > 0 {
                goals_left = goals_left.saturating_sub(need);
                if goals_left == 0 {
                    break;
                }
            }
            let (s, e) = (
                self.pre_of_start[p as usize],
                self.pre_of_start[p as usize + 1],
            );
            for k in s..e {
                let oi = self.pre_of[k as usize] as usize;
                let progress = &mut self.progress[oi];
                progress.acc = match combine {
                    Combine::Sum => capped_add(progress.acc, c),
                    Combine::Max => progress.acc.max(c),
                };
                progress.unsat -= 1;
                if progress.unsat == 0 {
                    let total = capped_add(progress.acc, self.ops[oi].cost);
                    let (es, ee) = (
                        self.ops[oi].eff_start,
                        self.ops[oi].eff_start + self.ops[oi].eff_len,
                    );
                    for j in es..ee {
                        let q = self.eff[j as usize];
                        self.reach(q, total, oi as u32);
                    }
                }
            }
        }
        let mut total = 0u64;
        for &g in &self.goal {
            let c = self.cost[g as usize];
            if c == u64::MAX {
                return None;
            }
            total = match combine {
                Combine::Sum => capped_add(total, c),
                Combine::Max => total.max(c),
            };
        }
        Some(total)
    }

    /// After an exploration: marks the relaxed plan of best supporters from the goal.
    /// Fills `in_plan` (indexed by ground operator) and `plan` (the plan's ground
    /// operators, each once) and returns the plan's cost. `starts` gets the plan's
    /// first steps, each once: the ground operators of the relaxed plan's relaxed
    /// operators whose every precondition (effect condition included) holds in the
    /// explored state, as Fast Downward marks preferred operators. With conditional
    /// effects an applicable operator is a first step only where the effect the plan
    /// uses fires.
    pub fn relaxed_plan(
        &mut self,
        in_plan: &mut Vec<bool>,
        plan: &mut Vec<u32>,
        starts: &mut Vec<u32>,
    ) -> u64 {
        in_plan.clear();
        in_plan.resize(self.task.operators().len(), false);
        plan.clear();
        starts.clear();
        let mut done = std::mem::take(&mut self.done);
        done.clear();
        done.resize(self.cost.len(), false);
        let mut stack: Vec<u32> = self.goal.clone();
        let mut cost = 0u64;
        while let Some(p) = stack.pop() {
            if done[p as usize] {
                continue;
            }
            done[p as usize] = true;
            let sup = self.supporter[p as usize];
            if sup == u32::MAX {
                continue;
            }
            let o = &self.ops[sup as usize];
            if o.op == AXIOM {
                stack.extend_from_slice(self.pre_of_op(sup));
                continue;
            }
            if !in_plan[o.op as usize] {
                in_plan[o.op as usize] = true;
                plan.push(o.op);
                cost = capped_add(cost, o.cost);
            }
            let pre = self.pre_of_op(sup);
            if pre.iter().all(|&q| self.supporter[q as usize] == u32::MAX)
                && !starts.contains(&o.op)
            {
                starts.push(o.op);
            }
            stack.extend_from_slice(pre);
        }
        self.done = done;
        cost
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::task::OpId;

    /// Ten parcels to get at n0 (each one step) and a road n0 -> n1 -> n2 -> n3 that no
    /// goal needs. Ten goal facts: more than a few, all settled at cost 1.
    fn errands() -> Task {
        let parcels: Vec<String> = (0..10).map(|i| format!("p{i}")).collect();
        crate::task::ground_texts(
            "(define (domain errands) (:requirements :strips)
              (:predicates (at ?x) (link ?x ?y) (parcel ?p) (got ?p))
              (:action move :parameters (?a ?b) :precondition (and (at ?a) (link ?a ?b))
                 :effect (and (at ?b) (not (at ?a))))
              (:action get :parameters (?p) :precondition (and (at n0) (parcel ?p))
                 :effect (got ?p)))",
            &format!(
                "(define (problem p) (:domain errands) (:objects n0 n1 n2 n3 {})
                  (:init (at n0) (link n0 n1) (link n1 n2) (link n2 n3) {})
                  (:goal (and {})))",
                parcels.join(" "),
                parcels
                    .iter()
                    .map(|p| format!("(parcel {p})"))
                    .collect::<String>(),
                parcels
                    .iter()
                    .map(|p| format!("(got {p})"))
                    .collect::<String>(),
            ),
        )
    }

    #[test]
    fn the_exploration_stops_once_every_goal_is_settled() {
        let task = errands();
        let mut relaxed = Relaxed::new(&task, CostType::Normal);
        let s0 = task.initial_state().words().to_vec();
        assert_eq!(relaxed.explore(&s0, Combine::Sum), Some(10));
        assert_eq!(relaxed.explore(&s0, Combine::Max), Some(1));
        // The relaxed plan is the ten gets, each a first step.
        let (mut in_plan, mut plan, mut starts) = (Vec::new(), Vec::new(), Vec::new());
        relaxed.explore(&s0, Combine::Sum);
        assert_eq!(
            relaxed.relaxed_plan(&mut in_plan, &mut plan, &mut starts),
            10
        );
        let mut names: Vec<String> = plan.iter().map(|&o| task.op_name(OpId(o))).collect();
        names.sort();
        let mut want: Vec<String> = (0..10).map(|i| format!("(get p{i})")).collect();
        want.sort();
        assert_eq!(names, want);
        assert_eq!(starts.len(), 10);
        // n3 is three moves away, costlier than every goal: never reached.
        let far = task.fact_of("at", &["n3"]).unwrap();
        assert_eq!(relaxed.cost[2 * far.0 as usize], u64::MAX);
    }

    fn assert_same(a: &Relaxed, b: &Relaxed, what: &str) {
        assert_eq!(a.ops, b.ops, "{what}: ops");
        assert_eq!(a.pre, b.pre, "{what}: pre");
        assert_eq!(a.eff, b.eff, "{what}: eff");
        assert_eq!(a.pre_of_start, b.pre_of_start, "{what}: pre_of_start");
        assert_eq!(a.pre_of, b.pre_of, "{what}: pre_of");
        assert_eq!(a.goal, b.goal, "{what}: goal");
        assert_eq!(a.goal_count, b.goal_count, "{what}: goal_count");
        assert_eq!(a.free, b.free, "{what}: free");
        assert_eq!(a.neg_used, b.neg_used, "{what}: neg_used");
    }

    /// Views of one grounding share its relaxed operators, and each gets what building
    /// it alone gives: with goals over positive literals, over a negative literal the
    /// operators use too, over one only the goal uses (an operator deletes it: built
    /// again), with disjunctive goals whose helper axioms the view adds, under every
    /// cost type, whichever view comes first.
    #[test]
    fn views_share_the_relaxed_operators_and_get_what_they_would_alone() {
        let domain = "(define (domain lamps) (:requirements :adl :derived-predicates)
          (:predicates (at ?r) (link ?a ?b) (lit ?l) (in ?l ?r) (broken ?l) (dark ?r)
             (seen ?r))
          (:derived (dark ?r) (forall (?l) (or (not (in ?l ?r)) (not (lit ?l)))))
          (:action go :parameters (?a ?b) :precondition (and (at ?a) (link ?a ?b))
             :effect (and (at ?b) (not (at ?a)) (when (dark ?b) (seen ?b))))
          (:action switch :parameters (?l ?r)
             :precondition (and (at ?r) (in ?l ?r) (not (broken ?l)))
             :effect (and (when (lit ?l) (not (lit ?l))) (when (not (lit ?l)) (lit ?l))))
          (:action smash :parameters (?l ?r) :precondition (and (at ?r) (in ?l ?r))
             :effect (and (broken ?l) (not (lit ?l)))))";
        let problem = "(define (problem p) (:domain lamps) (:objects r1 r2 r3 l1 l2 l3)
          (:init (at r1) (link r1 r2) (link r2 r1) (link r2 r3) (link r3 r2)
             (in l1 r1) (in l2 r2) (in l3 r3) (lit l1))
          (:goal (lit l2)))";
        let goals = [
            "(and (lit l2) (lit l3))",
            "(not (lit l1))",
            "(and (seen r3) (not (at r1)))",
            "(or (broken l2) (and (lit l3) (not (lit l1))))",
            "(exists (?l) (and (broken ?l) (not (at r2))))",
        ];
        let goal_of = |text: &str| {
            crate::pddl::parse_problem(
                &format!("(define (problem q) (:domain lamps) (:objects) (:init) (:goal {text}))"),
                "q.pddl",
            )
            .unwrap()
            .goal
        };
        for cost_type in [CostType::Normal, CostType::One, CostType::PlusOne] {
            for first in 0..goals.len() {
                let task = crate::task::ground_texts(domain, problem);
                let mut order: Vec<usize> = (0..goals.len()).collect();
                order.rotate_left(first);
                for &g in &order {
                    let view = task.with_goal(&goal_of(goals[g])).unwrap();
                    let shared = Relaxed::new(&view, cost_type);
                    let alone = Relaxed::built_alone(&view, cost_type);
                    assert_same(&shared, &alone, goals[g]);
                    let s0 = view.initial_state().words().to_vec();
                    let (mut a, mut b) = (shared, alone);
                    assert_eq!(
                        a.explore(&s0, Combine::Sum),
                        b.explore(&s0, Combine::Sum),
                        "{}",
                        goals[g]
                    );
                    assert_eq!(a.cost, b.cost, "{}", goals[g]);
                    assert_eq!(a.supporter, b.supporter, "{}", goals[g]);
                }
                let own = Relaxed::new(&task, cost_type);
                let alone = Relaxed::built_alone(&task, cost_type);
                assert_same(&own, &alone, "the task's own goal");
            }
        }
    }
}
