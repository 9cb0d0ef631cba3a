//! `roblm solve`: plan output, JSON fields and exit codes.

use crate::common;

use std::process::Command;

fn roblm() -> Command {
    Command::new(env!("CARGO_BIN_EXE_roblm"))
}

#[test]
fn solve_prints_an_ipc_plan_and_its_cost() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let ipc = shared.join("benchmarks/ipc/blocks");
    let dir = std::env::temp_dir().join(format!("roblm-solve-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let plan_file = dir.join("plan.txt");
    let out = roblm()
        .arg("solve")
        .arg(ipc.join("domain.pddl"))
        .arg(ipc.join("probBLOCKS-4-1.pddl"))
        .args(["--search", "astar(lmcut())", "--plan-file"])
        .arg(&plan_file)
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8_lossy(&out.stdout);
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.last(), Some(&"; cost = 10"));
    assert!(lines[..lines.len() - 1]
        .iter()
        .all(|l| l.starts_with('(') && l.ends_with(')')));
    assert_eq!(
        std::fs::read_to_string(&plan_file).expect("plan file"),
        text
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn solve_json_has_the_documented_fields() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let alfred = shared.join("benchmarks/alfred");
    let out = roblm()
        .arg("solve")
        .arg(alfred.join("PutTask_domain.pddl"))
        .arg(alfred.join("problem_0_0.pddl"))
        .args(["--json", "--time-limit", "20"])
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON object");
    assert_eq!(v["solved"], true);
    assert_eq!(v["outcome"], "solved");
    assert!(v["plan"].as_array().is_some_and(|p| !p.is_empty()));
    assert!(v["cost"].as_u64().is_some());
    for k in ["expanded", "generated", "facts", "ground_actions"] {
        assert!(v[k].as_u64().is_some(), "{k}");
    }
    for k in ["parse", "ground", "search", "total"] {
        assert!(v["time_s"][k].as_f64().is_some(), "time_s.{k}");
    }
}

#[test]
fn solve_exit_codes_follow_the_contract() {
    let d = common::data("solver/unsolvable-domain.pddl");
    let p = common::data("solver/unsolvable-problem.pddl");
    let out = roblm()
        .arg("solve")
        .arg(&d)
        .arg(&p)
        .arg("--json")
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(10));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    assert_eq!(v["outcome"], "unsolvable");
    assert_eq!(v["solved"], false);

    // The default portfolio, named: its first stage's proof ends it, with or without a
    // time limit.
    for limit in [None, Some("30")] {
        let mut cmd = roblm();
        cmd.arg("solve")
            .arg(&d)
            .arg(&p)
            .args(["--search", "portfolio", "--json"]);
        if let Some(l) = limit {
            cmd.args(["--time-limit", l]);
        }
        let out = cmd.output().expect("runs");
        assert_eq!(out.status.code(), Some(10), "time limit {limit:?}");
    }

    let out = roblm()
        .arg("solve")
        .arg(&d)
        .arg("/nonexistent.pddl")
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(2));

    let out = roblm()
        .arg("solve")
        .arg(&d)
        .arg(&p)
        .args(["--search", "astar(unknown())"])
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("unknown heuristic"));
}

#[test]
fn solve_reports_budget_exhaustion() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let ipc = shared.join("benchmarks/ipc/gripper");
    let out = roblm()
        .arg("solve")
        .arg(ipc.join("domain.pddl"))
        .arg(ipc.join("prob08.pddl"))
        .args([
            "--search",
            "astar(blind())",
            "--time-limit",
            "0.3",
            "--json",
        ])
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(12));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    assert_eq!(v["outcome"], "time-limit");
}
