//! `roblm eval`: evaluates the planner on an ALFRED split and prints the paper's metrics
//! as markdown tables (or, with `--json`, one JSON object); `--plot` draws the accuracies
//! per task type as grouped SVG bars. Progress goes to stderr. Exit 0 with the report, 2
//! on bad input, 3 when the model needs the `lm` feature, 4 when a solver fails.

use std::path::PathBuf;
use std::time::Duration;

use roblm::pipeline::eval::{evaluate_split_jobs, EvalOptions, EvalReport};
use roblm::pipeline::plot::plot_reports;
use roblm::pipeline::{Planner, PlannerOptions};
use roblm::search::SearchConfig;
use roblm::solver::fast_downward::FastDownward;
use roblm::solver::native::NativeSolver;
use roblm::SymbolicSolver;

use crate::exit;
use crate::setup::{
    context_mode, load_proposer, make_solver, planning_context, Decode, Failure, Sampling,
    SelectionChoice, SolverChoice,
};

/// Evaluate the planner on an ALFRED split.
///
/// Every annotation of every trajectory (or of `--limit` trajectories spread over the
/// split) is one sample: its goal sentence is planned for in the rebuilt world as a robot
/// would be asked, the planner reading the goal itself; afterwards the returned plan is
/// validated against the trajectory's task goal (`pddl_params`), which scores it.
/// `--oracle-goal` gives the planner that goal instead (an oracle, labelled so). An
/// unlabelled split (ALFRED's tests_seen, tests_unseen) reports how many requests got a
/// plan serving the goal read, and why the others did not. The baselines solve each
/// trajectory's whole task goal once.
#[derive(Debug, clap::Args)]
pub struct EvalArgs {
    /// Model folder (config.json, model.safetensors, tokenizer.json), or `rules`.
    #[arg(long, value_name = "DIR", required_unless_present = "plot_only")]
    pub model: Option<String>,
    /// The split folder (`.../json_2.1.0/valid_seen`).
    #[arg(long, value_name = "SPLIT_DIR", required_unless_present = "plot_only")]
    pub split: Option<PathBuf>,
    /// Floor-plan layouts.
    #[arg(long, value_name = "DIR", required_unless_present = "plot_only")]
    pub layouts: Option<PathBuf>,
    /// The context the model reads: none, scene, graph or full (default: the model's own).
    #[arg(long, value_name = "MODE")]
    pub context: Option<String>,
    /// The context's target from `pddl_params` instead of the goal sentence (oracle).
    #[arg(long)]
    pub oracle_target: bool,
    /// Give the planner each trajectory's task goal instead of the goal it reads
    /// (oracle): candidates must reach it and the fallback solves it.
    #[arg(long)]
    pub oracle_goal: bool,
    /// Give each request its annotation's first step instruction too ("walk to the
    /// microwave"): the graph context keeps the paths through the place it names.
    #[arg(long)]
    pub first_instruction: bool,
    /// Only the trajectories a training run holds out for validation (a stable 5% of a
    /// labelled split: scenes' requests the models never trained on).
    #[arg(long)]
    pub held_out: bool,
    /// The solver for the subgoals.
    #[arg(long, value_enum, default_value = "native")]
    pub solver: SolverChoice,
    /// Whole-task baselines, comma-separated: native, fast-downward, or none (default:
    /// native, and fast-downward when it is installed).
    #[arg(long, value_name = "LIST")]
    pub baselines: Option<String>,
    /// At most N trajectories, spread evenly over the split (all their annotations).
    #[arg(long, value_name = "N")]
    pub limit: Option<usize>,
    /// Candidates (goal and subgoals) to try per sample, best first.
    #[arg(long, default_value_t = 8, value_name = "N", value_parser = crate::args::positive)]
    pub candidates: usize,
    /// Which of the candidates that reach their goal is returned.
    #[arg(long, value_enum, default_value = "best", value_name = "HOW")]
    pub selection: SelectionChoice,
    /// Give a solver that grounds problems itself (`fast-downward`) each subgoal's whole
    /// problem, not the problem cut down to the objects that matter to the subgoal.
    #[arg(long)]
    pub full_sub_problems: bool,
    /// Time limit for each sample's planning request, in seconds.
    #[arg(long, default_value = "60", value_name = "SECS", value_parser = crate::args::seconds)]
    pub time_limit: Duration,
    /// Time limit for each solve (subgoal, fallback, baseline), in seconds.
    #[arg(long, default_value = "30", value_name = "SECS", value_parser = crate::args::seconds)]
    pub solve_time_limit: Duration,
    /// Print the report as one JSON object instead of markdown.
    #[arg(long)]
    pub json: bool,
    /// Also write the JSON report to this file.
    #[arg(long, value_name = "FILE.json")]
    pub out: Option<PathBuf>,
    /// Also write one JSON line per sample to this file: goal, expert and candidate plans,
    /// why candidates missed, how it ended. It grows in a temporary file beside it during
    /// the run (`.FILE.XXXXXX.tmp`) and takes its name when the run ends.
    #[arg(long, value_name = "FILE.jsonl")]
    pub samples: Option<PathBuf>,
    /// Draw accuracies per task type as grouped bars into this SVG file.
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,
    /// Earlier JSON reports (`--out`) to draw beside this one (repeatable).
    #[arg(long, value_name = "FILE.json", requires = "plot")]
    pub plot_with: Vec<PathBuf>,
    /// Only draw the `--plot-with` reports into `--plot`; evaluate nothing.
    #[arg(long, requires = "plot")]
    pub plot_only: bool,
    /// libtorch CPU threads for the GPT-2 (see `roblm plan --help`), in each worker.
    #[arg(long, default_value = "1", value_name = "N", value_parser = crate::args::threads)]
    pub threads: i32,
    /// What evaluates the GPT-2 while it decodes: `cpu` runs the step as plain loops
    /// over the weights (the same proposals, without libtorch's cost per operation),
    /// `torch` through libtorch; `auto` picks `cpu` on the CPU, libtorch on a GPU.
    #[arg(long, value_enum, default_value = "auto", value_name = "BACKEND")]
    pub lm_backend: crate::decode::LmBackend,
    #[command(flatten)]
    pub goal_reader: crate::decode::GoalReaderArgs,
    /// Worker threads, each with its own proposer (the model loaded once per worker) and
    /// solver; trajectories are shared out and the results are those of one worker.
    /// Default: the machine's CPUs.
    #[arg(long, value_name = "N", value_parser = crate::args::threads)]
    pub jobs: Option<i32>,
    /// GPT-2 decoding: beams per sample (1: greedy decoding, one candidate).
    #[arg(long, default_value_t = 8, value_name = "N", value_parser = crate::args::positive)]
    pub beams: usize,
    /// GPT-2 decoding by sampling instead of beams, as the paper's Table 3: `top-k=K`,
    /// `top-p=P`, both (`top-k=K,top-p=P`) or `all`. Each request draws
    /// `--num-samples` sequences from `--seed`, so a run is reproducible; distinct ones
    /// are ranked by probability.
    #[arg(long, value_name = "top-k=K|top-p=P", conflicts_with = "beams", value_parser = crate::args::sample_spec)]
    pub sample: Option<crate::args::SampleSpec>,
    /// Sampling temperature (with `--sample`).
    #[arg(long, default_value_t = 1.0, value_name = "T", requires = "sample", value_parser = crate::args::positive_number)]
    pub temperature: f64,
    /// Sequences sampled per request (with `--sample`; default: `--candidates`).
    #[arg(long, value_name = "N", requires = "sample", value_parser = crate::args::positive)]
    pub num_samples: Option<usize>,
    /// Seed of the sampler (with `--sample`).
    #[arg(long, default_value_t = 0, value_name = "S", requires = "sample")]
    pub seed: u64,
    /// GPT-2 candidates ranked by their goal first (see `roblm plan --help`).
    #[arg(long)]
    pub rank_by_goal: bool,
    /// No progress lines on stderr.
    #[arg(long, short)]
    pub quiet: bool,
}

