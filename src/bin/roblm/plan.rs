//! `roblm plan`: plans a household request end to end and prints the context, the
//! subgoals, each sub-plan and the final validated plan (or, with `--json`, what a robot
//! executes). Exit 0 when the request is achieved, 1 when not (with the reason), 2 on bad
//! input, 3 when the model needs the `lm` feature, 4 when an external solver fails.

use std::path::PathBuf;
use std::time::Duration;

use roblm::alfred::{Library, Trajectory};
use roblm::pipeline::{
    AlfredWorld, ContextMode, GoalSource, PddlWorld, PlanBudget, PlanReport, PlanRequest, Planner,
    PlannerOptions, SceneWorld, World,
};
use roblm::scene::from_pddl::{decode_location, scene_from_problem};
use roblm::scene::{Knowledge, Scene};
use serde_json::json;

use crate::exit;
use crate::setup::{
    context_mode, load_proposer, make_solver, planning_context, ChosenModels, Decode, Failure,
    SelectionChoice, SolverChoice,
};

/// Plan a household request end to end.
///
/// The model is a folder trained with `roblm train` (feature `lm`), or `rules` for the
/// keyword-based proposer, which needs no language model.
#[derive(Debug, clap::Args)]
pub struct PlanArgs {
    /// Model folder (config.json, model.safetensors, tokenizer.json), or `rules`.
    #[arg(long, value_name = "DIR")]
    pub model: String,
    /// The scene and start state: an ALFRED trajectory (`traj_data.json`).
    #[arg(
        long,
        value_name = "TRAJ_DATA_JSON",
        required_unless_present_any = ["problem", "scene"]
    )]
    pub traj: Option<PathBuf>,
    /// Floor-plan layouts for `--traj`.
    #[arg(long, value_name = "DIR", requires = "traj")]
    pub layouts: Option<PathBuf>,
    /// A household-domain PDDL domain (with `--problem`).
    #[arg(long, value_name = "D", requires = "problem", conflicts_with = "traj")]
    pub domain: Option<PathBuf>,
    /// A PDDL problem of the household domain.
    #[arg(long, value_name = "P", requires = "domain", conflicts_with = "traj")]
    pub problem: Option<PathBuf>,
    /// A scene JSON (the documented form: nodes with parents and states, optionally a
    /// navigation graph): alone, the scene and start state planned in with the household
    /// domain; with `--problem`, the geometry of that problem's context.
    #[arg(long, value_name = "S.json", conflicts_with = "traj")]
    pub scene: Option<PathBuf>,
    /// The request ("put a washed apple on the table"); default with `--traj`: its first annotation.
    #[arg(long, value_name = "TEXT")]
    pub goal: Option<String>,
    /// The user's first step instruction ("walk to the microwave"), which refines the
    /// graph context to the paths through the place it names.
    #[arg(long, value_name = "TEXT")]
    pub instruction: Option<String>,
    /// The context the model reads: none, scene, graph or full (default: the model's own).
    #[arg(long, value_name = "MODE")]
    pub context: Option<String>,
    /// The solver for the subgoals.
    #[arg(long, value_enum, default_value = "native")]
    pub solver: SolverChoice,
    /// Give a solver that grounds problems itself (`fast-downward`) each subgoal's whole
    /// problem, not the problem cut down to the objects that matter to the subgoal.
    #[arg(long)]
    pub full_sub_problems: bool,
    /// Give the planner the task's own goal (the trajectory's `pddl_params`, or the
    /// problem's `:goal`) instead of the goal it reads from the request: an oracle, for
    /// comparison. Candidates must reach it and the fallback solves it.
    #[arg(long)]
    pub task_goal: bool,
    /// Candidates (goal and subgoals) to try, best first.
    #[arg(long, default_value_t = 8, value_name = "N", value_parser = crate::args::positive)]
    pub candidates: usize,
    /// GPT-2 decoding: beams (1: greedy decoding, one candidate).
    #[arg(long, default_value_t = 8, value_name = "N", value_parser = crate::args::positive)]
    pub beams: usize,
    /// GPT-2 candidates ranked by their goal first (the probability of all candidates
    /// reading it), then by their own probability.
    #[arg(long)]
    pub rank_by_goal: bool,
    /// Which of the candidates that reach their goal is returned.
    #[arg(long, value_enum, default_value = "best", value_name = "HOW")]
    pub selection: SelectionChoice,
    /// libtorch CPU threads for the GPT-2 (the shipped models' kernels are too small to
    /// share out; more threads only spin, so raise it for a large model only).
    #[arg(long, default_value = "1", value_name = "N", value_parser = crate::args::threads)]
    pub threads: i32,
    /// What evaluates the GPT-2 while it decodes: `cpu` runs the step as plain loops
    /// over the weights (the same proposals, without libtorch's cost per operation),
    /// `torch` through libtorch; `auto` picks `cpu` on the CPU, libtorch on a GPU.
    #[arg(long, value_enum, default_value = "auto", value_name = "BACKEND")]
    pub lm_backend: crate::decode::LmBackend,
    #[command(flatten)]
    pub goal_reader: crate::decode::GoalReaderArgs,
    /// Time limit for the whole request, in seconds (`roblm eval`'s default).
    #[arg(long, default_value = "60", value_name = "SECS", value_parser = crate::args::seconds)]
    pub time_limit: Duration,
    /// Time limit for each solve (a subgoal or the fallback), in seconds (`roblm eval`'s
    /// default).
    #[arg(long, default_value = "30", value_name = "SECS", value_parser = crate::args::seconds)]
    pub solve_time_limit: Duration,
    /// Print what a robot executes as one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// Runs `plan`.
