//! The native solver against Fast Downward on the IPC tasks of `../shared/benchmarks/ipc`
//! (or another set of `../shared/benchmarks`, `--set ipc-more`, or any folder of tasks).
//!
//! For every task: the native solver (parse, ground, and by default the satisficing
//! portfolio of `roblm solve`, `Portfolio::satisficing()`: three lazy greedy searches
//! one after another, each in its share of the time) and Fast Downward `--alias
//! lama-first` (translate and search, a
//! fresh process per task), each under the same time limit; with `--optimal`, also both
//! with `astar(lmcut())` to compare plan costs. Every native plan is re-checked by the
//! validator. Prints one table row per domain and a summary.
//!
//! ```sh
//! bash scripts/setup_fast_downward.sh
//! cargo bench --bench solver_ipc -- --time-limit 20 --optimal
//! ```
//!
//! Options: `--set NAME` (`ipc`, the default, or `ipc-more`; an absolute path names any
//! folder with a `tasks.tsv` of `domain`, `domain_file` and `problem_file` columns, the
//! files relative to it), `--per-domain N` (the first
//! N tasks of each domain), `--time-limit SECS` (default 20), `--native-search SPEC` (an
//! FD-style search string for the native side, or `portfolio`, the default; `lama-like`
//! is `SearchConfig::lama_like()`), `--filter TEXT` (domains containing it),
//! `--no-fd` (native only), `--optimal`, `--optimal-time-limit SECS` (default: the time
//! limit), `--optimal-only` (skip the satisficing comparison).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use roblm::pddl::{parse_domain, parse_problem};
use roblm::search::{Budget, Portfolio, SearchConfig};
use roblm::solver::{FastDownward, NativeSolver, SymbolicSolver};
use roblm::validate::Validator;

/// The native side's default search: `Portfolio::satisficing()`, `roblm solve`'s.
const NATIVE_SEARCH: &str = "portfolio";

struct Run {
    solved: bool,
    cost: Option<u64>,
    secs: f64,
}

struct Row {
    domain: String,
    native: Run,
    fd: Option<Run>,
    native_opt: Option<Run>,
    fd_opt: Option<Run>,
}

fn median(mut xs: Vec<f64>) -> Option<f64> {
    if xs.is_empty() {
        return None;
    }
    xs.sort_by(|a, b| a.total_cmp(b));
    let n = xs.len();
    Some(if n % 2 == 1 {
        xs[n / 2]
    } else {
        (xs[n / 2 - 1] + xs[n / 2]) / 2.0
    })
}

fn run_native(
    d: &Path,
    p: &Path,
    config: &Portfolio,
    limit: Duration,
    invalid: &mut Vec<String>,
) -> Run {
    let start = Instant::now();
    let parsed = std::fs::read_to_string(d)
        .ok()
        .zip(std::fs::read_to_string(p).ok())
        .and_then(|(dt, pt)| {
            Some((
                parse_domain(&dt, &d.display().to_string()).ok()?,
                parse_problem(&pt, &p.display().to_string()).ok()?,
            ))
        });
    let Some((domain, problem)) = parsed else {
        return Run {
            solved: false,
            cost: None,
            secs: start.elapsed().as_secs_f64(),
        };
    };
    let solver = NativeSolver::with_portfolio(config.clone());
    let budget = Budget::unlimited().with_time(limit.saturating_sub(start.elapsed()));
    let report = solver.solve(&domain, &problem, &budget);
    let secs = start.elapsed().as_secs_f64();
    let plan = match &report {
        Ok(r) => r.outcome.plan().cloned(),
        Err(e) => {
            eprintln!("  native error on {}: {e}", p.display());
            None
        }
    };
    if let Some(plan) = &plan {
        let ok = Validator::new(&domain, &problem)
            .map(|v| v.validate(&plan.to_plan()).is_valid())
            .unwrap_or(false);
        if !ok {
            invalid.push(p.display().to_string());
        }
    }
    Run {
        solved: plan.is_some(),
        cost: plan.map(|p| p.cost),
        secs,
    }
}

