//! h^LM, the landmark-count heuristic of LAMA (Richter and Westphal 2010): the
//! landmarks of [`landmarks`](super::landmarks) still to be achieved on the path to a
//! state (its *future* landmarks), each counted at its cheapest achiever's cost (1 under
//! unit costs).
//!
//! The value depends on the path. A landmark is *past* once it held in some state on
//! the way here; it is future while it is not past, and also when it must be achieved
//! again: a goal that does not hold, a greedy-necessary predecessor that does not hold
//! of a landmark not yet past, a landmark reasonably ordered after one not yet past
//! (achieved too early, it will be destroyed), and a landmark that was future in the
//! parent and does not hold now. The search tells the heuristic which state it
//! evaluates and from which parent ([`Heuristic::set_path`]); both sets are stored per
//! state, and a state reached again by another path keeps only the landmarks both paths
//! made past and every landmark either made future (Fast Downward's status manager
//! progresses them the same way).
//!
//! Not admissible (a landmark's achiever can achieve others); safe (a dead end is only
//! reported when the goal is unreachable even relaxed from the initial state).
//! Preferred operators: the applicable achievers of landmarks not yet past whose
//! predecessors all hold, where the effect achieving the landmark fires (its condition
//! holds, for a conditional effect).

use super::landmarks::{holds, LandmarkGraph};
use super::{CostType, Heuristic};
use crate::task::{FactId, OpId, State, Task};

/// The landmark-count heuristic.
pub struct LmCount<'t> {
    task: &'t Task,
    /// `None` when the goal is unreachable even relaxed.
    graph: Option<LandmarkGraph>,
    words: usize,
    /// Past landmarks per state id, `words` each.
    past: Vec<u64>,
    /// Future landmarks per state id, `words` each.
    future: Vec<u64>,
    /// Which state ids have their sets.
    known: Vec<bool>,
    /// The state the next evaluation is of, and its parent.
    path: Option<(u32, Option<u32>)>,
    /// The landmarks that hold in the state evaluated.
    now: Vec<u64>,
    scratch: Vec<u64>,
    scratch_future: Vec<u64>,
}

impl<'t> LmCount<'t> {
    /// For `task`, landmarks weighted under `cost_type`.
    pub fn new(task: &'t Task, cost_type: CostType) -> Self {
        Self::new_within(task, cost_type, &|| false)
    }

    /// As [`new`](Self::new), giving up landmark generation when `stop` says so: the
    /// heuristic then counts no landmarks (0 everywhere, never a dead end), and the
    /// search that asked stops on its own budget check.
    pub fn new_within(task: &'t Task, cost_type: CostType, stop: &dyn Fn() -> bool) -> Self {
        let graph = match LandmarkGraph::new_within(task, cost_type, stop) {
            Ok(graph) => graph,
            Err(_) => {
                log::info!("landmark generation interrupted by the budget");
                Some(LandmarkGraph::default())
            }
        };
        let n = graph.as_ref().map_or(0, LandmarkGraph::len);
        if let Some(g) = &graph {
            let orderings: usize = g.before.iter().map(Vec::len).sum();
            let reasonable: usize = g.reasonable.iter().map(Vec::len).sum();
            log::debug!(
                "landmarks: {n}, {orderings} greedy-necessary and {reasonable} reasonable orderings"
            );
        }
        LmCount {
            task,
            graph,
            words: n.div_ceil(64).max(1),
            past: Vec::new(),
            future: Vec::new(),
            known: Vec::new(),
            path: None,
            now: Vec::new(),
            scratch: Vec::new(),
            scratch_future: Vec::new(),
        }
    }

    /// The landmarks found (for reports and tests).
    pub fn graph(&self) -> Option<&LandmarkGraph> {
        self.graph.as_ref()
    }

