//! Fast Downward's plan files: `sas_plan`, or `sas_plan.1`, `sas_plan.2`, ... from anytime
//! configurations, each a list of `(action arg ...)` lines closed by
//! `; cost = N (unit cost)` or `; cost = N (general cost)`.
//!
//! A file without that closing line is incomplete (the planner was stopped while writing
//! it) and is skipped. Fast Downward prints names in lower case; [`Spelling`] maps them
//! back to the spelling of the task, so plans read like the task they solve. The cost a
//! file claims is only a claim: the adapter validates every plan and uses the
//! validator's cost. A file larger than [`MAX_PLAN_FILE_BYTES`] is an error.
//!
//! ```
//! use roblm::solver::fast_downward::plan_file::PlanFile;
//!
//! let text = "(pick-up b)\n(stack b a)\n; cost = 2 (unit cost)\n";
//! let plan = PlanFile::parse(text, "sas_plan").unwrap();
//! assert_eq!(plan.steps.len(), 2);
//! assert_eq!(plan.cost, Some(2));
//! assert_eq!(plan.steps[1].to_string(), "(stack b a)");
//! ```

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use crate::pddl::ast::{Name, PlanStep, Span};
use crate::pddl::{Domain, Problem};

/// The base name of the plan files the adapter asks Fast Downward to write.
pub const PLAN_FILE_NAME: &str = "sas_plan";

/// The largest plan file read: 64 MiB (a million steps of 60 characters).
pub const MAX_PLAN_FILE_BYTES: u64 = 64 << 20;

/// One plan file as Fast Downward wrote it.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanFile {
    /// The file's name (`sas_plan.2`), for messages.
    pub file: String,
    /// The steps, in order, as spelled in the file.
    pub steps: Vec<PlanStep>,
    /// The cost from the closing `; cost = N` line; `None` when the file is incomplete.
    pub cost: Option<u64>,
    /// True when the closing line says `unit cost` (the task had no metric).
    pub unit_cost: bool,
}

/// A plan file that does not read as one.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{file}:{line}: {message}")]
pub struct PlanFileError {
    /// The file.
    pub file: String,
    /// 1-based line.
    pub line: usize,
    /// What is wrong.
    pub message: String,
}

impl PlanFile {
    /// Parses the text of a plan file; `file` names it in errors.
    pub fn parse(text: &str, file: &str) -> Result<PlanFile, PlanFileError> {
        let mut steps = Vec::new();
        let mut cost = None;
        let mut unit_cost = false;
        for (index, raw) in text.lines().enumerate() {
            let line_no = index + 1;
            let err = |message: String| PlanFileError {
                file: file.to_string(),
                line: line_no,
                message,
            };
            let line = raw.trim();
            if line.is_empty() {
                continue;
            }
            if let Some(comment) = line.strip_prefix(';') {
                if let Some((n, unit)) = parse_cost_comment(comment) {
                    if cost.is_some() {
                        return Err(err("a second cost line".into()));
                    }
                    cost = Some(n);
                    unit_cost = unit;
                }
                continue;
            }
            if cost.is_some() {
                return Err(err(format!("step after the cost line: {line}")));
            }
            let inner = line
                .strip_prefix('(')
                .and_then(|l| l.strip_suffix(')'))
                .ok_or_else(|| err(format!("expected `(action arg ...)`, found `{line}`")))?;
            let mut words = inner.split_whitespace();
            let action = words.next().ok_or_else(|| err("empty step `()`".into()))?;
            if inner.contains(['(', ')']) {
                return Err(err(format!("nested parentheses in step `{line}`")));
            }
            steps.push(PlanStep {
                action: Name::new(action),
                args: words.map(Name::new).collect(),
                span: Span::new(line_no as u32, 1),
            });
        }
        Ok(PlanFile {
            file: file.to_string(),
            steps,
            cost,
            unit_cost,
        })
    }

    /// True when the file was written to its end.
    pub fn is_complete(&self) -> bool {
        self.cost.is_some()
    }
}

/// `cost = N (unit cost)` or `cost = N (general cost)` after the `;`.
fn parse_cost_comment(comment: &str) -> Option<(u64, bool)> {
    let rest = comment.trim().strip_prefix("cost")?.trim_start();
    let rest = rest.strip_prefix('=')?.trim_start();
    let digits_end = rest
        .find(|c: char| !c.is_ascii_digit())
        .unwrap_or(rest.len());
    let n = rest[..digits_end].parse().ok()?;
    let kind = rest[digits_end..].trim();
    match kind {
        "(unit cost)" => Some((n, true)),
        "(general cost)" | "" => Some((n, false)),
        _ => None,
    }
}

/// The plan files in `dir`: `sas_plan` and the numbered `sas_plan.N`, in the order they
/// were written.
pub fn plan_paths(dir: &Path) -> Vec<PathBuf> {
    let mut paths = Vec::new();
    let single = dir.join(PLAN_FILE_NAME);
    if single.is_file() {
        paths.push(single);
    }
    for n in 1.. {
        let numbered = dir.join(format!("{PLAN_FILE_NAME}.{n}"));
        if !numbered.is_file() {
            break;
        }
        paths.push(numbered);
    }
    paths
}

