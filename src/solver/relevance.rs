//! Relevance pruning: a small problem for a solver that grounds every problem itself.
//!
//! An external solver such as Fast Downward translates and grounds each problem it is
//! given from scratch, so a subgoal problem that carries a whole scene (every object,
//! location and distance) costs seconds even when its plan is one action. [`prune`]
//! keeps the objects a relaxed plan from the problem's initial state to its goal relies
//! on, and drops every other object with the facts and function values that name it:
//!
//! - the arguments of the relaxed plan's actions;
//! - the arguments of the facts those actions and the goal need, and of the facts true
//!   now that they need false (a receptacle left open before a move);
//! - every object a static fact ties to one of those (a receptacle's location, an
//!   object's type), one step out.
//!
//! The relaxed plan is the delete relaxation's cheapest support of the goal, so this is
//! a guess at what matters, not a proof: dropping an object also weakens the universally
//! quantified conditions that ranged over it. Callers solve the pruned problem, check
//! its plan against the full problem, and solve the full problem when the pruned one has
//! no plan or its plan fails the check ([`crate::pipeline`] does both). Pruning never
//! changes which plans are returned as valid; it only changes how fast they are found.

use std::collections::HashSet;

use crate::pddl::ast::{Condition, InitElement, Name, NumericExpr, Term};
use crate::pddl::Problem;
use crate::search::heuristics::relaxed::{Combine, Relaxed};
use crate::search::heuristics::CostType;
use crate::task::{FactId, FactKind, Task};

/// A problem cut down to the objects that matter to its goal.
#[derive(Debug, Clone, PartialEq)]
pub struct PrunedProblem {
    /// The smaller problem: same domain, name, metric and goal meaning over fewer objects.
    pub problem: Problem,
    /// How many of the problem's objects it keeps.
    pub kept_objects: usize,
    /// How many objects the full problem declares.
    pub total_objects: usize,
}

/// `problem` cut down to the objects a relaxed plan of `task` relies on; `task` must be
/// a grounding of `problem` (same objects, initial state and goal), such as a world's
/// goal view. `None` when there is nothing to gain (every object matters), when the
/// relaxed goal is unreachable (the full problem has no plan either), or when the goal
/// or metric would lose its meaning (it becomes false, or the metric names a dropped
/// object).
pub fn prune(problem: &Problem, task: &Task) -> Option<PrunedProblem> {
    let mut kept = relaxed_plan_objects(task)?;
    let relaxed_kept = kept.clone();
    let statics: HashSet<&str> = task.static_predicates().map(Name::as_str).collect();
    let is_object: HashSet<&str> = problem.objects.iter().map(|o| o.name.as_str()).collect();
    for element in &problem.init {
        let atom = match element {
            InitElement::Atom(a) | InitElement::NotAtom(a) => a,
            InitElement::FunctionValue(..) => continue,
        };
        if !statics.contains(atom.predicate.as_str()) {
            continue;
        }
        let names = || atom.args.iter().map(|t| t.name().as_str());
        if names().any(|n| relaxed_kept.contains(n)) {
            kept.extend(
                names()
                    .filter(|n| is_object.contains(n))
                    .map(str::to_string),
            );
        }
    }

    let keeps = |n: &Name| !is_object.contains(n.as_str()) || kept.contains(n.as_str());
    let total_objects = problem.objects.len();
    let objects: Vec<_> = problem
        .objects
        .iter()
        .filter(|o| kept.contains(o.name.as_str()))
        .cloned()
        .collect();
    if objects.len() == total_objects {
        return None;
    }
    let all_kept = |args: &[Term]| args.iter().all(|t| keeps(t.name()));
    let init = problem
        .init
        .iter()
        .filter(|e| match e {
            InitElement::Atom(a) | InitElement::NotAtom(a) => all_kept(&a.args),
            InitElement::FunctionValue(f, _) => all_kept(&f.args),
        })
        .cloned()
        .collect();
    let goal = restrict(&problem.goal, &|n| keeps(n));
    if is_false(&goal) {
        return None;
    }
    if let Some(metric) = &problem.metric {
        if !numeric_names_kept(&metric.expr, &|n| keeps(n)) {
            return None;
        }
    }
    let kept_objects = objects.len();
    Some(PrunedProblem {
        problem: Problem {
            objects,
            init,
            goal,
            ..problem.clone()
        },
        kept_objects,
        total_objects,
    })
}

