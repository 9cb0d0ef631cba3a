//! [`World`]: a domain and problem compiled for execution, and the step semantics.
//!
//! Names are interned once (objects, predicates, functions); conditions and effects are
//! compiled to slot-based forms with the objects of each quantified type listed, so
//! applying a step does no name look-ups beyond grounding the step itself.
//!
//! Split by stage: [`compile`] turns the syntax tree into the slot-based forms,
//! [`run`] grounds steps and applies them (the step semantics, plan runs, the
//! metric), [`names`] turns ids back into names and PDDL; this file holds the types and
//! the condition queries.

mod compile;
mod names;
mod run;

use std::collections::HashMap;

use super::condition::{Cond, QVar, Symbols};
use super::derived::Axioms;
use super::effect::{Eff, Expr};
use super::error::{Error, Part};
use super::state::{Fact, ObjectId, State};
use crate::pddl::ast::{Condition, InitElement, MetricDirection, Name};

/// A condition compiled against a [`World`], with no free variables (quantifiers are
/// fine). Made by [`World::compile_goal`]; the problem's own goal is [`World::goal`].
#[derive(Debug, Clone)]
pub struct Goal {
    cond: Cond,
    slots: usize,
}

/// A plan step resolved against a [`World`]: the action schema and its argument objects.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct GroundAction {
    action: usize,
    args: Vec<u32>,
}

impl GroundAction {
    /// The argument objects, in parameter order.
    pub fn args(&self) -> impl ExactSizeIterator<Item = ObjectId> + '_ {
        self.args.iter().map(|&a| ObjectId(a))
    }
}

#[derive(Debug, Clone)]
struct Schema {
    name: Name,
    params: Vec<QVar>,
    precondition: Cond,
    effect: Eff,
    slots: usize,
}

/// A domain and a problem compiled for executing plans on the lifted semantics.
///
/// The objects are the domain's constants and the problem's objects together, so a
/// domain may name constants that only its problems declare. Fluents that no effect
/// changes (such as `(distance ?a ?b)`) are read from the problem's init; 0-ary
/// functions without an initial value (such as an undeclared `(total-cost)` start)
/// read 0. A `World` is immutable; [`State`]s are values passed through it.
#[derive(Debug, Clone)]
pub struct World {
    pub(crate) syms: Symbols,
    object_index: HashMap<String, u32>,
    types: Vec<Name>,
    type_index: HashMap<String, u32>,
    /// Direct supertypes of each type.
    type_parents: Vec<Vec<u32>>,
    /// Objects of each type (with subtypes), sorted.
    type_members: Vec<Vec<u32>>,
    predicate_index: HashMap<String, u32>,
    predicate_arity: Vec<usize>,
    derived: Vec<bool>,
    function_index: HashMap<String, u32>,
    function_arity: Vec<usize>,
    /// Whether some effect changes the function (its values then live in the state).
    dynamic: Vec<bool>,
    static_fluents: HashMap<Fact, f64>,
    actions: Vec<Schema>,
    action_index: HashMap<String, usize>,
    axioms: Axioms,
    init: State,
    goal: Goal,
    metric: Option<(MetricDirection, Expr)>,
}

impl World {
    /// The initial state of the problem.
    pub fn initial_state(&self) -> &State {
        &self.init
    }

    /// The problem's goal.
    pub fn goal(&self) -> &Goal {
        &self.goal
    }

    /// Builds a state from init elements (atoms and values of the fluents effects change),
    /// over this world's objects; derived atoms are computed. Values of static fluents
    /// (such as distances) stay those of the problem.
    pub fn state_from_init(&self, init: &[InitElement]) -> Result<State, Error> {
        self.state_from_init_part(init, Part::Query)
    }

    /// Compiles a goal condition over this world's objects, such as a subgoal. It must
    /// have no free variables; `exists`/`forall` range over the typed objects.
    pub fn compile_goal(&self, condition: &Condition) -> Result<Goal, Error> {
        self.compile_goal_part(condition, Part::Query)
    }

    /// Whether `goal` holds in `state`.
    pub fn holds(&self, state: &State, goal: &Goal) -> bool {
        let mut env = vec![0u32; goal.slots];
        goal.cond.holds(state, &mut env)
    }

    /// `None` when `goal` holds in `state`; otherwise the part of it that is false, as
    /// ground PDDL text (`(on a b)`, `(not (clear c))`, `(exists (?x - block) ...)`).
    pub fn unmet(&self, state: &State, goal: &Goal) -> Option<String> {
        let mut env = vec![0u32; goal.slots];
        goal.cond.explain(state, &mut env, 0, &self.syms)
    }

    /// Compiles `condition` and tells whether it holds in `state`.
    pub fn check(&self, state: &State, condition: &Condition) -> Result<bool, Error> {
        Ok(self.holds(state, &self.compile_goal(condition)?))
    }
}
