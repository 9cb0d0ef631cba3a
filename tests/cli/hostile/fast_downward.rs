//! Cases 4, 6, 9 and 12 as Fast Downward meets them: the planner is killed with its
//! folder removed on every exit path (signals to roblm included), its plans are
//! validated before they are returned, its output and plan files are capped, and its
//! exit codes and signals read right. Most tests put a shell script in its place (see
//! `Sandbox::fake_planner`); the ones named `real_` run the real planner.

use std::time::Duration;

use crate::hostile::support::{real_fast_downward, secs, Run, Sandbox};

fn blocks(name: &str) -> String {
    crate::common::domain_file(&format!("blocksworld/{name}"))
        .display()
        .to_string()
}

/// Runs `solve --solver fast-downward` on blocksworld p01 with the fake planner `body`.
fn solve_with_fake(s: Sandbox, body: &str, extra: &[&str]) -> (Sandbox, Run) {
    let fake = s.fake_planner(body);
    let s = s.env("FAST_DOWNWARD", fake);
    let (d, p) = (blocks("domain.pddl"), blocks("p01.pddl"));
    let mut args = vec!["solve", &d, &p, "--solver", "fast-downward"];
    args.extend_from_slice(extra);
    let run = s.run(&args, secs(120));
    (s, run)
}