/// The (lower-case) names of the objects a relaxed plan from `task`'s initial state to
/// its goal relies on; `None` when the relaxed goal is unreachable.
fn relaxed_plan_objects(task: &Task) -> Option<HashSet<String>> {
    let mut relaxed = Relaxed::new(task, CostType::Normal);
    let init = task.initial_state();
    relaxed.explore(init.words(), Combine::Sum)?;
    let mut ids: HashSet<u32> = HashSet::new();
    let mut seen = vec![false; relaxed.cost.len()];
    let mut stack = relaxed.goal.clone();
    while let Some(p) = stack.pop() {
        let Some(slot) = seen.get_mut(p as usize) else {
            continue;
        };
        if *slot {
            continue;
        }
        *slot = true;
        let fact = FactId(p / 2);
        let positive = p % 2 == 0;
        // A positive fact names what it needs; a negative one only when it holds now
        // and must be made false (a fact false now stays false without its objects).
        if positive || init.contains(fact) {
            if let FactKind::Atom { args, .. } = &task.fact(fact).kind {
                ids.extend(args.iter().copied());
            }
        }
        let supporter = relaxed.supporter[p as usize];
        if supporter == u32::MAX {
            continue;
        }
        let op = relaxed.ops[supporter as usize].op;
        if op != crate::search::heuristics::relaxed::AXIOM {
            ids.extend(task.operators()[op as usize].args.iter().copied());
        }
        stack.extend_from_slice(relaxed.pre_of_op(supporter));
    }
    Some(
        ids.into_iter()
            .map(|i| task.object_name(i).as_str().to_string())
            .collect(),
    )
}

fn truth() -> Condition {
    Condition::And(Vec::new())
}

fn falsity() -> Condition {
    Condition::Or(Vec::new())
}

fn is_true(c: &Condition) -> bool {
    matches!(c, Condition::And(parts) if parts.is_empty())
}

fn is_false(c: &Condition) -> bool {
    matches!(c, Condition::Or(parts) if parts.is_empty())
}

/// `condition` over the kept objects only: an atom that names a dropped object is false
/// (the dropped object's facts are gone), an equality with one is true only between the
/// same constant; quantifiers range over what is kept.
fn restrict(condition: &Condition, keeps: &dyn Fn(&Name) -> bool) -> Condition {
    let dropped = |t: &Term| matches!(t, Term::Const(n) if !keeps(n));
    match condition {
        Condition::Atom(a) => {
            if a.args.iter().any(dropped) {
                falsity()
            } else {
                condition.clone()
            }
        }
        Condition::Equal(a, b, _) => {
            if dropped(a) || dropped(b) {
                match (a, b) {
                    (Term::Const(x), Term::Const(y)) if x == y => truth(),
                    _ => falsity(),
                }
            } else {
                condition.clone()
            }
        }
        Condition::Not(c) => negate(restrict(c, keeps)),
        Condition::And(parts) => restrict_all(parts, keeps, is_false, is_true, Condition::And),
        Condition::Or(parts) => restrict_all(parts, keeps, is_true, is_false, Condition::Or),
        Condition::Imply(a, b) => {
            let a = restrict(a, keeps);
            let b = restrict(b, keeps);
            if is_false(&a) || is_true(&b) {
                truth()
            } else if is_true(&a) {
                b
            } else if is_false(&b) {
                negate(a)
            } else {
                Condition::Imply(Box::new(a), Box::new(b))
            }
        }
        Condition::Exists(params, body) => {
            let body = restrict(body, keeps);
            if is_false(&body) {
                falsity()
            } else {
                Condition::Exists(params.clone(), Box::new(body))
            }
        }
        Condition::Forall(params, body) => {
            let body = restrict(body, keeps);
            if is_true(&body) {
                truth()
            } else {
                Condition::Forall(params.clone(), Box::new(body))
            }
        }
    }
}

fn negate(c: Condition) -> Condition {
    if is_true(&c) {
        falsity()
    } else if is_false(&c) {
        truth()
    } else {
        Condition::Not(Box::new(c))
    }
}

/// The parts of a conjunction or disjunction restricted: one that `absorbs` (false in a
/// conjunction) decides the whole, neutral ones (true in a conjunction) drop out, a
/// single remaining part stands alone, several are joined by `join`.
fn restrict_all(
    parts: &[Condition],
    keeps: &dyn Fn(&Name) -> bool,
    absorbs: fn(&Condition) -> bool,
    neutral: fn(&Condition) -> bool,
    join: fn(Vec<Condition>) -> Condition,
) -> Condition {
    let mut out = Vec::new();
    for p in parts {
        let p = restrict(p, keeps);
        if absorbs(&p) {
            return p;
        }
        if !neutral(&p) {
            out.push(p);
        }
    }
    if out.len() == 1 {
        out.remove(0)
    } else {
        join(out)
    }
}