pub fn run(args: PlanArgs) -> u8 {
    match run_inner(&args) {
        Ok(code) => code,
        Err((code, message)) => {
            eprintln!("error: {message}");
            code
        }
    }
}

fn run_inner(args: &PlanArgs) -> Result<u8, Failure> {
    let bad = |m: String| (exit::BAD_INPUT, m);
    if args.goal.as_deref().is_some_and(|g| g.trim().is_empty()) {
        return Err(bad("--goal is empty".into()));
    }
    let mode = context_mode(args.context.as_deref(), &args.model)?;
    let chosen = crate::setup::chosen_models(&args.model, &args.goal_reader)?;
    if args.traj.is_some() {
        return run_traj(args, mode, &chosen);
    }
    if args.problem.is_none() && args.scene.is_some() {
        return run_scene(args, mode, &chosen);
    }
    run_problem(args, mode, &chosen)
}

/// `--scene S.json` alone: the robot's own scene in the household domain; `--json`
/// names every step's arguments as the scene does.
fn run_scene(args: &PlanArgs, mode: ContextMode, chosen: &ChosenModels) -> Result<u8, Failure> {
    let bad = |m: String| (exit::BAD_INPUT, m);
    let Some(path) = &args.scene else {
        return Err(bad("give --scene S.json".into()));
    };
    let goal = args
        .goal
        .clone()
        .ok_or_else(|| bad("--scene needs --goal TEXT".into()))?;
    if args.task_goal {
        return Err(bad("--task-goal: a scene has no task goal".into()));
    }
    let world = SceneWorld::from_json_file(path)
        .map_err(|e| bad(e.to_string()))?
        .with_context(planning_context(&args.model, mode, chosen)?);
    let report = plan_in(&world, args, chosen, goal, None)?;
    finish(
        args,
        chosen,
        &report,
        mode,
        || world.scene_steps(&report.steps),
        json!({ "scene": path.display().to_string() }),
    )
}

