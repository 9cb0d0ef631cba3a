//! Evaluation of the planner on ALFRED splits: the paper's metrics ([`metrics`]), the
//! per-sample outcomes and the report ([`report`]), and the run over a split ([`run`]).

pub mod metrics;
#[cfg(feature = "plot")]
pub mod paper;
pub mod report;
pub mod run;

pub use metrics::{compare_plans, Accuracy, PlanMatch, Rate};
pub use report::{
    BaselineReport, BaselineRun, EvalReport, GroupReport, SampleOutcome, SubgoalReport,
};
pub use run::{choose_files, evaluate_split, evaluate_split_jobs, EvalOptions, Progress};
