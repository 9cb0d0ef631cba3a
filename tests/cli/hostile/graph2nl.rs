//! Cases 8 and 11: Graph2NL's path enumeration is bounded and never prints an empty
//! context as a success; scene parents that form a cycle of any length are refused.

use crate::hostile::support::{secs, Sandbox};

/// A knowledge table where a box holds boxes, and a bedroom with twelve boxes and a bed.
fn boxes(s: &Sandbox) {
    std::fs::write(
        s.path("boxes.csv"),
        "ObjectType,Actionable Properties,Material Properties,Default Compatible Receptacles\n\
         Box,\"Pickupable, Receptacle, Openable\",Mass,Box\nBed,Receptacle,,\n",
    )
    .unwrap();
    let nodes: Vec<String> = (0..12)
        .map(|i| {
            format!(
                r#"{{"name": "box_{i}", "type": "Box", "position": [{}, 0.5, {}]}}"#,
                i as f64 * 0.3,
                1.0 + i as f64 * 0.1
            )
        })
        .chain(std::iter::once(
            r#"{"name": "bed_1", "type": "Bed", "position": [2, 0.3, 2]}"#.to_string(),
        ))
        .collect();
    bedroom(s, "boxes.json", &nodes);
}

/// Writes a bedroom scene JSON with the agent at the origin and `nodes`.
fn bedroom(s: &Sandbox, file: &str, nodes: &[String]) {
    std::fs::write(
        s.path(file),
        format!(
            r#"{{"room": "Bedroom", "agent": {{"position": [0, 0.9, 0], "yaw": 0}}, "nodes": [{}]}}"#,
            nodes.join(", ")
        ),
    )
    .unwrap();
}

#[test]
fn case_08_boxes_holding_boxes_are_described_within_bounds() {
    let s = Sandbox::new();
    boxes(&s);
    for depth in ["2", "6", "7", "12"] {
        let run = s.run(
            &[
                "graph2nl",
                "boxes.json",
                "--knowledge",
                "boxes.csv",
                "--target",
                "Box",
                "--depth",
                depth,
            ],
            secs(60),
        );
        run.assert_code(0);
        assert!(run.wall < secs(20), "depth {depth}: {:?}", run.wall);
        // The boxes are there, so their context is not empty.
        assert!(
            run.stdout.starts_with("[Bedroom=\n- "),
            "depth {depth}: {}",
            &run.stdout[..40.min(run.stdout.len())]
        );
        let lines = run.stdout.lines().count();
        assert!(
            lines > 1 && lines <= roblm::graph2nl::describe::MAX_PATHS + 1,
            "{lines}"
        );
    }
    s.assert_clean(&["boxes.csv", "boxes.json"]);
}

#[test]
fn case_08_an_empty_context_is_not_printed_as_a_success() {
    let s = Sandbox::new();
    boxes(&s);
    let run = s.run(
        &[
            "graph2nl",
            "boxes.json",
            "--knowledge",
            "boxes.csv",
            "--target",
            "Bed",
            "--depth",
            "0",
        ],
        secs(30),
    );
    run.assert_code(1);
    assert_eq!(
        run.stdout,
        "no path of at most 0 edges from the agent to a bed (try a larger --depth)\n"
    );
    s.assert_clean(&["boxes.csv", "boxes.json"]);
}

fn cycle_scene(s: &Sandbox, n: usize) {
    let mut nodes =
        vec![r#"{"name": "bed_1", "type": "Bed", "position": [1, 0.3, 1]}"#.to_string()];
    nodes.extend((0..n).map(|i| {
        format!(
            r#"{{"name": "box_{i}", "type": "Box", "position": [0, 0.5, {}], "parent": "box_{}"}}"#,
            i as f64 * 0.01,
            (i + 1) % n
        )
    }));
    bedroom(s, "cycle.json", &nodes);
}

#[test]
fn case_11_scene_parent_cycles_of_any_length_are_refused() {
    for n in [2, 3, 1000] {
        let s = Sandbox::new();
        cycle_scene(&s, n);
        s.run(
            &["graph2nl", "cycle.json", "--target", "Box", "--placement"],
            secs(30),
        )
        .assert_code(2)
        .assert_stderr(&[
            "cycle.json: nodes[1].parent",
            &format!("the parents form a cycle of {n} nodes"),
        ]);
        s.assert_clean(&["cycle.json"]);
    }
}
