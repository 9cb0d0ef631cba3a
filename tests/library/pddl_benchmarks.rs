//! Every domain and problem of `../shared/benchmarks` parses and passes the semantic
//! checks, and writing it back and parsing again gives the same AST.

use crate::common;

use std::path::{Path, PathBuf};

use roblm::pddl;

/// `(domain file, problem file)` pairs: IPC `tasks.tsv` plus ALFRED's two pairs.
fn tasks(shared: &Path) -> Vec<(PathBuf, PathBuf)> {
    let ipc = shared.join("benchmarks/ipc");
    let tsv = std::fs::read_to_string(ipc.join("tasks.tsv")).expect("tasks.tsv");
    let mut out: Vec<(PathBuf, PathBuf)> = tsv
        .lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let cols: Vec<&str> = l.split('\t').collect();
            (ipc.join(cols[1]), ipc.join(cols[2]))
        })
        .collect();
    let alfred = shared.join("benchmarks/alfred");
    out.push((
        alfred.join("PutTask_domain.pddl"),
        alfred.join("problem_0_0.pddl"),
    ));
    out
}

#[test]
fn every_benchmark_file_parses_and_round_trips() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let mut domains = std::collections::BTreeSet::new();
    let list = tasks(&shared);
    assert!(list.len() >= 209, "only {} tasks listed", list.len());
    for (d, p) in &list {
        domains.insert(d.clone());
        let problem = pddl::parse_problem_file(p).unwrap_or_else(|e| panic!("{e}"));
        let domain = pddl::parse_domain_file(d).unwrap_or_else(|e| panic!("{e}"));
        pddl::check::check_problem(&domain, &problem)
            .unwrap_or_else(|e| panic!("{} with {}: {e}", p.display(), d.display()));
        let again = pddl::parse_problem(&pddl::write_problem(&problem), "written")
            .unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        assert_eq!(again, problem, "{}", p.display());
    }
    domains.insert(shared.join("benchmarks/alfred/PutTaskExtended_domain.pddl"));
    for d in &domains {
        let domain = pddl::parse_domain_file(d).unwrap_or_else(|e| panic!("{e}"));
        let written = pddl::write_domain(&domain);
        let again = pddl::parse_domain(&written, "written")
            .unwrap_or_else(|e| panic!("{}: {e}\n{written}", d.display()));
        assert_eq!(again, domain, "{}", d.display());
    }
}
