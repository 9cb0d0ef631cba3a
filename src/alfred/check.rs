//! Checking a split: does each trajectory convert, is its task goal solvable, does its
//! expert subgoal chain reach the task goal, and does placement agree with the expert
//! plan's pickups. Failures are grouped by cause with example files.
//!
//! The expert chain is checked the way a planner uses subgoals: each subgoal is
//! compiled from the current state ([`Episode::compile_in_context`]), solved by the
//! given solver, the plan applied with the validator's semantics (which re-checks it),
//! and the next subgoal compiled from the resulting state. The chain is valid when the
//! task goal holds at the end.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use serde::Serialize;

use super::dataset::{trajectory_files, Trajectory};
use super::episode::Episode;
use super::library::Library;
use super::Error;
use crate::search::{Budget, Outcome, SearchConfig};

/// How to check.
#[derive(Debug, Clone, Default)]
pub struct CheckOptions {
    /// The native search to run (on goal views over one grounding per trajectory).
    pub search: SearchConfig,
    /// Check at most this many trajectories (the first, by path, after `every`).
    pub limit: Option<usize>,
    /// Check only every N-th trajectory by path (a sample spread over all task types
    /// and floor plans, since paths sort by task type).
    pub every: Option<usize>,
    /// The budget of each solve.
    pub budget: Budget,
    /// How many example files to keep per failure cause.
    pub examples: usize,
    /// Only convert and measure placement; solve nothing.
    pub skip_solve: bool,
}

/// Failures of one cause.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct FailureGroup {
    /// How many trajectories.
    pub count: usize,
    /// A few of their files.
    pub examples: Vec<String>,
}

/// What a split check found.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct CheckReport {
    /// The split folder.
    pub split: String,
    /// Trajectories checked.
    pub trajectories: usize,
    /// Of those, rebuilt as a PDDL problem.
    pub converted: usize,
    /// Of those, whose task goal the solver solved from the initial state.
    pub solvable: usize,
    /// Of those converted, whose expert subgoal chain reached the task goal.
    pub expert_valid: usize,
    /// Fraction of checked pickups whose object was placed in the expert's receptacle.
    pub placement_agreement: f64,
    /// Pickups compared for the agreement.
    pub placement_checked: usize,
    /// Of those, the ones that agree.
    pub placement_agreed: usize,
    /// Language samples (annotations) of trajectories with a usable expert plan.
    pub samples: usize,
    /// Trajectories whose expert plan is unusable (empty argument, unknown action).
    pub sample_issues: usize,
    /// Solves run (task goals and subgoals).
    pub solves: usize,
    /// Seconds spent solving.
    pub solve_seconds: f64,
    /// Wall-clock seconds of the check.
    pub seconds: f64,
    /// Cause -> count and example files.
    pub failures: BTreeMap<String, FailureGroup>,
}

/// What one trajectory's check found.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TrajectoryCheck {
    /// Rebuilt as a PDDL problem.
    pub converted: bool,
    /// The task goal was solved from the initial state.
    pub solvable: bool,
    /// The expert subgoal chain reached the task goal.
    pub expert_valid: bool,
    /// Pickups compared, and agreeing.
    pub agreement: (usize, usize),
    /// Annotations, when the expert plan is usable.
    pub samples: usize,
    /// Failure causes (`cause`, detail).
    pub failures: Vec<(String, String)>,
    /// Solves run, and seconds spent in them.
    pub solves: (usize, f64),
}

fn solve(
    episode: &Episode,
    goal: &crate::pddl::ast::Condition,
    search: &SearchConfig,
    budget: &Budget,
    counter: &mut (usize, f64),
) -> Result<Outcome, String> {
    let t = Instant::now();
    let r = episode.solve(goal, search, budget);
    counter.0 += 1;
    counter.1 += t.elapsed().as_secs_f64();
    r.map(|r| r.outcome).map_err(|e| e.to_string())
}

