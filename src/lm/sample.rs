//! The sample format and the training samples read from ALFRED.
//!
//! A sample is `goal [<SEP> context] <BOS> 0.Action(arg[,arg]) 1.Action(...) ... <EOS>`: the
//! goal sentence (normalised: trimmed, white space collapsed, lower-cased), the optional
//! grounding context (Graph2NL text), then the plan. The model is trained to write what
//! follows `<BOS>`.

use std::path::{Path, PathBuf};

use crate::subgoal::{format_plan, Subgoal, SubgoalAction};

use super::tokenizer::{PlanTokenizer, BOS, EOS, SEP};
use super::Error;

/// Which grounding context the samples carry.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ContextKind {
    /// The goal alone.
    #[default]
    None,
    /// The types in the scene.
    Scene,
    /// Graph2NL relations of the scene graph.
    Graph,
    /// Both.
    Full,
}

impl ContextKind {
    /// From the CLI name (`none`, `scene`, `graph`, `full`).
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "none" => Some(ContextKind::None),
            "scene" => Some(ContextKind::Scene),
            "graph" => Some(ContextKind::Graph),
            "full" => Some(ContextKind::Full),
            _ => None,
        }
    }
}

/// One training sample: goal, context (empty for none) and the expert plan.
#[derive(Debug, Clone, PartialEq)]
pub struct TrainingSample {
    /// The goal sentence.
    pub goal: String,
    /// The grounding context, empty for none.
    pub context: String,
    /// The expert subgoals.
    pub plan: Vec<Subgoal>,
}

/// A sample as token ids; the model learns `ids[plan_start..]`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct EncodedSample {
    /// Prompt, plan and `<EOS>` ids.
    pub ids: Vec<u32>,
    /// Index of the first plan token (just after `<BOS>`).
    pub plan_start: usize,
}

/// Trims, collapses white space and lower-cases a goal sentence, as the models are trained.
pub fn normalize_goal(goal: &str) -> String {
    goal.split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
        .to_lowercase()
}

/// The prompt text: `goal [<SEP> context] <BOS>`.
///
/// ```
/// use roblm::lm::sample::prompt_text;
/// assert_eq!(prompt_text("Cool a mug.", ""), "cool a mug. <BOS>");
/// assert_eq!(prompt_text("cool a mug", "fnk sink"), "cool a mug <SEP> fnk sink <BOS>");
/// ```
pub fn prompt_text(goal: &str, context: &str) -> String {
    let goal = normalize_goal(goal);
    let context = context.trim();
    if context.is_empty() {
        format!("{goal} {BOS}")
    } else {
        format!("{goal} {SEP} {context} {BOS}")
    }
}

/// The prompt's token ids, `goal [<SEP> context] <BOS>`, in at most `max_tokens` ids when
/// given. A longer prompt loses the end of its context (the goal, `<SEP>` and `<BOS>`
/// stay); when even the goal does not fit, the context goes and the goal is cut. Training
/// and [`Gpt2Proposer`](super::Gpt2Proposer) both encode prompts here, so a model sees at
/// planning time the prompts it was trained on. Returns the ids and whether anything was cut.
pub fn encode_prompt(
    tokenizer: &PlanTokenizer,
    goal: &str,
    context: &str,
    max_tokens: Option<usize>,
) -> Result<(Vec<u32>, bool), Error> {
    let mut ids = tokenizer.encode(&prompt_text(goal, context))?;
    let Some(max) = max_tokens else {
        return Ok((ids, false));
    };
    if ids.len() <= max {
        return Ok((ids, false));
    }
    if max < 2 {
        return Err(Error::Invalid(format!(
            "a prompt needs at least 2 positions, {max} allowed"
        )));
    }
    let excess = ids.len() - max;
    let bos = ids.len() - 1;
    match ids.iter().position(|&t| t == tokenizer.sep_id()) {
        // Enough context to drop: cut its end, keep `<BOS>`.
        Some(sep) if bos - (sep + 1) >= excess => {
            ids.drain(bos - excess..bos);
        }
        sep => {
            let goal_end = sep.unwrap_or(bos);
            ids.truncate(goal_end.min(max - 1));
            ids.push(tokenizer.bos_id());
        }
    }
    Ok((ids, true))
}

impl TrainingSample {
    /// The full text, `prompt plan <EOS>`.
    pub fn text(&self) -> String {
        format!(
            "{} {} {EOS}",
            prompt_text(&self.goal, &self.context),
            format_plan(&self.plan)
        )
    }

