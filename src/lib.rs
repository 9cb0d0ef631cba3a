//! # roblm: grounded robot task planning
//!
//! A robot gets a request in natural language ("put a washed apple on the table") and a
//! scene. roblm plans it neuro-symbolically:
//!
//! 1. [`graph2nl`] turns the scene graph ([`scene`]) into text: distance, pitch and yaw
//!    between agent, receptacles and objects, as words or condensed symbols;
//! 2. a [`SubgoalProposer`] (the GPT-2 of `lm`, feature `lm`) reads the goal and that
//!    context and proposes subgoals such as `0.GotoLocation(countertop) 1.PickupObject(soap)`;
//! 3. each subgoal becomes a small PDDL problem ([`alfred`]) solved by a [`SymbolicSolver`]
//!    (the native search of [`search`], or Fast Downward), and the sub-plans are chained
//!    into one plan that [`validate`] checks ([`pipeline`]).
//!
//! The symbolic side ([`pddl`], [`validate`], [`task`], [`search`], [`solver`]) needs no
//! language model and no libtorch.
//!
//! A request planned in a kitchen written in code: two places, an apple on the counter,
//! the household domain the crate ships, the keyword proposer and the native solver.
//!
//! ```
//! use roblm::pipeline::rules::RuleProposer;
//! use roblm::{NativeSolver, PddlWorld, PlanRequest, Planner};
//!
//! let domain = roblm::alfred::domain()?;
//! let problem = roblm::pddl::parse_problem(
//!     "(define (problem kitchen) (:domain put_task)
//!        (:objects agent1 - agent counter table - location
//!                  countertop1 diningtable1 - receptacle apple1 - object
//!                  AppleType - otype CounterTopType DiningTableType - rtype)
//!        (:init (atLocation agent1 counter)
//!               (receptacleAtLocation countertop1 counter)
//!               (receptacleAtLocation diningtable1 table)
//!               (receptacleType countertop1 CounterTopType)
//!               (receptacleType diningtable1 DiningTableType)
//!               (objectType apple1 AppleType)
//!               (objectAtLocation apple1 counter) (inReceptacle apple1 countertop1)
//!               (= (distance counter table) 4) (= (distance table counter) 4)
//!               (= (distance counter counter) 0) (= (distance table table) 0)
//!               (= (totalCost) 0))
//!        (:goal (and)) (:metric minimize (totalCost)))",
//!     "kitchen.pddl",
//! )?;
//! let world = PddlWorld::new(domain, problem, None)?;
//! let planner = Planner::new(RuleProposer::new(), NativeSolver::default());
//! let report = planner.plan(&world, &PlanRequest::new("put the apple on the table"))?;
//! assert!(report.achieved());
//! let steps: Vec<String> = report.steps.iter().map(|s| s.to_string()).collect();
//! assert_eq!(steps, [
//!     "(PickupObjectInReceptacle1 agent1 counter apple1 countertop1)",
//!     "(GotoLocation agent1 counter table)",
//!     "(PutObjectInReceptacle1 agent1 table AppleType apple1 diningtable1)",
//! ]);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![deny(missing_docs)]

pub mod alfred;
pub mod budget;
pub mod cleanup;
pub mod error;
pub mod goal;
pub mod graph2nl;
pub mod household;
pub mod input;
#[cfg(feature = "lm")]
pub mod lm;
pub mod output;
pub mod pddl;
pub mod pipeline;
pub mod scene;
pub mod search;
pub mod solver;
pub mod subgoal;
pub mod task;
pub mod validate;

pub use error::{Error, Result};
pub use pipeline::{
    AlfredWorld, ContextMode, PddlWorld, PlanBudget, PlanReport, PlanRequest, Planner,
    PlannerOptions, World,
};
pub use solver::{FastDownward, NativeSolver, SymbolicSolver};
pub use subgoal::SubgoalProposer;
