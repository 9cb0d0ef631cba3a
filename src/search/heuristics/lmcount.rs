//! h^LM, the landmark-count heuristic of LAMA (Richter and Westphal 2010): the landmarks
//! of [`landmarks`](super::landmarks) not yet reached on the path to a state, plus
//! those reached but needed again, each counted at its cheapest achiever's cost (1
//! under unit costs).
//!
//! The value depends on the path: a landmark is reached once it held in some state on
//! the way here. The search tells the heuristic which state it evaluates and from which
//! parent ([`Heuristic::set_path`]); the reached set is stored per state, and a state
//! reached again by another path keeps only the landmarks both paths reached. A
//! reached landmark is needed again when it does not hold now and is a goal, or is
//! necessarily ordered before a landmark not yet reached.
//!
//! Not admissible (a landmark's achiever can achieve others); safe (a dead end is only
//! reported when the goal is unreachable even relaxed from the initial state).
//! Preferred operators: the applicable achievers of landmarks not yet reached whose
//! predecessors all hold.

use super::landmarks::{holds, LandmarkGraph};
use super::{CostType, Heuristic};
use crate::task::{OpId, Task};

/// The landmark-count heuristic.
pub struct LmCount<'t> {
    task: &'t Task,
    /// `None` when the goal is unreachable even relaxed.
    graph: Option<LandmarkGraph>,
    words: usize,
    /// Reached landmarks per state id, `words` each.
    reached: Vec<u64>,
    /// Which state ids have a reached set.
    known: Vec<bool>,
    /// The state the next evaluation is of, and its parent.
    path: Option<(u32, Option<u32>)>,
    needed: Vec<bool>,
    scratch: Vec<u64>,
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
        log::debug!("landmarks: {n}");
        LmCount {
            task,
            graph,
            words: n.div_ceil(64).max(1),
            reached: Vec::new(),
            known: Vec::new(),
            path: None,
            needed: vec![false; n],
            scratch: Vec::new(),
        }
    }

    /// The landmarks found (for reports and tests).
    pub fn graph(&self) -> Option<&LandmarkGraph> {
        self.graph.as_ref()
    }

    /// The reached set of `state`: its parent's (or the initial landmarks) plus what
    /// holds in it, intersected with what an earlier path to it reached.
    fn reached_of(&mut self, graph: &LandmarkGraph, state: &[u64]) -> Vec<u64> {
        let w = self.words;
        let mut bits = std::mem::take(&mut self.scratch);
        bits.clear();
        bits.resize(w, 0);
        let (id, parent) = match self.path {
            Some((id, parent)) => (Some(id), parent),
            None => (None, None),
        };
        match parent.filter(|&p| self.known.get(p as usize).copied().unwrap_or(false)) {
            Some(p) => bits.copy_from_slice(&self.reached[p as usize * w..(p as usize + 1) * w]),
            None => {
                for (l, &t) in graph.initially_true.iter().enumerate() {
                    if t {
                        bits[l / 64] |= 1 << (l % 64);
                    }
                }
            }
        }
        for (l, &p) in graph.props.iter().enumerate() {
            if holds(state, p) {
                bits[l / 64] |= 1 << (l % 64);
            }
        }
        if let Some(id) = id {
            let i = id as usize;
            if self.known.len() <= i {
                self.known.resize(i + 1, false);
                self.reached.resize((i + 1) * w, 0);
            }
            let stored = &mut self.reached[i * w..(i + 1) * w];
            if self.known[i] {
                for (s, b) in stored.iter_mut().zip(bits.iter_mut()) {
                    *s &= *b;
                    *b = *s;
                }
            } else {
                stored.copy_from_slice(&bits);
                self.known[i] = true;
            }
        }
        bits
    }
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
        let reached = self.reached_of(&graph, state);
        self.path = None;
        self.needed.fill(false);
        let mut h = 0u64;
        for l in 0..graph.len() {
            if !bit(&reached, l) {
                h = h.saturating_add(graph.min_cost[l]);
                for &b in &graph.before[l] {
                    let b = b as usize;
                    if bit(&reached, b) && !holds(state, graph.props[b]) {
                        self.needed[b] = true;
                    }
                }
            } else if graph.is_goal[l] && !holds(state, graph.props[l]) {
                self.needed[l] = true;
            }
        }
        for l in 0..graph.len() {
            if self.needed[l] {
                h = h.saturating_add(graph.min_cost[l]);
            }
        }
        if let Some(out) = preferred {
            for l in 0..graph.len() {
                let ready = !bit(&reached, l)
                    && graph.before[l]
                        .iter()
                        .all(|&b| holds(state, graph.props[b as usize]));
                if ready {
                    for &o in &graph.achievers[l] {
                        if self.task.is_applicable(state, OpId(o)) {
                            out.push(OpId(o));
                        }
                    }
                }
            }
        }
        self.scratch = reached;
        self.graph = Some(graph);
        Some(h)
    }

    fn has_preferred(&self) -> bool {
        true
    }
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
}