/// The per-sample log of `--samples`: JSON lines into the output writer's temporary file
/// beside `FILE`, which takes the name `FILE` at the end, so a finished file is never a
/// partial one (and an interrupted run leaves neither).
struct SampleLog {
    path: PathBuf,
    out: std::io::BufWriter<roblm::output::Output>,
}

impl SampleLog {
    fn create(path: &std::path::Path) -> Result<Self, Failure> {
        let out = roblm::output::Output::create(path).map_err(|e| {
            (
                exit::BAD_INPUT,
                format!("--samples {}: {e}", path.display()),
            )
        })?;
        Ok(SampleLog {
            path: path.to_path_buf(),
            out: std::io::BufWriter::new(out),
        })
    }

    fn write(&mut self, outcomes: &[roblm::pipeline::eval::SampleOutcome]) -> Result<(), String> {
        use std::io::Write as _;
        for outcome in outcomes {
            writeln!(self.out, "{}", outcome.to_json())
                .map_err(|e| format!("--samples {}: {e}", self.path.display()))?;
        }
        self.out
            .flush()
            .map_err(|e| format!("--samples {}: {e}", self.path.display()))
    }

    fn finish(self) -> Result<(), String> {
        let SampleLog { path, out } = self;
        let error = |e: std::io::Error| format!("--samples {}: {e}", path.display());
        out.into_inner()
            .map_err(|e| error(e.into_error()))?
            .commit()
            .map_err(error)
    }
}