/// Waits until a process works in the sandbox's temporary folder (the planner).
fn wait_for_planner(s: &Sandbox) {
    for _ in 0..1000 {
        let started = std::fs::read_dir("/proc")
            .map(|d| {
                d.flatten().any(|e| {
                    std::fs::read_link(e.path().join("cwd"))
                        .is_ok_and(|cwd| cwd.starts_with(s.tmp.path()))
                })
            })
            .unwrap_or(false);
        if started {
            return;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    panic!("the planner never started");
}

fn interrupt_with(signal: i32) {
    let s = Sandbox::new();
    let fake = s.fake_planner("sleep 60 & wait");
    let s = s.env("FAST_DOWNWARD", fake);
    let (d, p) = (blocks("domain.pddl"), blocks("p01.pddl"));
    std::fs::write(s.path("old.plan"), "(stale)\n").unwrap();
    let run = s.run_with(
        &[
            "solve",
            &d,
            &p,
            "--solver",
            "fast-downward",
            "--plan-file",
            "old.plan",
        ],
        secs(60),
        |pid| {
            wait_for_planner(&s);
            // SAFETY: kill takes plain integers.
            unsafe { libc::kill(pid, signal) };
        },
    );
    assert_eq!(run.signal, Some(signal), "{run:#?}");
    assert!(run.wall < secs(30), "{run:#?}");
    // The planner's group is killed, its folder and the stale plan file are gone.
    s.assert_clean(&[]);
}

#[test]
fn case_04_sigint_kills_the_planner_and_removes_its_folder() {
    interrupt_with(libc::SIGINT);
}

#[test]
fn case_04_sigterm_kills_the_planner_and_removes_its_folder() {
    interrupt_with(libc::SIGTERM);
}

#[test]
fn case_04_sighup_kills_the_planner_and_removes_its_folder() {
    interrupt_with(libc::SIGHUP);
}

#[test]
fn case_04_real_planner_is_killed_by_an_interrupt() {
    let Some(fd) = real_fast_downward() else {
        return;
    };
    let Some(shared) = crate::common::shared_dir() else {
        return;
    };
    let s = Sandbox::new().env("FAST_DOWNWARD", fd);
    let g = shared.join("benchmarks/ipc/gripper");
    let (d, p) = (
        g.join("domain.pddl").display().to_string(),
        g.join("prob08.pddl").display().to_string(),
    );
    let args = [
        "solve",
        &d,
        &p,
        "--solver",
        "fast-downward",
        "--search",
        "astar(blind())",
    ];
    let run = s.run_with(&args, secs(120), |pid| {
        wait_for_planner(&s);
        std::thread::sleep(Duration::from_millis(500));
        // SAFETY: kill takes plain integers.
        unsafe { libc::kill(pid, libc::SIGINT) };
    });
    assert_eq!(run.signal, Some(libc::SIGINT), "{run:#?}");
    s.assert_clean(&[]);
}

#[test]
fn case_04_the_planner_gets_a_default_time_limit() {
    let args_file = tempfile::NamedTempFile::new().unwrap();
    let s = Sandbox::new().env("FAKE_ARGS", args_file.path().display().to_string());
    let (s, run) = solve_with_fake(s, "exit 11", &[]);
    run.assert_code(10);
    let args: Vec<String> = std::fs::read_to_string(args_file.path())
        .unwrap()
        .lines()
        .map(str::to_string)
        .collect();
    let at = args
        .iter()
        .position(|a| a == "--overall-time-limit")
        .expect("a time limit is passed");
    assert_eq!(args[at + 1], "1800s");
    s.assert_clean(&[]);
}

/// A plan file body for the fake planner: `lines`, then FD's closing cost line.
fn plan_file(lines: &[&str], cost: u32, to: &str) -> String {
    let mut body = String::new();
    for l in lines {
        body.push_str(&format!("echo '{l}' >> \"{to}\"\n"));
    }
    body.push_str(&format!("echo '; cost = {cost} (unit cost)' >> \"{to}\"\n"));
    body
}

#[test]
fn case_06_an_unknown_action_in_sas_plan_is_an_error_naming_the_step() {
    let body = plan_file(&["(fly c a)"], 1, "$plan");
    let (s, run) = solve_with_fake(Sandbox::new(), &body, &[]);
    run.assert_code(4)
        .assert_stderr(&["plan sas_plan is invalid: step 1", "fly"]);
    assert!(run.stdout.is_empty(), "{}", run.stdout);
    s.assert_clean(&[]);
}

#[test]
fn case_06_an_inapplicable_step_is_an_error_naming_the_step() {
    let body = plan_file(&["(unstack c a)", "(stack a b)"], 2, "$plan");
    let (s, run) = solve_with_fake(Sandbox::new(), &body, &[]);
    run.assert_code(4).assert_stderr(&[
        "sas_plan is invalid: step 2",
        "(stack a b)",
        "precondition",
    ]);
    s.assert_clean(&[]);
}

#[test]
fn case_06_a_plan_that_misses_the_goal_is_an_error() {
    let body = plan_file(&["(unstack c a)", "(putdown c)"], 2, "$plan");
    let (s, run) = solve_with_fake(Sandbox::new(), &body, &[]);
    run.assert_code(4)
        .assert_stderr(&["sas_plan is invalid: step 3", "goal not reached"]);
    s.assert_clean(&[]);
}

#[test]
fn case_06_the_cheapest_valid_plan_wins_not_the_cheapest_claim() {
    let valid = [
        "(unstack c a)",
        "(putdown c)",
        "(pickup b)",
        "(stack b c)",
        "(pickup a)",
        "(stack a b)",
    ];
    let body = plan_file(&["(pickup a)"], 1, "$plan.1") + &plan_file(&valid, 99, "$plan.2");
    let (s, run) = solve_with_fake(Sandbox::new(), &body, &[]);
    run.assert_code(0);
    assert_eq!(run.stdout, format!("{}\n; cost = 6\n", valid.join("\n")));
    s.assert_clean(&[]);
}

#[test]
fn case_09_a_huge_plan_file_is_refused_and_removed() {
    let (s, run) = solve_with_fake(Sandbox::new(), "truncate -s 200M \"$plan\"", &[]);
    run.assert_code(4)
        .assert_stderr(&["sas_plan", "larger than 64 MiB"]);
    assert!(
        run.grown_bytes() < 100 << 20,
        "{} MB",
        run.grown_bytes() >> 20
    );
    s.assert_clean(&[]);
}

#[test]
fn case_09_the_planners_output_is_streamed_not_held() {
    let body = format!(
        "head -c 300000000 /dev/zero | tr '\\0' 'x'\n{}",
        plan_file(
            &[
                "(unstack c a)",
                "(putdown c)",
                "(pickup b)",
                "(stack b c)",
                "(pickup a)",
                "(stack a b)"
            ],
            6,
            "$plan"
        )
    );
    let (s, run) = solve_with_fake(Sandbox::new(), &body, &[]);
    run.assert_code(0);
    assert!(
        run.grown_bytes() < 100 << 20,
        "{} MB held",
        run.grown_bytes() >> 20
    );
    s.assert_clean(&[]);
}

#[test]
fn case_12_the_planners_input_errors_exit_2_and_unsupported_3() {
    for (status, code) in [
        (31, 2),
        (33, 2),
        (36, 2),
        (34, 3),
        (37, 3),
        (32, 4),
        (35, 4),
    ] {
        let (s, run) = solve_with_fake(
            Sandbox::new(),
            &format!("echo 'something is wrong'\nexit {status}"),
            &[],
        );
        run.assert_code(code)
            .assert_stderr(&[&format!("exit code {status}"), "something is wrong"]);
        s.assert_clean(&[]);
    }
}

#[test]
fn case_12_a_planner_killed_by_a_signal_is_reported_with_that_signal() {
    for body in ["kill -SEGV $$", "exit 139", "exit 245"] {
        let (s, run) = solve_with_fake(Sandbox::new(), body, &[]);
        run.assert_code(4).assert_stderr(&["killed by signal 11"]);
        assert!(!run.stderr.contains("signal 117"), "{}", run.stderr);
        s.assert_clean(&[]);
    }
}