    /// The past and future sets of `state`, progressed from its parent's (or from the
    /// initial landmarks), merged with what an earlier path to it left, and stored.
    /// `self.now` must hold the landmarks true in `state`.
    fn status_of(&mut self, graph: &LandmarkGraph) -> (Vec<u64>, Vec<u64>) {
        let w = self.words;
        let n = graph.len();
        let mut past = std::mem::take(&mut self.scratch);
        let mut future = std::mem::take(&mut self.scratch_future);
        past.clear();
        past.resize(w, 0);
        future.clear();
        future.resize(w, 0);
        let (id, parent) = match self.path {
            Some((id, parent)) => (Some(id), parent),
            None => (None, None),
        };
        let now = &self.now;
        match parent.filter(|&p| self.known.get(p as usize).copied().unwrap_or(false)) {
            Some(p) => {
                let p = p as usize;
                for i in 0..w {
                    past[i] = self.past[p * w + i] | now[i];
                    future[i] = self.future[p * w + i] & !now[i];
                }
            }
            None => {
                for (l, &t) in graph.initially_true.iter().enumerate() {
                    if t {
                        set(&mut past, l);
                        if !graph.reasonable[l].is_empty() {
                            set(&mut future, l);
                        }
                    }
                }
                for i in 0..w {
                    past[i] |= now[i];
                }
            }
        }
        if let Some(id) = id {
            let i = id as usize;
            if self.known.len() <= i {
                self.known.resize(i + 1, false);
                self.past.resize((i + 1) * w, 0);
                self.future.resize((i + 1) * w, 0);
            }
            if self.known[i] {
                for k in 0..w {
                    past[k] &= self.past[i * w + k];
                    future[k] |= self.future[i * w + k];
                }
            }
        }
        for l in 0..n {
            if !bit(&past, l) {
                set(&mut future, l);
                for &b in &graph.before[l] {
                    if !bit(now, b as usize) {
                        set(&mut future, b as usize);
                    }
                }
            } else if graph.is_goal[l] && !bit(now, l) {
                set(&mut future, l);
            }
            if graph.reasonable[l].iter().any(|&a| !bit(&past, a as usize)) {
                set(&mut future, l);
            }
        }
        if let Some(id) = id {
            let i = id as usize;
            self.past[i * w..(i + 1) * w].copy_from_slice(&past);
            self.future[i * w..(i + 1) * w].copy_from_slice(&future);
            self.known[i] = true;
        }
        (past, future)
    }
}

#[inline]
fn set(bits: &mut [u64], l: usize) {
    bits[l / 64] |= 1 << (l % 64);
}

#[inline]
fn bit(bits: &[u64], l: usize) -> bool {
    bits[l / 64] >> (l % 64) & 1 == 1
}

impl Heuristic for LmCount<'_> {
    fn name(&self) -> &'static str {
        "lmcount"
    }

    fn set_path(&mut self, state: u32, parent: Option<u32>) {
        self.path = Some((state, parent));
    }

    fn evaluate(&mut self, state: &[u64], preferred: Option<&mut Vec<OpId>>) -> Option<u64> {
        let graph = self.graph.take()?;
        let mut now = std::mem::take(&mut self.now);
        now.clear();
        now.resize(self.words, 0);
        for (l, &p) in graph.props.iter().enumerate() {
            if holds(state, p) {
                set(&mut now, l);
            }
        }
        self.now = now;
        let (past, future) = self.status_of(&graph);
        self.path = None;
        let mut h = 0u64;
        for l in 0..graph.len() {
            if bit(&future, l) {
                h = h.saturating_add(graph.min_cost[l]);
            }
        }
        if let Some(out) = preferred {
            for l in 0..graph.len() {
                let ready =
                    !bit(&past, l) && graph.before[l].iter().all(|&b| bit(&self.now, b as usize));
                if ready {
                    for &o in &graph.achievers[l] {
                        if self.task.is_applicable(state, OpId(o))
                            && achieves_in(self.task, state, OpId(o), graph.props[l])
                        {
                            out.push(OpId(o));
                        }
                    }
                }
            }
        }
        self.scratch = past;
        self.scratch_future = future;
        self.graph = Some(graph);
        Some(h)
    }

    fn has_preferred(&self) -> bool {
        true
    }
}