/// Runs `eval`.
pub fn run(args: EvalArgs) -> u8 {
    match run_inner(&args) {
        Ok(code) => code,
        Err((code, message)) => {
            eprintln!("error: {message}");
            code
        }
    }
}

fn baselines(arg: Option<&str>) -> Result<Vec<Box<dyn SymbolicSolver>>, Failure> {
    let Some(list) = arg else {
        let mut out: Vec<Box<dyn SymbolicSolver>> =
            vec![Box::new(NativeSolver::new(SearchConfig::default()))];
        match FastDownward::discover() {
            Ok(fd) => out.push(Box::new(fd)),
            Err(e) => eprintln!("note: no fast-downward baseline ({e})"),
        }
        return Ok(out);
    };
    let mut out = Vec::new();
    for name in list.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        match name {
            "none" => {}
            "native" => out.push(make_solver(SolverChoice::Native)?),
            "fast-downward" => out.push(make_solver(SolverChoice::FastDownward)?),
            other => {
                return Err((
                    exit::BAD_INPUT,
                    format!("--baselines: unknown solver `{other}` (native, fast-downward, none)"),
                ))
            }
        }
    }
    Ok(out)
}

/// Draws `reports` into `path` through the output writer.
fn plot(path: &std::path::Path, reports: &[EvalReport]) -> Result<(), Failure> {
    let bad = |m: String| (exit::BAD_INPUT, m);
    roblm::output::write_with(path, |file| {
        plot_reports(file, reports).map_err(|e| std::io::Error::other(e.to_string()))
    })
    .map_err(|e: std::io::Error| bad(format!("{}: {e}", path.display())))
}

fn read_report(path: &PathBuf) -> Result<EvalReport, Failure> {
    let bad = |m: String| (exit::BAD_INPUT, format!("{}: {m}", path.display()));
    let text = roblm::input::read_text(path, roblm::input::MAX_INPUT_BYTES)
        .map_err(|e| bad(e.to_string()))?;
    serde_json::from_str(&text).map_err(|e| bad(e.to_string()))
}