/// `--traj T --layouts L`: the rebuilt ALFRED world; `--task-goal` gives the planner its
/// task goal (an oracle).
fn run_traj(args: &PlanArgs, mode: ContextMode, chosen: &ChosenModels) -> Result<u8, Failure> {
    let bad = |m: String| (exit::BAD_INPUT, m);
    let (Some(traj), Some(layouts)) = (&args.traj, &args.layouts) else {
        return Err(bad("--traj needs --layouts DIR".into()));
    };
    let trajectory = Trajectory::load(traj).map_err(|e| bad(e.to_string()))?;
    let goal = match &args.goal {
        Some(g) => g.clone(),
        None => trajectory
            .turk_annotations
            .anns
            .first()
            .map(|a| a.task_desc.trim().to_string())
            .filter(|g| !g.is_empty())
            .ok_or_else(|| bad(format!("{}: no annotation; give --goal", traj.display())))?,
    };
    let mut library = Library::new(layouts);
    let world = library
        .world_of(traj, &trajectory)
        .map_err(|e| bad(e.to_string()))?;
    let world = AlfredWorld::new(world)
        .map_err(|e| bad(e.to_string()))?
        .with_context(planning_context(&args.model, mode, chosen)?);
    let required = if args.task_goal {
        match world.dataset_goal() {
            Some(Ok((_, c))) => Some(c),
            Some(Err(e)) => return Err(bad(format!("--task-goal: {e}"))),
            None => {
                return Err(bad(format!(
                    "--task-goal: {} is unlabelled (no task_type or pddl_params)",
                    traj.display()
                )))
            }
        }
    } else {
        None
    };
    let report = plan_in(&world, args, chosen, goal, required)?;
    let extra = json!({
        "floor_plan": world.episode().world().floor_plan,
        "locations": world.locations_json(&report.steps),
    });
    finish(
        args,
        chosen,
        &report,
        mode,
        || {
            world
                .robot_json(&report.steps)
                .as_array()
                .cloned()
                .unwrap_or_default()
        },
        extra,
    )
}

/// `--domain D --problem P [--scene S.json]`; `--task-goal` gives the planner the
/// problem's own goal.
fn run_problem(args: &PlanArgs, mode: ContextMode, chosen: &ChosenModels) -> Result<u8, Failure> {
    let bad = |m: String| (exit::BAD_INPUT, m);
    let (Some(d), Some(p)) = (&args.domain, &args.problem) else {
        return Err(bad(
            "give --traj and --layouts, or --domain and --problem".into()
        ));
    };
    let goal = args
        .goal
        .clone()
        .ok_or_else(|| bad("--problem needs --goal TEXT".into()))?;
    let domain = roblm::pddl::parse_domain_file(d).map_err(exit::pddl_failure)?;
    let problem = roblm::pddl::parse_problem_file(p).map_err(exit::pddl_failure)?;
    let scene = match &args.scene {
        Some(s) => Some(Scene::from_json_file(s).map_err(|e| bad(e.to_string()))?),
        None => scene_from_problem(&problem, Knowledge::builtin(), &p.display().to_string()).ok(),
    };
    let world = PddlWorld::new(domain, problem, scene)
        .map_err(|e| bad(e.to_string()))?
        .with_context(planning_context(&args.model, mode, chosen)?);
    let required = args.task_goal.then(|| world.problem_goal().clone());
    let report = plan_in(&world, args, chosen, goal, required)?;
    let actions = || {
        report
            .steps
            .iter()
            .map(|s| {
                let pose = s.args.iter().find_map(|a| decode_location(a.as_str()));
                json!({
                    "action": s.action.original(),
                    "args": s.args.iter().map(|a| a.original().to_string()).collect::<Vec<_>>(),
                    "pose": pose.map(|g| json!({"x": g.x as f64 * 0.25, "z": g.z as f64 * 0.25, "rotation": g.yaw(), "horizon": g.horizon})),
                    "pddl": s.to_string(),
                })
            })
            .collect()
    };
    let mut locations = serde_json::Map::new();
    for a in report.steps.iter().flat_map(|s| &s.args) {
        if let Some(g) = decode_location(a.as_str()) {
            locations.insert(
                a.original().to_string(),
                json!({"x": g.x as f64 * 0.25, "z": g.z as f64 * 0.25, "rotation": g.yaw(), "horizon": g.horizon}),
            );
        }
    }
    let extra = json!({ "locations": locations });
    finish(args, chosen, &report, mode, actions, extra)
}

