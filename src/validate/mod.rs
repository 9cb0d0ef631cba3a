//! Plan validation on the lifted PDDL semantics, independent of any search code.
//!
//! Owns [`World`] (a domain and problem compiled for execution), [`State`] (a set of
//! ground atoms with interned ids, plus the fluents effects change), [`Validator`] and
//! its [`Report`], and the input [`Error`]s.
//!
//! The semantics executed, step by step:
//! - objects are the domain's constants and the problem's objects, typed by the type
//!   hierarchy (`either` included); `forall`/`exists` range over the objects of a type;
//! - preconditions and goals: atoms, `=`, `not`, `and`, `or`, `imply`, `exists`,
//!   `forall`; a failing step names the false part of its precondition, ground;
//! - effects: `forall` and `when` are evaluated in the state before the step, then the
//!   deletes are applied, then the adds (an atom deleted and added stays true);
//!   `increase`/`decrease` of fluents, reading static fluents (`(distance ?a ?b)`) from
//!   the problem's init;
//! - derived predicates (`:derived`, negation allowed when stratified) are recomputed
//!   after every step, by strata, to their least fixpoint;
//! - the cost of a valid plan is the metric's value in the final state; without a
//!   `:metric` each step costs 1 (the plan's length).
//!
//! A [`World`] is also the tool to chain plans: [`World::apply`] takes a state and a step
//! and gives the next state, [`World::compile_goal`] and [`World::holds`] check any
//! condition (existentials included) in a state, [`World::to_init`] turns a state back
//! into a problem's `:init`.
//!
//! ```
//! use roblm::pddl::{parse_domain, parse_plan, parse_problem};
//! use roblm::validate::{Report, Validator};
//!
//! let domain = parse_domain(
//!     "(define (domain switch) (:predicates (on ?x))
//!        (:action flip :parameters (?x) :precondition (not (on ?x)) :effect (on ?x)))",
//!     "switch.pddl",
//! )?;
//! let problem = parse_problem(
//!     "(define (problem p) (:domain switch) (:objects a b) (:init) (:goal (and (on a) (on b))))",
//!     "p.pddl",
//! )?;
//! let validator = Validator::new(&domain, &problem)?;
//!
//! let plan = parse_plan("(flip a)\n(flip b)\n", "plan")?;
//! assert_eq!(validator.validate(&plan).to_string(), "valid, cost 2");
//!
//! let plan = parse_plan("(flip a)\n(flip a)\n", "plan")?;
//! let report = validator.validate(&plan);
//! assert!(matches!(report, Report::Invalid { step: 2, .. }));
//! assert_eq!(report.to_string(), "invalid: step 2 (flip a): precondition (not (on a)) is false");
//!
//! // The same world applies steps one at a time and checks any goal.
//! let world = validator.world();
//! let next = world.apply(world.initial_state(), &plan.steps[0])?;
//! let goal = roblm::pddl::parse_problem(
//!     "(define (problem q) (:domain switch) (:objects a b) (:init) (:goal (exists (?x) (on ?x))))",
//!     "q.pddl",
//! )?
//! .goal;
//! assert!(world.check(&next, &goal)?);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod condition;
mod derived;
mod effect;
mod error;
mod report;
mod state;
mod world;

pub use error::{Error, ErrorKind, Part};

/// The most cases one condition, effect or derived rule may visit in one evaluation
/// (2^32, tens of seconds): quantifiers multiply their bodies by their bindings, and a
/// task whose quantifiers could exceed this is refused when compiled
/// ([`ErrorKind::TooLarge`]) instead of running for ever.
pub const MAX_CASES: u64 = 1 << 32;
pub use report::{format_cost, Report, StepFailure};
pub use state::{Fact, FunctionId, ObjectId, PredicateId, State};
pub use world::{Goal, GroundAction, World};

use crate::pddl::ast::{Domain, Plan, Problem};

/// Checks plans for one problem: a [`World`] with the problem's initial state and goal.
#[derive(Debug, Clone)]
pub struct Validator {
    world: World,
}

impl Validator {
    /// Compiles the domain and problem; fails on inconsistent input (an undeclared
    /// predicate, type or object, a wrong arity, unstratified derived predicates...).
    pub fn new(domain: &Domain, problem: &Problem) -> Result<Validator, Error> {
        Ok(Validator {
            world: World::new(domain, problem)?,
        })
    }

    /// Runs `plan` from the initial state and checks the problem's goal.
    pub fn validate(&self, plan: &Plan) -> Report {
        self.world
            .validate_from(self.world.initial_state(), plan, self.world.goal())
    }

    /// The compiled world, to apply steps or check conditions directly.
    pub fn world(&self) -> &World {
        &self.world
    }

    /// The compiled world, by value.
    pub fn into_world(self) -> World {
        self.world
    }
}

/// Validates `plan` for `problem` of `domain` in one call.
pub fn validate(domain: &Domain, problem: &Problem, plan: &Plan) -> Result<Report, Error> {
    Ok(Validator::new(domain, problem)?.validate(plan))
}

#[cfg(test)]
mod tests;
