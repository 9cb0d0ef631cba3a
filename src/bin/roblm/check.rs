//! `roblm check` and `roblm validate`.

use std::path::PathBuf;

use roblm::{pddl, validate};

use crate::exit;

/// Parse and check a domain, and optionally a problem against it.
#[derive(Debug, clap::Args)]
pub struct CheckArgs {
    /// The domain file.
    pub domain: PathBuf,
    /// A problem file to check against the domain.
    pub problem: Option<PathBuf>,
}

/// Validate a plan for a problem.
#[derive(Debug, clap::Args)]
pub struct ValidateArgs {
    /// The domain file.
    pub domain: PathBuf,
    /// The problem file.
    pub problem: PathBuf,
    /// The plan file (IPC format).
    pub plan: PathBuf,
}

/// Runs `check`: parses the domain (and problem), runs the semantic checks, prints
/// warnings to stderr and one summary line to stdout.
pub fn run_check(args: CheckArgs) -> u8 {
    match check(&args) {
        Ok(summary) => {
            println!("{summary}");
            exit::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            exit::of_pddl_error(&e)
        }
    }
}

fn check(args: &CheckArgs) -> Result<String, pddl::Error> {
    let domain_file = args.domain.display().to_string();
    let domain = pddl::parse_domain_file(&args.domain)?;
    let mut warnings = pddl::check::check_domain_in(&domain, &domain_file)?;
    let mut summary = format!(
        "ok: domain {}: {} types, {} predicates, {} actions",
        domain.name,
        domain.types.len(),
        domain.predicates.len(),
        domain.actions.len()
    );
    if let Some(problem_path) = &args.problem {
        let problem_file = problem_path.display().to_string();
        let problem = pddl::parse_problem_file(problem_path)?;
        warnings = pddl::check::check_problem_in(&domain, &domain_file, &problem, &problem_file)?;
        summary.push_str(&format!(
            "; problem {}: {} objects, {} init facts",
            problem.name,
            problem.objects.len(),
            problem.init.len()
        ));
    }
    for w in &warnings {
        eprintln!("warning: {w}");
    }
    Ok(summary)
}

/// Runs `validate`: exit 0 and `valid, cost N` on stdout for a valid plan; exit 1 and
/// the reason on stdout for an invalid one; exit 2 and `error: FILE:LINE:COL: message` on
/// stderr for unreadable or inconsistent input.
pub fn run_validate(args: ValidateArgs) -> u8 {
    let report = match validate(&args) {
        Ok(report) => report,
        Err((code, message)) => {
            eprintln!("error: {message}");
            return code;
        }
    };
    println!("{report}");
    if report.is_valid() {
        exit::SUCCESS
    } else {
        exit::NEGATIVE
    }
}

fn validate(args: &ValidateArgs) -> Result<validate::Report, (u8, String)> {
    let bad = exit::pddl_failure;
    let domain_file = args.domain.display().to_string();
    let problem_file = args.problem.display().to_string();
    let domain = pddl::parse_domain_file(&args.domain).map_err(bad)?;
    let problem = pddl::parse_problem_file(&args.problem).map_err(bad)?;
    let plan = pddl::parse_plan_file(&args.plan).map_err(bad)?;
    let warnings = pddl::check::check_problem_in(&domain, &domain_file, &problem, &problem_file)
        .map_err(bad)?;
    for w in &warnings {
        eprintln!("warning: {w}");
    }
    let validator = validate::Validator::new(&domain, &problem).map_err(|e| {
        let file = match e.part {
            validate::Part::Domain => &domain_file,
            _ => &problem_file,
        };
        // Quantifiers too large to evaluate are a limit of the validator, not an error.
        let code = match e.kind {
            validate::ErrorKind::TooLarge(_) => exit::UNSUPPORTED,
            _ => exit::BAD_INPUT,
        };
        let message = if e.span.is_synthetic() {
            format!("{file}: {}", e.kind)
        } else {
            format!("{file}:{}:{}: {}", e.span.line, e.span.col, e.kind)
        };
        (code, message)
    })?;
    Ok(validator.validate(&plan))
}
