//! `roblm graph2nl`: prints the Graph2NL context of a scene, and nothing else, on stdout.
//!
//! Exit codes: 0 with the text; 1 when the target is not in the scene, no path of at
//! most `--depth` edges reaches it, or the goal names no type (the answer, such as `no
//! sofa in this scene`, is printed on stdout); 2 on bad input; 3 when the input kind is
//! not supported by this build.

use std::path::{Path, PathBuf};

use roblm::graph2nl::describe::{full_context, scene_context, Describer};
use roblm::graph2nl::{DescribeOptions, Form, TargetMatch, TargetTable};
use roblm::scene::from_pddl::scene_from_problem;
use roblm::scene::{GraphOptions, Knowledge, Scene, SceneGraph};

use crate::exit;

/// Which context to print.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ContextArg {
    /// The paths from the agent to the target's instances.
    Graph,
    /// Every instance with its relation to the agent.
    Full,
    /// The types present.
    Scene,
}

/// Describe a scene as Graph2NL text.
///
/// SCENE is a scene JSON (`{"room", "agent": {"position", "yaw"}, "nodes": [...]}`), an
/// ALFRED `traj_data.json` (with --layouts) or an ALFRED-style PDDL problem whose object
/// names encode coordinates.
#[derive(Debug, clap::Args)]
pub struct Graph2nlArgs {
    /// The scene: scene JSON, ALFRED traj_data.json, or PDDL problem.
    pub scene: PathBuf,
    /// The target type (any case: `SoapBar`, `soapbar`).
    #[arg(long, conflicts_with = "goal")]
    pub target: Option<String>,
    /// A goal sentence; the target is the type it names.
    #[arg(long)]
    pub goal: Option<String>,
    /// Condensed symbols (`fnk sink`) instead of words (`closer below left sink`).
    #[arg(long)]
    pub condensed: bool,
    /// The most edges on a path.
    #[arg(long, default_value_t = 2)]
    pub depth: usize,
    /// No domain knowledge: the agent connects to every node, nothing else.
    #[arg(long)]
    pub no_knowledge: bool,
    /// Objects whose receptacle is known (a traj_data.json's placement, a scene JSON's
    /// `parent`) hang from it alone.
    #[arg(long)]
    pub placement: bool,
    /// After a sliceable target's lines, the knives' lines (the tools slicing needs).
    #[arg(long)]
    pub tools: bool,
    /// Which context to print.
    #[arg(long, value_enum, default_value = "graph")]
    pub context: ContextArg,
    /// ALFRED floor-plan layouts folder (for a traj_data.json SCENE).
    #[arg(long)]
    pub layouts: Option<PathBuf>,
    /// A knowledge CSV to use instead of the built-in AI2-THOR table.
    #[arg(long)]
    pub knowledge: Option<PathBuf>,
}

/// Why the command stops without the text.
enum Stop {
    /// A negative answer, printed on stdout.
    Answer(String),
    /// Bad input.
    Bad(String),
}

/// Runs `graph2nl`.
pub fn run(args: Graph2nlArgs) -> u8 {
    match describe(&args) {
        Ok(text) => {
            println!("{text}");
            exit::SUCCESS
        }
        Err(Stop::Answer(text)) => {
            println!("{text}");
            exit::NEGATIVE
        }
        Err(Stop::Bad(e)) => {
            eprintln!("error: {e}");
            exit::BAD_INPUT
        }
    }
}