    /// Token ids, with where the plan starts.
    pub fn encode(&self, tokenizer: &PlanTokenizer) -> Result<EncodedSample, Error> {
        Ok(self.encode_within(tokenizer, None)?.0)
    }

    /// Token ids with the prompt in at most `max_prompt_tokens` (see [`encode_prompt`]);
    /// also whether the prompt was cut.
    pub fn encode_within(
        &self,
        tokenizer: &PlanTokenizer,
        max_prompt_tokens: Option<usize>,
    ) -> Result<(EncodedSample, bool), Error> {
        let (mut ids, cut) =
            encode_prompt(tokenizer, &self.goal, &self.context, max_prompt_tokens)?;
        let plan_start = ids.len();
        ids.extend(tokenizer.encode(&format!("{} {EOS}", format_plan(&self.plan)))?);
        Ok((EncodedSample { ids, plan_start }, cut))
    }
}

/// One ALFRED trajectory's goal sentences and expert plan.
#[derive(Debug, Clone, PartialEq)]
pub struct AlfredRecord {
    /// The `traj_data.json` file.
    pub path: PathBuf,
    /// Its trial folder name (`trial_T2019...`), stable across copies.
    pub trial: String,
    /// `scene.scene_num`.
    pub scene_num: Option<i64>,
    /// The annotators' `task_desc` sentences.
    pub goals: Vec<String>,
    /// `plan.high_pddl[].discrete_action` without the final `NoOp`.
    pub plan: Vec<Subgoal>,
}

/// Reads the fields the `none` context needs from one `traj_data.json`.
///
/// Returns `Ok(None)` for a trajectory whose plan cannot be written in the sample format (an
/// empty argument, an unknown action); extra fields are ignored.
pub fn read_alfred_record(path: &Path) -> Result<Option<AlfredRecord>, Error> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    let value: serde_json::Value = serde_json::from_str(&text).map_err(|e| Error::Json {
        path: path.display().to_string(),
        message: e.to_string(),
    })?;
    let field_err = |field: &str| Error::Data {
        path: path.display().to_string(),
        message: format!("missing or malformed field `{field}`"),
    };
    let anns = value
        .pointer("/turk_annotations/anns")
        .and_then(|v| v.as_array())
        .ok_or_else(|| field_err("turk_annotations.anns"))?;
    let mut goals = Vec::new();
    for (i, ann) in anns.iter().enumerate() {
        let goal = ann
            .get("task_desc")
            .and_then(|v| v.as_str())
            .ok_or_else(|| field_err(&format!("turk_annotations.anns[{i}].task_desc")))?;
        if !goal.trim().is_empty() {
            goals.push(goal.to_string());
        }
    }
    let steps = value
        .pointer("/plan/high_pddl")
        .and_then(|v| v.as_array())
        .ok_or_else(|| field_err("plan.high_pddl"))?;
    let mut plan = Vec::new();
    for (i, step) in steps.iter().enumerate() {
        let field = format!("plan.high_pddl[{i}].discrete_action");
        let action = step
            .pointer("/discrete_action/action")
            .and_then(|v| v.as_str())
            .ok_or_else(|| field_err(&format!("{field}.action")))?;
        if action == "NoOp" {
            break;
        }
        let args = step
            .pointer("/discrete_action/args")
            .and_then(|v| v.as_array())
            .ok_or_else(|| field_err(&format!("{field}.args")))?;
        let args: Vec<String> = args
            .iter()
            .map(|a| a.as_str().map(|s| s.trim().to_lowercase()))
            .collect::<Option<_>>()
            .ok_or_else(|| field_err(&format!("{field}.args")))?;
        let Some(action) = SubgoalAction::from_name(action) else {
            log::debug!("{}: unknown action `{action}`, skipped", path.display());
            return Ok(None);
        };
        let well_formed = |a: &String| {
            !a.is_empty()
                && a.chars()
                    .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_')
        };
        if args.len() != action.arity() || !args.iter().all(well_formed) {
            log::debug!(
                "{}: step {i} has arguments {args:?}, skipped",
                path.display()
            );
            return Ok(None);
        }
        plan.push(Subgoal { action, args });
    }
    if plan.is_empty() {
        return Ok(None);
    }
    let trial = path
        .parent()
        .and_then(|p| p.file_name())
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let scene_num = value.pointer("/scene/scene_num").and_then(|v| v.as_i64());
    Ok(Some(AlfredRecord {
        path: path.to_path_buf(),
        trial,
        scene_num,
        goals,
        plan,
    }))
}

