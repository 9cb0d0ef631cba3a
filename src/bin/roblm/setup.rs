//! What the commands that plan share: the proposer named by `--model` and how it
//! decodes, the solver named by `--solver`, the context a model folder was trained with,
//! libtorch's threads, and the error type with its exit code. `plan` and `eval` use it;
//! it uses no command.

use std::path::Path;

use roblm::pipeline::rules::RuleProposer;
use roblm::pipeline::{ContextMode, ContextSource, ModelContext, Selection};
use roblm::search::SearchConfig;
use roblm::solver::native::NativeSolver;
use roblm::subgoal::GoalFirstProposer;
use roblm::{SubgoalProposer, SymbolicSolver};

use crate::exit;

/// Which solver reaches each subgoal.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum SolverChoice {
    /// The native heuristic search.
    Native,
    /// The external Fast Downward (`up-fast-downward`).
    FastDownward,
}

/// Which of the candidates that reach their goal is returned.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum SelectionChoice {
    /// The best-ranked one (the proposer's score).
    #[value(alias = "first")]
    Best,
    /// Of those serving the best-ranked one's goal, the one whose sub-plans took the
    /// fewest steps its subgoals did not say (a move before a pickup...), the
    /// better-ranked on ties.
    LeastDetour,
}

impl From<SelectionChoice> for Selection {
    fn from(c: SelectionChoice) -> Self {
        match c {
            SelectionChoice::Best => Selection::BestScore,
            SelectionChoice::LeastDetour => Selection::LeastDetour,
        }
    }
}

pub use crate::decode::{ChosenFolder, Decode, GoalReaderArgs, Sampling};
pub use crate::exit::Failure;

/// The goal model and the goal reader a planning command loads, resolved once from its
/// options and the model folders' `roblm.json` ([`chosen_models`]).
#[derive(Debug, Clone, Default)]
pub struct ChosenModels {
    /// The model that reads the goal for `--model` (`--goal-model`, by default the one
    /// `--model`'s `roblm.json` names), if any.
    pub goal_model: Option<ChosenFolder>,
    /// The context the goal model was trained on (its `roblm.json`; none when it
    /// records none), read once with it; `None` without a goal model.
    pub goal_mode: Option<ContextMode>,
    /// The goal reader (`--goal-reader`, by default the one the goal model's
    /// `roblm.json` names when there is a goal model, else `--model`'s): it re-ranks the
    /// goal model's candidates, else `--model`'s.
    pub reader: Option<ChosenFolder>,
}

/// The goal model and goal reader of a planning command with `--model model`.
pub fn chosen_models(model: &str, args: &GoalReaderArgs) -> Result<ChosenModels, Failure> {
    let goal_model = args.goal_model_for(model)?;
    let reader = match &goal_model {
        Some(goal_model) => args.reader_for(&goal_model.dir.to_string_lossy())?,
        None => args.reader_for(model)?,
    };
    let goal_mode = goal_model
        .as_ref()
        .map(|g| model_context(&g.dir.to_string_lossy()).unwrap_or_default());
    Ok(ChosenModels {
        goal_model,
        goal_mode,
        reader,
    })
}

/// The proposer named by `--model`: `rules`, or a model folder (feature `lm`) decoding
/// as `decode` says; re-ranked by `chosen`'s goal reader, if any. With `chosen`'s goal
/// model, that model (re-ranked by the goal reader) reads the goal and `--model`
/// writes the subgoals for it.
pub fn load_proposer(
    model: &str,
    decode: Decode,
    args: &GoalReaderArgs,
    chosen: &ChosenModels,
) -> Result<Box<dyn SubgoalProposer>, Failure> {
    let proposer = load_base_proposer("--model", model, "or use `rules`", decode)?;
    let reader = chosen.reader.as_ref();
    let Some(goal_model) = &chosen.goal_model else {
        return crate::models::with_goal_reader(proposer, reader, args);
    };
    let goals = load_base_proposer(
        &goal_model.named_by,
        &goal_model.dir.to_string_lossy(),
        "`--goal-model none` plans without a goal model",
        decode,
    )?;
    let goals = crate::models::with_goal_reader(goals, reader, args)?;
    Ok(Box::new(
        GoalFirstProposer::new(goals, proposer)
            .with_goals(args.goal_model_goals)
            .with_plans_per_goal(args.goal_model_plans),
    ))
}

/// The context source the worlds of `plan` and `eval` write with: `model`'s style in
/// `mode`, and beside it the context `chosen`'s goal model was trained on, if any.
pub fn planning_context(
    model: &str,
    mode: ContextMode,
    chosen: &ChosenModels,
) -> Result<ContextSource, Failure> {
    let source = context_source(model)?.with_mode(mode);
    Ok(match chosen.goal_mode {
        Some(goal_mode) => source.with_goal_mode(goal_mode),
        None => source,
    })
}

/// The proposer `option` (`--model`, a goal model) names; errors name the option, and a
/// folder that is not there says `way_out`.
fn load_base_proposer(
    option: &str,
    model: &str,
    way_out: &str,
    decode: Decode,
) -> Result<Box<dyn SubgoalProposer>, Failure> {
    if model == "rules" {
        return Ok(Box::new(RuleProposer::new()));
    }
    let dir = Path::new(model);
    if !dir.is_dir() {
        return Err((
            exit::BAD_INPUT,
            format!("{option} {model}: no such folder ({way_out})"),
        ));
    }
    crate::models::load_model(option, dir, decode)
}

/// The context a model folder was trained with (its `roblm.json`, else `training.json`'s
/// `context`), if recorded.
pub fn model_context(model: &str) -> Option<ContextMode> {
    ModelContext::of_folder(Path::new(model))
        .ok()
        .map(|m| m.context)
}

/// `--context`, else the model's, else none.
pub fn context_mode(arg: Option<&str>, model: &str) -> Result<ContextMode, Failure> {
    match arg {
        Some(s) => s
            .parse()
            .map_err(|e: roblm::pipeline::Error| (exit::BAD_INPUT, format!("--context: {e}"))),
        None => Ok(model_context(model).unwrap_or(ContextMode::None)),
    }
}

/// The solver named by `--solver`.
pub fn make_solver(choice: SolverChoice) -> Result<Box<dyn SymbolicSolver>, Failure> {
    match choice {
        SolverChoice::Native => Ok(Box::new(NativeSolver::new(SearchConfig::default()))),
        SolverChoice::FastDownward => roblm::solver::fast_downward::FastDownward::discover()
            .map(|fd| Box::new(fd) as Box<dyn SymbolicSolver>)
            .map_err(|e| (exit::EXTERNAL, format!("fast-downward: {e}"))),
    }
}

/// How a model folder's training contexts were written (its `roblm.json`, read by
/// [`ModelContext::load`]; absent `context_source` fields take their defaults), else the
/// default style.
pub fn context_source(model: &str) -> Result<ContextSource, Failure> {
    match ModelContext::load(std::path::Path::new(model)) {
        Ok(Some(m)) => Ok(m.context_source),
        Ok(None) => Ok(ContextSource::default()),
        Err(e) => Err((exit::BAD_INPUT, e.to_string())),
    }
}