fn plan_in<W: World>(
    world: &W,
    args: &PlanArgs,
    chosen: &ChosenModels,
    sentence: String,
    required: Option<roblm::pddl::ast::Condition>,
) -> Result<PlanReport, Failure> {
    crate::models::set_lm_threads(args.threads);
    let proposer = load_proposer(
        &args.model,
        Decode {
            beams: args.beams,
            rank_by_goal: args.rank_by_goal,
            sampling: None,
            threads: args.threads,
            backend: args.lm_backend,
        },
        &args.goal_reader,
        chosen,
    )?;
    let solver = make_solver(args.solver)?;
    let planner = Planner::from_boxes(proposer, solver).with_options(
        PlannerOptions::default()
            .with_candidates(args.candidates)
            .with_selection(args.selection.into())
            .with_pruning(!args.full_sub_problems),
    );
    let budget = PlanBudget::unlimited()
        .with_total(args.time_limit)
        .with_per_solve(args.solve_time_limit);
    let mut request = PlanRequest::new(sentence).budget(budget);
    request.instruction = args.instruction.clone();
    if let Some(goal) = required {
        request = request.require_goal(goal);
    }
    planner
        .plan(world, &request)
        .map_err(|e| (exit::EXTERNAL, e.to_string()))
}

fn finish(
    args: &PlanArgs,
    chosen: &ChosenModels,
    report: &PlanReport,
    mode: ContextMode,
    actions: impl Fn() -> Vec<serde_json::Value>,
    extra: serde_json::Value,
) -> Result<u8, Failure> {
    // Which reader re-ranked the candidates, which model read the goals.
    let folder =
        |f: &Option<crate::setup::ChosenFolder>| f.as_ref().map(|f| f.dir.display().to_string());
    let (reader, goal_model) = (folder(&chosen.reader), folder(&chosen.goal_model));
    if args.json {
        let mut out = robot_json(report, actions());
        if let Some(o) = out.as_object_mut() {
            if let serde_json::Value::Object(e) = extra {
                o.extend(e);
            }
            o.insert("goal_reader".into(), json!(reader));
            o.insert("goal_model".into(), json!(goal_model));
        }
        println!("{out}");
    } else {
        print!(
            "{}",
            text(report, mode, reader.as_deref(), goal_model.as_deref())
        );
    }
    if report.achieved() {
        Ok(exit::SUCCESS)
    } else {
        eprintln!(
            "not achieved: {}",
            report.failure_reason().unwrap_or_default()
        );
        Ok(exit::NEGATIVE)
    }
}