fn run_fd(fd: &FastDownward, d: &Path, p: &Path, limit: Duration) -> Run {
    let start = Instant::now();
    let parsed = std::fs::read_to_string(d)
        .ok()
        .zip(std::fs::read_to_string(p).ok())
        .and_then(|(dt, pt)| Some((parse_domain(&dt, "d").ok()?, parse_problem(&pt, "p").ok()?)));
    let Some((domain, problem)) = parsed else {
        return Run {
            solved: false,
            cost: None,
            secs: 0.0,
        };
    };
    let report = fd
        .clone()
        .time_limit(limit)
        .solve(&domain, &problem, &Budget::unlimited());
    let secs = start.elapsed().as_secs_f64();
    match report {
        Ok(r) => {
            let cost = r.outcome.plan().map(|p| p.cost);
            Run {
                solved: cost.is_some(),
                cost,
                secs,
            }
        }
        Err(e) => {
            eprintln!("  fast downward error on {}: {e}", p.display());
            Run {
                solved: false,
                cost: None,
                secs,
            }
        }
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let opt = |name: &str| {
        args.iter()
            .position(|a| a == name)
            .and_then(|i| args.get(i + 1).cloned())
    };
    let flag = |name: &str| args.iter().any(|a| a == name);
    let limit = Duration::from_secs_f64(
        opt("--time-limit")
            .and_then(|s| s.parse().ok())
            .unwrap_or(20.0),
    );
    let opt_limit = opt("--optimal-time-limit")
        .and_then(|s| s.parse().ok())
        .map(Duration::from_secs_f64)
        .unwrap_or(limit);
    let filter = opt("--filter");
    let optimal_only = flag("--optimal-only");
    let optimal = flag("--optimal") || optimal_only;
    let shared = std::env::var_os("ROBLM_SHARED")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared"));
    let set = opt("--set").unwrap_or_else(|| "ipc".to_string());
    let ipc = shared.join("benchmarks").join(&set);
    let per_domain: Option<usize> = opt("--per-domain").and_then(|s| s.parse().ok());
    let mut taken: BTreeMap<String, usize> = BTreeMap::new();
    let Ok(tsv) = std::fs::read_to_string(ipc.join("tasks.tsv")) else {
        eprintln!("skipped: {} is absent", ipc.display());
        return;
    };
    let fd = if flag("--no-fd") {
        None
    } else {
        match FastDownward::discover() {
            Ok(fd) => Some(fd.alias("lama-first")),
            Err(e) => {
                eprintln!("Fast Downward not found ({e}); run scripts/setup_fast_downward.sh. Native only.");
                None
            }
        }
    };
    let native_spec = opt("--native-search").unwrap_or_else(|| NATIVE_SEARCH.to_string());
    let lama = if native_spec == "lama-like" {
        Portfolio::single(SearchConfig::lama_like())
    } else {
        match Portfolio::parse(&native_spec) {
            Ok(config) => config,
            Err(e) => {
                eprintln!("--native-search: {e}");
                std::process::exit(2);
            }
        }
    };
    eprintln!("native search: {native_spec}");
    let lmcut = Portfolio::single(
        SearchConfig::parse("astar(lmcut())").unwrap_or_else(|_| SearchConfig::lama_like()),
    );
    let mut rows = Vec::new();
    let mut invalid = Vec::new();
    for line in tsv.lines().skip(1).filter(|l| !l.trim().is_empty()) {
        let cols: Vec<&str> = line.split('\t').collect();
        if cols.len() < 3
            || filter
                .as_ref()
                .is_some_and(|f| !cols[0].contains(f.as_str()))
        {
            continue;
        }
        let count = taken.entry(cols[0].to_string()).or_default();
        if per_domain.is_some_and(|n| *count >= n) {
            continue;
        }
        *count += 1;
        let (d, p) = (ipc.join(cols[1]), ipc.join(cols[2]));
        let skipped = || Run {
            solved: false,
            cost: None,
            secs: 0.0,
        };
        let (native, fd_run) = if optimal_only {
            (skipped(), None)
        } else {
            (
                run_native(&d, &p, &lama, limit, &mut invalid),
                fd.as_ref().map(|fd| run_fd(fd, &d, &p, limit)),
            )
        };
        let (native_opt, fd_opt) = if optimal {
            let a = run_native(&d, &p, &lmcut, opt_limit, &mut invalid);
            let x = fd
                .as_ref()
                .map(|fd| run_fd(&fd.clone().search("astar(lmcut())"), &d, &p, opt_limit));
            eprintln!(
                "{:<28} {:<40} optimal native {:>6} {:>7.3}s  fd {:>6} {:>7.3}s{}",
                cols[0],
                cols[2],
                a.cost.map(|c| c.to_string()).unwrap_or_else(|| "-".into()),
                a.secs,
                x.as_ref()
                    .and_then(|x| x.cost)
                    .map(|c| c.to_string())
                    .unwrap_or_else(|| "-".into()),
                x.as_ref().map_or(0.0, |x| x.secs),
                match (&a.cost, x.as_ref().and_then(|x| x.cost)) {
                    (Some(a), Some(b)) if *a != b => "  COST MISMATCH",
                    _ => "",
                }
            );
            (Some(a), x)
        } else {
            (None, None)
        };
        if optimal_only {
            rows.push(Row {
                domain: cols[0].to_string(),
                native,
                fd: fd_run,
                native_opt,
                fd_opt,
            });
            continue;
        }
        eprintln!(
            "{:<28} {:<40} native {} {:>7.3}s{}",
            cols[0],
            cols[2],
            if native.solved { "ok  " } else { "FAIL" },
            native.secs,
            fd_run
                .as_ref()
                .map(|r| format!(
                    "  fd {} {:>7.3}s",
                    if r.solved { "ok  " } else { "FAIL" },
                    r.secs
                ))
                .unwrap_or_default()
        );
        rows.push(Row {
            domain: cols[0].to_string(),
            native,
            fd: fd_run,
            native_opt,
            fd_opt,
        });
    }

    let mut by_domain: BTreeMap<&str, Vec<&Row>> = BTreeMap::new();
    for r in &rows {
        by_domain.entry(&r.domain).or_default().push(r);
    }
    let set_name = if Path::new(&set).is_absolute() {
        set.clone()
    } else {
        format!("benchmarks/{set}")
    };
    println!(
        "\nIPC tasks of {set_name}, time limit {} s; native = `{native_spec}` (in process); \
         FD = Fast Downward --alias lama-first (translate + search, one process per task)\n",
        limit.as_secs_f64()
    );
    println!("| domain | tasks | native solved | FD solved | median time native / FD | small tasks (FD < 0.5 s): median speed-up |{}", if optimal { " A*+LM-cut: equal costs / both solved |" } else { "" });
    println!(
        "|---|---|---|---|---|---|{}",
        if optimal { "---|" } else { "" }
    );
    let mut all_ratio = Vec::new();
    let mut all_small = Vec::new();
    let (mut tot_n, mut tot_f, mut tot_t) = (0, 0, 0);
    let (mut eq, mut both_opt) = (0, 0);
    let mut native_times = Vec::new();
    let mut fd_times = Vec::new();
    // (FD time, native time) of every task both solve, for the fastest-tasks summary.
    let mut both: Vec<(f64, f64)> = Vec::new();
    let mut mismatches = Vec::new();
    for (dom, rs) in &by_domain {
        let n = rs.iter().filter(|r| r.native.solved).count();
        let f = rs
            .iter()
            .filter(|r| r.fd.as_ref().is_some_and(|x| x.solved))
            .count();
        tot_n += n;
        tot_f += f;
        tot_t += rs.len();
        let mut ratios = Vec::new();
        let mut small = Vec::new();
        for r in rs {
            if let Some(fdr) = &r.fd {
                if r.native.solved && fdr.solved {
                    ratios.push(r.native.secs / fdr.secs.max(1e-9));
                    native_times.push(r.native.secs);
                    fd_times.push(fdr.secs);
                    both.push((fdr.secs, r.native.secs));
                    if fdr.secs < 0.5 {
                        small.push(fdr.secs / r.native.secs.max(1e-6));
                    }
                }
            }
        }
        all_ratio.extend(ratios.iter().copied());
        all_small.extend(small.iter().copied());
        let (mut e, mut b) = (0, 0);
        for r in rs {
            if let (Some(a), Some(x)) = (&r.native_opt, &r.fd_opt) {
                if a.solved && x.solved {
                    b += 1;
                    if a.cost == x.cost {
                        e += 1;
                    } else {
                        mismatches.push(format!("{dom}: native {:?}, FD {:?}", a.cost, x.cost));
                    }
                }
            }
        }
        eq += e;
        both_opt += b;
        let fmt = |x: Option<f64>, suffix: &str| {
            x.map(|v| format!("{v:.3}{suffix}"))
                .unwrap_or_else(|| "-".into())
        };
        println!(
            "| {dom} | {} | {n} | {} | {} | {} |{}",
            rs.len(),
            if fd.is_some() {
                f.to_string()
            } else {
                "-".into()
            },
            fmt(median(ratios), ""),
            fmt(median(small), "x"),
            if optimal {
                format!(" {e} / {b} |")
            } else {
                String::new()
            }
        );
    }
    println!(
        "| **all** | {tot_t} | {tot_n} | {} | {} | {} |{}",
        if fd.is_some() {
            tot_f.to_string()
        } else {
            "-".into()
        },
        median(all_ratio)
            .map(|v| format!("{v:.3}"))
            .unwrap_or_else(|| "-".into()),
        median(all_small)
            .map(|v| format!("{v:.1}x"))
            .unwrap_or_else(|| "-".into()),
        if optimal {
            format!(" {eq} / {both_opt} |")
        } else {
            String::new()
        }
    );
    println!(
        "\nmedian total time on tasks both solve: native {} s, FD {} s",
        median(native_times)
            .map(|v| format!("{v:.4}"))
            .unwrap_or_else(|| "-".into()),
        median(fd_times)
            .map(|v| format!("{v:.4}"))
            .unwrap_or_else(|| "-".into())
    );
    both.sort_by(|a, b| a.0.total_cmp(&b.0));
    let k = both.len().div_ceil(10);
    if k > 0 {
        let fastest = &both[..k];
        println!(
            "FD's fastest {k} tasks both solve (FD {:.3}-{:.3} s): median speed-up native vs FD {}",
            fastest[0].0,
            fastest[k - 1].0,
            median(fastest.iter().map(|(f, n)| f / n.max(1e-6)).collect())
                .map(|v| format!("{v:.1}x"))
                .unwrap_or_else(|| "-".into())
        );
    }
    if optimal {
        println!(
            "A* + LM-cut (limit {} s): both solved {both_opt}, equal costs {eq}",
            opt_limit.as_secs_f64()
        );
        for m in &mismatches {
            println!("  cost mismatch {m}");
        }
    }
    println!("native plans rejected by the validator: {}", invalid.len());
    for p in &invalid {
        println!("  {p}");
    }
}
