//! Plan validation speed: compiling a domain and problem into a `World`, and validating
//! a plan, on IPC tasks (Fast Downward's plans from `tests/data/validate/fd/`) and on
//! ALFRED's PutTask problem. Needs `../shared` (skips with a message without it).
//!
//! `cargo bench --bench validate`

mod common;
use common::shared;

use std::path::PathBuf;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use roblm::pddl::{parse_domain_file, parse_plan_file, parse_problem_file};
use roblm::validate::Validator;

fn bench(c: &mut Criterion) {
    let Some(shared) = shared() else {
        return;
    };
    let ipc = shared.join("benchmarks/ipc");
    let alfred = shared.join("benchmarks/alfred");
    let fd = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/validate/fd");
    let cases = [
        (
            "elevators-p01 (costs)",
            ipc.join("elevators-sat08-strips/domain.pddl"),
            ipc.join("elevators-sat08-strips/p01.pddl"),
            fd.join("elevators-sat08-strips-p01.plan"),
        ),
        (
            "miconic-fulladl-f1-0 (ADL)",
            ipc.join("miconic-fulladl/domain.pddl"),
            ipc.join("miconic-fulladl/f1-0.pddl"),
            fd.join("miconic-fulladl-f1-0.plan"),
        ),
        (
            "optical-telegraphs-p01 (derived)",
            ipc.join("optical-telegraphs/domain.pddl"),
            ipc.join("optical-telegraphs/p01-opt2.pddl"),
            fd.join("optical-telegraphs-p01-opt2.plan"),
        ),
        (
            "philosophers-p01 (derived)",
            ipc.join("philosophers/domain.pddl"),
            ipc.join("philosophers/p01-phil2.pddl"),
            fd.join("philosophers-p01-phil2.plan"),
        ),
        (
            "alfred-problem_0_0",
            alfred.join("PutTask_domain.pddl"),
            alfred.join("problem_0_0.pddl"),
            PathBuf::from(env!("CARGO_MANIFEST_DIR"))
                .join("tests/data/validate/alfred_put_egg.plan"),
        ),
    ];
    let mut group = c.benchmark_group("validate");
    for (name, domain, problem, plan) in cases {
        let (Ok(domain), Ok(problem), Ok(plan)) = (
            parse_domain_file(&domain),
            parse_problem_file(&problem),
            parse_plan_file(&plan),
        ) else {
            eprintln!("skipped {name}: input missing");
            continue;
        };
        let Ok(validator) = Validator::new(&domain, &problem) else {
            eprintln!("skipped {name}: does not compile");
            continue;
        };
        assert!(validator.validate(&plan).is_valid(), "{name}");
        group.throughput(Throughput::Elements(1));
        group.bench_function(format!("compile/{name}"), |b| {
            b.iter(|| Validator::new(&domain, &problem))
        });
        group.throughput(Throughput::Elements(plan.steps.len() as u64));
        group.bench_function(format!("plan/{name}"), |b| {
            b.iter(|| validator.validate(&plan))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