/// Every `<task>/<trial>/traj_data.json` of an ALFRED split folder, sorted.
pub fn alfred_trajectory_files(split_dir: &Path) -> Result<Vec<PathBuf>, Error> {
    let read = |dir: &Path| -> Result<Vec<PathBuf>, Error> {
        let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
            .map_err(|e| Error::io(dir, e))?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.is_dir())
            .collect();
        entries.sort();
        Ok(entries)
    };
    let mut files = Vec::new();
    for task in read(split_dir)? {
        for trial in read(&task)? {
            let file = trial.join("traj_data.json");
            if file.is_file() {
                files.push(file);
            }
        }
    }
    if files.is_empty() {
        return Err(Error::Data {
            path: split_dir.display().to_string(),
            message: "no <task>/<trial>/traj_data.json below it".into(),
        });
    }
    Ok(files)
}

/// The `none`-context samples of a split: one per (trajectory, goal sentence).
pub fn alfred_none_samples(
    split_dir: &Path,
) -> Result<Vec<(AlfredRecord, Vec<TrainingSample>)>, Error> {
    let mut out = Vec::new();
    let mut skipped = 0usize;
    for file in alfred_trajectory_files(split_dir)? {
        match read_alfred_record(&file)? {
            Some(record) => {
                let samples = record
                    .goals
                    .iter()
                    .map(|g| TrainingSample {
                        goal: g.clone(),
                        context: String::new(),
                        plan: record.plan.clone(),
                    })
                    .collect();
                out.push((record, samples));
            }
            None => skipped += 1,
        }
    }
    log::info!(
        "{}: {} trajectories read, {skipped} skipped (plans the format cannot write)",
        split_dir.display(),
        out.len()
    );
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_prompts_lose_the_end_of_their_context() {
        let texts = ["cool a mug <SEP> fnk sink dnj mug <BOS> 0.GotoLocation(fridge) <EOS>"; 20];
        let tok = PlanTokenizer::train(texts.iter(), 300, &[]).unwrap();
        let context = "fnk sink dnj mug ".repeat(30);
        let (full, cut) = encode_prompt(&tok, "cool a mug", &context, None).unwrap();
        assert!(!cut);
        let (ids, cut) = encode_prompt(&tok, "cool a mug", &context, Some(20)).unwrap();
        assert!(cut);
        assert_eq!(ids.len(), 20);
        // Goal, <SEP> and the context's beginning kept, <BOS> last.
        assert_eq!(&ids[..19], &full[..19]);
        assert_eq!(ids[19], tok.bos_id());
        // Short prompts are untouched; a goal longer than the limit is cut, its context gone.
        let (short, cut) = encode_prompt(&tok, "cool a mug", "sink", Some(20)).unwrap();
        assert!(!cut && short.len() < 20);
        let long_goal = "cool a mug ".repeat(20);
        let (ids, cut) = encode_prompt(&tok, &long_goal, &context, Some(8)).unwrap();
        assert!(cut);
        assert_eq!(ids.len(), 8);
        assert!(!ids.contains(&tok.sep_id()));
        assert_eq!(ids[7], tok.bos_id());
        assert!(encode_prompt(&tok, &long_goal, "", Some(1)).is_err());
    }

    #[test]
    fn reads_a_record_and_skips_noop() {
        let dir = std::env::temp_dir().join(format!("roblm-sample-{}", std::process::id()));
        let trial = dir.join("task/trial_1");
        std::fs::create_dir_all(&trial).unwrap();
        let file = trial.join("traj_data.json");
        std::fs::write(
            &file,
            r#"{"turk_annotations": {"anns": [{"task_desc": "Put  the Apple away. "}]},
                "plan": {"high_pddl": [
                  {"discrete_action": {"action": "GotoLocation", "args": ["fridge"]}},
                  {"discrete_action": {"action": "PutObject", "args": ["apple", "fridge"]}},
                  {"discrete_action": {"action": "NoOp", "args": []}}]},
                "scene": {"scene_num": 3}, "images": []}"#,
        )
        .unwrap();
        let record = read_alfred_record(&file).unwrap().unwrap();
        assert_eq!(record.plan.len(), 2);
        assert_eq!(record.trial, "trial_1");
        let samples = alfred_none_samples(&dir).unwrap();
        assert_eq!(
            samples[0].1[0].text(),
            "put the apple away. <BOS> 0.GotoLocation(fridge) 1.PutObject(apple,fridge) <EOS>"
        );
        std::fs::write(&file, r#"{"turk_annotations": {"anns": []}}"#).unwrap();
        let err = read_alfred_record(&file).unwrap_err().to_string();
        assert!(err.contains("plan.high_pddl"), "{err}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
