//! `roblm graph2nl` end to end: the exact text on stdout, answers and errors with their
//! exit codes.

use crate::common;

use std::process::Command;

fn roblm(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_roblm"))
        .arg("graph2nl")
        .args(args)
        .output();
    match out {
        Ok(o) => (
            o.status.code().unwrap_or(-1),
            String::from_utf8_lossy(&o.stdout).into_owned(),
            String::from_utf8_lossy(&o.stderr).into_owned(),
        ),
        Err(e) => panic!("cannot run roblm: {e}"),
    }
}

fn bathroom() -> String {
    common::data("graph2nl/bathroom.json").display().to_string()
}

#[test]
fn paper_example_in_both_forms() {
    let scene = bathroom();
    let (code, out, err) = roblm(&[&scene, "--target", "SoapBar"]);
    assert_eq!((code, err.as_str()), (0, ""));
    assert_eq!(
        out,
        "[Bathroom=\n- closer below left sink near below back soapbar\n- close below back toilet closer below back soapbar]\n"
    );
    let (code, out, _) = roblm(&[&scene, "--target", "soapbar", "--condensed"]);
    assert_eq!(code, 0);
    assert_eq!(
        out,
        "[Bathroom=\n- fnk sink dnj soapbar\n- enj toilet fnj soapbar]\n"
    );
}

#[test]
fn goal_sentences_find_the_target_or_say_it_is_absent() {
    let scene = bathroom();
    let (code, out, _) = roblm(&[
        &scene,
        "--goal",
        "Put the bar of soap on the toilet.",
        "--condensed",
    ]);
    assert_eq!(code, 0);
    assert_eq!(
        out,
        "[Bathroom=\n- fnk sink dnj soapbar\n- enj toilet fnj soapbar]\n"
    );
    let (code, out, _) = roblm(&[&scene, "--goal", "Put the keys on the sofa"]);
    assert_eq!((code, out.as_str()), (1, "no keys in this scene\n"));
    let (code, out, _) = roblm(&[&scene, "--target", "Sofa"]);
    assert_eq!((code, out.as_str()), (1, "no sofa in this scene\n"));
}

#[test]
fn options_and_other_contexts() {
    let scene = bathroom();
    let (_, out, _) = roblm(&[&scene, "--target", "SoapBar", "--no-knowledge"]);
    assert_eq!(out, "[Bathroom=\n- near below back soapbar]\n");
    // The soap is there but two edges away: an empty context is no answer.
    let (code, out, _) = roblm(&[&scene, "--target", "SoapBar", "--depth", "1"]);
    assert_eq!(
        (code, out.as_str()),
        (
            1,
            "no path of at most 1 edge from the agent to a soapbar (try a larger --depth)\n"
        )
    );
    let (_, out, _) = roblm(&[&scene, "--context", "scene"]);
    assert_eq!(out, "[Bathroom=mirror, sink, soapbar, toilet]\n");
    let (_, out, _) = roblm(&[&scene, "--context", "full", "--condensed"]);
    assert_eq!(
        out,
        "[Bathroom=\n- fnk sink\n- fmk mirror\n- enj toilet\n- dnj soapbar]\n"
    );
}

#[test]
fn bad_input_is_exit_2_with_nothing_on_stdout() {
    let scene = bathroom();
    let (code, out, err) = roblm(&[&scene]);
    assert_eq!((code, out.as_str()), (2, ""));
    assert!(err.contains("--target TYPE or --goal TEXT"), "{err}");
    let (code, out, err) = roblm(&["/nonexistent.json", "--target", "Apple"]);
    assert_eq!((code, out.as_str()), (2, ""));
    assert!(err.starts_with("error: /nonexistent.json: "), "{err}");
    let broken = std::env::temp_dir().join("roblm_graph2nl_broken.json");
    let _ = std::fs::write(
        &broken,
        r#"{"room": "R", "agent": {"position": [0, 0, 0], "yaw": 0}, "nodes": [{"name": "a", "type": "Apple"}]}"#,
    );
    let (code, out, err) = roblm(&[&broken.display().to_string(), "--target", "Apple"]);
    assert_eq!((code, out.as_str()), (2, ""));
    assert!(err.contains("missing field `position`"), "{err}");
}