/// Checks one trajectory (already read from `file`).
pub fn check_trajectory(
    lib: &mut Library,
    file: &Path,
    trajectory: &Trajectory,
    options: &CheckOptions,
) -> TrajectoryCheck {
    let (search, budget) = (&options.search, &options.budget);
    let mut out = TrajectoryCheck::default();
    let world = match lib.world_of(file, trajectory) {
        Ok(w) => w,
        Err(e) => {
            out.failures
                .push(("convert: ".to_string() + cause_of(&e), e.to_string()));
            return out;
        }
    };
    out.converted = true;
    out.agreement = (world.agreement.checked, world.agreement.agreed);
    let mut episode = match Episode::new(world) {
        Ok(e) => e,
        Err(e) => {
            out.converted = false;
            out.failures.push(("convert: domain".into(), e.to_string()));
            return out;
        }
    };

    let subgoals = match trajectory.expert_subgoals(file) {
        Ok(s) => {
            out.samples = trajectory.turk_annotations.anns.len();
            Some(s)
        }
        Err(issue) => {
            out.failures
                .push(("expert plan: unusable".into(), issue.reason.clone()));
            None
        }
    };
    if options.skip_solve {
        // Without solving, still report subgoal types the scene lacks.
        let names = episode.world().type_names();
        for sg in subgoals.iter().flatten() {
            if let Some(a) = sg.args.iter().find(|a| !names.contains_key(a.as_str())) {
                out.failures.push((
                    format!("expert chain: type absent ({})", sg.action),
                    format!("{sg}: no `{a}`"),
                ));
                break;
            }
        }
        return out;
    }
    let task_goal = match episode.dataset_goal() {
        Some(Ok((_, c))) => c,
        Some(Err(e)) => {
            out.failures
                .push(("task goal: does not compile".into(), e.to_string()));
            return out;
        }
        None => {
            out.failures
                .push(("task goal: unlabelled trajectory".into(), String::new()));
            return out;
        }
    };
    match solve(&episode, &task_goal, search, budget, &mut out.solves) {
        Ok(Outcome::Solved(plan)) => {
            let mut probe = episode.clone();
            match probe.advance(&plan.steps, None) {
                Ok(_) if probe.holds(&task_goal) => out.solvable = true,
                Ok(_) => out
                    .failures
                    .push(("task goal: plan misses the goal".into(), String::new())),
                Err(e) => out
                    .failures
                    .push(("task goal: plan does not apply".into(), e.to_string())),
            }
        }
        Ok(o) => out
            .failures
            .push((format!("task goal: {}", o.name()), String::new())),
        Err(e) => out.failures.push(("task goal: solver error".into(), e)),
    }

    let Some(subgoals) = subgoals else {
        return out;
    };
    for (i, sg) in subgoals.iter().enumerate() {
        let goal = match episode.compile_in_context(sg, subgoals.get(i + 1)) {
            Ok(g) => g,
            Err(e) => {
                out.failures.push((
                    format!("expert chain: {} ({})", cause_of(&e), sg.action),
                    format!("step {i} {sg}: {e}"),
                ));
                return out;
            }
        };
        match solve(&episode, &goal.condition, search, budget, &mut out.solves) {
            Ok(Outcome::Solved(plan)) => match episode.advance(&plan.steps, Some(&goal)) {
                Ok(true) => {}
                Ok(false) => {
                    out.failures.push((
                        format!("expert chain: plan misses subgoal ({})", sg.action),
                        format!("step {i} {sg}"),
                    ));
                    return out;
                }
                Err(e) => {
                    out.failures.push((
                        format!("expert chain: plan does not apply ({})", sg.action),
                        format!("step {i} {sg}: {e}"),
                    ));
                    return out;
                }
            },
            Ok(o) => {
                out.failures.push((
                    format!("expert chain: subgoal {} ({})", o.name(), sg.action),
                    format!("step {i} {sg}"),
                ));
                return out;
            }
            Err(e) => {
                out.failures.push((
                    format!("expert chain: solver error ({})", sg.action),
                    format!("step {i} {sg}: {e}"),
                ));
                return out;
            }
        }
    }
    if episode.holds(&task_goal) {
        out.expert_valid = true;
    } else {
        out.failures
            .push(("expert chain: task goal not reached".into(), String::new()));
    }
    out
}

/// A short, stable name for an error's cause.
fn cause_of(e: &Error) -> &'static str {
    #[allow(unreachable_patterns)]
    match e {
        Error::Io { .. } => "missing file",
        Error::Json { .. } => "malformed json",
        Error::Layout { .. } => "malformed layout",
        Error::Mismatch { .. } => "mismatch",
        Error::UnknownAction(_) => "unknown action",
        Error::WrongArity { .. } => "wrong arity",
        Error::TypeAbsent { .. } => "type absent",
        Error::Subgoal(_) => "bad subgoal",
        Error::Plan { .. } => "plan does not apply",
        Error::Domain(_) => "domain",
        Error::Task(_) => "grounding",
        Error::Search(_) => "search",
        _ => "other",
    }
}

