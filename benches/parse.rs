//! Parsing speed of the PDDL front end, in bytes per second: the largest IPC problem
//! of `../shared/benchmarks` and ALFRED's `problem_0_0.pddl`, plus the largest IPC
//! domain and the extended ALFRED domain.
//!
//! Run: `cargo bench --bench parse` (reads `../shared`, or `$ROBLM_SHARED`).

use std::path::{Path, PathBuf};

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use roblm::pddl;

fn shared() -> Option<PathBuf> {
    let dir = std::env::var_os("ROBLM_SHARED")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared"));
    dir.is_dir().then_some(dir)
}

/// The largest file among the `column` of `tasks.tsv` (1 = domain, 2 = problem).
fn largest_ipc(ipc: &Path, column: usize) -> Option<PathBuf> {
    let tsv = std::fs::read_to_string(ipc.join("tasks.tsv")).ok()?;
    tsv.lines()
        .skip(1)
        .filter_map(|l| l.split('\t').nth(column))
        .map(|f| ipc.join(f))
        .max_by_key(|p| std::fs::metadata(p).map(|m| m.len()).unwrap_or(0))
}

fn bench_file(c: &mut Criterion, label: &str, path: &Path, domain: bool) {
    let Ok(text) = std::fs::read_to_string(path) else {
        eprintln!("skipped {label}: cannot read {}", path.display());
        return;
    };
    let mut group = c.benchmark_group("parse");
    group.throughput(Throughput::Bytes(text.len() as u64));
    let name = format!(
        "{label} ({}, {} bytes)",
        path.file_name().and_then(|n| n.to_str()).unwrap_or("?"),
        text.len()
    );
    if domain {
        group.bench_function(name, |b| {
            b.iter(|| pddl::parse_domain(std::hint::black_box(&text), "bench"))
        });
    } else {
        group.bench_function(name, |b| {
            b.iter(|| pddl::parse_problem(std::hint::black_box(&text), "bench"))
        });
    }
    group.finish();
}

fn parse(c: &mut Criterion) {
    let Some(shared) = shared() else {
        eprintln!("skipped: shared data folder is absent (set ROBLM_SHARED)");
        return;
    };
    let ipc = shared.join("benchmarks/ipc");
    let alfred = shared.join("benchmarks/alfred");
    if let Some(p) = largest_ipc(&ipc, 2) {
        bench_file(c, "largest IPC problem", &p, false);
    }
    bench_file(c, "ALFRED problem", &alfred.join("problem_0_0.pddl"), false);
    if let Some(d) = largest_ipc(&ipc, 1) {
        bench_file(c, "largest IPC domain", &d, true);
    }
    bench_file(
        c,
        "ALFRED extended domain",
        &alfred.join("PutTaskExtended_domain.pddl"),
        true,
    );
}

criterion_group!(benches, parse);
criterion_main!(benches);