#[test]
fn alfred_pddl_problem() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let problem = shared.join("benchmarks/alfred/problem_0_0.pddl");
    let (code, out, err) = roblm(&[&problem.display().to_string(), "--context", "scene"]);
    assert_eq!((code, err.as_str()), (0, ""));
    assert_eq!(
        out,
        "[Kitchen=egg, fridge, garbagecan, microwave, mug, sink, stoveburner, tabletop, tomato]\n"
    );
    let (code, out, _) = roblm(&[
        &problem.display().to_string(),
        "--target",
        "Egg",
        "--condensed",
    ]);
    assert_eq!(code, 0);
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines[0], "[Kitchen=");
    assert!(
        lines.len() > 3
            && lines[1..]
                .iter()
                .all(|l| l.starts_with("- ") && l.contains(" egg"))
    );
}

#[test]
fn alfred_trajectory_with_layouts() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let traj = shared.join(
        "alfred/json_2.1.0/valid_seen/look_at_obj_in_light-AlarmClock-None-DeskLamp-323/trial_T20190909_044715_250790/traj_data.json",
    );
    let layouts = shared.join("alfred/layouts");
    let traj = traj.display().to_string();
    let layouts = layouts.display().to_string();
    let (code, out, err) = roblm(&[&traj, "--layouts", &layouts, "--context", "scene"]);
    assert_eq!((code, err.as_str()), (0, ""), "{out}");
    assert!(
        out.starts_with("[Bedroom=") && out.contains("alarmclock"),
        "{out}"
    );
    let (code, out, _) = roblm(&[
        &traj,
        "--layouts",
        &layouts,
        "--goal",
        "look at the alarm clock under the lamp",
    ]);
    assert_eq!(code, 0, "{out}");
    assert!(
        out.lines()
            .skip(1)
            .all(|l| l.starts_with("- ") && l.contains("alarmclock")),
        "{out}"
    );
    let knowledge_lines = out.lines().count();
    // With placement, one line per clock: where each is.
    let (code, placed, _) = roblm(&[
        &traj,
        "--layouts",
        &layouts,
        "--target",
        "alarmclock",
        "--placement",
        "--condensed",
    ]);
    assert_eq!(code, 0, "{placed}");
    // A frame line and one line per path: 12 paths with knowledge alone, 3 with placement.
    assert_eq!(knowledge_lines, 13, "{out}");
    assert_eq!(placed.lines().count(), 4, "{placed}");
    assert_eq!(placed.lines().nth(1), Some("- dnl dresser emi alarmclock"));
    let (code, out, err) = roblm(&[&traj, "--target", "AlarmClock"]);
    assert_eq!((code, out.as_str()), (2, ""));
    assert!(err.contains("--layouts"), "{err}");
}

#[test]
fn placement_hangs_an_object_from_its_parent_alone() {
    let dir = std::env::temp_dir().join(format!("roblm-placement-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string(bathroom()).unwrap().replace(
        r#""position": [0.33, 0.12, -1.95]}"#,
        r#""position": [0.33, 0.12, -1.95], "parent": "toilet_1"}"#,
    );
    let scene = dir.join("bathroom.json");
    std::fs::write(&scene, &text).unwrap();
    let scene = scene.display().to_string();
    let (code, out, err) = roblm(&[&scene, "--target", "soapbar", "--condensed", "--placement"]);
    assert_eq!((code, err.as_str()), (0, ""));
    assert_eq!(out, "[Bathroom=\n- enj toilet fnj soapbar]\n");
    // Soap cannot be sliced: --tools adds no knives.
    let (code, tools, _) = roblm(&[
        &scene,
        "--target",
        "soapbar",
        "--condensed",
        "--placement",
        "--tools",
    ]);
    assert_eq!((code, tools), (0, out));
    // Without --placement the parent is not used.
    let (code, out, _) = roblm(&[&scene, "--target", "soapbar", "--condensed"]);
    assert_eq!(code, 0);
    assert_eq!(
        out,
        "[Bathroom=\n- fnk sink dnj soapbar\n- enj toilet fnj soapbar]\n"
    );
    let bad = dir.join("bad.json");
    std::fs::write(&bad, text.replace("\"toilet_1\"}", "\"bathtub_1\"}")).unwrap();
    let (code, out, err) = roblm(&[&bad.display().to_string(), "--target", "soapbar"]);
    assert_eq!((code, out.as_str()), (2, ""));
    assert!(
        err.contains("nodes[2].parent: `bathtub_1` is not the name of a node"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
