//! Graph2NL speed: building the scene graph and describing a target in a 200-node
//! scene (40 receptacles, 160 objects), with and without reusing a `Describer`.
//!
//! ```sh
//! cargo bench --bench graph2nl
//! ```

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::Point3;
use roblm::graph2nl::describe::{full_context, DescribeOptions, Describer, Form};
use roblm::scene::{Agent, GraphOptions, Knowledge, Scene, SceneGraph, SceneNode};
use std::hint::black_box;

const RECEPTACLES: [&str; 10] = [
    "CounterTop",
    "Cabinet",
    "Drawer",
    "Fridge",
    "Shelf",
    "DiningTable",
    "SinkBasin",
    "Microwave",
    "StoveBurner",
    "GarbageCan",
];
const OBJECTS: [&str; 16] = [
    "Apple",
    "Mug",
    "Knife",
    "Bowl",
    "Plate",
    "Tomato",
    "Potato",
    "Egg",
    "Bread",
    "Cup",
    "Fork",
    "Spoon",
    "Pan",
    "Pot",
    "Lettuce",
    "SaltShaker",
];

/// A deterministic 200-node kitchen: 40 receptacles and 160 objects in a 10 m room.
fn scene() -> Scene {
    let mut seed: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut next = move || {
        seed = seed
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut nodes = Vec::new();
    for i in 0..40 {
        let t = RECEPTACLES[i % RECEPTACLES.len()];
        nodes.push(SceneNode {
            name: format!("{}_{i}", t.to_ascii_lowercase()),
            type_name: t.into(),
            kind: None,
            position: Point3::new(10.0 * next() - 5.0, 2.0 * next(), 10.0 * next() - 5.0),
            parent: None,
            state: Default::default(),
        });
    }
    for i in 0..160 {
        let t = OBJECTS[i % OBJECTS.len()];
        nodes.push(SceneNode {
            name: format!("{}_{i}", t.to_ascii_lowercase()),
            type_name: t.into(),
            kind: None,
            position: Point3::new(10.0 * next() - 5.0, 2.0 * next(), 10.0 * next() - 5.0),
            parent: None,
            state: Default::default(),
        });
    }
    Scene {
        room: "Kitchen".into(),
        agent: Agent {
            position: Point3::new(0.0, 0.9, 0.0),
            yaw: 90.0,
            place: None,
        },
        nodes,
        navigation: None,
    }
}

fn bench(c: &mut Criterion) {
    let scene = scene();
    let knowledge = Knowledge::builtin();
    let options = GraphOptions::default();
    c.bench_function("graph2nl/build_200_nodes", |b| {
        b.iter(|| SceneGraph::build(black_box(&scene), knowledge, &options))
    });
    let graph = SceneGraph::build(&scene, knowledge, &options);
    let verbose = DescribeOptions::default();
    let condensed = DescribeOptions {
        form: Form::Condensed,
        ..DescribeOptions::default()
    };
    let mut describer = Describer::new();
    let mut out = String::new();
    for (name, opts) in [("verbose", verbose), ("condensed", condensed)] {
        c.bench_function(&format!("graph2nl/describe_apple_depth2_{name}"), |b| {
            b.iter(|| {
                out.clear();
                describer.describe_target_into(&graph, black_box("Apple"), &opts, &mut out);
                out.len()
            })
        });
    }
    let deep = DescribeOptions {
        depth: 3,
        ..condensed
    };
    c.bench_function("graph2nl/describe_apple_depth3_condensed", |b| {
        b.iter(|| {
            out.clear();
            describer.describe_target_into(&graph, black_box("Apple"), &deep, &mut out);
            out.len()
        })
    });
    c.bench_function("graph2nl/describe_apple_fresh_describer", |b| {
        b.iter(|| roblm::graph2nl::describe_target(&graph, black_box("Apple"), &condensed))
    });
    c.bench_function("graph2nl/full_context_200_nodes", |b| {
        b.iter(|| full_context(black_box(&graph), Form::Condensed))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
