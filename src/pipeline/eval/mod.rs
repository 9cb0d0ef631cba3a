//! Evaluation of the planner on ALFRED splits: the paper's metrics ([`metrics`]), the
//! per-sample outcomes and the report ([`report`]).

pub mod metrics;
pub mod report;

pub use metrics::{compare_plans, Accuracy, PlanMatch, Rate};
pub use report::{
    BaselineReport, BaselineRun, EvalReport, GroupReport, SampleOutcome, SubgoalReport,
};