/// Reads the complete plan files in `dir`, in the order they were written. Incomplete
/// files (cut off by a limit or a kill) are skipped; an unreadable or malformed complete
/// file is an error.
pub fn read_plans(dir: &Path) -> Result<Vec<PlanFile>, PlanFileError> {
    let mut plans = Vec::new();
    for path in plan_paths(dir) {
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let text =
            crate::input::read_text(&path, MAX_PLAN_FILE_BYTES).map_err(|e| PlanFileError {
                file: name.clone(),
                line: 0,
                message: e.to_string(),
            })?;
        match PlanFile::parse(&text, &name) {
            Ok(plan) if plan.is_complete() => plans.push(plan),
            Ok(_) => log::warn!("skipping incomplete plan file {name}"),
            // A file cut off mid-line has no cost line either.
            Err(_) if !text.contains("; cost =") => {
                log::warn!("skipping incomplete plan file {name}")
            }
            Err(e) => return Err(e),
        }
    }
    Ok(plans)
}

/// Maps lower-cased names back to their spelling in the domain and problem.
#[derive(Debug, Clone, Default)]
pub struct Spelling {
    actions: HashMap<String, Name>,
    objects: HashMap<String, Name>,
}

impl Spelling {
    /// The action, constant and object names of a task.
    pub fn new(domain: &Domain, problem: &Problem) -> Spelling {
        let actions = domain
            .actions
            .iter()
            .map(|a| (a.name.as_str().to_string(), a.name.clone()))
            .collect();
        let objects = domain
            .constants
            .iter()
            .chain(&problem.objects)
            .map(|o| (o.name.as_str().to_string(), o.name.clone()))
            .collect();
        Spelling { actions, objects }
    }

    /// The step with the task's spelling; unknown names are kept as they are.
    pub fn respell(&self, step: &PlanStep) -> PlanStep {
        let look = |table: &HashMap<String, Name>, n: &Name| {
            table.get(n.as_str()).cloned().unwrap_or_else(|| n.clone())
        };
        PlanStep {
            action: look(&self.actions, &step.action),
            args: step.args.iter().map(|a| look(&self.objects, a)).collect(),
            span: step.span,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_unit_and_general_cost() {
        let p = PlanFile::parse("(a x)\n; cost = 1 (unit cost)\n", "f").unwrap();
        assert!(p.unit_cost);
        assert_eq!(p.cost, Some(1));
        let p = PlanFile::parse("(a x y)\n(b)\n; cost = 48 (general cost)\n", "f").unwrap();
        assert!(!p.unit_cost);
        assert_eq!(p.cost, Some(48));
        assert_eq!(p.steps[0].args.len(), 2);
        assert!(p.steps[1].args.is_empty());
    }

    #[test]
    fn an_empty_plan_is_complete_with_its_cost_line() {
        let p = PlanFile::parse("; cost = 0 (unit cost)\n", "f").unwrap();
        assert!(p.steps.is_empty());
        assert!(p.is_complete());
    }

    #[test]
    fn a_plan_without_cost_line_is_incomplete() {
        let p = PlanFile::parse("(a x)\n(b y)\n", "f").unwrap();
        assert!(!p.is_complete());
    }

    #[test]
    fn malformed_lines_are_errors_with_their_line() {
        let e = PlanFile::parse("(a x)\nb y\n; cost = 2 (unit cost)\n", "plan").unwrap_err();
        assert_eq!(e.line, 2);
        assert!(e.to_string().starts_with("plan:2:"), "{e}");
        assert!(PlanFile::parse("()\n", "f").is_err());
        assert!(PlanFile::parse("(a (b))\n", "f").is_err());
        let e = PlanFile::parse("; cost = 1 (unit cost)\n(a)\n", "f").unwrap_err();
        assert!(e.message.contains("after the cost line"), "{e}");
    }

    #[test]
    fn complete_files_are_read_in_the_order_written() {
        let dir = tempfile::tempdir().unwrap();
        let write = |name: &str, text: &str| std::fs::write(dir.path().join(name), text).unwrap();
        assert!(read_plans(dir.path()).unwrap().is_empty());
        write("sas_plan.1", "(a)\n(b)\n(c)\n; cost = 3 (general cost)\n");
        write("sas_plan.2", "(a)\n(c)\n; cost = 2 (general cost)\n");
        write("sas_plan.3", "(c)\n(d"); // cut off by a kill
        let plans = read_plans(dir.path()).unwrap();
        assert_eq!(plans.len(), 2);
        assert_eq!(
            (plans[1].file.as_str(), plans[1].cost),
            ("sas_plan.2", Some(2))
        );
        // A gap ends the sequence, as Fast Downward numbers its files without gaps.
        write("sas_plan.5", "(z)\n; cost = 1 (general cost)\n");
        assert_eq!(read_plans(dir.path()).unwrap().len(), 2);
    }

    #[test]
    fn a_huge_plan_file_is_an_error() {
        let dir = tempfile::tempdir().unwrap();
        let f = std::fs::File::create(dir.path().join(PLAN_FILE_NAME)).unwrap();
        f.set_len(MAX_PLAN_FILE_BYTES + 1).unwrap();
        let e = read_plans(dir.path()).unwrap_err();
        assert!(e.message.contains("larger than 64 MiB"), "{e}");
    }

    #[test]
    fn respelling_restores_the_task_names() {
        let mut domain = Domain::default();
        domain.actions.push(crate::pddl::ast::Action {
            name: Name::new("GotoLocation"),
            params: vec![],
            precondition: None,
            effect: None,
            span: Span::default(),
        });
        let mut problem = Problem::default();
        problem.objects.push(crate::pddl::ast::TypedName {
            name: Name::new("Agent1"),
            ty: crate::pddl::ast::Type::Untyped,
            span: Span::default(),
        });
        let spelling = Spelling::new(&domain, &problem);
        let p = PlanFile::parse(
            "(gotolocation agent1 elsewhere)\n; cost = 1 (unit cost)\n",
            "f",
        )
        .unwrap();
        let step = spelling.respell(&p.steps[0]);
        assert_eq!(step.to_string(), "(GotoLocation Agent1 elsewhere)");
    }
}
