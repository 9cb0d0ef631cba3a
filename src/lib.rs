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
pub use solver::SymbolicSolver;
pub use subgoal::SubgoalProposer;