/// Whether applying `op` in `state` makes proposition `p` (`2f`: fact `f` holds,
/// `2f + 1`: it does not) true: an unconditional effect, or a conditional one whose
/// condition holds in `state`.
fn achieves_in(task: &Task, state: &[u64], op: OpId, p: u32) -> bool {
    let o = task.operator(op);
    let fact = FactId(p / 2);
    let add = p % 2 == 0;
    let unconditional = if add {
        o.add.contains(&fact)
    } else {
        o.del.contains(&fact)
    };
    unconditional
        || o.cond.iter().any(|c| {
            c.fact == fact && c.add == add && c.cond.iter().all(|&l| State::holds_in(state, l))
        })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pddl::{parse_domain, parse_problem};

    #[test]
    fn reached_landmarks_stay_reached_along_the_path() {
        let d = parse_domain(
            "(define (domain line) (:requirements :strips)
              (:predicates (at ?p) (got))
              (:action move :parameters (?a ?b) :precondition (at ?a)
                 :effect (and (at ?b) (not (at ?a))))
              (:action get :parameters () :precondition (at b) :effect (got)))",
            "line.pddl",
        )
        .unwrap();
        let p = parse_problem(
            "(define (problem p) (:domain line) (:objects a b)
              (:init (at a)) (:goal (and (got) (at a))))",
            "p.pddl",
        )
        .unwrap();
        let task = Task::ground(&d, &p).unwrap();
        let mut h = LmCount::new(&task, CostType::One);
        // Landmarks: (at a), (at b), (got). Initially (at b) and (got) are unreached.
        let s0 = task.initial_state().words().to_vec();
        h.set_path(0, None);
        assert_eq!(h.evaluate(&s0, None), Some(2));
        // At b: (at b) reached; (got) unreached; (at a) is a goal no longer true.
        let op = |name: &str, args: &[&str]| {
            (0..task.operators().len() as u32)
                .map(OpId)
                .find(|&o| {
                    let step = task.plan_step(o);
                    step.action.as_str() == name
                        && step
                            .args
                            .iter()
                            .map(|a| a.as_str())
                            .eq(args.iter().copied())
                })
                .unwrap()
        };
        let mut s1 = vec![0; task.state_words()];
        task.successor(&s0, op("move", &["a", "b"]), &mut s1);
        h.set_path(1, Some(0));
        let mut pref = Vec::new();
        assert_eq!(h.evaluate(&s1, Some(&mut pref)), Some(2));
        assert_eq!(
            pref,
            [op("get", &[])],
            "get achieves the next landmark (got)"
        );
        // After get: only (at a) is needed again.
        let mut s2 = vec![0; task.state_words()];
        task.successor(&s1, pref[0], &mut s2);
        h.set_path(2, Some(1));
        assert_eq!(h.evaluate(&s2, None), Some(1));
        // Back at a with (got): every landmark reached, every goal holds.
        let mut s3 = vec![0; task.state_words()];
        task.successor(&s2, op("move", &["b", "a"]), &mut s3);
        h.set_path(3, Some(2));
        assert_eq!(h.evaluate(&s3, None), Some(0));
        // The same state reached again from a parent that never reached (at b): it keeps
        // only what both paths reached, so (at b) counts again.
        h.set_path(3, Some(0));
        assert_eq!(h.evaluate(&s3, None), Some(1));
    }

    #[test]
    fn a_landmark_reached_too_early_counts_again() {
        // (second) destroys (first): reached first, (first) must be achieved again.
        let (domain, problem) = super::super::landmarks::tests::DESTROYING;
        let d = parse_domain(domain, "d.pddl").unwrap();
        let p = parse_problem(problem, "p.pddl").unwrap();
        let task = Task::ground(&d, &p).unwrap();
        let op = |name: &str| {
            (0..task.operators().len() as u32)
                .map(OpId)
                .find(|&o| task.plan_step(o).action.as_str() == name)
                .unwrap()
        };
        let mut h = LmCount::new(&task, CostType::One);
        let s0 = task.initial_state().words().to_vec();
        h.set_path(0, None);
        assert_eq!(h.evaluate(&s0, None), Some(2));
        let mut early = vec![0; task.state_words()];
        task.successor(&s0, op("do-first"), &mut early);
        h.set_path(1, Some(0));
        assert_eq!(
            h.evaluate(&early, None),
            Some(2),
            "(first) before (second) counts again"
        );
        let mut right = vec![0; task.state_words()];
        task.successor(&s0, op("do-second"), &mut right);
        h.set_path(2, Some(0));
        assert_eq!(h.evaluate(&right, None), Some(1));
        let mut done = vec![0; task.state_words()];
        task.successor(&right, op("do-first"), &mut done);
        h.set_path(3, Some(2));
        assert_eq!(h.evaluate(&done, None), Some(0));
    }
}