fn run_inner(args: &EvalArgs) -> Result<u8, Failure> {
    let bad = |m: String| (exit::BAD_INPUT, m);
    let earlier = args
        .plot_with
        .iter()
        .map(read_report)
        .collect::<Result<Vec<_>, _>>()?;
    if args.plot_only {
        let Some(path) = &args.plot else {
            return Err(bad("--plot-only needs --plot FILE.svg".into()));
        };
        plot(path, &earlier)?;
        return Ok(exit::SUCCESS);
    }
    let (Some(model), Some(split), Some(layouts)) = (&args.model, &args.split, &args.layouts)
    else {
        return Err(bad("give --model, --split and --layouts".into()));
    };
    if !split.is_dir() {
        return Err(bad(format!("--split {}: no such folder", split.display())));
    }
    if !layouts.is_dir() {
        return Err(bad(format!(
            "--layouts {}: no such folder",
            layouts.display()
        )));
    }
    let mode = context_mode(args.context.as_deref(), model)?;
    crate::models::set_lm_threads(args.threads);
    let decode = Decode {
        beams: args.beams,
        rank_by_goal: args.rank_by_goal,
        sampling: args.sample.map(|spec| Sampling {
            spec,
            temperature: args.temperature,
            num_samples: args.num_samples.unwrap_or(args.candidates),
            seed: args.seed,
        }),
        threads: args.threads,
        backend: args.lm_backend,
    };
    let jobs = args.jobs.map_or_else(
        || std::thread::available_parallelism().map_or(1, |n| n.get()),
        |n| n.max(1) as usize,
    );
    let chosen = crate::setup::chosen_models(model, &args.goal_reader)?;
    let mut planners = (0..jobs)
        .map(|_| {
            Ok(Planner::from_boxes(
                load_proposer(model, decode, &args.goal_reader, &chosen)?,
                make_solver(args.solver)?,
            )
            .with_options(
                PlannerOptions::default()
                    .with_candidates(args.candidates)
                    .with_selection(args.selection.into())
                    .with_pruning(!args.full_sub_problems),
            ))
        })
        .collect::<Result<Vec<_>, Failure>>()?;
    let baselines = baselines(args.baselines.as_deref())?;
    let options = EvalOptions {
        context: mode,
        oracle_target: args.oracle_target,
        oracle_goal: args.oracle_goal,
        held_out: args.held_out,
        first_instruction: args.first_instruction,
        limit: args.limit,
        sample_time: Some(args.time_limit),
        solve_time: Some(args.solve_time_limit),
        cancel: None,
        context_source: planning_context(model, mode, &chosen)?,
    };
    // Earlier outputs go first: a run that fails leaves none that look like its own.
    for p in args.out.iter().chain(&args.samples).chain(&args.plot) {
        roblm::output::discard(p).map_err(|e| bad(format!("{}: {e}", p.display())))?;
    }
    let refs: Vec<&dyn SymbolicSolver> = baselines.iter().map(|b| b.as_ref()).collect();
    let quiet = args.quiet;
    let mut sample_log = args.samples.as_deref().map(SampleLog::create).transpose()?;
    let mut log_error = None;
    let mut progress = |p: &roblm::pipeline::eval::Progress| {
        if !quiet {
            eprintln!("{p}");
        }
        if let Some(log) = sample_log.as_mut() {
            if let Err(e) = log.write(&p.outcomes) {
                log_error.get_or_insert(e);
            }
        }
    };
    let mut report = evaluate_split_jobs(
        split,
        layouts,
        &mut planners,
        &refs,
        &options,
        &mut progress,
    )
    .map_err(|e| match e {
        roblm::pipeline::Error::Eval(m) => (exit::BAD_INPUT, m),
        other => (exit::EXTERNAL, other.to_string()),
    })?;
    if let Some(e) = log_error {
        return Err(bad(e));
    }
    if let Some(log) = sample_log {
        log.finish().map_err(bad)?;
    }
    report.model = model.clone();
    if model != "rules" {
        report.decoding = decode.describe();
    }
    if let Some(goal_model) = &chosen.goal_model {
        report.decoding = format!(
            "{}, goals read by {} ({} goals, {} plans each)",
            report.decoding,
            goal_model.dir.display(),
            args.goal_reader.goal_model_goals,
            args.goal_reader.goal_model_plans
        );
    }
    if let Some(reader) = &chosen.reader {
        let reranked = format!(
            "re-ranked by goal reader {} (weight {})",
            reader.dir.display(),
            args.goal_reader.goal_reader_weight
        );
        report.decoding = if report.decoding.is_empty() {
            reranked
        } else {
            format!("{}, {reranked}", report.decoding)
        };
    }
    if let Some(path) = &args.out {
        let text = serde_json::to_string_pretty(&report.to_json()).unwrap_or_default();
        roblm::output::write(path, (text + "\n").as_bytes())
            .map_err(|e| bad(format!("{}: {e}", path.display())))?;
    }
    if let Some(path) = &args.plot {
        let mut all = earlier;
        all.push(report.clone());
        plot(path, &all)?;
    }
    if args.json {
        println!("{}", report.to_json());
    } else {
        print!("{}", report.to_markdown());
    }
    Ok(exit::SUCCESS)
}