fn numeric_names_kept(expr: &NumericExpr, keeps: &dyn Fn(&Name) -> bool) -> bool {
    match expr {
        NumericExpr::Function(f) => f.args.iter().all(|t| keeps(t.name())),
        NumericExpr::Number(_) => true,
        NumericExpr::Binary(_, a, b) => {
            numeric_names_kept(a, keeps) && numeric_names_kept(b, keeps)
        }
        NumericExpr::Negate(a) => numeric_names_kept(a, keeps),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pddl::{parse_domain, parse_problem, Domain};
    use crate::search::{Budget, Outcome, SearchConfig};
    use crate::solver::{NativeSolver, SymbolicSolver};
    use crate::validate::Validator;

    const DOMAIN: &str = "(define (domain rooms)
      (:requirements :typing :negative-preconditions)
      (:types room ball gripper door)
      (:predicates (at-robby ?r - room) (at ?b - ball ?r - room) (free ?g - gripper)
                   (carry ?b - ball ?g - gripper) (connected ?x - room ?y - room)
                   (open ?d - door) (door-of ?d - door ?r - room))
      (:action move :parameters (?from - room ?to - room)
        :precondition (and (at-robby ?from) (connected ?from ?to)
                           (forall (?d - door) (not (open ?d))))
        :effect (and (at-robby ?to) (not (at-robby ?from))))
      (:action close :parameters (?d - door ?r - room)
        :precondition (and (open ?d) (door-of ?d ?r) (at-robby ?r))
        :effect (not (open ?d)))
      (:action pick :parameters (?b - ball ?r - room ?g - gripper)
        :precondition (and (at ?b ?r) (at-robby ?r) (free ?g))
        :effect (and (carry ?b ?g) (not (at ?b ?r)) (not (free ?g))))
      (:action drop :parameters (?b - ball ?r - room ?g - gripper)
        :precondition (and (carry ?b ?g) (at-robby ?r))
        :effect (and (at ?b ?r) (free ?g) (not (carry ?b ?g)))))";

    /// Rooms a-b-c-d-e in a row; three balls in `a`, two in `e`; a door of `a` open or
    /// closed; two more doors, closed.
    fn problem(goal: &str, door_open: bool) -> Problem {
        let open = if door_open { "(open da)" } else { "" };
        let text = format!(
            "(define (problem p) (:domain rooms)
              (:objects a b c d e - room b1 b2 b3 b4 b5 - ball left right - gripper
                        da dd de - door)
              (:init (at-robby a) (free left) (free right)
                     (at b1 a) (at b2 a) (at b3 a) (at b4 e) (at b5 e)
                     (connected a b) (connected b a) (connected b c) (connected c b)
                     (connected c d) (connected d c) (connected d e) (connected e d)
                     (door-of da a) (door-of dd d) (door-of de e) {open})
              (:goal {goal}))"
        );
        parse_problem(&text, "p.pddl").expect("problem")
    }

    fn pruned(goal: &str, door_open: bool) -> (Domain, Problem, Option<PrunedProblem>) {
        let domain = parse_domain(DOMAIN, "d.pddl").expect("domain");
        let problem = problem(goal, door_open);
        let task = Task::ground(&domain, &problem).expect("grounds");
        let pruned = prune(&problem, &task);
        (domain, problem, pruned)
    }

    fn names(p: &Problem) -> Vec<String> {
        p.objects
            .iter()
            .map(|o| o.name.as_str().to_string())
            .collect()
    }

    /// Solves `small` natively and checks the plan on `full`.
    fn solved_in_full(domain: &Domain, small: &Problem, full: &Problem) -> bool {
        let solver = NativeSolver::new(SearchConfig::default());
        let report = solver
            .solve(domain, small, &Budget::unlimited())
            .expect("solves");
        let Outcome::Solved(plan) = report.outcome else {
            return false;
        };
        let verdict = Validator::new(domain, full)
            .expect("validator")
            .validate(&plan.to_plan());
        verdict.is_valid()
    }

    #[test]
    fn only_what_the_relaxed_plan_touches_is_kept() {
        let (domain, full, pruned) = pruned("(at b1 b)", false);
        let pruned = pruned.expect("something to drop");
        let kept = names(&pruned.problem);
        for needed in ["a", "b", "b1"] {
            assert!(
                kept.contains(&needed.to_string()),
                "{needed} kept: {kept:?}"
            );
        }
        for dropped in ["b2", "b3", "b4", "b5", "d", "e", "dd", "de"] {
            assert!(
                !kept.contains(&dropped.to_string()),
                "{dropped} dropped: {kept:?}"
            );
        }
        assert_eq!(pruned.total_objects, full.objects.len());
        assert_eq!(pruned.kept_objects, kept.len());
        // No fact or function value names a dropped object.
        for e in &pruned.problem.init {
            let InitElement::Atom(a) = e else { continue };
            for t in &a.args {
                assert!(kept.contains(&t.name().as_str().to_string()), "{a:?}");
            }
        }
        assert!(solved_in_full(&domain, &pruned.problem, &full));
    }

    #[test]
    fn a_fact_that_must_be_made_false_keeps_its_objects() {
        // The open door blocks every move: the relaxed plan closes it, so it is kept.
        let (domain, full, pruned) = pruned("(at b1 b)", true);
        let pruned = pruned.expect("something to drop");
        let kept = names(&pruned.problem);
        assert!(kept.contains(&"da".to_string()), "{kept:?}");
        assert!(solved_in_full(&domain, &pruned.problem, &full));
    }

    #[test]
    fn static_facts_pull_in_their_neighbours_one_step_out() {
        let (_, _, pruned) = pruned("(at b1 b)", false);
        let kept = names(&pruned.expect("pruned").problem);
        // `b` is on the relaxed plan; `connected b c` ties `c` to it; `d` is two steps out.
        assert!(kept.contains(&"c".to_string()), "{kept:?}");
        assert!(!kept.contains(&"d".to_string()), "{kept:?}");
    }

    #[test]
    fn goal_disjuncts_over_dropped_objects_are_dropped_with_them() {
        let (domain, full, pruned) = pruned("(or (at b1 b) (at b4 a))", false);
        let pruned = pruned.expect("pruned");
        let kept = names(&pruned.problem);
        assert!(!kept.contains(&"b4".to_string()), "{kept:?}");
        assert!(
            matches!(&pruned.problem.goal, Condition::Atom(a) if a.predicate.as_str() == "at"),
            "{:?}",
            pruned.problem.goal
        );
        assert!(solved_in_full(&domain, &pruned.problem, &full));
    }

    #[test]
    fn quantified_goals_range_over_what_is_kept() {
        let (domain, full, pruned) =
            pruned("(and (at b1 b) (forall (?d - door) (not (open ?d))))", true);
        let pruned = pruned.expect("pruned");
        assert!(matches!(&pruned.problem.goal, Condition::And(p) if p.len() == 2));
        assert!(solved_in_full(&domain, &pruned.problem, &full));
    }

    #[test]
    fn an_unreachable_goal_is_not_pruned() {
        // No action adds `connected`.
        let (_, _, pruned) = pruned("(connected a e)", false);
        assert!(pruned.is_none());
    }

    #[test]
    fn a_goal_over_most_objects_keeps_them() {
        let goal = "(and (at b1 e) (at b2 e) (at b3 e) (at b4 a) (at b5 a)
                         (open dd) (open de) (not (open da)))";
        let domain = parse_domain(DOMAIN, "d.pddl").expect("domain");
        let problem = problem(goal, false);
        let task = Task::ground(&domain, &problem).expect("grounds");
        // No action adds `open`: unreachable, nothing to prune.
        assert!(prune(&problem, &task).is_none());
        let goal = "(and (at b1 e) (at b2 e) (at b3 e) (at b4 a) (at b5 a))";
        let (domain, full, pruned) = pruned(goal, false);
        // Every ball and room is needed (and each room's door, tied to it by a static
        // fact), but not the second gripper: relaxed, one free gripper carries all.
        let pruned = pruned.expect("a gripper is dropped");
        let kept = names(&pruned.problem);
        assert_eq!(pruned.total_objects - pruned.kept_objects, 1, "{kept:?}");
        for ball in ["b1", "b2", "b3", "b4", "b5"] {
            assert!(kept.contains(&ball.to_string()), "{kept:?}");
        }
        assert!(solved_in_full(&domain, &pruned.problem, &full));
    }

    #[test]
    fn restriction_simplifies_around_dropped_objects() {
        let keeps = |n: &Name| n.as_str() != "x";
        let atom = |p: &str, a: &str| {
            Condition::Atom(crate::pddl::ast::Atom {
                predicate: Name::new(p),
                args: vec![Term::Const(Name::new(a))],
                span: Default::default(),
            })
        };
        let c = Condition::And(vec![
            atom("p", "y"),
            Condition::Not(Box::new(atom("p", "x"))),
            Condition::Or(vec![atom("q", "x"), atom("q", "y")]),
            Condition::Imply(Box::new(atom("r", "x")), Box::new(atom("r", "y"))),
        ]);
        assert_eq!(
            restrict(&c, &keeps),
            Condition::And(vec![atom("p", "y"), atom("q", "y")])
        );
        assert!(is_false(&restrict(&atom("p", "x"), &keeps)));
        let same = Condition::Equal(
            Term::Const(Name::new("x")),
            Term::Const(Name::new("X")),
            Default::default(),
        );
        assert!(is_true(&restrict(&same, &keeps)));
    }
}
