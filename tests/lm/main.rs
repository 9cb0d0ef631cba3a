//! The GPT-2 (feature `lm`): the model against Hugging Face `transformers`, training, and
//! the proposer it serves the planner through.

#[path = "../common/mod.rs"]
mod common;

mod proposer;
mod reference;
mod train;
