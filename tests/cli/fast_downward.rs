//! `roblm solve --solver fast-downward`: the same output, JSON and exit codes as the
//! native solver, with Fast Downward doing the search.

use crate::common;
use crate::fast_downward_support;

use std::path::Path;
use std::process::{Command, Output};

use fast_downward_support::fast_downward;

fn roblm(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_roblm"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("roblm runs")
}

fn data(name: &str) -> String {
    common::data(&format!("fast_downward/{name}"))
        .display()
        .to_string()
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

#[test]
fn solves_and_prints_the_plan_with_its_cost() {
    if fast_downward().is_none() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let plan_file = dir.path().join("plan.txt");
    let out = roblm(&[
        "solve",
        &data("nav_alfred_domain.pddl"),
        &data("nav_alfred_problem.pddl"),
        "--solver",
        "fast-downward",
        "--search",
        "astar(lmcut())",
        "--plan-file",
        plan_file.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    let text = stdout(&out);
    assert!(text.contains("(PickupObject agent1 l3 Apple)"), "{text}");
    assert!(text.trim_end().ends_with("; cost = 7"), "{text}");
    assert_eq!(std::fs::read_to_string(&plan_file).unwrap(), text);
    // The written plan passes `roblm validate` with the same cost.
    let check = roblm(&[
        "validate",
        &data("nav_alfred_domain.pddl"),
        &data("nav_alfred_problem.pddl"),
        plan_file.to_str().unwrap(),
    ]);
    assert_eq!(check.status.code(), Some(0), "{check:?}");
    assert!(stdout(&check).contains("valid, cost 7"), "{check:?}");
}

#[test]
fn json_has_the_native_fields() {
    if fast_downward().is_none() {
        return;
    }
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let blocks = shared.join("benchmarks/ipc/blocks");
    let path = |p: &Path| p.display().to_string();
    let out = roblm(&[
        "solve",
        &path(&blocks.join("domain.pddl")),
        &path(&blocks.join("probBLOCKS-4-1.pddl")),
        "--solver",
        "fast-downward",
        "--json",
    ]);
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    let v: serde_json::Value = serde_json::from_str(&stdout(&out)).unwrap();
    assert_eq!(v["solved"], true);
    assert_eq!(v["outcome"], "solved");
    assert!(v["plan"].as_array().is_some_and(|p| !p.is_empty()));
    assert!(v["cost"].as_u64().is_some_and(|c| c >= 10));
    for field in ["expanded", "generated", "facts", "ground_actions"] {
        assert!(v[field].as_u64().is_some_and(|n| n > 0), "{field}: {v}");
    }
    for t in ["parse", "ground", "search", "total"] {
        assert!(v["time_s"][t].as_f64().is_some(), "time_s.{t}: {v}");
    }
}

#[test]
fn exit_codes_match_the_native_contract() {
    if fast_downward().is_none() {
        return;
    }
    let solve = |problem: &str, extra: &[&str]| {
        let mut args = vec![
            "solve".to_string(),
            data("switch_domain.pddl"),
            data(problem),
            "--solver".into(),
            "fast-downward".into(),
        ];
        args.extend(extra.iter().map(|s| s.to_string()));
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        roblm(&args)
    };
    let unsolvable = solve("switch_both.pddl", &["--json"]);
    assert_eq!(unsolvable.status.code(), Some(10), "{unsolvable:?}");
    let v: serde_json::Value = serde_json::from_str(&stdout(&unsolvable)).unwrap();
    assert_eq!(v["outcome"], "unsolvable");
    assert_eq!(v["solved"], false);
    let incomplete = solve("switch_both.pddl", &["--search", "ehc(goalcount())"]);
    assert_eq!(incomplete.status.code(), Some(11), "{incomplete:?}");
    let failed = solve(
        "switch_both.pddl",
        &["--search", "astar(no_such_heuristic())"],
    );
    // A search string only Fast Downward rejects is still bad input.
    assert_eq!(failed.status.code(), Some(2), "{failed:?}");
    let stderr = String::from_utf8_lossy(&failed.stderr);
    assert!(stderr.contains("exit code 33"), "{stderr}");
}

#[test]
fn time_limit_exits_with_budget_code() {
    if fast_downward().is_none() {
        return;
    }
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let gripper = shared.join("benchmarks/ipc/gripper");
    let out = roblm(&[
        "solve",
        gripper.join("domain.pddl").to_str().unwrap(),
        gripper.join("prob08.pddl").to_str().unwrap(),
        "--solver",
        "fast-downward",
        "--search",
        "astar(blind())",
        "--time-limit",
        "1",
        "--json",
    ]);
    assert_eq!(out.status.code(), Some(12), "{out:?}");
    let v: serde_json::Value = serde_json::from_str(&stdout(&out)).unwrap();
    assert_eq!(v["outcome"], "time-limit");
}
