//! `roblm validate DOMAIN PROBLEM PLAN`: exit 0 and `valid, cost N`; exit 1 and the
//! reason for an invalid plan; exit 2 and `error: FILE:LINE:COL: message` on bad input.

use crate::common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn validate(domain: &Path, problem: &Path, plan: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_roblm"))
        .arg("validate")
        .args([domain, problem, plan])
        .output()
        .expect("run roblm")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

fn blocks(file: &str) -> PathBuf {
    common::domain_file(&format!("blocksworld/{file}"))
}

#[test]
fn a_valid_plan_prints_its_cost() {
    let o = validate(
        &blocks("domain.pddl"),
        &blocks("p01.pddl"),
        &blocks("p01.plan"),
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert_eq!(text(&o.stdout), "valid, cost 6\n");
    let dir = common::domain_file("logistics-costs");
    let o = validate(
        &dir.join("domain.pddl"),
        &dir.join("p01.pddl"),
        &dir.join("p01.plan"),
    );
    assert_eq!(text(&o.stdout), "valid, cost 53\n");
}

#[test]
fn an_invalid_plan_exits_1_with_the_reason() {
    // p02's plan does not fit p01's blocks.
    let o = validate(
        &blocks("domain.pddl"),
        &blocks("p01.pddl"),
        &blocks("p02.plan"),
    );
    assert_eq!(o.status.code(), Some(1));
    assert_eq!(
        text(&o.stdout),
        "invalid: step 1 (unstack d c): unknown object `d`\n"
    );
    let o = validate(
        &blocks("domain.pddl"),
        &blocks("p02.pddl"),
        &blocks("p03.plan"),
    );
    assert_eq!(o.status.code(), Some(1));
    assert_eq!(
        text(&o.stdout),
        "invalid: step 1 (unstack e d): unknown object `e`\n"
    );
}

#[test]
fn bad_input_exits_2_with_file_line_col() {
    let plan = common::data("validate/unclosed.plan");
    let o = validate(&blocks("domain.pddl"), &blocks("p01.pddl"), &plan);
    assert_eq!(o.status.code(), Some(2));
    let err = text(&o.stderr);
    assert!(
        err.starts_with(&format!("error: {}:3:1: expected", plan.display())),
        "{err}"
    );
    assert_eq!(text(&o.stdout), "");

    let problem = common::data("validate/undeclared_predicate.pddl");
    let o = validate(&blocks("domain.pddl"), &problem, &blocks("p01.plan"));
    assert_eq!(o.status.code(), Some(2));
    let err = text(&o.stderr);
    assert!(
        err.starts_with(&format!("error: {}:6:", problem.display())) && err.contains("ontop"),
        "{err}"
    );

    let missing = common::data("validate/no-such.plan");
    let o = validate(&blocks("domain.pddl"), &blocks("p01.pddl"), &missing);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("no-such.plan"));
}

#[test]
fn missing_arguments_are_usage_errors() {
    let o = Command::new(env!("CARGO_BIN_EXE_roblm"))
        .args(["validate", "only-a-domain.pddl"])
        .output()
        .expect("run roblm");
    assert_eq!(o.status.code(), Some(2));
}
