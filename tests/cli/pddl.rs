//! `roblm check`: the summary line and exit code 0 on good input, `error: FILE:LINE:COL:
//! message` on stderr and exit code 2 on bad input, 3 on a construct that is read but not
//! planned with.

use crate::common;

use std::path::Path;
use std::process::{Command, Output};

fn check(args: &[&Path]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_roblm"))
        .arg("check")
        .args(args)
        .output()
        .expect("run roblm")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn a_good_pair_prints_one_summary_line() {
    let d = common::data("pddl/features_domain.pddl");
    let p = common::data("pddl/features_problem.pddl");
    let o = check(&[&d, &p]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(
        stdout(&o),
        "ok: domain Features: 4 types, 6 predicates, 2 actions; problem features-1: 4 objects, 8 init facts\n"
    );
    assert_eq!(stderr(&o), "");
    let o = check(&[&d]);
    assert_eq!(
        stdout(&o),
        "ok: domain Features: 4 types, 6 predicates, 2 actions\n"
    );
}

#[test]
fn syntax_errors_exit_2_with_file_line_col() {
    let d = common::data("pddl/unbalanced_domain.pddl");
    let o = check(&[&d]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(stdout(&o), "");
    let err = stderr(&o);
    assert!(
        err.starts_with(&format!(
            "error: {}:6:5: expected `(`, found `:effect`\n",
            d.display()
        )),
        "{err}"
    );
}

#[test]
fn semantic_errors_exit_2_with_file_line_col() {
    let d = common::data("pddl/undeclared_predicate_domain.pddl");
    let o = check(&[&d]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        stderr(&o),
        format!("error: {}:3:51: undeclared predicate `q`\n", d.display())
    );
    // A problem error names the problem file.
    let good = common::data("pddl/features_domain.pddl");
    let o = check(&[&good, &d]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).starts_with(&format!(
            "error: {}:1:10: expected `problem`, found `domain`",
            d.display()
        )),
        "{}",
        stderr(&o)
    );
}

#[test]
fn unsupported_constructs_exit_3_with_file_line_col() {
    let d = common::data("pddl/numeric_condition_domain.pddl");
    let p = common::data("pddl/numeric_condition_problem.pddl");
    let expected = format!(
        "error: {}:9:46: numeric comparison `>=` is not supported: ",
        d.display()
    );
    let plan = std::env::temp_dir().join(format!("roblm-numeric-{}.plan", std::process::id()));
    std::fs::write(&plan, "(drive base crater)\n").unwrap();
    let runs = [
        check(&[&d]),
        check(&[&d, &p]),
        Command::new(env!("CARGO_BIN_EXE_roblm"))
            .arg("solve")
            .args([&d, &p])
            .output()
            .unwrap(),
        Command::new(env!("CARGO_BIN_EXE_roblm"))
            .arg("validate")
            .args([&d, &p, &plan])
            .output()
            .unwrap(),
    ];
    std::fs::remove_file(&plan).unwrap();
    for o in runs {
        assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
        assert_eq!(stdout(&o), "");
        assert!(stderr(&o).starts_with(&expected), "{}", stderr(&o));
    }
}

#[test]
fn missing_files_and_bad_usage_exit_2() {
    let o = check(&[Path::new("/nonexistent/domain.pddl")]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).starts_with("error: /nonexistent/domain.pddl: cannot read"));
    let o = check(&[]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn every_benchmark_task_is_accepted() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let ipc = shared.join("benchmarks/ipc");
    let tsv = std::fs::read_to_string(ipc.join("tasks.tsv")).unwrap();
    let mut pairs: Vec<(std::path::PathBuf, Option<std::path::PathBuf>)> = tsv
        .lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let cols: Vec<&str> = l.split('\t').collect();
            (ipc.join(cols[1]), Some(ipc.join(cols[2])))
        })
        .collect();
    assert_eq!(pairs.len(), 208);
    let alfred = shared.join("benchmarks/alfred");
    pairs.push((alfred.join("PutTaskExtended_domain.pddl"), None));
    pairs.push((
        alfred.join("PutTask_domain.pddl"),
        Some(alfred.join("problem_0_0.pddl")),
    ));
    for (d, p) in &pairs {
        let o = match p {
            Some(p) => check(&[d, p]),
            None => check(&[d]),
        };
        assert_eq!(o.status.code(), Some(0), "{}: {}", d.display(), stderr(&o));
        let out = stdout(&o);
        assert_eq!(out.lines().count(), 1, "{out}");
        assert!(out.starts_with("ok: domain "), "{out}");
        if p.is_some() {
            assert!(out.contains(" init facts"), "{out}");
        }
    }
}
