//! Scene JSON on arbitrary input: no panic and no hang in parsing, checking, building
//! the scene graph (with and without knowledge and placement), writing every context
//! and writing the scene as a household problem (which then compiles for validation);
//! a scene that parses reads back the same after writing.
#![no_main]

use libfuzzer_sys::fuzz_target;
use roblm::graph2nl::describe::{full_context, scene_context, Describer};
use roblm::graph2nl::{DescribeOptions, Form};
use roblm::scene::{GraphOptions, Knowledge, Scene, SceneGraph};

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let scene = match Scene::from_json_str(&text, "fuzz-scene.json") {
        Ok(s) => s,
        Err(e) => {
            let _ = e.to_string();
            return;
        }
    };
    let again = Scene::from_json_str(&scene.to_json(), "written").expect("a written scene parses");
    assert_eq!(again, scene);
    if let Ok(p) = roblm::household::scene::scene_problem(&scene, Knowledge::builtin(), "fuzz") {
        let domain = roblm::household::domain().expect("the shipped domain parses");
        roblm::validate::World::new(&domain, &p.problem).expect("a scene problem compiles");
    }
    let mut describer = Describer::new();
    for (knowledge, placement) in [(true, false), (true, true), (false, false)] {
        let options = GraphOptions {
            knowledge,
            placement,
            ..GraphOptions::default()
        };
        let graph = SceneGraph::build(&scene, Knowledge::builtin(), &options);
        let _ = scene_context(&graph);
        let _ = full_context(&graph, Form::Condensed);
        for node in scene.nodes.iter().take(4) {
            for depth in [1, 3] {
                let mut out = String::new();
                let o = DescribeOptions {
                    form: Form::Verbose,
                    depth,
                };
                describer.describe_target_into(&graph, &node.type_name, &o, &mut out);
                assert!(out.starts_with('[') && out.ends_with(']'));
            }
        }
    }
});