/// Checks the trajectories of a split folder; `progress(done, total)` is called after each.
pub fn check_split(
    split: &Path,
    layouts: &Path,
    options: &CheckOptions,
    mut progress: impl FnMut(usize, usize),
) -> Result<CheckReport, Error> {
    let start = Instant::now();
    let mut files: Vec<PathBuf> = trajectory_files(split, None)?;
    if let Some(k) = options.every.filter(|&k| k > 1) {
        files = files.into_iter().step_by(k).collect();
    }
    if let Some(n) = options.limit {
        files.truncate(n);
    }
    let mut lib = Library::new(layouts);
    let mut report = CheckReport {
        split: split.display().to_string(),
        ..CheckReport::default()
    };
    let examples = options.examples.max(1);
    let add = |report: &mut CheckReport, cause: String, file: &Path, detail: &str| {
        let g = report.failures.entry(cause).or_default();
        g.count += 1;
        if g.examples.len() < examples {
            let mut s = file.display().to_string();
            if !detail.is_empty() {
                s.push_str(": ");
                s.push_str(detail);
            }
            g.examples.push(s);
        }
    };
    let total = files.len();
    for (k, file) in files.iter().enumerate() {
        report.trajectories += 1;
        let t = match Trajectory::load(file) {
            Ok(t) => t,
            Err(e) => {
                add(
                    &mut report,
                    format!("convert: {}", cause_of(&e)),
                    file,
                    &e.to_string(),
                );
                progress(k + 1, total);
                continue;
            }
        };
        let c = check_trajectory(&mut lib, file, &t, options);
        report.converted += c.converted as usize;
        report.solvable += c.solvable as usize;
        report.expert_valid += c.expert_valid as usize;
        report.placement_checked += c.agreement.0;
        report.placement_agreed += c.agreement.1;
        report.samples += c.samples;
        report.sample_issues += (c.converted && c.samples == 0) as usize;
        report.solves += c.solves.0;
        report.solve_seconds += c.solves.1;
        for (cause, detail) in &c.failures {
            add(&mut report, cause.clone(), file, detail);
        }
        progress(k + 1, total);
    }
    report.placement_agreement = if report.placement_checked == 0 {
        0.0
    } else {
        report.placement_agreed as f64 / report.placement_checked as f64
    };
    report.seconds = start.elapsed().as_secs_f64();
    Ok(report)
}

impl std::fmt::Display for CheckReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let pct = |n: usize| {
            if self.trajectories == 0 {
                0.0
            } else {
                100.0 * n as f64 / self.trajectories as f64
            }
        };
        writeln!(f, "split          {}", self.split)?;
        writeln!(f, "trajectories   {}", self.trajectories)?;
        writeln!(
            f,
            "converted      {} ({:.1}%)",
            self.converted,
            pct(self.converted)
        )?;
        writeln!(
            f,
            "solvable       {} ({:.1}%)",
            self.solvable,
            pct(self.solvable)
        )?;
        writeln!(
            f,
            "expert_valid   {} ({:.1}%)",
            self.expert_valid,
            pct(self.expert_valid)
        )?;
        writeln!(
            f,
            "placement      {:.1}% of {} pickups agree",
            100.0 * self.placement_agreement,
            self.placement_checked
        )?;
        writeln!(
            f,
            "samples        {} ({} trajectories with unusable expert plans)",
            self.samples, self.sample_issues
        )?;
        writeln!(
            f,
            "solves         {} in {:.2} s; total {:.1} s",
            self.solves, self.solve_seconds, self.seconds
        )?;
        if !self.failures.is_empty() {
            writeln!(f, "failures:")?;
            let mut v: Vec<_> = self.failures.iter().collect();
            v.sort_by(|a, b| b.1.count.cmp(&a.1.count).then(a.0.cmp(b.0)));
            for (cause, g) in v {
                writeln!(f, "  {:5}  {}", g.count, cause)?;
                for e in &g.examples {
                    writeln!(f, "         e.g. {e}")?;
                }
            }
        }
        Ok(())
    }
}