fn describe(args: &Graph2nlArgs) -> Result<String, Stop> {
    let loaded;
    let knowledge = match &args.knowledge {
        Some(path) => {
            loaded = Knowledge::from_path(path).map_err(|e| Stop::Bad(e.to_string()))?;
            &loaded
        }
        None => Knowledge::builtin(),
    };
    let scene = load_scene(&args.scene, args.layouts.as_deref(), knowledge)?;
    let options = GraphOptions {
        knowledge: !args.no_knowledge,
        placement: args.placement,
        ..GraphOptions::default()
    };
    let graph = SceneGraph::build(&scene, knowledge, &options);
    let form = if args.condensed {
        Form::Condensed
    } else {
        Form::Verbose
    };
    match args.context {
        ContextArg::Scene => return Ok(scene_context(&graph)),
        ContextArg::Full => return Ok(full_context(&graph, form)),
        ContextArg::Graph => {}
    }
    let target = match (&args.target, &args.goal) {
        (Some(t), _) => {
            if !graph.contains_type(t) {
                return Err(Stop::Answer(format!(
                    "no {} in this scene",
                    t.to_ascii_lowercase()
                )));
            }
            t.clone()
        }
        (None, Some(goal)) => {
            let present: Vec<&str> = scene.nodes.iter().map(|n| n.type_name.as_str()).collect();
            match roblm::graph2nl::target::find_target_with(
                goal,
                &present,
                TargetTable::builtin(),
                knowledge,
            ) {
                TargetMatch::Found { type_name, .. } => type_name,
                other => return Err(Stop::Answer(other.to_string())),
            }
        }
        (None, None) => {
            return Err(Stop::Bad(
                "the graph context needs --target TYPE or --goal TEXT".to_owned(),
            ))
        }
    };
    let describe_options = DescribeOptions {
        form,
        depth: args.depth,
    };
    let target = target.to_ascii_lowercase();
    let mut types = vec![target.as_str()];
    if args.tools {
        types.extend(roblm::pipeline::tools_for(&target, knowledge));
    }
    let mut out = String::new();
    Describer::new().describe_targets_into(&graph, &types, &describe_options, &mut out);
    // An empty frame says nothing: the target is there, but no path is short enough.
    if !out.contains('\n') {
        let edges = if args.depth == 1 { "edge" } else { "edges" };
        return Err(Stop::Answer(format!(
            "no path of at most {} {edges} from the agent to a {target} (try a larger --depth)",
            args.depth
        )));
    }
    Ok(out)
}

/// What a SCENE file holds.
#[derive(Debug, PartialEq, Eq)]
enum Input {
    Pddl,
    Trajectory,
    SceneJson,
}

fn kind_of(path: &Path, text: &str) -> Input {
    let start = text.trim_start();
    if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("pddl"))
        || start.starts_with('(')
        || start.starts_with(';')
    {
        return Input::Pddl;
    }
    match serde_json::from_str::<serde_json::Value>(text) {
        Ok(v)
            if v.get("turk_annotations").is_some() || v.pointer("/scene/floor_plan").is_some() =>
        {
            Input::Trajectory
        }
        _ => Input::SceneJson,
    }
}

fn load_scene(path: &Path, layouts: Option<&Path>, knowledge: &Knowledge) -> Result<Scene, Stop> {
    let file = path.display().to_string();
    let text = roblm::input::read_text(path, roblm::input::MAX_INPUT_BYTES)
        .map_err(|e| Stop::Bad(format!("{file}: {e}")))?;
    match kind_of(path, &text) {
        Input::Pddl => {
            let problem =
                roblm::pddl::parse_problem(&text, &file).map_err(|e| Stop::Bad(e.to_string()))?;
            scene_from_problem(&problem, knowledge, &file).map_err(|e| Stop::Bad(e.to_string()))
        }
        Input::SceneJson => {
            Scene::from_json_str(&text, &file).map_err(|e| Stop::Bad(e.to_string()))
        }
        Input::Trajectory => {
            let layouts = layouts.ok_or_else(|| {
                Stop::Bad(format!(
                    "{file}: an ALFRED trajectory needs --layouts DIR (the floor-plan layouts)"
                ))
            })?;
            let world = roblm::alfred::Library::new(layouts)
                .world(path)
                .map_err(|e| Stop::Bad(e.to_string()))?;
            Ok(world.scene())
        }
    }
}