fn text(
    report: &PlanReport,
    mode: ContextMode,
    reader: Option<&str>,
    goal_model: Option<&str>,
) -> String {
    use std::fmt::Write as _;
    let mut out = String::new();
    let _ = writeln!(out, "request: {}", report.sentence);
    if let Some(goal_model) = goal_model {
        let _ = writeln!(out, "goals read by {goal_model}");
    }
    if let Some(reader) = reader {
        let _ = writeln!(out, "candidates re-ranked by goal reader {reader}");
    }
    let context = match (&report.context_refusal, report.context.is_empty()) {
        (Some(why), true) => format!("- ({why})"),
        (None, true) => "-".to_string(),
        (_, false) => report.context.clone(),
    };
    let _ = writeln!(out, "context ({mode}): {context}");
    for (k, p) in report.proposals.iter().enumerate() {
        let _ = writeln!(out, "proposal {k} (score {:.3}): {}", p.score, p.text);
    }
    let _ = writeln!(
        out,
        "goal read: {}",
        report
            .read_goal
            .as_ref()
            .map_or("-".to_string(), |g| g.to_string())
    );
    // Consecutive candidates refused for the same reason share one line ("proposals 0-7
    // failed: goal refused: ..."): the reason is the goal's, not the candidate's.
    let mut refused: Option<(usize, usize, String)> = None;
    let flush = |out: &mut String, refused: &mut Option<(usize, usize, String)>| {
        if let Some((first, last, why)) = refused.take() {
            let _ = if first == last {
                writeln!(out, "proposal {first} failed: {why}")
            } else {
                writeln!(out, "proposals {first}-{last} failed: {why}")
            };
        }
    };
    for a in &report.attempts {
        if let Some(f) = &a.failure {
            let why = f.describe(&a.proposal.subgoals);
            match &mut refused {
                Some((_, last, same)) if *same == why && *last + 1 == a.index => *last = a.index,
                _ => {
                    flush(&mut out, &mut refused);
                    refused = Some((a.index, a.index, why));
                }
            }
        } else {
            flush(&mut out, &mut refused);
            if let Some(d) = a.detour {
                let _ = writeln!(
                    out,
                    "proposal {} reached the goal with {d} detour step(s)",
                    a.index
                );
            }
        }
    }
    flush(&mut out, &mut refused);
    let _ = writeln!(out, "subgoals:");
    for (i, s) in report.subgoals.iter().enumerate() {
        let _ = writeln!(out, "  {i}. {s}");
    }
    let _ = writeln!(out, "sub-plans:");
    for p in &report.sub_plans {
        let name = p
            .subgoal
            .as_ref()
            .map_or("task goal (fallback)".to_string(), |s| s.to_string());
        let pruned = p.pruned.map_or(String::new(), |s| {
            format!(", {} of {} objects", s.kept_objects, s.total_objects)
        });
        let _ = writeln!(
            out,
            "  {name}: {}, {} actions, cost {}, {} expanded, {:.3} s{pruned}",
            p.outcome,
            p.steps.len(),
            p.cost,
            p.stats.expanded,
            p.stats.total_s
        );
        for s in &p.steps {
            let _ = writeln!(out, "    {s}");
        }
    }
    if report.achieved() {
        let checked = match report.goal_source {
            GoalSource::Read => "the goal read",
            GoalSource::Given => "the task goal given (oracle)",
            _ => "its subgoals only",
        };
        let _ = writeln!(
            out,
            "plan (validated against {checked}, {} actions, cost {}, {}):",
            report.steps.len(),
            report.cost,
            report.path.describe()
        );
        for (i, s) in report.steps.iter().enumerate() {
            let _ = writeln!(out, "  {:>2}. {s}", i + 1);
        }
    }
    let t = &report.timings;
    let _ = writeln!(
        out,
        "{} in {:.3} s (context {:.3}, proposals {:.3}, solving {:.3}, validation {:.3})",
        report.status.name(),
        t.total_s,
        t.context_s,
        t.propose_s,
        t.solve_s,
        t.validate_s
    );
    out
}

fn robot_json(report: &PlanReport, actions: Vec<serde_json::Value>) -> serde_json::Value {
    json!({
        "request": report.sentence,
        "read_goal": report.read_goal.as_ref().map(|g| g.to_string()),
        "goal_source": report.goal_source.name(),
        "achieved": report.achieved(),
        "reason": report.failure_reason(),
        "path": report.path.describe(),
        "context": report.context,
        "context_refusal": report.context_refusal,
        "subgoals": report.subgoals.iter().map(|s| s.to_string()).collect::<Vec<_>>(),
        "cost": report.cost,
        "detour": report.detour,
        "actions": actions,
        "timings": report.to_json()["timings"].clone(),
    })
}
